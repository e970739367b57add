// Re-simulating a given route (include/auvplan/evaluate_run.hpp).
#include "auvplan/evaluate_run.hpp"

#include <memory>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/io.hpp"
#include "auvplan/option_values.hpp"
#include "auvplan/run.hpp"
#include "auvplan/safe_io.hpp"
#include "auvplan/scenarios.hpp"

namespace auvplan {
namespace {

// The guidance an evaluation flies: `option` over the mission's element (whose
// parameters are kept), nullopt for the ideal model.
std::optional<GuidanceConfig> evaluate_guidance(const Mission& mission, const std::string& option) {
  GuidanceConfig g = mission.guidance.value_or(GuidanceConfig{});
  if (!option.empty()) {
    if (option == "slocum") {
      g.model = GuidanceModel::slocum;
    } else if (option != "ideal") {
      throw InputError("--guidance " + option + ": unknown guidance model (known: slocum ideal)");
    } else {
      g.model = GuidanceModel::ideal;
    }
  } else if (!mission.guidance) {
    return std::nullopt;
  }
  if (g.model == GuidanceModel::ideal) return std::nullopt;
  return g;
}

}  // namespace

RouteFile read_route_file(const Mission& mission, const std::string& path) {
  RouteFile file;
  const std::string text = read_input_file(path, "route file", max_text_input_bytes, true);
  file.route = parse_route(text, path);
  std::optional<LocalFrame> frame;
  if (mission.geodetic) frame.emplace(mission.geodetic->origin.lon, mission.geodetic->origin.lat);
  file.waypoints = route_frame_positions(file.route, frame ? &*frame : nullptr);
  file.source_lines = file.route.lines;
  if (file.route.format == "result_xml") {
    // A result planned in this mission's frame is flown on its own frame
    // coordinates, so re-evaluating it reproduces it bit for bit.
    PlanResult planned = parse_result_xml(text, path);
    const bool same_frame = planned.geo.has_value() == mission.geodetic.has_value() &&
                            (!planned.geo || (planned.geo->origin.lon == mission.geodetic->origin.lon &&
                                              planned.geo->origin.lat == mission.geodetic->origin.lat));
    if (same_frame) {
      file.waypoints = route_positions(planned);
      file.planned = std::move(planned);
    }
  }
  if (!file.route.includes_start) {
    file.waypoints.insert(file.waypoints.begin(), mission.start);
    file.source_lines.insert(file.source_lines.begin(), 0);
  }
  return file;
}

EvaluateRun run_evaluate(const Mission& given, const EvaluateRequest& request) {
  const int sources = (request.straight ? 1 : 0) + (request.route.empty() ? 0 : 1) + (request.waypoints.empty() ? 0 : 1);
  if (sources != 1) throw InputError("evaluate: give either a ROUTE file, waypoints or --straight");
  Mission read = given;
  std::unique_ptr<ScenarioPlanner> scenarios;
  if (read.scenarios) {
    scenarios = std::make_unique<ScenarioPlanner>(read);
    read = scenario_mission(read, 0);  // the first scenario checks and reads the route
  }
  const Planner planner(std::move(read));
  const Mission& mission = planner.mission();
  std::vector<int> committed;  // a result's own profiles, flown in every scenario
  std::vector<Vec2> waypoints;
  EvaluateOptions options;
  if (request.straight) {
    waypoints = straight_line(mission);  // the library's, as plan's straight_travel_time
    options.source = "--straight";
  } else if (!request.route.empty()) {
    RouteFile file = read_route_file(mission, request.route);
    waypoints = std::move(file.waypoints);
    options.source = request.route;
    options.source_lines = std::move(file.source_lines);
    if (file.planned) {
      // Its profiles are committed when they index the same table.
      const PlanResult& planned = *file.planned;
      bool same_table = planned.profiles.size() == planner.profiles().size();
      for (std::size_t p = 0; same_table && p < planned.profiles.size(); ++p) {
        same_table = planned.profiles[p].climb_to == planner.profiles()[p].climb_to &&
                     planned.profiles[p].dive_to == planner.profiles()[p].dive_to;
      }
      for (const Leg& leg : planned.legs) same_table = same_table && leg.profile >= 0;
      if (same_table && file.route.includes_start) {
        for (const Leg& leg : planned.legs) committed.push_back(leg.profile);
      }
    }
  } else {
    waypoints = request.waypoints;
    options.source = "waypoints";
  }
  if (!request.profile.empty()) {
    const auto [top, bottom] = parse_option_band("--profile", request.profile);
    options.fixed_profile = DiveProfile{top, bottom};
  }
  options.depart_time = replanning_request(planner, "", request.at).depart_time;
  EvaluateRun run;
  run.guidance = evaluate_guidance(mission, request.guidance);
  if (run.guidance && scenarios) {
    throw InputError("--guidance slocum: not available for missions with <scenarios>");
  }
  run.result = scenarios ? scenarios->evaluate(waypoints, committed, options) : planner.evaluate(waypoints, options);
  if (run.guidance) run.guided = fly_plan(planner, run.result, *run.guidance);
  return run;
}

}  // namespace auvplan
