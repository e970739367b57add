// Running a plan as `auvplan plan` does, for every front end (the command line,
// the Python module): options to an executor configuration, the replanning
// start and time, a departure window swept one departure after another or at
// the missions level, the result completed as it is reported, and the outputs
// checked before any work and written all or nothing.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "auvplan/export.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/parallel.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/scenarios.hpp"

namespace auvplan {

/// The executor options of `auvplan plan` (docs/cli.md), as text and numbers.
struct ExecutorOptions {
  std::string executor = "serial";  // serial | threads | mpi | hybrid
  std::string level = "expansion";  // profiles | expansion | missions
  std::string idle = "busy";        // busy | sleep:MS (ms)
  std::string inject_fault;         // test only: throw:N | hang:N | exit:N
  int workers = 0;                  // 0: the executor's default (threads: every core)
  int threads_per_worker = 1;       // hybrid; <= 1: every core
  int lookahead = 0;                // 0: auto
  std::string lookahead_mode;       // empty: auto
  double worker_timeout_s = 300.0;  // s, in (0, 604800]
};
/// Throws InputError naming the option.
[[nodiscard]] ExecutorConfig make_executor_config(const ExecutorOptions& options);

/// The start and departure of a replanning: `from` "LON,LAT" (geodetic) or
/// "X,Y", `at` a time (times.hpp); empty: the mission's. Throws InputError.
[[nodiscard]] PlanRequest replanning_request(const Planner& planner, const std::string& from, const std::string& at);

/// Plans a whole departure sweep at the missions level: returns every
/// candidate and puts the best plan in `best` (left as it is when none has a route).
using DepartureSweep =
    std::function<std::vector<DepartureCandidate>(const std::vector<double>& departures, PlanResult& best,
                                                  SearchProgress* progress)>;

struct PlanRun {
  PlanResult result;
  std::vector<DepartureCandidate> candidates;  // a departure window's, in departure order; else empty
};

/// Plans `base` (its executor and progress are replaced), or, with a
/// `depart_window` (times.hpp syntax), every departure of the window keeping
/// the least travel time: one search after another with `executor`, or at the
/// missions level through `sweep`. When no departure has a route, the first
/// departure's plan says why. Throws InputError for a window outside the forecast.
[[nodiscard]] PlanRun run_plan(const Planner& planner, const PlanRequest& base, const ExecutorConfig& config,
                               EdgeCostExecutor* executor, const std::string& depart_window, SearchProgress* progress,
                               const DepartureSweep& sweep);

/// run_plan on this machine (serial or threads executor; the missions level on threads).
[[nodiscard]] PlanRun run_plan_local(const Planner& planner, const PlanRequest& base, const ExecutorConfig& config,
                                     const std::string& depart_window, SearchProgress* progress = nullptr);

/// A mission with <scenarios>: the robust route, or the best of a departure
/// window (departures compete on the objective minus the departure), from a
/// request (its start, departure in time units, label cap and extra refinement
/// routes: replanning); its executor is made from `config`. The request's
/// `progress` (may be null) is called during each robust search (on_progress
/// counts labels) and before each departure of a window (on_search); an
/// exception it throws, such as Cancelled, stops the plan.
[[nodiscard]] PlanRun run_plan_scenarios(const ScenarioPlanner& planner, const ExecutorConfig& config,
                                         const ScenarioRequest& base, const std::string& depart_window);

/// Completes a result as `auvplan plan` reports it: the straight line from
/// `start` (the mission's when empty; not for results over scenarios), the
/// executor, level and workers in the stats, and the run's wall time (s).
void finish_plan_result(const Planner& planner, PlanResult& result, std::optional<Vec2> start,
                        const ExecutorConfig& config, double total_seconds);

/// What `auvplan plan` does with a mission's <guidance> (docs/guidance.md): the
/// planned route flown by the guidance model, the waypoint list chosen for how
/// the glider flies (choose_flyable_list) and that list flown by the ideal
/// vehicle, which is what the exports write, with the options the guidance sets.
struct GuidedPlan {
  GuidanceConfig config;
  FlyableList flyable;
  GuidedFlight route_flight;    // the planned route itself, guided
  PlanResult exported;          // the flyable list flown by the ideal vehicle: what the exports write
  ExportOptions export_options; // list_when_wpt_dist_m, guided_model, guided_arrivals (max_waypoints is the caller's)
};
/// The exports' settings from a mission's <guidance> (the goto radius is the
/// model's, the .mi missions surface as it does); the defaults without one.
[[nodiscard]] ExportOptions mission_export_options(const Mission& mission);
/// nullopt without a route, for results over scenarios, without <guidance> or
/// with the ideal model (the exports then write the planned route).
[[nodiscard]] std::optional<GuidedPlan> plan_guidance(const Planner& planner, const PlanResult& result);
/// The `auvplan plan --json` document of a guided plan (with its trailing
/// newline): guided_result_json of the chosen list, its `guidance` block adding
/// ideal_travel_time, best_travel_time, lists_tried, route_travel_time (null when
/// the planned route flown guided misses the goal) and route_surfacings.
[[nodiscard]] std::string guided_plan_json(const PlanResult& result, const GuidedPlan& guided,
                                           std::span<const DepartureCandidate> departures, double cpu_seconds,
                                           int indent = 2);

/// Rejects FORMAT:PATH export specs a mission cannot satisfy (geodetic-only formats
/// of a cartesian mission), before anything runs. Throws InputError.
void check_exports(bool geodetic, const std::vector<std::string>& specs);
/// Checks before any work that `output` (a result XML path; empty: none) and
/// every export can be written. Throws Error(output_failed).
void check_outputs(const std::string& output, const std::vector<std::string>& specs);
/// Writes `output` (with `xml`) and the exports of a route all or nothing
/// (none when there is no route), with `options` (its max_waypoints set to
/// `max_waypoints`); returns the exporters' warnings.
[[nodiscard]] std::vector<std::string> write_outputs(const std::string& output, const std::string& xml,
                                                     const PlanResult& result, const std::vector<std::string>& specs,
                                                     int max_waypoints, ExportOptions options = {});

}  // namespace auvplan
