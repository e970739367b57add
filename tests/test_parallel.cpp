// Executors (serial, threads) and levels: identical results, the paper's round
// counts, the work split, worker failures, and the departure sweep. MPI runs are
// in test_mpi.cpp (they need mpirun).
#include <cmath>
#include <random>
#include <limits>
#include <map>
#include <set>
#include <thread>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "auvplan/auvplan.hpp"
#include "parallel/chunked_executor.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;
using auvplan::testing::source_path;
using auvplan::testing::test_seed;

// The graph search across executors (tests/test_refine.cpp: the refinement's).
Mission paper_mission() {
  Mission m = read_mission(source_path("examples/paper-meandering-jet.xml"));
  m.search.refine = false;
  return m;
}

// A random jet mission small enough to plan many times.
Mission random_mission(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Mission m = paper_mission();
  m.region = {0.0, 4.0 + 4.0 * unit(rng), -2.0 - 2.0 * unit(rng), 2.0 + 2.0 * unit(rng)};
  m.grid.spacing = 0.3 + 0.3 * unit(rng);
  m.grid.sectors = 1 + static_cast<int>(rng() % 4);
  m.start = {m.region.x_min + 0.1 * unit(rng), 0.5 * (unit(rng) - 0.5)};
  m.goal = {m.region.x_max - 0.1 * unit(rng), 0.5 * (unit(rng) - 0.5)};
  m.start_time = 10.0 * unit(rng);
  m.vehicle.speed = 0.4 + 0.6 * unit(rng);
  m.current.parameters = {{"W0", unit(rng)}, {"B0", 0.8 + unit(rng)}};
  return m;
}

// The same route, bit for bit: every executor, level, worker count and lookahead.
void expect_same_route(const PlanResult& a, const PlanResult& b) {
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.legs.size(), b.legs.size());
  EXPECT_EQ(a.arrival_time, b.arrival_time);  // bit-identical, not merely close
  for (std::size_t i = 0; i < a.legs.size(); ++i) {
    EXPECT_EQ(a.legs[i].from, b.legs[i].from) << "leg " << i;
    EXPECT_EQ(a.legs[i].to, b.legs[i].to) << "leg " << i;
    EXPECT_EQ(a.legs[i].depart, b.legs[i].depart) << "leg " << i;
    EXPECT_EQ(a.legs[i].arrive, b.legs[i].arrive) << "leg " << i;
    EXPECT_EQ(a.legs[i].profile, b.legs[i].profile) << "leg " << i;
  }
  EXPECT_EQ(a.stats.nodes_expanded, b.stats.nodes_expanded);
}

// The same route and the same work: runs with the same lookahead.
void expect_identical(const PlanResult& a, const PlanResult& b) {
  expect_same_route(a, b);
  ASSERT_EQ(a.stats.lookahead, b.stats.lookahead);
  ASSERT_EQ(a.stats.lookahead_mode, b.stats.lookahead_mode);
  EXPECT_EQ(a.stats.lookahead_hits, b.stats.lookahead_hits);
  EXPECT_EQ(a.stats.edges_evaluated, b.stats.edges_evaluated);
  EXPECT_EQ(a.stats.profile_evaluations, b.stats.profile_evaluations);
  EXPECT_EQ(a.stats.integration_steps, b.stats.integration_steps);
  EXPECT_EQ(a.stats.deferred_edges, b.stats.deferred_edges);  // decided by the search alone
  EXPECT_EQ(a.stats.recosted_edges, b.stats.recosted_edges);
}

PlanResult plan_with(const Planner& planner, ExecutorKind kind, ParallelLevel level, int workers,
                     int lookahead = 0) {
  ExecutorConfig config;
  config.kind = kind;
  config.level = level;
  config.workers = workers;
  config.lookahead = lookahead;
  auto executor = make_local_executor(planner.traverser(), config);
  PlanRequest request;
  request.executor = executor.get();
  return planner.plan(request);
}

// Checks `r` against serial runs: the route of the plain search, and the work
// of the serial search with the same lookahead (`serial_by_lookahead` caches them).
void expect_matches_serial(const Planner& planner, std::map<int, PlanResult>& serial_by_lookahead,
                           const PlanResult& r) {
  const auto serial_at = [&](int lookahead) -> const PlanResult& {
    auto it = serial_by_lookahead.find(lookahead);
    if (it == serial_by_lookahead.end()) {
      it = serial_by_lookahead
               .emplace(lookahead, plan_with(planner, ExecutorKind::serial, ParallelLevel::expansion, 1, lookahead))
               .first;
    }
    return it->second;
  };
  expect_same_route(serial_at(1), r);
  expect_identical(serial_at(r.stats.lookahead), r);
}

TEST(WorkSplitter, ProfilesLevelDealsOneProfilePerWorkerPerRound) {
  for (std::uint32_t workers : {1u, 2u, 3u, 6u, 7u, 19u, 20u, 47u}) {
    const std::uint32_t rounds = parallel::WorkSplitter::rounds_per_edge(20, workers);
    EXPECT_EQ(rounds, (20 + workers - 1) / workers);
    std::set<std::uint32_t> seen;
    std::vector<parallel::ProfileChunk> chunks;
    for (std::uint32_t r = 0; r < rounds; ++r) {
      parallel::WorkSplitter::profile_round(4, r, 20, workers, chunks);
      EXPECT_LE(chunks.size(), workers);
      for (const auto& c : chunks) {
        EXPECT_EQ(c.edge, 4u);
        EXPECT_EQ(c.count, 1u);
        EXPECT_TRUE(seen.insert(c.first).second) << "profile dealt twice";
      }
    }
    EXPECT_EQ(seen.size(), 20u) << "workers " << workers;
  }
  // The paper's example: 7 workers need 3 rounds, the last with 6 profiles.
  std::vector<parallel::ProfileChunk> last;
  parallel::WorkSplitter::profile_round(0, 2, 20, 7, last);
  EXPECT_EQ(last.size(), 6u);
}

TEST(WorkSplitter, ExpansionChunksCoverEveryTaskOnceLargestFirst) {
  std::mt19937_64 rng(test_seed());
  SCOPED_TRACE("seed " + std::to_string(test_seed()));
  for (int trial = 0; trial < 50; ++trial) {
    const std::uint32_t edges = 1 + static_cast<std::uint32_t>(rng() % 40);
    const std::uint32_t profiles = 1 + static_cast<std::uint32_t>(rng() % 30);
    const std::uint32_t workers = 1 + static_cast<std::uint32_t>(rng() % 16);
    std::vector<int> steps(edges);
    for (int& s : steps) s = 4 + static_cast<int>(rng() % 50);
    std::vector<parallel::ProfileChunk> chunks;
    parallel::WorkSplitter::expansion_chunks(steps, profiles, workers, chunks);
    std::vector<int> covered(static_cast<std::size_t>(edges) * profiles, 0);
    long previous_cost = std::numeric_limits<long>::max();
    for (const auto& c : chunks) {
      ASSERT_LT(c.edge, edges);
      ASSERT_LE(c.first + c.count, profiles);
      for (std::uint32_t p = c.first; p < c.first + c.count; ++p) ++covered[c.edge * profiles + p];
      const long cost = static_cast<long>(steps[c.edge]) * c.count;
      EXPECT_LE(cost, previous_cost);
      previous_cost = cost;
    }
    for (int n : covered) EXPECT_EQ(n, 1);
    EXPECT_GE(chunks.size(), std::min<std::size_t>(4u * workers, static_cast<std::size_t>(edges) * profiles));
  }
}

// The MPI master deals a batch in bundles by estimated cost: consecutive
// chunks, every chunk in exactly one bundle, at least the minimum count, and
// each bundle stops where the next chunk would overshoot the target by more
// than half of itself (checked against a brute-force reading of the rule).
TEST(WorkSplitter, BundlesByCostCoverTheChunksInOrderWithinTheTarget) {
  std::mt19937_64 rng(test_seed());
  SCOPED_TRACE("seed " + std::to_string(test_seed()));
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint32_t edges = 1 + static_cast<std::uint32_t>(rng() % 40);
    const std::uint32_t profiles = 1 + static_cast<std::uint32_t>(rng() % 30);
    const std::uint32_t workers = 1 + static_cast<std::uint32_t>(rng() % 8);
    std::vector<int> steps(edges);
    for (int& s : steps) s = static_cast<int>(rng() % 60);  // 0 counts as 1
    std::vector<parallel::ProfileChunk> chunks;
    parallel::WorkSplitter::expansion_chunks(steps, profiles, workers, chunks);
    double total = 0.0;
    for (const auto& c : chunks) total += static_cast<double>(std::max(1, steps[c.edge])) * c.count;
    const std::size_t min_chunks = 1 + rng() % 3;
    const double target = total / static_cast<double>(1 + rng() % 8);
    std::size_t first = 0;
    std::size_t bundles = 0;
    while (first < chunks.size()) {
      const std::size_t end = parallel::WorkSplitter::bundle_end(steps, chunks, first, min_chunks, target);
      ASSERT_GT(end, first);
      ASSERT_LE(end, chunks.size());
      ASSERT_TRUE(end - first >= min_chunks || end == chunks.size());
      double cost = 0.0;
      for (std::size_t i = first; i < end; ++i) {
        EXPECT_EQ(parallel::WorkSplitter::chunk_cost(steps, chunks[i]),
                  static_cast<double>(std::max(1, steps[chunks[i].edge])) * chunks[i].count);
        cost += parallel::WorkSplitter::chunk_cost(steps, chunks[i]);
      }
      if (end - first > min_chunks) {  // grown past the minimum: the last one fitted by half
        const double last = parallel::WorkSplitter::chunk_cost(steps, chunks[end - 1]);
        EXPECT_LE(cost - 0.5 * last, target);
      }
      if (end < chunks.size() && end - first >= min_chunks) {  // the next would not have fitted
        EXPECT_GT(cost + 0.5 * parallel::WorkSplitter::chunk_cost(steps, chunks[end]), target);
      }
      first = end;
      ++bundles;
    }
    // A target of total / k gives about k bundles (each at least half a chunk short of it).
    EXPECT_GE(bundles, 1u);
    EXPECT_LE(bundles, chunks.size());
  }
}

TEST(Executors, EveryLevelAndWorkerCountMatchesSerialOnThePaperMission) {
  const Planner planner(paper_mission());
  std::map<int, PlanResult> serial;
  const PlanResult plain = planner.plan();
  ASSERT_EQ(plain.status, SearchStatus::ok);
  EXPECT_EQ(plain.stats.lookahead, 1);
  EXPECT_EQ(plain.stats.lookahead_hits, 0u);
  for (ParallelLevel level : {ParallelLevel::profiles, ParallelLevel::expansion}) {
    expect_identical(plain, plan_with(planner, ExecutorKind::serial, level, 1));
    for (int workers : {1, 2, 3}) {
      for (int lookahead : {0, 1, 3}) {
        SCOPED_TRACE(std::string(to_string(level)) + " x " + std::to_string(workers) + ", lookahead " +
                     std::to_string(lookahead));
        const PlanResult threads = plan_with(planner, ExecutorKind::threads, level, workers, lookahead);
        expect_matches_serial(planner, serial, threads);
        EXPECT_EQ(threads.stats.executor, "threads");
        EXPECT_EQ(threads.stats.workers, workers);
        const int expected_lookahead =
            lookahead > 0 ? lookahead : (level == ParallelLevel::expansion ? default_parallel_lookahead : 1);
        EXPECT_EQ(threads.stats.lookahead, expected_lookahead);
        if (expected_lookahead > 1) {
          EXPECT_GT(threads.stats.lookahead_hits, 0u);
        }
      }
    }
  }
}

TEST(Executors, ThreadsMatchSerialOnRandomMissions) {
  std::mt19937_64 rng(test_seed());
  SCOPED_TRACE("seed " + std::to_string(test_seed()));
  for (int trial = 0; trial < 8; ++trial) {
    const Planner planner(random_mission(rng));
    std::map<int, PlanResult> serial;
    for (ParallelLevel level : {ParallelLevel::profiles, ParallelLevel::expansion}) {
      const int lookahead = trial % 4 == 3 ? 8 : 0;
      expect_matches_serial(planner, serial, plan_with(planner, ExecutorKind::threads, level, 1 + trial % 3, lookahead));
    }
  }
}

// The window mode on a synchronous executor: the same route, and the same
// work on threads as serial; auto picks the batch for local executors.
TEST(Executors, WindowLookaheadMatchesSerialOnThreads) {
  const Planner planner(paper_mission());
  const PlanResult plain = planner.plan();
  const auto window = [&](ExecutorKind kind, int workers, int lookahead) {
    ExecutorConfig config;
    config.kind = kind;
    config.workers = workers;
    config.lookahead = lookahead;
    config.lookahead_mode = LookaheadMode::window;
    auto executor = make_local_executor(planner.traverser(), config);
    PlanRequest request;
    request.executor = executor.get();
    return planner.plan(request);
  };
  for (int lookahead : {1, 4, 8}) {
    SCOPED_TRACE("lookahead " + std::to_string(lookahead));
    const PlanResult serial = window(ExecutorKind::serial, 1, lookahead);
    EXPECT_EQ(serial.stats.lookahead_mode, "window");
    expect_same_route(plain, serial);
    for (int workers : {2, 3}) expect_identical(serial, window(ExecutorKind::threads, workers, lookahead));
    if (lookahead > 1) {
      EXPECT_GT(serial.stats.lookahead_hits, 0u);
    }
  }
  EXPECT_EQ(plan_with(planner, ExecutorKind::threads, ParallelLevel::expansion, 2).stats.lookahead_mode, "batch");
}

TEST(Executors, ProfilesLevelNeedsCeilPOverWRoundsPerEdge) {
  const Planner planner(paper_mission());
  const std::uint64_t profiles = planner.profiles().size();
  ASSERT_EQ(profiles, 20u);
  for (int workers : {1, 2, 3, 6, 7, 11, 20, 21}) {
    const PlanResult r = plan_with(planner, ExecutorKind::threads, ParallelLevel::profiles, workers);
    const std::uint64_t per_edge = (profiles + workers - 1) / static_cast<std::uint64_t>(workers);
    EXPECT_EQ(r.stats.dispatch_rounds, r.stats.edges_evaluated * per_edge) << workers << " workers";
  }
}

TEST(Executors, ExpansionLevelNeedsOneRoundPerExpandedNode) {
  const Planner planner(paper_mission());
  const PlanResult r = plan_with(planner, ExecutorKind::threads, ParallelLevel::expansion, 2, 1);
  EXPECT_LE(r.stats.dispatch_rounds, r.stats.nodes_expanded);
  EXPECT_GT(r.stats.dispatch_rounds, r.stats.nodes_expanded / 2);
  EXPECT_LT(r.stats.dispatch_rounds * 10, plan_with(planner, ExecutorKind::threads, ParallelLevel::profiles, 2)
                                                 .stats.dispatch_rounds);
}

TEST(Executors, LookaheadServesMostExpansionsFromEarlierBatches) {
  const Planner planner(paper_mission());
  const PlanResult one = plan_with(planner, ExecutorKind::threads, ParallelLevel::expansion, 2, 1);
  const PlanResult four = plan_with(planner, ExecutorKind::threads, ParallelLevel::expansion, 2, 4);
  expect_same_route(one, four);
  // Every expansion is a hit or a batch of its own (or has no open edge).
  EXPECT_LE(four.stats.dispatch_rounds + four.stats.lookahead_hits, four.stats.nodes_expanded);
  EXPECT_GT(four.stats.lookahead_hits, four.stats.nodes_expanded / 2);
  EXPECT_LT(four.stats.dispatch_rounds * 2, one.stats.dispatch_rounds);
  // Speculation can only add work, and a wasted edge is costed at most once per batch.
  EXPECT_GE(four.stats.edges_evaluated, one.stats.edges_evaluated);
  EXPECT_LT(four.stats.edges_evaluated, 2 * one.stats.edges_evaluated);
}

TEST(Executors, AFailingWorkerThreadEndsThePlanWithAWorkerError) {
  const Planner planner(paper_mission());
  ExecutorConfig config;
  config.kind = ExecutorKind::threads;
  config.workers = 2;
  config.fault = parse_fault_injection("throw:50");
  auto executor = make_local_executor(planner.traverser(), config);
  PlanRequest request;
  request.executor = executor.get();
  try {
    (void)planner.plan(request);
    FAIL() << "the injected fault did not surface";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::worker_failed);
    EXPECT_NE(std::string(e.what()).find("injected fault"), std::string::npos) << e.what();
  }
}

TEST(Executors, ThreadsRejectFaultsTheyCannotRecoverFrom) {
  const Planner planner(paper_mission());
  ExecutorConfig config;
  config.kind = ExecutorKind::threads;
  config.fault = parse_fault_injection("hang:3");
  EXPECT_THROW((void)make_local_executor(planner.traverser(), config), InputError);
  config.fault = parse_fault_injection("slow:3");  // MPI's worker rank 1 only
  EXPECT_EQ(config.fault.kind, FaultInjection::Kind::slow);
  EXPECT_EQ(config.fault.after_tasks, 3u);
  EXPECT_THROW((void)make_local_executor(planner.traverser(), config), InputError);
}

TEST(DepartureSweep, ThreadsFindTheLeastTravelTimeAndMatchSerialPlans) {
  Mission m = paper_mission();
  m.grid.spacing = 0.8;  // a coarse grid keeps the sweep quick
  const Planner planner(m);
  const std::vector<double> departures = departure_times(parse_departure_window("0:6:1.5"));
  ASSERT_EQ(departures, (std::vector<double>{0.0, 1.5, 3.0, 4.5, 6.0}));
  PlanResult best;
  const auto candidates = sweep_departures_threads(planner, PlanRequest{}, departures, 2, best);
  ASSERT_EQ(candidates.size(), departures.size());
  double least = infeasible_time;
  for (std::size_t i = 0; i < departures.size(); ++i) {
    PlanRequest request;
    request.depart_time = departures[i];
    const PlanResult serial = planner.plan(request);
    EXPECT_EQ(candidates[i].depart, departures[i]);
    EXPECT_EQ(candidates[i].travel_time, serial.travel_time);
    least = std::min(least, serial.travel_time);
  }
  EXPECT_EQ(best.travel_time, least);
  EXPECT_EQ(candidates[static_cast<std::size_t>(best_departure(candidates))].depart, best.depart_time);
}

TEST(DepartureSweep, TiesGoToTheEarliestDepartureAndNoRouteIsSkipped) {
  const std::vector<DepartureCandidate> c = {{0.0, SearchStatus::no_route, infeasible_time},
                                             {1.0, SearchStatus::ok, 5.0},
                                             {2.0, SearchStatus::ok, 5.0},
                                             {3.0, SearchStatus::ok, 6.0}};
  EXPECT_EQ(best_departure(c), 1);
  EXPECT_EQ(best_departure(std::span(c).first(1)), -1);
}

TEST(DepartureSweep, BadWindowsAreInputErrors) {
  for (const char* text : {"", "1:2", "a:b:c", "2:1:1", "0:1:0", "0:1:-1", "0:1e9:1e-3", "0:1:1x"}) {
    EXPECT_THROW((void)parse_departure_window(text), InputError) << text;
  }
}

TEST(ExecutorOptions, ParseAndReject) {
  EXPECT_EQ(parse_idle_policy("busy").kind, IdlePolicy::Kind::busy);
  EXPECT_EQ(parse_idle_policy("sleep:100").sleep_ms, 100.0);
  EXPECT_EQ(parse_idle_policy("sleep:0.5").sleep_ms, 0.5);
  for (const char* bad : {"sleep", "sleep:", "sleep:0", "sleep:-3", "sleep:x", "nap:3"}) {
    EXPECT_THROW((void)parse_idle_policy(bad), InputError) << bad;
  }
  EXPECT_EQ(parse_fault_injection("exit:4").after_tasks, 4u);
  for (const char* bad : {"throw", "throw:0", "throw:1.5", "boom:3"}) {
    EXPECT_THROW((void)parse_fault_injection(bad), InputError) << bad;
  }
  EXPECT_EQ(parse_parallel_level("missions"), ParallelLevel::missions);
  EXPECT_THROW((void)parse_parallel_level("edges"), InputError);
  EXPECT_EQ(parse_executor_kind("hybrid"), ExecutorKind::hybrid);
  EXPECT_THROW((void)parse_executor_kind("gpu"), InputError);
}

// Torture: many concurrent searches, each with its own threads executor, over
// one shared planner (the immutable index), must all agree with serial.
TEST(ExecutorTorture, ConcurrentSearchesShareOnePlanner) {
  Mission m = paper_mission();
  m.grid.spacing = 0.8;
  const Planner planner(m);
  std::vector<PlanResult> results(6);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i) {
    threads.emplace_back([&, i] {
      results[i] = plan_with(planner, ExecutorKind::threads,
                             i % 2 ? ParallelLevel::profiles : ParallelLevel::expansion, 1 + static_cast<int>(i % 3));
    });
  }
  for (auto& t : threads) t.join();
  std::map<int, PlanResult> by_lookahead;
  for (const auto& r : results) expect_matches_serial(planner, by_lookahead, r);
}

}  // namespace
