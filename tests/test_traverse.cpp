// Unit tests of the edge traversal (auvplan::EdgeTraverser): closed-form travel
// times in uniform currents and a linear shear, feasibility, the adaptive
// Dormand-Prince 5(4) integration (error against the tolerance, fifth order at
// a fixed step, the crab limit and near-stall ground speeds, agreement with a
// 10x finer integration on the paper's jet), the arrival cut-off, best-profile
// selection, counters and the reported kinematics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/field.hpp"
#include "auvplan/profiles.hpp"
#include "auvplan/traverse.hpp"
#include "field/analytic_fields.hpp"
#include "route_checks.hpp"
#include "test_support.hpp"

namespace {

using auvplan::BestProfile;
using auvplan::CurrentConfig;
using auvplan::CurrentField;
using auvplan::DiveProfile;
using auvplan::EdgeTraverser;
using auvplan::TraverseCounters;
using auvplan::TraverseSettings;
using auvplan::Vec2;

constexpr double kSpeed = 0.5;          // the paper's vehicle speed through water
constexpr double kPaperSpacing = 0.4;   // the paper's grid spacing: the planner's default max_step
constexpr double kDefaultTolerance = 1e-8;  // IntegrationConfig's default
constexpr double kPi = std::numbers::pi;
constexpr double kInf = auvplan::infeasible_time;

CurrentConfig config(const std::string& model, std::vector<std::pair<std::string, double>> parameters = {}) {
  CurrentConfig c;
  c.model = model;
  c.parameters = std::move(parameters);
  return c;
}

std::shared_ptr<const CurrentField> uniform(double u, double v, double amplitude_u = 0.0, double omega = 0.0) {
  return auvplan::make_field(config("uniform", {{"u", u}, {"v", v}, {"amplitude_u", amplitude_u}, {"omega", omega}}));
}

std::shared_ptr<const CurrentField> linear_shear(double shear) {
  return auvplan::make_field(config("linear_shear", {{"shear", shear}}));
}

std::shared_ptr<const CurrentField> paper_jet() { return auvplan::make_field(config("meandering_jet")); }

std::vector<DiveProfile> paper_profiles() { return auvplan::make_dive_profiles(auvplan::DiveProfileConfig{}); }

const std::vector<DiveProfile> kOneBand{{0.0, 200.0}};

TraverseSettings settings(double max_step, double tolerance = kDefaultTolerance, double speed = kSpeed) {
  TraverseSettings s;
  s.vehicle_speed = speed;
  s.max_step = max_step;
  s.tolerance = tolerance;
  return s;
}

// The planner's defaults on the paper's mission.
TraverseSettings default_settings() { return settings(kPaperSpacing); }

double relative_difference(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

// Random straight edges of one length in the paper's region, with departure
// times in [0, 10].
struct RandomEdge {
  Vec2 a;
  Vec2 b;
  double t0;
};
class RandomEdges {
 public:
  RandomEdges(std::uint64_t seed, double length) : rng_(seed), length_(length) {}
  RandomEdge next() {
    const Vec2 a{ux_(rng_), uy_(rng_)};
    const double angle = ua_(rng_);
    const Vec2 b{a.x + length_ * std::cos(angle), a.y + length_ * std::sin(angle)};
    return {a, b, ut_(rng_)};
  }

 private:
  std::mt19937_64 rng_;
  double length_;
  std::uniform_real_distribution<double> ux_{0.0, 10.0}, uy_{-4.0, 4.0}, ua_{0.0, 2.0 * kPi}, ut_{0.0, 10.0};
};

std::vector<double> all_times(const EdgeTraverser& tr, Vec2 a, Vec2 b, double t0, TraverseCounters& counters,
                              double cutoff = kInf) {
  std::vector<double> out(tr.profile_count());
  tr.travel_times(a, b, t0, 0, out, counters, cutoff);
  return out;
}

// Travel time and step attempts of one profile with a cut-off.
struct Timed {
  double time;
  std::uint64_t steps;
};
Timed timed(const EdgeTraverser& tr, Vec2 a, Vec2 b, double t0, std::size_t profile, double cutoff = kInf,
            bool bound_cut_offs = false) {
  TraverseCounters counters;
  double out = kInf;
  tr.travel_times(a, b, t0, profile, {&out, 1}, counters, cutoff, bound_cut_offs);
  return {out, counters.integration_steps};
}

// Closed-form time along a straight edge in a steady uniform current c.
double steady_time(Vec2 a, Vec2 b, Vec2 c, double V) {
  const double L = auvplan::norm(b - a);
  const Vec2 e = (1.0 / L) * (b - a);
  const double c_par = auvplan::dot(c, e);
  const double c_perp = auvplan::cross(e, c);
  return L / (c_par + std::sqrt(V * V - c_perp * c_perp));
}

// Exact travel time of an eastward edge of length L in u(t) = u0 + A cos(w t)
// and a constant v, where W = sqrt(V^2 - v^2) is the part of the ground speed
// that crabbing leaves: g(t) = W + u(t), so T is the root of
// (W + u0) T + (A/w) (sin(w (t0 + T)) - sin(w t0)) = L. The left side increases
// strictly in T when W + u0 > |A|, so bisection is safe.
double oscillating_exact_time(double L, double t0, double W, double u0, double A, double w) {
  const auto F = [&](double T) {
    return (W + u0) * T + (A / w) * (std::sin(w * (t0 + T)) - std::sin(w * t0)) - L;
  };
  double lo = 0.0;
  double hi = L / (W + u0 - std::abs(A));
  for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (F(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Composite 5-point Gauss-Legendre quadrature of f over [lo, hi].
template <class F>
double gauss_legendre(const F& f, double lo, double hi, int panels) {
  static constexpr double x[] = {0.0, 0.5384693101056831, -0.5384693101056831, 0.9061798459386640,
                                 -0.9061798459386640};
  static constexpr double w[] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                 0.2369268850561891};
  const double width = (hi - lo) / panels;
  double sum = 0.0;
  for (int i = 0; i < panels; ++i) {
    const double mid = lo + (i + 0.5) * width;
    double panel = 0.0;
    for (int j = 0; j < 5; ++j) panel += w[j] * f(mid + 0.5 * width * x[j]);
    sum += 0.5 * width * panel;
  }
  return sum;
}

// Time to travel L when the ground speed depends on time only, g(t) > 0: the
// root of int_{t0}^{t0 + T} g = L, by bisection on T with the integral
// accumulated panel by panel (panels of at most `resolution` time units).
template <class G>
double time_for_distance(const G& g, double t0, double L, double g_min, double resolution) {
  double lo = 0.0;
  double covered = 0.0;  // int_{t0}^{t0 + lo} g
  double hi = L / g_min;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const int panels = std::max(1, static_cast<int>(std::ceil((mid - lo) / resolution)));
    const double at_mid = covered + gauss_legendre(g, t0 + lo, t0 + mid, panels);
    if (at_mid < L) {
      lo = mid;
      covered = at_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// A depth-independent field that the traverser only knows through the virtual
// interface (it exercises the generic kernel): a steady swirl.
class SwirlField final : public CurrentField {
 public:
  Vec2 velocity(double x, double y, double, double t) const override {
    return {0.2 * std::sin(y + 0.1 * t), 0.15 * std::cos(x)};
  }
  Vec2 band_mean(double x, double y, double z_top, double, double t) const override {
    return velocity(x, y, z_top, t);
  }
  double speed_bound(const auvplan::Region&) const override { return 0.25; }
  auvplan::DepthRange depth_range() const override { return {0.0, 200.0}; }
  std::string model_name() const override { return "swirl"; }
};

// Forwards to another field through the virtual interface only, so the
// traverser uses its generic kernel on a model it also knows statically.
class ForwardingField final : public CurrentField {
 public:
  explicit ForwardingField(std::shared_ptr<const CurrentField> inner) : inner_(std::move(inner)) {}
  Vec2 velocity(double x, double y, double z, double t) const override { return inner_->velocity(x, y, z, t); }
  Vec2 band_mean(double x, double y, double z_top, double z_bottom, double t) const override {
    return inner_->band_mean(x, y, z_top, z_bottom, t);
  }
  double speed_bound(const auvplan::Region& r) const override { return inner_->speed_bound(r); }
  auvplan::DepthRange depth_range() const override { return inner_->depth_range(); }
  std::string model_name() const override { return "forwarding"; }

 private:
  std::shared_ptr<const CurrentField> inner_;
};

// ---------------------------------------------------------------------------
// Closed forms in uniform currents

TEST(EdgeTraverser, SteadyUniformCurrentMatchesClosedForm) {
  const Vec2 c{0.21, -0.13};
  const EdgeTraverser tr(uniform(c.x, c.y), paper_profiles(), default_settings());
  for (int k = 0; k < 24; ++k) {
    const double angle = 2.0 * kPi * k / 24.0 + 0.05;
    for (double L : {0.4, 0.93, 1.3, 3.7}) {
      SCOPED_TRACE("angle " + std::to_string(angle) + " length " + std::to_string(L));
      const Vec2 a{1.5, -0.7};
      const Vec2 b{a.x + L * std::cos(angle), a.y + L * std::sin(angle)};
      const double expected = steady_time(a, b, c, kSpeed);
      TraverseCounters counters;
      for (double t : all_times(tr, a, b, 3.0, counters)) {
        EXPECT_NEAR(t, expected, 1e-12 * expected);
      }
    }
  }
}

TEST(EdgeTraverser, StillWaterTimeIsLengthOverSpeed) {
  const EdgeTraverser tr(uniform(0.0, 0.0), paper_profiles(), default_settings());
  TraverseCounters counters;
  const Vec2 a{0.0, 0.0};
  const Vec2 b{3.0, 4.0};
  EXPECT_NEAR(tr.travel_time(a, b, 0.0, 0, counters), 5.0 / kSpeed, 1e-12);
  EXPECT_NEAR(tr.travel_time(b, a, 7.0, 19, counters), 5.0 / kSpeed, 1e-12);
}

// ---------------------------------------------------------------------------
// Accuracy of the adaptive integration

// u(t) = 0.1 + 0.2 cos(1.5 t) along an eastward edge: the pace changes by a
// factor 2.3 over the edge, with an exact solution. The step control holds the
// relative error near the tolerance (within 10x) and it falls with it, down to
// the rounding level.
TEST(EdgeTraverser, OscillatingCurrentErrorFollowsTolerance) {
  const double u0 = 0.1;
  const double A = 0.2;
  const double w = 1.5;
  const double L = 1.2;
  const auto field = uniform(u0, 0.0, A, w);
  const std::vector<double> tolerances{1e-6, 1e-8, 1e-10, 1e-12};
  for (double t0 : {0.0, 0.7, 2.9, 5.3, 11.0}) {
    SCOPED_TRACE("t0 " + std::to_string(t0));
    const Vec2 a{2.0, 1.0};
    const Vec2 b{2.0 + L, 1.0};
    const double exact = oscillating_exact_time(L, t0, kSpeed, u0, A, w);
    // The exact time solves the equation it claims to.
    EXPECT_NEAR((kSpeed + u0) * exact + (A / w) * (std::sin(w * (t0 + exact)) - std::sin(w * t0)), L, 1e-13);

    std::vector<double> errors;
    std::vector<std::uint64_t> steps;
    for (double tolerance : tolerances) {
      const EdgeTraverser tr(field, kOneBand, settings(kPaperSpacing, tolerance));
      const Timed r = timed(tr, a, b, t0, 0);
      errors.push_back(std::abs(r.time - exact) / exact);
      steps.push_back(r.steps);
    }
    for (std::size_t i = 0; i < tolerances.size(); ++i) {
      std::printf("[ info ] oscillating t0 %.1f: tolerance %.0e: relative error %.2e in %d step attempts\n", t0,
                  tolerances[i], errors[i], static_cast<int>(steps[i]));
      EXPECT_LE(errors[i], 10.0 * tolerances[i]) << "tolerance " << tolerances[i];
      if (i > 0) {
        EXPECT_GE(steps[i], steps[i - 1]) << "a tighter tolerance takes more steps";
        // Each 100x tighter tolerance cuts the error, until rounding (~1e-15) takes over.
        if (errors[i - 1] > 1e-13) {
          EXPECT_LT(errors[i], 0.2 * errors[i - 1]) << "tolerance " << tolerances[i];
        }
      }
    }
    EXPECT_LE(errors.back(), 2e-12);
  }
}

// The adaptive run has no order of its own: its steps depend on the tolerance
// (OscillatingCurrentErrorFollowsTolerance checks it against the tolerance
// instead). At a fixed step it has: Dormand-Prince advances the fifth-order
// solution, so halving the step cuts the error about 32x. The tolerance is made
// so loose (just under the 0.01 limit) that every step is accepted at max_step;
// the attempt count proves it (n attempts cover the edge only with n full
// steps). Edges along the jet's core, where the pace is smooth; the reference
// is a very fine adaptive run. (The oscillating uniform current is no use here:
// its leading error term nearly cancels, and the ratios wander from 29 to 64.)
TEST(EdgeTraverser, FixedStepIntegrationIsFifthOrder) {
  struct Case {
    Vec2 a, b;
    double t0;
    std::vector<int> steps;
  };
  const std::vector<Case> cases{{{4.0, -1.1}, {5.5, -0.8}, 6.0, {8, 16, 32, 64}},
                                {{2.0, 1.0}, {3.6, 1.0}, 3.0, {4, 8, 16, 32}},
                                {{6.0, 1.3}, {7.5, 1.0}, 2.0, {8, 16, 32, 64}}};
  const auto field = paper_jet();
  const std::vector<DiveProfile> one{{0.0, 50.0}};
  for (const Case& c : cases) {
    const double length = auvplan::norm(c.b - c.a);
    const double reference = timed(EdgeTraverser(field, one, settings(length / 256.0, 1e-14)), c.a, c.b, c.t0, 0).time;
    ASSERT_TRUE(std::isfinite(reference));
    std::vector<double> errors;
    for (int n : c.steps) {
      const EdgeTraverser tr(field, one, settings(length / n * (1.0 + 1e-12), 0.0099));
      const Timed r = timed(tr, c.a, c.b, c.t0, 0);
      ASSERT_EQ(r.steps, static_cast<std::uint64_t>(n)) << "not a fixed-step run: some step was rejected";
      errors.push_back(std::abs(r.time - reference));
    }
    for (std::size_t i = 1; i < errors.size(); ++i) {
      const double ratio = errors[i - 1] / errors[i];
      std::printf("[ info ] fixed step, %d -> %d steps: error %.3e -> %.3e, ratio %.2f (order %.2f)\n",
                  c.steps[i - 1], c.steps[i], errors[i - 1], errors[i], ratio, std::log2(ratio));
      EXPECT_GT(errors[i], 1e-13) << "error at the rounding level: the case is too easy to show an order";
      EXPECT_GT(ratio, 24.0) << "halving " << i;
      EXPECT_LT(ratio, 45.0) << "halving " << i;
    }
  }
}

// ---------------------------------------------------------------------------
// Feasibility

TEST(EdgeTraverser, CrossCurrentStrongerThanVehicleIsInfeasible) {
  const EdgeTraverser tr(uniform(0.0, 0.6), paper_profiles(), default_settings());
  TraverseCounters counters;
  const Vec2 a{0.0, 0.0};
  for (Vec2 b : {Vec2{1.0, 0.0}, Vec2{-1.0, 0.0}}) {  // both senses across the current
    for (double t : all_times(tr, a, b, 0.0, counters)) EXPECT_EQ(t, kInf);
    const BestProfile best = tr.best(a, b, 0.0, counters);
    EXPECT_EQ(best.profile, -1);
    EXPECT_FALSE(best.feasible());
    EXPECT_EQ(best.travel_time, kInf);
  }
  // Along the current the same edge length is fine: 1 / (0.6 + 0.5).
  EXPECT_NEAR(tr.travel_time(a, {0.0, 1.0}, 0.0, 0, counters), 1.0 / 1.1, 1e-12);
}

TEST(EdgeTraverser, HeadCurrentAtOrAboveVehicleSpeedIsInfeasible) {
  const Vec2 a{0.0, 0.0};
  const Vec2 b{1.0, 0.0};
  for (double u : {-0.6, -0.5}) {  // stronger than V, and exactly V (ground speed 0)
    const EdgeTraverser tr(uniform(u, 0.0), paper_profiles(), default_settings());
    TraverseCounters counters;
    for (double t : all_times(tr, a, b, 0.0, counters)) EXPECT_EQ(t, kInf);
    const BestProfile best = tr.best(a, b, 0.0, counters);
    EXPECT_EQ(best.profile, -1);
    EXPECT_EQ(best.travel_time, kInf);
    // Downstream it is a tail current.
    EXPECT_NEAR(tr.travel_time(b, a, 0.0, 0, counters), 1.0 / (kSpeed - u), 1e-12);
  }
}

TEST(EdgeTraverser, BecomesInfeasibleMidEdge) {
  // Linear shear u = y: on a northward edge c_perp = -y, so the vehicle can
  // cross only up to y = V = 0.5. The pace 1 / sqrt(V^2 - y^2) grows without
  // bound there: the step control shrinks the steps towards y = 0.5 until a
  // step of the smallest size still meets the infeasible side.
  const auto shear = linear_shear(1.0);
  const EdgeTraverser tr(shear, kOneBand, default_settings());
  TraverseCounters counters;
  EXPECT_EQ(tr.travel_time({0.0, 0.0}, {0.0, 1.0}, 0.0, 0, counters), kInf);
  EXPECT_EQ(counters.profile_evaluations, 1u);
  EXPECT_GE(counters.integration_steps, static_cast<std::uint64_t>(tr.steps_for_length(0.5)));
  EXPECT_LE(counters.integration_steps, static_cast<std::uint64_t>(tr.settings().max_steps));
  std::printf("[ info ] infeasible from y = 0.5 on: %d step attempts\n", static_cast<int>(counters.integration_steps));
  // An edge that ends exactly at the limit is infeasible too (ground speed 0 there).
  EXPECT_EQ(tr.travel_time({0.0, 0.0}, {0.0, 0.5}, 0.0, 0, counters), kInf);
  // Up to y = 0.4 it is feasible; the closed form is int dy / sqrt(V^2 - y^2).
  EXPECT_NEAR(tr.travel_time({0.0, 0.0}, {0.0, 0.4}, 0.0, 0, counters), std::asin(0.4 / kSpeed),
              1e-7 * std::asin(0.4 / kSpeed));
  const EdgeTraverser fine(shear, kOneBand, settings(kPaperSpacing, 1e-12));
  EXPECT_NEAR(fine.travel_time({0.0, 0.0}, {0.0, 0.4}, 0.0, 0, counters), std::asin(0.4 / kSpeed), 1e-11);
  // A head current that grows over time stops the vehicle on the way:
  // u(t) = -0.2 + 0.4 cos(t) is a tail current at t = 0 and -0.6 at t = pi.
  const EdgeTraverser tr2(uniform(-0.2, 0.0, 0.4, 1.0), kOneBand, default_settings());
  EXPECT_EQ(tr2.travel_time({0.0, 0.0}, {5.0, 0.0}, 0.0, 0, counters), kInf);
}

// ---------------------------------------------------------------------------
// Near the crab limit (|c_perp| close to V) and near a stall (ground speed close
// to 0), where the pace varies fastest: the default settings still meet 1e-6.

// Steady uniform currents with |c_perp| = 0.999 V, across edges in all
// directions, with tail, zero and slightly adverse along-track components (the
// last leaves a ground speed of 0.0024, a near stall as well).
TEST(EdgeTraverser, CrabLimitInSteadyUniformCurrent) {
  for (int k = 0; k < 12; ++k) {
    const double angle = 2.0 * kPi * k / 12.0 + 0.3;
    const Vec2 e{std::cos(angle), std::sin(angle)};
    const Vec2 left{-e.y, e.x};  // cross(e, left) = 1
    for (double side : {1.0, -1.0}) {
      for (double c_par : {0.2, 0.0, -0.02}) {
        const Vec2 c = c_par * e + (side * 0.999 * kSpeed) * left;
        ASSERT_NEAR(auvplan::cross(e, c), side * 0.999 * kSpeed, 1e-15);
        const EdgeTraverser tr(uniform(c.x, c.y), kOneBand, default_settings());
        const Vec2 a{0.3, -0.2};
        const Vec2 b = a + 0.9 * e;
        const double expected = steady_time(a, b, c, kSpeed);
        TraverseCounters counters;
        EXPECT_NEAR(tr.travel_time(a, b, 1.0, 0, counters), expected, 1e-9 * expected)
            << "angle " << angle << " c_perp " << side * 0.999 * kSpeed << " c_par " << c_par;
      }
    }
  }
}

// Linear shear u = s y on northward edges: c_perp = -s y, and the time is
// int dy / sqrt(V^2 - s^2 y^2) = asin(s y / V) / s. Edges that end, start, or
// both start and end at |c_perp| = 0.999 V, where the pace is 22x its value at
// y = 0 and its derivative is unbounded as |c_perp| -> V.
TEST(EdgeTraverser, CrabLimitInLinearShear) {
  for (double s : {1.0, 2.5}) {
    const auto field = linear_shear(s);
    const EdgeTraverser tr(field, kOneBand, default_settings());
    const double y_limit = 0.999 * kSpeed / s;
    const auto exact = [&](double y0, double y1) { return (std::asin(s * y1 / kSpeed) - std::asin(s * y0 / kSpeed)) / s; };
    for (const auto& [y0, y1] : std::vector<std::pair<double, double>>{
             {0.0, y_limit}, {-y_limit, 0.0}, {-y_limit, y_limit}, {y_limit, 0.2 * y_limit}, {0.5 * y_limit, y_limit}}) {
      SCOPED_TRACE("shear " + std::to_string(s) + " y " + std::to_string(y0) + " -> " + std::to_string(y1));
      const Timed r = timed(tr, {1.0, y0}, {1.0, y1}, 0.0, 0);
      const double expected = y1 > y0 ? exact(y0, y1) : exact(y1, y0);
      EXPECT_NEAR(r.time, expected, 1e-6 * expected);
      std::printf("[ info ] crab limit, shear %.1f, y %+.4f -> %+.4f: relative error %.2e in %d step attempts\n", s,
                  y0, y1, relative_difference(r.time, expected), static_cast<int>(r.steps));
    }
  }
}

// The crab limit reached in time: on a northward edge in u(t) = u0 + A cos(t),
// v = v0, c_perp = -u(t) peaks at 0.999 V mid-edge (t = 2 pi), where
// sqrt(V^2 - c_perp^2) changes over about 0.06 time units. The ground speed
// v0 + sqrt(V^2 - u(t)^2) depends on time only, so the exact time is the root of
// int g dt = L, here by fine Gauss-Legendre quadrature.
TEST(EdgeTraverser, CrabLimitReachedInTime) {
  const double A = 0.2995;
  const double u0 = 0.999 * kSpeed - A;
  for (double v0 : {0.05, 0.01}) {
    const auto field = uniform(u0, v0, A, 1.0);
    const EdgeTraverser tr(field, kOneBand, default_settings());
    const auto g = [&](double t) {
      const double u = u0 + A * std::cos(t);
      return v0 + std::sqrt(kSpeed * kSpeed - u * u);
    };
    const double g_min = v0 + std::sqrt(kSpeed * kSpeed - 0.999 * 0.999 * kSpeed * kSpeed);
    for (double L : {0.3, 1.0}) {
      for (double t0 : {2.0 * kPi - 2.0, 2.0 * kPi - 0.5, 2.0 * kPi - 0.1, 2.0 * kPi}) {
        SCOPED_TRACE("v0 " + std::to_string(v0) + " L " + std::to_string(L) + " t0 " + std::to_string(t0));
        const double expected = time_for_distance(g, t0, L, g_min, 1e-3);
        const Timed r = timed(tr, {0.5, 0.5}, {0.5, 0.5 + L}, t0, 0);
        EXPECT_NEAR(r.time, expected, 1e-6 * expected);
        std::printf("[ info ] crab limit in time, v0 %.2f, L %.1f, t0 %.3f: T %.4f, relative error %.2e in %d step "
                    "attempts\n",
                    v0, L, t0, expected, relative_difference(r.time, expected), static_cast<int>(r.steps));
      }
    }
  }
}

// Eastward edges in a linear shear u = s y at y where s y is close to -V: the
// ground speed V + s y is constant along the edge, T = L / (V + s y), however
// close to a stall; at s y = -V and beyond the edge is infeasible.
TEST(EdgeTraverser, NearStallInLinearShear) {
  const double s = 0.8;
  const EdgeTraverser tr(linear_shear(s), kOneBand, default_settings());
  const double L = 0.9;
  for (double margin : {1e-1, 1e-2, 1e-3, 1e-4}) {
    const double y = -(1.0 - margin) * kSpeed / s;
    const double expected = L / (kSpeed + s * y);
    TraverseCounters counters;
    EXPECT_NEAR(tr.travel_time({2.0, y}, {2.0 + L, y}, 0.0, 0, counters), expected, 1e-6 * expected)
        << "margin " << margin;
    // Westward it is a strong tail current.
    EXPECT_NEAR(tr.travel_time({2.0 + L, y}, {2.0, y}, 0.0, 0, counters), L / (kSpeed - s * y),
                1e-12 * L / (kSpeed - s * y));
  }
  TraverseCounters counters;
  EXPECT_EQ(tr.travel_time({2.0, -kSpeed / s}, {2.0 + L, -kSpeed / s}, 0.0, 0, counters), kInf);
  EXPECT_EQ(tr.travel_time({2.0, -1.01 * kSpeed / s}, {2.0 + L, -1.01 * kSpeed / s}, 0.0, 0, counters), kInf);
}

// A head current that almost stops the vehicle: u(t) = u0 + A cos(w t) with
// V + u0 - A = 0.01 (with a cross current v, sqrt(V^2 - v^2) + u0 - A = 0.01:
// the same ground speed, through the crab), so the ground speed swings between
// 0.39 and 0.01 and the pace between 2.6 and 100, within one edge. Exact
// solution as above.
TEST(EdgeTraverser, NearStallInOscillatingHeadCurrent) {
  const double A = 0.19;
  const double w = 1.3;
  for (double v : {0.0, 0.3}) {
    const double W = std::sqrt(kSpeed * kSpeed - v * v);
    const double u0 = 0.01 + A - W;
    const auto field = uniform(u0, v, A, w);
    const EdgeTraverser tr(field, kOneBand, default_settings());
    for (double L : {0.4, 1.3}) {
      for (double t0 : {0.0, kPi / w - 3.0, kPi / w - 0.5, kPi / w}) {
        SCOPED_TRACE("v " + std::to_string(v) + " L " + std::to_string(L) + " t0 " + std::to_string(t0));
        const double expected = oscillating_exact_time(L, t0, W, u0, A, w);
        const Timed r = timed(tr, {0.0, 0.0}, {L, 0.0}, t0, 0);
        EXPECT_NEAR(r.time, expected, 1e-6 * expected);
        std::printf("[ info ] near stall, v %.1f, L %.1f, t0 %.3f: T %.3f, relative error %.2e in %d step attempts\n",
                    v, L, t0, expected, relative_difference(r.time, expected), static_cast<int>(r.steps));
      }
    }
  }
}

// ---------------------------------------------------------------------------
// The requirement on the paper's mission

// At the planner's defaults on the paper's mission (max_step = grid spacing 0.4,
// tolerance 1e-8), edge times agree with a 10x finer integration (max_step
// 0.04, tolerance 1e-13) to 1e-6 relative, and both agree on which (edge,
// profile) pairs are feasible (docs/design.md). Random edges of the grid's
// lengths anywhere in the jet, at any departure time. The reference gets a
// larger attempt cap: at tolerance 1e-13 the rounding of V^2 - c_perp^2 near a
// grazing crab limit (~1e-12 of the pace) exceeds the tolerance, so its step
// control falls to the smallest step there and can need ~10^6 attempts on an
// edge the default settles in ~10^3; with the default cap of 10^5 it would
// call such an edge infeasible.
TEST(EdgeTraverser, DefaultStepConvergesOnPaperJet) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-3.0, 3.0), ua(0.0, 2.0 * kPi), ul(0.4, 1.3),
      ut(0.0, 10.0);
  const auto field = paper_jet();
  const auto profiles = paper_profiles();
  const EdgeTraverser coarse(field, profiles, default_settings());
  TraverseSettings reference = settings(kPaperSpacing / 10.0, 1e-13);
  reference.max_steps = 10'000'000;
  const EdgeTraverser fine(field, profiles, reference);

  constexpr int kEdges = 500;
  double max_rel = 0.0;
  std::string worst;
  int compared = 0;
  int violations = 0;
  int feasibility_mismatch = 0;
  std::string mismatch_example;
  TraverseCounters coarse_counters;
  TraverseCounters fine_counters;
  for (int edge = 0; edge < kEdges; ++edge) {
    const Vec2 a{ux(rng), uy(rng)};
    const double angle = ua(rng);
    const double L = ul(rng);
    const Vec2 b{a.x + L * std::cos(angle), a.y + L * std::sin(angle)};
    const double t0 = ut(rng);
    const std::vector<double> tc = all_times(coarse, a, b, t0, coarse_counters);
    const std::vector<double> tf = all_times(fine, a, b, t0, fine_counters);
    const auto describe = [&](std::size_t p) {
      std::ostringstream s;
      s.precision(17);
      s << "edge (" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << ") t0 " << t0 << " profile " << p
        << ": default " << tc[p] << ", 10x finer " << tf[p];
      return s.str();
    };
    for (std::size_t p = 0; p < profiles.size(); ++p) {
      const bool fc = std::isfinite(tc[p]);
      const bool ff = std::isfinite(tf[p]);
      if (fc != ff) {
        if (feasibility_mismatch++ == 0) mismatch_example = describe(p);
        continue;
      }
      if (!fc) continue;
      ++compared;
      const double rel = relative_difference(tc[p], tf[p]);
      if (rel > 1e-6) ++violations;
      if (rel > max_rel) {
        max_rel = rel;
        worst = describe(p);
      }
    }
  }
  const auto mean_steps = [](const TraverseCounters& c) {
    return static_cast<double>(c.integration_steps) / static_cast<double>(c.profile_evaluations);
  };
  std::printf("[ info ] default settings: %d feasible (edge, profile) pairs, max relative difference vs 10x finer "
              "%.3e, %d above 1e-6, %d feasibility mismatches; mean step attempts %.1f (10x finer %.1f)\n",
              compared, max_rel, violations, feasibility_mismatch, mean_steps(coarse_counters),
              mean_steps(fine_counters));
  EXPECT_EQ(coarse_counters.profile_evaluations, static_cast<std::uint64_t>(kEdges) * profiles.size());
  EXPECT_GT(compared, 5000);  // the sample really exercises the integration
  EXPECT_LE(max_rel, 1e-6) << violations << " of " << compared
                           << " feasible (edge, profile) pairs differ by more than 1e-6; worst: " << worst;
  EXPECT_EQ(feasibility_mismatch, 0) << "first: " << mismatch_example;
}

// KNOWN FAILURE, disabled until the integrator is fixed. The first step of an
// edge is tried at max_step; where the pace changes fast near the start, the
// embedded error estimate of a step that long can be small by accident (0.08
// to 0.95 of the allowed error here, when the true local error is 100-1000x
// it), the step is accepted and its error stays. These edges, from the
// requirement test above with AUVPLAN_TEST_SEED=10, 34 and 5, miss 1e-6 at the
// defaults (1.3e-5, 3.3e-6, 1.8e-6). About 1 in 10^4 feasible pairs on the jet
// does; an initial step chosen from the pace's rate of change at the start
// (as ode45 does) removed all of them in 32 seeds x 500 edges. Enable with the fix.
TEST(EdgeTraverser, FirstStepOfAnEdgeMeetsTheRequirement) {
  const auto field = paper_jet();
  const auto profiles = paper_profiles();
  const EdgeTraverser coarse(field, profiles, default_settings());
  TraverseSettings reference = settings(kPaperSpacing / 10.0, 1e-13);
  reference.max_steps = 10'000'000;
  const EdgeTraverser fine(field, profiles, reference);
  const struct {
    Vec2 a, b;
    double t0;
    std::size_t profile;
  } cases[] = {{{8.0605616278112269, 2.0008382525314161}, {7.2345739267589897, 2.0957155762535957}, 0.27003083424745766, 7},
               {{6.4552442857253576, -1.4848558081193395}, {5.9445687783009067, -1.6023395115843146}, 2.5522510466084354, 5},
               {{8.8260734175224638, -0.62791636366030223}, {8.0381179399533149, -0.1275602348321927}, 5.4632566763961785, 5}};
  for (const auto& c : cases) {
    const double expected = timed(fine, c.a, c.b, c.t0, c.profile).time;
    ASSERT_TRUE(std::isfinite(expected));
    EXPECT_NEAR(timed(coarse, c.a, c.b, c.t0, c.profile).time, expected, 1e-6 * expected)
        << "edge (" << c.a.x << ", " << c.a.y << ") -> (" << c.b.x << ", " << c.b.y << ") t0 " << c.t0 << " profile "
        << c.profile;
  }
}

// ---------------------------------------------------------------------------
// Arrival cut-off

// Still water, L = 3, max_step 1: the pace is constant, so every step is
// accepted at max_step (the error estimate is 0 or at the rounding level, and
// the step growth stops at max_step): three steps arriving at about 2, 4 and 6.
// An integration stops where its least arrival, elapsed time + the rest of the
// edge at the fastest ground speed (V = 0.5, no current) x 0.99, passes the
// cut-off: 5.94 at the start, 5.96, 5.98 and 6 after each step.
TEST(EdgeTraverser, CutoffStopsAtTheStepThatPassesIt) {
  const EdgeTraverser tr(uniform(0.0, 0.0), kOneBand, settings(1.0));
  const Vec2 a{0.0, 0.0};
  const Vec2 b{3.0, 0.0};
  const Timed full = timed(tr, a, b, 0.0, 0);
  EXPECT_NEAR(full.time, 6.0, 1e-14);
  EXPECT_EQ(full.steps, 3u);
  // Arriving exactly at the cut-off is in time (t0 = 0: the returned time is the arrival time).
  const Timed at = timed(tr, a, b, 0.0, 0, full.time);
  EXPECT_EQ(at.time, full.time);
  EXPECT_EQ(at.steps, 3u);
  const Timed late = timed(tr, a, b, 0.0, 0, std::nextafter(full.time, 0.0));
  EXPECT_EQ(late.time, kInf);
  EXPECT_EQ(late.steps, 3u);  // only the last step passes it
  const struct {
    double cutoff;
    std::uint64_t steps;
  } cases[] = {{5.99, 3u}, {5.97, 2u}, {5.95, 1u}, {5.9, 0u}, {1.0, 0u}, {-1.0, 0u}};  // the last: before the departure
  for (const auto& c : cases) {
    const Timed r = timed(tr, a, b, 0.0, 0, c.cutoff);
    EXPECT_EQ(r.time, kInf) << "cutoff " << c.cutoff;
    EXPECT_EQ(r.steps, c.steps) << "cutoff " << c.cutoff;
  }
  // Asked for bounds, a stopped integration reports the least arrival that
  // stopped it: 5.94 before any step, then 5.96, 5.98 (the same steps).
  const struct {
    double cutoff;
    double bound;
  } bounds[] = {{5.99, 6.0}, {5.97, 5.98}, {5.95, 5.96}, {5.9, 5.94}, {-1.0, 5.94}};
  for (const auto& c : bounds) {
    const Timed r = timed(tr, a, b, 0.0, 0, c.cutoff, true);
    EXPECT_NEAR(r.time, c.bound, 1e-12) << "cutoff " << c.cutoff;
    EXPECT_GT(r.time, c.cutoff);
    EXPECT_EQ(r.steps, timed(tr, a, b, 0.0, 0, c.cutoff).steps) << "cutoff " << c.cutoff;
  }
  EXPECT_EQ(timed(tr, a, b, 0.0, 0, full.time, true).time, full.time);  // in time: the time itself
}

// A cut-off's bound is what the robust search remembers of a flight (its
// flight memory): no later departure on that edge with that profile arrives
// before it (FIFO), within the search's margin of the travel time for the
// integration's tolerance (the default, and a coarse one).
TEST(EdgeTraverser, CutOffBoundsHoldForLaterDepartures) {
  for (const double tolerance : {default_settings().tolerance, 1e-4}) {
    SCOPED_TRACE("tolerance " + std::to_string(tolerance));
    TraverseSettings coarse = default_settings();
    coarse.tolerance = tolerance;
    const EdgeTraverser tr(paper_jet(), paper_profiles(), coarse);
    const double margin = fifo_margin(coarse);
    const std::uint64_t seed = auvplan::testing::test_seed();
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomEdges edges(seed + 11, 1.1);
    std::mt19937_64 rng(seed + 12);
    std::uniform_real_distribution<double> later(0.0, 1.5), fraction(0.3, 0.99);
    int bounded = 0;
    for (int edge = 0; edge < 30; ++edge) {
      const RandomEdge e = edges.next();
      for (std::size_t p = 0; p < tr.profile_count(); p += 3) {
        const Timed full = timed(tr, e.a, e.b, e.t0, p, kInf, true);
        if (!std::isfinite(full.time)) continue;
        const double cutoff = e.t0 + fraction(rng) * full.time;
        const Timed cut = timed(tr, e.a, e.b, e.t0, p, cutoff, true);
        ASSERT_TRUE(std::isfinite(cut.time));
        EXPECT_GT(e.t0 + cut.time, cutoff);
        EXPECT_LE(cut.time, full.time);
        for (int i = 0; i < 4; ++i) {
          const double t1 = e.t0 + later(rng);
          const Timed next = timed(tr, e.a, e.b, t1, p);
          if (!std::isfinite(next.time)) continue;
          ++bounded;
          EXPECT_GE(t1 + next.time, e.t0 + cut.time * (1.0 - margin)) << "edge " << edge << " profile " << p;
        }
      }
    }
    EXPECT_GT(bounded, 300);
  }
}

// On the jet: a cut-off just above a profile's arrival changes nothing (time and
// attempts bit-identical), one below makes it infeasible and stops it early; a
// cut-off in the middle of the 20 arrivals of an edge splits the profiles so.
TEST(EdgeTraverser, CutoffNeverChangesReturnedTimes) {
  const EdgeTraverser tr(paper_jet(), paper_profiles(), default_settings());
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 5);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-3.0, 3.0), ua(0.0, 2.0 * kPi), ul(0.9, 1.3),
      ut(0.0, 10.0);
  int checked = 0;
  int split_edges = 0;
  std::uint64_t full_steps = 0;
  std::uint64_t cut_steps = 0;
  for (int edge = 0; edge < 40; ++edge) {
    const Vec2 a{ux(rng), uy(rng)};
    const double angle = ua(rng);
    const double L = ul(rng);
    const Vec2 b{a.x + L * std::cos(angle), a.y + L * std::sin(angle)};
    const double t0 = ut(rng);
    std::vector<Timed> full;
    std::vector<double> arrivals;
    for (std::size_t p = 0; p < tr.profile_count(); ++p) {
      full.push_back(timed(tr, a, b, t0, p));
      if (!std::isfinite(full[p].time)) continue;
      ++checked;
      const double T = full[p].time;
      arrivals.push_back(T);
      const Timed above = timed(tr, a, b, t0, p, t0 + T * (1.0 + 1e-12));
      EXPECT_EQ(above.time, T) << "edge " << edge << " profile " << p;
      EXPECT_EQ(above.steps, full[p].steps) << "edge " << edge << " profile " << p;
      // The boundary is exact, as the search sees the arrival (t0 + T): the
      // lookahead relies on it to re-apply a smaller cut-off to a result.
      EXPECT_EQ(timed(tr, a, b, t0, p, t0 + T).time, T) << "edge " << edge << " profile " << p;
      EXPECT_EQ(timed(tr, a, b, t0, p, std::nextafter(t0 + T, -kInf)).time, kInf)
          << "edge " << edge << " profile " << p;
      const Timed below = timed(tr, a, b, t0, p, t0 + 0.5 * T);
      EXPECT_EQ(below.time, kInf) << "edge " << edge << " profile " << p;
      // No step at all when even the edge's least arrival misses the cut-off.
      EXPECT_LE(below.steps, full[p].steps);
      full_steps += full[p].steps;
      cut_steps += below.steps;
    }
    // One cut-off for all profiles, half-way between two distinct arrivals.
    std::sort(arrivals.begin(), arrivals.end());
    arrivals.erase(std::unique(arrivals.begin(), arrivals.end()), arrivals.end());
    if (arrivals.size() < 2) continue;
    const std::size_t k = arrivals.size() / 2 - 1;
    if (arrivals[k + 1] - arrivals[k] < 1e-9 * arrivals[k]) continue;
    ++split_edges;
    const double cutoff = t0 + 0.5 * (arrivals[k] + arrivals[k + 1]);
    TraverseCounters counters;
    const std::vector<double> cut = all_times(tr, a, b, t0, counters, cutoff);
    for (std::size_t p = 0; p < cut.size(); ++p) {
      if (full[p].time <= arrivals[k]) {
        EXPECT_EQ(cut[p], full[p].time) << "edge " << edge << " profile " << p;
      } else {
        EXPECT_EQ(cut[p], kInf) << "edge " << edge << " profile " << p;
      }
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(split_edges, 10);
  // Stopping half-way saves about half of the work.
  EXPECT_LT(static_cast<double>(cut_steps), 0.75 * static_cast<double>(full_steps));
  std::printf("[ info ] cut-off at half the travel time: %d of %d step attempts\n", static_cast<int>(cut_steps),
              static_cast<int>(full_steps));
}

// The generic kernel (virtual calls) runs the static kernels' arithmetic: the
// same bits for the uniform field; on the jet, whose static kernel takes the
// phases inside a step by angle addition, within rounding and about as many steps.
TEST(EdgeTraverser, GenericKernelMatchesStaticKernel) {
  const auto profiles = paper_profiles();
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  for (const bool on_jet : {false, true}) {
    SCOPED_TRACE(on_jet ? "jet" : "uniform");
    const auto field = on_jet ? paper_jet() : uniform(0.2, -0.1, 0.3, 0.7);
    const EdgeTraverser direct(field, profiles, default_settings());
    const EdgeTraverser generic(std::make_shared<ForwardingField>(field), profiles, default_settings());
    RandomEdges edges(seed + 1, 0.8);
    TraverseCounters c1, c2;
    for (int i = 0; i < 50; ++i) {
      const RandomEdge edge = edges.next();
      const auto t1 = all_times(direct, edge.a, edge.b, edge.t0, c1);
      const auto t2 = all_times(generic, edge.a, edge.b, edge.t0, c2);
      for (std::size_t p = 0; p < t1.size(); ++p) {
        if (on_jet && (std::isfinite(t1[p]) || std::isfinite(t2[p]))) {
          EXPECT_NEAR(t1[p], t2[p], 1e-13 * t1[p]);
        } else {
          EXPECT_EQ(t1[p], t2[p]) << "edge " << i << " profile " << p;
        }
      }
    }
    EXPECT_EQ(c1.profile_evaluations, c2.profile_evaluations);
    if (on_jet) {
      EXPECT_NEAR(static_cast<double>(c1.integration_steps), static_cast<double>(c2.integration_steps),
                  0.01 * static_cast<double>(c2.integration_steps));
    } else {
      EXPECT_EQ(c1.integration_steps, c2.integration_steps);
    }
  }
}

// Lockstep integration (expect_lockstep_equals_alone) on every kernel: the
// jet's, the uniform and shear fields', the generic one's (forwarding and
// swirl). Profiles get speeds through the water of their own (7 distinct), so
// that a depth-independent field integrates several and copies the rest; and
// with more profiles than a block (64) and distinct bands than the kernel
// remembers (32), and with a step limit that stops some integrations.
TEST(EdgeTraverser, LockstepProfilesEqualOneAtATime) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto jet = paper_jet();
  std::vector<DiveProfile> seven_speeds = paper_profiles();
  for (std::size_t p = 0; p < seven_speeds.size(); ++p) {
    seven_speeds[p].speed = 0.3 + 0.02 * static_cast<double>(p % 7);
  }
  std::vector<DiveProfile> many;  // 80 profiles, 40 distinct speeds
  for (int i = 0; i < 80; ++i) many.push_back({0.0, 200.0, 0.3 + 0.005 * (i % 40)});
  TraverseSettings few_steps = default_settings();
  few_steps.max_steps = 12;
  struct Case {
    std::string name;
    std::shared_ptr<const CurrentField> field;
    std::vector<DiveProfile> profiles;
    TraverseSettings settings;
  };
  const std::vector<Case> cases{
      {"jet", jet, seven_speeds, default_settings()},
      {"uniform", uniform(0.2, -0.1, 0.3, 0.7), seven_speeds, default_settings()},
      {"shear", std::make_shared<auvplan::field::LinearShearField>(auvplan::field::LinearShearParameters{0.08, 200.0}),
       seven_speeds, default_settings()},
      {"forwarding", std::make_shared<ForwardingField>(jet), seven_speeds, default_settings()},
      {"swirl", std::make_shared<SwirlField>(), seven_speeds, default_settings()},
      {"jet, 80 profiles", jet, many, default_settings()},
      {"jet, at most 12 steps", jet, paper_profiles(), few_steps},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const EdgeTraverser tr(c.field, c.profiles, c.settings);
    RandomEdges edges(seed + 7, 0.8);
    auvplan::testing::LockstepCounts total;
    for (int i = 0; i < 40; ++i) {
      SCOPED_TRACE("edge " + std::to_string(i));
      const RandomEdge edge = edges.next();
      const auto counts = auvplan::testing::expect_lockstep_equals_alone(tr, edge.a, edge.b, edge.t0);
      total.finite += counts.finite;
      total.cut += counts.cut;
    }
    EXPECT_GT(total.finite, 200);
    if (c.settings.max_steps > 12) {
      EXPECT_GT(total.cut, 20);
    }
  }
}

// ---------------------------------------------------------------------------
// Best profile

TEST(EdgeTraverser, BestTiesGoToLowestIndexInDepthIndependentField) {
  for (const auto& field : {std::static_pointer_cast<const CurrentField>(std::make_shared<SwirlField>()),
                            uniform(0.1, 0.05, 0.1, 0.3)}) {
    SCOPED_TRACE(field->model_name());
    const EdgeTraverser tr(field, paper_profiles(), default_settings());
    TraverseCounters counters;
    const Vec2 a{1.0, 1.0};
    const Vec2 b{1.7, 0.6};
    const auto times = all_times(tr, a, b, 2.0, counters);
    for (double t : times) EXPECT_EQ(t, times[0]);  // exactly equal: same arithmetic
    const BestProfile best = tr.best(a, b, 2.0, counters);
    EXPECT_EQ(best.profile, 0);
    EXPECT_EQ(best.travel_time, times[0]);
  }
  // More profiles than best()'s internal chunk: still the first one.
  std::vector<DiveProfile> many;
  for (int i = 0; i < 200; ++i) many.push_back({0.0, 50.0 + i * 0.5});
  const EdgeTraverser tr(std::make_shared<SwirlField>(), many, default_settings());
  TraverseCounters counters;
  EXPECT_EQ(tr.best({0.0, 0.0}, {0.5, 0.5}, 0.0, counters).profile, 0);
  EXPECT_EQ(counters.profile_evaluations, 200u);
}

// Paper jet on eastward edges while the wind W(t) = 0.5 cos(0.8 t) is a
// head current (t in (1.96, 5.89)): profiles with climb_to >= z_surface = 15 m
// never meet it and tie exactly; every shallower band is slower. Table I order:
// indices 0-5 climb to 0 m, 6-10 to 13.3 m, 11-15 to 26.7 m, 16-19 to 40 m.
TEST(EdgeTraverser, PaperJetDeepProfilesTieAndLowestIndexWins) {
  const auto profiles = paper_profiles();
  ASSERT_EQ(profiles.size(), 20u);
  const EdgeTraverser tr(paper_jet(), profiles, default_settings());
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 2);
  std::uniform_real_distribution<double> ux(0.0, 9.0), uy(-4.0, 4.0), ul(0.4, 0.9), ut(2.1, 3.5);
  int feasible_edges = 0;
  for (int i = 0; i < 100; ++i) {
    const Vec2 a{ux(rng), uy(rng)};
    // Due east: c_perp = v does not depend on depth and the ground speed grows
    // with u, so less surface layer (a head current now) is strictly faster.
    const Vec2 b{a.x + ul(rng), a.y};
    const double t0 = ut(rng);
    TraverseCounters counters;
    const auto times = all_times(tr, a, b, t0, counters);
    const BestProfile best = tr.best(a, b, t0, counters);
    if (!std::isfinite(times[11])) {
      EXPECT_FALSE(best.feasible());
      continue;
    }
    // The wind must stay adverse until the slowest profile arrives.
    double slowest = 0.0;
    for (double t : times) slowest = std::isfinite(t) ? std::max(slowest, t) : slowest;
    if (t0 + slowest > 5.85) continue;
    ++feasible_edges;
    for (std::size_t p = 11; p < 20; ++p) EXPECT_EQ(times[p], times[11]) << "profile " << p;
    for (std::size_t p = 0; p < 11; ++p) EXPECT_GT(times[p], times[11]) << "profile " << p;
    EXPECT_EQ(best.profile, 11);
    EXPECT_EQ(best.travel_time, times[11]);
  }
  EXPECT_GT(feasible_edges, 20);

  // With a tail wind (t near 0) the band with the most surface layer wins:
  // {0, 50} (index 5, weight 0.15) on an eastward edge.
  TraverseCounters counters;
  const BestProfile tail = tr.best({1.0, 1.2}, {1.4, 1.2}, 0.0, counters);
  EXPECT_EQ(tail.profile, 5);
}

TEST(EdgeTraverser, BestIsTheLeastTimeOfAllProfiles) {
  const auto field = paper_jet();
  // More profiles than one internal chunk (64), with the winner in a later chunk.
  std::vector<DiveProfile> profiles;
  for (int i = 0; i < 70; ++i) profiles.push_back({0.0, 20.0 + i});  // all meet the surface layer
  for (int i = 0; i < 3; ++i) profiles.push_back({20.0, 100.0 + i});  // all below it: identical
  const EdgeTraverser tr(field, profiles, default_settings());
  TraverseCounters counters;
  // Head wind (t0 = 3): the first deep profile, index 70, wins.
  const BestProfile head = tr.best({2.0, 1.0}, {2.4, 1.0}, 3.0, counters);
  EXPECT_EQ(head.profile, 70);
  // Tail wind (t0 = 0): the narrowest surface band {0, 20}, index 0, wins.
  const BestProfile tail = tr.best({2.0, 1.0}, {2.4, 1.0}, 0.0, counters);
  EXPECT_EQ(tail.profile, 0);

  // Random edges with the paper profiles: best() equals a brute-force reduction.
  const EdgeTraverser paper(field, paper_profiles(), default_settings());
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  RandomEdges edges(seed + 3, 0.9);
  for (int i = 0; i < 200; ++i) {
    const auto [a, b, t0] = edges.next();
    const auto times = all_times(paper, a, b, t0, counters);
    int expected = -1;
    double least = kInf;
    for (std::size_t p = 0; p < times.size(); ++p) {
      if (times[p] < least) {
        least = times[p];
        expected = static_cast<int>(p);
      }
    }
    const BestProfile best = paper.best(a, b, t0, counters);
    EXPECT_EQ(best.profile, expected);
    EXPECT_EQ(best.travel_time, least);
  }
}

TEST(BestOf, LeastTimeTiesToLowerIndex) {
  const double inf = kInf;
  {
    const BestProfile b = auvplan::best_of({});
    EXPECT_EQ(b.profile, -1);
    EXPECT_EQ(b.travel_time, inf);
    EXPECT_FALSE(b.feasible());
  }
  {
    const std::vector<double> t{inf, inf, inf};
    const BestProfile b = auvplan::best_of(t, 5);
    EXPECT_EQ(b.profile, -1);
    EXPECT_EQ(b.travel_time, inf);
  }
  {
    const std::vector<double> t{3.0, 1.5, 2.0, 1.5, inf};
    const BestProfile b = auvplan::best_of(t);
    EXPECT_EQ(b.profile, 1);
    EXPECT_EQ(b.travel_time, 1.5);
    EXPECT_TRUE(b.feasible());
    const BestProfile offset = auvplan::best_of(t, 40);
    EXPECT_EQ(offset.profile, 41);
    EXPECT_EQ(offset.travel_time, 1.5);
  }
  {
    const std::vector<double> t{inf, 7.0};
    EXPECT_EQ(auvplan::best_of(t).profile, 1);
    const std::vector<double> single{0.25};
    EXPECT_EQ(auvplan::best_of(single, 3).profile, 3);
  }
}

// ---------------------------------------------------------------------------
// Counters and step counts

// steps_for_length is ceil(length / max_step), at least 1: the attempts an edge
// would take at max_step, the executors' estimate of its cost.
TEST(EdgeTraverser, StepsForLength) {
  const EdgeTraverser tr(uniform(0.0, 0.0), paper_profiles(), settings(0.25));
  EXPECT_EQ(tr.steps_for_length(1.0), 4);
  EXPECT_EQ(tr.steps_for_length(1.01), 5);
  EXPECT_EQ(tr.steps_for_length(2.5), 10);
  EXPECT_EQ(tr.steps_for_length(0.26), 2);
  EXPECT_EQ(tr.steps_for_length(0.1), 1);
  EXPECT_EQ(tr.steps_for_length(0.0), 1);
  EXPECT_EQ(tr.steps_for_length(1e12), 100000000);  // capped, no int overflow
  const EdgeTraverser paper(uniform(0.0, 0.0), paper_profiles(), default_settings());
  EXPECT_EQ(paper.steps_for_length(0.4), 1);
  EXPECT_EQ(paper.steps_for_length(0.4 * std::sqrt(2.0)), 2);
  EXPECT_EQ(paper.steps_for_length(0.4 * std::sqrt(10.0)), 4);
  EXPECT_EQ(paper.steps_for_length(0.4 * std::sqrt(13.0)), 4);
}

// Still water: the pace is constant, the error estimate 0 or at the rounding
// level, so every step is accepted and the next one grows to max_step. With
// max_step a hair above L / 3 that is exactly 3 attempts per profile, for any
// tolerance, and steps_for_length(L) = 3.
TEST(EdgeTraverser, StillWaterEdgeTakesExactlyStepsForLength) {
  const Vec2 a{0.3, -0.2};
  const Vec2 b{1.4, 2.1};
  const double L = auvplan::norm(b - a);
  for (double tolerance : {1e-6, 1e-8, 1e-13}) {
    const EdgeTraverser tr(uniform(0.0, 0.0), paper_profiles(), settings(L / 3.0 * (1.0 + 1e-12), tolerance));
    ASSERT_EQ(tr.steps_for_length(L), 3);
    TraverseCounters counters;
    for (double t : all_times(tr, a, b, 1.0, counters)) EXPECT_NEAR(t, L / kSpeed, 1e-14 * L / kSpeed);
    EXPECT_EQ(counters.profile_evaluations, 20u);
    EXPECT_EQ(counters.integration_steps, 20u * 3u) << "tolerance " << tolerance;
  }
}

TEST(EdgeTraverser, CountersCountProfilesAndStepAttempts) {
  const EdgeTraverser tr(paper_jet(), paper_profiles(), default_settings());
  const Vec2 a{4.0, -1.1};
  const Vec2 b{5.5, -0.8};  // all profiles feasible at t0 = 6
  const double t0 = 6.0;
  const double L = auvplan::norm(b - a);
  const auto at_max_step = static_cast<std::uint64_t>(tr.steps_for_length(L));
  ASSERT_EQ(at_max_step, 4u);

  // Profiles are integrated independently: the attempts of a batch are the sum
  // of those of its profiles. A feasible profile takes at least
  // steps_for_length(L) attempts: no accepted step is longer than max_step.
  std::vector<std::uint64_t> steps;
  std::uint64_t total = 0;
  for (std::size_t p = 0; p < tr.profile_count(); ++p) {
    const Timed r = timed(tr, a, b, t0, p);
    ASSERT_TRUE(std::isfinite(r.time)) << "profile " << p;
    EXPECT_GE(r.steps, at_max_step) << "profile " << p;
    steps.push_back(r.steps);
    total += r.steps;
  }

  TraverseCounters counters;
  std::vector<double> part(5);
  tr.travel_times(a, b, t0, 3, part, counters);
  EXPECT_EQ(counters.profile_evaluations, 5u);
  EXPECT_EQ(counters.integration_steps, steps[3] + steps[4] + steps[5] + steps[6] + steps[7]);
  EXPECT_GE(counters.integration_steps, counters.profile_evaluations);

  // The sub-range gives the same times as the full list.
  TraverseCounters full_counters;
  const auto full = all_times(tr, a, b, t0, full_counters);
  for (std::size_t i = 0; i < part.size(); ++i) EXPECT_EQ(part[i], full[3 + i]);
  EXPECT_EQ(full_counters.profile_evaluations, 20u);
  EXPECT_EQ(full_counters.integration_steps, total);

  (void)tr.travel_time(a, b, t0, 7, counters);
  EXPECT_EQ(counters.profile_evaluations, 6u);
  EXPECT_EQ(counters.integration_steps, steps[3] + steps[4] + steps[5] + steps[6] + 2 * steps[7]);

  TraverseCounters best_counters;
  (void)tr.best(a, b, t0, best_counters);
  EXPECT_EQ(best_counters.profile_evaluations, 20u);
  EXPECT_EQ(best_counters.integration_steps, total);

  const TraverseCounters before = counters;
  counters += best_counters;
  EXPECT_EQ(counters.profile_evaluations, 26u);
  EXPECT_EQ(counters.integration_steps, before.integration_steps + total);

  // An edge infeasible at its first point: the pace there already fails, so
  // each profile is evaluated but no step is tried.
  const EdgeTraverser blocked(uniform(0.0, 0.9), paper_profiles(), default_settings());
  TraverseCounters infeasible_counters;
  (void)blocked.best({0.0, 0.0}, {1.0, 0.0}, 0.0, infeasible_counters);
  EXPECT_EQ(infeasible_counters.profile_evaluations, 20u);
  EXPECT_EQ(infeasible_counters.integration_steps, 0u);
}

// Past max_steps attempts a profile counts as infeasible.
TEST(EdgeTraverser, MaxStepsCapsTheAttempts) {
  // Still water, L = 3, max_step 1: exactly 3 attempts (see above).
  TraverseSettings s = settings(1.0);
  s.max_steps = 3;
  const Vec2 a{0.0, 0.0};
  const Vec2 b{3.0, 0.0};
  EXPECT_NEAR(timed(EdgeTraverser(uniform(0.0, 0.0), kOneBand, s), a, b, 0.0, 0).time, 6.0, 1e-14);
  s.max_steps = 2;
  const Timed capped = timed(EdgeTraverser(uniform(0.0, 0.0), kOneBand, s), a, b, 0.0, 0);
  EXPECT_EQ(capped.time, kInf);
  EXPECT_GE(capped.steps, 2u);
  EXPECT_LE(capped.steps, 3u);
  // An edge up to the crab limit takes many small steps; capped, it gives up early.
  TraverseSettings few = default_settings();
  few.max_steps = 20;
  const Timed limited = timed(EdgeTraverser(linear_shear(1.0), kOneBand, few), {0.0, 0.0}, {0.0, 0.4995}, 0.0, 0);
  const Timed unlimited =
      timed(EdgeTraverser(linear_shear(1.0), kOneBand, default_settings()), {0.0, 0.0}, {0.0, 0.4995}, 0.0, 0);
  ASSERT_TRUE(std::isfinite(unlimited.time));
  ASSERT_GT(unlimited.steps, 20u);
  EXPECT_EQ(limited.time, kInf);
  EXPECT_LE(limited.steps, 21u);
}

// ---------------------------------------------------------------------------
// Kinematics

TEST(EdgeTraverser, KinematicsHeadingInStillWater) {
  const EdgeTraverser tr(uniform(0.0, 0.0), paper_profiles(), default_settings());
  const Vec2 a{1.0, 1.0};
  const struct {
    Vec2 b;
    double heading;
  } cases[] = {{{2.0, 1.0}, 90.0}, {{1.0, 2.0}, 0.0}, {{0.0, 1.0}, 270.0}, {{1.0, 0.0}, 180.0},
               {{2.0, 2.0}, 45.0}, {{0.0, 0.0}, 225.0}, {{1.0 + std::sqrt(3.0), 2.0}, 60.0}};
  for (const auto& c : cases) {
    const auto k = tr.kinematics(a, c.b, a, 0.0, 0);
    EXPECT_NEAR(k.heading_deg, c.heading, 1e-12) << "to (" << c.b.x << ", " << c.b.y << ")";
    EXPECT_NEAR(k.ground_speed, kSpeed, 1e-15);
    EXPECT_EQ(k.current.x, 0.0);
    EXPECT_EQ(k.current.y, 0.0);
  }
}

TEST(EdgeTraverser, KinematicsCrabsIntoCrossCurrent) {
  {
    // Eastward edge, current (0.1, 0.3): c_perp = 0.3, ground speed 0.1 + 0.4, the
    // vehicle steers (0.4, -0.3) through the water: south of east, into the current.
    const EdgeTraverser tr(uniform(0.1, 0.3), paper_profiles(), default_settings());
    const auto k = tr.kinematics({0.0, 0.0}, {1.0, 0.0}, {0.5, 0.0}, 1.0, 3);
    EXPECT_NEAR(k.ground_speed, 0.5, 1e-15);
    EXPECT_NEAR(k.heading_deg, 90.0 + std::atan2(0.3, 0.4) * 180.0 / kPi, 1e-12);  // 126.87 degrees
    EXPECT_GT(k.heading_deg, 90.0);
    EXPECT_NEAR(k.current.x, 0.1, 1e-15);
    EXPECT_NEAR(k.current.y, 0.3, 1e-15);
  }
  // Random edges and currents: through-water velocity (V sin h, V cos h) plus the
  // current is the ground velocity g e along the edge.
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 4);
  std::uniform_real_distribution<double> ua(0.0, 2.0 * kPi), ur(0.0, 0.45), ut(0.0, 10.0);
  for (int i = 0; i < 200; ++i) {
    const double current_angle = ua(rng);
    const double current_speed = ur(rng);
    const Vec2 c{current_speed * std::cos(current_angle), current_speed * std::sin(current_angle)};
    const EdgeTraverser tr(uniform(c.x, c.y), paper_profiles(), default_settings());
    const double angle = ua(rng);
    const Vec2 a{1.0, -1.0};
    const Vec2 b{a.x + 0.7 * std::cos(angle), a.y + 0.7 * std::sin(angle)};
    const Vec2 e{std::cos(angle), std::sin(angle)};
    const auto k = tr.kinematics(a, b, a, ut(rng), 0);
    const double g = auvplan::dot(c, e) + std::sqrt(kSpeed * kSpeed - std::pow(auvplan::cross(e, c), 2));
    EXPECT_NEAR(k.ground_speed, g, 1e-14);
    const double h = k.heading_deg * kPi / 180.0;
    EXPECT_GE(k.heading_deg, 0.0);
    EXPECT_LT(k.heading_deg, 360.0);
    const Vec2 water{kSpeed * std::sin(h), kSpeed * std::cos(h)};
    EXPECT_NEAR(water.x + c.x, g * e.x, 1e-13);
    EXPECT_NEAR(water.y + c.y, g * e.y, 1e-13);
    // Crabbing: the heading's cross-track component cancels the current's.
    EXPECT_NEAR(auvplan::cross(e, water), -auvplan::cross(e, c), 1e-13);
    // And the ground speed is consistent with the closed-form edge time.
    TraverseCounters counters;
    EXPECT_NEAR(tr.travel_time(a, b, 0.0, 0, counters), 0.7 / g, 1e-12 * 0.7 / g);
  }
}

TEST(EdgeTraverser, KinematicsUsesTheProfileBandMean) {
  const auto jet = paper_jet();
  const auto profiles = paper_profiles();
  const EdgeTraverser tr(jet, profiles, default_settings());
  const Vec2 p{3.3, 0.4};
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const auto k = tr.kinematics({3.0, 0.0}, {3.9, 1.2}, p, 4.2, i);
    const Vec2 c = jet->band_mean(p.x, p.y, profiles[i].climb_to, profiles[i].dive_to, 4.2);
    EXPECT_EQ(k.current.x, c.x);
    EXPECT_EQ(k.current.y, c.y);
  }
  EXPECT_THROW((void)tr.kinematics({3.0, 0.0}, {3.9, 1.2}, p, 4.2, profiles.size()), std::out_of_range);
}

// ---------------------------------------------------------------------------
// Construction

TEST(EdgeTraverser, RejectsBadSettings) {
  const auto field = uniform(0.0, 0.0);
  const auto profiles = paper_profiles();
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  for (double speed : {0.0, -0.5, nan, inf}) {
    EXPECT_THROW(EdgeTraverser(field, profiles, settings(0.1, 1e-8, speed)), auvplan::InputError) << speed;
  }
  for (double max_step : {0.0, -0.1, nan, inf}) {
    EXPECT_THROW(EdgeTraverser(field, profiles, settings(max_step)), auvplan::InputError) << max_step;
  }
  for (double tolerance : {0.0, -1e-8, 0.01, 0.5, nan}) {
    EXPECT_THROW(EdgeTraverser(field, profiles, settings(0.1, tolerance)), auvplan::InputError) << tolerance;
  }
  for (int max_steps : {0, -1}) {
    TraverseSettings s = settings(0.1);
    s.max_steps = max_steps;
    EXPECT_THROW(EdgeTraverser(field, profiles, s), auvplan::InputError) << max_steps;
  }
  EXPECT_THROW(EdgeTraverser(nullptr, profiles, settings(0.1)), auvplan::Error);
  EXPECT_THROW(EdgeTraverser(field, {}, settings(0.1)), auvplan::Error);
  // The limits themselves: any tolerance in (0, 0.01), a single attempt.
  TraverseSettings edge_of_range = settings(0.1, 0.0099);
  edge_of_range.max_steps = 1;
  EXPECT_NO_THROW(EdgeTraverser(field, profiles, edge_of_range));
  EXPECT_NO_THROW(EdgeTraverser(field, profiles, settings(0.1, 1e-15)));
  const EdgeTraverser ok(field, profiles, default_settings());
  EXPECT_EQ(ok.profile_count(), 20u);
  EXPECT_EQ(ok.settings().max_step, kPaperSpacing);
  EXPECT_EQ(ok.settings().tolerance, kDefaultTolerance);
  EXPECT_EQ(ok.settings().max_steps, 100000);
  EXPECT_EQ(ok.field().model_name(), "uniform");
}

}  // namespace
