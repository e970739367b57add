// Why there is no route: the reason of a "no route" plan and of a leg that
// cannot be flown, as a code and a message a pilot can act on.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "auvplan/geometry.hpp"
#include "auvplan/grid.hpp"
#include "auvplan/planner.hpp"

namespace auvplan {

enum class NoRouteReason {
  none,
  forecast_ends,       // the forecast ends before the vehicle could arrive
  land,                // land (or cells without data) lies in the way
  current_too_strong,  // the current exceeds the crab limit or stalls the vehicle
  outside_region,      // the way leaves the mission region
  outside_data,        // the current has no value there at that time (e.g. a depth band without data)
  unreachable_goal,    // no grid edge leads into the goal through water
};
[[nodiscard]] const char* to_string(NoRouteReason reason) noexcept;

struct NoRouteDiagnosis {
  NoRouteReason reason = NoRouteReason::none;
  std::string message;
  std::optional<Vec2> where;                // frame point where the vehicle is stopped, when known
  std::optional<double> earliest_arrival;   // forecast_ends: departure + lower bound (time units)
  std::optional<double> forecast_end;       // forecast_ends: the last forecast time (time units)
};

/// The times the mission's current covers (time units): the first and last
/// loaded forecast records; nullopt for steady and analytic fields.
[[nodiscard]] std::optional<std::pair<double, double>> forecast_time_range(const Planner& planner);

/// Throws InputError when `t` (time units) lies outside the forecast: the
/// message names `what`, the time and the forecast's range.
void check_in_forecast(const Planner& planner, double t, const std::string& what);

/// Why the leg a -> b (frame coordinates) cannot be flown departing at `t`
/// with any of the planner's profiles; `remaining` (length units) is the
/// distance from a to the route's end, for the earliest arrival.
[[nodiscard]] NoRouteDiagnosis diagnose_leg(const Planner& planner, Vec2 a, Vec2 b, double t, double remaining);

/// Why a search on `grid` (the planner's, or a replanning one) leaving its
/// start at `depart` finds no route. Runs a serial search of its own (without
/// cut-offs), so it costs about as much as the failed plan.
[[nodiscard]] NoRouteDiagnosis diagnose_no_route(const Planner& planner, const Grid& grid, double depart);

/// Flies the straight line from `start` (default: the mission's) to the goal
/// with Planner::evaluate (as `auvplan evaluate --straight` does), leaving at
/// `depart`. A line over land or out of the region is infeasible with that reason.
[[nodiscard]] StraightLineTime fly_straight_line(const Planner& planner, std::optional<Vec2> start, double depart);

/// Flies `waypoints` (frame coordinates) with Planner::evaluate, leaving at
/// `depart`; `source` names them in messages. A route with a waypoint over
/// land or out of the region is infeasible with that reason.
[[nodiscard]] StraightLineTime fly_comparison_route(const Planner& planner, std::span<const Vec2> waypoints,
                                                    double depart, const std::string& source);

/// Sets result.reason and result.reason_message from a diagnosis.
void apply_diagnosis(PlanResult& result, const NoRouteDiagnosis& diagnosis);

}  // namespace auvplan
