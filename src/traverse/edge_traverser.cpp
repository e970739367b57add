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
struct NoPhases {};

// Integrates dt/ds = 1/g along the edge with the embedded Dormand-Prince 5(4)
// pair and step-size control, for each profile. The local error of each step
// is held below tolerance * h * pace, so the relative error of the travel
// time stays near `tolerance` even where the pace changes fast (close to the
// crab limit or to a stall). A stage that lands where the edge is infeasible
// makes the step shrink; only when it persists at a tiny step is the edge
// infeasible. `Field` is the concrete model, so its band means bind
// statically (the jet's through its phases, below).
//
// The stages of one integration form a chain of dependent evaluations (each
// stage's time needs the previous paces), so one integration alone leaves
// the core waiting on sincos, exp, sqrt and divisions. Up to `lanes`
// profiles are therefore integrated in lockstep, stage by stage: each lane
// runs exactly the arithmetic of integrating its profile alone (its own
// steps, rejections and cut-off), so the results are bit-identical to one
// profile at a time, while the lanes' independent chains overlap.
template <class Field>
void integrate_edge(const CurrentField& base, const TraverseSettings& settings, Vec2 a, Vec2 b, double t0,
                    double cutoff, bool bound_cut_offs, const DiveProfile* profiles, const Vec2* const* band_tables,
                    std::size_t count, double* out, TraverseCounters& counters) {
  constexpr bool netcdf = std::is_same_v<Field, field::NetcdfField>;
  constexpr bool jet = std::is_same_v<Field, field::MeanderingJetField>;
  using Phases = std::conditional_t<jet, field::MeanderingJetField::Phases, NoPhases>;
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
  if constexpr (netcdf) {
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
  [[maybe_unused]] std::conditional_t<netcdf, LocationCache, NoLocationCache> locations;
  // The cell of the edge's start: where most of a short edge's points are
  // (a function of the edge alone, so every executor locates alike).
  [[maybe_unused]] std::size_t start_cell = 0;
  if constexpr (netcdf) start_cell = field.cell_of(a.x, a.y);

  // One integration in flight: its profile's band and speed, the DP state
  // (arc length s, time t, step h, first-same-as-last pace k1) and the
  // stages of the step being attempted.
  struct Lane {
    std::size_t profile = 0;
    double V = 0.0;
    double top = 0.0;
    double bottom = 0.0;
    double weight = 0.0;  // the jet band's surface-layer weight (band_signature)
    const Vec2* table = nullptr;
    double least_pace = 0.0;
    double s = 0.0;
    double t = 0.0;
    double least = 0.0;  // the largest "least arrival" so far, as elapsed time
    double k1 = 0.0;
    double h = 0.0;
    double k2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0, k7 = 0, t_next = 0;
    std::uint64_t attempts = 0;
    std::size_t seen_slot = remembered;  // where its step count is remembered, if it is
    bool last = false;
    bool stages_ok = false;
    bool feasible = false;
    bool cut = false;  // stopped by the cut-off (not infeasible): `least` bounds its travel time
    bool active = false;
    [[maybe_unused]] std::conditional_t<netcdf, field::NetcdfField::ColumnMemo, NoColumnMemo> column_memo;
    // The jet's phases at (s, t), and at the step's end (k7) until it is accepted.
    [[maybe_unused]] Phases anchor;
    [[maybe_unused]] Phases next_anchor;
  };
  // Pace dt/ds at arc length s and time t; 0 flags infeasibility (NaN
  // currents, outside the data, compare false and land there too). On the
  // jet, the ends of steps (`exact`, where their phases are kept) have their
  // phases computed; the stages inside a step take them from the step's start.
  const auto pace = [&](Lane& lane, double s, double t, [[maybe_unused]] Phases* exact) noexcept {
    const double f = s / length;
    const double x = a.x + f * delta.x;
    const double y = a.y + f * delta.y;
    Vec2 c;
    if constexpr (netcdf) {
      const field::NetcdfField::Stencil& where = locations.at(s, [&] { return field.locate_point(x, y, start_cell); });
      c = lane.table != nullptr ? field.band_mean_tabulated(where, t, lane.table)
                                : field.band_mean(where, lane.top, lane.bottom, t, lane.column_memo);
    } else if constexpr (jet) {
      const Phases phases = exact != nullptr ? field.phases(x, t) : field.phases_near(lane.anchor, x, t);
      if (exact != nullptr) *exact = phases;
      c = field.band_mean_at(phases, y, lane.weight);
    } else {
      c = field.band_mean(x, y, lane.top, lane.bottom, t);
    }
    const GroundSpeed g = ground_speed(c, e, lane.V);
    return g.feasible ? 1.0 / g.value : 0.0;
  };
  const auto finish = [&](Lane& lane) noexcept {
    counters.integration_steps += lane.attempts;
    double result = infeasible_time;
    if (lane.feasible) {
      result = std::max(lane.t - t0, lane.least);
    } else if (lane.cut && bound_cut_offs) {
      result = lane.least;
    }
    out[lane.profile] = result;
    if (lane.seen_slot < remembered) seen_steps[lane.seen_slot] = lane.attempts;
    lane.active = false;
    lane.stages_ok = false;
  };

  // Profiles are taken in blocks; `source` says, per profile of the block,
  // whether it is integrated (integrate), infeasible on this edge, or a copy
  // of the remembered band in that slot.
  constexpr std::size_t block = 64;
  constexpr std::size_t integrate = remembered;
  constexpr std::size_t infeasible = remembered + 1;
  std::size_t source[block];
  // Per profile of the block that is integrated: its band on this edge, its
  // signature and where its step count is remembered (remembered: nowhere).
  DiveProfile band_of[block];
  BandSignature signature_of[block];
  std::size_t slot_of[block];
  constexpr std::size_t lanes = 4;
  Lane in_flight[lanes];
  for (std::size_t first = 0; first < count; first += block) {
    const std::size_t n = std::min(block, count - first);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t p = first + i;
      const auto band = clip_to_bottom(profiles[p], environment, settings);
      if (!band) {
        source[i] = infeasible;
        continue;
      }
      BandSignature signature = band_signature(field, band->climb_to, band->dive_to);
      // Once per (edge, profile): the profile's own speed through the water, if it has one.
      signature.speed = profiles[p].speed > 0.0 ? profiles[p].speed : settings.vehicle_speed;
      source[i] = integrate;
      for (std::size_t q = 0; q < seen_count; ++q) {
        if (seen[q] == signature) {
          source[i] = q;
          break;
        }
      }
      if (source[i] != integrate) continue;
      band_of[i] = *band;
      signature_of[i] = signature;
      slot_of[i] = remembered;
      if (seen_count < remembered) {
        seen[seen_count] = signature;
        seen_profile[seen_count] = p;
        slot_of[i] = seen_count++;
      }
    }
    // Starts the next profile of the block that is integrated; false when none is left.
    std::size_t next = 0;
    const auto start = [&](Lane& ln) noexcept {
      while (next < n) {
        const std::size_t i = next++;
        if (source[i] != integrate) continue;
        const std::size_t p = first + i;
        ln.profile = p;
        ln.V = signature_of[i].speed;
        ln.top = band_of[i].climb_to;
        ln.bottom = band_of[i].dive_to;
        ln.weight = signature_of[i].first;
        ln.seen_slot = slot_of[i];
        // A band not clipped by the bottom has its band means tabulated per column.
        ln.table = nullptr;
        if constexpr (netcdf) {
          if (band_tables != nullptr && ln.top == profiles[p].climb_to && ln.bottom == profiles[p].dive_to) {
            ln.table = band_tables[p];
          }
          if (ln.table == nullptr) ln.column_memo.reset();
        } else {
          (void)band_tables;
        }
        // The ground speed is at most V + the current along the edge. On the jet
        // that is bounded per component (|e.x| u_max + |e.y| v_max <= |c|_max),
        // and a deep band's components miss the wind.
        double band_bound = current_bound;
        if constexpr (jet) {
          const Vec2 c = field.component_bounds(box, ln.weight);
          band_bound = std::min(current_bound, std::abs(e.x) * c.x + std::abs(e.y) * c.y);
        }
        ln.least_pace = 0.99 / (ln.V + band_bound);
        ln.s = 0.0;
        ln.t = t0;
        ln.least = length * ln.least_pace;
        ln.cut = t0 + ln.least > cutoff;
        ln.k1 = ln.cut ? 0.0 : pace(ln, 0.0, t0, &ln.anchor);  // 0: infeasible, as pace reports it
        ln.feasible = ln.k1 != 0.0;
        ln.attempts = 0;
        // The first step follows the pace's rate of change at the start (as ode45
        // picks its first step): a long first step whose error estimate is small by
        // accident would otherwise be accepted where the pace changes fast.
        ln.h = h_max;
        if (ln.feasible) {
          const double d = 1e-4 * length;
          const double kd = pace(ln, d, t0 + d * ln.k1, nullptr);
          const double rate = kd != 0.0 ? std::abs(kd - ln.k1) / (d * ln.k1) : 1.0 / d;
          if (rate > 0.0) ln.h = std::clamp(0.8 * tolerance_root / rate, h_min, h_max);
        }
        ln.active = true;
        if (ln.feasible && ln.s < length) return true;
        finish(ln);
      }
      return false;
    };
    std::size_t running = 0;
    for (Lane& ln : in_flight) running += start(ln) ? 1 : 0;
    while (running > 0) {
      for (Lane& ln : in_flight) {
        if (!ln.active) continue;
        ln.stages_ok = false;
        if (ln.attempts >= static_cast<std::uint64_t>(settings.max_steps)) {
          ln.feasible = false;  // the pace varies too wildly to resolve: treat as infeasible
          continue;
        }
        ++ln.attempts;
        // A step that would leave a sliver of the edge (rounding) takes it all.
        ln.last = ln.s + ln.h >= length * (1.0 - 1e-9);
        if (ln.last) ln.h = length - ln.s;
        ln.stages_ok = true;
      }
      // The stages, one at a time across the lanes; a lane whose stage lands
      // where the edge is infeasible skips the rest of its step.
      for (Lane& ln : in_flight) {
        if (ln.stages_ok) ln.stages_ok = (ln.k2 = pace(ln, ln.s + dp::c2 * ln.h, ln.t + ln.h * dp::a21 * ln.k1, nullptr)) != 0.0;
      }
      for (Lane& ln : in_flight) {
        if (ln.stages_ok) {
          ln.stages_ok = (ln.k3 = pace(ln, ln.s + dp::c3 * ln.h, ln.t + ln.h * (dp::a31 * ln.k1 + dp::a32 * ln.k2), nullptr)) != 0.0;
        }
      }
      for (Lane& ln : in_flight) {
        if (ln.stages_ok) {
          ln.stages_ok = (ln.k4 = pace(ln, ln.s + dp::c4 * ln.h,
                                       ln.t + ln.h * (dp::a41 * ln.k1 + dp::a42 * ln.k2 + dp::a43 * ln.k3), nullptr)) != 0.0;
        }
      }
      for (Lane& ln : in_flight) {
        if (ln.stages_ok) {
          ln.stages_ok = (ln.k5 = pace(ln, ln.s + dp::c5 * ln.h,
                                       ln.t + ln.h * (dp::a51 * ln.k1 + dp::a52 * ln.k2 + dp::a53 * ln.k3 +
                                                      dp::a54 * ln.k4), nullptr)) != 0.0;
        }
      }
      for (Lane& ln : in_flight) {
        if (ln.stages_ok) {
          ln.stages_ok = (ln.k6 = pace(ln, ln.s + ln.h,
                                       ln.t + ln.h * (dp::a61 * ln.k1 + dp::a62 * ln.k2 + dp::a63 * ln.k3 +
                                                      dp::a64 * ln.k4 + dp::a65 * ln.k5), nullptr)) != 0.0;
        }
      }
      for (Lane& ln : in_flight) {
        if (ln.stages_ok) {
          ln.t_next = ln.t + ln.h * (dp::b1 * ln.k1 + dp::b3 * ln.k3 + dp::b4 * ln.k4 + dp::b5 * ln.k5 + dp::b6 * ln.k6);
          ln.stages_ok = (ln.k7 = pace(ln, ln.last ? length : ln.s + ln.h, ln.t_next, &ln.next_anchor)) != 0.0;
        }
      }
      for (Lane& ln : in_flight) {
        if (!ln.active) continue;
        if (ln.feasible && !ln.stages_ok) {
          if (ln.h <= h_min) ln.feasible = false;
          ln.h = std::max(0.25 * ln.h, h_min);
        } else if (ln.feasible) {
          const double error = std::abs(ln.h * (dp::e1 * ln.k1 + dp::e3 * ln.k3 + dp::e4 * ln.k4 + dp::e5 * ln.k5 +
                                                dp::e6 * ln.k6 + dp::e7 * ln.k7));
          const double allowed = tolerance * ln.h * std::max(ln.k1, ln.k7);
          // At the smallest step the error estimate is taken as it is (a square-root
          // kink at the crab limit never meets it), but time must still advance.
          const bool accepted = (error <= allowed || ln.h <= h_min) && ln.t_next >= ln.t;
          bool stopped = false;
          if (!accepted) {
            if (ln.h <= h_min) {
              ln.feasible = false;  // the step cannot even keep time monotone: a near-stall singularity
              stopped = true;
            }
          } else {
            ln.s = ln.last ? length : ln.s + ln.h;
            ln.t = ln.t_next;
            ln.k1 = ln.k7;  // first same as last
            if constexpr (jet) ln.anchor = ln.next_anchor;
            ln.least = std::max(ln.least, (ln.t - t0) + (length - ln.s) * ln.least_pace);
            if (t0 + ln.least > cutoff) {
              // Too late to matter: the time only grows from here, at least this
              // much. Compared as the search will see the arrival (departure +
              // travel time), so a caller can tell exactly whether a result holds
              // under a smaller cutoff.
              ln.feasible = false;
              ln.cut = true;
              stopped = true;
            }
          }
          if (!stopped) {
            double factor = error == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(allowed / error, 0.2), 0.2, 5.0);
            if (!accepted) factor = std::min(factor, 0.5);
            ln.h = std::clamp(ln.h * factor, h_min, h_max);
          }
        }
        if (ln.feasible && ln.s < length) continue;
        finish(ln);
        if (!start(ln)) --running;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (source[i] == infeasible) {
        out[first + i] = infeasible_time;
      } else if (source[i] != integrate) {
        out[first + i] = out[seen_profile[source[i]]];
        counters.integration_steps += seen_steps[source[i]];
      }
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
                                 TraverseCounters& counters, double cutoff, bool bound_cut_offs) const {
  kernel_(*field_, settings_, a, b, t0, cutoff, bound_cut_offs, profiles_.data() + first,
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

double fifo_margin(const TraverseSettings& settings) noexcept { return std::max(1e-6, 100.0 * settings.tolerance); }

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
