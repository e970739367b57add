// Unit tests of the current fields: the meandering jet of eqs. (1)-(6) against
// its stream function, band means against quadrature, speed bounds against
// sampling, the simple models against their formulas, and make_field's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/field.hpp"
#include "field/analytic_fields.hpp"
#include "test_support.hpp"

namespace {

using auvplan::CurrentConfig;
using auvplan::CurrentField;
using auvplan::Vec2;
using auvplan::field::MeanderingJetField;
using auvplan::field::MeanderingJetParameters;

constexpr double kPi = std::numbers::pi;

CurrentConfig config(const std::string& model, std::vector<std::pair<std::string, double>> parameters = {}) {
  CurrentConfig c;
  c.model = model;
  c.parameters = std::move(parameters);
  return c;
}

// The stream function of eq. (1), with B(t) of eq. (2), written out here.
double phi(const MeanderingJetParameters& p, double x, double y, double t) {
  const double B = p.B0 + p.epsilon * std::cos(p.omega * t + p.theta);
  const double xi = p.k * (x - p.c * t);
  const double s = std::sin(xi);
  return 1.0 - std::tanh((y - B * std::cos(xi)) / std::sqrt(1.0 + p.k * p.k * B * B * s * s));
}

// Sixth-order central difference of f at x.
template <class F>
double derivative(F f, double x, double h) {
  return (f(x + 3.0 * h) - 9.0 * f(x + 2.0 * h) + 45.0 * f(x + h) - 45.0 * f(x - h) + 9.0 * f(x - 2.0 * h) -
          f(x - 3.0 * h)) /
         (60.0 * h);
}

// Composite Simpson rule with n (even) intervals.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

// Mean of velocity() over [top, bottom] by quadrature, split at the kink of the
// surface layer so that Simpson's rule is exact on each piece.
Vec2 quadrature_band_mean(const CurrentField& f, double x, double y, double top, double bottom, double t,
                          double z_surface) {
  std::vector<double> cuts{top};
  if (top < z_surface && z_surface < bottom) cuts.push_back(z_surface);
  cuts.push_back(bottom);
  Vec2 sum{};
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    sum.x += simpson([&](double z) { return f.velocity(x, y, z, t).x; }, cuts[i], cuts[i + 1], 200);
    sum.y += simpson([&](double z) { return f.velocity(x, y, z, t).y; }, cuts[i], cuts[i + 1], 200);
  }
  return {sum.x / (bottom - top), sum.y / (bottom - top)};
}

// Mean of max(1 - z/zs, 0) over [a, b], by cases.
double expected_band_weight(double a, double b, double zs) {
  if (b == a) return std::max(1.0 - a / zs, 0.0);
  if (a >= zs) return 0.0;
  if (b <= zs) return 1.0 - (a + b) / (2.0 * zs);
  return (zs - a) * (zs - a) / (2.0 * zs * (b - a));
}

bool mentions(const std::string& message, const std::string& word) {
  return message.find(word) != std::string::npos;
}

// Runs make_field and returns the InputError's message ("" when nothing was thrown).
std::string make_field_error(const CurrentConfig& c) {
  try {
    (void)auvplan::make_field(c);
  } catch (const auvplan::InputError& e) {
    EXPECT_EQ(e.code(), auvplan::ErrorCode::invalid_input);
    return e.what();
  }
  return "";
}

MeanderingJetParameters random_jet_parameters(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  MeanderingJetParameters p;
  p.B0 = 0.3 + 1.7 * u01(rng);
  p.epsilon = 0.6 * u01(rng);
  p.omega = 0.1 + u01(rng);
  p.theta = 2.0 * kPi * u01(rng);
  p.k = 0.2 + 2.8 * u01(rng);
  p.c = -0.3 + 0.6 * u01(rng);
  p.W0 = -1.0 + 2.0 * u01(rng);
  p.d = 0.5 + 3.0 * u01(rng);
  p.z_surface = 5.0 + 40.0 * u01(rng);
  return p;
}

// ---------------------------------------------------------------------------
// Meandering jet

TEST(FieldMeanderingJet, VelocityIsTheStreamFunctionsDerivatives) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-2.0, 12.0), uy(-5.0, 5.0), ut(0.0, 40.0);
  for (int set = 0; set < 20; ++set) {
    const MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    const MeanderingJetField jet(p);
    for (int i = 0; i < 100; ++i) {
      const double x = ux(rng);
      const double y = uy(rng);
      const double t = ut(rng);
      const double h = 1e-3;
      const double dphi_dx = derivative([&](double s) { return phi(p, s, y, t); }, x, h);
      const double dphi_dy = derivative([&](double s) { return phi(p, x, s, t); }, y, h);
      const Vec2 v = jet.jet_velocity(x, y, t);
      EXPECT_NEAR(v.x, -dphi_dy, 1e-8) << "set " << set << " at (" << x << ", " << y << ", t=" << t << ")";
      EXPECT_NEAR(v.y, dphi_dx, 1e-8) << "set " << set << " at (" << x << ", " << y << ", t=" << t << ")";
      // Below the surface layer velocity() is the jet alone.
      const Vec2 deep = jet.velocity(x, y, p.z_surface + 10.0, t);
      EXPECT_EQ(deep.x, v.x);
      EXPECT_EQ(deep.y, v.y);
    }
  }
}

// With d = 2 the field takes B(t) and W(t) from one sine-cosine pair (the
// double angle), and sech^2 from one exponential: the same as eqs. (2), (3)
// and (5) written with cos and tanh, up to rounding.
TEST(FieldMeanderingJet, SharedTrigonometryIsTheEquations) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 2);
  std::uniform_real_distribution<double> ux(-2.0, 12.0), uy(-5.0, 5.0), ut(0.0, 400.0), uw(0.0, 1.0);
  for (int set = 0; set < 20; ++set) {
    MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    if (set % 2 == 1) p.d = 2.0;
    const MeanderingJetField jet(p);
    for (int i = 0; i < 200; ++i) {
      const double x = ux(rng);
      const double y = uy(rng);
      const double t = ut(rng);
      const double w = uw(rng);
      const double B = p.B0 + p.epsilon * std::cos(p.omega * t + p.theta);
      const double xi = p.k * (x - p.c * t);
      const double D = std::sqrt(1.0 + std::pow(p.k * B * std::sin(xi), 2));
      const double eta = (y - B * std::cos(xi)) / D;
      const double th = std::tanh(eta);
      const double u_jet = (1.0 - th * th) / D;
      const double W = p.W0 * std::cos(p.d * p.omega * t);
      const Vec2 v = jet.band_mean_weighted(x, y, t, w);
      EXPECT_NEAR(v.x, u_jet + w * W, 1e-13) << "set " << set << " d " << p.d << " t " << t;
      EXPECT_NEAR(v.x - w * W, jet.jet_velocity(x, y, t).x, 1e-13);
      EXPECT_EQ(v.y, jet.jet_velocity(x, y, t).y);
    }
  }
}

// The traversal takes the phases inside a step from the step's start by angle
// addition: within a few ulp of computing them, and computed exactly beyond
// the polynomials' range.
TEST(FieldMeanderingJet, PhasesNearAPointAreThePhasesThere) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 3);
  std::uniform_real_distribution<double> ux(-2.0, 12.0), uy(-5.0, 5.0), ut(0.0, 400.0), ud(-1.0, 1.0);
  double worst = 0.0;
  for (int set = 0; set < 10; ++set) {
    const MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    const MeanderingJetField jet(p);
    for (int i = 0; i < 500; ++i) {
      const double x = ux(rng);
      const double t = ut(rng);
      const double scale = i % 5 == 0 ? 5.0 : 0.4;  // every fifth beyond the polynomials' range
      const double x2 = x + scale * ud(rng);
      const double t2 = t + scale * ud(rng);
      const auto near = jet.phases(x, t);
      const auto exact = jet.phases(x2, t2);
      const auto moved = jet.phases_near(near, x2, t2);
      EXPECT_EQ(moved.x, x2);
      EXPECT_EQ(moved.t, t2);
      // phases() rounds the phases themselves (an ulp of |xi| or |phi|); the
      // polynomials add a few ulp of 1.
      const double xi = p.k * (x2 - p.c * t2);
      const double phi = p.omega * t2 + p.theta;
      const double tolerance = 4e-16 * (std::abs(xi) + std::abs(phi)) + 4e-15;
      for (const auto& [a, b] : {std::pair{moved.sin_xi, exact.sin_xi}, std::pair{moved.cos_xi, exact.cos_xi},
                                 std::pair{moved.sin_phi, exact.sin_phi}, std::pair{moved.cos_phi, exact.cos_phi}}) {
        EXPECT_NEAR(a, b, tolerance) << "set " << set << " x " << x << " -> " << x2 << " t " << t << " -> " << t2;
        worst = std::max(worst, std::abs(a - b));
      }
      const double y = uy(rng);
      const Vec2 v = jet.band_mean_at(moved, y, 0.5);
      const Vec2 w = jet.band_mean_weighted(x2, y, t2, 0.5);
      // The velocity's derivatives along the phases are a few units at most.
      EXPECT_NEAR(v.x, w.x, 100.0 * tolerance);
      EXPECT_NEAR(v.y, w.y, 100.0 * tolerance);
    }
    // Far away in x or in t, the phases are computed: the same bits.
    const auto near = jet.phases(1.0, 2.0);
    for (const auto& [x2, t2] : {std::pair{9.0, 2.0}, std::pair{1.0, 200.0}}) {
      const auto far = jet.phases_near(near, x2, t2);
      const auto exact = jet.phases(x2, t2);
      EXPECT_EQ(far.sin_xi, exact.sin_xi);
      EXPECT_EQ(far.cos_xi, exact.cos_xi);
      EXPECT_EQ(far.sin_phi, exact.sin_phi);
      EXPECT_EQ(far.cos_phi, exact.cos_phi);
    }
  }
  EXPECT_GT(worst, 0.0);  // the polynomials did run (and differ in the last bits)
}

TEST(FieldMeanderingJet, SurfaceLayerIsEquationsFourToSix) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 1);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-4.0, 4.0), uz(0.0, 200.0), ut(0.0, 40.0);
  for (int set = 0; set < 10; ++set) {
    const MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    const MeanderingJetField jet(p);
    for (int i = 0; i < 100; ++i) {
      const double x = ux(rng);
      const double y = uy(rng);
      const double z = i % 4 == 0 ? uz(rng) * p.z_surface / 200.0 : uz(rng);
      const double t = ut(rng);
      const double W = p.W0 * std::cos(p.d * p.omega * t);
      EXPECT_NEAR(jet.wind_amplitude(t), W, 1e-15);
      EXPECT_NEAR(jet.meander_amplitude(t), p.B0 + p.epsilon * std::cos(p.omega * t + p.theta), 1e-15);
      const Vec2 base = jet.jet_velocity(x, y, t);
      const Vec2 v = jet.velocity(x, y, z, t);
      // 1e-14: with d = 2 the field takes W(t) from the double angle of omega t + theta (rounding only).
      EXPECT_NEAR(v.x, base.x + W * std::max(1.0 - z / p.z_surface, 0.0), 1e-14);
      EXPECT_EQ(v.y, base.y);
    }
    // At the surface the full wind amplitude adds to u; at z_surface none of it.
    EXPECT_NEAR(jet.velocity(1.0, 0.5, 0.0, 2.0).x - jet.jet_velocity(1.0, 0.5, 2.0).x, jet.wind_amplitude(2.0),
                1e-15);
    EXPECT_EQ(jet.velocity(1.0, 0.5, p.z_surface, 2.0).x, jet.jet_velocity(1.0, 0.5, 2.0).x);
  }
}

TEST(FieldMeanderingJet, IsDivergenceFree) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 2);
  std::uniform_real_distribution<double> ux(-2.0, 12.0), uy(-5.0, 5.0), uz(0.0, 200.0), ut(0.0, 40.0);
  for (int set = 0; set < 10; ++set) {
    const MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    const MeanderingJetField jet(p);
    for (int i = 0; i < 100; ++i) {
      const double x = ux(rng);
      const double y = uy(rng);
      const double z = i % 2 == 0 ? 0.5 * p.z_surface * (uz(rng) / 200.0) : uz(rng);
      const double t = ut(rng);
      const double h = 1e-3;
      const double du_dx = derivative([&](double s) { return jet.velocity(s, y, z, t).x; }, x, h);
      const double dv_dy = derivative([&](double s) { return jet.velocity(x, s, z, t).y; }, y, h);
      EXPECT_NEAR(du_dx + dv_dy, 0.0, 1e-8) << "set " << set << " at (" << x << ", " << y << ", " << z << ", " << t
                                             << "): du/dx " << du_dx << " dv/dy " << dv_dy;
    }
  }
}

TEST(FieldMeanderingJet, BandMeanMatchesQuadrature) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 3);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-4.0, 4.0), ut(0.0, 40.0);
  const MeanderingJetParameters p;  // z_surface = 15 m
  const MeanderingJetField jet(p);
  const struct {
    double top, bottom;
  } bands[] = {
      {0.0, 10.0},  {2.0, 14.9},  {0.0, 15.0},     // above z_surface
      {0.0, 200.0}, {10.0, 50.0}, {14.0, 16.0},    // across it
      {13.3333333333, 200.0}, {0.0, 50.0},         // Table I bands that cross it
      {15.0, 65.0}, {26.6666666667, 200.0}, {40.0, 110.0},  // at or below it
  };
  for (const auto& band : bands) {
    for (int i = 0; i < 20; ++i) {
      const double x = ux(rng);
      const double y = uy(rng);
      const double t = ut(rng);
      const Vec2 mean = jet.band_mean(x, y, band.top, band.bottom, t);
      const Vec2 quad = quadrature_band_mean(jet, x, y, band.top, band.bottom, t, p.z_surface);
      EXPECT_NEAR(mean.x, quad.x, 1e-13) << "band [" << band.top << ", " << band.bottom << "]";
      EXPECT_NEAR(mean.y, quad.y, 1e-13) << "band [" << band.top << ", " << band.bottom << "]";
      if (band.top >= p.z_surface) {
        EXPECT_EQ(mean.x, jet.jet_velocity(x, y, t).x) << "no wind below z_surface";
      }
    }
  }
  // A plain Simpson rule across the kink, without the split, still agrees to its
  // own (second-order) accuracy: the comparison is not rigged by the split.
  const Vec2 mean = jet.band_mean(3.0, 0.5, 0.0, 200.0, 1.0);
  const double plain = simpson([&](double z) { return jet.velocity(3.0, 0.5, z, 1.0).x; }, 0.0, 200.0, 20000) / 200.0;
  EXPECT_NEAR(mean.x, plain, 1e-6);
}

TEST(FieldMeanderingJet, ZeroWidthBandIsThePointVelocity) {
  const MeanderingJetField jet(MeanderingJetParameters{});
  for (double z : {0.0, 5.0, 14.999, 15.0, 15.001, 100.0, 200.0}) {
    for (double t : {0.0, 1.3, 7.7}) {
      const Vec2 mean = jet.band_mean(2.5, -0.3, z, z, t);
      const Vec2 point = jet.velocity(2.5, -0.3, z, t);
      EXPECT_NEAR(mean.x, point.x, 1e-15) << "z " << z << " t " << t;
      EXPECT_EQ(mean.y, point.y);
    }
  }
}

TEST(FieldMeanderingJet, SurfaceLayerBandWeightClosedForm) {
  using auvplan::field::surface_layer_band_weight;
  // Hand-computed values for z_surface = 15 m.
  EXPECT_NEAR(surface_layer_band_weight(0.0, 15.0, 15.0), 0.5, 1e-15);
  EXPECT_NEAR(surface_layer_band_weight(0.0, 30.0, 15.0), 0.25, 1e-15);
  EXPECT_NEAR(surface_layer_band_weight(0.0, 200.0, 15.0), 7.5 / 200.0, 1e-15);
  EXPECT_NEAR(surface_layer_band_weight(0.0, 50.0, 15.0), 0.15, 1e-15);
  EXPECT_NEAR(surface_layer_band_weight(5.0, 10.0, 15.0), 0.5, 1e-15);
  EXPECT_NEAR(surface_layer_band_weight(10.0, 20.0, 15.0), 25.0 / 300.0, 1e-15);
  EXPECT_EQ(surface_layer_band_weight(15.0, 200.0, 15.0), 0.0);
  EXPECT_EQ(surface_layer_band_weight(40.0, 110.0, 15.0), 0.0);
  EXPECT_NEAR(surface_layer_band_weight(0.0, 0.0, 15.0), 1.0, 1e-15);
  EXPECT_NEAR(surface_layer_band_weight(5.0, 5.0, 15.0), 2.0 / 3.0, 1e-15);
  EXPECT_EQ(surface_layer_band_weight(20.0, 20.0, 15.0), 0.0);

  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 4);
  std::uniform_real_distribution<double> uz(0.0, 200.0), us(1.0, 60.0);
  for (int i = 0; i < 2000; ++i) {
    double a = uz(rng);
    double b = uz(rng);
    if (a > b) std::swap(a, b);
    if (i % 10 == 0) b = a;  // zero width
    const double zs = us(rng);
    const double w = surface_layer_band_weight(a, b, zs);
    EXPECT_NEAR(w, expected_band_weight(a, b, zs), 1e-12) << "[" << a << ", " << b << "] zs " << zs;
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
    // Continuity as the band shrinks towards a point (the weight changes by at
    // most width / (2 zs) from its value at the top).
    const double narrow = surface_layer_band_weight(a, a + 1e-4, zs);
    EXPECT_NEAR(narrow, expected_band_weight(a, a + 1e-4, zs), 1e-10) << "[" << a << ", +1e-4] zs " << zs;
    EXPECT_NEAR(narrow, std::max(1.0 - a / zs, 0.0), 1e-4 / (2.0 * zs) + 1e-10);
  }
}

TEST(FieldMeanderingJet, PaperParametersAreTheDefaults) {
  const auto field = auvplan::make_field(config("meandering_jet"));
  ASSERT_NE(field, nullptr);
  EXPECT_EQ(field->model_name(), "meandering_jet");
  const auto* jet = dynamic_cast<const MeanderingJetField*>(field.get());
  ASSERT_NE(jet, nullptr);
  const MeanderingJetParameters& p = jet->parameters();
  EXPECT_EQ(p.B0, 1.2);
  EXPECT_EQ(p.epsilon, 0.3);
  EXPECT_EQ(p.omega, 0.4);
  EXPECT_EQ(p.theta, kPi / 2.0);
  EXPECT_EQ(p.k, 0.84);
  EXPECT_EQ(p.c, 0.12);
  EXPECT_EQ(p.W0, 0.5);
  EXPECT_EQ(p.d, 2.0);
  EXPECT_EQ(p.z_surface, 15.0);
  EXPECT_EQ(field->depth_range().top, 0.0);
  EXPECT_EQ(field->depth_range().bottom, 200.0);
  // A default CurrentConfig is the same model.
  EXPECT_EQ(auvplan::make_field(CurrentConfig{})->model_name(), "meandering_jet");

  // The documented defaults agree.
  const auto info = auvplan::model_parameters("meandering_jet");
  const std::vector<std::pair<std::string, double>> expected{
      {"B0", 1.2}, {"epsilon", 0.3}, {"omega", 0.4}, {"theta", kPi / 2.0}, {"k", 0.84},
      {"c", 0.12}, {"W0", 0.5},      {"d", 2.0},     {"z_surface", 15.0}};
  for (const auto& [name, value] : expected) {
    const auto it = std::find_if(info.begin(), info.end(), [&](const auto& row) { return row.name == name; });
    ASSERT_NE(it, info.end()) << name;
    EXPECT_EQ(it->default_value, value) << name;
  }

  // The paper's field, checked at one point against the stream function.
  const double x = 3.1, y = 0.7, t = 2.2;
  const double h = 1e-3;
  const Vec2 v = field->velocity(x, y, 100.0, t);
  EXPECT_NEAR(v.x, -derivative([&](double s) { return phi(p, x, s, t); }, y, h), 1e-8);
  EXPECT_NEAR(v.y, derivative([&](double s) { return phi(p, s, y, t); }, x, h), 1e-8);
}

TEST(FieldMeanderingJet, ParametersOverrideDefaults) {
  const auto field = auvplan::make_field(config("meandering_jet", {{"B0", 2.0}, {"W0", -0.25}, {"z_surface", 30.0}}));
  const auto& p = dynamic_cast<const MeanderingJetField&>(*field).parameters();
  EXPECT_EQ(p.B0, 2.0);
  EXPECT_EQ(p.W0, -0.25);
  EXPECT_EQ(p.z_surface, 30.0);
  EXPECT_EQ(p.k, 0.84);  // untouched
}

// ---------------------------------------------------------------------------
// Speed bounds

// Largest speed seen over many samples of the region, all depths and times.
double sampled_max_speed(const CurrentField& f, const auvplan::Region& r, std::mt19937_64& rng, int samples) {
  std::uniform_real_distribution<double> ux(r.x_min, r.x_max), uy(r.y_min, r.y_max), uz(0.0, 1.0), ut(0.0, 100.0);
  const double depth = f.depth_range().bottom;
  double best = 0.0;
  for (int i = 0; i < samples; ++i) {
    // Half the depths near the surface, where the surface layer is strongest.
    const double z = i % 2 == 0 ? uz(rng) * depth : uz(rng) * uz(rng) * 5.0;
    best = std::max(best, auvplan::norm(f.velocity(ux(rng), uy(rng), z, ut(rng))));
  }
  return best;
}

TEST(FieldSpeedBound, MeanderingJetBoundIsNeverExceeded) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 5);
  const auvplan::Region region{0.0, 10.0, -4.0, 4.0};
  for (int set = 0; set < 20; ++set) {
    MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    if (set == 1) {  // a sharply bent jet: large k B, where v is largest
      p.k = 3.0;
      p.B0 = 2.0;
      p.epsilon = 0.5;
    }
    const MeanderingJetField jet(p);
    const double bound = jet.speed_bound(region);
    double seen = sampled_max_speed(jet, region, rng, 20000);
    // Also sample right at the jet core, across eta in [-3, 3], where |v| peaks.
    std::uniform_real_distribution<double> ux(0.0, 10.0), ueta(-3.0, 3.0), ut(0.0, 100.0), uz(0.0, 1.0);
    for (int i = 0; i < 20000; ++i) {
      const double x = ux(rng);
      const double t = ut(rng);
      const double B = jet.meander_amplitude(t);
      const double xi = p.k * (x - p.c * t);
      const double D = std::sqrt(1.0 + std::pow(p.k * B * std::sin(xi), 2));
      const double y = B * std::cos(xi) + D * ueta(rng);
      seen = std::max(seen, auvplan::norm(jet.velocity(x, y, uz(rng) * p.z_surface * 0.2, t)));
    }
    EXPECT_GE(bound, seen) << "set " << set;
    EXPECT_GT(seen, 0.0);
  }
}

// The band bound for a surface-layer weight (and its per-component form):
// never exceeded by band means of that weight (sampled on the jet's core and around it), no larger than the
// field's bound, equal to it at weight 1, and free of the wind at weight 0.
TEST(FieldSpeedBound, MeanderingJetBandBoundIsNeverExceeded) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 11);
  const auvplan::Region region{0.0, 10.0, -4.0, 4.0};
  for (int set = 0; set < 10; ++set) {
    const MeanderingJetParameters p = set == 0 ? MeanderingJetParameters{} : random_jet_parameters(rng);
    const MeanderingJetField jet(p);
    EXPECT_EQ(jet.speed_bound_weighted(region, 1.0), jet.speed_bound(region)) << "set " << set;
    MeanderingJetParameters still = p;
    still.W0 = 0.0;
    EXPECT_EQ(jet.speed_bound_weighted(region, 0.0), MeanderingJetField(still).speed_bound(region)) << "set " << set;
    std::uniform_real_distribution<double> ux(0.0, 10.0), ueta(-3.0, 3.0), uy(-4.0, 4.0), ut(0.0, 100.0),
        uw(0.0, 1.0);
    for (int i = 0; i < 5000; ++i) {
      const double weight = i % 4 == 0 ? 0.0 : uw(rng);
      const double x = ux(rng);
      const double t = ut(rng);
      const double B = jet.meander_amplitude(t);
      const double xi = p.k * (x - p.c * t);
      const double D = std::sqrt(1.0 + std::pow(p.k * B * std::sin(xi), 2));
      const double y = i % 2 == 0 ? uy(rng) : B * std::cos(xi) + D * ueta(rng);
      const double bound = jet.speed_bound_weighted(region, weight);
      const auvplan::Vec2 c = jet.band_mean_weighted(x, y, t, weight);
      ASSERT_LE(bound, jet.speed_bound(region));
      ASSERT_GE(bound, auvplan::norm(c))
          << "set " << set << " weight " << weight << " at (" << x << ", " << y << ", " << t << ")";
      const auvplan::Vec2 components = jet.component_bounds(region, weight);
      ASSERT_GE(components.x, std::abs(c.x));
      ASSERT_GE(components.y, std::abs(c.y));
    }
  }
}

TEST(FieldSpeedBound, UniformAndShearBoundsAreTrueBounds) {
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 6);
  std::uniform_real_distribution<double> uc(-1.0, 1.0), uw(0.0, 3.0);
  const auvplan::Region region{-3.0, 7.0, -2.5, 4.0};
  for (int i = 0; i < 20; ++i) {
    const double u = uc(rng), v = uc(rng), a = uc(rng), w = uw(rng);
    const auto f = auvplan::make_field(config("uniform", {{"u", u}, {"v", v}, {"amplitude_u", a}, {"omega", w}}));
    const double bound = f->speed_bound(region);
    EXPECT_GE(bound, sampled_max_speed(*f, region, rng, 2000));
    // The bound is reached where cos(omega t) = +-1 (t = 0 or pi/omega).
    const double peak = std::max(auvplan::norm(f->velocity(0.0, 0.0, 0.0, 0.0)),
                                 auvplan::norm(f->velocity(0.0, 0.0, 0.0, kPi / w)));
    EXPECT_NEAR(bound, peak, 1e-15);
    EXPECT_GE(bound, peak);

    const double shear = 2.0 * uc(rng);
    const auto s = auvplan::make_field(config("linear_shear", {{"shear", shear}}));
    const double shear_bound = s->speed_bound(region);
    EXPECT_GE(shear_bound, sampled_max_speed(*s, region, rng, 2000));
    EXPECT_GE(shear_bound, auvplan::norm(s->velocity(0.0, region.y_max, 0.0, 0.0)));
    EXPECT_GE(shear_bound, auvplan::norm(s->velocity(0.0, region.y_min, 0.0, 0.0)));
    EXPECT_NEAR(shear_bound, std::abs(shear) * 4.0, 1e-15);  // reached at y_max = 4
  }
}

// ---------------------------------------------------------------------------
// Simple models

TEST(FieldUniform, MatchesItsFormula) {
  const auto f = auvplan::make_field(config("uniform", {{"u", 0.3}, {"v", -0.2}, {"amplitude_u", 0.1}, {"omega", 0.7}}));
  EXPECT_EQ(f->model_name(), "uniform");
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 7);
  std::uniform_real_distribution<double> ux(-10.0, 10.0), uz(0.0, 200.0), ut(0.0, 50.0);
  for (int i = 0; i < 200; ++i) {
    const double x = ux(rng), y = ux(rng), z = uz(rng), z2 = uz(rng), t = ut(rng);
    const Vec2 v = f->velocity(x, y, z, t);
    EXPECT_NEAR(v.x, 0.3 + 0.1 * std::cos(0.7 * t), 1e-15);
    EXPECT_EQ(v.y, -0.2);
    const Vec2 m = f->band_mean(x, y, std::min(z, z2), std::max(z, z2), t);
    EXPECT_EQ(m.x, v.x);
    EXPECT_EQ(m.y, v.y);
  }
  // All parameters default to 0: still water.
  const auto still = auvplan::make_field(config("uniform"));
  EXPECT_EQ(still->velocity(1.0, 2.0, 3.0, 4.0).x, 0.0);
  EXPECT_EQ(still->velocity(1.0, 2.0, 3.0, 4.0).y, 0.0);
  EXPECT_EQ(still->speed_bound({0.0, 1.0, 0.0, 1.0}), 0.0);
}

TEST(FieldLinearShear, MatchesItsFormula) {
  const auto f = auvplan::make_field(config("linear_shear", {{"shear", -0.35}}));
  EXPECT_EQ(f->model_name(), "linear_shear");
  for (double y : {-4.0, -1.25, 0.0, 0.5, 3.0}) {
    for (double t : {0.0, 3.0}) {
      const Vec2 v = f->velocity(7.0, y, 20.0, t);
      EXPECT_NEAR(v.x, -0.35 * y, 1e-15);
      EXPECT_EQ(v.y, 0.0);
      const Vec2 m = f->band_mean(-2.0, y, 0.0, 200.0, t);
      EXPECT_EQ(m.x, v.x);
      EXPECT_EQ(m.y, 0.0);
    }
  }
  const auto depth = auvplan::make_field(config("linear_shear", {{"shear", 1.0}, {"depth_max", 500.0}}));
  EXPECT_EQ(depth->depth_range().bottom, 500.0);
}

// ---------------------------------------------------------------------------
// make_field

TEST(FieldFactory, RejectsUnknownModel) {
  CurrentConfig c = config("gulf_stream");
  c.source = "mission.xml:7";
  const std::string message = make_field_error(c);
  EXPECT_TRUE(mentions(message, "gulf_stream")) << message;
  EXPECT_TRUE(mentions(message, "mission.xml:7")) << message;
  EXPECT_FALSE(make_field_error(config("")).empty());
  EXPECT_FALSE(make_field_error(config("Meandering_Jet")).empty());
}

TEST(FieldFactory, RejectsUnknownParameters) {
  const struct {
    std::string model, parameter;
  } cases[] = {{"meandering_jet", "B1"}, {"meandering_jet", "shear"}, {"uniform", "B0"},
               {"uniform", "w"},         {"linear_shear", "u"},       {"linear_shear", "Shear"}};
  for (const auto& c : cases) {
    const std::string message = make_field_error(config(c.model, {{c.parameter, 1.0}}));
    EXPECT_TRUE(mentions(message, "'" + c.parameter + "'")) << c.model << ": " << message;
  }
}

TEST(FieldFactory, RejectsOutOfRangeParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    std::string model, parameter;
    double value;
  } cases[] = {
      {"meandering_jet", "z_surface", 0.0},   {"meandering_jet", "z_surface", -15.0},
      {"meandering_jet", "depth_max", 0.0},   {"meandering_jet", "k", nan},
      {"meandering_jet", "B0", inf},          {"meandering_jet", "W0", -inf},
      {"meandering_jet", "z_surface", nan},   {"uniform", "depth_max", -1.0},
      {"uniform", "u", nan},                  {"uniform", "omega", inf},
      {"linear_shear", "depth_max", 0.0},     {"linear_shear", "shear", nan},
  };
  for (const auto& c : cases) {
    const std::string message = make_field_error(config(c.model, {{c.parameter, c.value}}));
    EXPECT_TRUE(mentions(message, "'" + c.parameter + "'")) << c.model << " " << c.parameter << ": " << message;
  }
  // The error names the bad one, not its good neighbours.
  const std::string message = make_field_error(config("meandering_jet", {{"B0", 1.0}, {"z_surface", -1.0}}));
  EXPECT_TRUE(mentions(message, "'z_surface'")) << message;
  EXPECT_FALSE(mentions(message, "'B0'")) << message;
  // Zero and negative values are fine where the model allows them.
  EXPECT_NO_THROW((void)auvplan::make_field(config("meandering_jet", {{"epsilon", 0.0}, {"c", -0.1}, {"W0", -0.5}})));
  EXPECT_NO_THROW((void)auvplan::make_field(config("uniform", {{"u", -0.4}, {"omega", 0.0}})));
}

TEST(FieldFactory, ListsModelsAndParameters) {
  const auto names = auvplan::analytic_model_names();
  for (const std::string model : {"meandering_jet", "uniform", "linear_shear"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), model), names.end()) << model;
    const auto info = auvplan::model_parameters(model);
    EXPECT_FALSE(info.empty()) << model;
    EXPECT_EQ(auvplan::make_field(config(model))->model_name(), model);
    // Every listed parameter is accepted at its default value.
    std::vector<std::pair<std::string, double>> all;
    for (const auto& row : info) all.emplace_back(row.name, row.default_value);
    EXPECT_NO_THROW((void)auvplan::make_field(config(model, all))) << model;
  }
  EXPECT_TRUE(auvplan::model_parameters("gulf_stream").empty());
}

}  // namespace
