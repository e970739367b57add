// The TVE search: a time-dependent, label-setting search on arrival time
// (Dijkstra, or A* with an admissible heuristic). Edge costs are asked for
// lazily, when a node is expanded, at that node's arrival time.
//
// This module knows nothing of fields or executors: it sees a graph and an
// EdgeCostBatch, which maps (edge, departure time) to (arrival time, profile).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "auvplan/grid.hpp"
#include "auvplan/traverse.hpp"

namespace auvplan {

enum class SearchAlgorithm { dijkstra, astar };

/// One edge to cost: leave `from` at `depart` towards `to`.
struct EdgeTask {
  NodeId from = no_node;
  NodeId to = no_node;
  double depart = 0.0;  // time units
  /// An arrival later than this cannot change the search (the head already has
  /// an earlier arrival, or it could not beat the goal's): evaluation may stop
  /// there and report the edge infeasible. infeasible_time: no cut-off.
  double cutoff = infeasible_time;  // time units
};

/// The cost of an edge: its arrival time and the profile that achieves it.
struct EdgeCost {
  double arrive = infeasible_time;  // time units; infeasible_time when no profile works
  int profile = -1;                 // best profile index; -1 when infeasible
};

/// Costs a batch of edges: the out-edges of one expanded node. Implementations
/// decide how the (edge x profile) work is spread (serially, on threads, over MPI).
class EdgeCostBatch {
 public:
  using Ticket = std::uint64_t;
  virtual ~EdgeCostBatch() = default;
  /// Fills costs[i] for tasks[i]. Must be deterministic: the same tasks give
  /// bit-identical costs however the work is spread.
  virtual void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) = 0;
  /// Asynchronous use (the window lookahead): hands the batch out and may
  /// return before it is costed. `tasks` is copied; `costs` must stay valid
  /// until wait(ticket) has returned or ready(ticket) has said true. An
  /// implementation that throws from submit, wait or ready drops every batch
  /// in flight: it writes into no `costs` afterwards. The default costs the
  /// batch at once.
  virtual Ticket submit(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) {
    evaluate(tasks, costs);
    return 0;
  }
  /// Blocks until the batch of `ticket` is costed.
  virtual void wait(Ticket /*ticket*/) {}
  /// Whether the batch of `ticket` is costed; does not block.
  [[nodiscard]] virtual bool ready(Ticket /*ticket*/) { return true; }
};

/// How the lookahead hands out the expansions of the nodes next in the queue.
enum class LookaheadMode {
  /// A node without costs is costed together with the next lookahead-1 nodes
  /// of the queue, in one batch that is waited for as a whole.
  batch,
  /// Every settled node keeps the next lookahead-1 nodes of the queue
  /// submitted (EdgeCostBatch::submit), one batch per node, and the search
  /// waits only for the node it settles: work flows without a barrier per
  /// batch when the executor is asynchronous.
  window,
};

/// Told how far a search has got, from the search's own thread.
class SearchProgress {
 public:
  virtual ~SearchProgress() = default;
  /// `expanded` of at most `nodes` nodes expanded so far; called every few
  /// expansions and once at the end. Must be cheap.
  virtual void on_progress(std::uint64_t expanded, std::uint64_t nodes) = 0;
  /// After the search, the route refinement (refine.hpp): `evaluations` edges
  /// costed of at most `budget`, and the best arrival so far (time units).
  /// Called after every refinement sweep; by default nothing.
  virtual void on_refine(std::uint64_t evaluations, std::uint64_t budget, double best_arrival) {
    (void)evaluations;
    (void)budget;
    (void)best_arrival;
  }
  /// A departure sweep whose searches run at once (the missions level): `done`
  /// of `total` departures planned. Calls never overlap. By default nothing.
  virtual void on_departures(std::size_t done, std::size_t total) {
    (void)done;
    (void)total;
  }
  /// A departure sweep planned one search after another: search `index`
  /// (1-based) of `total` begins. By default nothing.
  virtual void on_search(std::size_t index, std::size_t total) {
    (void)index;
    (void)total;
  }
  // Any hook may throw (e.g. Cancelled, error.hpp) to stop the plan: the
  // search, the refinement and the executors unwind without leaving work behind.
};

struct SearchStats {
  std::uint64_t nodes_expanded = 0;  // nodes settled and expanded
  std::uint64_t edges_evaluated = 0;  // edges costed
  std::uint64_t batches = 0;         // batches handed to EdgeCostBatch (evaluate or submit)
  std::uint64_t speculative_hits = 0;  // expansions served by a lookahead evaluation
  std::uint64_t deferred_edges = 0;    // edges past a provisional cut-off, put back in the queue
  std::uint64_t recosted_edges = 0;    // deferred edges costed again when their entry came up
};

enum class SearchStatus { ok, no_route };

struct SearchOutcome {
  SearchStatus status = SearchStatus::no_route;
  std::vector<NodeId> nodes;       // start ... goal
  std::vector<double> times;       // arrival time at each node (times[0] = departure)
  std::vector<int> profiles;       // profile of the edge into nodes[i] (profiles[0] = -1)
  SearchStats stats;
};

/// Runs the search from `start` (leaving at `depart`) to `goal`.
/// `lower_bound_to_goal` is, per node, a lower bound on the remaining travel time
/// (time units) for A*; it must be consistent. Pass an empty span for Dijkstra.
/// `lookahead` (>= 1) is how many expansions are costed ahead: the node being
/// expanded and the next lookahead-1 nodes of the queue, costed at their
/// current arrivals and used only if those still hold when they are settled
/// (in one batch, or in one batch per node with LookaheadMode::window).
/// The outcome does not depend on it, provided a cost depends on its task's
/// cut-off only by being reported infeasible when its arrival would exceed
/// it; the number of batches and of edges costed depend on it and on `mode`
/// (never on the timing of an asynchronous executor).
/// `provisional_margin` > 0 (dimensionless; A* only) costs edges first under a
/// provisional cut-off, a guess at the goal's arrival (extrapolated from the
/// settled nodes, times 1 + margin) minus the head's bound; an edge past it is
/// put back in the queue and costed again only if the search gets there
/// before the goal. The outcome (route, times, profiles, expansions) is the
/// same; the work is smaller where cut-offs would otherwise be infinite
/// (docs/design.md, "Deferred edges"). 0: off.
[[nodiscard]] SearchOutcome time_dependent_search(const SearchGraph& graph, NodeId start, NodeId goal,
                                                  double depart, EdgeCostBatch& costs,
                                                  std::span<const double> lower_bound_to_goal = {},
                                                  SearchProgress* progress = nullptr,
                                                  std::size_t lookahead = 1,
                                                  LookaheadMode mode = LookaheadMode::batch,
                                                  double provisional_margin = 0.0);

[[nodiscard]] const char* to_string(SearchAlgorithm algorithm) noexcept;
[[nodiscard]] const char* to_string(SearchStatus status) noexcept;
[[nodiscard]] const char* to_string(LookaheadMode mode) noexcept;

}  // namespace auvplan
