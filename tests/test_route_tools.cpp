// The pilot's route tools: `evaluate` (a given route under the mission's
// current), replanning under way (--from/--at), bad route files, and the
// export -> evaluate round trip, through the library and the command line, on
// the paper's mission and on the Lofoten ROMS forecast.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "auvplan/auvplan.hpp"
#include "test_support.hpp"

namespace {

using auvplan::DiveProfile;
using auvplan::EvaluateOptions;
using auvplan::GeoPoint;
using auvplan::Leg;
using auvplan::LocalFrame;
using auvplan::Mission;
using auvplan::PlanRequest;
using auvplan::PlanResult;
using auvplan::Planner;
using auvplan::SearchStatus;
using auvplan::Vec2;
using auvplan::testing::contains;
using auvplan::testing::describe;
using auvplan::testing::run_cli;
using nlohmann::json;
namespace fs = std::filesystem;

const std::string paper_mission = auvplan::testing::source_path("examples/paper-meandering-jet.xml");

// A scratch folder tagged by the caller (a fixture's folder outlives one test).
using Scratch = auvplan::testing::TempDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string exact(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// The Lofoten mission on the Nordic-4km ROMS subset: examples/lofoten-roms.xml
// when the repository has it, else this one (31 km round a peninsula: the
// straight line crosses land; the paper's dive profiles, 10 m off the bottom).
std::string lofoten_mission(const Scratch& dir) {
  const std::string example = auvplan::testing::source_path("examples/lofoten-roms.xml");
  if (fs::exists(example)) return example;
  const std::string nordic =
      (fs::path(AUVPLAN_DATA_DIR) / "Nordic_subset.nc").lexically_normal().string();
  const std::string path = dir.file("lofoten.xml");
  write_text(path, R"(<mission name="lofoten">
  <region lon_min="12.6" lon_max="15.0" lat_min="66.8" lat_max="67.9"/>
  <start lon="14.5" lat="67.5" time="2016-02-02T12:00:00Z"/>
  <goal lon="14.8" lat="67.25"/>
  <grid sectors="3" spacing="2000"/>
  <vehicle speed="0.35" bottom_margin="10"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50"
                 n_climb_to_levels="4" n_dive_to_levels="6"/>
  <current model="netcdf"><file path=")" + nordic + R"("/></current>
</mission>
)");
  return path;
}


json parse_json(const auvplan::testing::CliRun& run) {
  try {
    return json::parse(run.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << describe(run);
    return json::object();
  }
}

// The planned routes both suites use, planned once (the Lofoten plan takes a
// couple of seconds).
struct Plans {
  std::unique_ptr<Scratch> dir;
  std::string lofoten;
  std::unique_ptr<Planner> paper_planner, lofoten_planner;
  PlanResult paper, lofoten_result;
};

Plans& plans() {
  // A function-local object: destroyed (its folder removed) when the program ends.
  static Plans p = [] {
    Plans q;
    q.dir = std::make_unique<Scratch>("plans");
    q.lofoten = lofoten_mission(*q.dir);
    // Graph routes (refinement off here and in the CLI runs compared with
    // them): the replanning tests rely on the grid's vertices staying put.
    auvplan::Mission paper = auvplan::read_mission(paper_mission);
    paper.search.refine = false;
    q.paper_planner = std::make_unique<Planner>(paper);
    q.paper = q.paper_planner->plan();
    auvplan::Mission lofoten = auvplan::read_mission(q.lofoten);
    lofoten.search.refine = false;
    q.lofoten_planner = std::make_unique<Planner>(lofoten);
    q.lofoten_result = q.lofoten_planner->plan();
    return q;
  }();
  return p;
}

// The paper's (true) or the Lofoten (false) planner and its planned route.
struct PlannedCase {
  const Planner& planner;
  const PlanResult& planned;
};
PlannedCase planned_case(bool paper) {
  Plans& p = plans();
  return paper ? PlannedCase{*p.paper_planner, p.paper} : PlannedCase{*p.lofoten_planner, p.lofoten_result};
}

}  // namespace

// ================================ evaluate ================================

// Re-flying a planned route (the best profile per leg, from the planned start
// time) repeats the search's own edge evaluations: the same times, bit for bit.
TEST(Evaluate, PlannedRouteReproducesItsArrivalInTheLibrary) {
  for (const bool paper : {true, false}) {
    SCOPED_TRACE(paper ? "paper" : "lofoten");
    const auto [planner, planned] = planned_case(paper);
    ASSERT_EQ(planned.status, SearchStatus::ok);
    const PlanResult flown = planner.evaluate(auvplan::route_positions(planned));
    ASSERT_EQ(flown.status, SearchStatus::ok);
    EXPECT_TRUE(flown.infeasible_legs.empty());
    EXPECT_EQ(flown.arrival_time, planned.arrival_time);
    EXPECT_EQ(flown.travel_time, planned.travel_time);
    EXPECT_EQ(flown.distance, planned.distance);
    ASSERT_EQ(flown.legs.size(), planned.legs.size());
    for (std::size_t i = 0; i < planned.legs.size(); ++i) {
      EXPECT_EQ(flown.legs[i].arrive, planned.legs[i].arrive) << i;
      EXPECT_EQ(flown.legs[i].profile, planned.legs[i].profile) << i;
      EXPECT_EQ(flown.legs[i].dive_to, planned.legs[i].dive_to) << i;
    }
    EXPECT_EQ(flown.stats.algorithm, "evaluate");
  }
}

namespace {

struct CliRoundTrip {
  json planned, flown;
};

// plan MISSION -o r.xml --json, then evaluate MISSION r.xml --json.
CliRoundTrip plan_and_evaluate(const std::string& mission, const Scratch& dir) {
  CliRoundTrip out;
  const std::string route = dir.file("r.xml");
  const auto plan = run_cli({"plan", "--refine", "off", mission, "-o", route, "--json", "-q"});
  EXPECT_EQ(plan.code, 0) << describe(plan);
  out.planned = parse_json(plan);
  const auto flown = run_cli({"evaluate", mission, route, "--json"});
  EXPECT_EQ(flown.code, 0) << describe(flown);
  out.flown = parse_json(flown);
  return out;
}

}  // namespace

// The same through files: plan -o r.xml, then evaluate MISSION r.xml. The result
// XML keeps the frame positions with 17 digits: a cartesian route comes back
// bit for bit, and so do its times.
TEST(Evaluate, PlannedRouteReproducesItsArrivalThroughTheCli) {
  const Scratch dir("evaluate_cli");
  const CliRoundTrip r = plan_and_evaluate(paper_mission, dir);
  ASSERT_EQ(r.flown.at("status"), "ok");
  EXPECT_FALSE(r.flown.contains("infeasible_legs"));
  EXPECT_EQ(r.flown.at("arrival_time").get<double>(), r.planned.at("arrival_time").get<double>());
  EXPECT_EQ(r.planned.at("arrival_time").get<double>(), plans().paper.arrival_time);  // the CLI plans as the library
  ASSERT_EQ(r.flown.at("legs").size(), r.planned.at("legs").size());
  for (std::size_t i = 0; i < r.planned.at("legs").size(); ++i) {
    EXPECT_EQ(r.flown.at("legs")[i].at("arrive").get<double>(), r.planned.at("legs")[i].at("arrive").get<double>()) << i;
    EXPECT_EQ(r.flown.at("legs")[i].at("profile"), r.planned.at("legs")[i].at("profile")) << i;
  }
}

// A geodetic route is read back through lon/lat (read_route gives the result
// XML's points as lon/lat, evaluate projects them into the mission's frame):
// frame -> lon/lat -> frame moves them by about 1e-9 m, so the times agree to
// about 1e-13 relative (measured 4e-14 on the Lofoten mission), not bit for bit.
TEST(Evaluate, GeodeticRouteReproducesItsArrivalThroughTheCliToRounding) {
  const Scratch dir("evaluate_cli_geo");
  const CliRoundTrip r = plan_and_evaluate(plans().lofoten, dir);
  ASSERT_EQ(r.flown.at("status"), "ok");
  EXPECT_FALSE(r.flown.contains("infeasible_legs"));
  const double planned = r.planned.at("arrival_time").get<double>();
  EXPECT_EQ(planned, plans().lofoten_result.arrival_time);
  EXPECT_NEAR(r.flown.at("arrival_time").get<double>(), planned, 1e-12 * planned);
  ASSERT_EQ(r.flown.at("legs").size(), r.planned.at("legs").size());
  for (std::size_t i = 0; i < r.planned.at("legs").size(); ++i) {
    EXPECT_EQ(r.flown.at("legs")[i].at("profile"), r.planned.at("legs")[i].at("profile")) << i;
    for (const char* key : {"from_xy", "to_xy"}) {
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_NEAR(r.flown.at("legs")[i].at(key)[k].get<double>(), r.planned.at("legs")[i].at(key)[k].get<double>(), 1e-6)
            << i;
      }
    }
  }
}

// Regression: evaluate MISSION r.xml of a geodetic plan once missed the plan's
// times bit for bit (off by ~4e-14 relative): from_result_xml
// (src/io/route_reader.cpp) turns the XML's exact frame positions (from_x,
// to_x, ... with 17 digits) into lon/lat and run_evaluate projects them back.
// Keeping the frame positions when the result's frame is the mission's would
// make the pilot's "evaluate the planned route" check exact, as it is for
// cartesian missions.
TEST(Evaluate, GeodeticRouteReproducesItsArrivalThroughTheCliBitForBit) {
  const Scratch dir("evaluate_cli_geo_exact");
  const CliRoundTrip r = plan_and_evaluate(plans().lofoten, dir);
  EXPECT_EQ(r.flown.at("arrival_time").get<double>(), r.planned.at("arrival_time").get<double>());
}

// On the paper's mission the straight line start (0, 0) - goal (10, 0) runs along
// grid vertices (spacing 0.4): it is one of the routes the search compares, so
// the optimum is never faster. (It is in fact infeasible: where the meander
// crosses y = 0 the jet's cross-track component exceeds V = 0.5, from leg 2,
// x = 0.8..1.2, at t = 0.)
TEST(Evaluate, StraightLineIsNeverFasterThanTheOptimum) {
  const Planner& planner = *plans().paper_planner;
  const PlanResult& best = plans().paper;
  const Mission& m = planner.mission();
  const int legs = static_cast<int>(std::ceil(norm(m.goal - m.start) / m.grid.spacing - 1e-9));
  ASSERT_EQ(legs, 25);
  std::vector<Vec2> line;
  for (int i = 0; i <= legs; ++i) line.push_back({m.region.x_min + i * m.grid.spacing, 0.0});
  ASSERT_EQ(line.back(), m.goal);
  const PlanResult straight = planner.evaluate(line);
  EXPECT_GE(straight.arrival_time, best.arrival_time);
  EXPECT_EQ(straight.legs.size(), 25u);
  EXPECT_NEAR(straight.distance, 10.0, 1e-12);
  if (straight.status != SearchStatus::ok) {
    ASSERT_EQ(straight.infeasible_legs.size(), 1u);
    EXPECT_TRUE(std::isinf(straight.arrival_time));
  }

  const auto run = run_cli({"evaluate", paper_mission, "--straight", "--json"});
  const json j = parse_json(run);
  EXPECT_EQ(j.at("legs").size(), 25u);
  if (straight.status == SearchStatus::ok) {
    EXPECT_EQ(run.code, 0) << describe(run);
    // The CLI cuts the line as start + i/25 (goal - start): the same points up to rounding.
    EXPECT_NEAR(j.at("travel_time").get<double>(), straight.travel_time, 1e-9 * straight.travel_time);
    EXPECT_GE(j.at("travel_time").get<double>(), best.travel_time);
  } else {
    EXPECT_EQ(run.code, 3) << describe(run);
    EXPECT_TRUE(j.at("travel_time").is_null());
    EXPECT_EQ(j.at("infeasible_legs"), json(straight.infeasible_legs));
  }
}

// Every grid route next to the optimum (one vertex moved to a neighbour in the
// water, its two edges still edges of the 3-sector grid, or of the start's or
// goal's hooks) is a route the search compared: none is faster.
TEST(Evaluate, NeighbouringGridRoutesAreNeverFasterThanTheOptimum) {
  for (const bool paper : {true, false}) {
    SCOPED_TRACE(paper ? "paper" : "lofoten");
    const auto [planner, best] = planned_case(paper);
    const Mission& m = planner.mission();
    const double h = m.grid.spacing;
    const int n = m.grid.sectors;
    const std::vector<Vec2> route = auvplan::route_positions(best);
    const auto index = [&](Vec2 p) {
      return std::pair{static_cast<int>(std::lround((p.x - m.region.x_min) / h)),
                       static_cast<int>(std::lround((p.y - m.region.y_min) / h))};
    };
    // An edge between route[k-1] or route[k+1] and the moved vertex q.
    const auto edge = [&](std::size_t end, std::pair<int, int> q) {
      const Vec2 e = route[end];
      const Vec2 qp{m.region.x_min + q.first * h, m.region.y_min + q.second * h};
      if (end == 0 || end + 1 == route.size()) {
        // The start and goal hook to every vertex within n spacings in x and y
        // (and are vertices themselves when they lie on one).
        return std::abs(qp.x - e.x) <= n * h * (1 + 1e-9) && std::abs(qp.y - e.y) <= n * h * (1 + 1e-9) && !(qp == e);
      }
      const auto a = index(e);
      const int dx = std::abs(q.first - a.first), dy = std::abs(q.second - a.second);
      return std::max(dx, dy) >= 1 && std::max(dx, dy) <= n && std::gcd(dx, dy) == 1;
    };
    std::optional<LocalFrame> frame;
    if (m.geodetic) frame.emplace(m.geodetic->origin.lon, m.geodetic->origin.lat);
    int feasible = 0, compared = 0;
    for (std::size_t k = 1; k + 1 < route.size(); ++k) {
      const auto [i, j] = index(route[k]);
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          if (di == 0 && dj == 0) continue;
          const std::pair<int, int> moved{i + di, j + dj};
          const Vec2 p{m.region.x_min + moved.first * h, m.region.y_min + moved.second * h};
          if (!m.region.contains(p) || !planner.field().is_water(p.x, p.y)) continue;
          if (frame && !m.geodetic->contains(frame->to_geo(p))) continue;
          if (!edge(k - 1, moved) || !edge(k + 1, moved)) continue;
          std::vector<Vec2> other = route;
          other[k] = p;
          const PlanResult r = planner.evaluate(other);
          ++compared;
          if (r.status != SearchStatus::ok) continue;
          ++feasible;
          EXPECT_GE(r.arrival_time, best.arrival_time * (1.0 - 1e-9)) << "vertex " << k << " moved by " << di << "," << dj;
        }
      }
    }
    std::printf("%s: %d neighbouring routes, %d feasible\n", paper ? "paper" : "lofoten", compared, feasible);
    EXPECT_GE(feasible, paper ? 3 : 20) << compared;
  }
}

// North across the jet's core at x = 0.4 (|u| about 0.9 > V = 0.5 at every depth):
// the second leg cannot be flown, and the evaluation says so.
TEST(Evaluate, InfeasibleLegIsReportedNotHidden) {
  const Planner& planner = *plans().paper_planner;
  const std::vector<Vec2> route{{0.0, 0.0}, {0.4, 0.0}, {0.4, 0.8}, {0.4, 1.6}, {0.8, 1.6}};
  const PlanResult r = planner.evaluate(route);
  EXPECT_EQ(r.status, SearchStatus::no_route);
  ASSERT_EQ(r.infeasible_legs, std::vector<std::size_t>{1});
  ASSERT_EQ(r.legs.size(), 4u);
  EXPECT_TRUE(std::isfinite(r.legs[0].arrive));
  EXPECT_EQ(r.legs[0].arrive, plans().paper.legs[0].arrive);  // the plan's first leg
  for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(std::isinf(r.legs[i].arrive)) << i;
  EXPECT_TRUE(std::isinf(r.arrival_time));
  EXPECT_EQ(r.legs[1].profile, -1);

  const Scratch dir("infeasible");
  const std::string csv = dir.file("across.csv");
  write_text(csv, "x,y\n0,0\n0.4,0\n0.4,0.8\n0.4,1.6\n0.8,1.6\n");
  const auto run = run_cli({"evaluate", paper_mission, csv, "--json", "-o", dir.file("r.xml")});
  EXPECT_EQ(run.code, 3) << describe(run);
  const json j = parse_json(run);
  EXPECT_EQ(j.at("status"), "no_route");
  EXPECT_EQ(j.at("infeasible_legs"), json::array({1}));
  EXPECT_TRUE(j.at("arrival_time").is_null());
  EXPECT_TRUE(j.at("legs")[0].at("arrive").is_number());
  EXPECT_TRUE(j.at("legs")[1].at("arrive").is_null() || !std::isfinite(j.at("legs")[1].at("arrive").get<double>()))
      << j.at("legs")[1].dump();
  EXPECT_TRUE(fs::exists(dir.file("r.xml")));  // the result is written for no_route too
  const auto text = run_cli({"evaluate", paper_mission, csv});
  EXPECT_EQ(text.code, 3);
  EXPECT_TRUE(contains(text.out, "leg 2 of 4 cannot be flown")) << describe(text);
}

// --profile CLIMB:DIVE flies that band on every leg. With a band of the table
// (40:110, profile 19) the best-profile evaluation of the same route is never
// slower: leg by leg it takes the least arrival over a set containing the
// band, from a departure no later (arrival is non-decreasing in departure).
TEST(Evaluate, FixedProfileFliesThatBandAndIsNeverFaster) {
  const Planner& planner = *plans().paper_planner;
  const DiveProfile band = planner.profiles().at(19);
  ASSERT_EQ(band.climb_to, 40.0);
  ASSERT_NEAR(band.dive_to, 110.0, 1e-12);
  const std::vector<Vec2> route = auvplan::route_positions(plans().paper);
  EvaluateOptions fixed;
  fixed.fixed_profile = band;
  const PlanResult one_band = planner.evaluate(route, fixed);
  const PlanResult best = planner.evaluate(route);
  ASSERT_EQ(one_band.status, SearchStatus::ok);
  for (const Leg& leg : one_band.legs) {
    EXPECT_EQ(leg.climb_to, band.climb_to);
    EXPECT_EQ(leg.dive_to, band.dive_to);
  }
  EXPECT_GE(one_band.arrival_time, best.arrival_time);
  EXPECT_GT(one_band.arrival_time, best.arrival_time);  // the tailwind legs lose the surface layer

  const Scratch dir("profile");
  const std::string route_file = dir.file("r.xml");
  ASSERT_EQ(run_cli({"plan", "--refine", "off", paper_mission, "-o", route_file, "-q"}).code, 0);
  const auto run = run_cli({"evaluate", paper_mission, route_file, "--profile", exact(band.climb_to) + ":" + exact(band.dive_to), "--json"});
  ASSERT_EQ(run.code, 0) << describe(run);
  const json j = parse_json(run);
  for (const json& leg : j.at("legs")) {
    EXPECT_EQ(leg.at("climb_to").get<double>(), band.climb_to);
    EXPECT_EQ(leg.at("dive_to").get<double>(), band.dive_to);
  }
  EXPECT_EQ(j.at("arrival_time").get<double>(), one_band.arrival_time);
  EXPECT_GE(j.at("arrival_time").get<double>(), best.arrival_time);
}

// ================================ replanning ================================

// From a vertex of the planned route at its planned time the rest of the route
// is still a candidate (the grid does not move: its vertices are fixed by the
// region), so the new route is never slower.
TEST(Replan, FromAPointOfTheRouteAtItsTimeIsNeverSlowerInTheLibrary) {
  for (const bool paper : {true, false}) {
    SCOPED_TRACE(paper ? "paper" : "lofoten");
    const auto [planner, planned] = planned_case(paper);
    ASSERT_EQ(planned.status, SearchStatus::ok);
    const std::size_t n = planned.legs.size();
    ASSERT_GE(n, 3u);
    // Every vertex of the paper's route; three of the Lofoten one (a plan takes a second there).
    std::vector<std::size_t> from;
    for (std::size_t k = 1; k < n; ++k) {
      if (paper || k == 1 || k == n / 2 || k == n - 1) from.push_back(k);
    }
    for (const std::size_t k : from) {
      PlanRequest request;
      request.start = planned.legs[k].from;
      request.depart_time = planned.legs[k].depart;
      const PlanResult again = planner.plan(request);
      ASSERT_EQ(again.status, SearchStatus::ok) << k;
      EXPECT_EQ(again.legs.front().from, planned.legs[k].from);
      EXPECT_EQ(again.depart_time, planned.legs[k].depart);
      EXPECT_LE(again.arrival_time, planned.arrival_time * (1.0 + 1e-9)) << "from leg " << k;
    }
  }
}

TEST(Replan, FromAPointOfTheRouteAtItsTimeIsNeverSlowerThroughTheCli) {
  {
    const PlanResult& planned = plans().paper;
    const Leg& leg = planned.legs[planned.legs.size() / 2];
    const auto run = run_cli({"plan", "--refine", "off", paper_mission, "--from", exact(leg.from.x) + "," + exact(leg.from.y), "--at",
                              exact(leg.depart), "--json", "-q"});
    ASSERT_EQ(run.code, 0) << describe(run);
    const json j = parse_json(run);
    EXPECT_EQ(j.at("depart_time").get<double>(), leg.depart);
    EXPECT_EQ(j.at("legs")[0].at("from"), json::array({leg.from.x, leg.from.y}));
    EXPECT_LE(j.at("arrival_time").get<double>(), planned.arrival_time * (1.0 + 1e-9));
  }
  {
    // Geodetic: --from LON,LAT (17 digits: the frame point comes back within
    // 1e-9 m, and snaps to the vertex) --at ISO UTC (microseconds: the departure
    // comes back within 1e-6 s; a later arrival by that much is far below 1e-9 relative).
    const PlanResult& planned = plans().lofoten_result;
    const Mission& m = plans().lofoten_planner->mission();
    const LocalFrame frame(m.geodetic->origin.lon, m.geodetic->origin.lat);
    const Leg& leg = planned.legs[planned.legs.size() / 2];
    const GeoPoint g = frame.to_geo(leg.from);
    const std::string at = auvplan::format_iso8601_utc(m.geodetic->start_epoch + leg.depart, 6);
    const auto run = run_cli({"plan", "--refine", "off", plans().lofoten, "--from", exact(g.lon) + "," + exact(g.lat), "--at", at, "--json", "-q"});
    ASSERT_EQ(run.code, 0) << describe(run);
    const json j = parse_json(run);
    EXPECT_NEAR(j.at("depart_time").get<double>(), leg.depart, 1e-6);
    EXPECT_NEAR(j.at("legs")[0].at("from")[0].get<double>(), g.lon, 1e-12);
    EXPECT_NEAR(j.at("legs")[0].at("from")[1].get<double>(), g.lat, 1e-12);
    EXPECT_LE(j.at("arrival_time").get<double>(), planned.arrival_time * (1.0 + 1e-9));
    std::printf("lofoten: planned arrival %.6f s, replanned from leg %zu at %s: %.6f s\n", planned.arrival_time,
                planned.legs.size() / 2, at.c_str(), j.at("arrival_time").get<double>());
  }
}

// ================================ bad route files ================================

TEST(BadRoutes, EmptyAndMalformedFilesExitTwoWithTheLine) {
  const Scratch dir("bad_routes");
  const Scratch out("bad_routes_out");
  const auto expect_rejected = [&](const std::string& route, const std::vector<std::string>& parts) {
    const auto run = run_cli({"evaluate", plans().lofoten, route, "--json", "-o", out.file("r.xml")});
    EXPECT_EQ(run.code, 2) << describe(run);
    EXPECT_TRUE(contains(run.err, route)) << run.err;
    for (const std::string& p : parts) EXPECT_TRUE(contains(run.err, p)) << "'" << p << "' not in: " << run.err;
    EXPECT_TRUE(run.out.empty());
    EXPECT_TRUE(out.entries().empty());
  };
  {
    SCOPED_TRACE("empty");
    write_text(dir.file("empty.csv"), "");
    expect_rejected(dir.file("empty.csv"), {"line 1", "empty"});
    write_text(dir.file("blank.ma"), "\n\n  \n");
    expect_rejected(dir.file("blank.ma"), {"line 1", "empty"});
  }
  {
    SCOPED_TRACE("malformed .ma");
    // A goto_list whose second waypoint line has one coordinate (line 12).
    const std::string ma = dir.file("goto_l10.ma");
    write_text(ma,
               "behavior_name=goto_list\n"                            // 1
               "# auvplan start: 1430.0000 6730.0000\n"               // 2
               "<start:b_arg>\n"                                      // 3
               "    b_arg: num_legs_to_run(nodim) -2\n"               // 4
               "    b_arg: start_when(enum) 0\n"                      // 5
               "    b_arg: list_stop_when(enum) 7\n"                  // 6
               "    b_arg: initial_wpt(enum) -2\n"                    // 7
               "    b_arg: num_waypoints(nodim) 2\n"                  // 8
               "<end:b_arg>\n"                                        // 9
               "<start:waypoints>\n"                                  // 10
               "1431.0000 6728.0000\n"                                // 11
               "1448.0000\n"                                          // 12
               "<end:waypoints>\n");                                  // 13
    expect_rejected(ma, {"line 12", "malformed waypoint line"});
    // Minutes of 60 or more are not a Slocum coordinate.
    write_text(ma,
               "behavior_name=goto_list\n<start:b_arg>\nb_arg: num_waypoints(nodim) 1\n<end:b_arg>\n"
               "<start:waypoints>\n1431.0000 6767.0000\n<end:waypoints>\n");
    expect_rejected(ma, {"line 6", "6767.0000"});
  }
  {
    SCOPED_TRACE("malformed csv");
    write_text(dir.file("bad.csv"), "lon,lat\n14.5,67.5\n14.6,north\n14.8,67.25\n");
    expect_rejected(dir.file("bad.csv"), {"line 3", "north"});
  }
}

namespace {

// "lon,lat" lines of the Lofoten mission's start, one planned vertex, `extra`, its goal.
std::string lofoten_csv(const std::string& extra) {
  const Mission& m = plans().lofoten_planner->mission();
  const LocalFrame frame(m.geodetic->origin.lon, m.geodetic->origin.lat);
  const PlanResult& r = plans().lofoten_result;
  const GeoPoint middle = frame.to_geo(r.legs[r.legs.size() / 2].from);
  return "lon,lat\n" + exact(m.geodetic->start.lon) + "," + exact(m.geodetic->start.lat) + "\n" + exact(middle.lon) +
         "," + exact(middle.lat) + "\n" + extra + "\n" + exact(m.geodetic->goal.lon) + "," + exact(m.geodetic->goal.lat) +
         "\n";
}

// A land point of the Lofoten mission's region (a 0.05 degree lattice).
std::optional<GeoPoint> lofoten_land_point() {
  const Planner& planner = *plans().lofoten_planner;
  const auto& g = *planner.mission().geodetic;
  const LocalFrame frame(g.origin.lon, g.origin.lat);
  for (double lat = g.lat_min + 0.05; lat < g.lat_max; lat += 0.05) {
    for (double lon = g.lon_min + 0.05; lon < g.lon_max; lon += 0.05) {
      const Vec2 p = frame.to_frame({lon, lat});
      if (!planner.field().is_water(p.x, p.y)) return GeoPoint{lon, lat};
    }
  }
  return std::nullopt;
}

}  // namespace

// A waypoint far outside the region (line 4 of the CSV) is rejected with exit 2,
// naming the file and the waypoint (its number in the route).
TEST(BadRoutes, WaypointOutsideTheRegionExitsTwo) {
  const Scratch dir("outside");
  const std::string csv = dir.file("far.csv");
  write_text(csv, lofoten_csv("5.0,60.0"));
  const auto run = run_cli({"evaluate", plans().lofoten, csv, "-o", dir.file("r.xml")});
  EXPECT_EQ(run.code, 2) << describe(run);
  EXPECT_TRUE(contains(run.err, csv)) << run.err;
  EXPECT_TRUE(contains(run.err, "waypoint 3")) << run.err;
  EXPECT_TRUE(contains(run.err, "outside the mission region")) << run.err;
  EXPECT_FALSE(fs::exists(dir.file("r.xml")));
  // On land, inside the region.
  const std::optional<GeoPoint> land_point = lofoten_land_point();
  ASSERT_TRUE(land_point.has_value());
  write_text(csv, lofoten_csv(exact(land_point->lon) + "," + exact(land_point->lat)));
  const auto land = run_cli({"evaluate", plans().lofoten, csv});
  EXPECT_EQ(land.code, 2) << describe(land);
  EXPECT_TRUE(contains(land.err, "waypoint 3")) << land.err;
  EXPECT_TRUE(contains(land.err, "on land")) << land.err;
}

// docs/cli.md: "A route file that is empty, malformed, or has a waypoint outside
// the region or on land exits 2 with the file and line."
// Regression: the message once named only the waypoint's number ("waypoint 3"),
// not its line in the file (line 4 here): Planner::evaluate checks the region
// after read_route has dropped the lines (src/core/planner.cpp, apps/auvplan.cpp
// run_evaluate).
TEST(BadRoutes, WaypointOutsideTheRegionNamesItsLine) {
  const Scratch dir("outside_line");
  const std::string csv = dir.file("far.csv");
  write_text(csv, lofoten_csv("5.0,60.0"));
  const auto run = run_cli({"evaluate", plans().lofoten, csv});
  EXPECT_EQ(run.code, 2) << describe(run);
  EXPECT_TRUE(contains(run.err, "line 4")) << run.err;
}

// ================================ export -> evaluate ================================

// plan --export goto:DIR/ --export kml:DIR/r.kml, then evaluate MISSION
// DIR/goto_l10.ma. The goto waypoints are the route's leg ends, the start
// excluded (each file names the point it leaves from in "# auvplan start:"),
// merged where the profile and the bearing stay the same (within 0.5 degrees,
// a dropped point at most 100 m off), written to 1e-4 minutes (0.09 m of
// latitude, 0.04 m of longitude here). So a file flies nearly the planned legs:
//   * where no leg was merged, the waypoints (unrounded) give the planned times
//     bit for bit;
//   * a merged run flies the straight line past its dropped points (cutting the
//     corner: shorter, here 0.17 s faster on the Lofoten mission's legs 7-8);
//   * the rounding moves each point by at most 0.1 m, about +-0.2 s per leg at
//     0.3 m/s over the ground.
// Measured on examples/lofoten-roms.xml: 3.6e-6 relative for the first file (8
// waypoints), 1.8e-6 for the whole route; asserted: 1e-5, not 1e-6.
TEST(ExportRoundTrip, GotoFilesEvaluateToThePlannedTimes) {
  const Scratch dir("export");
  const std::string result = dir.file("r.xml");
  const auto plan = run_cli({"plan", "--refine", "off", plans().lofoten, "-o", result, "--export", "goto:" + dir.folder(), "--export",
                             "kml:" + dir.file("r.kml"), "--json", "-q"});
  ASSERT_EQ(plan.code, 0) << describe(plan);
  const json planned = parse_json(plan);
  ASSERT_TRUE(fs::exists(dir.file("goto_l10.ma")));
  ASSERT_TRUE(fs::exists(dir.file("r.kml")));
  EXPECT_TRUE(contains(auvplan::testing::read_text(dir.file("r.kml")), "<kml"));

  const PlanResult r = auvplan::read_result_xml(result);
  ASSERT_EQ(r.arrival_time, planned.at("arrival_time").get<double>());
  const std::vector<auvplan::GotoWaypoint> waypoints = auvplan::goto_waypoints(r);
  ASSERT_FALSE(waypoints.empty());
  const std::size_t per_file = 8;  // the default --max-waypoints
  const std::size_t files = (waypoints.size() + per_file - 1) / per_file;
  for (std::size_t f = 0; f < files; ++f) {
    EXPECT_TRUE(fs::exists(dir.file("goto_l" + std::to_string(10 + f) + ".ma"))) << f;
  }
  EXPECT_FALSE(fs::exists(dir.file("goto_l" + std::to_string(10 + files) + ".ma")));

  // The waypoints unrounded: the planned times up to the first merged run.
  const Planner& planner = *plans().lofoten_planner;
  std::vector<Vec2> unrounded{r.legs.front().from};
  for (const auto& w : waypoints) unrounded.push_back(w.frame_position);
  {
    const PlanResult e = planner.evaluate(unrounded);
    ASSERT_EQ(e.status, SearchStatus::ok);
    for (std::size_t i = 0; i < waypoints.size() && waypoints[i].first_leg == waypoints[i].last_leg; ++i) {
      EXPECT_EQ(e.legs[i].arrive, waypoints[i].arrive) << "waypoint " << i + 1;
    }
    EXPECT_LE(std::abs(e.arrival_time - r.arrival_time), 1e-5 * r.arrival_time);
  }

  const Mission& m = planner.mission();
  const LocalFrame frame(m.geodetic->origin.lon, m.geodetic->origin.lat);
  const auto relative = [](double a, double b) { return std::abs(a - b) / b; };
  // The first file: its arrival is the plan's at its last waypoint.
  {
    const std::string ma = dir.file("goto_l10.ma");
    const auvplan::RouteWaypoints read = auvplan::read_route(ma);
    EXPECT_TRUE(read.includes_start);
    const std::vector<Vec2> points = auvplan::route_frame_positions(read, &frame);
    const std::size_t count = std::min(per_file, waypoints.size());
    ASSERT_EQ(points.size(), count + 1);
    for (std::size_t i = 0; i < points.size(); ++i) EXPECT_LE(norm(points[i] - unrounded[i]), 0.1) << i;
    const auto run = run_cli({"evaluate", plans().lofoten, ma, "--json"});
    ASSERT_EQ(run.code, 0) << describe(run);
    const json j = parse_json(run);
    ASSERT_EQ(j.at("legs").size(), count);
    const double got = j.at("arrival_time").get<double>();
    const double want = waypoints[count - 1].arrive;
    std::printf("goto_l10.ma: %zu waypoints, arrival %.6f s, planned %.6f s (%.2e relative)\n", count, got, want,
                relative(got, want));
    EXPECT_LE(relative(got, want), 1e-5);
    EXPECT_EQ(got, planner.evaluate(points).arrival_time);  // the CLI flies what read_route gives
  }
  // The whole route in one file (export RESULT goto:DIR2/ --max-waypoints 100): the plan's arrival.
  {
    const Scratch whole("export_whole");
    const auto exported = run_cli({"export", result, "goto:" + whole.folder(), "--max-waypoints", "100"});
    ASSERT_EQ(exported.code, 0) << describe(exported);
    ASSERT_EQ(whole.entries(), std::vector<std::string>{"goto_l10.ma"});
    const auto run = run_cli({"evaluate", plans().lofoten, whole.file("goto_l10.ma"), "--json"});
    ASSERT_EQ(run.code, 0) << describe(run);
    const json j = parse_json(run);
    EXPECT_EQ(j.at("legs").size(), waypoints.size());
    const double got = j.at("arrival_time").get<double>();
    const double want = r.arrival_time;
    std::printf("whole route: %zu waypoints for %zu legs, arrival %.6f s, planned %.6f s (%.2e relative)\n",
                waypoints.size(), r.legs.size(), got, want, relative(got, want));
    EXPECT_LE(relative(got, want), 1e-5);

    // Without its start line the mission's start is put in front: the same route
    // (the start, 13 deg 27' E 66 deg 57' N, is a whole Slocum coordinate).
    std::ifstream in(whole.file("goto_l10.ma"));
    std::string text, line;
    while (std::getline(in, line)) {
      if (line.rfind("# auvplan start:", 0) != 0) text += line + "\n";
    }
    write_text(whole.file("goto_l20.ma"), text);
    EXPECT_FALSE(auvplan::read_route(whole.file("goto_l20.ma")).includes_start);
    const auto prepended = run_cli({"evaluate", plans().lofoten, whole.file("goto_l20.ma"), "--json"});
    ASSERT_EQ(prepended.code, 0) << describe(prepended);
    const json p = parse_json(prepended);
    EXPECT_EQ(p.at("legs").size(), waypoints.size());
    EXPECT_NEAR(p.at("legs")[0].at("from")[0].get<double>(), m.geodetic->start.lon, 1e-9);
    EXPECT_NEAR(p.at("legs")[0].at("from")[1].get<double>(), m.geodetic->start.lat, 1e-9);
    EXPECT_LE(relative(p.at("arrival_time").get<double>(), want), 1e-5);
  }
}

// Regression (found by fuzz_route_geojson): a member of the wrong JSON type where
// the reader looks for a string ("type" of a geometry, the crs "name", the
// "frame" property) escaped as nlohmann's type_error and aborted the tool.
TEST(BadRoutes, GeoJsonMembersOfTheWrongTypeAreInputErrors) {
  const auto rejected = [](const std::string& text) {
    try {
      (void)auvplan::parse_route(text, "wrong_type.geojson");
    } catch (const auvplan::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(contains(rejected(R"({"type":"Feature","geometry":{"type":5}})"), "not a LineString"));
  EXPECT_TRUE(contains(rejected(R"({"type":"FeatureCollection","features":[{"geometry":{"type":[1]}}]})"),
                       "no Feature with a LineString"));
  // Wrong-typed optional members are ignored: the route reads as geodetic.
  const std::string line = R"("geometry":{"type":"LineString","coordinates":[[14.5,67.5],[14.6,67.6]]})";
  const auvplan::RouteWaypoints crs = auvplan::parse_route(
      R"({"type":"FeatureCollection","crs":{"properties":{"name":7}},"features":[{"type":"Feature",)" + line + "}]}",
      "crs.geojson");
  EXPECT_TRUE(crs.geodetic);
  const auvplan::RouteWaypoints frame =
      auvplan::parse_route(R"({"type":"Feature","properties":{"frame":true},)" + line + "}", "frame.geojson");
  EXPECT_TRUE(frame.geodetic);
  EXPECT_EQ(frame.size(), 2u);
}
