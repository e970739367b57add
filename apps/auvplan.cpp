// auvplan: the command-line tool. Thin by design: it parses arguments, calls the
// library and maps errors to exit codes (docs/cli.md).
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

#include "auvplan/auvplan.hpp"
#include "field/netcdf_field.hpp"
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
  std::string executor = "serial";
  std::string level = "expansion";
  std::string idle = "busy";
  std::string depart_window;
  std::string inject_fault;
  int workers = 0;  // 0: the default for the executor
  int threads_per_worker = 1;
  int lookahead = 0;  // 0: auto
  std::string lookahead_mode;  // empty: auto
  double worker_timeout_s = 300.0;
  std::string from;                  // replanning: "LON,LAT" (geodetic) or "X,Y"
  std::string at;                    // replanning: ISO UTC (geodetic) or a time (cartesian)
  std::vector<std::string> current;  // replanning: newer forecast files
  std::vector<std::string> exports;  // FORMAT:PATH
  int max_waypoints = 8;
  bool quiet = false;
  std::string refine;  // "on" | "off"; empty: the mission's <search refine>
};

// Rejects --export requests the mission cannot satisfy, before anything runs
// or is written.
void check_exports(bool geodetic, const std::vector<std::string>& specs) {
  for (const std::string& spec : specs) {
    const ExportRequest r = parse_export_request(spec);
    if (needs_geodetic(r.format) && !geodetic) {
      throw InputError("--export " + spec + ": format " + to_string(r.format) +
                       " needs a geodetic mission (lon/lat); cartesian missions export csv and geojson");
    }
  }
}

// Writes every --export of a finished plan; warnings go to stderr.
void write_exports(const PlanResult& result, const std::vector<std::string>& specs, int max_waypoints) {
  std::vector<ExportRequest> requests;
  for (const std::string& spec : specs) requests.push_back(parse_export_request(spec));
  ExportOptions options;
  options.max_waypoints = max_waypoints;
  for (const ExportRequest& r : requests) {
    std::vector<std::string> warnings;
    (void)export_route(result, r.format, r.path, options, &warnings);
    for (const std::string& w : warnings) std::cerr << "auvplan: warning: " << w << "\n";
  }
}

// Progress on stderr for searches longer than a second, on a terminal only.
class TerminalProgress final : public SearchProgress {
 public:
  void on_progress(std::uint64_t expanded, std::uint64_t nodes) override {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || (expanded < nodes && now - last_ < std::chrono::milliseconds(200))) return;
    last_ = now;
    std::fprintf(stderr, "\rauvplan: %llu of %llu nodes expanded, %.1f s, %.0f nodes/s   ",
                 static_cast<unsigned long long>(expanded), static_cast<unsigned long long>(nodes), elapsed,
                 static_cast<double>(expanded) / elapsed);
    shown_ = true;
  }
  ~TerminalProgress() override {
    if (shown_) std::fputc('\n', stderr);
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
  bool shown_ = false;
};

std::unique_ptr<SearchProgress> make_progress(const PlanOptions& o) {
  if (o.quiet || !::isatty(STDERR_FILENO)) return nullptr;
  return std::make_unique<TerminalProgress>();
}

// "A,B" -> two finite numbers, or InputError naming the option.
Vec2 parse_pair(const std::string& option, const std::string& text) {
  const auto comma = text.find(',');
  try {
    std::size_t used_a = 0;
    std::size_t used_b = 0;
    const std::string first = text.substr(0, comma);
    const std::string second = comma == std::string::npos ? "" : text.substr(comma + 1);
    const double a = std::stod(first, &used_a);
    const double b = std::stod(second, &used_b);
    if (used_a != first.size() || used_b != second.size() || !std::isfinite(a) || !std::isfinite(b)) throw 0;
    return {a, b};
  } catch (...) {
    throw InputError(option + " '" + text + "': expected two numbers A,B");
  }
}

// The replanning start and time of --from/--at, in the mission's frame and time.
PlanRequest base_request(const Mission& mission, const PlanOptions& o) {
  PlanRequest request;
  if (!o.from.empty()) {
    const Vec2 p = parse_pair("--from", o.from);
    if (mission.geodetic) {
      const GeoPoint g{p.x, p.y};
      if (!mission.geodetic->contains(g)) throw InputError("--from '" + o.from + "': outside the mission region");
      request.start = LocalFrame(mission.geodetic->origin.lon, mission.geodetic->origin.lat).to_frame(g);
    } else {
      if (!mission.region.contains(p)) throw InputError("--from '" + o.from + "': outside the mission region");
      request.start = p;
    }
    if (*request.start == mission.goal) throw InputError("--from '" + o.from + "': is the goal");
  }
  if (!o.at.empty()) {
    if (mission.geodetic) {
      request.depart_time = parse_iso8601_utc(o.at, "--at") - mission.geodetic->start_epoch;
    } else {
      const auto t = parse_pair("--at", o.at + ",0");
      request.depart_time = t.x;
    }
  }
  return request;
}

ExecutorConfig executor_config(const PlanOptions& o) {
  ExecutorConfig c;
  c.kind = parse_executor_kind(o.executor);
  c.level = parse_parallel_level(o.level);
  c.idle = parse_idle_policy(o.idle);
  if (!o.inject_fault.empty()) c.fault = parse_fault_injection(o.inject_fault);
  c.workers = o.workers > 0 ? o.workers : 1;
  if (c.kind == ExecutorKind::threads && o.workers == 0) {
    c.workers = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  }
  c.threads_per_worker = o.threads_per_worker;
  c.lookahead = o.lookahead;
  if (!o.lookahead_mode.empty()) c.lookahead_mode = parse_lookahead_mode(o.lookahead_mode);
  if (c.kind == ExecutorKind::hybrid && o.threads_per_worker <= 1) {
    c.threads_per_worker = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  }
  if (!(o.worker_timeout_s > 0.0)) throw InputError("--worker-timeout: must be > 0 (s)");
  c.worker_timeout_s = o.worker_timeout_s;
  return c;
}

// Plans the mission, or the best departure of the window, with `executor`
// running each search; `sweep` runs a whole departure sweep (missions level).
template <class Sweep>
PlanResult plan_with(const Planner& planner, const PlanOptions& o, const ExecutorConfig& config,
                     EdgeCostExecutor* executor, Sweep&& sweep, std::vector<DepartureCandidate>& candidates) {
  const PlanRequest base = base_request(planner.mission(), o);
  const std::unique_ptr<SearchProgress> progress = make_progress(o);
  if (o.depart_window.empty()) {
    PlanRequest request = base;
    request.executor = config.level == ParallelLevel::missions ? nullptr : executor;
    request.progress = progress.get();
    return planner.plan(request);
  }
  const std::vector<double> departures = departure_times(parse_departure_window(o.depart_window));
  PlanResult best;
  if (config.level == ParallelLevel::missions) {
    candidates = sweep(departures, best);
  } else {
    for (double t : departures) {
      PlanRequest request = base;
      request.depart_time = t;
      request.executor = executor;
      PlanResult r = planner.plan(request);
      candidates.push_back({t, r.status, r.travel_time});
      if (r.status == SearchStatus::ok &&
          (best.status != SearchStatus::ok || r.travel_time < best.travel_time)) {
        best = std::move(r);
      }
    }
  }
  if (best.status != SearchStatus::ok) {
    best.mission_name = planner.mission().name;
    best.profiles = planner.profiles();
    best.arrival_time = best.travel_time = infeasible_time;
  }
  return best;
}

int report_plan(const PlanOptions& o, PlanResult& result, const ExecutorConfig& config,
                const std::vector<DepartureCandidate>& candidates, double cpu_seconds) {
  result.stats.executor = to_string(config.kind);
  result.stats.level = to_string(config.level);
  result.stats.workers = config.kind == ExecutorKind::serial ? 1 : config.workers;
  result.stats.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count();
  if (!o.output.empty()) write_file_atomically(o.output, result_xml(result));
  if (result.status == SearchStatus::ok) write_exports(result, o.exports, o.max_waypoints);
  if (o.json) {
    std::cout << result_json(result, candidates, cpu_seconds);
  } else if (result.status == SearchStatus::ok) {
    std::cout << "route found: " << result.legs.size() << " legs, travel time " << result.travel_time
              << ", departure " << result.depart_time << ", arrival " << result.arrival_time << "\n";
  } else {
    std::cout << "no route found\n";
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
  std::vector<double> times;
  std::string band;  // "TOP:BOTTOM" in m
  int nx = 60;
  int ny = 40;
};

std::pair<double, double> parse_band(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InputError("--band '" + text + "': expected TOP:BOTTOM in m");
  try {
    const double top = std::stod(text.substr(0, colon));
    const double bottom = std::stod(text.substr(colon + 1));
    if (!(bottom >= top) || top < 0.0) throw InputError("--band '" + text + "': needs 0 <= TOP <= BOTTOM (m)");
    return {top, bottom};
  } catch (const std::logic_error&) {
    throw InputError("--band '" + text + "': expected TOP:BOTTOM in m");
  }
}

int run_plan_local(const Planner& planner, const PlanOptions& o, const ExecutorConfig& config) {
  std::unique_ptr<EdgeCostExecutor> executor = make_local_executor(planner.traverser(), config);
  std::vector<DepartureCandidate> candidates;
  PlanResult result = plan_with(
      planner, o, config, executor.get(),
      [&](const std::vector<double>& departures, PlanResult& best) {
        const int workers = config.kind == ExecutorKind::threads ? config.workers : 1;
        return sweep_departures_threads(planner, base_request(planner.mission(), o), departures, workers, best);
      },
      candidates);
  return report_plan(o, result, config, candidates, process_cpu_seconds());
}

#ifdef AUVPLAN_HAVE_MPI
int run_plan_mpi(int argc, char** argv, Mission mission, const PlanOptions& o, ExecutorConfig config) {
  MpiSession session(argc, argv);
  config.workers = session.size() - 1;
  try {
    const Planner planner(std::move(mission));
    if (!session.is_master()) {
      serve_mpi_worker(session, planner, config);
      return exit_code_ok;
    }
    std::unique_ptr<MpiExecutor> executor = make_mpi_executor(session, planner.traverser(), config);
    std::vector<DepartureCandidate> candidates;
    PlanResult result = plan_with(
        planner, o, config, executor.get(),
        [&](const std::vector<double>& departures, PlanResult& best) {
          PlanRequest request = base_request(planner.mission(), o);
          auto found = executor->sweep_departures(departures, request.start);
          const int index = best_departure(found);
          if (index >= 0) {
            request.depart_time = found[static_cast<std::size_t>(index)].depart;
            best = planner.plan(request);
          }
          return found;
        },
        candidates);
    executor->shutdown();
    return report_plan(o, result, config, candidates, process_cpu_seconds() + executor->worker_cpu_seconds());
  } catch (const Error& e) {
    if (session.is_master()) std::cerr << "auvplan: error: " << e.what() << "\n";
    // A lost or failed worker cannot be relied on to stop: end every rank.
    if (e.code() == ErrorCode::worker_failed) session.abort(exit_code(e.code()));
    return exit_code(e.code());
  }
}
#endif

int run_plan(int argc, char** argv, const PlanOptions& o) {
  Mission mission = read_mission(o.mission);
  if (!o.current.empty()) {
    if (mission.current.model != "netcdf") throw InputError("--current: the mission's current model is not netcdf");
    mission.current.files = o.current;
  }
  check_exports(mission.geodetic.has_value(), o.exports);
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
};

int run_evaluate(const EvaluateCliOptions& o) {
  if (o.straight == !o.route.empty()) throw InputError("evaluate: give either a ROUTE file or --straight");
  const Planner planner(read_mission(o.mission));
  const Mission& mission = planner.mission();
  check_exports(mission.geodetic.has_value(), o.exports);
  std::vector<Vec2> waypoints;
  EvaluateOptions options;
  if (o.straight) {
    waypoints = straight_line(mission);
    options.source = "--straight";
  } else {
    const RouteWaypoints route = read_route(o.route);
    std::optional<LocalFrame> frame;
    if (mission.geodetic) frame.emplace(mission.geodetic->origin.lon, mission.geodetic->origin.lat);
    waypoints = route_frame_positions(route, frame ? &*frame : nullptr);
    options.source = o.route;
    options.source_lines = route.lines;
    if (route.format == "result_xml") {
      // A result planned in this mission's frame is flown on its own frame
      // coordinates, so re-evaluating it reproduces it bit for bit.
      const PlanResult planned = read_result_xml(o.route);
      const bool same_frame = planned.geo.has_value() == mission.geodetic.has_value() &&
                              (!planned.geo || (planned.geo->origin.lon == mission.geodetic->origin.lon &&
                                                planned.geo->origin.lat == mission.geodetic->origin.lat));
      if (same_frame) waypoints = route_positions(planned);
    }
    if (!route.includes_start) {
      waypoints.insert(waypoints.begin(), mission.start);
      options.source_lines.insert(options.source_lines.begin(), 0);
    }
  }
  if (!o.profile.empty()) {
    const auto [top, bottom] = parse_band(o.profile);
    options.fixed_profile = DiveProfile{top, bottom};
  }
  PlanOptions as_plan;
  as_plan.at = o.at;
  options.depart_time = base_request(mission, as_plan).depart_time;
  const PlanResult result = planner.evaluate(waypoints, options);
  if (!o.output.empty()) write_file_atomically(o.output, result_xml(result));
  if (result.status == SearchStatus::ok) write_exports(result, o.exports, o.max_waypoints);
  if (o.json) {
    std::cout << result_json(result);
  } else if (result.status == SearchStatus::ok) {
    std::cout << "route flown: " << result.legs.size() << " legs, travel time " << result.travel_time << ", arrival "
              << result.arrival_time << "\n";
  } else {
    std::cout << "leg " << result.infeasible_legs.front() + 1 << " of " << result.legs.size()
              << " cannot be flown\n";
  }
  return result.status == SearchStatus::ok ? exit_code_ok : exit_code_no_route;
}

int run_export(const std::string& result_path, const std::vector<std::string>& specs, int max_waypoints) {
  const PlanResult result = read_result_xml(result_path);
  if (result.status != SearchStatus::ok) throw InputError(result_path + ": the result has no route to export");
  check_exports(result.geo.has_value(), specs);
  write_exports(result, specs, max_waypoints);
  return exit_code_ok;
}

int run_field(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> variables;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == o.size()) {
      throw InputError("--variable '" + o + "': expected ROLE=NAME");
    }
    variables[o.substr(0, eq)] = o.substr(eq + 1);
  }
  std::cout << field::describe_netcdf(files, variables).text;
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
  const Planner planner(read_mission(o.mission));
  const Mission& mission = planner.mission();
  const CurrentField& field = planner.field();
  FieldSampling sampling;
  sampling.nx = o.nx;
  sampling.ny = o.ny;
  sampling.times = o.times.empty() ? std::vector<double>{mission.start_time} : o.times;
  if (!o.band.empty()) std::tie(sampling.z_top, sampling.z_bottom) = parse_band(o.band);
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"auvplan: time-optimal AUV path planning in time-varying, depth-dependent currents.\n"
               "Exit codes: 0 route found, 1 internal error, 2 invalid input, 3 no route,\n"
               "4 output not written, 5 parallel worker failed."};
  app.set_version_flag("--version", std::string("auvplan ") + auvplan::version_string);
  app.require_subcommand(1);

  PlanOptions plan;
  CLI::App* plan_cmd = app.add_subcommand("plan", "Plan the time-optimal route of a mission");
  plan_cmd->add_option("mission", plan.mission, "Mission XML file")->required();
  plan_cmd->add_option("-o,--output", plan.output, "Write the route to this result XML file");
  plan_cmd->add_flag("--json", plan.json, "Print a JSON summary on stdout");
  plan_cmd->add_option("--algorithm", plan.algorithm, "Override the mission's search algorithm")
      ->check(CLI::IsMember({"astar", "dijkstra"}));
  plan_cmd->add_option("--executor", plan.executor, "serial | threads | mpi | hybrid (mpi ranks running threads)")
      ->check(CLI::IsMember({"serial", "threads", "mpi", "hybrid"}));
  plan_cmd->add_option("--workers", plan.workers,
                       "Worker threads (threads; default: all cores). Under mpirun the workers are ranks 1..N-1")
      ->check(CLI::Range(1, 4096));
  plan_cmd->add_option("--threads", plan.threads_per_worker, "Threads in each MPI worker rank (hybrid; default: all cores)")
      ->check(CLI::Range(1, 4096));
  plan_cmd->add_option("--level", plan.level, "Parallel level: profiles (the paper's P-TVE) | expansion | missions")
      ->check(CLI::IsMember({"profiles", "expansion", "missions"}));
  plan_cmd->add_option("--lookahead", plan.lookahead,
                       "Expansions costed per batch: the expanded node and the next ones in the queue "
                       "(0: auto, 4 for parallel executors at the expansion level, else 1)")
      ->check(CLI::Range(0, max_lookahead));
  plan_cmd->add_option("--lookahead-mode", plan.lookahead_mode,
                       "batch: a batch per node without costs, waited for whole | window: keep the next nodes "
                       "submitted, wait only for the settled one (default: window for mpi and hybrid at the "
                       "expansion level, else batch)")
      ->check(CLI::IsMember({"batch", "window"}));
  plan_cmd->add_option("--idle", plan.idle, "Idle MPI workers: busy (blocking receive) | sleep:MS (probe, sleep MS ms)");
  plan_cmd->add_option("--depart-window", plan.depart_window,
                       "T0:T1:DT: plan every departure T0, T0+DT, ... <= T1 (time units); keep the least travel time");
  plan_cmd->add_option("--worker-timeout", plan.worker_timeout_s, "Seconds without an answer before a worker is lost");
  plan_cmd->add_option("--from", plan.from, "Replan from here: LON,LAT (geodetic missions) or X,Y");
  plan_cmd->add_option("--at", plan.at, "Replan departing at this time: ISO 8601 UTC (geodetic) or mission time units");
  plan_cmd->add_option("--current", plan.current, "Replan with these newer forecast files (netcdf missions)");
  plan_cmd->add_option("--refine", plan.refine,
                       "on: refine the graph route toward the continuous optimum (free waypoints) | off: the "
                       "graph route (default: the mission's <search refine>, on)")
      ->check(CLI::IsMember({"on", "off"}));
  plan_cmd->add_flag("-q,--quiet", plan.quiet, "No progress display on stderr");
  plan_cmd->add_option("--export", plan.exports,
                       "FORMAT:PATH, repeatable: goto, yo, kml, geojson, gpx, csv, netcdf (docs/exports.md)");
  plan_cmd->add_option("--max-waypoints", plan.max_waypoints, "Most waypoints per Slocum goto file")
      ->check(CLI::Range(1, 1000));
  plan_cmd->add_option("--inject-fault", plan.inject_fault, "Test only: throw:N | hang:N | exit:N in worker 1 after N tasks")
      ->group("");

  EvaluateCliOptions evaluate;
  CLI::App* evaluate_cmd =
      app.add_subcommand("evaluate", "Re-simulate a given route under the mission's current (compare routes)");
  evaluate_cmd->add_option("mission", evaluate.mission, "Mission XML file")->required();
  evaluate_cmd->add_option("route", evaluate.route, "Route: result XML, GeoJSON, CSV or Slocum goto_l .ma file");
  evaluate_cmd->add_flag("--straight", evaluate.straight, "Evaluate the straight line from start to goal");
  evaluate_cmd->add_option("--profile", evaluate.profile, "Fly every leg on this band CLIMB:DIVE (m) instead of the best");
  evaluate_cmd->add_option("--at", evaluate.at, "Departure time: ISO 8601 UTC (geodetic) or mission time units");
  evaluate_cmd->add_option("-o,--output", evaluate.output, "Write the evaluated route to this result XML file");
  evaluate_cmd->add_flag("--json", evaluate.json, "Print the JSON summary on stdout");
  evaluate_cmd->add_option("--export", evaluate.exports, "FORMAT:PATH, repeatable (as for plan)");
  evaluate_cmd->add_option("--max-waypoints", evaluate.max_waypoints, "Most waypoints per Slocum goto file")
      ->check(CLI::Range(1, 1000));

  std::string export_result;
  std::vector<std::string> export_specs;
  int export_max_waypoints = 8;
  CLI::App* export_cmd = app.add_subcommand("export", "Export a result XML to pilot formats");
  export_cmd->add_option("result", export_result, "Result XML written by plan or evaluate -o")->required();
  export_cmd->add_option("exports", export_specs, "FORMAT:PATH ... (goto, yo, kml, geojson, gpx, csv, netcdf)")
      ->required();
  export_cmd->add_option("--max-waypoints", export_max_waypoints, "Most waypoints per Slocum goto file")
      ->check(CLI::Range(1, 1000));

  std::vector<std::string> field_files;
  std::vector<std::string> field_variables;
  CLI::App* field_cmd = app.add_subcommand("field", "Describe ocean forecast files (NetCDF) for a pilot");
  field_cmd->add_option("files", field_files, "NetCDF files of one forecast (joined along time)")->required();
  field_cmd->add_option("--variable", field_variables, "ROLE=NAME override, repeatable (roles: u v lon lat x y depth time mask angle h zeta)");

  CLI::App* noop_cmd = app.add_subcommand("mpi-noop", "Start, initialise MPI and exit (MPI launch overhead alone)");

  ProfilesOptions profiles;
  CLI::App* profiles_cmd = app.add_subcommand("profiles", "Print the mission's dive-profile table");
  profiles_cmd->add_option("mission", profiles.mission, "Mission XML file")->required();
  profiles_cmd->add_flag("--json", profiles.json, "Print JSON");

  SampleOptions sample;
  CLI::App* sample_cmd = app.add_subcommand("sample", "Sample the mission's current field on a lattice (JSON, for plots)");
  sample_cmd->add_option("mission", sample.mission, "Mission XML file")->required();
  sample_cmd->add_option("-o,--output", sample.output, "Write JSON here instead of stdout");
  sample_cmd->add_option("--times", sample.times, "Times to sample (time units), comma separated")->delimiter(',');
  sample_cmd->add_option("--band", sample.band, "Depth band TOP:BOTTOM in m (default 0:0, the surface)");
  sample_cmd->add_option("--nx", sample.nx, "Lattice points in x")->check(CLI::Range(2, 2000));
  sample_cmd->add_option("--ny", sample.ny, "Lattice points in y")->check(CLI::Range(2, 2000));

  try {
    app.parse(argc, argv);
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
    if (field_cmd->parsed()) return run_field(field_files, field_variables);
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
