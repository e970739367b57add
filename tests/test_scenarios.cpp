// Tests of robust planning over scenarios (auvplan/scenarios.hpp): the Pareto
// search against brute force over all simple paths and profile choices on
// random graphs, one scenario and identical scenarios against the plain
// planner bit for bit, re-simulation of the committed route, executors, the
// mission reader's <scenarios>, and the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "auvplan/error.hpp"
#include "auvplan/io.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/scenarios.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;
using auvplan::testing::CliRun;
using auvplan::testing::contains;
using auvplan::testing::describe;
using auvplan::testing::run_cli;
using auvplan::testing::source_path;
using auvplan::testing::TempDir;
using auvplan::testing::test_seed;

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Random graphs with FIFO arrival functions per (edge, profile, scenario).
// ---------------------------------------------------------------------------

class TestGraph final : public SearchGraph {
 public:
  explicit TestGraph(std::size_t n) : adjacency_(n) {}
  void add_edge(NodeId u, NodeId v) { adjacency_[u].push_back(v); }
  std::size_t node_count() const override { return adjacency_.size(); }
  std::size_t max_out_degree() const override {
    std::size_t d = 1;
    for (const auto& heads : adjacency_) d = std::max(d, heads.size());
    return d;
  }
  std::size_t out_edges(NodeId u, std::span<NodeId> heads) const override {
    std::copy(adjacency_[u].begin(), adjacency_[u].end(), heads.begin());
    return adjacency_[u].size();
  }
  [[nodiscard]] const std::vector<NodeId>& heads(NodeId u) const { return adjacency_[u]; }

 private:
  std::vector<std::vector<NodeId>> adjacency_;
};

// arrive = t + a + b sin^2(w t) with |b w| < 1: FIFO, and at least a - |b| > 0
// later; or never (infeasible).
struct Wave {
  double a = 1.0;
  double b = 0.0;
  double w = 0.0;
  bool feasible = true;
  [[nodiscard]] double arrive(double t) const {
    if (!feasible) return inf;
    const double s = std::sin(w * t);
    return t + a + b * s * s;
  }
};

class TestCosts final : public ScenarioCostBatch {
 public:
  TestCosts(std::size_t scenarios, std::size_t profiles) : K_(scenarios), P_(profiles) {}
  void set(NodeId u, NodeId v, std::size_t p, std::size_t k, Wave f) { functions_[{u, v, p * K_ + k}] = f; }
  [[nodiscard]] double arrive(NodeId u, NodeId v, std::size_t p, std::size_t k, double t) const {
    return functions_.at({u, v, p * K_ + k}).arrive(t);
  }
  void evaluate(std::size_t scenario, std::span<const ScenarioEdgeTask> tasks, std::span<double> arrivals) override {
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const double a = arrive(tasks[i].from, tasks[i].to, tasks[i].profile, scenario, tasks[i].depart);
      // The cut-off is honoured, as the traverser does: infeasible, or (bounds)
      // the arrival itself, a lower bound past the cut-off.
      arrivals[i] = a > tasks[i].cutoff && !bounds_ ? inf : a;
    }
  }
  void set_bound_cut_offs(bool on) { bounds_ = on; }
  // Concurrent: for_each's jobs run on threads of their own, all at once
  // (evaluate only reads), as the threads executor's may.
  void set_concurrent(bool on) { concurrent_ = on; }
  bool concurrent() const noexcept override { return concurrent_; }
  void for_each(std::size_t count, const std::function<void(std::size_t)>& job) override {
    if (!concurrent_) return ScenarioCostBatch::for_each(count, job);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < count; ++i) threads.emplace_back(job, i);
    for (std::thread& t : threads) t.join();
  }

 private:
  struct Key {
    NodeId u, v;
    std::size_t pk;
    bool operator<(const Key& o) const { return std::tie(u, v, pk) < std::tie(o.u, o.v, o.pk); }
  };
  std::size_t K_, P_;
  std::map<Key, Wave> functions_;
  bool concurrent_ = false;
  bool bounds_ = false;
};

struct RandomCase {
  std::size_t n = 0, K = 0, P = 0;
  TestGraph graph{1};
  TestCosts costs{1, 1};
  std::vector<double> weights;
  std::vector<double> bounds;  // [v * K + k], consistent
  std::vector<double> edge_bounds;  // [(u * max_out_degree + i) * K + k]: least travel time of u's i-th edge
};

RandomCase make_case(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> nodes(4, 7), scen(1, 3), prof(1, 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RandomCase c;
  c.n = static_cast<std::size_t>(nodes(rng));
  c.K = static_cast<std::size_t>(scen(rng));
  c.P = static_cast<std::size_t>(prof(rng));
  c.graph = TestGraph(c.n);
  c.costs = TestCosts(c.K, c.P);
  std::vector<std::vector<double>> min_cost(c.K, std::vector<double>(c.n * c.n, inf));
  for (NodeId u = 0; u < c.n; ++u) {
    for (NodeId v = 0; v < c.n; ++v) {
      if (u == v || unit(rng) > 0.55) continue;
      c.graph.add_edge(u, v);
      for (std::size_t p = 0; p < c.P; ++p) {
        for (std::size_t k = 0; k < c.K; ++k) {
          Wave f;
          f.a = 0.5 + 2.0 * unit(rng);
          f.w = 0.2 + 2.0 * unit(rng);
          f.b = (unit(rng) - 0.5) * std::min(0.8, 0.9 / f.w);
          f.feasible = unit(rng) > 0.15;
          c.costs.set(u, v, p, k, f);
          if (f.feasible) min_cost[k][u * c.n + v] = std::min(min_cost[k][u * c.n + v], f.a - std::abs(f.b));
        }
      }
    }
  }
  double total = 0.0;
  for (std::size_t k = 0; k < c.K; ++k) {
    c.weights.push_back(0.2 + unit(rng));
    total += c.weights.back();
  }
  for (double& w : c.weights) w /= total;
  c.costs.set_bound_cut_offs(unit(rng) < 0.5);
  // Exact shortest lower-bound distances to the goal (n - 1): consistent.
  c.bounds.assign(c.n * c.K, inf);
  for (std::size_t k = 0; k < c.K; ++k) {
    std::vector<double> d(c.n, inf);
    d[c.n - 1] = 0.0;
    for (std::size_t round = 0; round < c.n; ++round) {
      for (NodeId u = 0; u < c.n; ++u) {
        for (NodeId v = 0; v < c.n; ++v) d[u] = std::min(d[u], min_cost[k][u * c.n + v] + d[v]);
      }
    }
    // Nodes that cannot reach the goal get a large finite bound (any works).
    for (NodeId v = 0; v < c.n; ++v) c.bounds[v * c.K + k] = std::isfinite(d[v]) ? d[v] : 1e9;
  }
  // Every edge's least travel time over its profiles (infinity: none flies).
  const std::size_t degree_max = c.graph.max_out_degree();
  c.edge_bounds.assign(c.n * degree_max * c.K, 0.0);
  for (NodeId u = 0; u < c.n; ++u) {
    for (std::size_t i = 0; i < c.graph.heads(u).size(); ++i) {
      for (std::size_t k = 0; k < c.K; ++k) {
        c.edge_bounds[(u * degree_max + i) * c.K + k] = min_cost[k][u * c.n + c.graph.heads(u)[i]];
      }
    }
  }
  return c;
}

// The best objective over every simple path and every profile per edge.
double brute_force(const RandomCase& c, ScenarioObjective objective, std::span<const double> depart) {
  double best = inf;
  std::vector<NodeId> path{0};
  std::vector<char> on_path(c.n, 0);
  on_path[0] = 1;
  std::vector<double> arrivals(depart.begin(), depart.end());
  const auto walk = [&](auto&& self, NodeId u, const std::vector<double>& at) -> void {
    if (u == c.n - 1) {
      best = std::min(best, objective_value(objective, c.weights, at));
      return;
    }
    for (const NodeId v : c.graph.heads(u)) {
      if (on_path[v]) continue;
      for (std::size_t p = 0; p < c.P; ++p) {
        std::vector<double> next(c.K);
        bool ok = true;
        for (std::size_t k = 0; k < c.K && ok; ++k) {
          next[k] = c.costs.arrive(u, v, p, k, at[k]);
          ok = std::isfinite(next[k]);
        }
        if (!ok) continue;
        on_path[v] = 1;
        self(self, v, next);
        on_path[v] = 0;
      }
    }
  };
  walk(walk, 0, arrivals);
  return best;
}

// Flies the outcome's route again, profile by profile, in every scenario.
std::vector<double> refly(const RandomCase& c, const RobustSearchOutcome& o, std::span<const double> depart) {
  std::vector<double> at(depart.begin(), depart.end());
  for (std::size_t i = 1; i < o.nodes.size(); ++i) {
    for (std::size_t k = 0; k < c.K; ++k) {
      at[k] = c.costs.arrive(o.nodes[i - 1], o.nodes[i], static_cast<std::size_t>(o.profiles[i]), k, at[k]);
    }
  }
  return at;
}

Mission without_refinement(Mission m) {
  m.search.refine = false;
  return m;
}

TEST(RobustSearch, EqualsBruteForceOverAllSimplePathsForBothObjectives) {
  const std::uint64_t seed = test_seed();
  SCOPED_TRACE("AUVPLAN_TEST_SEED=" + std::to_string(seed));
  std::mt19937_64 rng(seed);
  int routes = 0;
  for (int trial = 0; trial < 150; ++trial) {
    RandomCase c = make_case(rng);
    std::vector<double> depart(c.K);
    for (std::size_t k = 0; k < c.K; ++k) depart[k] = 0.3 * static_cast<double>(k) + 0.1 * trial;
    for (const ScenarioObjective objective : {ScenarioObjective::worst, ScenarioObjective::expected}) {
      const double expected = brute_force(c, objective, depart);
      for (const bool bounded : {false, true}) {
        SCOPED_TRACE("trial " + std::to_string(trial) + " K=" + std::to_string(c.K) + " P=" + std::to_string(c.P) +
                     " objective " + to_string(objective) + (bounded ? " A*" : " Dijkstra"));
        RobustSearchOptions options;
        options.objective = objective;
        options.weights = c.weights;
        options.profiles = c.P;
        options.memory_after = 1 + static_cast<std::uint32_t>(trial % 2);  // graphs this small: remember early
        if (bounded) options.lower_bounds = c.bounds;
        const RobustSearchOutcome o =
            robust_search(c.graph, 0, static_cast<NodeId>(c.n - 1), depart, c.costs, options);
        if (!std::isfinite(expected)) {
          EXPECT_EQ(o.status, SearchStatus::no_route);
          continue;
        }
        ASSERT_EQ(o.status, SearchStatus::ok);
        ++routes;
        EXPECT_EQ(o.objective, expected);
        // The route is a route of the graph and flies to exactly its times.
        ASSERT_EQ(o.nodes.front(), 0u);
        ASSERT_EQ(o.nodes.back(), c.n - 1);
        const std::vector<double> again = refly(c, o, depart);
        for (std::size_t k = 0; k < c.K; ++k) EXPECT_EQ(again[k], o.times[(o.nodes.size() - 1) * c.K + k]);
        EXPECT_EQ(objective_value(objective, c.weights, again), expected);
        // An incumbent equal to the optimum prunes but still finds it.
        options.incumbent = expected;
        const RobustSearchOutcome with_incumbent =
            robust_search(c.graph, 0, static_cast<NodeId>(c.n - 1), depart, c.costs, options);
        ASSERT_EQ(with_incumbent.status, SearchStatus::ok);
        EXPECT_EQ(with_incumbent.objective, expected);
        EXPECT_LE(with_incumbent.stats.labels_created, o.stats.labels_created);
        // A label cap is an approximation whose reported bounds hold the optimum.
        options.incumbent = inf;
        for (const std::size_t cap : {std::size_t{1}, std::size_t{2}}) {
          options.max_labels_per_node = cap;
          const RobustSearchOutcome capped =
              robust_search(c.graph, 0, static_cast<NodeId>(c.n - 1), depart, c.costs, options);
          EXPECT_LE(capped.lower_bound, expected) << "cap " << cap;
          if (capped.status == SearchStatus::ok) {
            EXPECT_GE(capped.objective, expected) << "cap " << cap;
            EXPECT_EQ(objective_value(objective, c.weights, refly(c, capped, depart)), capped.objective);
          }
          if (capped.stats.labels_discarded == 0) {
            EXPECT_EQ(capped.status, SearchStatus::ok);
            EXPECT_EQ(capped.objective, expected);
          }
        }
        options.max_labels_per_node = 0;
        EXPECT_EQ(o.lower_bound, o.objective);  // exact: no gap
      }
    }
  }
  EXPECT_GT(routes, 100);  // the cases are not all without a route
}

// The same search outcome: route, objective, bound and label counts (not the flights).
void expect_same_labels(const RobustSearchOutcome& a, const RobustSearchOutcome& b) {
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.profiles, b.profiles);
  EXPECT_EQ(a.times, b.times);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  EXPECT_EQ(a.stats.labels_created, b.stats.labels_created);
  EXPECT_EQ(a.stats.labels_expanded, b.stats.labels_expanded);
  EXPECT_EQ(a.stats.labels_superseded, b.stats.labels_superseded);
  EXPECT_EQ(a.stats.labels_discarded, b.stats.labels_discarded);
  EXPECT_EQ(a.stats.candidates, b.stats.candidates);
  EXPECT_EQ(a.stats.pruned_by_bound, b.stats.pruned_by_bound);
  EXPECT_EQ(a.stats.dominated, b.stats.dominated);
}

TEST(RobustSearch, SpeculationOnTheNextLabelsChangesOnlyTheBatches) {
  const std::uint64_t seed = test_seed();
  SCOPED_TRACE("AUVPLAN_TEST_SEED=" + std::to_string(seed));
  std::mt19937_64 rng(seed + 1);
  int compared = 0;
  for (int trial = 0; trial < 150; ++trial) {
    RandomCase c = make_case(rng);
    std::vector<double> depart(c.K);
    for (std::size_t k = 0; k < c.K; ++k) depart[k] = 0.2 * static_cast<double>(k) + 0.1 * trial;
    for (const ScenarioObjective objective : {ScenarioObjective::worst, ScenarioObjective::expected}) {
      for (const std::size_t cap : {std::size_t{0}, std::size_t{1}, std::size_t{2}}) {
        RobustSearchOptions options;
        options.objective = objective;
        options.weights = c.weights;
        options.profiles = c.P;
        options.lower_bounds = c.bounds;
        options.max_labels_per_node = cap;
        const NodeId goal = static_cast<NodeId>(c.n - 1);
        const RobustSearchOutcome one = robust_search(c.graph, 0, goal, depart, c.costs, options);
        for (const std::size_t lookahead : {std::size_t{2}, std::size_t{5}}) {
          SCOPED_TRACE("trial " + std::to_string(trial) + " " + to_string(objective) + " cap " + std::to_string(cap) +
                       " lookahead " + std::to_string(lookahead));
          options.lookahead = lookahead;
          const RobustSearchOutcome o = robust_search(c.graph, 0, goal, depart, c.costs, options);
          expect_same_labels(o, one);
          if (o.stats.labels_expanded > 1) ++compared;
          // The speculated labels flown each on its own thread: the same
          // search, and the same batches and flights as round by round.
          c.costs.set_concurrent(true);
          const RobustSearchOutcome at_once = robust_search(c.graph, 0, goal, depart, c.costs, options);
          c.costs.set_concurrent(false);
          expect_same_labels(at_once, o);
          EXPECT_EQ(at_once.stats.batches, o.stats.batches);
          EXPECT_EQ(at_once.stats.evaluations, o.stats.evaluations);
        }
      }
    }
  }
  EXPECT_GT(compared, 300);  // most cases expand more than the start
}

// Calls check(case, options) on 150 random cases, for both objectives, caps
// 0 and 2 and lookaheads 1 and 3, with the A* bounds and no flight memory
// (the check sets what it compares); returns how many of the searches
// without the change expand more than the start.
template <class Check>
int for_random_searches(std::uint64_t stream, Check check) {
  const std::uint64_t seed = test_seed();
  SCOPED_TRACE("AUVPLAN_TEST_SEED=" + std::to_string(seed));
  std::mt19937_64 rng(seed + stream);
  int compared = 0;
  for (int trial = 0; trial < 150; ++trial) {
    RandomCase c = make_case(rng);
    std::vector<double> depart(c.K);
    for (std::size_t k = 0; k < c.K; ++k) depart[k] = 0.25 * static_cast<double>(k) + 0.1 * trial;
    for (const ScenarioObjective objective : {ScenarioObjective::worst, ScenarioObjective::expected}) {
      for (const std::size_t cap : {std::size_t{0}, std::size_t{2}}) {
        for (const std::size_t lookahead : {std::size_t{1}, std::size_t{3}}) {
          SCOPED_TRACE("trial " + std::to_string(trial) + " " + to_string(objective) + " cap " +
                       std::to_string(cap) + " lookahead " + std::to_string(lookahead));
          RobustSearchOptions options;
          options.objective = objective;
          options.weights = c.weights;
          options.profiles = c.P;
          options.lower_bounds = c.bounds;
          options.max_labels_per_node = cap;
          options.lookahead = lookahead;
          options.memory_after = 0;  // (what it remembers depends on what was flown)
          const auto search = [&](const RobustSearchOptions& o) {
            return robust_search(c.graph, 0, static_cast<NodeId>(c.n - 1), depart, c.costs, o);
          };
          if (check(c, options, search)) ++compared;
        }
      }
    }
  }
  return compared;
}

// Edge lower bounds skip hopeless flights and tighten cut-offs, never change
// the labels or the route: with and without them, with and without a cap and
// speculation, everything but the flights is the same, and the flights are
// no more.
TEST(RobustSearch, EdgeLowerBoundsChangeOnlyTheFlights) {
  int fewer = 0;
  const int compared = for_random_searches(2, [&](const RandomCase& c, RobustSearchOptions options, auto search) {
    const RobustSearchOutcome without = search(options);
    options.edge_lower_bounds = c.edge_bounds;
    const RobustSearchOutcome with = search(options);
    expect_same_labels(with, without);
    if (options.lookahead == 1) {
      // Round by round the pairs left are a subset (cut-offs no larger); a
      // speculation's re-flights under a cap are not ordered so.
      EXPECT_LE(with.stats.evaluations, without.stats.evaluations);
      if (with.stats.evaluations < without.stats.evaluations) ++fewer;
    }
    return without.stats.labels_expanded > 1;
  });
  EXPECT_GT(compared, 300);
  EXPECT_GT(fewer, 0);  // they do skip flights
}

// The flight memory skips pairs that FIFO shows late, never changes the
// labels or the route: with and without it, with and without a cap, bounds
// from the flights cut off and speculation, everything but the flights is the
// same, and round by round the flights it skips are exactly the ones saved.
TEST(RobustSearch, FlightMemoryChangesOnlyTheFlights) {
  std::uint64_t remembered = 0;
  const int compared = for_random_searches(3, [&](const RandomCase&, RobustSearchOptions options, auto search) {
    const RobustSearchOutcome without = search(options);
    EXPECT_EQ(without.stats.remembered, 0u);
    options.memory_after = 1;
    const RobustSearchOutcome with = search(options);
    expect_same_labels(with, without);
    if (options.lookahead == 1) {
      EXPECT_EQ(with.stats.evaluations + with.stats.remembered, without.stats.evaluations);
    }
    remembered += with.stats.remembered;
    return without.stats.labels_expanded > 1;
  });
  EXPECT_GT(compared, 300);
  EXPECT_GT(remembered, 100u);  // it does skip flights
}

// ---------------------------------------------------------------------------
// Missions: one scenario and identical scenarios are the plain planner.
// ---------------------------------------------------------------------------

Mission with_scenarios(Mission m, std::vector<CurrentConfig> currents, ScenarioObjective objective) {
  ScenarioSet set;
  set.objective = objective;
  for (std::size_t k = 0; k < currents.size(); ++k) {
    set.scenarios.push_back({"s" + std::to_string(k + 1), 1.0 / static_cast<double>(currents.size()), currents[k]});
  }
  m.scenarios = set;
  return m;
}

// Same legs, bit for bit; `one_time`: every scenario's arrival is the plain one too.
void expect_same_route(const PlanResult& plain, const PlanResult& robust, bool one_time = true) {
  ASSERT_EQ(plain.status, SearchStatus::ok);
  ASSERT_EQ(robust.status, SearchStatus::ok);
  ASSERT_EQ(plain.legs.size(), robust.legs.size());
  for (std::size_t i = 0; i < plain.legs.size(); ++i) {
    SCOPED_TRACE("leg " + std::to_string(i));
    EXPECT_EQ(plain.legs[i].from, robust.legs[i].from);
    EXPECT_EQ(plain.legs[i].to, robust.legs[i].to);
    EXPECT_EQ(plain.legs[i].profile, robust.legs[i].profile);
    EXPECT_EQ(plain.legs[i].depart, robust.legs[i].depart);
    EXPECT_EQ(plain.legs[i].arrive, robust.legs[i].arrive);
    EXPECT_EQ(plain.legs[i].heading_deg, robust.legs[i].heading_deg);
  }
  EXPECT_EQ(plain.arrival_time, robust.arrival_time);
  if (!one_time) return;
  for (const ScenarioTimes& t : robust.scenarios->scenarios) EXPECT_EQ(t.arrival_time, plain.arrival_time);
  EXPECT_EQ(robust.scenarios->value, plain.arrival_time);
}

TEST(ScenarioPlanner, OneScenarioIsThePlainPlannerBitForBit) {
  // The robust search is a graph search: compare with the graph route (no refinement).
  const Mission mission = without_refinement(read_mission(source_path("tests/data/paper-coarse.xml")));
  const PlanResult plain = Planner(mission).plan();
  for (const ScenarioObjective objective : {ScenarioObjective::worst, ScenarioObjective::expected}) {
    for (const SearchAlgorithm algorithm : {SearchAlgorithm::astar, SearchAlgorithm::dijkstra}) {
      SCOPED_TRACE(std::string(to_string(objective)) + " " + to_string(algorithm));
      Mission m = with_scenarios(mission, {mission.current}, objective);
      m.search.algorithm = algorithm;
      Mission single = mission;
      single.search.algorithm = algorithm;
      expect_same_route(Planner(single).plan(), ScenarioPlanner(m).plan());
    }
  }
  EXPECT_GT(plain.legs.size(), 3u);
}

TEST(ScenarioPlanner, IdenticalScenariosAreThePlainPlannerBitForBit) {
  // The robust search is a graph search: compare with the graph route (no refinement).
  const Mission mission = without_refinement(read_mission(source_path("tests/data/paper-coarse.xml")));
  const PlanResult plain = Planner(mission).plan();
  // Worst of three; the expected objective with two weights of 1/2 (exact in binary).
  expect_same_route(plain, ScenarioPlanner(with_scenarios(mission, {mission.current, mission.current, mission.current},
                                                          ScenarioObjective::worst))
                               .plan());
  expect_same_route(plain, ScenarioPlanner(with_scenarios(mission, {mission.current, mission.current},
                                                          ScenarioObjective::expected))
                               .plan());
  ScenarioRequest no_incumbent;
  no_incumbent.incumbent = false;
  expect_same_route(plain, ScenarioPlanner(with_scenarios(mission, {mission.current, mission.current, mission.current},
                                                          ScenarioObjective::worst))
                               .plan(no_incumbent));
}

// ---------------------------------------------------------------------------
// Three variants of the jet (tests/data/scenarios/paper-coarse-k3.xml).
// ---------------------------------------------------------------------------

class ThreeJets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The graph's robust route: these tests check the search.
    planner_ = new ScenarioPlanner(without_refinement(read_mission(source_path("tests/data/scenarios/paper-coarse-k3.xml"))));
    result_ = new PlanResult(planner_->plan());
  }
  static void TearDownTestSuite() {
    delete result_;
    delete planner_;
  }
  static ScenarioPlanner* planner_;
  static PlanResult* result_;
};
ScenarioPlanner* ThreeJets::planner_ = nullptr;
PlanResult* ThreeJets::result_ = nullptr;

TEST_F(ThreeJets, EachScenariosTimeIsTheCommittedRouteReflownThere) {
  const PlanResult& r = *result_;
  ASSERT_EQ(r.status, SearchStatus::ok);
  ASSERT_EQ(r.scenarios->scenarios.size(), 3u);
  const std::vector<Vec2> route = route_positions(r);
  std::vector<int> profiles;
  for (const Leg& leg : r.legs) profiles.push_back(leg.profile);
  double worst = -inf;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::vector<double> times = simulate_route(planner_->traverser(k), route, profiles, r.depart_time);
    EXPECT_EQ(times.back(), r.scenarios->scenarios[k].arrival_time) << r.scenarios->scenarios[k].name;
    worst = std::max(worst, times.back());
  }
  EXPECT_EQ(r.scenarios->value, worst);
  EXPECT_EQ(r.arrival_time, worst);  // the legs show the scenario that arrives last
  // The legs' times are that scenario's, leg by leg.
  std::size_t latest = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    if (r.scenarios->scenarios[k].name == r.scenarios->legs_scenario) latest = k;
  }
  const std::vector<double> times = simulate_route(planner_->traverser(latest), route, profiles, r.depart_time);
  for (std::size_t i = 0; i < r.legs.size(); ++i) EXPECT_EQ(r.legs[i].arrive, times[i + 1]);
}

TEST_F(ThreeJets, NoLaterInTheWorstCaseThanAnyScenariosOwnOptimumFlownInAll) {
  const PlanResult& r = *result_;
  ASSERT_EQ(r.status, SearchStatus::ok);
  for (std::size_t j = 0; j < 3; ++j) {
    const PlanResult own = planner_->scenario(j).plan();
    ASSERT_EQ(own.status, SearchStatus::ok);
    std::vector<int> profiles;
    for (const Leg& leg : own.legs) profiles.push_back(leg.profile);
    const PlanResult flown = planner_->evaluate(route_positions(own), profiles);
    EXPECT_LE(r.scenarios->value, flown.scenarios->value) << "own optimum of scenario " << j;
    // In its own scenario that route is at least as fast as the robust one.
    EXPECT_LE(own.arrival_time, r.scenarios->scenarios[j].arrival_time);
    EXPECT_EQ(flown.scenarios->scenarios[j].arrival_time, own.arrival_time);
  }
}

TEST_F(ThreeJets, EvaluatingTheRobustRouteWithItsProfilesReproducesItBitForBit) {
  const PlanResult& r = *result_;
  std::vector<int> profiles;
  for (const Leg& leg : r.legs) profiles.push_back(leg.profile);
  const PlanResult again = planner_->evaluate(route_positions(r), profiles);
  ASSERT_EQ(again.status, SearchStatus::ok);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(again.scenarios->scenarios[k].arrival_time, r.scenarios->scenarios[k].arrival_time);
  }
  // Without profiles, the best profiles for this route are chosen: no worse.
  const PlanResult chosen = planner_->evaluate(route_positions(r), {});
  ASSERT_EQ(chosen.status, SearchStatus::ok);
  EXPECT_LE(chosen.scenarios->value, r.scenarios->value);
}

TEST_F(ThreeJets, ThreadsExecutorIsBitIdenticalToSerial) {
  // Lookahead 1 asks for the very same flights; auto (speculation on the
  // next labels) and 7 fly more, the route and the labels the same.
  for (const int lookahead : {1, 0, 7}) {
    SCOPED_TRACE("lookahead " + std::to_string(lookahead));
    ExecutorConfig config;
    config.kind = ExecutorKind::threads;
    config.workers = 2;
    config.lookahead = lookahead;
    const std::unique_ptr<ScenarioExecutor> threads = make_scenario_executor(planner_->traversers(), config);
    ScenarioRequest request;
    request.executor = threads.get();
    const PlanResult t = planner_->plan(request);
    expect_same_route(*result_, t, false);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(t.scenarios->scenarios[k].arrival_time, result_->scenarios->scenarios[k].arrival_time);
    }
    EXPECT_EQ(t.scenarios->labels_created, result_->scenarios->labels_created);
    EXPECT_EQ(t.scenarios->labels_expanded, result_->scenarios->labels_expanded);
    if (lookahead == 1) {
      EXPECT_EQ(t.stats.profile_evaluations, result_->stats.profile_evaluations);
      EXPECT_EQ(t.stats.integration_steps, result_->stats.integration_steps);
    } else {
      EXPECT_LT(t.stats.dispatch_rounds, result_->stats.dispatch_rounds);
    }
  }
}

TEST(ScenarioPlanner, TheIncumbentChangesTheWorkNotTheRoute) {
  const ScenarioPlanner planner(without_refinement(read_mission(source_path("tests/data/scenarios/small-k3.xml"))));
  const PlanResult with = planner.plan();
  ScenarioRequest request;
  request.incumbent = false;
  const PlanResult without = planner.plan(request);
  ASSERT_EQ(with.status, SearchStatus::ok);
  expect_same_route(with, without, false);
  EXPECT_EQ(without.scenarios->value, with.scenarios->value);
  EXPECT_GE(without.scenarios->labels_created, with.scenarios->labels_created);
}

TEST(ScenarioPlanner, ALabelCapReportsBoundsThatHoldTheOptimum) {
  // The bounds hold routes on the grid (a refined route may undercut them).
  const ScenarioPlanner planner(without_refinement(read_mission(source_path("tests/data/scenarios/small-k3.xml"))));
  const PlanResult exact = planner.plan();
  ScenarioRequest request;
  request.max_labels_per_node = 2;
  const PlanResult capped = planner.plan(request);
  ASSERT_EQ(exact.status, SearchStatus::ok);
  EXPECT_EQ(exact.scenarios->lower_bound, exact.scenarios->value);
  EXPECT_EQ(capped.scenarios->label_cap, 2u);
  EXPECT_LE(capped.scenarios->lower_bound, exact.scenarios->value);
  if (capped.status == SearchStatus::ok) {
    EXPECT_GE(capped.scenarios->value, exact.scenarios->value);
  }
  EXPECT_GT(capped.scenarios->labels_discarded, 0u);
  // The incumbent plans the scenarios' own optima in turn until one can be
  // flown in all: here all three (the first two cannot be flown in theta-0).
  // No route on the grid arrives before a scenario's own optimum there, so
  // the reported bound is no lower than theirs (15.65; the least discarded
  // key alone was 7.26).
  double latest_own = 0.0;
  for (std::size_t k = 0; k < planner.scenario_count(); ++k) {
    const PlanResult own = planner.scenario(k).plan();
    ASSERT_EQ(own.status, SearchStatus::ok);
    latest_own = std::max(latest_own, own.arrival_time);
  }
  EXPECT_GE(capped.scenarios->lower_bound, latest_own);
}

// Regression: with 4 workers the incumbent plans the own optima four at a
// time, past the first that serves; the bound took those too (7.673 here
// against 7.191 serially). It takes what the serial order plans.
TEST(ScenarioPlanner, ALabelCapsBoundIsTheSameOnAnyExecutor) {
  const ScenarioPlanner planner(
      without_refinement(read_mission(source_path("tests/data/scenarios/coarse-k10-expected.xml"))));
  ScenarioRequest request;
  request.max_labels_per_node = 2;
  const PlanResult serial = planner.plan(request);
  ExecutorConfig config;
  config.kind = ExecutorKind::threads;
  config.workers = 4;
  const std::unique_ptr<ScenarioExecutor> threads = make_scenario_executor(planner.traversers(), config);
  request.executor = threads.get();
  const PlanResult parallel = planner.plan(request);
  ASSERT_EQ(serial.status, SearchStatus::ok);
  expect_same_route(serial, parallel, false);
  EXPECT_LT(serial.scenarios->lower_bound, serial.scenarios->value);  // a gap, so the bound shows
  EXPECT_EQ(parallel.scenarios->lower_bound, serial.scenarios->lower_bound);
}

TEST(ScenarioPlanner, ExpectedObjectiveIsNoWorseThanTheWorstCaseRouteOnAverage) {
  // A property of the exact search on the graph.
  Mission m = without_refinement(read_mission(source_path("tests/data/scenarios/small-k3.xml")));
  const PlanResult worst = ScenarioPlanner(m).plan();
  m.scenarios->objective = ScenarioObjective::expected;
  const ScenarioPlanner planner(m);
  const PlanResult expected = planner.plan();
  ASSERT_EQ(worst.status, SearchStatus::ok);
  ASSERT_EQ(expected.status, SearchStatus::ok);
  std::vector<int> profiles;
  for (const Leg& leg : worst.legs) profiles.push_back(leg.profile);
  const PlanResult worst_flown = planner.evaluate(route_positions(worst), profiles);
  EXPECT_LE(expected.scenarios->value, worst_flown.scenarios->value);
  double mean = 0.0;
  for (const ScenarioTimes& t : expected.scenarios->scenarios) mean += t.weight * t.arrival_time;
  EXPECT_EQ(mean, expected.scenarios->value);
}

TEST(ScenarioPlanner, NoRouteInOneScenarioIsNoRouteNamingIt) {
  const ScenarioPlanner planner(read_mission(source_path("tests/data/scenarios/no-route-scenario.xml")));
  const PlanResult r = planner.plan();
  EXPECT_EQ(r.status, SearchStatus::no_route);
  ASSERT_TRUE(r.scenarios.has_value());
  EXPECT_EQ(r.scenarios->no_route_scenario, "westward-gale");
  EXPECT_TRUE(r.legs.empty());
}

// ---------------------------------------------------------------------------
// Refinement of the robust route.
// ---------------------------------------------------------------------------

// Refined, the robust route is never worse than the graph's, for both
// objectives; its waypoints are free points of the region, each scenario's time
// is the route re-flown there on its committed profiles, and the route does not
// depend on the executor.
TEST(RobustRefine, NeverWorseThanTheGraphRouteAndEveryTimeIsAReflight) {
  for (const ScenarioObjective objective : {ScenarioObjective::worst, ScenarioObjective::expected}) {
    SCOPED_TRACE(to_string(objective));
    Mission m = read_mission(source_path("tests/data/scenarios/small-k3.xml"));
    m.scenarios->objective = objective;
    const ScenarioPlanner planner(m);
    ScenarioRequest graph_request;
    graph_request.refine = false;
    const PlanResult graph = planner.plan(graph_request);
    const PlanResult refined = planner.plan();
    ASSERT_EQ(graph.status, SearchStatus::ok);
    ASSERT_EQ(refined.status, SearchStatus::ok);
    EXPECT_LE(refined.scenarios->value, graph.scenarios->value);
    EXPECT_EQ(refined.graph_travel_time, graph.travel_time);
    EXPECT_EQ(graph.graph_travel_time, graph.travel_time);
    EXPECT_GT(refined.stats.refine_evaluations, 0u);
    EXPECT_EQ(graph.stats.refine_evaluations, 0u);
    // Off the grid: some waypoint is not a grid vertex.
    const std::vector<Vec2> points = route_positions(refined);
    bool off_grid = false;
    for (const Vec2 p : points) {
      EXPECT_TRUE(m.region.contains(p)) << p.x << "," << p.y;
      off_grid = off_grid || std::abs(p.x - std::round(p.x)) > 1e-9 || std::abs(p.y - std::round(p.y)) > 1e-9;
    }
    EXPECT_TRUE(off_grid);
    std::vector<int> profiles;
    for (const Leg& leg : refined.legs) profiles.push_back(leg.profile);
    std::vector<double> arrivals;
    for (std::size_t k = 0; k < planner.scenario_count(); ++k) {
      const std::vector<double> times = simulate_route(planner.traverser(k), points, profiles, refined.depart_time);
      EXPECT_EQ(times.back(), refined.scenarios->scenarios[k].arrival_time);
      arrivals.push_back(times.back());
    }
    EXPECT_EQ(objective_value(objective, planner.weights(), arrivals), refined.scenarios->value);
    // The threads executor runs the search; the refinement gives the same route.
    ExecutorConfig config;
    config.kind = ExecutorKind::threads;
    config.workers = 2;
    const std::unique_ptr<ScenarioExecutor> threads = make_scenario_executor(planner.traversers(), config);
    ScenarioRequest on_threads;
    on_threads.executor = threads.get();
    const PlanResult t = planner.plan(on_threads);
    EXPECT_EQ(route_positions(t), points);
    EXPECT_EQ(t.scenarios->value, refined.scenarios->value);
  }
}

// The mission's <search refine="off"> and the request's override.
TEST(RobustRefine, OffGivesTheGraphRoute) {
  Mission m = read_mission(source_path("tests/data/scenarios/small-k3.xml"));
  const PlanResult by_request = [&] {
    ScenarioRequest r;
    r.refine = false;
    return ScenarioPlanner(m).plan(r);
  }();
  const PlanResult by_mission = ScenarioPlanner(without_refinement(m)).plan();
  ASSERT_EQ(by_mission.status, SearchStatus::ok);
  EXPECT_EQ(route_positions(by_request), route_positions(by_mission));
  EXPECT_EQ(by_mission.travel_time, by_mission.graph_travel_time);
  // Graph routes turn at vertices of the unit grid.
  for (const Vec2 p : route_positions(by_mission)) {
    EXPECT_DOUBLE_EQ(p.x, std::round(p.x));
    EXPECT_DOUBLE_EQ(p.y, std::round(p.y));
  }
}

// ---------------------------------------------------------------------------
// The mission reader and the command line.
// ---------------------------------------------------------------------------

TEST(ScenarioMission, ReadsNamesWeightsAndTheObjective) {
  const Mission m = read_mission(source_path("examples/robust-meandering-jet.xml"));
  ASSERT_TRUE(m.scenarios.has_value());
  ASSERT_EQ(m.scenarios->scenarios.size(), 3u);
  double total = 0.0;
  for (const Scenario& s : m.scenarios->scenarios) total += s.weight;
  EXPECT_NEAR(total, 1.0, 1e-15);
  EXPECT_EQ(m.current.model, m.scenarios->scenarios.front().current.model);
}

struct BadScenarioCase {
  std::string file;
  std::vector<std::string> expected;
};

TEST(ScenarioMission, BadScenariosExitTwoNamingTheProblem) {
  const std::vector<BadScenarioCase> cases = {
      {"bad-one-child.xml", {"<scenarios objective=\"worst\">", "two or more <current>", "found 1"}},
      {"bad-unknown-objective.xml", {"<scenarios objective=\"best\">", "unknown objective", "worst expected"}},
      {"bad-negative-weight.xml", {"<current weight=\"-1\">", "must be > 0"}},
      {"bad-current-and-scenarios.xml", {"either <current> or <scenarios>"}},
  };
  for (const BadScenarioCase& c : cases) {
    SCOPED_TRACE(c.file);
    const TempDir dir;
    const CliRun r = run_cli({"plan", source_path("tests/data/scenarios/" + c.file), "--json", "-o", dir.file("r.xml")});
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(dir.entries().empty());
    for (const std::string& part : c.expected) EXPECT_TRUE(contains(r.err, part)) << r.err;
    EXPECT_TRUE(contains(r.err, c.file)) << r.err;
  }
}

TEST(ScenarioCli, PlanPrintsObjectiveAndScenariosAndEvaluateReproducesThem) {
  const TempDir dir;
  const std::string mission = source_path("tests/data/scenarios/small-k3.xml");
  const CliRun r = run_cli({"plan", mission, "--json", "-o", dir.file("robust.xml")});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["objective"]["kind"], "worst");
  ASSERT_EQ(j["scenarios"].size(), 3u);
  EXPECT_EQ(j["scenarios"][1]["name"], "omega-0.3");
  double worst = 0.0;
  for (const auto& s : j["scenarios"]) worst = std::max(worst, s["arrival_time"].get<double>());
  EXPECT_EQ(j["objective"]["value"].get<double>(), worst);
  EXPECT_TRUE(j["legs"][0].contains("profile"));

  // The result XML carries them too, and evaluate flies its committed profiles.
  const PlanResult read = read_result_xml(dir.file("robust.xml"));
  ASSERT_TRUE(read.scenarios.has_value());
  EXPECT_EQ(read.scenarios->value, worst);
  const CliRun e = run_cli({"evaluate", mission, dir.file("robust.xml"), "--json"});
  ASSERT_EQ(e.code, 0) << describe(e);
  const nlohmann::json ej = nlohmann::json::parse(e.out);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(ej["scenarios"][k]["arrival_time"], j["scenarios"][k]["arrival_time"]);
  const CliRun text = run_cli({"evaluate", mission, dir.file("robust.xml")});
  EXPECT_TRUE(contains(text.out, "scenario theta-0")) << text.out;

  // A scenario's own optimum, then flown in all three: no better in the worst case.
  const CliRun own = run_cli({"plan", mission, "--scenario", "paper", "--refine", "off", "-o", dir.file("paper.xml")});
  ASSERT_EQ(own.code, 0) << describe(own);
  const CliRun flown = run_cli({"evaluate", mission, dir.file("paper.xml"), "--json"});
  ASSERT_TRUE(flown.code == 0 || flown.code == 3) << describe(flown);
  const nlohmann::json fj = nlohmann::json::parse(flown.out);
  if (flown.code == 0) {
    EXPECT_LE(worst, fj["objective"]["value"].get<double>());
  }
}

TEST(ScenarioCli, DepartureWindowAndNoRouteAndRefusals) {
  const std::string mission = source_path("tests/data/scenarios/small-k3.xml");
  const CliRun w = run_cli({"plan", mission, "--json", "--depart-window", "0:1:0.5"});
  ASSERT_EQ(w.code, 0) << describe(w);
  const nlohmann::json j = nlohmann::json::parse(w.out);
  ASSERT_EQ(j["departure_sweep"].size(), 3u);
  double best = inf;
  for (const auto& c : j["departure_sweep"]) {
    if (c["status"] == "ok") best = std::min(best, c["travel_time"].get<double>());
  }
  EXPECT_EQ(j["objective"]["value"].get<double>() - j["depart_time"].get<double>(), best);

  const CliRun none = run_cli({"plan", source_path("tests/data/scenarios/no-route-scenario.xml"), "--json"});
  EXPECT_EQ(none.code, 3) << describe(none);
  EXPECT_EQ(nlohmann::json::parse(none.out)["no_route_scenario"], "westward-gale");
  const CliRun text = run_cli({"plan", source_path("tests/data/scenarios/no-route-scenario.xml")});
  EXPECT_TRUE(contains(text.out, "no route found in scenario 'westward-gale'")) << text.out;

  EXPECT_EQ(run_cli({"plan", mission, "--scenario", "nope"}).code, 2);
}

// ---------------------------------------------------------------------------
// Replanning (--from, --at, --previous) over scenarios.
// ---------------------------------------------------------------------------

// From another start and time, one scenario replans as the plain planner does,
// and K scenarios as the mission that starts there.
TEST(ScenarioReplan, FromAPointAtATimeIsTheMissionStartingThere) {
  const Mission mission = without_refinement(read_mission(source_path("tests/data/paper-coarse.xml")));
  PlanRequest plain_request;
  plain_request.start = Vec2{2.0, 0.4};
  plain_request.depart_time = 1.25;
  ScenarioRequest request;
  request.start = plain_request.start;
  request.depart_time = plain_request.depart_time;
  const PlanResult plain = Planner(mission).plan(plain_request);
  ASSERT_EQ(plain.status, SearchStatus::ok);
  EXPECT_EQ(plain.legs.front().from, *request.start);
  expect_same_route(plain, ScenarioPlanner(with_scenarios(mission, {mission.current}, ScenarioObjective::worst))
                               .plan(request));

  Mission three = without_refinement(read_mission(source_path("tests/data/scenarios/small-k3.xml")));
  request.start = Vec2{3.0, 1.0};
  const PlanResult replanned = ScenarioPlanner(three).plan(request);
  three.start = *request.start;
  three.start_time = *request.depart_time;
  const PlanResult moved = ScenarioPlanner(three).plan();
  expect_same_route(moved, replanned, false);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(replanned.scenarios->scenarios[k].arrival_time, moved.scenarios->scenarios[k].arrival_time);
  }
  EXPECT_EQ(replanned.legs.front().from, *request.start);
  EXPECT_EQ(replanned.depart_time, 1.25);
}

// The rest of the route being flown is a starting route of the refinement:
// the new route's objective is no worse than flying on along it.
TEST(ScenarioReplan, NeverWorseThanFlyingOnAlongThePreviousRoute) {
  const ScenarioPlanner planner(read_mission(source_path("tests/data/scenarios/small-k3.xml")));
  const PlanResult first = planner.plan();
  ASSERT_EQ(first.status, SearchStatus::ok);
  const std::vector<Vec2> route = route_positions(first);
  ASSERT_GT(route.size(), 3u);
  // Replan at the second waypoint, when the latest scenario reaches it.
  ScenarioRequest request;
  request.start = route[1];
  request.depart_time = first.legs[0].arrive;
  const std::vector<Vec2> rest(route.begin() + 1, route.end());
  request.routes.push_back(rest);
  const PlanResult replanned = planner.plan(request);
  ASSERT_EQ(replanned.status, SearchStatus::ok);
  EvaluateOptions eo;
  eo.depart_time = request.depart_time;
  const PlanResult flown_on = planner.evaluate(rest, {}, eo);
  ASSERT_EQ(flown_on.status, SearchStatus::ok);
  EXPECT_LE(replanned.scenarios->value, flown_on.scenarios->value);
  EXPECT_EQ(route_positions(replanned).front(), route[1]);
  // Every scenario's time is the new route re-flown there.
  std::vector<int> profiles;
  for (const Leg& leg : replanned.legs) profiles.push_back(leg.profile);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::vector<double> t =
        simulate_route(planner.traverser(k), route_positions(replanned), profiles, *request.depart_time);
    EXPECT_EQ(t.back(), replanned.scenarios->scenarios[k].arrival_time);
  }
  // On three threads, the same route and times bit for bit.
  ExecutorConfig config;
  config.kind = ExecutorKind::threads;
  config.workers = 3;
  const std::unique_ptr<ScenarioExecutor> threads = make_scenario_executor(planner.traversers(), config);
  ScenarioRequest on_threads = request;
  on_threads.executor = threads.get();
  const PlanResult t = planner.plan(on_threads);
  expect_same_route(replanned, t, false);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(t.scenarios->scenarios[k].arrival_time, replanned.scenarios->scenarios[k].arrival_time);
  }
  // The same labels (speculation on the next labels flies more profiles).
  EXPECT_EQ(t.scenarios->labels_created, replanned.scenarios->labels_created);
  EXPECT_EQ(t.scenarios->labels_expanded, replanned.scenarios->labels_expanded);
  // A start on land in one scenario (here: outside every field's data) is bad input.
  ScenarioRequest outside;
  outside.start = Vec2{30.0, 0.0};
  EXPECT_THROW((void)planner.plan(outside), InputError);
}

TEST(ScenarioCli, ReplansFromAPointWithThePreviousRoute) {
  const TempDir dir;
  const std::string mission = source_path("tests/data/scenarios/small-k3.xml");
  const CliRun first = run_cli({"plan", mission, "-q", "-o", dir.file("robust.xml")});
  ASSERT_EQ(first.code, 0) << describe(first);
  const CliRun r = run_cli({"plan", mission, "--json", "--from", "3,1", "--at", "1.5", "--previous",
                            dir.file("robust.xml")});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["depart_time"].get<double>(), 1.5);
  EXPECT_EQ(j["legs"][0]["from"][0].get<double>(), 3.0);
  EXPECT_EQ(j["legs"][0]["from"][1].get<double>(), 1.0);
  ASSERT_TRUE(j.contains("previous_travel_time")) << r.out;
  if (!j["previous_travel_time"].is_null()) {
    EXPECT_LE(j["objective"]["value"].get<double>() - 1.5, j["previous_travel_time"].get<double>());
  }
  const CliRun text = run_cli({"plan", mission, "--from", "3,1", "--at", "1.5", "--previous", dir.file("robust.xml")});
  ASSERT_EQ(text.code, 0) << describe(text);
  EXPECT_TRUE(contains(text.out, "previous route:")) << text.out;
  EXPECT_EQ(run_cli({"plan", mission, "--from", "30,0"}).code, 2);
}

// ---------------------------------------------------------------------------
// One record of a forecast as a steady field (<current model="netcdf" record>).
// ---------------------------------------------------------------------------

TEST(SteadyRecord, OneRecordIsSteadyAndRecordsDiffer) {
  Mission m = read_mission(source_path("examples/robust-nordic-days.xml"));
  ASSERT_TRUE(m.scenarios.has_value());
  ASSERT_EQ(m.scenarios->scenarios.size(), 3u);
  std::vector<Vec2> samples;
  for (std::size_t k = 0; k < 3; ++k) {
    const Planner p(scenario_mission(m, k));
    const Vec2 mid = 0.5 * (m.start + m.goal);
    const Vec2 now = p.field().band_mean(mid.x, mid.y, 0.0, 50.0, 0.0);
    const Vec2 later = p.field().band_mean(mid.x, mid.y, 0.0, 50.0, 2.0 * 86400.0);
    EXPECT_EQ(now, later) << "record " << k << " is steady";
    samples.push_back(now);
  }
  EXPECT_FALSE(samples[0] == samples[1]);
  EXPECT_FALSE(samples[1] == samples[2]);
  m.scenarios->scenarios[2].current.record = 3;  // the file has records 0..2
  EXPECT_THROW(ScenarioPlanner{m}, InputError);
}

}  // namespace
