// Edge traversal: the travel time of a straight edge for a given dive profile and
// departure time. This is the hot path of the planner.
//
// The vehicle moves at `vehicle_speed` through the water and meets the band-mean
// current c of its profile. It crabs so that its ground track follows the edge:
// with e the unit edge direction, c_par = c.e and c_perp = e x c, its ground
// speed is g = c_par + sqrt(V^2 - c_perp^2). The edge is infeasible where
// V < |c_perp| or g <= 0. The travel time T solves dt/ds = 1/g(s, t) from s = 0
// to the edge length, integrated in s with the embedded Dormand-Prince 5(4)
// pair and step-size control (docs/design.md explains why not fixed-step RK4).
//
// Thread safety: an EdgeTraverser is immutable; all methods are const and may be
// called concurrently. Counters are passed in by the caller (one per thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/geometry.hpp"
#include "auvplan/profiles.hpp"

namespace auvplan {

inline constexpr double infeasible_time = std::numeric_limits<double>::infinity();

struct TraverseCounters {
  std::uint64_t profile_evaluations = 0;  // (edge, profile) travel times computed
  std::uint64_t integration_steps = 0;    // integration steps tried, accepted or not (6 field evaluations each)

  TraverseCounters& operator+=(const TraverseCounters& o) noexcept {
    profile_evaluations += o.profile_evaluations;
    integration_steps += o.integration_steps;
    return *this;
  }
};

struct TraverseSettings {
  double vehicle_speed = 0.0;  // speed through water (length units/time), > 0
  double max_step = 0.0;       // largest integration step along the edge (length units), > 0
  double tolerance = 1e-8;     // relative local error allowed per step (dimensionless), in (0, 0.01)
  int max_steps = 100000;      // step attempts per (edge, profile) before it counts as infeasible
  double bottom_margin = 0.0;  // clearance kept above the sea floor (m), >= 0
  double min_band = 0.0;       // a profile clipped by the bottom to a band narrower than this (m) is dropped
};

/// What an edge crosses, sampled at the field's land_sampling_step().
struct EdgeEnvironment {
  bool crosses_land = false;  // some sample is land or has no data
  double min_water_depth = std::numeric_limits<double>::infinity();  // m
};

/// Best profile of an edge: least travel time, ties to the lower index.
struct BestProfile {
  double travel_time = infeasible_time;  // time units; infeasible_time when no profile works
  int profile = -1;                      // index into the profile list, -1 when infeasible
  [[nodiscard]] bool feasible() const noexcept { return profile >= 0; }
};

/// Vehicle state at one point of an edge, for reporting legs.
struct EdgeKinematics {
  double heading_deg = 0.0;   // heading through water, degrees clockwise from north (+y)
  double ground_speed = 0.0;  // speed over ground along the edge (length units/time)
  Vec2 current;               // band-mean current met there
};

class EdgeTraverser {
 public:
  EdgeTraverser(std::shared_ptr<const CurrentField> field, std::vector<DiveProfile> profiles,
                TraverseSettings settings);

  [[nodiscard]] std::size_t profile_count() const noexcept { return profiles_.size(); }
  [[nodiscard]] const std::vector<DiveProfile>& profiles() const noexcept { return profiles_; }
  [[nodiscard]] const TraverseSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] const CurrentField& field() const noexcept { return *field_; }

  /// Travel times of profiles [first, first + out.size()) on the edge a -> b,
  /// departing at t0. Infeasible profiles get infeasible_time, and so do those
  /// whose arrival would be later than `cutoff` (an absolute time): their
  /// integration stops there. Travel times that are returned (not bounds) do
  /// not depend on the cutoff.
  /// With `bound_cut_offs`, a profile stopped by the cut-off gets instead a
  /// lower bound on its travel time (finite, and t0 plus it is past the
  /// cut-off): what the integration had proved when it stopped.
  void travel_times(Vec2 a, Vec2 b, double t0, std::size_t first, std::span<double> out,
                    TraverseCounters& counters, double cutoff = infeasible_time, bool bound_cut_offs = false) const;

  /// Travel time of one profile (infeasible_time when infeasible).
  [[nodiscard]] double travel_time(Vec2 a, Vec2 b, double t0, std::size_t profile,
                                   TraverseCounters& counters) const;

  /// The best of all profiles.
  [[nodiscard]] BestProfile best(Vec2 a, Vec2 b, double t0, TraverseCounters& counters) const;

  /// Land and least water depth along the edge a -> b.
  [[nodiscard]] EdgeEnvironment environment(Vec2 a, Vec2 b) const;

  /// The band a profile flies on the edge a -> b: its dive-to depth clipped to
  /// the least water depth minus the bottom margin. nullopt when the edge crosses
  /// land or the clipped band is narrower than min_band.
  [[nodiscard]] std::optional<DiveProfile> band_on_edge(Vec2 a, Vec2 b, std::size_t profile) const;

  /// Heading and ground speed at point p of the edge a -> b at time t with `profile`.
  [[nodiscard]] EdgeKinematics kinematics(Vec2 a, Vec2 b, Vec2 p, double t, std::size_t profile) const;

  /// Estimated integration steps on an edge of this length (length units):
  /// ceil(length / max_step), at least 1. Executors balance work with it.
  [[nodiscard]] int steps_for_length(double length) const noexcept;

  /// `band_tables[p]`: the field's tabulated band means for profiles[p]'s
  /// unclipped band, or null (netcdf fields only; null for the others).
  using Kernel = void (*)(const CurrentField& field, const TraverseSettings& settings, Vec2 a, Vec2 b,
                          double t0, double cutoff, bool bound_cut_offs, const DiveProfile* profiles,
                          const Vec2* const* band_tables, std::size_t count, double* out,
                          TraverseCounters& counters);

 private:
  std::shared_ptr<const CurrentField> field_;
  std::vector<DiveProfile> profiles_;
  TraverseSettings settings_;
  Kernel kernel_;
  // Tabulated band means (netcdf fields), shared by copies; band_table_of_[p]
  // points into them for profile p, or is null.
  std::shared_ptr<const std::vector<std::vector<Vec2>>> band_tables_;
  std::vector<const Vec2*> band_table_of_;
};

/// How far, as a fraction of the travel time, two integrations of an edge
/// with one profile at these settings may depart from FIFO (a later
/// departure arriving earlier): 100 times the tolerance, at least 1e-6
/// (tests/test_traverse.cpp checks it on the jet at two tolerances).
[[nodiscard]] double fifo_margin(const TraverseSettings& settings) noexcept;

/// Reduces travel times to the best profile: least time, ties to the lower index.
[[nodiscard]] BestProfile best_of(std::span<const double> travel_times, std::size_t first_index = 0) noexcept;

}  // namespace auvplan
