// A plan's route flown by the guidance model, with the mission's limits.
#include <cmath>

#include "auvplan/diagnose.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/planner.hpp"

namespace auvplan {

GuidedRoute guided_route(const PlanResult& result) {
  GuidedRoute route;
  route.waypoints = route_positions(result);
  // Per-profile speeds (0: the vehicle's), as the legs were planned.
  bool any_speed = false;
  for (const DiveProfile& p : result.profiles) any_speed = any_speed || p.speed > 0.0;
  for (const Leg& leg : result.legs) {
    if (any_speed) {
      const bool known = leg.profile >= 0 && static_cast<std::size_t>(leg.profile) < result.profiles.size();
      route.speeds.push_back(known ? result.profiles[static_cast<std::size_t>(leg.profile)].speed : 0.0);
    }
    // A leg no profile could fly (evaluations) is given the first band: the
    // glider is told something, and the flight says what happens.
    if (leg.profile < 0 && !result.profiles.empty()) {
      route.bands.push_back(result.profiles.front());
    } else {
      route.bands.push_back({leg.climb_to, leg.dive_to});
    }
  }
  return route;
}

GuidanceLimits mission_limits(const Planner& planner, const GuidedRoute& route, double depart,
                              const GuidanceConfig& config) {
  GuidanceLimits limits;
  limits.vehicle_speed = planner.mission().vehicle.speed;
  limits.region = planner.mission().region;
  if (const auto range = forecast_time_range(planner)) {
    limits.time_limit = range->second;
  } else {
    double length = 0.0;
    for (std::size_t i = 1; i < route.waypoints.size(); ++i) length += norm(route.waypoints[i] - route.waypoints[i - 1]);
    double slowest = limits.vehicle_speed;
    for (const double v : route.speeds) slowest = v > 0.0 ? std::min(slowest, v) : slowest;
    limits.time_limit = depart + 50.0 * (length / slowest + config.surface_interval);
  }
  return limits;
}

GuidedFlight fly_plan(const Planner& planner, const PlanResult& result, const GuidanceConfig& config) {
  const GuidedRoute route = guided_route(result);
  return fly_guided(planner.field(), config, route, result.depart_time,
                    mission_limits(planner, route, result.depart_time, config));
}

}  // namespace auvplan
