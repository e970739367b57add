// A plan's guided export, as `auvplan plan` reports it (include/auvplan/run.hpp).
#include <nlohmann/json.hpp>

#include "auvplan/io.hpp"
#include "auvplan/run.hpp"

namespace auvplan {

ExportOptions mission_export_options(const Mission& mission) {
  ExportOptions options;
  if (mission.guidance) {
    options.mi_surface_interval_s = mission.guidance->surface_interval;
    options.mi_surface_at_waypoints = mission.guidance->surface_at_waypoints;
    options.mi_current_correction = mission.guidance->current_correction;
    options.list_when_wpt_dist_m = mission.guidance->waypoint_radius;  // the goto files reach as the model does
  }
  return options;
}

std::optional<GuidedPlan> plan_guidance(const Planner& planner, const PlanResult& result) {
  const Mission& mission = planner.mission();
  if (result.status != SearchStatus::ok || result.scenarios || !mission.guidance ||
      mission.guidance->model == GuidanceModel::ideal) {
    return std::nullopt;
  }
  GuidedPlan g;
  g.config = *mission.guidance;
  g.export_options = mission_export_options(mission);
  g.route_flight = fly_plan(planner, result, g.config);
  g.flyable = choose_flyable_list(planner, result, g.config);
  EvaluateOptions eo;
  eo.depart_time = result.depart_time;
  eo.source = "flyable list";
  g.exported = planner.evaluate(g.flyable.waypoints, eo);
  g.export_options.list_when_wpt_dist_m = g.config.waypoint_radius;
  g.export_options.guided_model = to_string(g.config.model);
  for (const WaypointArrival& a : g.flyable.flight.arrivals) g.export_options.guided_arrivals.push_back(a.time);
  return g;
}

std::string guided_plan_json(const PlanResult& result, const GuidedPlan& guided,
                             std::span<const DepartureCandidate> departures, double cpu_seconds, int indent) {
  nlohmann::json j = nlohmann::json::parse(guided_result_json(result, guided.flyable.flight, guided.flyable.route,
                                                              guided.config, departures, cpu_seconds));
  j["guidance"]["ideal_travel_time"] = guided.flyable.ideal_travel_time;
  j["guidance"]["best_travel_time"] = guided.flyable.best_travel_time;
  j["guidance"]["lists_tried"] = guided.flyable.lists_tried;
  j["guidance"]["route_travel_time"] =
      guided.route_flight.reached ? nlohmann::json(guided.route_flight.travel_time) : nlohmann::json();
  j["guidance"]["route_surfacings"] = guided.route_flight.surfacings.size();
  return j.dump(indent) + "\n";
}

}  // namespace auvplan
