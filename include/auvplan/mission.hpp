// A mission: every input of one planning run, as plain config structs (one per
// stage). Read from XML by read_mission() (see docs/mission-format.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/geometry.hpp"
#include "auvplan/grid.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/profiles.hpp"
#include "auvplan/search.hpp"

namespace auvplan {

struct VehicleConfig {
  double speed = 0.0;          // horizontal speed through water (length units/time; m/s for real missions), > 0
  double bottom_margin = 0.0;  // least clearance kept above the sea floor (m), >= 0
  /// Speed through water per dive profile, in the profile table's order (same
  /// units as speed); empty: `speed` on every profile.
  std::vector<double> profile_speeds;
};

/// The fastest speed through water of any profile (length units/time): what
/// admissible lower bounds on travel time must use.
[[nodiscard]] double fastest_speed(const VehicleConfig& vehicle) noexcept;

/// The geographic side of a geodetic mission (region, start and goal given in
/// longitude/latitude, start time in UTC). The planning frame is the
/// LocalFrame centred on `origin` (auvplan/geo.hpp); Mission::region, start and
/// goal hold the frame coordinates (m) and Mission::start_time is 0 s.
struct GeodeticMission {
  double lon_min = 0.0;  // degrees east
  double lon_max = 0.0;
  double lat_min = 0.0;  // degrees north
  double lat_max = 0.0;
  GeoPoint start;
  GeoPoint goal;
  GeoPoint origin;           // centre of the frame (degrees)
  double start_epoch = 0.0;  // departure, seconds since 1970-01-01T00:00:00Z
  /// Whether p lies inside the lon/lat region (the frame box around it is larger).
  [[nodiscard]] bool contains(GeoPoint p) const noexcept {
    return p.lon >= lon_min && p.lon <= lon_max && p.lat >= lat_min && p.lat <= lat_max;
  }
};

struct IntegrationConfig {
  /// Largest integration step along an edge (length units). 0 picks the
  /// default, the grid spacing: the step control shrinks steps where needed.
  double max_step = 0.0;
  /// Relative local error allowed per step (dimensionless); 0 picks the
  /// model's default: analytic_tolerance, which keeps edge times within 1e-6
  /// relative of a 10x finer integration (tests/test_traverse.cpp checks it),
  /// or forecast_tolerance for netcdf fields, whose bilinear interpolant has a
  /// kink at every cell and record that small tolerances pay for in steps.
  double tolerance = 0.0;
  static constexpr double analytic_tolerance = 1e-8;
  static constexpr double forecast_tolerance = 1e-6;
};

struct SearchConfig {
  SearchAlgorithm algorithm = SearchAlgorithm::astar;
  /// Refine the graph route toward the continuous optimum (auvplan/refine.hpp).
  bool refine = true;
};

/// How a route is scored over several forecast scenarios (include/auvplan/scenarios.hpp).
enum class ScenarioObjective {
  worst,     // the latest of the scenarios' arrivals
  expected,  // the weighted mean of the arrivals (weights normalised to sum 1)
};

/// One possible ocean: a current field with a name and a weight.
struct Scenario {
  std::string name;      // unique within the mission; default "scenario-N" (1-based)
  double weight = 1.0;   // > 0 (dimensionless), normalised over the scenarios when read
  CurrentConfig current;
};

/// <scenarios>: the route is planned once and flown in every scenario.
struct ScenarioSet {
  ScenarioObjective objective = ScenarioObjective::worst;
  std::vector<Scenario> scenarios;  // two or more
};

struct Mission {
  std::string name;
  std::string source;        // file the mission came from, for messages and relative paths
  std::optional<GeodeticMission> geodetic;  // set for lon/lat missions
  Region region;             // planning region (length units)
  Vec2 start;                // start position (length units)
  double start_time = 0.0;   // departure time (time units)
  /// Cartesian netcdf missions: seconds since 1970-01-01Z of time 0. Set when
  /// <start time> is an ISO 8601 time (start_time is then 0); otherwise 0, so a
  /// numeric start time is itself seconds since 1970.
  double time_origin_epoch = 0.0;
  Vec2 goal;                 // goal position (length units)
  GridConfig grid;
  VehicleConfig vehicle;
  std::optional<DiveProfileConfig> dive_profiles;  // absent: one band over the field's depths
  CurrentConfig current;     // with <scenarios>: the first scenario's current
  std::optional<ScenarioSet> scenarios;  // set when the mission has <scenarios> instead of <current>
  SearchConfig search;
  IntegrationConfig integration;
  /// <guidance>: how the glider flies the exported waypoints (auvplan/guidance.hpp);
  /// absent: the ideal model, the planner's own vehicle.
  std::optional<GuidanceConfig> guidance;
};

/// Reads and validates a mission file. Throws InputError with a message naming
/// the file, the element, the attribute and the value.
[[nodiscard]] Mission read_mission(const std::string& path);
/// Same, from XML text; `source` names it in messages.
[[nodiscard]] Mission parse_mission(const std::string& xml, const std::string& source);

}  // namespace auvplan
