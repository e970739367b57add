// auvplan: the command-line tool. Thin by design: it parses arguments, calls the
// library and maps errors to exit codes (docs/cli.md).
#include <algorithm>
#include <functional>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <cmath>
#include <cstdint>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "auvplan/auvplan.hpp"
#ifdef AUVPLAN_HAVE_MPI
#include "auvplan/mpi.hpp"
#endif

namespace {

using namespace auvplan;

const auto process_start = std::chrono::steady_clock::now();

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

struct PlanOptions {
  std::string mission;
  std::string output;
  bool json = false;
  std::string algorithm;
  ExecutorOptions exec;  // --executor, --level, --workers ... (the library's, run.hpp)
  std::string depart_window;
  std::string from;                  // replanning: "LON,LAT" (geodetic) or "X,Y"
  std::string at;                    // replanning: ISO UTC (geodetic) or a time (cartesian)
  std::vector<std::string> current;  // replanning: newer forecast files
  std::string previous;              // replanning: the route being flown (a route file)
  std::vector<Vec2> previous_points; // its waypoints in the mission's frame, read once by run_plan
  std::vector<std::string> exports;  // FORMAT:PATH
  int max_waypoints = 8;
  bool quiet = false;
  bool progress = false;             // progress lines even when stderr is not a terminal
  double spacing = 0.0;              // 0: the mission's grid spacing
  int sectors = 0;                   // 0: the mission's sectors
  std::string scenario;  // <scenarios> missions: plan this scenario alone
  int max_labels = 0;    // <scenarios> missions: labels kept per node (0: exact)
  std::string refine;  // "on" | "off"; empty: the mission's <search refine>
};

// Writes -o and every --export of a finished run all or nothing; warnings go to stderr.
void write_and_warn(const std::string& output, const std::string& xml, const PlanResult& result,
                    const std::vector<std::string>& specs, int max_waypoints, const ExportOptions& options = {}) {
  for (const std::string& w : auvplan::write_outputs(output, xml, result, specs, max_waypoints, options)) {
    std::cerr << "auvplan: warning: " << w << "\n";
  }
}

// Progress on stderr for searches longer than a second: on a terminal, or
// everywhere with --progress.
std::unique_ptr<ProgressReporter> make_progress(const Planner& planner, const PlanOptions& o,
                                                std::optional<Vec2> start) {
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  if (o.quiet || (!terminal && !o.progress)) return nullptr;
  return std::make_unique<ProgressReporter>(stderr, terminal, estimated_settled_nodes(planner, start));
}


// --previous: the rest of the route being flown from the replanning start.
std::vector<Vec2> previous_rest(const Mission& mission, const PlanOptions& o, Vec2 from) {
  // Exports round positions (a goto file to 1e-4 minutes, about 0.2 m): a
  // route ending within a quarter of the grid spacing ends at the goal.
  const double tolerance = 0.25 * mission.grid.spacing;
  std::vector<Vec2> rest = rest_of_route(o.previous_points, from, mission.goal, tolerance);
  if (rest.empty()) {
    const double off = o.previous_points.empty() ? 0.0 : norm(o.previous_points.back() - mission.goal);
    std::ostringstream m;
    m << "--previous " << o.previous << ": not a route to the mission's goal (it ends " << off
      << (mission.geodetic ? " m" : "") << " from it)";
    throw InputError(m.str());
  }
  return rest;
}

// The replanning start and time of --from/--at, in the mission's frame and time.
PlanRequest base_request(const Planner& planner, const PlanOptions& o) {
  const Mission& mission = planner.mission();
  PlanRequest request = replanning_request(planner, o.from, o.at);
  // The refinement starts from it too: the new route is never slower than flying on.
  if (!o.previous.empty()) request.routes.push_back(previous_rest(mission, o, request.start.value_or(mission.start)));
  return request;
}

ExecutorConfig executor_config(const PlanOptions& o) { return make_executor_config(o.exec); }

// Plans the mission, or the best departure of the window (the library's run_plan).
PlanRun plan_with(const Planner& planner, const PlanOptions& o, const ExecutorConfig& config,
                  EdgeCostExecutor* executor, const DepartureSweep& sweep) {
  const PlanRequest base = base_request(planner, o);
  const std::unique_ptr<ProgressReporter> progress = make_progress(planner, o, base.start);
  return run_plan(planner, base, config, executor, o.depart_window, progress.get(), sweep);
}

// "29.25 h" for geodetic and netcdf missions (seconds), else the number.
std::string duration_text(const Mission& mission, double t) {
  std::ostringstream out;
  if (mission_clock(mission).seconds_per_unit) {
    out.setf(std::ios::fixed);
    out.precision(2);
    out << t / 3600.0 << " h";
  } else {
    out << t;
  }
  return out.str();
}

void print_route_line(const Mission& mission, const PlanResult& result, const char* what) {
  const MissionClock clock = mission_clock(mission);
  if (clock.epoch_of_zero) {
    std::cout << what << ": " << result.legs.size() << " legs, travel " << duration_text(mission, result.travel_time)
              << ", depart " << format_mission_time(result.depart_time, clock) << ", arrive "
              << format_mission_time(result.arrival_time, clock) << "\n";
  } else {
    std::cout << what << ": " << result.legs.size() << " legs, travel time " << result.travel_time << ", departure "
              << result.depart_time << ", arrival " << result.arrival_time << "\n";
  }
}

void print_straight_line(const Mission& mission, const PlanResult& result) {
  if (!result.straight) return;
  const StraightLineTime& line = *result.straight;
  if (!std::isfinite(line.travel_time)) {
    std::cout << "straight line: cannot be flown (" << line.reason << "): " << line.reason_message << "\n";
    return;
  }
  std::cout << "straight line: travel " << duration_text(mission, line.travel_time);
  if (result.status == SearchStatus::ok && line.travel_time < result.travel_time) {
    std::cout << ", faster than the route by " << duration_text(mission, result.travel_time - line.travel_time)
              << ": the grid is too coarse for this current (try --spacing and --sectors, docs/mission-format.md)";
  }
  std::cout << "\n";
}

void print_previous_route(const Mission& mission, const PlanResult& result) {
  if (!result.previous) return;
  const StraightLineTime& rest = *result.previous;
  if (!std::isfinite(rest.travel_time)) {
    std::cout << "previous route: cannot be flown on (" << rest.reason << "): " << rest.reason_message << "\n";
    return;
  }
  // Over <scenarios> both are the objective's travel time (worst or expected).
  const double now = result.scenarios ? result.scenarios->value - result.depart_time : result.travel_time;
  std::cout << "previous route: flying on takes " << duration_text(mission, rest.travel_time);
  if (result.scenarios) std::cout << " (" << result.scenarios->objective << ")";
  if (result.status == SearchStatus::ok) {
    if (rest.travel_time < now) {
      std::cout << ", faster than the new route by " << duration_text(mission, now - rest.travel_time);
    } else {
      std::cout << ", the new route saves " << duration_text(mission, rest.travel_time - now);
    }
  }
  std::cout << "\n";
}

// Missions with <scenarios>: the objective and the route's times in each scenario.
void print_scenarios(const PlanResult& result) {
  if (!result.scenarios) return;
  const ScenarioSummary& sc = *result.scenarios;
  std::cout << "objective " << sc.objective << ": " << sc.value << " (legs show scenario '" << sc.legs_scenario
            << "')\n";
  if (sc.label_cap > 0) {
    std::cout << "approximate (at most " << sc.label_cap << " labels per node): the optimum is at least "
              << sc.lower_bound << ", gap at most " << sc.value - sc.lower_bound << "\n";
  }
  for (const ScenarioTimes& t : sc.scenarios) {
    std::cout << "  scenario " << t.name << " (weight " << t.weight << "): ";
    if (std::isfinite(t.arrival_time)) {
      std::cout << "travel time " << t.travel_time << ", arrival " << t.arrival_time << "\n";
    } else {
      std::cout << "cannot be flown\n";
    }
  }
}

void print_guided(const Mission& mission, const GuidedFlight& f) {
  if (!f.reached) {
    std::cout << "guided (" << to_string(f.model) << "): the goal is not reached (" << f.reason
              << "): " << f.reason_message << "\n";
    return;
  }
  std::cout << "guided (" << to_string(f.model) << "): travel " << duration_text(mission, f.travel_time) << ", "
            << f.surfacings.size() << " surfacings, " << duration_text(mission, f.time_at_surface)
            << " at the surface\n";
}

int report_plan(const Planner& planner, const PlanOptions& o, PlanResult& result, const ExecutorConfig& config,
                const std::vector<DepartureCandidate>& candidates, double cpu_seconds) {
  finish_plan_result(planner, result, base_request(planner, o).start, config,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count());
  if (!o.previous.empty() && !result.scenarios) {
    const PlanRequest base = base_request(planner, o);
    result.previous = fly_comparison_route(planner, base.routes.back(), result.depart_time,
                                           "--previous " + o.previous + " (its rest from the start)");
  }
  // With <guidance>, the exports write the list chosen for how the glider flies.
  const Mission& mission = planner.mission();
  const std::optional<GuidedPlan> guided = plan_guidance(planner, result);
  write_and_warn(o.output, o.output.empty() ? std::string() : result_xml(result), guided ? guided->exported : result,
                 o.exports, o.max_waypoints, guided ? guided->export_options : mission_export_options(mission));
  if (o.json && guided) {
    std::cout << guided_plan_json(result, *guided, candidates, cpu_seconds);
  } else if (o.json) {
    std::cout << result_json(result, candidates, cpu_seconds);
  } else {
    if (result.status == SearchStatus::ok) {
      print_route_line(planner.mission(), result, "route found");
      print_scenarios(result);
    } else {
      std::cout << "no route found";
      if (result.scenarios) {
        const std::string& name = result.scenarios->no_route_scenario;
        std::cout << (name.empty() ? std::string(" that can be flown in every scenario")
                                   : " in scenario '" + name + "'");
      }
      if (!result.reason.empty()) std::cout << " (" << result.reason << "): " << result.reason_message;
      std::cout << "\n";
    }
    print_previous_route(planner.mission(), result);
    print_straight_line(planner.mission(), result);
    if (guided) {
      std::cout << "export for " << to_string(guided->config.model) << " guidance: "
                << guided->flyable.waypoints.size() - 1 << " waypoints; ";
      print_guided(mission, guided->flyable.flight);
      if (guided->route_flight.reached) {
        std::cout << "  (the planned route itself, guided: " << duration_text(mission, guided->route_flight.travel_time)
                  << ", " << guided->route_flight.surfacings.size() << " surfacings)\n";
      }
    }
  }
  return result.status == SearchStatus::ok ? exit_code_ok : exit_code_no_route;
}

struct ProfilesOptions {
  std::string mission;
  bool json = false;
};

struct SampleOptions {
  std::string mission;
  std::string output;
  std::vector<std::string> times;
  std::string band;  // "TOP:BOTTOM" in m
  int nx = 60;
  int ny = 40;
};

int run_plan_local(const Planner& planner, const PlanOptions& o, const ExecutorConfig& config) {
  const PlanRequest base = base_request(planner, o);
  const std::unique_ptr<ProgressReporter> progress = make_progress(planner, o, base.start);
  PlanRun run = auvplan::run_plan_local(planner, base, config, o.depart_window, progress.get());
  return report_plan(planner, o, run.result, config, run.candidates, process_cpu_seconds());
}

// A mission with <scenarios> (defined below). `executor`: MPI's (on the
// master), else null for a local one of `config`; `stop_workers` (MPI) stops
// them and gives their CPU seconds before the report.
int run_plan_scenarios(const ScenarioPlanner& planner, const PlanOptions& options, const ExecutorConfig& config,
                       ScenarioExecutor* executor, const std::function<double()>& stop_workers);

#ifdef AUVPLAN_HAVE_MPI
int run_plan_mpi(int argc, char** argv, Mission mission, const PlanOptions& o, ExecutorConfig config) {
  MpiSession session(argc, argv);
  config.workers = session.size() - 1;
  try {
    if (mission.scenarios) {
      // Every rank builds every scenario; the workers fly what the master's
      // robust search asks for.
      const ScenarioPlanner planner(std::move(mission));
      if (!session.is_master()) {
        serve_mpi_scenario_worker(session, planner.traversers(), config);
        return exit_code_ok;
      }
      std::unique_ptr<MpiScenarioExecutor> executor = make_mpi_scenario_executor(session, planner.traversers(), config);
      return run_plan_scenarios(planner, o, config, executor.get(), [&] {
        executor->shutdown();
        return executor->worker_cpu_seconds();
      });
    }
    const Planner planner(std::move(mission));
    if (!session.is_master()) {
      serve_mpi_worker(session, planner, config);
      return exit_code_ok;
    }
    std::unique_ptr<MpiExecutor> executor = make_mpi_executor(session, planner.traverser(), config);
    PlanRun run = plan_with(
        planner, o, config, executor.get(),
        [&](const std::vector<double>& departures, PlanResult& best, SearchProgress* progress) {
          PlanRequest request = base_request(planner, o);
          auto found = executor->sweep_departures(departures, request.start, progress);
          const int index = best_departure(found);
          if (index >= 0) {
            request.depart_time = found[static_cast<std::size_t>(index)].depart;
            best = planner.plan(request);
          }
          return found;
        });
    executor->shutdown();
    return report_plan(planner, o, run.result, config, run.candidates,
                       process_cpu_seconds() + executor->worker_cpu_seconds());
  } catch (const Error& e) {
    if (session.is_master()) std::cerr << "auvplan: error: " << e.what() << "\n";
    // A lost or failed worker cannot be relied on to stop: end every rank.
    if (e.code() == ErrorCode::worker_failed) session.abort(exit_code(e.code()));
    return exit_code(e.code());
  }
}
#endif

// A mission with <scenarios>: the robust route, or the best of a departure window.
int run_plan_scenarios(const ScenarioPlanner& planner, const PlanOptions& options, const ExecutorConfig& config,
                       ScenarioExecutor* executor, const std::function<double()>& stop_workers) {
  PlanOptions o = options;
  if (!o.previous.empty()) {
    o.previous_points = read_route_file(scenario_mission(planner.mission(), 0), o.previous).waypoints;
  }
  // --from, --at and --previous as for one scenario (the first one's clock and frame).
  const PlanRequest single = base_request(planner.scenario(0), o);
  ScenarioRequest request;
  request.depart_time = single.depart_time;
  request.start = single.start;
  request.routes = single.routes;
  request.max_labels_per_node = static_cast<std::size_t>(o.max_labels);
  request.executor = executor;
  PlanRun run = auvplan::run_plan_scenarios(planner, config, request, o.depart_window);
  if (!o.previous.empty()) {
    // Flying on along the rest, its profiles chosen for the objective: the
    // objective's travel time (evaluate over the scenarios).
    StraightLineTime rest;
    const double depart = run.result.depart_time;
    try {
      EvaluateOptions eo;
      eo.depart_time = depart;
      eo.source = "--previous " + o.previous + " (its rest from the start)";
      const PlanResult flown = planner.evaluate(request.routes.back(), {}, eo);
      rest.travel_time = flown.status == SearchStatus::ok ? flown.scenarios->value - depart : infeasible_time;
      rest.reason = flown.status == SearchStatus::ok ? "" : "no_route";
      const std::string& cannot = flown.scenarios->no_route_scenario;
      rest.reason_message = flown.status == SearchStatus::ok ? ""
                            : cannot.empty()                 ? "no one profile per leg serves every scenario"
                                                             : "it cannot be flown in scenario '" + cannot + "'";
    } catch (const InputError& e) {
      rest.travel_time = infeasible_time;
      rest.reason = "land";
      rest.reason_message = e.what();
    }
    run.result.previous = rest;
  }
  const double worker_cpu_seconds = stop_workers ? stop_workers() : 0.0;
  return report_plan(planner.scenario(0), o, run.result, config, run.candidates,
                     process_cpu_seconds() + worker_cpu_seconds);
}

int run_plan(int argc, char** argv, const PlanOptions& options) {
  Mission mission = read_mission(options.mission);
  PlanOptions o = options;
  if (!o.previous.empty() && o.from.empty()) {
    throw InputError("--previous " + o.previous + ": needs --from (where the vehicle is now)");
  }
  if (!o.scenario.empty()) {
    if (!mission.scenarios) throw InputError("--scenario " + o.scenario + ": the mission has no <scenarios>");
    const std::vector<Scenario>& list = mission.scenarios->scenarios;
    const auto it = std::find_if(list.begin(), list.end(), [&](const Scenario& s) { return s.name == o.scenario; });
    if (it == list.end()) throw InputError("--scenario " + o.scenario + ": no scenario of that name in " + o.mission);
    mission = scenario_mission(mission, static_cast<std::size_t>(it - list.begin()));
  }
  if (mission.scenarios) {
    if (!o.current.empty()) throw InputError("--current: not available for missions with <scenarios>");
    check_exports(mission.geodetic.has_value(), o.exports);
    check_outputs(o.output, o.exports);
    if (o.spacing > 0.0) mission.grid.spacing = o.spacing;
    if (o.sectors > 0) mission.grid.sectors = o.sectors;
    if (o.algorithm == "dijkstra") mission.search.algorithm = SearchAlgorithm::dijkstra;
    if (o.algorithm == "astar") mission.search.algorithm = SearchAlgorithm::astar;
    if (!o.refine.empty()) mission.search.refine = o.refine == "on";
    const ExecutorConfig config = executor_config(o);
    if (config.level != ParallelLevel::expansion) {
      throw InputError(std::string("--level ") + to_string(config.level) +
                       ": missions with <scenarios> run at the expansion level");
    }
    if (config.kind == ExecutorKind::mpi || config.kind == ExecutorKind::hybrid) {
#ifdef AUVPLAN_HAVE_MPI
      return run_plan_mpi(argc, argv, std::move(mission), o, config);
#else
      throw InputError("--executor mpi: this build has no MPI support (configure with AUVPLAN_WITH_MPI=ON)");
#endif
    }
    return run_plan_scenarios(ScenarioPlanner(std::move(mission)), o, config, nullptr, {});
  }
  if (!o.previous.empty()) o.previous_points = read_route_file(mission, o.previous).waypoints;
  if (!o.current.empty()) {
    if (mission.current.model != "netcdf") throw InputError("--current: the mission's current model is not netcdf");
    mission.current.files = o.current;
    mission.current.file_time_origins.clear();  // the mission's time_origin belonged to its own <file>s
  }
  check_exports(mission.geodetic.has_value(), o.exports);
  check_outputs(o.output, o.exports);
  if (!o.depart_window.empty()) (void)parse_departure_window(o.depart_window, mission_clock(mission));
  if (o.spacing > 0.0) mission.grid.spacing = o.spacing;
  if (o.sectors > 0) mission.grid.sectors = o.sectors;
  if (o.algorithm == "dijkstra") mission.search.algorithm = SearchAlgorithm::dijkstra;
  if (o.algorithm == "astar") mission.search.algorithm = SearchAlgorithm::astar;
  if (!o.refine.empty()) mission.search.refine = o.refine == "on";
  const ExecutorConfig config = executor_config(o);
  if (config.kind == ExecutorKind::mpi || config.kind == ExecutorKind::hybrid) {
#ifdef AUVPLAN_HAVE_MPI
    return run_plan_mpi(argc, argv, std::move(mission), o, config);
#else
    (void)argc;
    (void)argv;
    throw InputError("--executor mpi: this build has no MPI support (configure with AUVPLAN_WITH_MPI=ON)");
#endif
  }
  const Planner planner(std::move(mission));
  return run_plan_local(planner, o, config);
}

struct EvaluateCliOptions {
  std::string mission;
  std::string route;
  std::string profile;  // CLIMB:DIVE (m)
  std::string at;
  std::string output;
  std::vector<std::string> exports;
  int max_waypoints = 8;
  bool straight = false;
  bool json = false;
  std::string guidance;  // slocum | ideal; empty: the mission's <guidance>
};

int run_evaluate(const EvaluateCliOptions& o) {
  if (o.straight == !o.route.empty()) throw InputError("evaluate: give either a ROUTE file or --straight");
  check_outputs(o.output, o.exports);
  const Mission read = read_mission(o.mission);
  check_exports(read.geodetic.has_value(), o.exports);
  EvaluateRequest request;
  request.route = o.route;
  request.straight = o.straight;
  request.profile = o.profile;
  request.at = o.at;
  request.guidance = o.guidance;
  const EvaluateRun run = auvplan::run_evaluate(read, request);
  const PlanResult& result = run.result;
  const std::optional<GuidedFlight>& guided = run.guided;
  const std::optional<GuidanceConfig>& guidance = run.guidance;
  // Times print in the mission's clock (its first scenario's, for <scenarios>).
  const Mission mission = read.scenarios ? scenario_mission(read, 0) : read;
  write_and_warn(o.output, o.output.empty() ? std::string() : result_xml(result), result, o.exports, o.max_waypoints,
                 mission_export_options(read));
  if (o.json) {
    std::cout << (guided ? guided_result_json(result, *guided, guided_route(result), *guidance) : result_json(result));
    if (guided && !guided->reached) return exit_code_no_route;
  } else if (result.status == SearchStatus::ok) {
    print_route_line(mission, result, "route flown");
    print_scenarios(result);
    if (guided) {
      print_guided(mission, *guided);
      if (!guided->reached) return exit_code_no_route;
    }
  } else if (guided) {
    std::cout << "the route cannot be flown by the ideal vehicle (leg " << result.infeasible_legs.front() + 1 << ")\n";
    print_guided(mission, *guided);
    return guided->reached ? exit_code_ok : exit_code_no_route;
  } else if (result.scenarios && result.infeasible_legs.empty()) {
    std::cout << "no one profile per leg lets the route be flown in every scenario\n";
  } else {
    if (result.scenarios) std::cout << "scenario '" << result.scenarios->legs_scenario << "': ";
    std::cout << "leg " << result.infeasible_legs.front() + 1 << " of " << result.legs.size() << " cannot be flown";
    if (!result.reason.empty()) std::cout << " (" << result.reason << "): " << result.reason_message;
    std::cout << "\n";
  }
  if (guided) return guided->reached ? exit_code_ok : exit_code_no_route;
  return result.status == SearchStatus::ok ? exit_code_ok : exit_code_no_route;
}

int run_export(const std::string& result_path, const std::vector<std::string>& specs, int max_waypoints) {
  const PlanResult result = read_result_xml(result_path);
  if (result.status != SearchStatus::ok) throw InputError(result_path + ": the result has no route to export");
  check_exports(result.geo.has_value(), specs);
  check_outputs("", specs);
  write_and_warn("", "", result, specs, max_waypoints);
  return exit_code_ok;
}

int run_field(const std::vector<std::string>& files, const std::vector<std::string>& overrides, bool json) {
  std::map<std::string, std::string> variables;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == o.size()) {
      throw InputError("--variable '" + o + "': expected ROLE=NAME");
    }
    variables[o.substr(0, eq)] = o.substr(eq + 1);
  }
  if (json) {
    std::cout << forecast_description_json(files, variables, 2) << "\n";
  } else {
    std::cout << forecast_description_text(files, variables);
  }
  return exit_code_ok;
}

int run_profiles(const ProfilesOptions& o) {
  const Planner planner(read_mission(o.mission));
  const auto& profiles = planner.profiles();
  if (o.json) {
    std::cout << profiles_json(profiles);
  } else {
    std::printf("%5s %12s %12s\n", "index", "climb_to_m", "dive_to_m");
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      std::printf("%5zu %12.4f %12.4f\n", i, profiles[i].climb_to, profiles[i].dive_to);
    }
  }
  return exit_code_ok;
}

int run_sample(const SampleOptions& o) {
  if (!o.output.empty()) check_output_file(o.output);
  if (o.times.size() > 1000) throw InputError("--times: at most 1000 times (" + std::to_string(o.times.size()) + " given)");
  // nx * ny points, each a band mean, per time: keep a sample within seconds.
  if (static_cast<double>(o.nx) * o.ny * static_cast<double>(std::max<std::size_t>(1, o.times.size())) > 1e7) {
    throw InputError("sample: --nx x --ny x times must be at most 1e7 points");
  }
  const Planner planner(read_mission(o.mission));
  const Mission& mission = planner.mission();
  const CurrentField& field = planner.field();
  FieldSampling sampling;
  sampling.nx = o.nx;
  sampling.ny = o.ny;
  sampling.times = {mission.start_time};
  if (!o.times.empty()) {
    sampling.times.clear();
    for (const std::string& t : o.times) sampling.times.push_back(parse_mission_time(t, mission_clock(mission), "--times"));
    check_option_times("--times", sampling.times);
  }
  if (!o.band.empty()) std::tie(sampling.z_top, sampling.z_bottom) = parse_option_band("--band", o.band);
  std::optional<LocalFrame> frame;
  if (mission.geodetic) frame.emplace(mission.geodetic->origin.lon, mission.geodetic->origin.lat);
  const std::string json = sample_field_json(field, mission.region, sampling, frame ? &*frame : nullptr);
  if (o.output.empty()) {
    std::cout << json;
  } else {
    write_file_atomically(o.output, json);
  }
  return exit_code_ok;
}

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The first argument that is not an option must name a subcommand.
std::optional<std::string> unknown_subcommand(int argc, char** argv, const CLI::App& app) {
  if (argc < 2 || argv[1][0] == '-') return std::nullopt;
  const std::string word = argv[1];
  std::string best;
  std::size_t best_distance = 1000;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == word) return std::nullopt;
    const std::size_t d = edit_distance(word, sub->get_name());
    if (d < best_distance && !sub->get_group().empty()) {
      best_distance = d;
      best = sub->get_name();
    }
  }
  std::string message = "unknown subcommand '" + word + "'";
  if (best_distance <= std::max<std::size_t>(2, word.size() / 3)) message += "; did you mean '" + best + "'?";
  message += " (auvplan --help lists them)";
  return message;
}

void print_formats() {
  std::cout << "Export formats (--export FORMAT:PATH, or PATH with the extension shown):\n";
  for (const auto& [name, text] : export_format_descriptions()) std::printf("  %-8s %s\n", name.c_str(), text.c_str());
  std::cout << "Route files evaluate reads (told by content, else by extension):\n"
               "  result XML (plan -o), GPX, KML, CF-NetCDF trajectory (.nc), GeoJSON, CSV, Slocum goto_list .ma\n"
               "Times (--at, --depart-window START:END:STEP, sample --times):\n"
               "  ISO 8601 UTC (2016-02-02T12:00Z), a duration from the mission's time 0 (90s, 30min, 6h, 2d),\n"
               "  or a plain number in the mission's time unit (seconds for geodetic and netcdf missions)\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"auvplan: time-optimal AUV path planning in time-varying, depth-dependent currents.\n"
               "Exit codes: 0 route found, 1 internal error, 2 invalid input, 3 no route,\n"
               "4 output not written, 5 parallel worker failed."};
  app.set_version_flag("--version", std::string("auvplan ") + auvplan::version_string);
  app.require_subcommand(0, 1);
  app.option_defaults()->always_capture_default();
  bool show_formats = false;
  app.add_flag("--formats", show_formats, "List the export formats, the route formats and the time syntax");

  PlanOptions plan;
  CLI::App* plan_cmd = app.add_subcommand("plan", "Plan the time-optimal route of a mission");
  plan_cmd->add_option("mission", plan.mission, "Mission XML file")->required();
  plan_cmd->add_option("-o,--output", plan.output, "Write the route to this result XML file");
  plan_cmd->add_flag("--json", plan.json, "Print a JSON summary on stdout");
  plan_cmd->add_option("--algorithm", plan.algorithm, "Override the mission's search algorithm")
      ->check(CLI::IsMember({"astar", "dijkstra"}));
  plan_cmd->add_option("--executor", plan.exec.executor, "serial | threads | mpi | hybrid (mpi ranks running threads)")
      ->check(CLI::IsMember({"serial", "threads", "mpi", "hybrid"}));
  plan_cmd->add_option("--workers", plan.exec.workers,
                       "Worker threads (threads; default: all cores). Under mpirun the workers are ranks 1..N-1")
      ->check(CLI::Range(1, 4096));
  plan_cmd->add_option("--threads", plan.exec.threads_per_worker, "Threads in each MPI worker rank (hybrid; default: all cores)")
      ->check(CLI::Range(1, 4096));
  plan_cmd->add_option("--level", plan.exec.level, "Parallel level: profiles (the paper's P-TVE) | expansion | missions")
      ->check(CLI::IsMember({"profiles", "expansion", "missions"}));
  plan_cmd->add_option("--lookahead", plan.exec.lookahead,
                       "Expansions costed per batch: the expanded node and the next ones in the queue "
                       "(0: auto, 4 for parallel executors at the expansion level, else 1)")
      ->check(CLI::Range(0, max_lookahead));
  plan_cmd->add_option("--lookahead-mode", plan.exec.lookahead_mode,
                       "batch: a batch per node without costs, waited for whole | window: keep the next nodes "
                       "submitted, wait only for the settled one (default: window for mpi and hybrid at the "
                       "expansion level, else batch)")
      ->check(CLI::IsMember({"batch", "window"}));
  plan_cmd->add_option("--idle", plan.exec.idle, "Idle MPI workers: busy (blocking receive) | sleep:MS (probe, sleep MS ms)");
  plan_cmd->add_option("--depart-window", plan.depart_window,
                       "START:END:STEP: plan every departure START, START+STEP, ... <= END and keep the least travel "
                       "time; each an ISO UTC time, a duration (90s, 30min, 6h, 2d) or a number in the mission's "
                       "time unit (s for geodetic and netcdf missions)");
  plan_cmd->add_option("--worker-timeout", plan.exec.worker_timeout_s, "Seconds without an answer before a worker is lost");
  plan_cmd->add_option("--from", plan.from, "Replan from here: LON,LAT (geodetic missions) or X,Y");
  plan_cmd->add_option("--at", plan.at,
                       "Replan departing at this time: ISO 8601 UTC, a duration from the mission's time 0 (6h) or a "
                       "number in the mission's time unit; must lie in the forecast");
  plan_cmd->add_option("--current", plan.current, "Replan with these newer forecast files (netcdf missions)");
  plan_cmd->add_option("--previous", plan.previous,
                       "Replan with the route being flown (any route file evaluate reads): the new route is never "
                       "slower than flying on along it from the --from position");
  plan_cmd->add_option("--refine", plan.refine,
                       "on: refine the graph route toward the continuous optimum (free waypoints) | off: the "
                       "graph route (default: the mission's <search refine>, on)")
      ->check(CLI::IsMember({"on", "off"}));
  plan_cmd->add_flag("-q,--quiet", plan.quiet, "No progress display on stderr");
  plan_cmd->add_flag("--progress", plan.progress, "Progress lines on stderr even when it is not a terminal");
  plan_cmd->add_option("--spacing", plan.spacing, "Override the mission's grid spacing (length units; m for geodetic)")
      ->check(CLI::PositiveNumber);
  plan_cmd->add_option("--sectors", plan.sectors, "Override the mission's grid sectors (1..4)")->check(CLI::Range(1, 4));
  plan_cmd->add_option("--max-labels", plan.max_labels,
                       "Missions with <scenarios>: keep at most N labels per node, an approximation that reports "
                       "its gap (0: exact)")
      ->check(CLI::Range(0, 1000000));
  plan_cmd->add_option("--scenario", plan.scenario,
                       "Missions with <scenarios>: plan this scenario alone (its own optimum)");
  plan_cmd->add_option("--export", plan.exports,
                       "FORMAT:PATH or PATH.EXT, repeatable: goto, yo, kml, geojson, gpx, csv, netcdf "
                       "(auvplan --formats, docs/exports.md)");
  plan_cmd->add_option("--max-waypoints", plan.max_waypoints, "Most waypoints per Slocum goto file")
      ->check(CLI::Range(1, 1000));
  plan_cmd->add_option("--inject-fault", plan.exec.inject_fault, "Test only: throw:N | hang:N | exit:N | kill:N in worker 1 after N tasks; slow:MS: worker 1 "
                       "sleeps MS ms before each bundle")
      ->group("");

  EvaluateCliOptions evaluate;
  CLI::App* evaluate_cmd =
      app.add_subcommand("evaluate", "Re-simulate a given route under the mission's current (compare routes)");
  evaluate_cmd->add_option("mission", evaluate.mission, "Mission XML file")->required();
  evaluate_cmd->add_option("route", evaluate.route,
                           "Route: result XML, GPX, KML, CF-NetCDF trajectory, GeoJSON, CSV or Slocum goto_l .ma file");
  evaluate_cmd->add_flag("--straight", evaluate.straight, "Evaluate the straight line from start to goal");
  evaluate_cmd->add_option("--profile", evaluate.profile, "Fly every leg on this band CLIMB:DIVE (m) instead of the best");
  evaluate_cmd->add_option("--at", evaluate.at,
                           "Departure time: ISO 8601 UTC, a duration from the mission's time 0 or a number in the "
                           "mission's time unit");
  evaluate_cmd->add_option("-o,--output", evaluate.output, "Write the evaluated route to this result XML file");
  evaluate_cmd->add_flag("--json", evaluate.json, "Print the JSON summary on stdout");
  evaluate_cmd->add_option("--guidance", evaluate.guidance,
                           "Fly the route as a glider's guidance does: slocum | ideal (default: the mission's <guidance>)");
  evaluate_cmd->add_option("--export", evaluate.exports, "FORMAT:PATH or PATH.EXT, repeatable (as for plan)");
  evaluate_cmd->add_option("--max-waypoints", evaluate.max_waypoints, "Most waypoints per Slocum goto file")
      ->check(CLI::Range(1, 1000));

  std::string export_result;
  std::vector<std::string> export_specs;
  int export_max_waypoints = 8;
  CLI::App* export_cmd = app.add_subcommand("export", "Export a result XML to pilot formats");
  export_cmd->add_option("result", export_result, "Result XML written by plan or evaluate -o")->required();
  export_cmd->add_option("exports", export_specs,
                         "FORMAT:PATH or PATH.EXT ... (goto, yo, kml, geojson, gpx, csv, netcdf)")
      ->required();
  export_cmd->add_option("--max-waypoints", export_max_waypoints, "Most waypoints per Slocum goto file")
      ->check(CLI::Range(1, 1000));

  std::vector<std::string> field_files;
  std::vector<std::string> field_variables;
  CLI::App* field_cmd = app.add_subcommand("field", "Describe ocean forecast files (NetCDF) for a pilot");
  field_cmd->add_option("files", field_files, "NetCDF files of one forecast (joined along time)")->required();
  field_cmd->add_option("--variable", field_variables, "ROLE=NAME override, repeatable (roles: u v lon lat x y depth time mask angle h zeta)");
  bool field_json = false;
  field_cmd->add_flag("--json", field_json, "Print the description as JSON");

  CLI::App* noop_cmd = app.add_subcommand("mpi-noop", "Start, initialise MPI and exit (MPI launch overhead alone)");

  ProfilesOptions profiles;
  CLI::App* profiles_cmd = app.add_subcommand("profiles", "Print the mission's dive-profile table");
  profiles_cmd->add_option("mission", profiles.mission, "Mission XML file")->required();
  profiles_cmd->add_flag("--json", profiles.json, "Print JSON");

  SampleOptions sample;
  CLI::App* sample_cmd = app.add_subcommand("sample", "Sample the mission's current field on a lattice (JSON, for plots)");
  sample_cmd->add_option("mission", sample.mission, "Mission XML file")->required();
  sample_cmd->add_option("-o,--output", sample.output, "Write JSON here instead of stdout");
  sample_cmd->add_option("--times", sample.times,
                         "Times to sample, comma separated: ISO UTC, durations (6h) or numbers in the mission's time "
                         "unit (default: the start time)")
      ->delimiter(',');
  sample_cmd->add_option("--band", sample.band, "Depth band TOP:BOTTOM in m (default 0:0, the surface)");
  sample_cmd->add_option("--nx", sample.nx, "Lattice points in x")->check(CLI::Range(2, 2000));
  sample_cmd->add_option("--ny", sample.ny, "Lattice points in y")->check(CLI::Range(2, 2000));

  if (const auto unknown = unknown_subcommand(argc, argv, app)) {
    std::cerr << "auvplan: error: " << *unknown << "\n";
    return exit_code(ErrorCode::invalid_input);
  }
  try {
    app.parse(argc, argv);
    if (show_formats) {
      print_formats();
      return exit_code_ok;
    }
    if (app.get_subcommands().empty()) throw CLI::RequiredError("A subcommand (plan, evaluate, export, field, profiles, sample)");
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_code(ErrorCode::invalid_input);
  }

  try {
    if (plan_cmd->parsed()) return run_plan(argc, argv, plan);
    if (noop_cmd->parsed()) {
#ifdef AUVPLAN_HAVE_MPI
      return mpi_noop(argc, argv);
#else
      throw InputError("mpi-noop: this build has no MPI support");
#endif
    }
    if (profiles_cmd->parsed()) return run_profiles(profiles);
    if (evaluate_cmd->parsed()) return run_evaluate(evaluate);
    if (export_cmd->parsed()) return run_export(export_result, export_specs, export_max_waypoints);
    if (field_cmd->parsed()) return run_field(field_files, field_variables, field_json);
    if (sample_cmd->parsed()) return run_sample(sample);
  } catch (const Error& e) {
    std::cerr << "auvplan: error: " << e.what() << "\n";
    return exit_code(e.code());
  } catch (const std::exception& e) {
    std::cerr << "auvplan: internal error: " << e.what() << "\n";
    return exit_code(ErrorCode::internal);
  }
  return exit_code(ErrorCode::internal);
}
