// The paper's mission (section III.B-C): the meandering jet with a wind-driven
// surface layer, 3-sector grid of spacing 0.4, 20 dive profiles, from (0, 0) to
// (10, 0). Checks the route's invariants and the dive behaviour the paper
// describes: against the surface current the vehicle stays below the surface
// layer (it "ascends only until 26.66 m"), with it the vehicle uses the surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/traverse.hpp"
#include "route_checks.hpp"
#include "test_support.hpp"

namespace {

using auvplan::Leg;
using auvplan::Mission;
using auvplan::PlanResult;
using auvplan::Planner;
using auvplan::SearchAlgorithm;
using auvplan::SearchStatus;
using auvplan::Vec2;

// Parameters of the paper (eqs. 2, 5; the mission file uses the defaults).
constexpr double paper_omega = 0.4;
constexpr double paper_d = 2.0;
constexpr double paper_W0 = 0.5;
constexpr double z_surface = 15.0;  // m: the surface layer's depth
constexpr double wind_frequency = paper_d * paper_omega;

// The graph route: its legs follow the grid (tests/test_refine.cpp refines it).
Mission paper_mission() {
  Mission m = auvplan::read_mission(auvplan::testing::source_path("examples/paper-meandering-jet.xml"));
  m.search.refine = false;
  return m;
}

/// W(t) = W0 cos(d omega t), eq. (5).
double wind(double t) { return paper_W0 * std::cos(wind_frequency * t); }

enum class Wind { head, tail, mixed };

/// Head wind when W < 0 on the whole of [t0, t1], tail wind when W > 0 on all of
/// it, mixed when W changes sign (or vanishes) inside. The zeros of W are at
/// d omega t = pi/2 + k pi.
Wind wind_over(double t0, double t1) {
  const double half_period = std::numbers::pi / wind_frequency;
  const double first_zero = 0.5 * half_period;
  // Index of the last zero at or before t0 (or -1 before the first), and of t1.
  const auto zone = [&](double t) { return std::floor((t - first_zero) / half_period); };
  if (zone(t0) != zone(t1)) return Wind::mixed;
  const double mid = 0.5 * (t0 + t1);
  if (wind(t0) == 0.0 || wind(t1) == 0.0) return Wind::mixed;
  return wind(mid) < 0.0 ? Wind::head : Wind::tail;
}

/// The rule for "eastward": a leg along +x exactly (dx > 0, dy == 0). For such a
/// leg the surface current is all along the track, so the ground speed
/// c_par + sqrt(V^2 - c_perp^2) rises with W * (surface weight of the band) and
/// the best band is decided by the sign of W alone.
bool eastward(const Leg& leg) { return leg.to.x > leg.from.x && leg.to.y == leg.from.y; }

/// A looser rule, "mostly east": within atan(1/2) = 26.6 degrees of +x
/// (dx >= 2 |dy|), where the along-track part of the surface current dominates.
/// Checked on the climb-to depth only.
bool mostly_eastward(const Leg& leg) {
  const double dx = leg.to.x - leg.from.x;
  const double dy = leg.to.y - leg.from.y;
  return dx > 0.0 && dx >= 2.0 * std::abs(dy);
}

// The route invariants of tests/route_checks.hpp, plus the serial planner's counters.
void check_paper_route(const Planner& planner, const PlanResult& r) {
  auvplan::testing::check_route_invariants(planner, r);
  EXPECT_EQ(r.stats.profile_evaluations, r.stats.edges_evaluated * r.profiles.size());
}

TEST(PaperMission, MissionAndProfileTable) {
  const Mission m = paper_mission();
  EXPECT_EQ(m.name, "paper-meandering-jet");
  EXPECT_EQ(m.start, (Vec2{0.0, 0.0}));
  EXPECT_EQ(m.goal, (Vec2{10.0, 0.0}));
  EXPECT_EQ(m.grid.sectors, 3);
  EXPECT_EQ(m.grid.spacing, 0.4);
  EXPECT_EQ(m.vehicle.speed, 0.5);
  EXPECT_EQ(m.current.model, "meandering_jet");
  // The paper's parameter set, which this test's W(t) assumes, is the model's default.
  EXPECT_TRUE(m.current.parameters.empty());
  const Planner planner(m);
  const std::vector<auvplan::DiveProfile>& p = planner.profiles();
  ASSERT_EQ(p.size(), 20u);
  // Climb-to levels 0, 13.33, 26.67, 40 m; dive-to levels 200 ... 50 m; amplitude >= 50 m.
  int surface = 0;
  int deep_climb = 0;
  for (const auvplan::DiveProfile& x : p) {
    EXPECT_GE(x.dive_to - x.climb_to, 50.0 - 1e-9);
    if (x.climb_to == 0.0) ++surface;
    if (x.climb_to >= z_surface) ++deep_climb;
  }
  EXPECT_EQ(surface, 6);
  EXPECT_EQ(deep_climb, 9);
  // The first profile clear of the surface layer climbs to 26.67 m (index 11).
  std::size_t first_deep = 0;
  while (p[first_deep].climb_to < z_surface) ++first_deep;
  EXPECT_EQ(first_deep, 11u);
  EXPECT_NEAR(p[first_deep].climb_to, 80.0 / 3.0, 1e-12);
  EXPECT_EQ(p[first_deep].dive_to, 200.0);
}

TEST(PaperMission, RouteFollowsThePapersDiveBehaviour) {
  const Mission m = paper_mission();
  ASSERT_EQ(m.search.algorithm, SearchAlgorithm::astar);
  const Planner planner(m);
  const PlanResult r = planner.plan();
  ASSERT_EQ(r.status, SearchStatus::ok);
  ASSERT_EQ(r.profiles.size(), 20u);
  check_paper_route(planner, r);
  EXPECT_EQ(r.legs.front().from, (Vec2{0.0, 0.0}));
  EXPECT_EQ(r.legs.back().to, (Vec2{10.0, 0.0}));

  int head_east = 0;
  int tail_east = 0;
  int head_mostly_east = 0;
  int tail_mostly_east = 0;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& leg = r.legs[i];
    const Wind w = wind_over(leg.depart, leg.arrive);
    std::printf("  leg %2zu (%5.2f,%5.2f)->(%5.2f,%5.2f) t %7.4f..%7.4f W %+.3f..%+.3f %-5s profile %2d [%6.2f, %6.2f]\n",
                i, leg.from.x, leg.from.y, leg.to.x, leg.to.y, leg.depart, leg.arrive, wind(leg.depart),
                wind(leg.arrive), w == Wind::head ? "head" : w == Wind::tail ? "tail" : "mixed", leg.profile,
                leg.climb_to, leg.dive_to);
    SCOPED_TRACE("leg " + std::to_string(i));
    if (mostly_eastward(leg)) {
      if (w == Wind::head) {
        ++head_mostly_east;
        EXPECT_GE(leg.climb_to, z_surface);
      } else if (w == Wind::tail) {
        ++tail_mostly_east;
        EXPECT_EQ(leg.climb_to, 0.0);
      }
    }
    if (!eastward(leg)) continue;
    if (w == Wind::head) {
      ++head_east;
      // Below the surface layer: every band there has the same (jet-only) current,
      // so the tie goes to the lowest index, climb-to 26.67 m, dive-to 200 m.
      EXPECT_GE(leg.climb_to, z_surface);
      EXPECT_NEAR(leg.climb_to, 80.0 / 3.0, 1e-12);
      EXPECT_EQ(leg.profile, 11);
    } else if (w == Wind::tail) {
      ++tail_east;
      // At the surface, with the shallowest dive-to (the largest share of the band
      // in the surface layer).
      EXPECT_LT(leg.climb_to, z_surface);
      EXPECT_EQ(leg.climb_to, 0.0);
      EXPECT_EQ(leg.dive_to, 50.0);
    }
  }
  std::printf("  arrival %.12f, %zu legs, %d eastward head-wind legs, %d eastward tail-wind legs\n",
              r.arrival_time, r.legs.size(), head_east, tail_east);
  // Both periods occur on the route, on eastward legs.
  EXPECT_GE(head_east, 1);
  EXPECT_GE(tail_east, 1);
  EXPECT_GE(head_mostly_east, head_east);
  EXPECT_GE(tail_mostly_east, tail_east);
}

TEST(PaperMission, DijkstraAndAStarAgree) {
  Mission m = paper_mission();
  m.search.algorithm = SearchAlgorithm::dijkstra;
  const Planner dijkstra(m);
  m.search.algorithm = SearchAlgorithm::astar;
  const Planner astar(m);
  const PlanResult d = dijkstra.plan();
  const PlanResult a = astar.plan();
  check_paper_route(dijkstra, d);
  check_paper_route(astar, a);
  EXPECT_LE(std::abs(a.arrival_time - d.arrival_time), 1e-12 * d.arrival_time);
  EXPECT_LE(a.stats.nodes_expanded, d.stats.nodes_expanded);
  EXPECT_EQ(d.stats.algorithm, "dijkstra");
  EXPECT_EQ(a.stats.algorithm, "astar");
}

}  // namespace
