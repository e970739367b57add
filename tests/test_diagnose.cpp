// Why there is no route (diagnose.hpp), the straight line beside a route,
// search progress estimates (progress.hpp) and forecast paths (OPeNDAP URLs).
#include <cmath>
#include <algorithm>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "auvplan/auvplan.hpp"
#include "field/forecast_paths.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;
using auvplan::testing::source_path;
using auvplan::testing::TempDir;

const std::string no_route_mission = source_path("tests/data/no-route.xml");
const std::string lofoten_mission = source_path("examples/lofoten-roms.xml");

Mission uniform_mission(double u, double v = 0.0, const std::string& algorithm = "astar") {
  return parse_mission(R"(<mission name="m">
  <region xmin="0" xmax="10" ymin="-2" ymax="2"/><start x="0" y="0"/><goal x="10" y="0"/>
  <grid sectors="2" spacing="1"/><vehicle speed="1"/><current model="uniform" u=")" +
                           std::to_string(u) + "\" v=\"" + std::to_string(v) + R"("/>
  <search algorithm=")" + algorithm + R"("/></mission>)",
                       "m.xml");
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(NoRouteReason, HeadCurrentStallsOrCrabsTheVehicle) {
  const Planner planner(read_mission(no_route_mission));
  const PlanResult r = planner.plan();
  ASSERT_EQ(r.status, SearchStatus::no_route);
  EXPECT_EQ(r.reason, "current_too_strong");
  // A current of 2 against a vehicle of 0.5: eastward it stalls, diagonally it crabs.
  const NoRouteDiagnosis east = diagnose_leg(planner, {0.0, 0.0}, {1.0, 0.0}, 0.0, 10.0);
  EXPECT_EQ(east.reason, NoRouteReason::current_too_strong);
  EXPECT_TRUE(has(east.message, "stalls")) << east.message;
  EXPECT_TRUE(has(east.message, "x 0 y 0")) << east.message;
  const NoRouteDiagnosis across = diagnose_leg(planner, {0.0, 0.0}, {1.0, 1.0}, 0.0, 10.0);
  EXPECT_EQ(across.reason, NoRouteReason::current_too_strong);
  EXPECT_TRUE(has(across.message, "crab limit")) << across.message;
}

TEST(NoRouteReason, AFeasibleMissionHasNone) {
  const Planner planner(uniform_mission(0.1));
  const PlanResult r = planner.plan();
  ASSERT_EQ(r.status, SearchStatus::ok);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_TRUE(r.reason_message.empty());
}

TEST(NoRouteReason, ExplainFalseSkipsTheDiagnosis) {
  const Planner planner(read_mission(no_route_mission));
  PlanRequest request;
  request.explain = false;
  const PlanResult r = planner.plan(request);
  ASSERT_EQ(r.status, SearchStatus::no_route);
  EXPECT_TRUE(r.reason.empty());
}

TEST(NoRouteReason, ForecastEndsGivesTheLowerBoundArrivalAndTheEnd) {
  const Planner planner(read_mission(lofoten_mission));
  const auto range = forecast_time_range(planner);
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(range->first, 0.0);            // 2016-02-02T12:00Z, the mission's start
  EXPECT_EQ(range->second, 2 * 86400.0);   // 2016-02-04T12:00Z
  const double depart = range->second - 3600.0;
  const NoRouteDiagnosis d = diagnose_no_route(planner, planner.grid(), depart);
  EXPECT_EQ(d.reason, NoRouteReason::forecast_ends);
  const Mission& m = planner.mission();
  const double bound = norm(m.goal - m.start) / (m.vehicle.speed + planner.field().speed_bound(m.region));
  ASSERT_TRUE(d.earliest_arrival.has_value());
  EXPECT_DOUBLE_EQ(*d.earliest_arrival, depart + bound);
  EXPECT_EQ(d.forecast_end, range->second);
  EXPECT_TRUE(has(d.message, "2016-02-04T12:00Z")) << d.message;

  PlanRequest request;
  request.depart_time = depart;
  const PlanResult r = planner.plan(request);
  EXPECT_EQ(r.status, SearchStatus::no_route);
  EXPECT_EQ(r.reason, "forecast_ends");
  EXPECT_EQ(r.reason_message, d.message);
}

TEST(NoRouteReason, TimesOutsideTheForecastAreInputErrorsNamingBothRanges) {
  const Planner planner(read_mission(lofoten_mission));
  EXPECT_NO_THROW(check_in_forecast(planner, 0.0, "--at"));
  EXPECT_NO_THROW(check_in_forecast(planner, 2 * 86400.0, "--at"));
  for (double t : {-1.0, 2 * 86400.0 + 1.0}) {
    try {
      check_in_forecast(planner, t, "--at X");
      ADD_FAILURE() << t;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(has(m, "--at X")) << m;
      EXPECT_TRUE(has(m, "outside the forecast")) << m;
      EXPECT_TRUE(has(m, "2016-02-02T12:00Z")) << m;
      EXPECT_TRUE(has(m, "2016-02-04T12:00Z")) << m;
    }
  }
  // Analytic fields have no forecast range: any time is fine.
  const Planner analytic(uniform_mission(0.1));
  EXPECT_FALSE(forecast_time_range(analytic).has_value());
  EXPECT_NO_THROW(check_in_forecast(analytic, 1e9, "--at"));
}

TEST(NoRouteReason, EveryCodeHasItsName) {
  EXPECT_STREQ(to_string(NoRouteReason::forecast_ends), "forecast_ends");
  EXPECT_STREQ(to_string(NoRouteReason::land), "land");
  EXPECT_STREQ(to_string(NoRouteReason::current_too_strong), "current_too_strong");
  EXPECT_STREQ(to_string(NoRouteReason::outside_region), "outside_region");
  EXPECT_STREQ(to_string(NoRouteReason::outside_data), "outside_data");
  EXPECT_STREQ(to_string(NoRouteReason::unreachable_goal), "unreachable_goal");
}

TEST(StraightLine, IsWhatEvaluateStraightFlies) {
  const Planner planner(uniform_mission(0.1));
  const std::vector<Vec2> line = straight_line(planner.mission());
  ASSERT_EQ(line.size(), 11u);  // 10 legs of one spacing
  EXPECT_EQ(line.front(), (Vec2{0.0, 0.0}));
  EXPECT_EQ(line.back(), (Vec2{10.0, 0.0}));
  const StraightLineTime s = fly_straight_line(planner, std::nullopt, 0.0);
  EXPECT_EQ(s.travel_time, planner.evaluate(line).travel_time);
  EXPECT_NEAR(s.travel_time, 10.0 / 1.1, 1e-6);  // closed form: ground speed 1.1 all along
  EXPECT_TRUE(s.reason.empty());
  // From another start: 5 legs.
  EXPECT_EQ(straight_line(planner.mission(), Vec2{5.0, 0.0}).size(), 6u);
}

TEST(StraightLine, InfeasibleLineHasTheReason) {
  const Planner planner(read_mission(no_route_mission));
  const StraightLineTime s = fly_straight_line(planner, std::nullopt, 0.0);
  EXPECT_TRUE(std::isinf(s.travel_time));
  EXPECT_EQ(s.reason, "current_too_strong");
  EXPECT_FALSE(s.reason_message.empty());
}

TEST(StraightLine, OverLandIsInfeasibleWithReasonLand) {
  // Either side of the peninsula at 67.3 N (tests/test_forecast_planning.cpp).
  const TempDir dir;
  const std::string path = dir.file("peninsula.xml");
  std::ofstream(path) << R"(<mission name="peninsula">
  <region lon_min="12.6" lon_max="15.0" lat_min="66.8" lat_max="67.9"/>
  <start lon="14.5" lat="67.5" time="2016-02-02T12:00:00Z"/>
  <goal lon="14.8" lat="67.25"/>
  <grid sectors="3" spacing="2000"/>
  <vehicle speed="0.35" bottom_margin="10"/>
  <current model="netcdf"><file path=")" << source_path("examples/data/Nordic_subset.nc") << R"("/></current>
</mission>)";
  const Planner planner(read_mission(path));
  const StraightLineTime s = fly_straight_line(planner, std::nullopt, 0.0);
  EXPECT_TRUE(std::isinf(s.travel_time));
  EXPECT_EQ(s.reason, "land") << s.reason_message;
}

TEST(Progress, EstimateIsTheNodesOfTheAStarEllipse) {
  // No current: A* settles about the nodes u with |s-u| + |u-g| <= |s-g| + spacing.
  const Planner astar(uniform_mission(0.0));
  std::uint64_t expected = 0;
  for (int i = 0; i <= 10; ++i) {
    for (int j = -2; j <= 2; ++j) {
      if (std::hypot(i, j) + std::hypot(10 - i, j) <= 11.0) ++expected;
    }
  }
  EXPECT_EQ(expected, 39u);
  EXPECT_EQ(estimated_settled_nodes(astar), expected);
  // Dijkstra: the disc of radius 11 around the start holds every node.
  const Planner dijkstra(uniform_mission(0.0, 0.0, "dijkstra"));
  EXPECT_EQ(estimated_settled_nodes(dijkstra), 55u);
}

TEST(Progress, LineShowsPercentAndTimeLeft) {
  EXPECT_EQ(progress_line(250, 1000, 2.0), "250 of ~1000 nodes settled (25 %), 2.0 s, about 6 s left");
  EXPECT_EQ(progress_line(999, 1000, 10.0), "999 of ~1000 nodes settled (99 %), 10.0 s, about 1 s left");
  EXPECT_EQ(progress_line(0, 1000, 0.0), "0 of ~1000 nodes settled (0 %), 0.0 s");
  EXPECT_EQ(progress_line(1500, 1000, 3.0), "1500 nodes settled (estimate 1000 passed), 3.0 s");
}

TEST(Progress, ReporterWritesLinesWhenNotATerminal) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    ProgressReporter reporter(out, false, 100);
    reporter.next_search("departure 1 of 2");
    reporter.on_progress(10, 1000);  // within the first second: nothing
  }
  std::fseek(out, 0, SEEK_END);
  EXPECT_EQ(std::ftell(out), 0L);
  std::fclose(out);
}

TEST(Progress, RefineLineShowsTheEdgesOfTheBudgetAndTheBestArrival) {
  EXPECT_EQ(refine_progress_line(1200, 4352, 7.91, 0.4),
            "refining: 1200 of at most 4352 edges (27 %), best arrival 7.91, 0.4 s");
  EXPECT_EQ(refine_progress_line(5000, 4352, 7.5, 2.0),
            "refining: 5000 of at most 4352 edges (100 %), best arrival 7.5, 2.0 s");
}

// Records what the planner tells a progress display.
class RecordingProgress final : public SearchProgress {
 public:
  void on_progress(std::uint64_t expanded, std::uint64_t /*nodes*/) override { searched = std::max(searched, expanded); }
  void on_refine(std::uint64_t evaluations, std::uint64_t budget, double best_arrival) override {
    refine.push_back({evaluations, budget, best_arrival});
  }
  struct Refine {
    std::uint64_t evaluations, budget;
    double best;
  };
  std::uint64_t searched = 0;
  std::vector<Refine> refine;
};

TEST(Progress, RefinementReportsEverySweepAndEndsAtTheRoutesArrival) {
  const Planner planner(read_mission(source_path("tests/data/paper-coarse.xml")));
  RecordingProgress progress;
  PlanRequest request;
  request.progress = &progress;
  request.refine = true;
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.status, SearchStatus::ok);
  EXPECT_GT(progress.searched, 0u);
  ASSERT_FALSE(progress.refine.empty());
  for (std::size_t i = 1; i < progress.refine.size(); ++i) {
    EXPECT_GE(progress.refine[i].evaluations, progress.refine[i - 1].evaluations);
    EXPECT_LE(progress.refine[i].best, progress.refine[i - 1].best);
    EXPECT_EQ(progress.refine[i].budget, progress.refine[0].budget);
  }
  EXPECT_EQ(progress.refine.back().best, result.arrival_time);
  EXPECT_LE(result.travel_time, result.graph_travel_time);

  // Without refinement nothing is reported after the search.
  RecordingProgress plain;
  request.progress = &plain;
  request.refine = false;
  (void)planner.plan(request);
  EXPECT_TRUE(plain.refine.empty());
}

TEST(Progress, DeparturesLineShowsTheShareDoneAndTheTimeLeft) {
  EXPECT_EQ(departures_progress_line(3, 12, 4.0), "departures: 3 of 12 planned (25 %), 4.0 s, about 12 s left");
  EXPECT_EQ(departures_progress_line(12, 12, 16.0), "departures: 12 of 12 planned (100 %), 16.0 s");
}

// Counts the departures a sweep reports, from any thread (the sweep serialises the calls).
class DepartureCounter final : public SearchProgress {
 public:
  void on_progress(std::uint64_t /*expanded*/, std::uint64_t /*nodes*/) override { ++searches; }
  void on_departures(std::size_t done, std::size_t total) override { reports.emplace_back(done, total); }
  std::uint64_t searches = 0;
  std::vector<std::pair<std::size_t, std::size_t>> reports;
};

TEST(Progress, ThreadSweepReportsEachDepartureOnceInOrder) {
  const Planner planner(read_mission(source_path("tests/data/paper-coarse.xml")));
  DepartureCounter counter;
  PlanRequest base;
  base.progress = &counter;
  base.refine = false;
  const std::vector<double> departures{0.0, 0.5, 1.0, 1.5, 2.0};
  PlanResult best;
  const std::vector<DepartureCandidate> candidates = sweep_departures_threads(planner, base, departures, 2, best);
  ASSERT_EQ(candidates.size(), departures.size());
  ASSERT_EQ(counter.reports.size(), departures.size());
  for (std::size_t i = 0; i < counter.reports.size(); ++i) {
    EXPECT_EQ(counter.reports[i].first, i + 1);
    EXPECT_EQ(counter.reports[i].second, departures.size());
  }
  EXPECT_EQ(counter.searches, 0u);  // the searches themselves run without a display
}

TEST(ForecastPaths, UrlsPassThroughAndLocalPathsResolve) {
  using auvplan::field::is_remote_forecast;
  using auvplan::field::resolve_forecast_path;
  EXPECT_TRUE(is_remote_forecast("https://nrt.cmems-du.eu/thredds/dodsC/global-analysis"));
  EXPECT_TRUE(is_remote_forecast("http://tds.hycom.org/thredds/dodsC/GLBy0.08/expt_93.0"));
  EXPECT_TRUE(is_remote_forecast("[log]https://example.org/dods/x"));
  EXPECT_FALSE(is_remote_forecast("data/http_file.nc"));
  EXPECT_FALSE(is_remote_forecast("/abs/file.nc"));
  EXPECT_FALSE(is_remote_forecast("file://x.nc"));
  // A URL keeps its double slash (lexically_normal would fold it).
  EXPECT_EQ(resolve_forecast_path("/missions", "https://host//thredds/dodsC/a.nc"), "https://host//thredds/dodsC/a.nc");
  EXPECT_EQ(resolve_forecast_path("/missions/x", "../data/f.nc"), "/missions/data/f.nc");
  EXPECT_EQ(resolve_forecast_path("/missions", "/abs/f.nc"), "/abs/f.nc");
}

TEST(ForecastPaths, MissionKeepsTheUrlAsWritten) {
  const Mission m = parse_mission(R"(<mission name="dap">
  <region lon_min="12.6" lon_max="15.0" lat_min="66.8" lat_max="67.9"/>
  <start lon="14.5" lat="67.5" time="2016-02-02T12:00:00Z"/><goal lon="14.8" lat="67.25"/>
  <grid sectors="3" spacing="2000"/><vehicle speed="0.35"/>
  <current model="netcdf"><file path="https://example.org/thredds/dodsC/model/best"/></current>
</mission>)",
                                  "/missions/dap.xml");
  ASSERT_EQ(m.current.files.size(), 1u);
  EXPECT_EQ(m.current.files[0], "https://example.org/thredds/dodsC/model/best");
}

}  // namespace
