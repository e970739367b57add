// Re-simulating a given route as `auvplan evaluate` does, for every front end
// (the command line, the Python module): a route file of any format read in
// the mission's frame, the straight line or given waypoints, flown by the ideal
// vehicle over the mission's current (over every scenario of a mission with
// <scenarios>) and, with a guidance model, as the glider would fly it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "auvplan/export.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"

namespace auvplan {

/// A route file (any format `evaluate` reads: result XML, goto .ma, CSV,
/// GeoJSON, GPX, KML, NetCDF) in the mission's frame.
struct RouteFile {
  RouteWaypoints route;
  std::vector<Vec2> waypoints;            // frame coordinates; from the mission's start when the file omits it
  std::vector<std::size_t> source_lines;  // of each waypoint (0: the mission's start)
  std::optional<PlanResult> planned;      // a result XML planned in this mission's frame
};

/// Reads `path` once (a FIFO or standard input "-" cannot be read twice).
/// Throws InputError naming the file.
[[nodiscard]] RouteFile read_route_file(const Mission& mission, const std::string& path);

struct EvaluateRequest {
  std::string route;             // a route file; empty: `waypoints`, or the straight line with `straight`
  std::vector<Vec2> waypoints;   // frame coordinates (length units), the first the start
  bool straight = false;         // the straight line from start to goal (evaluate --straight)
  std::string profile;           // "CLIMB:DIVE" (m): every leg on this band; empty: each leg's best
  std::string at;                // departure (times.hpp syntax); empty: the mission's start time
  std::string guidance;          // "slocum" | "ideal"; empty: the mission's <guidance>
};

struct EvaluateRun {
  PlanResult result;                     // the ideal vehicle's flight
  std::optional<GuidanceConfig> guidance;  // the guidance flown, when not the ideal model
  std::optional<GuidedFlight> guided;      // its flight
};

/// Flies the route. Throws InputError for bad requests, routes out of the
/// region or on land, and guidance on missions with <scenarios>.
[[nodiscard]] EvaluateRun run_evaluate(const Mission& mission, const EvaluateRequest& request);

}  // namespace auvplan
