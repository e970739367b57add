// Guidance: how a Slocum glider actually flies a waypoint list, as opposed to
// the planner's vehicle, which crabs with perfect knowledge of the current.
//
// The glider dives on dead reckoning in underwater segments of at most
// `surface_interval`; at each surfacing it drifts `surface_time` with the
// surface current while it gets a GPS fix, estimates the depth-averaged current
// of the last segment from the difference between its true and its
// dead-reckoned displacement, and steers the next segment to the active
// waypoint correcting its heading with that (lagged) estimate. Its dead
// reckoning includes the estimate, so a waypoint "reached" underwater may be
// far off in truth. docs/guidance.md has the rules in full.
//
// Units: frame length units and time units of the mission (m and s for
// geodetic missions), depths in m.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/geometry.hpp"
#include "auvplan/profiles.hpp"

namespace auvplan {

enum class GuidanceModel {
  ideal,   // the planner's vehicle: perfect knowledge, never surfaces
  slocum,  // dead reckoning, surfacings, lagged current estimate
};
[[nodiscard]] const char* to_string(GuidanceModel model) noexcept;

/// The <guidance> element (docs/mission-format.md).
struct GuidanceConfig {
  GuidanceModel model = GuidanceModel::ideal;
  double surface_interval = 10800.0;  // longest underwater segment (time units; s), > 0
  double surface_time = 600.0;        // time at the surface per surfacing (time units; s), >= 0
  double waypoint_radius = 100.0;     // a waypoint counts as reached this close (length units; m), > 0
  bool current_correction = true;     // correct the heading with the current estimate
  bool surface_at_waypoints = true;   // end the segment (surface) at every waypoint reached
  bool initial_estimate_forecast = false;  // first segment: the forecast's band mean at the start (else none)
  double band_change_cost = 0.0;      // cost the search may charge per band change (time units; s), >= 0
};

/// What the glider is given: the waypoints (the first is where it starts) and
/// the yo band of each leg (bands[i] is flown from waypoints[i] towards
/// waypoints[i+1]); a band change makes it surface at that waypoint.
struct GuidedRoute {
  std::vector<Vec2> waypoints;     // frame coordinates, at least 2
  std::vector<DiveProfile> bands;  // waypoints.size() - 1 entries (m)
  std::vector<double> speeds;      // per leg, speed through water; empty or 0: GuidanceLimits::vehicle_speed
};

/// The world the glider flies in.
struct GuidanceLimits {
  double vehicle_speed = 0.0;  // speed through water (length units / time unit), > 0
  double time_limit = std::numeric_limits<double>::infinity();  // absolute time: the flight fails past it
  std::optional<Region> region;  // leaving it fails the flight
};

/// One surfacing: where and when it came up, and what it learned.
struct GuidedSurfacing {
  double time = 0.0;         // surfacing (time units)
  Vec2 position;             // true position at the surfacing (GPS fix)
  Vec2 dead_reckoned;        // where the glider believed it was
  double dive_time = 0.0;    // when it dives again (time + surface_time; time units)
  Vec2 dive_position;        // true position after the surface drift
  Vec2 current_estimate;     // depth-averaged current it will correct the next segment with
  std::string reason;        // "interval" | "waypoint" | "band_change" | "goal" | "goal_missed"
  std::size_t active_waypoint = 0;  // index into GuidedRoute::waypoints after the surfacing
};

struct WaypointArrival {
  double time = std::numeric_limits<double>::infinity();  // when it counted as reached (time units)
  double offset = 0.0;       // true distance from the waypoint then (length units)
  bool by_fix = false;       // reached by a GPS fix (else by dead reckoning underwater)
};

struct GuidedFlight {
  GuidanceModel model = GuidanceModel::slocum;
  bool reached = false;      // the last waypoint was reached by a GPS fix within the radius
  std::string reason;        // not reached: "time_limit" | "land" | "outside_region" | "outside_data"
  std::string reason_message;
  double depart = 0.0;       // time units
  double arrival = std::numeric_limits<double>::infinity();  // surfacing at the goal (time units)
  double travel_time = std::numeric_limits<double>::infinity();
  double time_at_surface = 0.0;  // surface time before the arrival (time units)
  std::vector<GuidedSurfacing> surfacings;   // the last is the arrival's (or where it stopped)
  std::vector<WaypointArrival> arrivals;     // one per waypoint after the first
  std::size_t band_changes = 0;
  std::size_t steps = 0;     // integration steps taken (for the benchmark)
  double seconds = 0.0;      // wall time of the simulation (s)
};

/// Simulates a Slocum flying `route` from route.waypoints[0] at `depart`
/// (time units) through `field`, with `config`'s rules. The band-mean current
/// is the field's band_mean, as the planner uses it. Never loops forever: past
/// limits.time_limit, on land or outside the region it stops with that reason.
/// Throws InputError when the route or config is malformed.
[[nodiscard]] GuidedFlight fly_guided(const CurrentField& field, const GuidanceConfig& config,
                                      const GuidedRoute& route, double depart, const GuidanceLimits& limits);

class Planner;
struct PlanResult;

/// The route of a plan or an evaluation as the glider is given it: its
/// positions and the band each leg flew (clipped by the bottom as planned).
[[nodiscard]] GuidedRoute guided_route(const PlanResult& result);

/// The limits of a mission: its region, the vehicle's speed, and the end of
/// its forecast (time-dependent netcdf fields), else depart + 50 times the
/// route's length at the vehicle's speed plus 50 surface intervals.
[[nodiscard]] GuidanceLimits mission_limits(const Planner& planner, const GuidedRoute& route, double depart,
                                            const GuidanceConfig& config);

/// fly_guided of a plan's route, departing when it departs.
[[nodiscard]] GuidedFlight fly_plan(const Planner& planner, const PlanResult& result, const GuidanceConfig& config);

/// The waypoint list exported for a guidance model: chosen for how the glider
/// flies it, not only for the planned path (docs/guidance.md, "Flyable lists").
struct FlyableList {
  std::vector<Vec2> waypoints;   // the list, from the plan's start to its goal (frame coordinates)
  GuidedRoute route;             // with its bands (the ideal vehicle's best profile per leg)
  GuidedFlight flight;           // the list flown by the guidance model
  double ideal_travel_time = std::numeric_limits<double>::infinity();  // the list flown by the ideal vehicle
  double best_travel_time = std::numeric_limits<double>::infinity();   // best guided time of any list tried
  std::size_t lists_tried = 0;
};

/// Tries the planned route, lists of as few as one leg along it (legs no
/// shorter than half a surface interval at the vehicle's speed), lists of the
/// route's positions every 0.5 .. 0.95 surface intervals of its flight, and aim
/// points moved across and along their chords, each flown by fly_guided (at
/// most 800 lists in all); returns the
/// list with the fewest waypoints whose guided time is within 1 % of the best
/// found. `plan` must have a route.
[[nodiscard]] FlyableList choose_flyable_list(const Planner& planner, const PlanResult& plan,
                                              const GuidanceConfig& config);

}  // namespace auvplan
