// Route refinement (auvplan/refine.hpp): against closed forms (Zermelo's linear
// shear, a uniform current varying in time), never worse than the graph route
// or the straight line, exact re-simulation of every leg, the constraints of
// the real forecast files, and bit-identical results across executors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "auvplan/auvplan.hpp"
#include "band_swap_field.hpp"
#include "route_checks.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;
using auvplan::testing::check_route_invariants;
using auvplan::testing::source_path;
using auvplan::testing::test_seed;

Mission paper_mission() { return read_mission(source_path("examples/paper-meandering-jet.xml")); }

PlanResult plan(const Mission& m, bool refine) {
  const Planner planner(m);
  PlanRequest request;
  request.refine = refine;
  return planner.plan(request);
}

// Zermelo in u = s y (tests/test_zermelo.cpp derives it): the optimal time
// from (0, 0) to (L, 0) is 2 tan(theta0) / s with
// L = (V/s) (sec(theta0) tan(theta0) + ln(sec(theta0) + tan(theta0))).
double zermelo_time(double L, double s, double V) {
  const auto range = [&](double a) {
    const double sec = 1.0 / std::cos(a);
    return (V / s) * (sec * std::tan(a) + std::log(sec + std::tan(a)));
  };
  double lo = 0.0;
  double hi = std::numbers::pi / 2.0 - 1e-12;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (range(mid) < L ? lo : hi) = mid;
  }
  return 2.0 * std::tan(0.5 * (lo + hi)) / s;
}

Mission zermelo_mission(int sectors, double spacing) {
  Mission m;
  m.name = "zermelo";
  m.source = "<zermelo>";
  m.region = {0.0, 4.0, -1.0, 2.0};
  m.start = {0.0, 0.0};
  m.goal = {4.0, 0.0};
  m.grid = {sectors, spacing};
  m.vehicle.speed = 1.0;
  m.current.model = "linear_shear";
  m.current.parameters = {{"shear", 1.0}};
  return m;
}

TEST(RefineZermelo, ApproachesTheClosedFormFromAboveOnFineAndCoarseGrids) {
  const double optimum = zermelo_time(4.0, 1.0, 1.0);
  for (double spacing : {0.03125, 0.125, 0.5}) {
    SCOPED_TRACE("spacing " + std::to_string(spacing));
    const Mission m = zermelo_mission(4, spacing);
    const Planner planner(m);
    const PlanResult graph = plan(m, false);
    const PlanResult refined = planner.plan();
    ASSERT_EQ(refined.status, SearchStatus::ok);
    check_route_invariants(planner, refined);
    EXPECT_EQ(refined.graph_travel_time, graph.travel_time);
    EXPECT_GT(refined.stats.refine_evaluations, 0u);
    // Never below the optimum (the edge integration is good to ~1e-9), never above the graph.
    EXPECT_GE(refined.travel_time, optimum * (1.0 - 1e-9));
    EXPECT_LE(refined.travel_time, graph.travel_time);
    const double gap = (refined.travel_time - optimum) / optimum;
    std::printf("  Zermelo spacing %-8g graph gap %.4f %%, refined gap %.5f %% (%llu edges)\n", spacing,
                100.0 * (graph.travel_time - optimum) / optimum, 100.0 * gap,
                static_cast<unsigned long long>(refined.stats.refine_evaluations));
    // The coarsest grid's search expands few nodes, and the refinement's budget is small.
    EXPECT_LT(gap, spacing < 0.5 ? 1e-3 : 5e-3);
  }
}

// A spatially uniform current u(t) = u0 + A cos(w t), v = 0: the reachable set
// at time T is the disc of radius V T around start + (X(T), 0), X(T) = u0 T +
// (A / w) sin(w T), so the optimal time is the least T with
// |goal - start - (X(T), 0)| = V T (a constant heading through the water).
TEST(RefineUniformCurrent, ApproachesTheClosedFormFromAbove) {
  const double u0 = 0.3;
  const double amplitude = 0.4;
  const double omega = 1.0;
  const double V = 1.0;
  const Vec2 goal{4.0, 1.5};
  const auto miss = [&](double T) {
    const double X = u0 * T + amplitude / omega * std::sin(omega * T);
    return std::hypot(goal.x - X, goal.y) - V * T;
  };
  double lo = 0.0;
  double hi = 1.0;
  while (miss(hi) > 0.0) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (miss(mid) > 0.0 ? lo : hi) = mid;
  }
  const double optimum = 0.5 * (lo + hi);

  Mission m = zermelo_mission(2, 0.5);
  m.name = "uniform";
  m.region = {-1.0, 5.0, -1.0, 3.0};
  m.goal = goal;
  m.current.model = "uniform";
  m.current.parameters = {{"u", u0}, {"amplitude_u", amplitude}, {"omega", omega}};
  const Planner planner(m);
  const PlanResult graph = plan(m, false);
  const PlanResult refined = planner.plan();
  ASSERT_EQ(refined.status, SearchStatus::ok);
  check_route_invariants(planner, refined);
  EXPECT_GE(refined.travel_time, optimum * (1.0 - 1e-9));
  EXPECT_LE(refined.travel_time, graph.travel_time);
  std::printf("  uniform u(t): T* %.9f, graph %.9f, refined %.9f\n", optimum, graph.travel_time, refined.travel_time);
  EXPECT_LT((refined.travel_time - optimum) / optimum, 1e-3);
  // Refinement closes most of the graph's gap.
  EXPECT_LT(refined.travel_time - optimum, 0.2 * (graph.travel_time - optimum));
}

TEST(RefinePaperMission, BeatsTheGraphRouteAndStaysAboveTheContinuousOptimum) {
  const Mission m = paper_mission();
  const Planner planner(m);
  const PlanResult graph = plan(m, false);
  const PlanResult refined = planner.plan();
  ASSERT_EQ(refined.status, SearchStatus::ok);
  check_route_invariants(planner, refined);
  // --refine off is the graph route; the refined one is faster, never below the
  // continuous optimum of the problem (7.85945, a level-set solution good to ~2e-6).
  EXPECT_EQ(graph.stats.refine_evaluations, 0u);
  EXPECT_EQ(graph.graph_travel_time, graph.travel_time);
  EXPECT_EQ(refined.graph_travel_time, graph.travel_time);
  EXPECT_LT(refined.travel_time, graph.travel_time);
  EXPECT_GT(refined.travel_time, 7.85945 * (1.0 - 1e-5));
  std::printf("  paper mission: graph %.9f, refined %.9f (%zu legs, %llu edges, %.3f s)\n", graph.travel_time,
              refined.travel_time, refined.legs.size(),
              static_cast<unsigned long long>(refined.stats.refine_evaluations), refined.stats.refine_seconds);
  // The search's own counters are those of the unrefined plan.
  EXPECT_EQ(refined.stats.nodes_expanded, graph.stats.nodes_expanded);
  EXPECT_EQ(refined.stats.profile_evaluations, graph.stats.profile_evaluations);
}

TEST(RefinePaperMission, RefineOffIsTheGraphSearchBitForBit) {
  Mission m = paper_mission();
  m.search.refine = false;
  const Planner planner(m);
  const PlanResult off = planner.plan();
  ASSERT_EQ(off.status, SearchStatus::ok);
  EXPECT_EQ(off.travel_time, 8.077024456467045);  // the graph optimum (docs/file-formats.md)
  EXPECT_EQ(off.legs.size(), 14u);
  EXPECT_EQ(off.stats.refine_seconds, 0.0);
  // The request's choice wins over the mission's.
  PlanRequest on;
  on.refine = true;
  EXPECT_LT(planner.plan(on).travel_time, off.travel_time);
}

// More effort never gives a worse route: a larger budget only continues the
// same sequence of accepted moves. And fly_route is the traverser's re-simulation.
TEST(RefineRoute, MoreBudgetIsNeverWorseAndFlyRouteReSimulates) {
  Mission m = paper_mission();
  m.search.refine = false;
  const Planner planner(m);
  const PlanResult graph = planner.plan();
  ASSERT_EQ(graph.status, SearchStatus::ok);
  auto executor = make_local_executor(planner.traverser(), ExecutorConfig{});
  const std::vector<Vec2> points = route_positions(graph);
  const RoutePlan flown = fly_route(points, graph.depart_time, *executor);
  ASSERT_TRUE(flown.feasible());
  for (std::size_t i = 0; i < graph.legs.size(); ++i) {
    EXPECT_EQ(flown.times[i + 1], graph.legs[i].arrive) << i;
    EXPECT_EQ(flown.profiles[i], graph.legs[i].profile) << i;
  }
  const WaypointCheck inside = [&](Vec2 p) { return m.region.contains(p); };
  RefineSettings settings;
  settings.leg_length = 10.0 / 64.0;
  double previous = flown.arrival();
  for (std::uint64_t budget : {200u, 500u, 1000u, 2000u, 4000u}) {
    settings.max_evaluations = budget;
    RefineStats stats;
    const RoutePlan refined = refine_route({&flown, 1}, inside, settings, *executor, &stats);
    ASSERT_TRUE(refined.feasible());
    EXPECT_LE(refined.arrival(), previous) << "budget " << budget;
    previous = refined.arrival();
    // Re-simulated leg by leg on its profiles, the route arrives when it says.
    const std::vector<double> times = simulate_route(planner.traverser(), refined.points, refined.profiles,
                                                     graph.depart_time);
    EXPECT_EQ(times, refined.times) << "budget " << budget;
  }
  EXPECT_LT(previous, flown.arrival());
}

// Replanning from a waypoint of a refined route at its time, with the rest of
// that route passed as a starting route: never slower than flying on.
TEST(RefineReplan, WithTheRestOfTheRouteIsNeverSlower) {
  const Planner planner(paper_mission());
  const PlanResult planned = planner.plan();
  ASSERT_EQ(planned.status, SearchStatus::ok);
  const std::vector<Vec2> points = route_positions(planned);
  for (const std::size_t k : {planned.legs.size() / 3, 2 * planned.legs.size() / 3}) {
    SCOPED_TRACE("from leg " + std::to_string(k));
    PlanRequest request;
    request.start = planned.legs[k].from;
    request.depart_time = planned.legs[k].depart;
    request.routes.emplace_back(points.begin() + static_cast<std::ptrdiff_t>(k), points.end());
    const PlanResult again = planner.plan(request);
    ASSERT_EQ(again.status, SearchStatus::ok);
    EXPECT_EQ(again.legs.front().from, planned.legs[k].from);
    EXPECT_LE(again.arrival_time, planned.arrival_time);
  }
}

// The straight line is a starting route: where it is faster than the graph
// route (a current along it that the coarse grid cannot follow), the refined
// route is no slower than it.
TEST(RefineStraightLine, IsNeverSlowerThanTheFeasibleStraightLine) {
  Mission m = zermelo_mission(1, 1.0);
  m.name = "diagonal";
  m.region = {0.0, 4.0, 0.0, 3.0};
  m.goal = {4.0, 3.0};
  m.current.model = "uniform";
  m.current.parameters = {{"u", 0.6}, {"v", 0.45}};
  const Planner planner(m);
  const PlanResult line = planner.evaluate(straight_line(m));
  ASSERT_EQ(line.status, SearchStatus::ok);
  const PlanResult graph = plan(m, false);
  const PlanResult refined = planner.plan();
  ASSERT_EQ(refined.status, SearchStatus::ok);
  check_route_invariants(planner, refined);
  EXPECT_LE(refined.travel_time, line.travel_time);
  EXPECT_LE(refined.travel_time, graph.travel_time);
}

// In a steady uniform current along the track the straight line is optimal
// (T = L / (V + u)): the sweeps find nothing better, and the waypoints on it
// are dropped where flying the chord is no slower, the times still exact
// re-simulations of the legs that are left.
TEST(RefineCollinear, DropsWaypointsOfAStraightRouteWhereNoSlower) {
  Mission m = zermelo_mission(2, 0.25);
  m.name = "along";
  m.current.model = "uniform";
  m.current.parameters = {{"u", 0.3}};
  const Planner planner(m);
  auto executor = make_local_executor(planner.traverser(), ExecutorConfig{});
  std::vector<Vec2> points;
  for (int i = 0; i <= 16; ++i) points.push_back({0.25 * i, 0.0});
  const RoutePlan line = fly_route(points, 0.0, *executor);
  ASSERT_TRUE(line.feasible());
  EXPECT_NEAR(line.arrival(), 4.0 / 1.3, 1e-9);
  const WaypointCheck inside = [&](Vec2 p) { return m.region.contains(p); };
  RefineSettings settings;
  settings.leg_length = 0.25;
  settings.max_evaluations = 2000;
  const RoutePlan refined = refine_route({&line, 1}, inside, settings, *executor);
  ASSERT_TRUE(refined.feasible());
  EXPECT_LE(refined.arrival(), line.arrival());
  EXPECT_NEAR(refined.arrival(), 4.0 / 1.3, 1e-9);
  EXPECT_LT(refined.points.size(), points.size());
  EXPECT_EQ(refined.points.front(), points.front());
  EXPECT_EQ(refined.points.back(), points.back());
  for (const Vec2 p : refined.points) EXPECT_NEAR(p.y, 0.0, 1e-9);
  EXPECT_EQ(simulate_route(planner.traverser(), refined.points, refined.profiles, 0.0), refined.times);
}

// A random jet mission, small enough to plan many times.
Mission random_mission(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Mission m = paper_mission();
  m.region = {0.0, 3.0 + 2.0 * unit(rng), -1.5 - 1.5 * unit(rng), 1.5 + 1.5 * unit(rng)};
  m.grid.spacing = 0.5 + 0.4 * unit(rng);
  m.grid.sectors = 1 + static_cast<int>(rng() % 3);
  m.start = {m.region.x_min + 0.1 * unit(rng), 0.5 * (unit(rng) - 0.5)};
  m.goal = {m.region.x_max - 0.1 * unit(rng), 0.5 * (unit(rng) - 0.5)};
  m.start_time = 10.0 * unit(rng);
  m.vehicle.speed = 0.4 + 0.6 * unit(rng);
  m.current.parameters = {{"W0", unit(rng)}, {"B0", 0.8 + unit(rng)}};
  m.dive_profiles->n_climb_to_levels = 2;  // 4 profiles: quicker
  m.dive_profiles->n_dive_to_levels = 2;
  return m;
}

TEST(RefineRandomMissions, NeverWorseThanTheGraphRouteOrTheStraightLine) {
  std::mt19937_64 rng(test_seed());
  SCOPED_TRACE("seed " + std::to_string(test_seed()));
  int improved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Mission m = random_mission(rng);
    const Planner planner(m);
    PlanRequest off;
    off.refine = false;
    const PlanResult graph = planner.plan(off);
    const PlanResult refined = planner.plan();
    ASSERT_EQ(refined.status == SearchStatus::ok, graph.status == SearchStatus::ok || refined.status == SearchStatus::ok);
    if (refined.status != SearchStatus::ok) continue;
    check_route_invariants(planner, refined);
    if (graph.status == SearchStatus::ok) {
      EXPECT_LE(refined.travel_time, graph.travel_time);
      EXPECT_EQ(refined.graph_travel_time, graph.travel_time);
      if (refined.travel_time < graph.travel_time) ++improved;
    }
    const PlanResult line = planner.evaluate(straight_line(m));
    if (line.status == SearchStatus::ok) {
      EXPECT_LE(refined.travel_time, line.travel_time);
    }
  }
  EXPECT_GE(improved, 30);
}

// Threads and serial (and MPI: tests/test_mpi.cpp) give the same refined route.
TEST(RefineExecutors, ThreadsGiveTheSerialRouteBitForBit) {
  const Planner planner(paper_mission());
  const PlanResult serial = planner.plan();
  for (ParallelLevel level : {ParallelLevel::profiles, ParallelLevel::expansion}) {
    for (int workers : {2, 3}) {
      SCOPED_TRACE(std::string(to_string(level)) + " x " + std::to_string(workers));
      ExecutorConfig config;
      config.kind = ExecutorKind::threads;
      config.level = level;
      config.workers = workers;
      auto executor = make_local_executor(planner.traverser(), config);
      PlanRequest request;
      request.executor = executor.get();
      const PlanResult r = planner.plan(request);
      ASSERT_EQ(r.legs.size(), serial.legs.size());
      EXPECT_EQ(r.arrival_time, serial.arrival_time);
      EXPECT_EQ(r.stats.refine_evaluations, serial.stats.refine_evaluations);
      for (std::size_t i = 0; i < r.legs.size(); ++i) {
        EXPECT_EQ(r.legs[i].from, serial.legs[i].from) << "leg " << i;
        EXPECT_EQ(r.legs[i].to, serial.legs[i].to) << "leg " << i;
        EXPECT_EQ(r.legs[i].arrive, serial.legs[i].arrive) << "leg " << i;
        EXPECT_EQ(r.legs[i].profile, serial.legs[i].profile) << "leg " << i;
      }
    }
  }
}

// On the real files: every waypoint in the lon/lat region and in the water,
// no leg over land, every band above the bottom margin along its leg.
void check_real_route(const std::string& example) {
  const Planner planner(read_mission(source_path(example)));
  const Mission& m = planner.mission();
  PlanRequest off;
  off.refine = false;
  const PlanResult graph = planner.plan(off);
  const PlanResult refined = planner.plan();
  ASSERT_EQ(refined.status, SearchStatus::ok);
  EXPECT_LE(refined.travel_time, graph.travel_time);
  // Every leg re-simulates to its arrival on its profile (bands may be cut by the bottom).
  const std::vector<Vec2> positions = route_positions(refined);
  std::vector<int> profiles;
  for (const Leg& leg : refined.legs) profiles.push_back(leg.profile);
  const std::vector<double> times = simulate_route(planner.traverser(), positions, profiles, refined.depart_time);
  for (std::size_t i = 0; i < refined.legs.size(); ++i) EXPECT_EQ(times[i + 1], refined.legs[i].arrive) << i;
  EXPECT_EQ(positions.front(), m.start);
  EXPECT_EQ(positions.back(), m.goal);
  std::printf("  %s: graph %.1f s, refined %.1f s (%zu legs)\n", example.c_str(), graph.travel_time,
              refined.travel_time, refined.legs.size());
  const LocalFrame frame(m.geodetic->origin.lon, m.geodetic->origin.lat);
  for (std::size_t i = 0; i < refined.legs.size(); ++i) {
    const Leg& leg = refined.legs[i];
    SCOPED_TRACE("leg " + std::to_string(i));
    EXPECT_TRUE(m.geodetic->contains(frame.to_geo(leg.to)));
    EXPECT_TRUE(planner.field().is_water(leg.to.x, leg.to.y));
    const EdgeEnvironment env = planner.traverser().environment(leg.from, leg.to);
    EXPECT_FALSE(env.crosses_land);
    EXPECT_LE(leg.dive_to, env.min_water_depth - m.vehicle.bottom_margin);
    EXPECT_GE(leg.dive_to - leg.climb_to, m.dive_profiles->z_min_range - 1e-9 * m.dive_profiles->z_max);
  }
}

TEST(RefineRealData, LofotenStaysInTheWaterAndAboveTheBottomMargin) { check_real_route("examples/lofoten-roms.xml"); }

TEST(RefineRealData, ArcticStaysInTheWaterAndAboveTheBottomMargin) { check_real_route("examples/arctic-zlevels.xml"); }

}  // namespace

// rest_of_route: flying on from a point means flying to the end of the leg
// nearest to it, then along the rest, to the goal.
TEST(RestOfRoute, FromTheNearestLegOnToTheGoal) {
  const std::vector<Vec2> route{{0, 0}, {4, 0}, {4, 4}, {8, 4}};
  const Vec2 goal{8, 4};
  // On the second leg, beside it, and on a vertex (the first leg ending there wins).
  EXPECT_EQ(rest_of_route(route, {4, 1.5}, goal, 0.0), (std::vector<Vec2>{{4, 1.5}, {4, 4}, {8, 4}}));
  EXPECT_EQ(rest_of_route(route, {4.3, 2}, goal, 0.0), (std::vector<Vec2>{{4.3, 2}, {4, 4}, {8, 4}}));
  EXPECT_EQ(rest_of_route(route, {4, 0}, goal, 0.0), (std::vector<Vec2>{{4, 0}, {4, 4}, {8, 4}}));
  // Before the start: the whole route.
  EXPECT_EQ(rest_of_route(route, {-1, 0}, goal, 0.0), (std::vector<Vec2>{{-1, 0}, {4, 0}, {4, 4}, {8, 4}}));
  // On the last leg: straight to the goal.
  EXPECT_EQ(rest_of_route(route, {6, 4.2}, goal, 0.0), (std::vector<Vec2>{{6, 4.2}, {8, 4}}));
}

TEST(RestOfRoute, EndsExactlyAtTheGoalOrIsNotARouteToIt) {
  const std::vector<Vec2> route{{0, 0}, {4, 0}, {8.1, 4}};
  // Within the tolerance the last point becomes the goal, bit for bit.
  const std::vector<Vec2> rest = rest_of_route(route, {1, 0}, {8, 4}, 0.25);
  ASSERT_EQ(rest.size(), 3u);
  EXPECT_EQ(rest.back(), (Vec2{8, 4}));
  EXPECT_TRUE(rest_of_route(route, {1, 0}, {8, 4}, 0.05).empty());
  EXPECT_TRUE(rest_of_route(std::vector<Vec2>{{8, 4}}, {1, 0}, {8, 4}, 1.0).empty());
  EXPECT_TRUE(rest_of_route(std::vector<Vec2>{}, {1, 0}, {8, 4}, 1.0).empty());
}

// Replanning with the rest of the route flown on: on a coarse grid whose graph
// route is slower than the route being flown, the new plan keeps up with it.
TEST(RestOfRoute, ReplanningWithItIsNeverSlowerThanFlyingOn) {
  const Planner planner(paper_mission());
  const PlanResult planned = planner.plan();
  ASSERT_EQ(planned.status, SearchStatus::ok);
  const std::vector<Vec2> points = route_positions(planned);
  const Leg& leg = planned.legs[planned.legs.size() / 2];
  // Halfway along a leg, at the time the vehicle is there (the leg's mean pace).
  const Vec2 here = 0.5 * (leg.from + leg.to);
  const double at = 0.5 * (leg.depart + leg.arrive);
  const std::vector<Vec2> rest = rest_of_route(points, here, planner.mission().goal, 0.0);
  ASSERT_GE(rest.size(), 2u);
  EXPECT_EQ(rest[1], leg.to);
  EvaluateOptions flown_options;
  flown_options.depart_time = at;
  const PlanResult flown = planner.evaluate(rest, flown_options);
  ASSERT_EQ(flown.status, SearchStatus::ok);
  PlanRequest request;
  request.start = here;
  request.depart_time = at;
  request.routes.push_back(rest);
  const PlanResult again = planner.plan(request);
  ASSERT_EQ(again.status, SearchStatus::ok);
  EXPECT_LE(again.arrival_time, flown.arrival_time);
}

namespace {

struct BandCase {
  static constexpr double L = 20000.0;  // m
  static constexpr double V = 0.5;      // m/s
  static constexpr double a = 0.1;      // m/s
  std::shared_ptr<const CurrentField> field = std::make_shared<auvplan::testing::BandSwapField>(L / 2, a);
  std::vector<DiveProfile> profiles{{0.0, 200.0}, {0.0, 50.0}};  // deep (0), shallow (1)
  EdgeTraverser traverser{field, profiles, [] {
                            TraverseSettings s;
                            s.vehicle_speed = V;
                            s.max_step = 1000.0;
                            return s;
                          }()};
  std::vector<Vec2> points{{0.0, 0.0}, {L / 2, 0.0}, {L, 0.0}};
  // Changing band at X rides the current all the way; staying on either band
  // rides it half the way.
  static double change_time() { return L / (V + a); }
  static double stay_time() { return 0.5 * L / (V + a) + 0.5 * L / V; }
};

}  // namespace

TEST(BandChanges, ZeroCostIsTheBestProfilePerLeg) {
  const BandCase c;
  TraverseCounters counters;
  const BandChoice b = choose_bands(c.traverser, c.points, 100.0, 0.0, counters);
  ASSERT_TRUE(std::isfinite(b.arrival()));
  EXPECT_EQ(b.profiles, (std::vector<int>{1, 0}));
  EXPECT_EQ(b.changes, 1u);
  EXPECT_NEAR(b.arrival() - 100.0, BandCase::change_time(), 1e-4);  // the traverser's tolerance 1e-8
  EXPECT_EQ(b.depart[1], b.arrive[0]);
  EXPECT_EQ(counters.profile_evaluations, 4u);  // every profile of every leg once
}

TEST(BandChanges, ACheapChangeIsPaidAndADearOneAvoided) {
  // The change saves 0.5 L (1/V - 1/(V + a)) = 3333.3 s: paid below, avoided above.
  const BandCase c;
  const double saving = BandCase::stay_time() - BandCase::change_time();
  for (const double cost : {600.0, saving - 1.0}) {
    SCOPED_TRACE(cost);
    TraverseCounters counters;
    const BandChoice b = choose_bands(c.traverser, c.points, 0.0, cost, counters);
    EXPECT_EQ(b.changes, 1u);
    EXPECT_EQ(b.profiles, (std::vector<int>{1, 0}));
    EXPECT_NEAR(b.arrival(), BandCase::change_time() + cost, 1e-4);
    EXPECT_NEAR(b.depart[1] - b.arrive[0], cost, 1e-9);
  }
  for (const double cost : {saving + 1.0, 1e6}) {
    SCOPED_TRACE(cost);
    TraverseCounters counters;
    const BandChoice b = choose_bands(c.traverser, c.points, 0.0, cost, counters);
    EXPECT_EQ(b.changes, 0u);
    EXPECT_EQ(b.profiles[0], b.profiles[1]);
    EXPECT_NEAR(b.arrival(), BandCase::stay_time(), 1e-4);
    EXPECT_EQ(b.depart[1], b.arrive[0]);
  }
}

TEST(BandChanges, AgreesWithBruteForceOverEveryProfileSequence) {
  // Random legs through the paper's jet with the paper's 20 profiles: the
  // programme's arrival equals the best of all profile sequences flown with
  // the change charged (brute force over 20^3 sequences).
  const Planner planner(paper_mission());
  const EdgeTraverser& t = planner.traverser();
  std::mt19937_64 rng(test_seed());
  std::uniform_real_distribution<double> ux(planner.mission().region.x_min, planner.mission().region.x_max);
  std::uniform_real_distribution<double> uy(planner.mission().region.y_min, planner.mission().region.y_max);
  for (int trial = 0; trial < 2; ++trial) {
    std::vector<Vec2> points;
    for (int k = 0; k < 4; ++k) points.push_back({ux(rng), uy(rng)});
    const double cost = 0.05 * norm(points[1] - points[0]) / t.settings().vehicle_speed;
    TraverseCounters counters;
    const BandChoice b = choose_bands(t, points, 0.0, cost, counters);
    const std::size_t P = t.profile_count();
    double best = infeasible_time;
    for (std::size_t p0 = 0; p0 < P; ++p0) {
      for (std::size_t p1 = 0; p1 < P; ++p1) {
        for (std::size_t p2 = 0; p2 < P; ++p2) {
          const std::size_t seq[3] = {p0, p1, p2};
          double time = 0.0;
          for (std::size_t i = 0; i < 3 && std::isfinite(time); ++i) {
            if (i > 0) {
              const auto x = t.band_on_edge(points[i - 1], points[i], seq[i - 1]);
              const auto y = t.band_on_edge(points[i], points[i + 1], seq[i]);
              if (x && y && (x->climb_to != y->climb_to || x->dive_to != y->dive_to)) time += cost;
            }
            time += t.travel_time(points[i], points[i + 1], time, seq[i], counters);
          }
          best = std::min(best, time);
        }
      }
    }
    SCOPED_TRACE(trial);
    if (!std::isfinite(best)) {
      EXPECT_FALSE(std::isfinite(b.arrival()));
      continue;
    }
    EXPECT_NEAR(b.arrival(), best, 1e-6 * best);
  }
}
