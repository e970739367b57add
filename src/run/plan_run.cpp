// Running a plan as `auvplan plan` does (include/auvplan/run.hpp).
#include <algorithm>
#include <memory>
#include <utility>

#include <unistd.h>

#include "auvplan/diagnose.hpp"
#include "auvplan/error.hpp"
#include "auvplan/export.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/option_values.hpp"
#include "auvplan/run.hpp"
#include "auvplan/safe_io.hpp"
#include "auvplan/times.hpp"

namespace auvplan {
namespace {

int online_cores() { return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))); }

}  // namespace

ExecutorConfig make_executor_config(const ExecutorOptions& o) {
  ExecutorConfig c;
  c.kind = parse_executor_kind(o.executor);
  c.level = parse_parallel_level(o.level);
  c.idle = parse_idle_policy(o.idle);
  if (!o.inject_fault.empty()) c.fault = parse_fault_injection(o.inject_fault);
  c.workers = o.workers > 0 ? o.workers : 1;
  if (c.kind == ExecutorKind::threads && o.workers == 0) c.workers = online_cores();
  c.threads_per_worker = o.threads_per_worker;
  c.lookahead = o.lookahead;
  if (!o.lookahead_mode.empty()) c.lookahead_mode = parse_lookahead_mode(o.lookahead_mode);
  if (c.kind == ExecutorKind::hybrid && o.threads_per_worker <= 1) c.threads_per_worker = online_cores();
  if (!(o.worker_timeout_s > 0.0) || !(o.worker_timeout_s <= 604800.0)) {
    throw InputError("--worker-timeout: must be in (0, 604800] (s)");
  }
  c.worker_timeout_s = o.worker_timeout_s;
  return c;
}

PlanRequest replanning_request(const Planner& planner, const std::string& from, const std::string& at) {
  const Mission& mission = planner.mission();
  PlanRequest request;
  if (!from.empty()) {
    const Vec2 p = parse_option_pair("--from", from);
    if (mission.geodetic) {
      const GeoPoint g{p.x, p.y};
      if (!mission.geodetic->contains(g)) throw InputError("--from '" + from + "': outside the mission region");
      request.start = LocalFrame(mission.geodetic->origin.lon, mission.geodetic->origin.lat).to_frame(g);
    } else {
      if (!mission.region.contains(p)) throw InputError("--from '" + from + "': outside the mission region");
      request.start = p;
    }
    if (*request.start == mission.goal) throw InputError("--from '" + from + "': is the goal");
  }
  if (!at.empty()) {
    request.depart_time = parse_mission_time(at, mission_clock(mission), "--at");
    check_in_forecast(planner, *request.depart_time, "--at " + at);
  }
  return request;
}

PlanRun run_plan(const Planner& planner, const PlanRequest& base, const ExecutorConfig& config,
                 EdgeCostExecutor* executor, const std::string& depart_window, SearchProgress* progress,
                 const DepartureSweep& sweep) {
  PlanRun run;
  if (depart_window.empty()) {
    PlanRequest request = base;
    request.executor = config.level == ParallelLevel::missions ? nullptr : executor;
    request.progress = progress;
    run.result = planner.plan(request);
    return run;
  }
  const DepartureWindow window = parse_departure_window(depart_window, mission_clock(planner.mission()));
  check_in_forecast(planner, window.first, "--depart-window " + depart_window + ": START");
  check_in_forecast(planner, window.last, "--depart-window " + depart_window + ": END");
  const std::vector<double> departures = departure_times(window);
  PlanResult best;
  if (config.level == ParallelLevel::missions) {
    run.candidates = sweep(departures, best, progress);
  } else {
    for (std::size_t i = 0; i < departures.size(); ++i) {
      PlanRequest request = base;
      request.depart_time = departures[i];
      request.executor = executor;
      request.explain = false;  // explained below when no departure has a route
      if (progress) progress->on_search(i + 1, departures.size());
      request.progress = progress;
      PlanResult r = planner.plan(request);
      run.candidates.push_back({departures[i], r.status, r.travel_time});
      if (r.status == SearchStatus::ok && (best.status != SearchStatus::ok || r.travel_time < best.travel_time)) {
        best = std::move(r);
      }
    }
  }
  if (best.status != SearchStatus::ok) {
    // No departure has a route: the first one's plan says why.
    PlanRequest request = base;
    request.depart_time = departures.front();
    request.executor = config.level == ParallelLevel::missions ? nullptr : executor;
    best = planner.plan(request);
  }
  run.result = std::move(best);
  return run;
}

PlanRun run_plan_local(const Planner& planner, const PlanRequest& base, const ExecutorConfig& config,
                       const std::string& depart_window, SearchProgress* progress) {
  const std::unique_ptr<EdgeCostExecutor> executor = make_local_executor(planner.traverser(), config);
  return run_plan(
      planner, base, config, executor.get(), depart_window, progress,
      [&](const std::vector<double>& departures, PlanResult& best, SearchProgress* sweep_progress) {
        const int workers = config.kind == ExecutorKind::threads ? config.workers : 1;
        PlanRequest request = base;
        request.progress = sweep_progress;
        return sweep_departures_threads(planner, request, departures, workers, best);
      });
}

PlanRun run_plan_scenarios(const ScenarioPlanner& planner, const ExecutorConfig& config, const ScenarioRequest& base,
                           const std::string& depart_window) {
  if (config.level != ParallelLevel::expansion) {
    throw InputError(std::string("--level ") + to_string(config.level) +
                     ": missions with <scenarios> run at the expansion level");
  }
  // The request's executor (MPI's, made by the caller), else a local one of config.
  std::unique_ptr<ScenarioExecutor> own;
  ScenarioRequest request = base;
  if (request.executor == nullptr) {
    own = make_scenario_executor(planner.traversers(), config);
    request.executor = own.get();
  }
  PlanRun run;
  if (depart_window.empty()) {
    run.result = planner.plan(request);
    return run;
  }
  bool have = false;
  const std::vector<double> departures =
      departure_times(parse_departure_window(depart_window, mission_clock(planner.mission())));
  for (std::size_t i = 0; i < departures.size(); ++i) {
    const double t = departures[i];
    if (request.progress) request.progress->on_search(i + 1, departures.size());
    request.depart_time = t;
    PlanResult r = planner.plan(request);
    const double travel = r.status == SearchStatus::ok ? r.scenarios->value - t : infeasible_time;
    run.candidates.push_back({t, r.status, travel});
    if (!have || (r.status == SearchStatus::ok &&
                  (run.result.status != SearchStatus::ok ||
                   travel < run.result.scenarios->value - run.result.depart_time))) {
      run.result = std::move(r);
      have = true;
    }
  }
  return run;
}

void finish_plan_result(const Planner& planner, PlanResult& result, std::optional<Vec2> start,
                        const ExecutorConfig& config, double total_seconds) {
  // The straight line of one forecast says nothing of a route over several.
  if (!result.scenarios) result.straight = fly_straight_line(planner, start, result.depart_time);
  result.stats.executor = to_string(config.kind);
  result.stats.level = to_string(config.level);
  result.stats.workers = config.kind == ExecutorKind::serial ? 1 : config.workers;
  result.stats.total_seconds = total_seconds;
}

void check_exports(bool geodetic, const std::vector<std::string>& specs) {
  for (const std::string& spec : specs) {
    const ExportRequest r = parse_export_spec(spec);
    if (needs_geodetic(r.format) && !geodetic) {
      throw InputError("--export " + spec + ": format " + to_string(r.format) +
                       " needs a geodetic mission (lon/lat); cartesian missions export csv and geojson");
    }
  }
}

void check_outputs(const std::string& output, const std::vector<std::string>& specs) {
  if (!output.empty()) check_output_file(output);
  for (const std::string& spec : specs) {
    const ExportRequest r = parse_export_spec(spec);
    check_export_destination(r.format, r.path);
  }
}

std::vector<std::string> write_outputs(const std::string& output, const std::string& xml, const PlanResult& result,
                                       const std::vector<std::string>& specs, int max_waypoints, ExportOptions options) {
  OutputTransaction out;
  if (!output.empty()) out.add(output, xml);
  std::vector<std::string> warnings;
  if (result.status == SearchStatus::ok) {
    options.max_waypoints = max_waypoints;
    for (const std::string& spec : specs) {
      const ExportRequest r = parse_export_spec(spec);
      add_export(out, result, r.format, r.path, options, &warnings);
    }
  }
  (void)out.commit();
  return warnings;
}

}  // namespace auvplan
