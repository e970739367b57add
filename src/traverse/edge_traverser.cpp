#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "auvplan/error.hpp"
#include "auvplan/traverse.hpp"
#include "field/analytic_fields.hpp"
#include "field/netcdf_field.hpp"

namespace auvplan {
namespace {

struct GroundSpeed {
  double value;
  bool feasible;
};

// Ground speed along unit direction e for current c and speed through water V.
inline GroundSpeed ground_speed(Vec2 c, Vec2 e, double V) noexcept {
  const double c_par = dot(c, e);
  const double c_perp = cross(e, c);
  const double radicand = V * V - c_perp * c_perp;
  if (radicand < 0.0) return {0.0, false};
  const double g = c_par + std::sqrt(radicand);
  return {g, g > 0.0};
}

// Samples land and water depth along a -> b at the field's sampling step
// (virtual calls, but per edge, not per integration step).
EdgeEnvironment sample_environment(const CurrentField& field, Vec2 a, Vec2 b) {
  EdgeEnvironment env;
  const double step = field.land_sampling_step();
  const int samples = static_cast<int>(std::ceil(norm(b - a) / step)) + 1;
  for (int i = 0; i <= samples; ++i) {
    const double f = static_cast<double>(i) / samples;
    const Vec2 p = a + f * (b - a);
    if (!field.is_water(p.x, p.y)) {
      env.crosses_land = true;
      return env;
    }
    env.min_water_depth = std::min(env.min_water_depth, field.min_water_depth_near(p.x, p.y));
  }
  return env;
}

std::optional<DiveProfile> clip_to_bottom(const DiveProfile& profile, const EdgeEnvironment& env,
                                          const TraverseSettings& settings) {
  if (env.crosses_land) return std::nullopt;
  DiveProfile band = profile;
  band.dive_to = std::min(profile.dive_to, env.min_water_depth - settings.bottom_margin);
  // Tolerance for levels computed by division, as in make_dive_profiles.
  const double width = band.dive_to - band.climb_to;
  if (width < 0.0 || width < settings.min_band - 1e-9 * std::max(1.0, profile.dive_to)) return std::nullopt;
  return band;
}

// Dormand-Prince 5(4) coefficients (c_i nodes, a_ij stages, e_i = b5_i - b4_i).
namespace dp {
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
}  // namespace dp

// What a band's mean current depends on: two bands with equal signatures have
// bit-identical band means at every point and time. The jet's depth enters
// only through the surface layer's band weight; the uniform and shear fields
// do not depend on depth; any other field through the band itself.
struct BandSignature {
  double first;
  double second;
  double speed = 0.0;  // the profile's speed through the water: equal bands at other speeds differ
  friend bool operator==(const BandSignature&, const BandSignature&) = default;
};
template <class Field>
BandSignature band_signature(const Field& field, double top, double bottom) noexcept {
  if constexpr (std::is_same_v<Field, field::MeanderingJetField>) {
    return {field::surface_layer_band_weight(top, bottom, field.parameters().z_surface), 0.0, 0.0};
  } else if constexpr (std::is_same_v<Field, field::UniformField> || std::is_same_v<Field, field::LinearShearField>) {
    (void)field;
    return {0.0, 0.0, 0.0};
  } else {
    (void)field;
    return {top, bottom, 0.0};
  }
}

// The points of one edge located once for all its profiles (netcdf): profiles
// whose steps coincide (often every step is the largest one) evaluate at the
// same arc lengths, and a point's cell and weights do not depend on the time
// or the band. Keyed by the arc length itself, so a hit is the same point to
// the bit and the band means are those of locating it again.
class LocationCache {
 public:
  LocationCache() noexcept {
    for (double& k : key_) k = std::numeric_limits<double>::quiet_NaN();
  }
  template <class Locate>
  const field::NetcdfField::Stencil& at(double s, Locate&& locate) noexcept {
    const std::size_t slot =
        static_cast<std::size_t>((std::bit_cast<std::uint64_t>(s) * 0x9E3779B97F4A7C15ull) >> (64 - bits));
    if (!(key_[slot] == s)) {
      key_[slot] = s;
      where_[slot] = locate();
    }
    return where_[slot];
  }

 private:
  static constexpr int bits = 6;
  double key_[std::size_t{1} << bits];
  field::NetcdfField::Stencil where_[std::size_t{1} << bits];
};
struct NoLocationCache {};
struct NoColumnMemo {
  void reset() noexcept {}
};

// Integrates dt/ds = 1/g along the edge with the embedded Dormand-Prince 5(4)
// pair and step-size control, one profile at a time. The local error of each
// step is held below tolerance * h * pace, so the relative error of the travel
// time stays near `tolerance` even where the pace changes fast (close to the
// crab limit or to a stall). A stage that lands where the edge is infeasible
// makes the step shrink; only when it persists at a tiny step is the edge
// infeasible. `Field` is the concrete model, so band_mean binds statically.
template <class Field>
void integrate_edge(const CurrentField& base, const TraverseSettings& settings, Vec2 a, Vec2 b, double t0,
                    double cutoff, const DiveProfile* profiles, const Vec2* const* band_tables, std::size_t count,
                    double* out, TraverseCounters& counters) {
  const Field& field = static_cast<const Field&>(base);
  const Vec2 delta = b - a;
  const double length = norm(delta);
  const Vec2 e = (1.0 / length) * delta;
  const double tolerance = settings.tolerance;
  const double h_max = std::min(settings.max_step, length);
  const double h_min = 1e-7 * length;
  const double tolerance_root = std::pow(tolerance, 0.2);

  // Under a cut-off, an integration stops as soon as even the fastest
  // ground speed the edge allows (V + the largest current in the edge's box)
  // could not finish it in time: its "least arrival" m = elapsed + rest of the
  // edge / that speed (times 0.99, a margin over the integration's error) has
  // passed the cut-off. A travel time is reported as the largest m seen (the
  // final one is the travel time itself, bar a numerical error of 1 %), so a
  // result still compares exactly with any other cut-off.
  const Region box{std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)};
  double current_bound = 0.0;
  if constexpr (std::is_same_v<Field, field::NetcdfField>) {
    current_bound = field.speed_bound_near(box);
  } else {
    current_bound = base.speed_bound(box);
  }
  if (!(current_bound >= 0.0)) current_bound = std::numeric_limits<double>::infinity();
  EdgeEnvironment environment;
  if (base.land_sampling_step() > 0.0) environment = sample_environment(base, a, b);
  // Bands whose band means are identical everywhere (band_signature) have
  // identical integrations: the first one's result is reused, bit for bit.
  // Counters count a reused profile as if integrated, so they do not depend
  // on how an executor splits the profiles of an edge.
  constexpr std::size_t remembered = 32;
  BandSignature seen[remembered];
  std::size_t seen_profile[remembered];
  std::uint64_t seen_steps[remembered];
  std::size_t seen_count = 0;
  [[maybe_unused]] std::conditional_t<std::is_same_v<Field, field::NetcdfField>, LocationCache, NoLocationCache>
      locations;
  [[maybe_unused]] std::conditional_t<std::is_same_v<Field, field::NetcdfField>, field::NetcdfField::ColumnMemo,
                                      NoColumnMemo>
      column_memo;
  // The cell of the edge's start: where most of a short edge's points are
  // (a function of the edge alone, so every executor locates alike).
  [[maybe_unused]] std::size_t start_cell = 0;
  if constexpr (std::is_same_v<Field, field::NetcdfField>) start_cell = field.cell_of(a.x, a.y);
  for (std::size_t p = 0; p < count; ++p) {
    const auto band = clip_to_bottom(profiles[p], environment, settings);
    if (!band) {
      out[p] = infeasible_time;
      continue;
    }
    // Once per (edge, profile): the profile's own speed through the water, if it has one.
    const double V = profiles[p].speed > 0.0 ? profiles[p].speed : settings.vehicle_speed;
    const double top = band->climb_to;
    const double bottom = band->dive_to;
    BandSignature signature = band_signature(field, top, bottom);
    signature.speed = V;
    std::size_t same = seen_count;
    for (std::size_t q = 0; q < seen_count; ++q) {
      if (seen[q] == signature) {
        same = q;
        break;
      }
    }
    if (same < seen_count) {
      out[p] = out[seen_profile[same]];
      counters.integration_steps += seen_steps[same];
      continue;
    }
    // A band not clipped by the bottom has its band means tabulated per column.
    const Vec2* table = nullptr;
    if constexpr (std::is_same_v<Field, field::NetcdfField>) {
      if (band_tables != nullptr && top == profiles[p].climb_to && bottom == profiles[p].dive_to) {
        table = band_tables[p];
      }
      if (table == nullptr) column_memo.reset();
    } else {
      (void)band_tables;
    }
    // Pace dt/ds at arc length s and time t; 0 flags infeasibility (NaN
    // currents, outside the data, compare false and land there too).
    const auto pace = [&](double s, double t) noexcept {
      const double f = s / length;
      const double x = a.x + f * delta.x;
      const double y = a.y + f * delta.y;
      Vec2 c;
      if constexpr (std::is_same_v<Field, field::NetcdfField>) {
        const field::NetcdfField::Stencil& where =
            locations.at(s, [&] { return field.locate_point(x, y, start_cell); });
        c = table != nullptr ? field.band_mean_tabulated(where, t, table) : field.band_mean(where, top, bottom, t, column_memo);
      } else if constexpr (std::is_same_v<Field, field::MeanderingJetField>) {
        c = field.band_mean_weighted(x, y, t, signature.first);  // the band's surface-layer weight
      } else {
        c = field.band_mean(x, y, top, bottom, t);
      }
      const GroundSpeed g = ground_speed(c, e, V);
      return g.feasible ? 1.0 / g.value : 0.0;
    };
    // The ground speed is at most V + the current along the edge. On the jet
    // that is bounded per component (|e.x| u_max + |e.y| v_max <= |c|_max),
    // and a deep band's components miss the wind.
    double band_bound = current_bound;
    if constexpr (std::is_same_v<Field, field::MeanderingJetField>) {
      const Vec2 c = field.component_bounds(box, signature.first);
      band_bound = std::min(current_bound, std::abs(e.x) * c.x + std::abs(e.y) * c.y);
    }
    const double least_pace = 0.99 / (V + band_bound);
    double s = 0.0;
    double t = t0;
    double least = length * least_pace;  // the largest "least arrival" so far, as elapsed time
    double k1 = t0 + least > cutoff ? 0.0 : pace(0.0, t0);  // 0: infeasible, as pace reports it
    bool feasible = k1 != 0.0;
    // The first step follows the pace's rate of change at the start (as ode45
    // picks its first step): a long first step whose error estimate is small by
    // accident would otherwise be accepted where the pace changes fast.
    double h = h_max;
    if (feasible) {
      const double d = 1e-4 * length;
      const double kd = pace(d, t0 + d * k1);
      const double rate = kd != 0.0 ? std::abs(kd - k1) / (d * k1) : 1.0 / d;
      if (rate > 0.0) h = std::clamp(0.8 * tolerance_root / rate, h_min, h_max);
    }
    std::uint64_t attempts = 0;
    while (feasible && s < length) {
      if (attempts >= static_cast<std::uint64_t>(settings.max_steps)) {
        feasible = false;  // the pace varies too wildly to resolve: treat as infeasible
        break;
      }
      ++attempts;
      // A step that would leave a sliver of the edge (rounding) takes it all.
      const bool last = s + h >= length * (1.0 - 1e-9);
      if (last) h = length - s;
      double k2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0, k7 = 0, t_next = 0;
      bool stages_ok = (k2 = pace(s + dp::c2 * h, t + h * dp::a21 * k1)) != 0.0 &&
                       (k3 = pace(s + dp::c3 * h, t + h * (dp::a31 * k1 + dp::a32 * k2))) != 0.0 &&
                       (k4 = pace(s + dp::c4 * h, t + h * (dp::a41 * k1 + dp::a42 * k2 + dp::a43 * k3))) != 0.0 &&
                       (k5 = pace(s + dp::c5 * h,
                                  t + h * (dp::a51 * k1 + dp::a52 * k2 + dp::a53 * k3 + dp::a54 * k4))) != 0.0 &&
                       (k6 = pace(s + h, t + h * (dp::a61 * k1 + dp::a62 * k2 + dp::a63 * k3 + dp::a64 * k4 +
                                                  dp::a65 * k5))) != 0.0;
      if (stages_ok) {
        t_next = t + h * (dp::b1 * k1 + dp::b3 * k3 + dp::b4 * k4 + dp::b5 * k5 + dp::b6 * k6);
        stages_ok = (k7 = pace(last ? length : s + h, t_next)) != 0.0;
      }
      if (!stages_ok) {
        if (h <= h_min) feasible = false;
        h = std::max(0.25 * h, h_min);
        continue;
      }
      const double error =
          std::abs(h * (dp::e1 * k1 + dp::e3 * k3 + dp::e4 * k4 + dp::e5 * k5 + dp::e6 * k6 + dp::e7 * k7));
      const double allowed = tolerance * h * std::max(k1, k7);
      // At the smallest step the error estimate is taken as it is (a square-root
      // kink at the crab limit never meets it), but time must still advance.
      const bool accepted = (error <= allowed || h <= h_min) && t_next >= t;
      if (!accepted) {
        if (h <= h_min) {
          feasible = false;  // the step cannot even keep time monotone: a near-stall singularity
          break;
        }
      } else {
        s = last ? length : s + h;
        t = t_next;
        k1 = k7;  // first same as last
        least = std::max(least, (t - t0) + (length - s) * least_pace);
        if (t0 + least > cutoff) {
          // Too late to matter: the time only grows from here, at least this
          // much. Compared as the search will see the arrival (departure +
          // travel time), so a caller can tell exactly whether a result holds
          // under a smaller cutoff.
          feasible = false;
          break;
        }
      }
      double factor = error == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(allowed / error, 0.2), 0.2, 5.0);
      if (!accepted) factor = std::min(factor, 0.5);
      h = std::clamp(h * factor, h_min, h_max);
    }
    counters.integration_steps += attempts;
    out[p] = feasible ? std::max(t - t0, least) : infeasible_time;
    if (seen_count < remembered) {
      seen[seen_count] = signature;
      seen_profile[seen_count] = p;
      seen_steps[seen_count] = attempts;
      ++seen_count;
    }
  }
  counters.profile_evaluations += count;
}

// The kernel for a field: statically dispatched for the known models, through
// the virtual interface for any other.
EdgeTraverser::Kernel select_kernel(const CurrentField& field) {
  if (dynamic_cast<const field::MeanderingJetField*>(&field)) return &integrate_edge<field::MeanderingJetField>;
  if (dynamic_cast<const field::UniformField*>(&field)) return &integrate_edge<field::UniformField>;
  if (dynamic_cast<const field::LinearShearField*>(&field)) return &integrate_edge<field::LinearShearField>;
  if (dynamic_cast<const field::NetcdfField*>(&field)) return &integrate_edge<field::NetcdfField>;
  return &integrate_edge<CurrentField>;
}

}  // namespace

EdgeTraverser::EdgeTraverser(std::shared_ptr<const CurrentField> field, std::vector<DiveProfile> profiles,
                             TraverseSettings settings)
    : field_(std::move(field)), profiles_(std::move(profiles)), settings_(settings), kernel_(nullptr) {
  if (!field_) throw Error(ErrorCode::internal, "EdgeTraverser: no field");
  if (profiles_.empty()) throw Error(ErrorCode::internal, "EdgeTraverser: no dive profiles");
  if (!(settings_.vehicle_speed > 0.0) || !std::isfinite(settings_.vehicle_speed)) {
    throw InputError("<vehicle> speed: must be a finite number > 0");
  }
  if (!(settings_.max_step > 0.0) || !std::isfinite(settings_.max_step)) {
    throw InputError("<integration> max_step: must be a finite number > 0");
  }
  if (!(settings_.tolerance > 0.0) || !(settings_.tolerance < 1e-2)) {
    throw InputError("<integration> tolerance: must be in (0, 0.01)");
  }
  if (settings_.max_steps < 1) throw InputError("<integration> max_steps: must be >= 1");
  if (!(settings_.bottom_margin >= 0.0)) throw InputError("<vehicle> bottom_margin: must be >= 0 (m)");
  kernel_ = select_kernel(*field_);
  if (const auto* nc = dynamic_cast<const field::NetcdfField*>(field_.get())) {
    // Tabulate the band means of each distinct band, within a memory budget
    // (64 MiB of tables): beyond it bands are integrated per call as before.
    constexpr std::size_t budget = std::size_t{64} << 20;
    const std::size_t bytes = nc->column_count() * sizeof(Vec2);
    band_table_of_.assign(profiles_.size(), nullptr);
    auto tables = std::make_shared<std::vector<std::vector<Vec2>>>();
    tables->reserve(profiles_.size());
    for (std::size_t p = 0; p < profiles_.size(); ++p) {
      if ((tables->size() + 1) * bytes > budget) break;
      tables->push_back(nc->column_band_means(profiles_[p].climb_to, profiles_[p].dive_to));
      if (!tables->back().empty()) band_table_of_[p] = tables->back().data();
    }
    band_tables_ = std::move(tables);
  }
}

int EdgeTraverser::steps_for_length(double length) const noexcept {
  const double n = std::ceil(length / settings_.max_step);
  return std::max(1, static_cast<int>(std::min(n, 1e8)));
}

void EdgeTraverser::travel_times(Vec2 a, Vec2 b, double t0, std::size_t first, std::span<double> out,
                                 TraverseCounters& counters, double cutoff) const {
  kernel_(*field_, settings_, a, b, t0, cutoff, profiles_.data() + first,
          band_table_of_.empty() ? nullptr : band_table_of_.data() + first, out.size(), out.data(), counters);
}

double EdgeTraverser::travel_time(Vec2 a, Vec2 b, double t0, std::size_t profile,
                                  TraverseCounters& counters) const {
  double out = infeasible_time;
  travel_times(a, b, t0, profile, {&out, 1}, counters);
  return out;
}

BestProfile EdgeTraverser::best(Vec2 a, Vec2 b, double t0, TraverseCounters& counters) const {
  // A fixed-size stack buffer keeps this path free of allocation.
  constexpr std::size_t chunk = 64;
  double times[chunk];
  BestProfile best;
  for (std::size_t first = 0; first < profiles_.size(); first += chunk) {
    const std::size_t n = std::min(chunk, profiles_.size() - first);
    travel_times(a, b, t0, first, {times, n}, counters);
    const BestProfile part = best_of({times, n}, first);
    if (part.feasible() && part.travel_time < best.travel_time) best = part;
  }
  return best;
}

EdgeEnvironment EdgeTraverser::environment(Vec2 a, Vec2 b) const {
  return field_->land_sampling_step() > 0.0 ? sample_environment(*field_, a, b) : EdgeEnvironment{};
}

std::optional<DiveProfile> EdgeTraverser::band_on_edge(Vec2 a, Vec2 b, std::size_t profile) const {
  return clip_to_bottom(profiles_.at(profile), environment(a, b), settings_);
}

EdgeKinematics EdgeTraverser::kinematics(Vec2 a, Vec2 b, Vec2 p, double t, std::size_t profile) const {
  const Vec2 delta = b - a;
  const Vec2 e = (1.0 / norm(delta)) * delta;
  const DiveProfile band = band_on_edge(a, b, profile).value_or(profiles_.at(profile));
  EdgeKinematics k;
  k.current = field_->band_mean(p.x, p.y, band.climb_to, band.dive_to, t);
  const GroundSpeed g = ground_speed(k.current, e, band.speed > 0.0 ? band.speed : settings_.vehicle_speed);
  k.ground_speed = g.feasible ? g.value : 0.0;
  const Vec2 through_water = (k.ground_speed * e) - k.current;
  double heading = std::atan2(through_water.x, through_water.y) * 180.0 / std::numbers::pi;
  if (heading < 0.0) heading += 360.0;
  k.heading_deg = heading;
  return k;
}

BestProfile best_of(std::span<const double> travel_times, std::size_t first_index) noexcept {
  BestProfile best;
  for (std::size_t i = 0; i < travel_times.size(); ++i) {
    if (travel_times[i] < best.travel_time) {  // strict: ties keep the lower index
      best.travel_time = travel_times[i];
      best.profile = static_cast<int>(first_index + i);
    }
  }
  return best;
}

}  // namespace auvplan
