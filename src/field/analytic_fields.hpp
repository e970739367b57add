// The analytic current models. Internal header: the classes are final and their
// band_mean is defined inline, so the traversal kernel, which is instantiated per
// concrete model, calls it without virtual dispatch and can inline it.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "auvplan/field.hpp"

namespace auvplan::field {

/// Mean of max(1 - z/z_surface, 0) over [z_top, z_bottom]: the depth weight of
/// the paper's wind-driven surface layer (eq. 4), averaged over a yo-yo band.
inline double surface_layer_band_weight(double z_top, double z_bottom, double z_surface) noexcept {
  const auto weight = [z_surface](double z) { return std::max(1.0 - z / z_surface, 0.0); };
  const double width = z_bottom - z_top;
  if (width <= 1e-12 * std::max(1.0, z_surface)) return weight(z_top);
  if (z_top >= z_surface) return 0.0;
  const double lower = std::min(z_bottom, z_surface);
  // integral of (1 - z/zs) from z_top to lower
  const double integral = (lower - z_top) - (lower * lower - z_top * z_top) / (2.0 * z_surface);
  return integral / width;
}

/// Parameters of the meandering jet with a wind-driven surface layer, eqs. (1)-(6).
/// All dimensionless except the depths (m).
struct MeanderingJetParameters {
  double B0 = 1.2;           // mean meander amplitude
  double epsilon = 0.3;      // amplitude of the meander oscillation
  double omega = 0.4;        // angular frequency of the meander oscillation
  double theta = std::numbers::pi / 2.0;  // phase of the meander oscillation (rad)
  double k = 0.84;           // meander wavenumber
  double c = 0.12;           // meander phase speed (eastward)
  double W0 = 0.5;           // surface (wind) current amplitude
  double d = 2.0;            // wind frequency as a multiple of omega
  double z_surface = 15.0;   // depth at which the surface layer vanishes (m)
  double depth_max = 200.0;  // deepest depth the field describes (m)
};

class MeanderingJetField final : public CurrentField {
 public:
  explicit MeanderingJetField(const MeanderingJetParameters& p) : p_(p) {}

  /// Depth-independent jet velocity, u = -dphi/dy, v = dphi/dx, eq. (3), with the
  /// stream function's derivatives taken analytically.
  [[nodiscard]] Vec2 jet_velocity(double x, double y, double t) const noexcept {
    return jet_velocity_with_amplitude(x, y, t, meander_amplitude(t));
  }

  /// W(t) of eq. (5).
  [[nodiscard]] double wind_amplitude(double t) const noexcept {
    return p_.W0 * std::cos(p_.d * p_.omega * t);
  }
  /// B(t) of eq. (2).
  [[nodiscard]] double meander_amplitude(double t) const noexcept {
    return p_.B0 + p_.epsilon * std::cos(p_.omega * t + p_.theta);
  }

  /// The jet's two phases at (x, t), xi = k (x - c t) and phi = omega t + theta,
  /// with their sines and cosines: all of the band mean's trigonometry.
  struct Phases {
    double x = 0.0;
    double t = 0.0;
    double sin_xi = 0.0;
    double cos_xi = 1.0;
    double sin_phi = 0.0;
    double cos_phi = 1.0;
  };
  [[nodiscard]] Phases phases(double x, double t) const noexcept {
    const double xi = p_.k * (x - p_.c * t);
    const double phi = p_.omega * t + p_.theta;
    return {x, t, std::sin(xi), std::cos(xi), std::sin(phi), std::cos(phi)};
  }
  /// The phases at (x, t) from those at a nearby point by angle addition, with
  /// the small differences' sines and cosines as polynomials (a sincos costs
  /// several times more). Within a few units in the last place of phases(x, t);
  /// computed exactly when a difference exceeds the polynomials' range.
  [[nodiscard]] Phases phases_near(const Phases& near, double x, double t) const noexcept {
    const double dt = t - near.t;
    const double d_xi = p_.k * ((x - near.x) - p_.c * dt);
    const double d_phi = p_.omega * dt;
    if (!(std::abs(d_xi) <= small_angle_limit) || !(std::abs(d_phi) <= small_angle_limit)) return phases(x, t);
    Phases out{x, t, 0.0, 0.0, 0.0, 0.0};
    rotate(near.sin_xi, near.cos_xi, d_xi, out.sin_xi, out.cos_xi);
    rotate(near.sin_phi, near.cos_phi, d_phi, out.sin_phi, out.cos_phi);
    return out;
  }

  /// The band mean for a band of surface-layer weight `weight`
  /// (surface_layer_band_weight) at y and the phases of (x, t): the
  /// traversal's hot path. B(t) and W(t) share one sincos when d = 2
  /// (cos(2 omega t) from the double angle of omega t + theta); equal to
  /// band_mean up to rounding.
  [[nodiscard]] Vec2 band_mean_at(const Phases& ph, double y, double weight) const noexcept {
    double B = p_.B0 + p_.epsilon * ph.cos_phi;
    double W = 0.0;
    if (double_frequency_wind_) {
      const double s = ph.sin_phi;
      const double c = ph.cos_phi;
      // cos(2 omega t) = cos(2 phi) cos(2 theta) + sin(2 phi) sin(2 theta)
      W = p_.W0 * ((c - s) * (c + s) * cos_2theta_ + 2.0 * s * c * sin_2theta_);
    } else {
      W = weight != 0.0 ? wind_amplitude(ph.t) : 0.0;
    }
    Vec2 v = jet_velocity_from_phase(y, ph.sin_xi, ph.cos_xi, B);
    v.x += W * weight;
    return v;
  }
  [[nodiscard]] Vec2 band_mean_weighted(double x, double y, double t, double weight) const noexcept {
    return band_mean_at(phases(x, t), y, weight);
  }

  Vec2 velocity(double x, double y, double z, double t) const override {
    return band_mean_weighted(x, y, t, std::max(1.0 - z / p_.z_surface, 0.0));
  }

  Vec2 band_mean(double x, double y, double z_top, double z_bottom, double t) const override {
    return band_mean_weighted(x, y, t, surface_layer_band_weight(z_top, z_bottom, p_.z_surface));
  }

  double speed_bound(const Region& region) const override { return speed_bound_weighted(region, 1.0); }

  /// speed_bound for the band means of a band of surface-layer weight
  /// `weight` in [0, 1] (band_mean_weighted): the wind adds at most
  /// |W0| * weight, so a deep band's current is bounded by the jet's alone.
  [[nodiscard]] double speed_bound_weighted(const Region& region, double weight) const noexcept {
    const Vec2 c = component_bounds(region, weight);
    return std::hypot(c.x, c.y);
  }

  /// Bounds on |u| and |v| of the band means of weight `weight` in `region`:
  /// the current along a unit direction e is at most |e.x| u + |e.y| v.
  [[nodiscard]] Vec2 component_bounds(const Region& region, double weight) const noexcept {
    // |u_jet| = sech^2(eta)/D <= sech^2(eta). For v: |sech^2 * kB sin/D| < sech^2
    // and |k^3 B^2 sin cos / D^2| <= k^2 |B| / 2, times |sech^2(eta) eta|, which
    // is at most 0.4478 < 0.45 (at |eta| = 0.772) and falls beyond. Away from
    // the meander's reach |y| <= B_max, |eta| >= distance / D_max.
    const double b_max = std::abs(p_.B0) + std::abs(p_.epsilon);
    const double d_max = std::sqrt(1.0 + p_.k * p_.k * b_max * b_max);
    const double distance = std::max({0.0, region.y_min - b_max, -b_max - region.y_max});
    const double eta_min = distance / d_max;
    const double c = std::cosh(eta_min);
    const double sech2 = std::isfinite(c) ? 1.0 / (c * c) : 0.0;
    const double eta_sech2 = eta_min <= 0.78 ? 0.45 : eta_min * sech2;
    constexpr double margin = 1.0 + 1e-12;  // rounding of the terms above
    const double u_max = margin * sech2 + std::abs(p_.W0) * std::min(std::abs(weight), 1.0);
    const double v_max = margin * (sech2 + eta_sech2 * p_.k * p_.k * b_max / 2.0);
    return {u_max, v_max};
  }

  /// The jet's u = sech^2(eta)/D is never negative and v is bounded as in
  /// component_bounds; the wind adds W(t) times the band's surface-layer
  /// weight, |W| <= |W0|, so only the shallowest band of `bands` matters.
  ComponentRanges component_ranges(const Region& region, std::span<const DepthRange> bands) const override {
    double weight = bands.empty() ? 1.0 : 0.0;
    for (const DepthRange& b : bands) {
      weight = std::max(weight, std::abs(surface_layer_band_weight(b.top, b.bottom, p_.z_surface)));
    }
    const Vec2 jet = component_bounds(region, 0.0);
    const double wind = (1.0 + 1e-12) * std::abs(p_.W0) * weight;  // rounding of W(t) and of the sum
    return {-wind, jet.x + wind, -jet.y, jet.y};
  }

  DepthRange depth_range() const override { return {0.0, p_.depth_max}; }
  std::string model_name() const override { return "meandering_jet"; }
  [[nodiscard]] const MeanderingJetParameters& parameters() const noexcept { return p_; }

 private:
  // The jet of eq. (3) for a given meander amplitude B = B(t).
  [[nodiscard]] Vec2 jet_velocity_with_amplitude(double x, double y, double t, double B) const noexcept {
    const double xi = p_.k * (x - p_.c * t);
    return jet_velocity_from_phase(y, std::sin(xi), std::cos(xi), B);
  }
  // The same from sin and cos of the phase xi = k (x - c t).
  [[nodiscard]] Vec2 jet_velocity_from_phase(double y, double s, double cs, double B) const noexcept {
    const double kBs = p_.k * B * s;
    const double D2 = 1.0 + kBs * kBs;
    const double inv_D = 1.0 / std::sqrt(D2);
    const double eta = (y - B * cs) * inv_D;
    // sech^2(eta) = 4 q / (1 + q)^2 with q = exp(-2 |eta|): one exp, and no
    // cancellation in 1 - tanh^2 far from the jet's axis.
    const double q = std::exp(-2.0 * std::abs(eta));
    const double one_q = 1.0 + q;
    const double sech2 = 4.0 * q / (one_q * one_q);
    // d(eta)/dx = k B sin(xi) / D - eta * k^3 B^2 sin(xi) cos(xi) / D^2
    const double deta_dx = kBs * inv_D - eta * p_.k * kBs * (p_.k * B * cs) * (inv_D * inv_D);
    return {sech2 * inv_D, -sech2 * deta_dx};
  }

  // sin(a + d) and cos(a + d) from sin a, cos a and |d| <= small_angle_limit:
  // Taylor polynomials for sin d and cos d - 1 whose remainders (below
  // 0.5^15 / 15! and 0.5^16 / 16!) lie under half a unit in the last place.
  static constexpr double small_angle_limit = 0.5;
  static void rotate(double sin_a, double cos_a, double d, double& sin_out, double& cos_out) noexcept {
    const double d2 = d * d;
    const double sin_d =
        d * (1.0 + d2 * (-1.0 / 6.0 +
                         d2 * (1.0 / 120.0 +
                               d2 * (-1.0 / 5040.0 +
                                     d2 * (1.0 / 362880.0 + d2 * (-1.0 / 39916800.0 + d2 * (1.0 / 6227020800.0)))))));
    const double cos_d_minus_1 =
        d2 * (-0.5 + d2 * (1.0 / 24.0 +
                           d2 * (-1.0 / 720.0 +
                                 d2 * (1.0 / 40320.0 +
                                       d2 * (-1.0 / 3628800.0 +
                                             d2 * (1.0 / 479001600.0 + d2 * (-1.0 / 87178291200.0)))))));
    sin_out = sin_a + (sin_a * cos_d_minus_1 + cos_a * sin_d);
    cos_out = cos_a + (cos_a * cos_d_minus_1 - sin_a * sin_d);
  }

  MeanderingJetParameters p_;
  bool double_frequency_wind_ = p_.d == 2.0;
  double cos_2theta_ = std::cos(2.0 * p_.theta);
  double sin_2theta_ = std::sin(2.0 * p_.theta);
};

/// Spatially uniform current: u(t) = u + amplitude_u cos(omega t), v constant.
struct UniformParameters {
  double u = 0.0;            // mean eastward current (units/time)
  double v = 0.0;            // northward current (units/time)
  double amplitude_u = 0.0;  // amplitude of the oscillation of u (units/time)
  double omega = 0.0;        // angular frequency of the oscillation (rad/time)
  double depth_max = 200.0;  // deepest depth the field describes (m)
};

class UniformField final : public CurrentField {
 public:
  explicit UniformField(const UniformParameters& p) : p_(p) {}
  Vec2 velocity(double, double, double, double t) const override {
    return {p_.u + p_.amplitude_u * std::cos(p_.omega * t), p_.v};
  }
  Vec2 band_mean(double x, double y, double z_top, double, double t) const override {
    return velocity(x, y, z_top, t);
  }
  double speed_bound(const Region&) const override {
    return std::hypot(std::abs(p_.u) + std::abs(p_.amplitude_u), p_.v);
  }
  ComponentRanges component_ranges(const Region&, std::span<const DepthRange>) const override {
    const double a = std::abs(p_.amplitude_u);
    const double margin = 1e-12 * (std::abs(p_.u) + a);  // rounding of u + a cos(omega t)
    return {p_.u - a - margin, p_.u + a + margin, p_.v, p_.v};
  }
  DepthRange depth_range() const override { return {0.0, p_.depth_max}; }
  std::string model_name() const override { return "uniform"; }
  [[nodiscard]] const UniformParameters& parameters() const noexcept { return p_; }

 private:
  UniformParameters p_;
};

/// Steady linear shear u = shear * y, v = 0 (Zermelo's classic test case).
struct LinearShearParameters {
  double shear = 0.0;        // du/dy (1/time)
  double depth_max = 200.0;  // deepest depth the field describes (m)
};

class LinearShearField final : public CurrentField {
 public:
  explicit LinearShearField(const LinearShearParameters& p) : p_(p) {}
  Vec2 velocity(double, double y, double, double) const override { return {p_.shear * y, 0.0}; }
  Vec2 band_mean(double x, double y, double z_top, double, double t) const override {
    return velocity(x, y, z_top, t);
  }
  double speed_bound(const Region& r) const override {
    return std::abs(p_.shear) * std::max(std::abs(r.y_min), std::abs(r.y_max));
  }
  ComponentRanges component_ranges(const Region& r, std::span<const DepthRange>) const override {
    const double a = p_.shear * r.y_min;
    const double b = p_.shear * r.y_max;
    return {std::min(a, b), std::max(a, b), 0.0, 0.0};  // u linear in y: extremes at the box's edges
  }
  DepthRange depth_range() const override { return {0.0, p_.depth_max}; }
  std::string model_name() const override { return "linear_shear"; }
  [[nodiscard]] const LinearShearParameters& parameters() const noexcept { return p_; }

 private:
  LinearShearParameters p_;
};

}  // namespace auvplan::field
