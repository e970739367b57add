// The Pareto label-setting search over scenarios (auvplan/scenarios.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/scenarios.hpp"

namespace auvplan {
namespace {

constexpr std::uint32_t no_label = std::numeric_limits<std::uint32_t>::max();

struct Label {
  NodeId node = no_node;
  std::uint32_t predecessor = no_label;
  int profile = -1;
  double key = 0.0;
  bool dead = false;      // superseded by a label that dominates it, or discarded by the cap
  bool expanded = false;
};

struct QueueEntry {
  double key;
  NodeId node;
  std::uint32_t label;
  // A total order: ties on the key go to the lower node, then the older label.
  friend bool operator>(const QueueEntry& a, const QueueEntry& b) noexcept {
    if (a.key != b.key) return a.key > b.key;
    if (a.node != b.node) return a.node > b.node;
    return a.label > b.label;
  }
};

// a <= b in every component.
bool no_later(const double* a, const double* b, std::size_t k) noexcept {
  for (std::size_t i = 0; i < k; ++i) {
    if (a[i] > b[i]) return false;
  }
  return true;
}

}  // namespace

double objective_value(ScenarioObjective objective, std::span<const double> weights,
                       std::span<const double> arrivals) noexcept {
  double value = objective == ScenarioObjective::worst ? -infeasible_time : 0.0;
  for (std::size_t k = 0; k < arrivals.size(); ++k) {
    if (objective == ScenarioObjective::worst) {
      value = std::max(value, arrivals[k]);
    } else {
      value += weights[k] * arrivals[k];
    }
  }
  return value;
}

const char* to_string(ScenarioObjective objective) noexcept {
  return objective == ScenarioObjective::worst ? "worst" : "expected";
}

RobustSearchOutcome robust_search(const SearchGraph& graph, NodeId start, NodeId goal, std::span<const double> depart,
                                  ScenarioCostBatch& costs, const RobustSearchOptions& options) {
  const std::size_t n = graph.node_count();
  const std::size_t K = depart.size();
  const std::size_t P = options.profiles;
  const bool worst = options.objective == ScenarioObjective::worst;
  if (start >= n || goal >= n) throw Error(ErrorCode::internal, "robust search: start or goal is not a node");
  if (K == 0 || P == 0) throw Error(ErrorCode::internal, "robust search: needs a scenario and a profile");
  if (!worst && options.weights.size() != K) throw Error(ErrorCode::internal, "robust search: one weight per scenario");
  if (!options.lower_bounds.empty() && options.lower_bounds.size() != n * K) {
    throw Error(ErrorCode::internal, "robust search: one lower bound per node and scenario is needed");
  }
  const std::vector<double>& w = options.weights;
  const auto h = [&](NodeId v, std::size_t k) {
    return options.lower_bounds.empty() ? 0.0 : options.lower_bounds[static_cast<std::size_t>(v) * K + k];
  };
  // Key of a label: the objective of its arrivals plus the bounds, a lower
  // bound on the objective of every route through it.
  const auto key_of = [&](const double* a, NodeId v) {
    double key = worst ? -infeasible_time : 0.0;
    for (std::size_t k = 0; k < K; ++k) {
      if (worst) {
        key = std::max(key, a[k] + h(v, k));
      } else {
        key += w[k] * (a[k] + h(v, k));
      }
    }
    return key;
  };
  // The latest arrival in scenario k at v that can still beat `best`, the
  // others taken as `a` where known (known[j]; null: all) and as `low`
  // otherwise. For one scenario it is best - h(v), the single-scenario
  // search's cut-off.
  const auto limit = [&](double best, const double* a, const char* known, const double* low, NodeId v, NodeId u,
                         std::size_t k) {
    if (worst) return best - h(v, k);
    double rest = 0.0;
    for (std::size_t j = 0; j < K; ++j) {
      if (j == k) continue;
      rest += known == nullptr || known[j] ? w[j] * (a[j] + h(v, j)) : w[j] * (low[j] + h(u, j));
    }
    return (best - rest) / w[k] - h(v, k);
  };

  std::vector<Label> labels;
  std::vector<double> arrivals;  // K per label
  std::vector<std::vector<std::uint32_t>> at_node(n);  // labels of each node not superseded (expanded or not)
  std::vector<char> labelled(n, 0);
  std::vector<QueueEntry> heap;
  RobustSearchOutcome outcome;
  RobustSearchStats& stats = outcome.stats;
  // The best objective reached at the goal so far, or the incumbent: a little
  // slack keeps a route exactly as good as the incumbent (it may be the incumbent).
  double best = options.incumbent < infeasible_time ? options.incumbent * (1.0 + 1e-12) + 1e-12 : infeasible_time;

  double discarded_key = infeasible_time;  // least key of a label the cap discarded
  const std::size_t cap = options.max_labels_per_node;
  const auto add_label = [&](NodeId v, std::uint32_t pred, int profile, const double* a) {
    const double key = key_of(a, v);
    std::vector<std::uint32_t>& mine = at_node[v];
    if (cap > 0 && v != goal && mine.size() >= cap) {
      // Full: the new label or the unexpanded one of largest key goes.
      std::size_t worst_at = mine.size();
      double worst_key = key;
      for (std::size_t i = 0; i < mine.size(); ++i) {
        const Label& l = labels[mine[i]];
        if (!l.expanded && l.key > worst_key) {
          worst_key = l.key;
          worst_at = i;
        }
      }
      ++stats.labels_discarded;
      discarded_key = std::min(discarded_key, worst_key);
      if (worst_at == mine.size()) return;
      labels[mine[worst_at]].dead = true;
      mine.erase(mine.begin() + static_cast<std::ptrdiff_t>(worst_at));
    }
    const auto id = static_cast<std::uint32_t>(labels.size());
    labels.push_back({v, pred, profile, key, false, false});
    arrivals.insert(arrivals.end(), a, a + K);
    if (!labelled[v]) ++stats.nodes_labelled;
    labelled[v] = 1;
    mine.push_back(id);
    stats.max_labels_per_node = std::max<std::uint64_t>(stats.max_labels_per_node, mine.size());
    ++stats.labels_created;
    heap.push_back({key, v, id});
    std::push_heap(heap.begin(), heap.end(), std::greater<>{});
    if (v == goal) best = std::min(best, key);
  };

  add_label(start, no_label, -1, depart.data());

  std::vector<NodeId> heads(graph.max_out_degree());
  std::vector<double> cand;      // candidate arrivals: [(head index * P + p) * K + k]
  std::vector<char> alive;       // per candidate
  std::vector<ScenarioEdgeTask> tasks;
  std::vector<std::uint32_t> task_candidate;
  std::vector<double> results;
  std::vector<double> own;       // the expanded label's arrivals (labels may reallocate)
  std::vector<double> earliest;  // [head index * K + k]: lower bound on the arrival there
  std::vector<double> head_cutoff;  // per head: round 0's cut-off from the labels there
  std::vector<std::size_t> order(K);  // the scenarios in the order they are flown
  std::vector<char> flown(K);         // per scenario: flown in an earlier round
  std::uint32_t found = no_label;

  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
    const QueueEntry top = heap.back();
    heap.pop_back();
    if (labels[top.label].dead) continue;
    if (top.node == goal) {
      found = top.label;
      break;
    }
    if (top.key > best) continue;  // cannot beat a route already found
    const NodeId u = top.node;
    labels[top.label].expanded = true;
    ++stats.labels_expanded;
    if (options.progress && (stats.labels_expanded & 63u) == 0) {
      options.progress->on_progress(stats.labels_expanded, graph.node_count());
    }
    own.assign(arrivals.begin() + static_cast<std::ptrdiff_t>(top.label * K),
               arrivals.begin() + static_cast<std::ptrdiff_t>((top.label + 1) * K));
    const std::size_t degree = graph.out_edges(u, heads);
    const std::size_t count = degree * P;
    cand.assign(count * K, infeasible_time);
    alive.assign(count, 1);
    // A lower bound on the arrival at each head in each scenario: no earlier
    // than the departure plus the drop of the consistent bound (less a
    // rounding margin, so that it never exceeds the true arrival).
    earliest.resize(degree * K);
    head_cutoff.resize(degree);
    for (std::size_t i = 0; i < degree; ++i) {
      for (std::size_t k = 0; k < K; ++k) {
        const double drop = h(u, k) - h(heads[i], k);
        earliest[i * K + k] = std::max(own[k], own[k] + drop - 1e-9 * (1.0 + std::abs(own[k]) + std::abs(drop)));
      }
      // A head that no pair can serve is not flown at all: the earliest
      // arrivals already cannot beat the best route, or a label there is no
      // later than them in every scenario (so it dominates every pair).
      const double* e = &earliest[i * K];
      bool hopeless = key_of(e, heads[i]) > best;
      for (std::size_t j = 0; j < at_node[heads[i]].size() && !hopeless; ++j) {
        hopeless = no_later(&arrivals[static_cast<std::size_t>(at_node[heads[i]][j]) * K], e, K);
      }
      if (hopeless) std::fill(alive.begin() + static_cast<std::ptrdiff_t>(i * P),
                              alive.begin() + static_cast<std::ptrdiff_t>((i + 1) * P), 0);
    }
    // Scenario by scenario: a pair that fails in one is not flown in the
    // next. For the worst case, the scenario whose bound on the objective is
    // largest at u goes first (ties: the lower index): it is the one most
    // likely to end a pair's hopes. Which pairs survive does not depend on
    // the order (every cut-off only drops what the final tests would), so
    // the order changes the work, never the labels.
    for (std::size_t k = 0; k < K; ++k) order[k] = k;
    if (worst) {
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t x, std::size_t y) { return own[x] + h(u, x) > own[y] + h(u, y); });
    }
    std::fill(flown.begin(), flown.end(), 0);
    for (std::size_t round = 0; round < K; ++round) {
      const std::size_t k = order[round];
      tasks.clear();
      task_candidate.clear();
      for (std::size_t c = 0; c < count; ++c) {
        if (!alive[c]) continue;
        const NodeId v = heads[c / P];
        double cutoff = limit(best, &cand[c * K], flown.data(), own.data(), v, u, k);
        // A label of v no later in every other scenario than this pair (known
        // arrivals for the scenarios flown, lower bounds for the rest)
        // dominates it if it arrives later than that label in this one.
        // Round 0 does not depend on the profile: once per head.
        const std::size_t head = c / P;
        if (round > 0 || c % P == 0) {
          double by_labels = infeasible_time;
          for (const std::uint32_t l : at_node[v]) {
            const double* b = &arrivals[static_cast<std::size_t>(l) * K];
            bool below = true;
            for (std::size_t j = 0; j < K && below; ++j) {
              if (j != k) below = b[j] <= (flown[j] ? cand[c * K + j] : earliest[head * K + j]);
            }
            if (below) by_labels = std::min(by_labels, b[k]);
          }
          if (round == 0) head_cutoff[head] = by_labels;
          cutoff = std::min(cutoff, by_labels);
        } else {
          cutoff = std::min(cutoff, head_cutoff[head]);
        }
        tasks.push_back({u, v, static_cast<std::uint32_t>(c % P), own[k], cutoff});
        task_candidate.push_back(static_cast<std::uint32_t>(c));
      }
      if (tasks.empty()) break;
      results.resize(tasks.size());
      costs.evaluate(k, tasks, results);
      ++stats.batches;
      stats.evaluations += tasks.size();
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        const std::uint32_t c = task_candidate[i];
        if (results[i] < infeasible_time && results[i] <= tasks[i].cutoff) {
          cand[c * K + k] = results[i];
        } else {
          alive[c] = 0;
        }
      }
      flown[k] = 1;
    }
    for (std::size_t c = 0; c < count; ++c) {
      if (!alive[c]) continue;
      ++stats.candidates;
      const NodeId v = heads[c / P];
      const double* a = &cand[c * K];
      // The bound test in the cut-offs' own form, so that a candidate kept by
      // a cut-off is not pruned here and one scenario behaves as the plain search.
      bool pruned = false;
      for (std::size_t k = 0; k < (worst ? K : 1) && !pruned; ++k) pruned = a[k] > limit(best, a, nullptr, a, v, u, k);
      if (pruned) {
        ++stats.pruned_by_bound;
        continue;
      }
      std::vector<std::uint32_t>& mine = at_node[v];
      bool dominated = false;
      for (const std::uint32_t l : mine) {
        if (no_later(&arrivals[static_cast<std::size_t>(l) * K], a, K)) {
          dominated = true;
          break;
        }
      }
      if (dominated) {
        ++stats.dominated;
        continue;
      }
      // Labels this one dominates go; their queue entries are skipped.
      std::erase_if(mine, [&](std::uint32_t l) {
        if (!no_later(a, &arrivals[static_cast<std::size_t>(l) * K], K)) return false;
        labels[l].dead = true;
        ++stats.labels_superseded;
        return true;
      });
      add_label(v, top.label, static_cast<int>(c % P), a);
    }
  }

  outcome.lower_bound = discarded_key;
  if (found == no_label) return outcome;
  outcome.status = SearchStatus::ok;
  outcome.objective = objective_value(options.objective, w, {&arrivals[static_cast<std::size_t>(found) * K], K});
  outcome.lower_bound = std::min(outcome.objective, discarded_key);
  std::vector<std::uint32_t> chain;
  for (std::uint32_t l = found; l != no_label; l = labels[l].predecessor) chain.push_back(l);
  std::reverse(chain.begin(), chain.end());
  for (const std::uint32_t l : chain) {
    outcome.nodes.push_back(labels[l].node);
    outcome.profiles.push_back(labels[l].profile);
    const double* a = &arrivals[static_cast<std::size_t>(l) * K];
    outcome.times.insert(outcome.times.end(), a, a + K);
  }
  return outcome;
}

}  // namespace auvplan
