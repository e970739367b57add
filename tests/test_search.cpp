// Tests of the TVE search (time_dependent_search) and of the planner around it:
// brute force on tiny graphs and tiny grids, A* against Dijkstra on random
// missions, route invariants, the no-route status, statistics and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/grid.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/search.hpp"
#include "auvplan/traverse.hpp"
#include "route_checks.hpp"
#include "random_missions.hpp"
#include "test_support.hpp"

namespace {

using auvplan::EdgeCost;
using auvplan::EdgeCostBatch;
using auvplan::EdgeTask;
using auvplan::Mission;
using auvplan::NodeId;
using auvplan::PlanResult;
using auvplan::Planner;
using auvplan::SearchAlgorithm;
using auvplan::SearchOutcome;
using auvplan::SearchStatus;
using auvplan::Vec2;
using auvplan::testing::check_route_invariants;
using auvplan::testing::test_seed;

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// A small explicit graph and FIFO time-dependent edge costs.
// ---------------------------------------------------------------------------

class TestGraph final : public auvplan::SearchGraph {
 public:
  explicit TestGraph(std::size_t n) : adjacency_(n) {}
  void add_edge(NodeId u, NodeId v) { adjacency_[u].push_back(v); }

  std::size_t node_count() const override { return adjacency_.size(); }
  std::size_t max_out_degree() const override {
    std::size_t d = 0;
    for (const auto& heads : adjacency_) d = std::max(d, heads.size());
    return d;
  }
  std::size_t out_edges(NodeId u, std::span<NodeId> heads) const override {
    const auto& list = adjacency_[u];
    std::copy(list.begin(), list.end(), heads.begin());
    return list.size();
  }
  [[nodiscard]] const std::vector<NodeId>& heads(NodeId u) const { return adjacency_[u]; }

 private:
  std::vector<std::vector<NodeId>> adjacency_;
};

// The arrival-time function of one edge. Every kind is FIFO (non-decreasing in t):
//  - wave:  arrive = t + a + b sin^2(w t), derivative 1 + b w sin(2 w t) >= 1 - |b w| > 0;
//  - ferry: departures every `period` time units (t rounded up to the next multiple of
//           the period), then a crossing of `a`: non-decreasing, flat between departures;
//  - infeasible: no profile works (profile -1).
struct EdgeFunction {
  enum class Kind { wave, ferry, infeasible } kind = Kind::wave;
  double a = 1.0;
  double b = 0.0;
  double w = 0.0;
  double period = 1.0;
  int profile = 0;
  // What an infeasible edge reports as its arrival. infeasible_time is the contract;
  // a finite, tempting value checks that the search goes by the profile alone.
  double infeasible_arrive = inf;

  [[nodiscard]] double arrive(double t) const {
    switch (kind) {
      case Kind::wave: {
        const double s = std::sin(w * t);
        return t + a + b * s * s;
      }
      case Kind::ferry:
        return std::ceil(t / period) * period + a;
      case Kind::infeasible:
        return infeasible_arrive;
    }
    return inf;
  }
  [[nodiscard]] bool feasible() const { return kind != Kind::infeasible; }
  /// A lower bound on arrive(t) - t for every t (for A* bounds).
  [[nodiscard]] double min_cost() const {
    switch (kind) {
      case Kind::wave:
        return a - std::abs(b);
      case Kind::ferry:
        return a;
      case Kind::infeasible:
        return inf;
    }
    return inf;
  }
};

class TestCosts final : public EdgeCostBatch {
 public:
  void set(NodeId u, NodeId v, const EdgeFunction& f) { functions_[{u, v}] = f; }
  [[nodiscard]] const EdgeFunction& at(NodeId u, NodeId v) const { return functions_.at({u, v}); }

  void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    EXPECT_EQ(tasks.size(), costs.size());
    ++batches;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const EdgeFunction& f = at(tasks[i].from, tasks[i].to);
      ++edges;
      costs[i] = f.feasible() ? EdgeCost{f.arrive(tasks[i].depart), f.profile}
                              : EdgeCost{f.infeasible_arrive, -1};
      // Like the traverser: past the cut-off an edge may be reported infeasible.
      if (honour_cutoff && costs[i].arrive > tasks[i].cutoff) costs[i] = EdgeCost{};
    }
  }

  std::uint64_t batches = 0;
  std::uint64_t edges = 0;
  bool honour_cutoff = false;

 private:
  std::map<std::pair<NodeId, NodeId>, EdgeFunction> functions_;
};

// The earliest arrival at `goal` over every simple path, by depth-first enumeration.
struct BruteForce {
  const TestGraph& graph;
  const TestCosts& costs;
  NodeId goal;
  std::vector<char> on_path;
  double best = inf;
  std::uint64_t paths = 0;

  void walk(NodeId u, double t) {
    if (u == goal) {
      ++paths;
      best = std::min(best, t);
      return;
    }
    on_path[u] = 1;
    for (NodeId v : graph.heads(u)) {
      if (on_path[v]) continue;
      const EdgeFunction& f = costs.at(u, v);
      if (!f.feasible()) continue;
      walk(v, f.arrive(t));
    }
    on_path[u] = 0;
  }
};

double brute_force_arrival(const TestGraph& graph, const TestCosts& costs, NodeId start, NodeId goal, double depart,
                           std::uint64_t* paths = nullptr) {
  BruteForce b{graph, costs, goal, std::vector<char>(graph.node_count(), 0)};
  b.walk(start, depart);
  if (paths) *paths = b.paths;
  return b.best;
}

// Static lower bounds to the goal: shortest paths with each edge's least cost
// (Bellman-Ford on the reversed graph). Consistent by construction.
std::vector<double> static_lower_bounds(const TestGraph& graph, const TestCosts& costs, NodeId goal) {
  const std::size_t n = graph.node_count();
  std::vector<double> d(n, inf);
  d[goal] = 0.0;
  for (std::size_t round = 0; round < n; ++round) {
    for (NodeId u = 0; u < n; ++u) {
      for (NodeId v : graph.heads(u)) {
        const EdgeFunction& f = costs.at(u, v);
        if (f.feasible() && d[v] + f.min_cost() < d[u]) d[u] = d[v] + f.min_cost();
      }
    }
  }
  // Nodes that cannot reach the goal get a large finite bound. That keeps the
  // bounds consistent: such a node's edges lead only to other such nodes, and an
  // edge into one from a node that can reach the goal satisfies h(u) <= c + 1e6.
  for (double& x : d) {
    if (!std::isfinite(x)) x = 1e6;
  }
  return d;
}

// A random graph on n nodes; every ordered pair is an edge with probability p.
struct RandomInstance {
  TestGraph graph;
  TestCosts costs;
  NodeId start = 0;
  NodeId goal = 1;
  double depart = 0.0;
};

RandomInstance random_instance(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> node_count(2, 8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto n = static_cast<std::size_t>(node_count(rng));
  const double p = 0.25 + 0.6 * unit(rng);
  RandomInstance inst{TestGraph(n), TestCosts{}};
  for (NodeId u = 0; u < n; ++u) {
    for (NodeId v = 0; v < n; ++v) {
      if (u == v || unit(rng) > p) continue;
      inst.graph.add_edge(u, v);
      EdgeFunction f;
      const double kind = unit(rng);
      f.profile = static_cast<int>(rng() % 7);
      if (kind < 0.12) {
        f.kind = EdgeFunction::Kind::infeasible;
        // Half of them report a tempting finite arrival (still profile -1).
        if (unit(rng) < 0.5) f.infeasible_arrive = 1e-3;
      } else if (kind < 0.35) {
        f.kind = EdgeFunction::Kind::ferry;
        f.a = 0.1 + 2.0 * unit(rng);
        f.period = 0.25 + 2.0 * unit(rng);
      } else {
        f.kind = EdgeFunction::Kind::wave;
        f.a = 0.1 + 2.0 * unit(rng);
        f.w = 0.2 + 3.0 * unit(rng);
        // |b w| <= 0.9 keeps FIFO strict; |b| < a keeps the cost positive.
        const double b_max = std::min(0.9 / f.w, 0.9 * f.a);
        f.b = b_max * (2.0 * unit(rng) - 1.0);
      }
      inst.costs.set(u, v, f);
    }
  }
  inst.start = static_cast<NodeId>(rng() % n);
  inst.goal = static_cast<NodeId>((inst.start + 1 + rng() % (n - 1)) % n);
  inst.depart = 10.0 * unit(rng);
  return inst;
}

// Checks a search outcome against the graph and its costs: a simple path from
// start to goal, whose recorded times compose exactly from the edge functions,
// whose profiles are those of its edges, and which uses no infeasible edge.
void check_outcome(const TestGraph& graph, const TestCosts& costs, const SearchOutcome& out, NodeId start,
                   NodeId goal, double depart) {
  ASSERT_EQ(out.status, SearchStatus::ok);
  ASSERT_FALSE(out.nodes.empty());
  ASSERT_EQ(out.nodes.size(), out.times.size());
  ASSERT_EQ(out.nodes.size(), out.profiles.size());
  EXPECT_EQ(out.nodes.front(), start);
  EXPECT_EQ(out.nodes.back(), goal);
  EXPECT_EQ(out.times.front(), depart);
  EXPECT_EQ(out.profiles.front(), -1);
  std::vector<char> seen(graph.node_count(), 0);
  for (std::size_t i = 0; i < out.nodes.size(); ++i) {
    EXPECT_FALSE(seen[out.nodes[i]]) << "node " << out.nodes[i] << " repeats";
    seen[out.nodes[i]] = 1;
    if (i == 0) continue;
    const NodeId u = out.nodes[i - 1];
    const NodeId v = out.nodes[i];
    const auto& heads = graph.heads(u);
    ASSERT_NE(std::find(heads.begin(), heads.end(), v), heads.end()) << "no edge " << u << " -> " << v;
    const EdgeFunction& f = costs.at(u, v);
    EXPECT_TRUE(f.feasible()) << "infeasible edge " << u << " -> " << v << " used";
    EXPECT_EQ(out.profiles[i], f.profile);
    EXPECT_EQ(out.times[i], f.arrive(out.times[i - 1])) << "edge " << u << " -> " << v;
    EXPECT_GT(out.times[i], out.times[i - 1]);
  }
}

TEST(SearchBruteForce, DijkstraMatchesEnumerationOfSimplePathsOnRandomGraphs) {
  const std::uint64_t seed = test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  int routes = 0;
  int no_routes = 0;
  for (int trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    RandomInstance inst = random_instance(rng);
    const double expected = brute_force_arrival(inst.graph, inst.costs, inst.start, inst.goal, inst.depart);
    const SearchOutcome out =
        auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart, inst.costs);
    EXPECT_EQ(out.stats.batches, inst.costs.batches);
    EXPECT_EQ(out.stats.edges_evaluated, inst.costs.edges);
    if (!std::isfinite(expected)) {
      ++no_routes;
      EXPECT_EQ(out.status, SearchStatus::no_route);
      EXPECT_TRUE(out.nodes.empty());
      continue;
    }
    ++routes;
    check_outcome(inst.graph, inst.costs, out, inst.start, inst.goal, inst.depart);
    ASSERT_FALSE(out.times.empty());
    // The brute force also enumerates the search's own path, so it is never later.
    EXPECT_LE(expected, out.times.back());
    EXPECT_NEAR(out.times.back(), expected, 1e-12 * std::max(1.0, std::abs(expected)));
  }
  // The generator must exercise both outcomes.
  EXPECT_GT(routes, 200);
  EXPECT_GT(no_routes, 5);
}

TEST(SearchBruteForce, AStarWithConsistentBoundsMatchesDijkstraOnRandomGraphs) {
  const std::uint64_t seed = test_seed() + 1;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    RandomInstance inst = random_instance(rng);
    const std::vector<double> bounds = static_lower_bounds(inst.graph, inst.costs, inst.goal);
    const SearchOutcome dijkstra =
        auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart, inst.costs);
    const SearchOutcome astar =
        auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart, inst.costs, bounds);
    ASSERT_EQ(astar.status, dijkstra.status);
    if (dijkstra.status != SearchStatus::ok) continue;
    check_outcome(inst.graph, inst.costs, astar, inst.start, inst.goal, inst.depart);
    EXPECT_NEAR(astar.times.back(), dijkstra.times.back(), 1e-12 * std::max(1.0, std::abs(dijkstra.times.back())));
    EXPECT_LE(astar.stats.nodes_expanded, dijkstra.stats.nodes_expanded);
  }
}

// Calls check(instance, bounds, plain outcome, rng) on 300 random instances,
// half of them with cut-offs honoured, with Dijkstra and with A*.
template <class Check>
void on_random_searches(std::uint64_t seed, Check&& check) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    RandomInstance inst = random_instance(rng);
    inst.costs.honour_cutoff = trial % 2 == 0;
    const std::vector<double> bounds = static_lower_bounds(inst.graph, inst.costs, inst.goal);
    for (const bool astar : {false, true}) {
      SCOPED_TRACE(astar ? "A*" : "Dijkstra");
      const std::span<const double> b = astar ? std::span<const double>(bounds) : std::span<const double>();
      const SearchOutcome plain =
          auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart, inst.costs, b);
      check(inst, b, plain, rng);
    }
  }
}

// Lookahead costs the next nodes of the queue early, under the cut-offs of the
// moment; the route, its times and the expansions must not change.
TEST(SearchLookahead, SameOutcomeAsThePlainSearchOnRandomGraphs) {
  std::uint64_t hits = 0;
  on_random_searches(test_seed() + 2, [&](RandomInstance& inst, std::span<const double> b,
                                          const SearchOutcome& plain, std::mt19937_64&) {
    EXPECT_EQ(plain.stats.speculative_hits, 0u);
    for (const std::size_t lookahead : {2u, 3u, 5u, 16u}) {
      SCOPED_TRACE("lookahead " + std::to_string(lookahead));
      const std::uint64_t batches_before = inst.costs.batches;
      const SearchOutcome ahead = auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart,
                                                                 inst.costs, b, nullptr, lookahead);
      ASSERT_EQ(ahead.status, plain.status);
      EXPECT_EQ(ahead.nodes, plain.nodes);
      EXPECT_EQ(ahead.times, plain.times);  // bit for bit
      EXPECT_EQ(ahead.profiles, plain.profiles);
      EXPECT_EQ(ahead.stats.nodes_expanded, plain.stats.nodes_expanded);
      EXPECT_EQ(ahead.stats.batches, inst.costs.batches - batches_before);
      EXPECT_LE(ahead.stats.batches + ahead.stats.speculative_hits, ahead.stats.nodes_expanded);
      EXPECT_GE(ahead.stats.edges_evaluated, plain.stats.edges_evaluated);
      hits += ahead.stats.speculative_hits;
      if (ahead.status == SearchStatus::ok) check_outcome(inst.graph, inst.costs, ahead, inst.start, inst.goal, inst.depart);
    }
  });
  EXPECT_GT(hits, 200u);  // the lookahead was exercised
}

// An asynchronous EdgeCostBatch: submitted batches are costed only when the
// search waits for them or, at random, when it asks whether they are ready,
// in an order of the random generator's choosing. Until then their costs hold
// poison, so a search that read them early would go wrong.
class DelayedCosts final : public EdgeCostBatch {
 public:
  DelayedCosts(TestCosts& inner, std::uint64_t seed) : inner_(inner), rng_(seed) {}
  void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override { inner_.evaluate(tasks, costs); }
  Ticket submit(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    EXPECT_EQ(tasks.size(), costs.size());
    std::fill(costs.begin(), costs.end(), EdgeCost{-1.0, 12345});
    pending_.emplace(next_, Pending{std::vector<EdgeTask>(tasks.begin(), tasks.end()), costs});
    return next_++;
  }
  void wait(Ticket ticket) override {
    if (pending_.count(ticket) != 0 && pending_.size() > 1 && rng_() % 2 == 0) complete(random_pending());
    if (pending_.count(ticket) != 0) complete(ticket);
  }
  bool ready(Ticket ticket) override {
    if (!pending_.empty() && rng_() % 3 == 0) complete(random_pending());
    return pending_.count(ticket) == 0;
  }
  [[nodiscard]] std::size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    std::vector<EdgeTask> tasks;
    std::span<EdgeCost> costs;
  };
  Ticket random_pending() {
    auto it = pending_.begin();
    std::advance(it, static_cast<std::ptrdiff_t>(rng_() % pending_.size()));
    return it->first;
  }
  void complete(Ticket ticket) {
    const Pending& p = pending_.at(ticket);
    inner_.evaluate(p.tasks, p.costs);
    pending_.erase(ticket);
  }

  TestCosts& inner_;
  std::mt19937_64 rng_;
  std::map<Ticket, Pending> pending_;
  Ticket next_ = 1;
};

TEST(SearchLookahead, WindowModeSameOutcomeAndSameWorkHoweverBatchesComplete) {
  std::uint64_t hits = 0;
  std::uint64_t wasted = 0;
  on_random_searches(test_seed() + 3, [&](RandomInstance& inst, std::span<const double> b,
                                          const SearchOutcome& plain, std::mt19937_64& rng) {
    for (const std::size_t lookahead : {1u, 2u, 4u, 16u}) {
      SCOPED_TRACE("lookahead " + std::to_string(lookahead));
      // Synchronous: submit costs at once.
      const std::uint64_t edges_before = inst.costs.edges;
      const SearchOutcome sync = auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart,
                                                                inst.costs, b, nullptr, lookahead,
                                                                auvplan::LookaheadMode::window);
      EXPECT_EQ(sync.stats.edges_evaluated, inst.costs.edges - edges_before);
      // Asynchronous, completing in a random order.
      DelayedCosts delayed(inst.costs, rng());
      const SearchOutcome async = auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart,
                                                                 delayed, b, nullptr, lookahead,
                                                                 auvplan::LookaheadMode::window);
      EXPECT_EQ(delayed.pending(), 0u);  // nothing left writing into the search's memory
      for (const SearchOutcome* out : {&sync, &async}) {
        ASSERT_EQ(out->status, plain.status);
        EXPECT_EQ(out->nodes, plain.nodes);
        EXPECT_EQ(out->times, plain.times);  // bit for bit
        EXPECT_EQ(out->profiles, plain.profiles);
        EXPECT_EQ(out->stats.nodes_expanded, plain.stats.nodes_expanded);
        EXPECT_GE(out->stats.edges_evaluated, plain.stats.edges_evaluated);
        EXPECT_LE(out->stats.speculative_hits, out->stats.nodes_expanded);
      }
      // The work is the search's decision, not the executor's timing.
      EXPECT_EQ(async.stats.edges_evaluated, sync.stats.edges_evaluated);
      EXPECT_EQ(async.stats.batches, sync.stats.batches);
      EXPECT_EQ(async.stats.speculative_hits, sync.stats.speculative_hits);
      if (lookahead == 1) {
        EXPECT_EQ(sync.stats.speculative_hits, 0u);
        EXPECT_EQ(sync.stats.edges_evaluated, plain.stats.edges_evaluated);
      }
      hits += sync.stats.speculative_hits;
      wasted += sync.stats.edges_evaluated - plain.stats.edges_evaluated;
      if (async.status == SearchStatus::ok) {
        check_outcome(inst.graph, inst.costs, async, inst.start, inst.goal, inst.depart);
      }
    }
  });
  EXPECT_GT(hits, 200u);  // the window was exercised
  EXPECT_GT(wasted, 0u);  // and some of its guesses went stale
}

// Deferred edges: costed first under a provisional cut-off (the tail's key
// plus a margin), put back in the queue when past it. Nothing of the outcome
// may change, with or without the lookahead, in either mode, however an
// asynchronous executor completes its batches.
TEST(SearchDeferral, SameOutcomeAsThePlainSearchOnRandomGraphs) {
  std::uint64_t deferred = 0;
  std::uint64_t recosted = 0;
  on_random_searches(test_seed() + 4, [&](RandomInstance& inst, std::span<const double> b,
                                          const SearchOutcome& plain, std::mt19937_64& rng) {
    EXPECT_EQ(plain.stats.deferred_edges, 0u);
    for (const double margin : {0.02, 0.2, 1.0}) {
      for (const std::size_t lookahead : {1u, 3u}) {
        for (const auto mode : {auvplan::LookaheadMode::batch, auvplan::LookaheadMode::window}) {
          SCOPED_TRACE("margin " + std::to_string(margin) + " lookahead " + std::to_string(lookahead) + " " +
                       auvplan::to_string(mode));
          const std::uint64_t edges_before = inst.costs.edges;
          const SearchOutcome out = auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart,
                                                                   inst.costs, b, nullptr, lookahead, mode, margin);
          EXPECT_EQ(out.stats.edges_evaluated, inst.costs.edges - edges_before);
          DelayedCosts delayed(inst.costs, rng());
          const SearchOutcome async = auvplan::time_dependent_search(inst.graph, inst.start, inst.goal, inst.depart,
                                                                     delayed, b, nullptr, lookahead, mode, margin);
          EXPECT_EQ(delayed.pending(), 0u);
          for (const SearchOutcome* o : {&out, &async}) {
            ASSERT_EQ(o->status, plain.status);
            EXPECT_EQ(o->nodes, plain.nodes);
            EXPECT_EQ(o->times, plain.times);  // bit for bit
            EXPECT_EQ(o->profiles, plain.profiles);
            EXPECT_EQ(o->stats.nodes_expanded, plain.stats.nodes_expanded);
            EXPECT_LE(o->stats.recosted_edges, o->stats.edges_evaluated);
          }
          // Deferral is the search's decision, not the executor's timing.
          EXPECT_EQ(async.stats.deferred_edges, out.stats.deferred_edges);
          EXPECT_EQ(async.stats.recosted_edges, out.stats.recosted_edges);
          EXPECT_EQ(async.stats.edges_evaluated, out.stats.edges_evaluated);
          if (b.empty()) {
            EXPECT_EQ(out.stats.deferred_edges, 0u);  // Dijkstra: no start bound, no margin
          }
          deferred += out.stats.deferred_edges;
          recosted += out.stats.recosted_edges;
          if (out.status == SearchStatus::ok) check_outcome(inst.graph, inst.costs, out, inst.start, inst.goal, inst.depart);
        }
      }
    }
  });
  EXPECT_GT(deferred, 300u);  // exercised
  EXPECT_GT(recosted, 100u);
}

// 0 -> 1 -> {4, 3 -> 4} -> 2 (the goal), both ways into 4 arriving at 6, on
// nodes 0..4 of g; constant-time edges that honour the cut-off.
EdgeFunction constant_edge(double a, int profile) {
  EdgeFunction f;
  f.a = a;
  f.profile = profile;
  return f;
}

void add_tie_graph(TestGraph& g, TestCosts& c) {
  c.honour_cutoff = true;
  g.add_edge(0, 1);
  c.set(0, 1, constant_edge(1.0, 1));  // arrives at 1
  g.add_edge(1, 4);
  c.set(1, 4, constant_edge(5.0, 2));  // arrives at 6
  g.add_edge(1, 3);
  c.set(1, 3, constant_edge(1.0, 3));  // arrives at 2
  g.add_edge(3, 4);
  c.set(3, 4, constant_edge(4.0, 4));  // also arrives at 6
  g.add_edge(4, 2);
  c.set(4, 2, constant_edge(1.0, 5));  // 6 -> 7
}

// A deferred edge that matters: 1 -> 4 is past the provisional cut-off when 1
// is expanded, and 1 -> 3 -> 4 reaches 4 at the same time first. The plain
// search keeps 1 as 4's predecessor (its relaxation came first); the deferred
// edge, costed again later, must win the tie the same way.
TEST(SearchDeferral, ADeferredEdgeThatLaterMattersIsCostedAgainAndKeepsThePlainSearchsTie) {
  TestGraph g(5);
  TestCosts c;
  add_tie_graph(g, c);
  // Consistent: h(u) <= cost(u, v) + h(v) on every edge.
  const std::vector<double> bounds{4.0, 3.2, 0.0, 4.0, 1.0};
  const SearchOutcome plain = auvplan::time_dependent_search(g, 0, 2, 0.0, c, bounds);
  EXPECT_EQ(plain.nodes, (std::vector<NodeId>{0, 1, 4, 2}));
  EXPECT_EQ(plain.times, (std::vector<double>{0.0, 1.0, 6.0, 7.0}));
  EXPECT_EQ(plain.stats.deferred_edges, 0u);
  // Margin 0.25: settling 1 (arrival 1, bound 3.2 of 4) extrapolates the goal
  // to 1 * 4 / 0.8 * 1.25 = 6.25, so 1 -> 4 is costed under 6.25 - 1 (past:
  // deferred at key 6.25) and 1 -> 3 under 2.25; 3 (key 6) is settled first
  // and relaxes 4 at 6; then 1 -> 4 again, under 6: the same 6, the earlier
  // relaxation's.
  for (const std::size_t lookahead : {1u, 2u}) {
    SCOPED_TRACE("lookahead " + std::to_string(lookahead));
    const SearchOutcome out =
        auvplan::time_dependent_search(g, 0, 2, 0.0, c, bounds, nullptr, lookahead, auvplan::LookaheadMode::batch, 0.25);
    check_outcome(g, c, out, 0, 2, 0.0);
    EXPECT_EQ(out.nodes, plain.nodes);
    EXPECT_EQ(out.times, plain.times);
    EXPECT_EQ(out.profiles, (std::vector<int>{-1, 1, 2, 5}));
    EXPECT_EQ(out.stats.nodes_expanded, plain.stats.nodes_expanded);
    EXPECT_EQ(out.stats.deferred_edges, 1u);
    EXPECT_EQ(out.stats.recosted_edges, 1u);
  }
}

// Regression: a head with an infinite bound (a dead end that cannot reach the
// goal) got a provisional cut-off of -inf and was deferred with key -inf + inf
// = NaN, which breaks the queue's order. It now gets its true cut-off only.
TEST(SearchDeferral, AHeadWithAnInfiniteBoundIsNeverDeferred) {
  TestGraph g(6);
  TestCosts c;
  add_tie_graph(g, c);
  g.add_edge(1, 5);
  c.set(1, 5, constant_edge(10.0, 6));  // 5 has no way on
  const double no_bound = std::numeric_limits<double>::infinity();
  const std::vector<double> bounds{4.0, 3.2, 0.0, 4.0, 1.0, no_bound};
  const SearchOutcome plain = auvplan::time_dependent_search(g, 0, 2, 0.0, c, bounds);
  const SearchOutcome out =
      auvplan::time_dependent_search(g, 0, 2, 0.0, c, bounds, nullptr, 1, auvplan::LookaheadMode::batch, 0.25);
  check_outcome(g, c, out, 0, 2, 0.0);
  EXPECT_EQ(out.nodes, plain.nodes);
  EXPECT_EQ(out.times, plain.times);
  EXPECT_EQ(out.profiles, plain.profiles);
  EXPECT_EQ(out.stats.nodes_expanded, plain.stats.nodes_expanded);
  EXPECT_EQ(out.stats.deferred_edges, 1u);  // 1 -> 4 only, as in the test above
}

TEST(SearchBruteForce, HandPickedTimeDependenceMakesTheLongerPathFaster) {
  // 0 -> 1 -> 2 is quick but 1 -> 2 is a ferry that just left; 0 -> 3 -> 2 is
  // slower per edge but catches the next one. A static search would get it wrong.
  TestGraph g(4);
  TestCosts c;
  const auto ferry = [](double a, double period) {
    EdgeFunction f;
    f.kind = EdgeFunction::Kind::ferry;
    f.a = a;
    f.period = period;
    return f;
  };
  const auto constant = [](double a, int profile) {
    EdgeFunction f;
    f.a = a;
    f.profile = profile;
    return f;
  };
  g.add_edge(0, 1);
  c.set(0, 1, constant(1.25, 1));  // arrives at 1.25; next ferry at 10
  g.add_edge(1, 2);
  c.set(1, 2, ferry(0.5, 10.0));  // 1.25 -> 10.5
  g.add_edge(0, 3);
  c.set(0, 3, constant(3.0, 2));  // arrives at 3
  g.add_edge(3, 2);
  c.set(3, 2, constant(4.0, 3));  // 3 -> 7
  const SearchOutcome out = auvplan::time_dependent_search(g, 0, 2, 0.0, c);
  check_outcome(g, c, out, 0, 2, 0.0);
  EXPECT_EQ(out.nodes, (std::vector<NodeId>{0, 3, 2}));
  EXPECT_EQ(out.times, (std::vector<double>{0.0, 3.0, 7.0}));
  EXPECT_EQ(out.profiles, (std::vector<int>{-1, 2, 3}));
  EXPECT_EQ(brute_force_arrival(g, c, 0, 2, 0.0), 7.0);
}

TEST(SearchStatusNoRoute, DisconnectedGraph) {
  // {0, 1, 2} and {3, 4}: no edge between the components.
  TestGraph g(5);
  TestCosts c;
  EdgeFunction f;
  for (auto [u, v] : std::vector<std::pair<NodeId, NodeId>>{{0, 1}, {1, 0}, {1, 2}, {2, 0}, {3, 4}, {4, 3}}) {
    g.add_edge(u, v);
    c.set(u, v, f);
  }
  const SearchOutcome out = auvplan::time_dependent_search(g, 0, 4, 0.0, c);
  EXPECT_EQ(out.status, SearchStatus::no_route);
  EXPECT_TRUE(out.nodes.empty());
  EXPECT_TRUE(out.times.empty());
  EXPECT_TRUE(out.profiles.empty());
  // Every node of the start's component is expanded, nothing else.
  EXPECT_EQ(out.stats.nodes_expanded, 3u);
  EXPECT_EQ(std::string(auvplan::to_string(out.status)), "no_route");
  // The reverse direction inside a component works.
  const SearchOutcome back = auvplan::time_dependent_search(g, 4, 3, 0.0, c);
  EXPECT_EQ(back.status, SearchStatus::ok);
  EXPECT_EQ(std::string(auvplan::to_string(back.status)), "ok");
}

TEST(SearchInfeasibleEdges, AreNeverUsedEvenWhenTheirReportedArrivalIsEarlier) {
  for (double reported : {inf, 1e-3, 0.0}) {
    SCOPED_TRACE("reported arrival " + std::to_string(reported));
    // 0 -> 2 directly is infeasible; 0 -> 1 -> 2 works but is slow.
    TestGraph g(3);
    TestCosts c;
    EdgeFunction slow;
    slow.a = 5.0;
    slow.profile = 4;
    EdgeFunction bad;
    bad.kind = EdgeFunction::Kind::infeasible;
    bad.infeasible_arrive = reported;
    g.add_edge(0, 2);
    c.set(0, 2, bad);
    g.add_edge(0, 1);
    c.set(0, 1, slow);
    g.add_edge(1, 2);
    c.set(1, 2, slow);
    const SearchOutcome out = auvplan::time_dependent_search(g, 0, 2, 1.0, c);
    check_outcome(g, c, out, 0, 2, 1.0);
    EXPECT_EQ(out.nodes, (std::vector<NodeId>{0, 1, 2}));
    EXPECT_EQ(out.times.back(), 11.0);
    // Only infeasible edges into the goal: no route.
    TestGraph g2(3);
    TestCosts c2;
    g2.add_edge(0, 1);
    c2.set(0, 1, slow);
    g2.add_edge(1, 2);
    c2.set(1, 2, bad);
    g2.add_edge(0, 2);
    c2.set(0, 2, bad);
    const SearchOutcome none = auvplan::time_dependent_search(g2, 0, 2, 1.0, c2);
    EXPECT_EQ(none.status, SearchStatus::no_route);
    EXPECT_TRUE(none.nodes.empty());
  }
}

TEST(SearchInputs, BadStartGoalOrBoundsThrowInternalErrors) {
  TestGraph g(2);
  TestCosts c;
  g.add_edge(0, 1);
  c.set(0, 1, EdgeFunction{});
  EXPECT_THROW((void)auvplan::time_dependent_search(g, 0, 7, 0.0, c), auvplan::Error);
  const std::vector<double> wrong_size(5, 0.0);
  EXPECT_THROW((void)auvplan::time_dependent_search(g, 0, 1, 0.0, c, wrong_size), auvplan::Error);
  EXPECT_THROW((void)auvplan::time_dependent_search(g, 0, 1, 0.0, c, {}, nullptr, 0), auvplan::Error);
}

// ---------------------------------------------------------------------------
// Route invariants, applied to every planned route in this file.
// ---------------------------------------------------------------------------

void check_stats(const Planner& planner, const PlanResult& r) {
  EXPECT_GT(r.stats.nodes_expanded, 0u);
  EXPECT_GT(r.stats.edges_evaluated, 0u);
  EXPECT_GT(r.stats.integration_steps, 0u);
  EXPECT_EQ(r.stats.profile_evaluations, r.stats.edges_evaluated * planner.profiles().size());
  // One batch per expansion, and perhaps one per group of deferred edges costed again.
  EXPECT_LE(r.stats.dispatch_rounds, r.stats.nodes_expanded + r.stats.recosted_edges);
  EXPECT_GT(r.stats.dispatch_rounds, 0u);
  EXPECT_LE(r.stats.nodes_expanded, r.stats.grid_nodes);
  EXPECT_EQ(r.stats.algorithm, auvplan::to_string(planner.mission().search.algorithm));
  EXPECT_EQ(r.stats.executor, "serial");
  EXPECT_GE(r.stats.total_seconds, r.stats.search_seconds);
  EXPECT_GE(r.stats.search_seconds, 0.0);
}

Mission base_mission() {
  Mission m;
  m.name = "test";
  m.source = "<test>";
  m.region = {0.0, 1.5, 0.0, 1.0};
  m.start = {0.0, 0.0};
  m.goal = {1.5, 1.0};
  m.start_time = 0.0;
  m.grid = {1, 0.5};
  m.vehicle.speed = 1.0;
  m.current.model = "meandering_jet";
  m.search.algorithm = SearchAlgorithm::dijkstra;
  m.search.refine = false;  // these tests check the graph search (tests/test_refine.cpp the refinement)
  return m;
}

// ---------------------------------------------------------------------------
// Brute force on a tiny real grid.
// ---------------------------------------------------------------------------

struct GridBruteForce {
  const auvplan::Grid& grid;
  const auvplan::EdgeTraverser& traverser;
  std::vector<char> on_path;
  double best = inf;
  std::uint64_t paths = 0;
  auvplan::TraverseCounters counters;

  void walk(NodeId u, double t) {
    if (u == grid.goal()) {
      ++paths;
      best = std::min(best, t);
      return;
    }
    on_path[u] = 1;
    std::vector<NodeId> local(grid.max_out_degree());
    const std::size_t degree = grid.out_edges(u, local);
    for (std::size_t k = 0; k < degree; ++k) {
      const NodeId v = local[k];
      if (on_path[v]) continue;
      const auvplan::BestProfile b = traverser.best(grid.position(u), grid.position(v), t, counters);
      if (!b.feasible()) continue;
      walk(v, t + b.travel_time);
    }
    on_path[u] = 0;
  }
};

struct TinyGridCase {
  const char* name;
  Mission mission;
};

std::vector<TinyGridCase> tiny_grid_cases() {
  std::vector<TinyGridCase> cases;
  {
    // 4 x 3 vertices, start and goal on opposite corners, the paper's jet with a
    // strong surface layer and three profiles to choose from.
    Mission m = base_mission();
    m.name = "jet-corners";
    m.dive_profiles = auvplan::DiveProfileConfig{0.0, 200.0, 40.0, 50.0, 2, 2};
    m.current.parameters = {{"W0", 0.8}, {"B0", 0.6}};
    m.start_time = 1.5;
    cases.push_back({"jet-corners", m});
  }
  {
    // Off-grid start and goal (their own nodes, hooked to nearby vertices).
    Mission m = base_mission();
    m.name = "jet-off-grid";
    m.start = {0.2, 0.1};
    m.goal = {1.3, 0.9};
    m.dive_profiles = auvplan::DiveProfileConfig{0.0, 100.0, 20.0, 30.0, 2, 3};
    m.current.parameters = {{"W0", 0.6}, {"B0", 0.4}, {"c", 0.3}};
    m.start_time = 4.0;
    cases.push_back({"jet-off-grid", m});
  }
  {
    // A time-varying uniform current, 3 x 3 vertices, goal on the far side. The
    // vehicle outruns the current (|c| <= 0.89 < 1.2), so no edge is ever
    // infeasible: with a slower vehicle, feasibility itself depends on the
    // departure time, FIFO fails (the vehicle cannot wait), and a label-setting
    // search is no longer exact (with speed 0.8 here it reports no route while
    // the enumeration finds one).
    Mission m = base_mission();
    m.name = "uniform-3x3";
    m.region = {0.0, 1.0, 0.0, 1.0};
    m.goal = {1.0, 0.5};
    m.current.model = "uniform";
    m.current.parameters = {{"u", -0.3}, {"v", 0.4}, {"amplitude_u", 0.5}, {"omega", 2.0}};
    m.vehicle.speed = 1.2;
    cases.push_back({"uniform-3x3", m});
  }
  {
    // Linear shear, two sectors on a 4 x 3 grid.
    Mission m = base_mission();
    m.name = "shear-2-sectors";
    m.grid = {2, 0.5};
    m.region = {0.0, 1.5, 0.0, 1.0};
    m.start = {0.0, 0.5};
    m.goal = {1.5, 0.5};
    m.current.model = "linear_shear";
    m.current.parameters = {{"shear", 0.9}};
    m.vehicle.speed = 1.0;
    cases.push_back({"shear-2-sectors", m});
  }
  return cases;
}

TEST(SearchBruteForce, PlannerMatchesEnumerationOfSimplePathsOnTinyGrids) {
  for (const TinyGridCase& c : tiny_grid_cases()) {
    SCOPED_TRACE(c.name);
    // The enumeration: every simple path of the grid, each edge costed with
    // EdgeTraverser::best at the time the path reaches its tail.
    const Planner reference(c.mission);
    GridBruteForce b{reference.grid(), reference.traverser(), std::vector<char>(reference.grid().node_count(), 0),
                     inf, 0, {}};
    b.walk(reference.grid().start(), c.mission.start_time);
    EXPECT_GT(b.paths, 100u);
    ASSERT_TRUE(std::isfinite(b.best));
    for (SearchAlgorithm algorithm : {SearchAlgorithm::dijkstra, SearchAlgorithm::astar}) {
      SCOPED_TRACE(auvplan::to_string(algorithm));
      Mission m = c.mission;
      m.search.algorithm = algorithm;
      const Planner planner(m);
      const PlanResult r = planner.plan();
      check_route_invariants(planner, r);
      check_stats(planner, r);
      // The planner's route is one of the enumerated paths, so the brute force is never later.
      EXPECT_LE(b.best, r.arrival_time);
      EXPECT_NEAR(r.arrival_time, b.best, 1e-12 * std::abs(b.best))
          << b.paths << " simple paths enumerated";
    }
  }
}

// ---------------------------------------------------------------------------
// A* against Dijkstra on random missions.
// ---------------------------------------------------------------------------

Mission random_mission(std::mt19937_64& rng) {
  Mission m;
  m.name = "random";
  m.source = "<random>";
  m.search.refine = false;  // the graph search's routes
  auvplan::testing::draw_mission_frame(m, rng, 24.0);  // 6 .. 24 cells across the longer side
  auvplan::testing::draw_current_and_profiles(m, rng);
  return m;
}

TEST(SearchAStar, SameArrivalAsDijkstraAndNoMoreExpansionsOnRandomMissions) {
  const std::uint64_t seed = test_seed() + 2;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  int routes = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Mission m = random_mission(rng);
    m.search.algorithm = SearchAlgorithm::dijkstra;
    const Planner dijkstra(m);
    m.search.algorithm = SearchAlgorithm::astar;
    const Planner astar(m);
    const PlanResult d = dijkstra.plan();
    const PlanResult a = astar.plan();
    ASSERT_EQ(a.status, d.status);
    if (d.status != SearchStatus::ok) {
      EXPECT_TRUE(a.legs.empty());
      EXPECT_TRUE(d.legs.empty());
      continue;
    }
    ++routes;
    check_route_invariants(dijkstra, d);
    check_route_invariants(astar, a);
    check_stats(dijkstra, d);
    check_stats(astar, a);
    EXPECT_LE(std::abs(a.arrival_time - d.arrival_time), 1e-12 * std::abs(d.arrival_time))
        << "astar " << a.arrival_time << " dijkstra " << d.arrival_time;
    EXPECT_LE(a.stats.nodes_expanded, d.stats.nodes_expanded);
  }
  EXPECT_GE(routes, 30);
}

// ---------------------------------------------------------------------------
// Status, statistics, determinism.
// ---------------------------------------------------------------------------

TEST(PlannerNoRoute, CurrentStrongerThanTheVehicleAgainstTheGoalIsAStatus) {
  for (SearchAlgorithm algorithm : {SearchAlgorithm::dijkstra, SearchAlgorithm::astar}) {
    SCOPED_TRACE(auvplan::to_string(algorithm));
    Mission m = base_mission();
    m.region = {0.0, 4.0, -1.0, 1.0};
    m.grid = {3, 0.25};
    m.start = {0.0, 0.0};
    m.goal = {4.0, 0.0};
    m.current.model = "uniform";
    m.current.parameters = {{"u", -2.0}};  // westward, four times the vehicle's speed
    m.vehicle.speed = 0.5;
    m.search.algorithm = algorithm;
    const Planner planner(m);
    PlanResult r;
    EXPECT_NO_THROW(r = planner.plan());
    EXPECT_EQ(r.status, SearchStatus::no_route);
    EXPECT_TRUE(r.legs.empty());
    EXPECT_EQ(r.arrival_time, inf);
    EXPECT_EQ(r.travel_time, inf);
    EXPECT_EQ(r.distance, 0.0);
    // The search looked: only the start could be expanded (every edge out of it is
    // infeasible: the eastward ones are swept back, the others crabbed off).
    EXPECT_EQ(r.stats.nodes_expanded, 1u);
    EXPECT_EQ(r.stats.edges_evaluated, planner.grid().offsets().size() / 2 + 1);
    EXPECT_EQ(r.stats.profile_evaluations, r.stats.edges_evaluated * planner.profiles().size());

    // The same planner with the current turned around finds a route.
    m.current.parameters = {{"u", 2.0}};
    const Planner downstream(m);
    const PlanResult ok = downstream.plan();
    check_route_invariants(downstream, ok);
  }
}

TEST(PlannerStats, CountersAreConsistentForTheSerialPlanner) {
  Mission m = base_mission();
  m.region = {0.0, 6.0, -3.0, 3.0};
  m.grid = {3, 0.5};
  m.start = {0.0, 0.0};
  m.goal = {6.0, 0.0};
  m.vehicle.speed = 0.5;
  m.dive_profiles = auvplan::DiveProfileConfig{};
  for (SearchAlgorithm algorithm : {SearchAlgorithm::dijkstra, SearchAlgorithm::astar}) {
    SCOPED_TRACE(auvplan::to_string(algorithm));
    m.search.algorithm = algorithm;
    const Planner planner(m);
    ASSERT_EQ(planner.profiles().size(), 20u);
    const PlanResult r = planner.plan();
    check_route_invariants(planner, r);
    check_stats(planner, r);
    EXPECT_EQ(r.stats.grid_nodes, planner.grid().node_count());
    EXPECT_EQ(r.stats.profile_evaluations, r.stats.edges_evaluated * 20u);
    // Each expansion costs at most one out-degree of edges.
    EXPECT_LE(r.stats.edges_evaluated, r.stats.nodes_expanded * planner.grid().max_out_degree());
  }
}

void expect_identical(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.depart_time, b.depart_time);
  EXPECT_EQ(a.arrival_time, b.arrival_time);
  EXPECT_EQ(a.travel_time, b.travel_time);
  EXPECT_EQ(a.distance, b.distance);
  ASSERT_EQ(a.legs.size(), b.legs.size());
  for (std::size_t i = 0; i < a.legs.size(); ++i) {
    const auvplan::Leg& x = a.legs[i];
    const auvplan::Leg& y = b.legs[i];
    EXPECT_EQ(x.from, y.from);
    EXPECT_EQ(x.to, y.to);
    EXPECT_EQ(x.depart, y.depart);
    EXPECT_EQ(x.arrive, y.arrive);
    EXPECT_EQ(x.profile, y.profile);
    EXPECT_EQ(x.climb_to, y.climb_to);
    EXPECT_EQ(x.dive_to, y.dive_to);
    EXPECT_EQ(x.heading_deg, y.heading_deg);
    EXPECT_EQ(x.ground_speed, y.ground_speed);
    EXPECT_EQ(x.length, y.length);
  }
  EXPECT_EQ(a.stats.nodes_expanded, b.stats.nodes_expanded);
  EXPECT_EQ(a.stats.edges_evaluated, b.stats.edges_evaluated);
  EXPECT_EQ(a.stats.profile_evaluations, b.stats.profile_evaluations);
  EXPECT_EQ(a.stats.integration_steps, b.stats.integration_steps);
  EXPECT_EQ(a.stats.dispatch_rounds, b.stats.dispatch_rounds);
  EXPECT_EQ(a.stats.grid_nodes, b.stats.grid_nodes);
}

TEST(PlannerDeterminism, SameMissionTwiceGivesBitIdenticalResults) {
  const std::uint64_t seed = test_seed() + 3;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Mission m = random_mission(rng);
    const Planner planner(m);
    const PlanResult first = planner.plan();
    const PlanResult second = planner.plan();
    const PlanResult fresh = Planner(m).plan();
    expect_identical(first, second);
    expect_identical(first, fresh);
    if (first.status == SearchStatus::ok) check_route_invariants(planner, first);
  }
}

TEST(PlannerRequest, DepartureAndStartOverridesGiveValidRoutes) {
  Mission m = base_mission();
  m.region = {0.0, 4.0, -2.0, 2.0};
  m.grid = {2, 0.4};
  m.start = {0.0, 0.0};
  m.goal = {4.0, 0.0};
  // At 0.6 the jet (up to 1.5) blocks every crossing at t = 0: a route needs
  // a vehicle that can cross it there.
  m.vehicle.speed = 0.8;
  m.dive_profiles = auvplan::DiveProfileConfig{};
  m.search.algorithm = SearchAlgorithm::astar;
  const Planner planner(m);
  const PlanResult base = planner.plan();
  check_route_invariants(planner, base);

  auvplan::PlanRequest later;
  later.depart_time = 3.0;
  const PlanResult r_later = planner.plan(later);
  check_route_invariants(planner, r_later, m.start, 3.0);
  // The field varies in time, so a later departure changes the travel time.
  EXPECT_NE(r_later.travel_time, base.travel_time);

  auvplan::PlanRequest moved;
  moved.start = Vec2{0.5, -0.3};  // off the grid
  const PlanResult r_moved = planner.plan(moved);
  check_route_invariants(planner, r_moved, *moved.start, m.start_time);
  EXPECT_EQ(r_moved.legs.front().from, *moved.start);
  // Planning from the moved start again with a mission that has it is identical.
  Mission m2 = m;
  m2.start = *moved.start;
  expect_identical(r_moved, Planner(m2).plan());
}

}  // namespace
