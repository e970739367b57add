// Robust planning over several forecast scenarios: one route (waypoints and one
// dive profile per leg, what the glider is given) flown in K possible oceans,
// chosen to minimise the latest arrival (worst) or the weighted mean arrival
// (expected) over them.
//
// The search is a Pareto label-setting search on vectors of arrival times, one
// per scenario (docs/design.md, "Robust routes over scenarios", says why it is
// exact). Like search.hpp it knows nothing of fields: it sees a graph and a
// ScenarioCostBatch, which flies (edge, profile) pairs in one scenario.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "auvplan/grid.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/parallel.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/search.hpp"
#include "auvplan/traverse.hpp"

namespace auvplan {

struct RobustRoute;  // scenarios/robust_refiner.hpp

/// One (edge, profile) pair to fly in one scenario.
struct ScenarioEdgeTask {
  NodeId from = no_node;
  NodeId to = no_node;
  std::uint32_t profile = 0;
  double depart = 0.0;              // time units
  double cutoff = infeasible_time;  // an arrival later than this may be reported infeasible (time units)
};

/// Flies batches of (edge, profile) pairs in one scenario.
class ScenarioCostBatch {
 public:
  virtual ~ScenarioCostBatch() = default;
  /// arrivals[i]: tasks[i].depart + its travel time in scenario `scenario`
  /// with its profile; infeasible_time when it cannot be flown. One that
  /// would arrive after its cut-off gets infeasible_time or a lower bound on
  /// its arrival past the cut-off (EdgeTraverser::travel_times' bound_cut_offs;
  /// the search remembers it for later departures). Deterministic: the same
  /// tasks give bit-identical arrivals however the work is spread.
  virtual void evaluate(std::size_t scenario, std::span<const ScenarioEdgeTask> tasks, std::span<double> arrivals) = 0;
  /// Tasks of several scenarios in one batch (tasks[i] in scenarios[i]): the
  /// same arrivals as evaluate. The default calls evaluate once per run of
  /// tasks of one scenario.
  virtual void evaluate_mixed(std::span<const std::uint32_t> scenarios, std::span<const ScenarioEdgeTask> tasks,
                              std::span<double> arrivals);
  /// Runs job(0) ... job(count - 1), independent of each other, on the
  /// batch's workers (the default: in order); the first exception is rethrown.
  virtual void for_each(std::size_t count, const std::function<void(std::size_t)>& job);
  /// Whether for_each's jobs may call evaluate themselves, at once (each call
  /// flown apart from the others'): then the search gives each speculated
  /// label a job of its own. Only calls from for_each's jobs are meant; the
  /// batch need not take evaluate from threads of its caller's own.
  [[nodiscard]] virtual bool concurrent() const noexcept { return false; }
};

struct RobustSearchOptions {
  ScenarioObjective objective = ScenarioObjective::worst;
  std::vector<double> weights;        // one per scenario, summing to 1 (the expected objective)
  std::size_t profiles = 1;           // profiles per edge
  /// Lower bound on the remaining travel time (time units) of node v in
  /// scenario k at [v * K + k], consistent in each scenario; empty: 0.
  std::vector<double> lower_bounds;
  /// Lower bound on the travel time (time units) of u's i-th out-edge
  /// (graph.out_edges order) in scenario k, any profile and departure, at
  /// [(u * graph.max_out_degree() + i) * K + k] (e.g. bounds.hpp's
  /// edge_lower_bounds); empty: none. It changes which flights are skipped as
  /// hopeless, never the labels or the route.
  std::vector<double> edge_lower_bounds;
  /// Objective of a route known to exist (time units): candidates whose bound
  /// exceeds it are pruned from the start. infeasible_time: none known.
  double incumbent = infeasible_time;
  /// 0: exact. Otherwise an approximation: a node keeps at most this many
  /// labels (the goal any number); a label over the cap, the one of largest
  /// key among the new one and the node's unexpanded ones, is discarded, and
  /// the outcome's lower_bound says how much better the optimum may be.
  std::size_t max_labels_per_node = 0;
  /// Labels flown per batch (>= 1; 0 counts as 1): the expanded one and up
  /// to lookahead - 1 more next in the queue, round by round, against the
  /// state of then (speculation: fewer, larger batches for parallel
  /// executors). The route, the labels and every stat but batches and
  /// evaluations are those of lookahead 1; speculative work on labels that
  /// are never expanded, or flown again under a later cut-off, is extra.
  std::size_t lookahead = 1;
  /// Flight memory: what each (edge, profile, scenario) flight proved (its
  /// arrival, or the bound of one cut off) is remembered, and a pair whose
  /// departure on that edge is no earlier, so by FIFO cannot arrive by its
  /// cut-off, is not flown. A node's flights are remembered from its
  /// memory_after-th expansion on (1: from the first; 0: never): the
  /// bookkeeping pays only where a node is expanded many times. It changes
  /// the flights, never the labels or the route (where the flights are FIFO
  /// to within memory_margin of their travel time).
  std::uint32_t memory_after = 8;
  /// What a remembered flight proves is taken less this fraction of its
  /// travel time (dimensionless, >= 0): the integrations' own departures from
  /// FIFO, which grow with their tolerance (auvplan/traverse.hpp's fifo_margin).
  double memory_margin = 1e-6;
  /// Called every 64 labels expanded (on_progress: labels expanded, graph
  /// nodes) on the search's thread; an exception it throws (Cancelled) stops
  /// the search. Null: none.
  SearchProgress* progress = nullptr;
};

struct RobustSearchStats {
  std::uint64_t labels_created = 0;    // labels kept (neither dominated nor pruned when made)
  std::uint64_t labels_expanded = 0;   // labels taken off the queue and expanded
  std::uint64_t labels_superseded = 0; // labels removed later by a label that dominates them
  std::uint64_t candidates = 0;        // (edge, profile) pairs flown in every scenario
  std::uint64_t pruned_by_bound = 0;   // candidates whose bound could not beat the best route
  std::uint64_t dominated = 0;         // candidates dominated by a label of their node
  std::uint64_t batches = 0;           // batches handed to the ScenarioCostBatch
  std::uint64_t evaluations = 0;       // (edge, profile, scenario) triples asked for
  // Triples the flight memory showed late and dropped unflown (at lookahead
  // 1 exactly the flights saved; with speculation a label's may be counted
  // when speculated and again when expanded).
  std::uint64_t remembered = 0;
  std::uint64_t nodes_labelled = 0;    // nodes that got at least one label
  std::uint64_t max_labels_per_node = 0;  // most labels a node held at once (expanded ones included)
  std::uint64_t labels_discarded = 0;     // labels dropped by the cap (approximation only)
  [[nodiscard]] double mean_labels_per_node() const noexcept {
    return nodes_labelled == 0 ? 0.0 : static_cast<double>(labels_created) / static_cast<double>(nodes_labelled);
  }
};

struct RobustSearchOutcome {
  SearchStatus status = SearchStatus::no_route;
  std::vector<NodeId> nodes;   // start ... goal
  std::vector<int> profiles;   // profile of the edge into nodes[i] (profiles[0] = -1)
  std::vector<double> times;   // arrival at nodes[i] in scenario k at [i * K + k] (time units)
  double objective = infeasible_time;  // of the arrivals at the goal (time units)
  /// No route has an objective below this (time units): the objective when
  /// exact; with a label cap, the least key of a discarded label if lower.
  double lower_bound = infeasible_time;
  RobustSearchStats stats;
};

/// The route from `start` to `goal` (leaving at depart[k] in scenario k) whose
/// arrivals at the goal minimise the objective; one profile per edge, the same
/// in every scenario. Exact on the graph when every (edge, profile) is FIFO in
/// every scenario. Ties go to the label made first.
[[nodiscard]] RobustSearchOutcome robust_search(const SearchGraph& graph, NodeId start, NodeId goal,
                                                std::span<const double> depart, ScenarioCostBatch& costs,
                                                const RobustSearchOptions& options);

/// The objective of a vector of arrivals (time units): their maximum (worst)
/// or their weighted sum (expected); infeasible_time if any is.
[[nodiscard]] double objective_value(ScenarioObjective objective, std::span<const double> weights,
                                     std::span<const double> arrivals) noexcept;

[[nodiscard]] const char* to_string(ScenarioObjective objective) noexcept;

/// A ScenarioCostBatch over one traverser per scenario (all with the same
/// profiles): serial, or threads (a oneTBB arena of config.workers threads).
class ScenarioExecutor : public ScenarioCostBatch {
 public:
  /// Tasks name nodes at these positions (length units) until the next call.
  virtual void begin_search(std::span<const Vec2> positions) = 0;
  /// The search is over: executors whose workers can sleep let them.
  virtual void end_search() {}
  [[nodiscard]] virtual TraverseCounters counters() const = 0;
  [[nodiscard]] virtual const ExecutorConfig& config() const = 0;
  /// Runs job(0) ... job(count - 1), independent of each other, on the
  /// executor's workers (serial: in order); the first exception is rethrown.
  void for_each(std::size_t count, const std::function<void(std::size_t)>& job) override = 0;
};

/// Labels per batch of the robust search when the executor's lookahead is
/// auto (0) and it is parallel; serial: 1.
inline constexpr std::size_t default_scenario_lookahead = 4;
/// The robust search's lookahead for `config`: its lookahead when set, else
/// 1 serially and default_scenario_lookahead in parallel.
[[nodiscard]] std::size_t scenario_lookahead(const ExecutorConfig& config) noexcept;

/// Serial and threads executors; mpi and hybrid come from
/// make_mpi_scenario_executor (auvplan/mpi.hpp; here: InputError).
[[nodiscard]] std::unique_ptr<ScenarioExecutor> make_scenario_executor(std::vector<const EdgeTraverser*> traversers,
                                                                       const ExecutorConfig& config);

struct ScenarioRequest {
  std::optional<double> depart_time;       // overrides the mission's start time (time units)
  std::optional<Vec2> start;               // overrides the mission's start position (length units): replanning
  /// More starting routes for the refinement (frame coordinates, from the
  /// plan's start to the goal; others are ignored), their profiles chosen by
  /// the robust search on the route: e.g. the rest of the route being flown,
  /// so that the new route's objective is no worse than flying on along it.
  std::vector<std::vector<Vec2>> routes;
  ScenarioExecutor* executor = nullptr;    // null: a serial executor of the planner's own
  /// Start from the first scenario's own optimum flown in every scenario as
  /// the incumbent (prunes earlier; the route does not change).
  bool incumbent = true;
  /// 0: exact; otherwise the label cap of RobustSearchOptions (an approximation
  /// whose gap the result reports).
  std::size_t max_labels_per_node = 0;
  /// Overrides the mission's <search refine>: refine the robust graph route
  /// (free waypoints, one profile per leg in every scenario; never worse).
  std::optional<bool> refine;
  /// The robust search's progress (RobustSearchOptions::progress), also given
  /// to the single-scenario plans the robust plan runs; null: none.
  SearchProgress* progress = nullptr;
};

/// Plans a mission with <scenarios>. Builds one Planner per scenario (each
/// the mission with that scenario's current); the search runs on the first
/// scenario's grid (a node on land in another scenario has no flyable edges
/// there). Every scenario must give the same profile table.
class ScenarioPlanner {
 public:
  /// Throws InputError when the mission has no <scenarios> or a scenario is invalid.
  explicit ScenarioPlanner(Mission mission);
  ~ScenarioPlanner();

  /// The robust route. Its legs carry the times of the scenario that arrives
  /// last (PlanResult::robust names it); status no_route, with the scenario
  /// named, when no route can be flown in every scenario. Refined (unless the
  /// request or the mission says not), the objective's lower_bound is that of
  /// routes on the grid, which the refined route may undercut.
  [[nodiscard]] PlanResult plan(const ScenarioRequest& request = {}) const;

  /// Flies a route in every scenario. `profiles` (one per leg) commits the
  /// profiles; empty: the profiles that minimise the objective on this route
  /// (at most 64 Pareto labels per waypoint: on long routes an approximation,
  /// whose gap the objective's lower_bound reports)
  /// (the robust search on the route alone). Throws InputError as Planner::evaluate.
  [[nodiscard]] PlanResult evaluate(std::span<const Vec2> waypoints, std::span<const int> profiles,
                                    const EvaluateOptions& options = {}) const;

  [[nodiscard]] const Mission& mission() const noexcept { return mission_; }
  [[nodiscard]] std::size_t scenario_count() const noexcept { return planners_.size(); }
  /// The single-scenario planner of scenario k (its own optimum: scenario(k).plan()).
  [[nodiscard]] const Planner& scenario(std::size_t k) const { return *planners_[k]; }
  [[nodiscard]] const EdgeTraverser& traverser(std::size_t k) const { return planners_[k]->traverser(); }
  [[nodiscard]] std::vector<const EdgeTraverser*> traversers() const;
  [[nodiscard]] const std::vector<DiveProfile>& profiles() const noexcept { return planners_.front()->profiles(); }
  [[nodiscard]] const std::vector<double>& weights() const noexcept { return weights_; }

 private:
  [[nodiscard]] PlanResult finish(const std::vector<Vec2>& positions, const std::vector<int>& profiles,
                                  const std::vector<double>& times, double depart) const;
  /// The flight memory's margin for the scenarios' integration tolerances.
  [[nodiscard]] double memory_margin() const noexcept;
  /// The first scenario's grid from another start; null for the mission's own.
  /// Throws InputError when the start is not in the water in every scenario.
  [[nodiscard]] std::shared_ptr<const Grid> grid_from(Vec2 start) const;
  /// The robust graph route refined (scenarios/robust_refiner.hpp).
  [[nodiscard]] RobustRoute refine(const RobustRoute& graph, double depart, PlanStats& stats) const;
  /// The profiles that minimise the objective on a route: the robust search on
  /// the route alone (exact with max_labels 0, else with that label cap).
  [[nodiscard]] RobustSearchOutcome route_profiles(const std::vector<Vec2>& positions, double depart,
                                                   TraverseCounters* counters, std::size_t max_labels = 0) const;

  Mission mission_;
  std::vector<std::unique_ptr<Planner>> planners_;
  std::vector<double> weights_;
  bool same_grids_ = true;  // every scenario's grid has the first's vertices
};

/// The mission as scenario k alone: <current> is that scenario's, no <scenarios>.
[[nodiscard]] Mission scenario_mission(const Mission& mission, std::size_t k);

}  // namespace auvplan
