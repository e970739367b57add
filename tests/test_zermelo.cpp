// Zermelo's navigation problem in a steady linear shear: the exact time-optimal
// travel time, derived here in closed form and checked against a direct ODE
// shooting integration, is a lower bound on the planner's time, and the planner
// approaches it as the grid gets finer and the sectors more.
//
// Problem. Current u = s*y, v = 0 (model linear_shear, shear s > 0); the vehicle
// moves at constant speed V through the water with heading theta (measured from
// +x, counter-clockwise); minimise the time T from (0, 0) to (L, 0):
//   x' = V cos(theta) + s y,   y' = V sin(theta).
//
// Derivation. H = 1 + lx (V cos(theta) + s y) + ly V sin(theta).
//   dH/dtheta = 0           =>  ly / lx = tan(theta);
//   lx' = -dH/dx = 0        =>  lx constant;
//   ly' = -dH/dy = -s lx    =>  tan(theta(t)) = tan(theta0) - s t,
// which is Zermelo's equation d(theta)/dt = -s cos^2(theta): the heading turns
// monotonically (clockwise for s > 0), so theta can replace t as the variable,
// dt = -d(theta) / (s cos^2(theta)), and the time from theta0 to theta_f is
//   T = (tan(theta0) - tan(theta_f)) / s.
// H = 0 (free final time) with ly = lx tan(theta) gives V sec(theta) + s y = const,
// and y(0) = 0 fixes the constant:
//   y(theta) = (V/s) (sec(theta0) - sec(theta)).
// Then dx/d(theta) = -(V cos(theta) + s y) / (s cos^2(theta))
//                  = -(V/s) (sec(theta) + sec(theta0) sec^2(theta) - sec^3(theta)),
// and with the integrals of sec, sec^2 and sec^3,
//   x(theta) = (V/s) (F(theta0) - F(theta)),
//   F(theta) = 1/2 ln(sec(theta) + tan(theta)) + sec(theta0) tan(theta) - 1/2 sec(theta) tan(theta).
// The target y = 0 needs sec(theta_f) = sec(theta0), so theta_f = -theta0 (the path
// bulges north, into the favourable current), and since F - sec(theta0) tan is odd,
//   L = (V/s) (sec(theta0) tan(theta0) + ln(sec(theta0) + tan(theta0))),
//   T = 2 tan(theta0) / s,     y_max = (V/s) (sec(theta0) - 1)  (at theta = 0).
// L(theta0) increases from 0 to infinity on (0, pi/2), so a 1-D bisection finds theta0.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/traverse.hpp"

namespace {

using auvplan::Mission;
using auvplan::PlanResult;
using auvplan::Planner;
using auvplan::SearchAlgorithm;
using auvplan::SearchStatus;
using auvplan::Vec2;

// The test case: strong enough shear that the optimal path bends a lot (the
// optimum is ~25 % faster than the straight line and reaches y ~ 0.83).
constexpr double shear = 1.0;
constexpr double speed = 1.0;
constexpr double target_x = 4.0;

double sec(double a) { return 1.0 / std::cos(a); }

/// L(theta0) of the closed form.
double closed_form_range(double theta0, double s, double V) {
  return (V / s) * (sec(theta0) * std::tan(theta0) + std::log(sec(theta0) + std::tan(theta0)));
}

/// theta0 with L(theta0) = L, by bisection on (0, pi/2).
double closed_form_theta0(double L, double s, double V) {
  double lo = 0.0;
  double hi = std::numbers::pi / 2.0 - 1e-12;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (closed_form_range(mid, s, V) < L ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct ClosedForm {
  double theta0;
  double time;
  double y_max;
};

ClosedForm zermelo_optimum(double L, double s, double V) {
  const double theta0 = closed_form_theta0(L, s, V);
  return {theta0, 2.0 * std::tan(theta0) / s, (V / s) * (sec(theta0) - 1.0)};
}

// The state equations with the optimal heading law: (x, y, theta).
using State = std::array<double, 3>;

State rhs(const State& q, double s, double V) {
  const double c = std::cos(q[2]);
  return {V * c + s * q[1], V * std::sin(q[2]), -s * c * c};
}

State rk4_step(const State& q, double h, double s, double V) {
  const auto axpy = [](const State& a, double k, const State& b) {
    return State{a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]};
  };
  const State k1 = rhs(q, s, V);
  const State k2 = rhs(axpy(q, 0.5 * h, k1), s, V);
  const State k3 = rhs(axpy(q, 0.5 * h, k2), s, V);
  const State k4 = rhs(axpy(q, h, k3), s, V);
  State out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = q[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
  return out;
}

/// Integrates from (0, 0, theta0) for a time T with n RK4 steps.
State integrate_for(double theta0, double T, int n, double s, double V) {
  State q{0.0, 0.0, theta0};
  const double h = T / n;
  for (int i = 0; i < n; ++i) q = rk4_step(q, h, s, V);
  return q;
}

struct Crossing {
  double x;
  double t;
};

/// Shooting: integrates from (0, 0, theta0) until y returns to 0 (from above) and
/// reports where and when; the last step is shortened by bisection to land on y = 0.
Crossing shoot(double theta0, double s, double V, double dt) {
  State q{0.0, 0.0, theta0};
  double t = 0.0;
  for (int i = 0; i < 10'000'000; ++i) {
    const State next = rk4_step(q, dt, s, V);
    if (i > 0 && next[1] < 0.0) {
      double lo = 0.0;
      double hi = dt;
      for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        (rk4_step(q, mid, s, V)[1] > 0.0 ? lo : hi) = mid;
      }
      const double h = 0.5 * (lo + hi);
      return {rk4_step(q, h, s, V)[0], t + h};
    }
    q = next;
    t += dt;
  }
  return {std::nan(""), std::nan("")};
}

TEST(ZermeloClosedForm, AgreesWithDirectOdeIntegrationAndShooting) {
  const ClosedForm opt = zermelo_optimum(target_x, shear, speed);
  EXPECT_NEAR(closed_form_range(opt.theta0, shear, speed), target_x, 1e-13);
  EXPECT_GT(opt.theta0, 0.5);  // the path bends noticeably
  EXPECT_LT(opt.time, target_x / speed);

  // Forward integration of the state and Zermelo's equation for the closed-form T
  // lands on the target, with the final heading -theta0.
  const State end = integrate_for(opt.theta0, opt.time, 20000, shear, speed);
  EXPECT_NEAR(end[0], target_x, 1e-10);
  EXPECT_NEAR(end[1], 0.0, 1e-10);
  EXPECT_NEAR(end[2], -opt.theta0, 1e-10);
  // The heading law tan(theta) = tan(theta0) - s t and y(theta), x(theta) on the way.
  for (double f : {0.1, 0.3, 0.5, 0.77}) {
    const State q = integrate_for(opt.theta0, f * opt.time, 20000, shear, speed);
    const double theta = q[2];
    EXPECT_NEAR(std::tan(theta), std::tan(opt.theta0) - shear * f * opt.time, 1e-10);
    EXPECT_NEAR(q[1], (speed / shear) * (sec(opt.theta0) - sec(theta)), 1e-10);
    const auto F = [&](double a) {
      return 0.5 * std::log(sec(a) + std::tan(a)) + sec(opt.theta0) * std::tan(a) - 0.5 * sec(a) * std::tan(a);
    };
    EXPECT_NEAR(q[0], (speed / shear) * (F(opt.theta0) - F(theta)), 1e-10);
  }
  // The peak of the path.
  const State mid = integrate_for(opt.theta0, 0.5 * opt.time, 20000, shear, speed);
  EXPECT_NEAR(mid[1], opt.y_max, 1e-10);
  EXPECT_NEAR(mid[2], 0.0, 1e-10);

  // Direct shooting, knowing nothing of the closed form: bisect on theta0 until
  // the trajectory returns to y = 0 at x = L.
  double lo = 0.05;
  double hi = 1.5;
  for (int i = 0; i < 60; ++i) {
    const double mid_theta = 0.5 * (lo + hi);
    (shoot(mid_theta, shear, speed, 1e-3).x < target_x ? lo : hi) = mid_theta;
  }
  const double theta_shot = 0.5 * (lo + hi);
  const Crossing hit = shoot(theta_shot, shear, speed, 1e-3);
  EXPECT_NEAR(theta_shot, opt.theta0, 1e-9);
  EXPECT_NEAR(hit.t, opt.time, 1e-9);
  EXPECT_NEAR(hit.x, target_x, 1e-9);

  // And for other ranges and shears.
  for (double s : {0.3, 2.0}) {
    for (double L : {1.0, 7.0}) {
      const ClosedForm o = zermelo_optimum(L, s, speed);
      const State e = integrate_for(o.theta0, o.time, 20000, s, speed);
      EXPECT_NEAR(e[0], L, 1e-8 * L) << "s " << s << " L " << L;
      EXPECT_NEAR(e[1], 0.0, 1e-8 * L) << "s " << s << " L " << L;
    }
  }
}

Mission zermelo_mission(int sectors, double spacing, SearchAlgorithm algorithm) {
  Mission m;
  m.name = "zermelo";
  m.source = "<zermelo>";
  // Room above the optimal path (y_max ~ 0.83) and below it.
  m.region = {0.0, target_x, -1.0, 2.0};
  m.start = {0.0, 0.0};
  m.goal = {target_x, 0.0};
  m.grid = {sectors, spacing};
  m.vehicle.speed = speed;
  m.current.model = "linear_shear";
  m.current.parameters = {{"shear", shear}};
  m.search.algorithm = algorithm;
  m.search.refine = false;  // the graph's convergence (tests/test_refine.cpp refines it)
  return m;
}

TEST(ZermeloClosedForm, IsBelowEveryOtherPathWeTry) {
  const ClosedForm opt = zermelo_optimum(target_x, shear, speed);
  // Straight line: no current on y = 0.
  EXPECT_GT(target_x / speed, opt.time * 1.2);
  // Two-leg polylines through (L/2, h), costed by the planner's own traverser with
  // a very fine integration: never faster than the optimum.
  Mission m = zermelo_mission(1, 0.5, SearchAlgorithm::dijkstra);
  m.integration.max_step = 1e-3;
  const Planner planner(m);
  auvplan::TraverseCounters counters;
  double best = 1e300;
  for (double h = 0.0; h <= 1.6; h += 0.05) {
    const Vec2 a{0.0, 0.0};
    const Vec2 b{target_x / 2.0, h};
    const Vec2 c{target_x, 0.0};
    const double t1 = planner.traverser().travel_time(a, b, 0.0, 0, counters);
    const double t2 = planner.traverser().travel_time(b, c, t1, 0, counters);
    best = std::min(best, t1 + t2);
    EXPECT_GT(t1 + t2, opt.time) << "h " << h;
  }
  // The best polyline is close-ish (a bent path helps a lot), but not better.
  EXPECT_LT(best, 1.1 * opt.time);
}

struct Sample {
  int sectors;
  double spacing;
  double dijkstra;
  double astar;
  double gap;  // (planner - optimum) / optimum
};

TEST(ZermeloPlanner, NeverBeatsTheOptimumAndConvergesWithSectorsAndSpacing) {
  const ClosedForm opt = zermelo_optimum(target_x, shear, speed);
  std::printf("Zermelo: shear %g, V %g, target (%g, 0): theta0 %.15g rad, T* %.15g, y_max %.6g\n", shear, speed,
              target_x, opt.theta0, opt.time, opt.y_max);
  const std::vector<double> spacings{0.5, 0.25, 0.125, 0.0625, 0.03125};
  std::vector<Sample> samples;
  for (int sectors = 1; sectors <= 4; ++sectors) {
    for (double spacing : spacings) {
      SCOPED_TRACE("sectors " + std::to_string(sectors) + " spacing " + std::to_string(spacing));
      const Planner dijkstra(zermelo_mission(sectors, spacing, SearchAlgorithm::dijkstra));
      const Planner astar(zermelo_mission(sectors, spacing, SearchAlgorithm::astar));
      const PlanResult d = dijkstra.plan();
      const PlanResult a = astar.plan();
      ASSERT_EQ(d.status, SearchStatus::ok);
      ASSERT_EQ(a.status, SearchStatus::ok);
      EXPECT_LE(std::abs(a.travel_time - d.travel_time), 1e-12 * d.travel_time);
      // Never below the optimum (1e-9 relative for the edge integration).
      EXPECT_GE(d.travel_time, opt.time * (1.0 - 1e-9));
      EXPECT_GE(a.travel_time, opt.time * (1.0 - 1e-9));
      EXPECT_EQ(d.legs.front().from, (Vec2{0.0, 0.0}));
      EXPECT_EQ(d.legs.back().to, (Vec2{target_x, 0.0}));
      // Every leg is costed exactly as re-simulated.
      std::vector<Vec2> positions{d.legs.front().from};
      std::vector<int> profiles;
      for (const auvplan::Leg& leg : d.legs) {
        positions.push_back(leg.to);
        profiles.push_back(leg.profile);
      }
      const std::vector<double> times = auvplan::simulate_route(dijkstra.traverser(), positions, profiles, 0.0);
      EXPECT_EQ(times.back(), d.arrival_time);
      const double gap = (d.travel_time - opt.time) / opt.time;
      samples.push_back({sectors, spacing, d.travel_time, a.travel_time, gap});
      std::printf("  sectors %d spacing %-7g dijkstra %.12f astar %.12f gap %.4f %%  (A* expanded %llu of %llu)\n",
                  sectors, spacing, d.travel_time, a.travel_time, 100.0 * gap,
                  static_cast<unsigned long long>(a.stats.nodes_expanded),
                  static_cast<unsigned long long>(d.stats.nodes_expanded));
    }
  }
  const auto gap_of = [&](int sectors, double spacing) {
    for (const Sample& s : samples) {
      if (s.sectors == sectors && s.spacing == spacing) return s.gap;
    }
    ADD_FAILURE() << "no sample";
    return 0.0;
  };
  // The n-sector stencil is a subset of the (n+1)-sector one, so more sectors never
  // hurt; once the grid is fine enough to use the longer offsets (the 4-sector
  // stencil spans 4 spacings, the region only 8 x 6 of the coarsest ones) they
  // strictly help.
  for (double spacing : spacings) {
    SCOPED_TRACE("spacing " + std::to_string(spacing));
    for (int sectors = 1; sectors < 4; ++sectors) {
      EXPECT_GE(gap_of(sectors, spacing), gap_of(sectors + 1, spacing)) << "sectors " << sectors;
      if (spacing <= 0.125) {
        EXPECT_GT(gap_of(sectors, spacing), gap_of(sectors + 1, spacing)) << "sectors " << sectors;
      }
    }
  }
  // Halving the spacing keeps every coarse path (as pairs of collinear fine edges)
  // and adds new ones: the gap shrinks with 2, 3 and 4 sectors. With 1 sector
  // (45 degree steps) it hardly moves: only the integration error differs.
  for (std::size_t k = 0; k + 1 < spacings.size(); ++k) {
    SCOPED_TRACE("spacing " + std::to_string(spacings[k]) + " -> " + std::to_string(spacings[k + 1]));
    for (int sectors : {2, 3, 4}) {
      EXPECT_GT(gap_of(sectors, spacings[k]), gap_of(sectors, spacings[k + 1])) << "sectors " << sectors;
    }
    EXPECT_LE(gap_of(1, spacings[k + 1]), gap_of(1, spacings[k]) + 1e-7);
  }
  // 1 sector stays far off however fine the grid; the finest 4-sector grid is
  // within a third of a percent.
  EXPECT_GT(gap_of(1, spacings.back()), 0.04);
  EXPECT_LT(gap_of(4, spacings.back()), 0.0035);
}

}  // namespace
