// Dive profiles (the paper's Table I): yo-yo bands between a climb-to depth and a
// dive-to depth. All depths in metres, positive down.
#pragma once

#include <vector>

namespace auvplan {

struct DiveProfile {
  double climb_to = 0.0;  // shallowest depth of the yo-yo (m)
  double dive_to = 0.0;   // deepest depth of the yo-yo (m)
  /// Speed through the water on this profile (length units/time; m/s); 0: the
  /// vehicle's speed (<vehicle profile_speeds>, docs/mission-format.md).
  double speed = 0.0;
};

/// Parameters of Table I. Valid when: z_min >= 0, z_min < z_max,
/// z_min <= z_climb_to_max, z_min_range > 0, z_min + z_min_range <= z_max,
/// n_climb_to_levels >= 1 and n_dive_to_levels >= 1.
struct DiveProfileConfig {
  double z_min = 0.0;            // shallowest allowed depth (m)
  double z_max = 200.0;          // deepest allowed depth (m)
  double z_climb_to_max = 40.0;  // deepest allowed climb-to depth (m)
  double z_min_range = 50.0;     // least allowed dive amplitude dive_to - climb_to (m)
  int n_climb_to_levels = 4;     // number of climb-to levels
  int n_dive_to_levels = 6;      // number of dive-to levels
};

/// Table I with its two misprints corrected: the dive-to range ends at
/// z_min + z_min_range, and a pair is kept when dive_to - climb_to >= z_min_range
/// (up to a rounding tolerance). The order is Table I's: climb-to ascending,
/// then dive-to descending. Throws InputError when the config is invalid; the
/// message names the attribute (`where` says which element).
[[nodiscard]] std::vector<DiveProfile> make_dive_profiles(const DiveProfileConfig& config,
                                                          const char* where = "<dive_profiles>");

}  // namespace auvplan
