#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "auvplan/error.hpp"
#include "auvplan/search.hpp"

namespace auvplan {
namespace {

struct QueueEntry {
  double key;     // arrival time (+ lower bound for A*)
  NodeId node;    // the node, or the head of a deferred edge
  std::uint32_t deferred = 0;  // 0: the node's entry; else 1 + the deferred edge's index
  // Ties on the key go to deferred edges first (in the order they were put
  // back: one may still lower a node of that key), then to the lower node id,
  // so the order is total and deterministic.
  friend bool operator>(const QueueEntry& a, const QueueEntry& b) noexcept {
    if (a.key != b.key) return a.key > b.key;
    if ((a.deferred == 0) != (b.deferred == 0)) return a.deferred == 0;
    return a.deferred == 0 ? a.node > b.node : a.deferred > b.deferred;
  }
};

// An edge whose cost came back past a provisional cut-off: every arrival
// through it is later than `cutoff`.
struct DeferredEdge {
  NodeId from;
  NodeId to;
  double cutoff;
  std::uint64_t order;  // of the relaxation it stands for (ties: the earlier one wins)
};

// Expansions evaluated ahead of time: the out-edges of a node that was near
// the top of the queue, costed at the arrival it had then. Used only if that
// arrival is still the node's when it is settled.
struct SpeculativeExpansion {
  double depart = 0.0;
  std::vector<NodeId> heads;
  std::vector<double> cutoffs;  // each head's task cut-off (perhaps a provisional one)
  std::vector<EdgeCost> costs;
  EdgeCostBatch::Ticket ticket = 0;
  bool submitted = false;  // window mode: costs arrive through `ticket`
};
// The costs buffers are handed to the executor as spans: a reallocating
// vector of expansions must move them, not copy them.
static_assert(std::is_nothrow_move_constructible_v<SpeculativeExpansion>);

}  // namespace

SearchOutcome time_dependent_search(const SearchGraph& graph, NodeId start, NodeId goal, double depart,
                                    EdgeCostBatch& costs, std::span<const double> lower_bound_to_goal,
                                    SearchProgress* progress, std::size_t lookahead, LookaheadMode mode,
                                    double provisional_margin) {
  const std::size_t n = graph.node_count();
  if (start >= n || goal >= n) throw Error(ErrorCode::internal, "search: start or goal is not a node");
  if (!lower_bound_to_goal.empty() && lower_bound_to_goal.size() != n) {
    throw Error(ErrorCode::internal, "search: one lower bound per node is needed");
  }
  if (lookahead == 0) throw Error(ErrorCode::internal, "search: lookahead must be at least 1");
  const bool window = mode == LookaheadMode::window;
  const bool speculate = lookahead > 1 || window;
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
  // Deferred edges. Until the goal has an arrival, cut-offs are mostly
  // infinite, and integrations that run into a stall go on to the smallest
  // step. So edges are costed first under a provisional cut-off,
  // min(cutoff_for(v), level - bound(v)), `level` a guess at the goal's
  // arrival; an edge past it (while it is below the true cut-off) goes back
  // into the queue at key cut-off + bound(v). No arrival through it has a
  // smaller key, so it is costed again only if the search gets there before
  // the goal, and the labels of the nodes settled are those of the plain
  // search, whatever the level (docs/design.md, "Deferred edges"). The level:
  // the least arrival extrapolated from a settled node's progress on the
  // bound, depart + (arrival - depart) * h0 / (h0 - h) * (1 + margin), at
  // least the queue's key plus margin * h0; no guess any more once the search
  // reaches a deferred edge (the goal is later than guessed).
  const double h0 = bound(start);
  const bool defer = provisional_margin > 0.0 && std::isfinite(provisional_margin) && h0 > 0.0 && std::isfinite(h0);
  constexpr double least_progress = 0.05;  // of h0: nearer the start the extrapolation says little
  bool guessing = defer;
  double estimate = infeasible_time;
  double level = infeasible_time;
  const auto task_cutoff = [&](NodeId v) {
    const double c = cutoff_for(v);
    // A head with no finite bound gets no provisional cut-off (its key would be NaN).
    return defer && std::isfinite(bound(v)) ? std::min(c, level - bound(v)) : c;
  };
  // Relaxations are ranked by (settlement of the tail, index of the edge in
  // its expansion): a deferred edge relaxes late, and on an exact tie of
  // arrivals the label must still be the one the plain search keeps, that of
  // the relaxation it made first.
  std::vector<std::uint64_t> order_of(n, ~std::uint64_t{0});
  std::uint64_t settle_count = 0;
  const auto order_at = [](std::uint64_t settled_as, std::size_t k) {
    return (settled_as << 32) | static_cast<std::uint64_t>(k);
  };
  std::vector<DeferredEdge> deferred;
  std::vector<std::uint32_t> recosting;

  SearchOutcome outcome;
  std::vector<NodeId> heads(graph.max_out_degree());
  std::vector<EdgeTask> tasks;
  std::vector<EdgeCost> results;
  std::vector<std::int32_t> speculation_of(speculate ? n : 0, -1);
  std::vector<SpeculativeExpansion> speculations;
  std::vector<std::int32_t> free_slots;
  std::vector<std::int32_t> stale_slots;  // window mode: superseded while submitted, perhaps still being costed
  std::vector<QueueEntry> peeked;
  std::vector<std::pair<std::int32_t, std::size_t>> batch_slots;  // (slot, first task) of this batch

  const auto add_tasks = [&](NodeId u, SpeculativeExpansion* keep) {
    const std::size_t degree = graph.out_edges(u, heads);
    for (std::size_t k = 0; k < degree; ++k) {
      const NodeId v = heads[k];
      if (settled[v]) continue;
      tasks.push_back({u, v, arrival[u], task_cutoff(v)});
      if (keep) {
        keep->heads.push_back(v);
        keep->cutoffs.push_back(tasks.back().cutoff);
      }
    }
  };
  // `cutoff`: the one the cost was computed under.
  const auto relax = [&](NodeId u, NodeId v, const EdgeCost& c, double cutoff, std::uint64_t order) {
    if (c.profile >= 0) {
      // The filter matters only for costs evaluated under a larger cut-off
      // (speculative ones): a cost past today's cut-off is what the search
      // would have seen as infeasible.
      if (c.arrive <= cutoff_for(v) && (c.arrive < arrival[v] || (c.arrive == arrival[v] && order < order_of[v]))) {
        const bool earlier = c.arrive < arrival[v];
        arrival[v] = c.arrive;
        predecessor[v] = u;
        profile[v] = c.profile;
        order_of[v] = order;
        if (earlier) push({c.arrive + bound(v), v});
      }
    } else if (defer && cutoff < cutoff_for(v)) {
      // Past a provisional cut-off only: it may still matter.
      if (deferred.size() >= std::numeric_limits<std::uint32_t>::max() - 1) {
        throw Error(ErrorCode::internal, "search: more deferred edges than a queue entry can index");
      }
      deferred.push_back({u, v, cutoff, order});
      push({cutoff + bound(v), v, static_cast<std::uint32_t>(deferred.size())});
      ++outcome.stats.deferred_edges;
    }
  };
  // Deferred edges at the top of the queue, costed again in one batch (one
  // that has come up early is merely costed under a larger cut-off).
  const auto recost_deferred = [&](const QueueEntry& first) {
    tasks.clear();
    recosting.clear();
    // The search has reached the level: the guess was wrong, and from here
    // on every edge is costed under its true cut-off (so at most twice).
    guessing = false;
    level = infeasible_time;
    const auto take = [&](const QueueEntry& e) {
      const DeferredEdge& d = deferred[e.deferred - 1];
      // v settled with a key below this one arrived before d.cutoff; an edge
      // known past today's true cut-off cannot matter either.
      if (settled[d.to] || d.cutoff >= cutoff_for(d.to)) return;
      const double c = task_cutoff(d.to);
      tasks.push_back({d.from, d.to, arrival[d.from], c});
      recosting.push_back(e.deferred - 1);
    };
    take(first);
    while (!heap.empty() && heap.front().deferred != 0) take(pop());
    if (tasks.empty()) return;
    results.resize(tasks.size());
    costs.evaluate(tasks, std::span<EdgeCost>(results.data(), tasks.size()));
    ++outcome.stats.batches;
    outcome.stats.edges_evaluated += tasks.size();
    outcome.stats.recosted_edges += tasks.size();
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const DeferredEdge d = deferred[recosting[i]];
      relax(d.from, d.to, results[i], tasks[i].cutoff, d.order);
    }
  };
  const auto has_current_speculation = [&](NodeId w) {
    const std::int32_t slot = speculation_of[w];
    return slot >= 0 && speculations[static_cast<std::size_t>(slot)].depart == arrival[w];
  };
  const auto take_slot = [&] {
    // A superseded window batch may still be in flight: its slot is reused
    // only once the executor is done writing into it.
    for (std::size_t i = 0; i < stale_slots.size();) {
      const SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(stale_slots[i])];
      if (!spec.submitted || costs.ready(spec.ticket)) {
        free_slots.push_back(stale_slots[i]);
        stale_slots[i] = stale_slots.back();
        stale_slots.pop_back();
      } else {
        ++i;
      }
    }
    if (free_slots.empty()) {
      free_slots.push_back(static_cast<std::int32_t>(speculations.size()));
      speculations.emplace_back();
    }
    const std::int32_t slot = free_slots.back();
    free_slots.pop_back();
    return slot;
  };
  const auto release_slot = [&](NodeId w) {
    const std::int32_t slot = speculation_of[w];
    speculation_of[w] = -1;
    (speculations[static_cast<std::size_t>(slot)].submitted ? stale_slots : free_slots).push_back(slot);
  };
  // Window mode: w's expansion at its current arrival, one batch of its own.
  const auto submit_expansion = [&](NodeId w) {
    if (speculation_of[w] >= 0) release_slot(w);
    const std::int32_t slot = take_slot();
    SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(slot)];
    spec.depart = arrival[w];
    spec.heads.clear();
    spec.cutoffs.clear();
    tasks.clear();
    add_tasks(w, &spec);
    spec.costs.resize(tasks.size());
    spec.submitted = false;
    if (!tasks.empty()) {
      spec.ticket = costs.submit(tasks, spec.costs);
      spec.submitted = true;
      ++outcome.stats.batches;
      outcome.stats.edges_evaluated += tasks.size();
    }
    speculation_of[w] = slot;
  };
  // The next nodes the search will settle, as far as the queue knows now: up
  // to lookahead-1 valid entries (the goal excluded) that have no current
  // speculation, looking at no more than 4*lookahead valid entries.
  const auto for_next_in_queue = [&](auto&& speculate_on) {
    peeked.clear();
    std::size_t looked = 0;
    std::size_t taken = 0;
    while (taken + 1 < lookahead && looked < 4 * lookahead && !heap.empty()) {
      const QueueEntry e = pop();
      if (e.deferred != 0) {  // costed when it comes up; the nodes behind it are still the likely next
        peeked.push_back(e);
        ++looked;
        continue;
      }
      const NodeId w = e.node;
      if (settled[w] || e.key != arrival[w] + bound(w)) continue;  // would be skipped anyway
      peeked.push_back(e);
      ++looked;
      if (w == goal) continue;
      if (window ? has_current_speculation(w) : speculation_of[w] >= 0) {
        if (window) ++taken;  // the window counts nodes, not submissions
        continue;
      }
      speculate_on(w);
      ++taken;
    }
    for (const QueueEntry& e : peeked) push(e);
  };

  // Should the search itself fail with window batches in flight, they must
  // land before `speculations` goes (an executor that failed drops them).
  struct DrainOnUnwind {
    EdgeCostBatch& costs;
    std::vector<SpeculativeExpansion>& speculations;
    bool armed = true;
    void dismiss() { armed = false; }
    ~DrainOnUnwind() {
      if (!armed) return;
      for (const SpeculativeExpansion& spec : speculations) {
        try {
          if (spec.submitted) costs.wait(spec.ticket);
        } catch (...) {
          return;  // the executor failed: it writes nothing more
        }
      }
    }
  } drain{costs, speculations};

  arrival[start] = depart;
  push({depart + bound(start), start});
  while (!heap.empty()) {
    const QueueEntry top = pop();
    if (top.deferred != 0) {
      recost_deferred(top);
      continue;
    }
    const NodeId u = top.node;
    if (settled[u]) continue;
    settled[u] = 1;
    if (u == goal) break;
    const std::uint64_t seq = ++settle_count;
    if (guessing) {
      const double gained = h0 - bound(u);
      if (gained >= least_progress * h0) {
        estimate = std::min(estimate, depart + (arrival[u] - depart) * (h0 / gained) * (1.0 + provisional_margin));
      }
      // Never below the queue's key: the goal cannot come earlier than that.
      if (estimate < infeasible_time) level = std::max(estimate, top.key + provisional_margin * h0);
    }
    ++outcome.stats.nodes_expanded;
    if (progress && (outcome.stats.nodes_expanded & 63u) == 0) progress->on_progress(outcome.stats.nodes_expanded, n);

    if (window) {
      // u first, so that it is ahead of the work this settlement submits
      // (not of batches already in flight); then the window.
      if (has_current_speculation(u)) {
        ++outcome.stats.speculative_hits;
      } else {
        submit_expansion(u);
      }
      for_next_in_queue(submit_expansion);
      SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(speculation_of[u])];
      if (spec.submitted) costs.wait(spec.ticket);
      spec.submitted = false;
      for (std::size_t k = 0; k < spec.heads.size(); ++k) {
        if (!settled[spec.heads[k]]) relax(u, spec.heads[k], spec.costs[k], spec.cutoffs[k], order_at(seq, k));
      }
      release_slot(u);
      continue;
    }

    if (lookahead > 1 && speculation_of[u] >= 0) {
      const std::int32_t slot = speculation_of[u];
      release_slot(u);
      const SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(slot)];
      if (spec.depart == arrival[u]) {
        ++outcome.stats.speculative_hits;
        for (std::size_t k = 0; k < spec.heads.size(); ++k) {
          if (!settled[spec.heads[k]]) relax(u, spec.heads[k], spec.costs[k], spec.cutoffs[k], order_at(seq, k));
        }
        continue;
      }
    }

    tasks.clear();
    batch_slots.clear();
    add_tasks(u, nullptr);
    const std::size_t own = tasks.size();
    // Cost the expansions of the next nodes in the queue in the same batch.
    for_next_in_queue([&](NodeId w) {
      const std::int32_t slot = take_slot();
      SpeculativeExpansion& spec = speculations[static_cast<std::size_t>(slot)];
      spec.depart = arrival[w];
      spec.heads.clear();
      spec.cutoffs.clear();
      batch_slots.push_back({slot, tasks.size()});
      add_tasks(w, &spec);
      speculation_of[w] = slot;
    });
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
    for (std::size_t k = 0; k < own; ++k) relax(u, tasks[k].to, results[k], tasks[k].cutoff, order_at(seq, k));
  }
  // Window batches still in flight write into `speculations`: let them land.
  for (SpeculativeExpansion& spec : speculations) {
    if (spec.submitted) costs.wait(spec.ticket);
    spec.submitted = false;
  }
  drain.dismiss();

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

const char* to_string(LookaheadMode mode) noexcept { return mode == LookaheadMode::window ? "window" : "batch"; }

}  // namespace auvplan
