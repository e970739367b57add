#include <algorithm>
#include <cstdint>
#include <utility>

#include "auvplan/error.hpp"
#include "auvplan/search.hpp"

namespace auvplan {
namespace {

struct QueueEntry {
  double key;     // arrival time (+ lower bound for A*)
  NodeId node;
  // Ties on the key go to the lower node id, so the order is deterministic.
  friend bool operator>(const QueueEntry& a, const QueueEntry& b) noexcept {
    return a.key > b.key || (a.key == b.key && a.node > b.node);
  }
};

// Expansions evaluated ahead of time: the out-edges of a node that was near
// the top of the queue, costed at the arrival it had then. Used only if that
// arrival is still the node's when it is settled.
struct SpeculativeExpansion {
  double depart = 0.0;
  std::vector<NodeId> heads;
  std::vector<EdgeCost> costs;
};

}  // namespace

SearchOutcome time_dependent_search(const SearchGraph& graph, NodeId start, NodeId goal, double depart,
                                    EdgeCostBatch& costs, std::span<const double> lower_bound_to_goal,
                                    SearchProgress* progress, std::size_t lookahead) {
  const std::size_t n = graph.node_count();
  if (start >= n || goal >= n) throw Error(ErrorCode::internal, "search: start or goal is not a node");
  if (!lower_bound_to_goal.empty() && lower_bound_to_goal.size() != n) {
    throw Error(ErrorCode::internal, "search: one lower bound per node is needed");
  }
  if (lookahead == 0) throw Error(ErrorCode::internal, "search: lookahead must be at least 1");
  const auto bound = [&](NodeId v) { return lower_bound_to_goal.empty() ? 0.0 : lower_bound_to_goal[v]; };

  std::vector<double> arrival(n, infeasible_time);
  std::vector<NodeId> predecessor(n, no_node);
  std::vector<int> profile(n, -1);
  std::vector<char> settled(n, 0);
  // A binary min-heap on (key, node); the order is total, so the sequence of
  // pops does not depend on how entries were pushed.
  std::vector<QueueEntry> heap;
  heap.reserve(1024);
  const auto push = [&](QueueEntry e) {
    heap.push_back(e);
    std::push_heap(heap.begin(), heap.end(), std::greater<>{});
  };
  const auto pop = [&] {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
    const QueueEntry e = heap.back();
    heap.pop_back();
    return e;
  };
  // An arrival later than this at v could neither relax v nor, through v, beat
  // the goal's tentative arrival (bounds are consistent), so an edge's cost
  // need not be known beyond it. It only decreases as the search goes on.
  const auto cutoff_for = [&](NodeId v) { return std::min(arrival[v], arrival[goal] - bound(v)); };

  std::vector<NodeId> heads(graph.max_out_degree());
  std::vector<EdgeTask> tasks;
  std::vector<EdgeCost> results;
  std::vector<std::int32_t> speculation_of(lookahead > 1 ? n : 0, -1);
  std::vector<SpeculativeExpansion> speculations;
  std::vector<std::int32_t> free_slots;
  std::vector<QueueEntry> peeked;
  std::vector<std::pair<std::int32_t, std::size_t>> batch_slots;  // (slot, first task) of this batch

  const auto add_tasks = [&](NodeId u, std::vector<NodeId>* keep_heads) {
    const std::size_t degree = graph.out_edges(u, heads);
    for (std::size_t k = 0; k < degree; ++k) {
      const NodeId v = heads[k];
      if (settled[v]) continue;
      tasks.push_back({u, v, arrival[u], cutoff_for(v)});
      if (keep_heads) keep_heads->push_back(v);
    }
  };
  const auto relax = [&](NodeId u, NodeId v, const EdgeCost& c) {
    // The filter matters only for speculative costs, evaluated under a larger
    // cutoff: a cost past today's cutoff is what the search would have seen
    // as infeasible.
    if (c.profile >= 0 && c.arrive <= cutoff_for(v) && c.arrive < arrival[v]) {
      arrival[v] = c.arrive;
      predecessor[v] = u;
      profile[v] = c.profile;
      push({c.arrive + bound(v), v});
    }
  };

  SearchOutcome outcome;
  arrival[start] = depart;
  push({depart + bound(start), start});
  while (!heap.empty()) {
    const QueueEntry top = pop();
    const NodeId u = top.node;
    if (settled[u]) continue;
    settled[u] = 1;
    if (u == goal) break;
    ++outcome.stats.nodes_expanded;
    if (progress && (outcome.stats.nodes_expanded & 63u) == 0) progress->on_progress(outcome.stats.nodes_expanded, n);

    if (lookahead > 1 && speculation_of[u] >= 0) {
      const std::int32_t slot = speculation_of[u];
      speculation_of[u] = -1;
      free_slots.push_back(slot);
      const SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(slot)];
      if (spec.depart == arrival[u]) {
        ++outcome.stats.speculative_hits;
        for (std::size_t k = 0; k < spec.heads.size(); ++k) {
          if (!settled[spec.heads[k]]) relax(u, spec.heads[k], spec.costs[k]);
        }
        continue;
      }
    }

    tasks.clear();
    batch_slots.clear();
    add_tasks(u, nullptr);
    const std::size_t own = tasks.size();
    if (lookahead > 1) {
      // Cost the expansions of the next nodes in the queue in the same batch.
      peeked.clear();
      std::size_t looked = 0;
      while (batch_slots.size() + 1 < lookahead && looked < 4 * lookahead && !heap.empty()) {
        const QueueEntry e = pop();
        const NodeId w = e.node;
        if (settled[w] || e.key != arrival[w] + bound(w)) continue;  // would be skipped anyway
        peeked.push_back(e);
        ++looked;
        if (w == goal || speculation_of[w] >= 0) continue;
        if (free_slots.empty()) {
          free_slots.push_back(static_cast<std::int32_t>(speculations.size()));
          speculations.emplace_back();
        }
        const std::int32_t slot = free_slots.back();
        free_slots.pop_back();
        SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(slot)];
        spec.depart = arrival[w];
        spec.heads.clear();
        batch_slots.push_back({slot, tasks.size()});
        add_tasks(w, &spec.heads);
        speculation_of[w] = slot;
      }
      for (const QueueEntry& e : peeked) push(e);
    }
    if (tasks.empty()) continue;
    results.resize(tasks.size());
    costs.evaluate(tasks, std::span<EdgeCost>(results.data(), tasks.size()));
    ++outcome.stats.batches;
    outcome.stats.edges_evaluated += tasks.size();
    for (const auto& [slot, first] : batch_slots) {
      SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(slot)];
      spec.costs.assign(results.begin() + static_cast<std::ptrdiff_t>(first),
                        results.begin() + static_cast<std::ptrdiff_t>(first + spec.heads.size()));
    }
    for (std::size_t k = 0; k < own; ++k) relax(u, tasks[k].to, results[k]);
  }

  if (progress) progress->on_progress(outcome.stats.nodes_expanded, n);
  if (!settled[goal]) return outcome;
  outcome.status = SearchStatus::ok;
  for (NodeId v = goal; v != no_node; v = predecessor[v]) {
    outcome.nodes.push_back(v);
    outcome.times.push_back(arrival[v]);
    outcome.profiles.push_back(profile[v]);
  }
  std::reverse(outcome.nodes.begin(), outcome.nodes.end());
  std::reverse(outcome.times.begin(), outcome.times.end());
  std::reverse(outcome.profiles.begin(), outcome.profiles.end());
  return outcome;
}

const char* to_string(SearchAlgorithm algorithm) noexcept {
  return algorithm == SearchAlgorithm::astar ? "astar" : "dijkstra";
}

const char* to_string(SearchStatus status) noexcept { return status == SearchStatus::ok ? "ok" : "no_route"; }

}  // namespace auvplan
