// The Pareto label-setting search over scenarios (auvplan/scenarios.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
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

// What the flights of one (edge, profile, scenario) proved: departing at t0,
// an arrival no earlier than b (the arrival itself, or the bound of a flight
// cut off). Kept as a staircase, t0 and b both increasing: by FIFO, a
// departure at t or later arrives no earlier than the b of the last t0 <= t.
class FlightMemory {
 public:
  void add(double t0, double b) {
    auto at = std::upper_bound(steps_.begin(), steps_.end(), t0, [](double t, const Step& s) { return t < s.t0; });
    if (at != steps_.begin() && std::prev(at)->b >= b) return;  // an earlier departure proved as much
    if (at != steps_.begin() && std::prev(at)->t0 == t0) at = steps_.erase(std::prev(at));
    at = steps_.insert(at, {t0, b});
    auto end = std::next(at);
    while (end != steps_.end() && end->b <= b) ++end;  // later departures that prove no more
    steps_.erase(std::next(at), end);
  }
  // The earliest arrival a departure at t can have, less `margin` of the
  // travel time for the integrations' own departures from FIFO; -infinity:
  // unknown.
  [[nodiscard]] double earliest(double t, double margin) const {
    auto at = std::upper_bound(steps_.begin(), steps_.end(), t, [](double x, const Step& s) { return x < s.t0; });
    if (at == steps_.begin()) return -std::numeric_limits<double>::infinity();
    const Step& s = *std::prev(at);
    return s.b - margin * (s.b - s.t0);
  }

 private:
  struct Step {
    double t0;
    double b;
  };
  std::vector<Step> steps_;
};

// a <= b in every component.
bool no_later(const double* a, const double* b, std::size_t k) noexcept {
  for (std::size_t i = 0; i < k; ++i) {
    if (a[i] > b[i]) return false;
  }
  return true;
}

}  // namespace

void ScenarioCostBatch::for_each(std::size_t count, const std::function<void(std::size_t)>& job) {
  for (std::size_t i = 0; i < count; ++i) job(i);
}

void ScenarioCostBatch::evaluate_mixed(std::span<const std::uint32_t> scenarios,
                                       std::span<const ScenarioEdgeTask> tasks, std::span<double> arrivals) {
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i + 1;
    while (j < tasks.size() && scenarios[j] == scenarios[i]) ++j;
    evaluate(scenarios[i], tasks.subspan(i, j - i), arrivals.subspan(i, j - i));
    i = j;
  }
}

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
  const std::size_t degree_max = graph.max_out_degree();
  if (!options.edge_lower_bounds.empty() && options.edge_lower_bounds.size() != n * degree_max * K) {
    throw Error(ErrorCode::internal, "robust search: one edge lower bound per out-edge slot and scenario is needed");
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
  std::vector<std::uint32_t> version(n, 0);  // bumped whenever at_node[v] changes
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
      ++version[v];
    }
    const auto id = static_cast<std::uint32_t>(labels.size());
    labels.push_back({v, pred, profile, key, false, false});
    arrivals.insert(arrivals.end(), a, a + K);
    if (!labelled[v]) ++stats.nodes_labelled;
    labelled[v] = 1;
    mine.push_back(id);
    ++version[v];
    stats.max_labels_per_node = std::max<std::uint64_t>(stats.max_labels_per_node, mine.size());
    ++stats.labels_created;
    heap.push_back({key, v, id});
    std::push_heap(heap.begin(), heap.end(), std::greater<>{});
    if (v == goal) best = std::min(best, key);
  };

  add_label(start, no_label, -1, depart.data());

  // One expansion of a label: the pairs (head, profile) of its node, flown
  // scenario by scenario ("rounds"); a pair that fails in one round is not
  // flown in the next.
  struct Expansion {
    std::uint32_t label = no_label;
    NodeId u = no_node;
    std::vector<NodeId> heads;
    std::size_t degree = 0;
    std::size_t count = 0;
    std::vector<double> own;          // the label's arrivals (labels may reallocate)
    std::vector<double> cand;         // candidate arrivals: [(head index * P + p) * K + k]
    std::vector<char> alive;          // per candidate
    std::vector<double> earliest;     // [head index * K + k]: lower bound on the arrival there
    std::vector<double> head_cutoff;  // per head: round 0's cut-off from the labels there
    std::vector<std::size_t> order;   // the scenarios in the order they are flown
    std::vector<char> flown;          // per scenario: flown in an earlier round
    std::size_t round = 0;
    std::vector<ScenarioEdgeTask> tasks;         // this round's
    std::vector<std::uint32_t> task_candidate;   // per task
    std::vector<double> results;                 // per task, when flown alone
    std::vector<std::uint32_t> rivals;           // labels at a head that may dominate its pairs
    std::vector<std::size_t> known, open;        // the other scenarios, flown and not yet
    std::uint64_t batches = 0, evaluations = 0;  // flown alone
    std::uint64_t remembered = 0;                // pairs the flight memory dropped
    std::vector<std::uint32_t> flown_at;         // [c * K + k] of the pairs flown in a speculation
  };

  // The flight memory of u's out-edges: [(head index * P + p) * K + k];
  // read by the expansions (also when several run at once) and written only
  // on the search's thread: after a whole speculation, and by an expansion
  // between its rounds (each round reads another scenario's entries). It pays where a node is expanded many times (hundreds of
  // labels per node in the exact search); with a few its bookkeeping costs
  // more than the flights it saves (options.memory_after).
  std::vector<std::vector<FlightMemory>> memory(options.memory_after > 0 ? n : 0);
  std::vector<std::uint32_t> expansions(memory.empty() ? 0 : n, 0);
  // At most 16 Mi staircases in all (384 MiB empty; 5,000 nodes at degree
  // 16, 20 profiles, K = 10): nodes past that go without, as the edge-bound
  // table does past its budget (what is remembered only saves flights).
  constexpr std::size_t memory_budget = std::size_t{16} << 20;
  std::size_t memory_used = 0;
  const auto remember = [&](NodeId u, std::size_t c, std::size_t k, double depart_k, double arrival) {
    if (memory.empty() || !(arrival < infeasible_time)) return;
    std::vector<FlightMemory>& mine = memory[u];
    if (mine.empty()) {
      if (expansions[u] < options.memory_after || memory_used + degree_max * P * K > memory_budget) return;
      mine.resize(degree_max * P * K);
      memory_used += mine.size();
    }
    mine[c * K + k].add(depart_k, arrival);
  };

  // A head that no pair can serve is not flown at all: the earliest
  // arrivals already cannot beat the best route, or a label there is no
  // later than them in every scenario (so it dominates every pair).
  const auto hopeless_head = [&](const Expansion& e, std::size_t i) {
    const double* ea = &e.earliest[i * K];
    // (An infinite earliest arrival: an edge that no profile can fly.)
    const double head_key = key_of(ea, e.heads[i]);
    bool hopeless = head_key > best || !(head_key < infeasible_time);
    for (std::size_t j = 0; j < at_node[e.heads[i]].size() && !hopeless; ++j) {
      hopeless = no_later(&arrivals[static_cast<std::size_t>(at_node[e.heads[i]][j]) * K], ea, K);
    }
    return hopeless;
  };

  // Sets up the expansion of `label` against the search's current state.
  const auto begin_expansion = [&](Expansion& e, std::uint32_t label) {
    e.label = label;
    e.u = labels[label].node;
    const NodeId u = e.u;
    e.heads.resize(graph.max_out_degree());
    e.own.assign(arrivals.begin() + static_cast<std::ptrdiff_t>(label * K),
                 arrivals.begin() + static_cast<std::ptrdiff_t>((label + 1) * K));
    const std::vector<double>& own = e.own;
    e.degree = graph.out_edges(u, e.heads);
    e.count = e.degree * P;
    e.cand.assign(e.count * K, infeasible_time);
    e.alive.assign(e.count, 1);
    e.round = 0;
    e.remembered = 0;
    e.flown_at.clear();
    // A lower bound on the arrival at each head in each scenario: no earlier
    // than the departure plus the drop of the consistent bound (less a
    // rounding margin, so that it never exceeds the true arrival).
    e.earliest.resize(e.degree * K);
    e.head_cutoff.resize(e.degree);
    for (std::size_t i = 0; i < e.degree; ++i) {
      for (std::size_t k = 0; k < K; ++k) {
        const double drop = h(u, k) - h(e.heads[i], k);
        double least = std::max(own[k], own[k] + drop - 1e-9 * (1.0 + std::abs(own[k]) + std::abs(drop)));
        // The edge's own bound, never below the drop of a consistent bound,
        // and well above it on edges that lead away from the goal.
        if (!options.edge_lower_bounds.empty()) {
          const double edge = options.edge_lower_bounds[(static_cast<std::size_t>(u) * degree_max + i) * K + k];
          least = !(edge < infeasible_time)
                      ? infeasible_time
                      : std::max(least, own[k] + edge - 1e-9 * (1.0 + std::abs(own[k]) + std::abs(edge)));
        }
        e.earliest[i * K + k] = least;
      }
      if (hopeless_head(e, i)) std::fill(e.alive.begin() + static_cast<std::ptrdiff_t>(i * P),
                                         e.alive.begin() + static_cast<std::ptrdiff_t>((i + 1) * P), 0);
    }
    // For the worst case, the scenario whose bound on the objective is
    // largest at u goes first (ties: the lower index): it is the one most
    // likely to end a pair's hopes. Which pairs survive does not depend on
    // the order (every cut-off only drops what the final tests would), so
    // the order changes the work, never the labels.
    e.order.resize(K);
    for (std::size_t k = 0; k < K; ++k) e.order[k] = k;
    if (worst) {
      std::stable_sort(e.order.begin(), e.order.end(),
                       [&](std::size_t x, std::size_t y) { return own[x] + h(u, x) > own[y] + h(u, y); });
    }
    e.flown.assign(K, 0);
  };

  // This round's tasks, with cut-offs from the search's current state; none
  // when the rounds are over or no pair is left.
  const auto round_tasks = [&](Expansion& e) {
    e.tasks.clear();
    e.task_candidate.clear();
    if (e.round >= K) return;
    const std::size_t k = e.order[e.round];
    std::size_t filtered_head = e.degree;  // the head whose labels are in `rivals`
    std::vector<std::uint32_t>& rivals = e.rivals;
    std::vector<std::size_t>& known = e.known;
    std::vector<std::size_t>& open = e.open;
    known.clear();
    open.clear();
    for (std::size_t j = 0; j < K; ++j) {
      if (j != k) (e.flown[j] ? known : open).push_back(j);
    }
    for (std::size_t c = 0; c < e.count; ++c) {
      if (!e.alive[c]) continue;
      const std::size_t head = c / P;
      const NodeId v = e.heads[head];
      double cutoff = limit(best, &e.cand[c * K], e.flown.data(), e.own.data(), v, e.u, k);
      // A label of v no later in every other scenario than this pair (known
      // arrivals for the scenarios flown, lower bounds for the rest)
      // dominates it if it arrives later than that label in this one.
      // Round 0 does not depend on the profile: once per head.
      if (e.round > 0 || c % P == 0) {
        // The test against the lower bounds does not depend on the pair:
        // once per head, it leaves the labels to test against each pair.
        if (head != filtered_head) {
          filtered_head = head;
          rivals.clear();
          for (const std::uint32_t l : at_node[v]) {
            const double* b = &arrivals[static_cast<std::size_t>(l) * K];
            const double* ea = &e.earliest[head * K];
            bool below = true;
            for (std::size_t i = 0; i < open.size() && below; ++i) below = b[open[i]] <= ea[open[i]];
            if (below) rivals.push_back(l);
          }
        }
        double by_labels = infeasible_time;
        for (const std::uint32_t l : rivals) {
          const double* b = &arrivals[static_cast<std::size_t>(l) * K];
          const double* a = &e.cand[c * K];
          bool below = true;
          for (std::size_t i = 0; i < known.size() && below; ++i) below = b[known[i]] <= a[known[i]];
          if (below) by_labels = std::min(by_labels, b[k]);
        }
        if (e.round == 0) e.head_cutoff[head] = by_labels;
        cutoff = std::min(cutoff, by_labels);
      } else {
        cutoff = std::min(cutoff, e.head_cutoff[head]);
      }
      if (!memory.empty() && !memory[e.u].empty() && memory[e.u][c * K + k].earliest(e.own[k], options.memory_margin) > cutoff) {
        e.alive[c] = 0;  // as its flight would end: past the cut-off
        ++e.remembered;
        continue;
      }
      e.tasks.push_back({e.u, v, static_cast<std::uint32_t>(c % P), e.own[k], cutoff});
      e.task_candidate.push_back(static_cast<std::uint32_t>(c));
    }
  };

  // This round's arrivals (results[i] for tasks[i]) taken in.
  const auto apply_round = [&](Expansion& e, const double* results) {
    const std::size_t k = e.order[e.round];
    for (std::size_t i = 0; i < e.tasks.size(); ++i) {
      const std::uint32_t c = e.task_candidate[i];
      if (results[i] < infeasible_time && results[i] <= e.tasks[i].cutoff) {
        e.cand[c * K + k] = results[i];
      } else {
        e.alive[c] = 0;
      }
    }
    e.flown[k] = 1;
    ++e.round;
  };

  // Speculation (lookahead > 1): the next labels in the queue are flown
  // together with the one expanded, against the state of now. Labels are
  // only ever superseded by ones that dominate them and `best` only falls,
  // so their cut-offs then are no tighter than when they are expanded: an
  // arrival kept then was flown now, and exactly (a traverser's returned
  // times do not depend on the cut-off). What a later label cap changed is
  // flown again: a result is used only if it is an arrival (finite and by
  // its cut-off) or was cut off at no less than the cut-off asked for now.
  // (A flight cut off may report a finite bound past its cut-off.)
  struct Speculated {
    std::vector<double> value;   // [c * K + k]
    std::vector<double> cutoff;  // the cut-off it was flown under; -infinity: not flown
    // The expansion as speculated, and what it depended on: where neither
    // `best` nor a head's labels changed since, expanding it would repeat it
    // exactly (the same tasks, cut-offs and arrivals), so it is taken as is.
    Expansion state;
    double best_then = 0.0;
    std::vector<std::uint32_t> head_versions;
  };
  const std::size_t lookahead = std::max<std::size_t>(1, options.lookahead);
  std::vector<Speculated> slots;
  std::vector<std::uint32_t> free_slots;
  std::vector<std::int32_t> slot_of;  // per label; -1: none
  const auto slot_index = [&](std::uint32_t label) -> std::int32_t {
    return label < slot_of.size() ? slot_of[label] : -1;
  };
  const auto release = [&](std::uint32_t label) {
    const std::int32_t s = slot_index(label);
    if (s < 0) return;
    free_slots.push_back(static_cast<std::uint32_t>(s));
    slot_of[label] = -1;
  };
  std::vector<Expansion> group(lookahead);
  std::vector<ScenarioEdgeTask> batch;
  std::vector<std::uint32_t> batch_scenario;
  std::vector<double> batch_results;
  std::vector<std::size_t> peek;  // heap positions, a min-heap on the entries
  const auto peek_greater = [&](std::size_t a, std::size_t b) { return heap[a] > heap[b]; };
  const auto speculate = [&](std::uint32_t first) {
    // The labels next in the queue: the popped one and up to lookahead - 1
    // more that would be expanded (looking at no more than 4 * lookahead).
    std::size_t members = 0;
    group[members++].label = first;
    peek.clear();
    if (!heap.empty()) peek.push_back(0);
    for (std::size_t looked = 0; !peek.empty() && members < lookahead && looked < 4 * lookahead; ++looked) {
      std::pop_heap(peek.begin(), peek.end(), peek_greater);
      const std::size_t at = peek.back();
      peek.pop_back();
      for (const std::size_t child : {2 * at + 1, 2 * at + 2}) {
        if (child < heap.size()) {
          peek.push_back(child);
          std::push_heap(peek.begin(), peek.end(), peek_greater);
        }
      }
      const QueueEntry& q = heap[at];
      if (q.node == goal || q.key > best || labels[q.label].dead || slot_index(q.label) >= 0) continue;
      group[members++].label = q.label;
    }
    for (std::size_t i = 0; i < members; ++i) {
      const std::uint32_t label = group[i].label;
      if (slot_of.size() <= label) slot_of.resize(labels.size(), -1);
      std::uint32_t s;
      if (free_slots.empty()) {
        s = static_cast<std::uint32_t>(slots.size());
        slots.emplace_back();
      } else {
        s = free_slots.back();
        free_slots.pop_back();
      }
      slot_of[label] = static_cast<std::int32_t>(s);
    }
    const auto prepare = [&](std::size_t i) {
      Expansion& e = group[i];
      begin_expansion(e, e.label);
      Speculated& s = slots[static_cast<std::size_t>(slot_of[e.label])];
      s.value.assign(e.count * K, infeasible_time);
      s.cutoff.assign(e.count * K, -infeasible_time);
    };
    // A member's round flown: its arrivals kept in its slot, then taken in.
    const auto keep_round = [&](Expansion& e, const double* results) {
      Speculated& s = slots[static_cast<std::size_t>(slot_of[e.label])];
      const std::size_t k = e.order[e.round];
      for (std::size_t t = 0; t < e.tasks.size(); ++t) {
        const std::size_t at = static_cast<std::size_t>(e.task_candidate[t]) * K + k;
        s.value[at] = results[t];
        s.cutoff[at] = e.tasks[t].cutoff;
        e.flown_at.push_back(static_cast<std::uint32_t>(at));
      }
      apply_round(e, results);
    };
    const bool at_once = costs.concurrent() && members > 1;
    if (at_once) {
      // Each member on its own, all at once: a member reads the search's
      // state (unchanged until the expansions) and writes only itself and
      // its slot, so this is the round-by-round loop below, member by member.
      costs.for_each(members, [&](std::size_t i) {
        prepare(i);
        Expansion& e = group[i];
        e.batches = e.evaluations = 0;
        for (std::size_t round = 0; round < K; ++round) {
          round_tasks(e);
          if (e.tasks.empty()) break;
          e.results.resize(e.tasks.size());
          costs.evaluate(e.order[round], e.tasks, e.results);
          ++e.batches;
          e.evaluations += e.tasks.size();
          keep_round(e, e.results.data());
        }
      });
      // As counted round by round: a round's batch holds every member still flying.
      std::uint64_t rounds = 0;
      for (std::size_t i = 0; i < members; ++i) {
        rounds = std::max(rounds, group[i].batches);
        stats.evaluations += group[i].evaluations;
      }
      stats.batches += rounds;
    } else {
      for (std::size_t i = 0; i < members; ++i) prepare(i);
    }
    // Round by round, every member's tasks in one batch.
    for (std::size_t round = 0; round < K && !at_once; ++round) {
      batch.clear();
      batch_scenario.clear();
      for (std::size_t i = 0; i < members; ++i) {
        Expansion& e = group[i];
        round_tasks(e);
        batch.insert(batch.end(), e.tasks.begin(), e.tasks.end());
        batch_scenario.insert(batch_scenario.end(), e.tasks.size(), static_cast<std::uint32_t>(e.order[round]));
      }
      if (batch.empty()) break;
      batch_results.resize(batch.size());
      costs.evaluate_mixed(batch_scenario, batch, batch_results);
      ++stats.batches;
      stats.evaluations += batch.size();
      std::size_t at = 0;
      for (std::size_t i = 0; i < members; ++i) {
        const std::size_t flown = group[i].tasks.size();
        keep_round(group[i], batch_results.data() + at);
        at += flown;
      }
    }
    // What the members flew is remembered once all have flown (so that every
    // member, at once or round by round, saw the same memory); each is kept.
    for (std::size_t i = 0; i < members; ++i) {
      const Expansion& e = group[i];
      Speculated& s = slots[static_cast<std::size_t>(slot_of[e.label])];
      stats.remembered += e.remembered;
      for (const std::uint32_t at : e.flown_at) remember(e.u, at / K, at % K, e.own[at % K], s.value[at]);
      std::swap(s.state, group[i]);
      s.best_then = best;
      s.head_versions.clear();
      for (std::size_t h_at = 0; h_at < s.state.degree; ++h_at) s.head_versions.push_back(version[s.state.heads[h_at]]);
    }
  };
  // A label's speculated expansion, where `best` has not changed since: the
  // pairs of each head depend only on it and on that head's labels, so the
  // heads whose labels did not change keep their pairs as speculated, and
  // the others' start over (returns whether any does; `kept` holds the
  // former's pairs, out of the rounds until restore_kept).
  std::vector<char> kept;
  const auto take_speculated = [&](Expansion& e, Speculated& s) {
    std::swap(e, s.state);
    e.remembered = 0;
    kept.assign(e.count, 0);
    bool again = false;
    for (std::size_t i = 0; i < e.degree; ++i) {
      const bool changed = version[e.heads[i]] != s.head_versions[i];
      for (std::size_t c = i * P; c < (i + 1) * P; ++c) {
        if (changed) {
          e.alive[c] = 1;
          std::fill_n(&e.cand[c * K], K, infeasible_time);
        } else {
          kept[c] = e.alive[c];
          e.alive[c] = 0;
        }
      }
      if (changed && hopeless_head(e, i)) std::fill_n(&e.alive[i * P], P, char{0});
      again = again || changed;
    }
    e.round = 0;
    e.flown.assign(K, 0);
    return again;
  };
  const auto restore_kept = [&](Expansion& e) {
    for (std::size_t c = 0; c < e.count; ++c) e.alive[c] = e.alive[c] || kept[c];
  };

  Expansion ex;
  std::vector<double> results;
  std::vector<ScenarioEdgeTask> missed;
  std::vector<std::size_t> missed_at;
  std::vector<double> missed_results;
  std::uint32_t found = no_label;

  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
    const QueueEntry top = heap.back();
    heap.pop_back();
    if (top.node == goal && !labels[top.label].dead) {
      found = top.label;
      break;
    }
    if (labels[top.label].dead || top.key > best) {  // superseded, or cannot beat a route already found
      release(top.label);
      continue;
    }
    labels[top.label].expanded = true;
    if (!expansions.empty()) ++expansions[top.node];
    ++stats.labels_expanded;
    if (options.progress && (stats.labels_expanded & 63u) == 0) {
      options.progress->on_progress(stats.labels_expanded, graph.node_count());
    }
    if (lookahead > 1 && slot_index(top.label) < 0) speculate(top.label);
    const std::int32_t slot = slot_index(top.label);
    const bool speculated = slot >= 0 && slots[static_cast<std::size_t>(slot)].best_then == best;
    bool fly = true;
    if (speculated) {
      fly = take_speculated(ex, slots[static_cast<std::size_t>(slot)]);
    } else {
      begin_expansion(ex, top.label);
    }
    for (std::size_t round = 0; round < K && fly; ++round) {
      round_tasks(ex);
      if (ex.tasks.empty()) break;
      const std::size_t k = ex.order[round];
      results.resize(ex.tasks.size());
      missed.clear();
      missed_at.clear();
      for (std::size_t i = 0; i < ex.tasks.size(); ++i) {
        if (slot >= 0) {
          const Speculated& s = slots[static_cast<std::size_t>(slot)];
          const std::size_t at = static_cast<std::size_t>(ex.task_candidate[i]) * K + k;
          // An arrival (finite, by its cut-off), or a cut-off no smaller than now.
          if ((s.value[at] < infeasible_time && s.value[at] <= s.cutoff[at]) || s.cutoff[at] >= ex.tasks[i].cutoff) {
            results[i] = s.value[at];
            continue;
          }
        }
        missed.push_back(ex.tasks[i]);
        missed_at.push_back(i);
      }
      if (!missed.empty()) {
        missed_results.resize(missed.size());
        costs.evaluate(k, missed, missed_results);
        ++stats.batches;
        stats.evaluations += missed.size();
        for (std::size_t i = 0; i < missed.size(); ++i) {
          results[missed_at[i]] = missed_results[i];
          remember(ex.u, ex.task_candidate[missed_at[i]], k, ex.own[k], missed_results[i]);
        }
      }
      apply_round(ex, results.data());
    }
    stats.remembered += ex.remembered;
    if (speculated) restore_kept(ex);
    release(top.label);
    const NodeId u = top.node;
    for (std::size_t c = 0; c < ex.count; ++c) {
      if (!ex.alive[c]) continue;
      ++stats.candidates;
      const NodeId v = ex.heads[c / P];
      const double* a = &ex.cand[c * K];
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
        ++version[v];  // (the new label may yet be discarded by the cap)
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
