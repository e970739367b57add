// The MPI executor under mpirun (oversubscribed, as root where needed): the same
// routes as serial, bit for bit, at every level and rank count; the paper's
// round counts; worker failures that end the run cleanly; MPI-NOOP.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using auvplan::testing::CliRun;
using auvplan::testing::contains;
using auvplan::testing::describe;
using auvplan::testing::quote;
using auvplan::testing::run_cli;
using auvplan::testing::run_command;
using auvplan::testing::source_path;
using auvplan::testing::TempDir;

const std::string mission = source_path("tests/data/paper-coarse.xml");

class Mpi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
    available_ = std::system("mpirun --version >/dev/null 2>&1") == 0;
  }
  void SetUp() override {
    if (!available_) GTEST_SKIP() << "mpirun is not installed";
  }
  static CliRun mpirun(int ranks, const std::vector<std::string>& args) {
    return run_command("timeout 300 mpirun --oversubscribe --bind-to none -np " + std::to_string(ranks) + " " +
                           quote(AUVPLAN_CLI_PATH),
                       args);
  }
  static nlohmann::json serial_json(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"plan", mission, "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 0) << describe(r);
    return nlohmann::json::parse(r.out);
  }
  static inline bool available_ = false;
};

// Legs hold every time and profile; JSON numbers round-trip doubles exactly.
void expect_same_route(const nlohmann::json& expected, const nlohmann::json& actual) {
  EXPECT_EQ(actual.at("status"), expected.at("status"));
  EXPECT_EQ(actual.at("arrival_time"), expected.at("arrival_time"));
  EXPECT_EQ(actual.at("legs"), expected.at("legs"));
  EXPECT_EQ(actual.at("stats").at("nodes_expanded"), expected.at("stats").at("nodes_expanded"));
}

// The work done depends on the lookahead and its mode alone, not on who did it
// or when their answers came.
void expect_same_work(const nlohmann::json& expected, const nlohmann::json& actual) {
  for (const char* key : {"lookahead", "lookahead_mode", "lookahead_hits", "edges_evaluated", "profile_evaluations",
                          "integration_steps", "deferred_edges", "recosted_edges"}) {
    EXPECT_EQ(actual.at("stats").at(key), expected.at("stats").at(key)) << key;
  }
}

// A run that must succeed with the route and the work of `serial`.
void expect_same_plan(const nlohmann::json& serial, const CliRun& r) {
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  expect_same_route(serial, j);
  expect_same_work(serial, j);
}

TEST_F(Mpi, EveryLevelAndRankCountGivesTheSerialRouteBitForBit) {
  const nlohmann::json serial = serial_json();
  const nlohmann::json serial_window = serial_json({"--lookahead", "4", "--lookahead-mode", "window"});
  expect_same_route(serial, serial_window);
  for (const char* level : {"profiles", "expansion"}) {
    for (int ranks : {2, 3, 4}) {
      SCOPED_TRACE(std::string(level) + " on " + std::to_string(ranks) + " ranks");
      const CliRun r = mpirun(ranks, {"plan", mission, "--json", "--executor", "mpi", "--level", level});
      ASSERT_EQ(r.code, 0) << describe(r);
      const nlohmann::json j = nlohmann::json::parse(r.out);
      expect_same_route(serial, j);
      // Auto lookahead: a window of 4 at the expansion level, 1 (the paper's
      // batches) at the profiles level.
      expect_same_work(std::string(level) == "expansion" ? serial_window : serial, j);
      EXPECT_EQ(j.at("stats").at("executor"), "mpi");
      EXPECT_EQ(j.at("stats").at("level"), level);
      EXPECT_EQ(j.at("stats").at("workers"), ranks - 1);
      EXPECT_GT(j.at("stats").at("cpu_seconds").get<double>(), 0.0);
    }
  }
}

TEST_F(Mpi, ProfilesLevelNeedsCeilPOverWRoundsPerEdge) {
  for (int ranks : {2, 3, 4}) {
    const CliRun r = mpirun(ranks, {"plan", mission, "--json", "--executor", "mpi", "--level", "profiles"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const auto workers = static_cast<std::uint64_t>(ranks - 1);
    const std::uint64_t per_edge = (20 + workers - 1) / workers;
    EXPECT_EQ(j.at("stats").at("dispatch_rounds").get<std::uint64_t>(),
              j.at("stats").at("edges_evaluated").get<std::uint64_t>() * per_edge);
  }
  // Hybrid: every worker thread takes a profile, so 1 rank x 3 threads needs ceil(20/3).
  const CliRun r = mpirun(2, {"plan", mission, "--json", "--executor", "hybrid", "--threads", "3", "--level",
                              "profiles"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("stats").at("dispatch_rounds").get<std::uint64_t>(),
            j.at("stats").at("edges_evaluated").get<std::uint64_t>() * 7u);
  expect_same_plan(serial_json(), r);
}

TEST_F(Mpi, BatchLookaheadGivesTheSerialBatchWork) {
  const nlohmann::json serial = serial_json({"--lookahead", "4"});
  EXPECT_EQ(serial.at("stats").at("lookahead_mode"), "batch");
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    expect_same_plan(serial, mpirun(ranks, {"plan", mission, "--json", "--executor", "mpi", "--lookahead", "4",
                                            "--lookahead-mode", "batch"}));
  }
}

TEST_F(Mpi, HybridAndSleepingWorkersGiveTheSameRoute) {
  const nlohmann::json serial = serial_json({"--lookahead", "2", "--lookahead-mode", "window"});
  expect_same_plan(serial, mpirun(2, {"plan", mission, "--json", "--executor", "hybrid", "--threads", "2",
                                      "--lookahead", "2"}));
  expect_same_plan(serial, mpirun(3, {"plan", mission, "--json", "--executor", "mpi", "--idle", "sleep:5",
                                      "--lookahead", "2"}));
}

// The number after `what` in every line of `text` that contains `rank` (0 if none).
std::uint64_t profile_sum(const std::string& text, const std::string& rank, const std::string& what) {
  std::uint64_t sum = 0;
  std::size_t at = 0;
  while ((at = text.find(rank, at)) != std::string::npos) {
    const std::size_t line_end = text.find('\n', at);
    const std::string line = text.substr(at, line_end == std::string::npos ? std::string::npos : line_end - at);
    const std::size_t w = line.find(" " + what);
    if (w != std::string::npos) {
      const std::size_t start = line.rfind(' ', w - 1);
      sum += std::stoull(line.substr(start + 1, w - start - 1));
    }
    at = line_end == std::string::npos ? text.size() : line_end;
  }
  return sum;
}

// The default expansion level (a window of 4) deals each batch in a few
// bundles by estimated cost, not one message per edge; the route and the work
// stay the serial window's, and AUVPLAN_MPI_PROFILE's report adds up: every
// bundle the master sent was computed by exactly one worker.
TEST_F(Mpi, CostBundlesGiveTheSerialWorkInFewerMessagesAndTheProfileAddsUp) {
  // The search alone: the refinement's legs are batches of their own.
  const nlohmann::json serial = serial_json({"--lookahead", "4", "--lookahead-mode", "window", "--refine", "off"});
  const std::vector<std::vector<std::string>> idles{{}, {"--idle", "sleep:1"}};
  for (const std::vector<std::string>& idle : idles) {
    SCOPED_TRACE(idle.empty() ? "busy" : "sleep:1");
    std::vector<std::string> args{"plan", mission, "--json", "--executor", "mpi", "--level", "expansion",
                                  "--refine", "off"};
    args.insert(args.end(), idle.begin(), idle.end());
    const CliRun r = run_command("AUVPLAN_MPI_PROFILE=1 timeout 300 mpirun --oversubscribe --bind-to none -np 3 " +
                                     quote(AUVPLAN_CLI_PATH),
                                 args);
    expect_same_plan(serial, r);
    const std::uint64_t sent = profile_sum(r.err, "mpi-profile master:", "bundles,");
    const std::uint64_t backups = profile_sum(r.err, "mpi-profile master:", "backup");
    const std::uint64_t computed = profile_sum(r.err, "mpi-profile worker", "bundles,");
    const auto edges = serial.at("stats").at("edges_evaluated").get<std::uint64_t>();
    EXPECT_GT(sent, 0u) << r.err;
    EXPECT_EQ(sent + backups, computed) << r.err;
    EXPECT_LT(sent, edges) << r.err;
    // 20 profiles: one chunk per edge, and backups compute some twice.
    EXPECT_GE(profile_sum(r.err, "mpi-profile worker", "chunks"), edges) << r.err;
    if (backups == 0) {
      EXPECT_EQ(profile_sum(r.err, "mpi-profile worker", "chunks"), edges) << r.err;
    }
  }
}

// A worker slowed down (as by sharing its core: --inject-fault slow:MS makes
// rank 1 sleep before each bundle) leaves the other idle while the master
// waits for the node it settles; the idle one gets a backup copy of the
// slow one's bundle, the first answer is taken and the other dropped. The
// route and every counter stay the serial window's.
TEST_F(Mpi, BackupBundlesForASlowWorkerGiveTheSerialWorkBitForBit) {
  const nlohmann::json serial = serial_json({"--lookahead", "4", "--lookahead-mode", "window", "--refine", "off"});
  const CliRun r = run_command("AUVPLAN_MPI_PROFILE=1 timeout 300 mpirun --oversubscribe --bind-to none -np 3 " +
                                   quote(AUVPLAN_CLI_PATH),
                               {"plan", mission, "--json", "--executor", "mpi", "--refine", "off", "--inject-fault",
                                "slow:3"});
  expect_same_plan(serial, r);
  const std::uint64_t sent = profile_sum(r.err, "mpi-profile master:", "bundles,");
  const std::uint64_t backups = profile_sum(r.err, "mpi-profile master:", "backup");
  EXPECT_GT(backups, 0u) << r.err;
  EXPECT_EQ(profile_sum(r.err, "mpi-profile master:", "answers"), backups) << r.err;  // every second answer dropped
  EXPECT_EQ(sent + backups, profile_sum(r.err, "mpi-profile worker", "bundles,")) << r.err;
  // With the refinement, whose batches are waited for whole, too.
  const nlohmann::json refined = serial_json({"--lookahead", "4", "--lookahead-mode", "window"});
  expect_same_plan(refined, mpirun(3, {"plan", mission, "--json", "--executor", "mpi", "--inject-fault", "slow:1"}));
}

// Regression: bundles and results above Open MPI's eager limit (4 KiB in
// shared memory) used to deadlock, the master blocked sending a worker its
// next bundle while the worker was blocked sending its result.
TEST_F(Mpi, BundlesAboveTheEagerLimitDoNotDeadlock) {
  for (const char* mode : {"batch", "window"}) {
    SCOPED_TRACE(mode);
    const nlohmann::json serial = serial_json({"--lookahead", "8", "--lookahead-mode", mode});
    expect_same_plan(serial, mpirun(2, {"plan", mission, "--json", "--executor", "hybrid", "--threads", "100",
                                        "--lookahead", "8", "--lookahead-mode", mode}));
  }
}

TEST_F(Mpi, MissionsLevelSweepMatchesTheThreadsSweep) {
  const std::vector<std::string> sweep{"--depart-window", "0:6:2", "--level", "missions"};
  const nlohmann::json threads = serial_json({"--depart-window", "0:6:2", "--level", "missions", "--executor",
                                              "threads", "--workers", "2"});
  std::vector<std::string> args{"plan", mission, "--json", "--executor", "mpi"};
  args.insert(args.end(), sweep.begin(), sweep.end());
  const CliRun r = mpirun(3, args);
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("departure_sweep"), threads.at("departure_sweep"));
  EXPECT_EQ(j.at("legs"), threads.at("legs"));
  EXPECT_EQ(j.at("departure_sweep").size(), 4u);
}

TEST_F(Mpi, AWorkerThatThrowsEndsTheRunWithAClearErrorAndNoOutput) {
  const TempDir dir;
  const CliRun r = mpirun(3, {"plan", mission, "--json", "--executor", "mpi", "--inject-fault", "throw:5", "-o",
                              dir.file("route.xml")});
  EXPECT_EQ(r.code, 5) << describe(r);
  EXPECT_TRUE(contains(r.err, "MPI worker rank 1 failed: injected fault")) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

TEST_F(Mpi, AHungWorkerIsDetectedByTheTimeout) {
  const TempDir dir;
  const CliRun r = mpirun(3, {"plan", mission, "--json", "--executor", "mpi", "--inject-fault", "hang:5",
                              "--worker-timeout", "2", "-o", dir.file("route.xml")});
  EXPECT_NE(r.code, 0) << describe(r);
  EXPECT_NE(r.code, 124) << "the run hung until the test's own timeout";
  EXPECT_TRUE(contains(r.err, "no answer from MPI worker")) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

// Issue 17, defect 13: the timeout names the rank that hangs (rank 1, the one
// with work in flight), not just "ranks".
TEST_F(Mpi, HostileTimeoutNamesTheHungRank) {
  const CliRun r = mpirun(3, {"plan", mission, "--executor", "mpi", "--inject-fault", "hang:5", "--worker-timeout",
                              "2"});
  EXPECT_EQ(r.code, 5) << describe(r);
  EXPECT_TRUE(contains(r.err, "no answer from MPI worker rank 1 within 2 s")) << r.err;
}

// Issue 17, defect 13: a worker killed by SIGKILL (the OOM killer) cannot report
// itself; mpirun ends the job, exits 128 + 9 = 137 and names the rank
// (docs/parallel.md). Nothing is written.
TEST_F(Mpi, HostileWorkerKilledBySignalEndsTheRunWithMpirunNamingTheRank) {
  const TempDir dir;
  const CliRun r = mpirun(3, {"plan", mission, "--executor", "mpi", "--inject-fault", "kill:5", "--worker-timeout",
                              "30", "-o", dir.file("route.xml")});
  EXPECT_EQ(r.code, 137) << describe(r);
  EXPECT_TRUE(contains(r.err + r.out, "rank 1")) << describe(r);
  EXPECT_TRUE(contains(r.err + r.out, "signal 9")) << describe(r);
  EXPECT_TRUE(dir.entries().empty());
}

TEST_F(Mpi, AWorkerThatDiesEndsTheRun) {
  const TempDir dir;
  const CliRun r = mpirun(3, {"plan", mission, "--json", "--executor", "mpi", "--inject-fault", "exit:5",
                              "--worker-timeout", "10", "-o", dir.file("route.xml")});
  EXPECT_NE(r.code, 0) << describe(r);
  EXPECT_NE(r.code, 124) << "the run hung until the test's own timeout";
  EXPECT_TRUE(dir.entries().empty());
}

// Missions with <scenarios>: the robust search's flights on the workers (each
// holding every scenario), the same route, times and labels as serial.
TEST_F(Mpi, ScenarioMissionsGiveTheSerialRobustRouteBitForBit) {
  const std::string scenarios = source_path("tests/data/scenarios/paper-coarse-k3.xml");
  const CliRun serial_run = run_cli({"plan", scenarios, "--json", "--refine", "off"});
  ASSERT_EQ(serial_run.code, 0) << describe(serial_run);
  const nlohmann::json serial = nlohmann::json::parse(serial_run.out);
  for (const auto& [ranks, extra] : std::vector<std::pair<int, std::vector<std::string>>>{
           {3, {"--executor", "mpi"}},
           {2, {"--executor", "hybrid", "--threads", "2", "--lookahead", "1"}},
           {3, {"--executor", "mpi", "--idle", "sleep:2"}}}) {  // workers sleep between plans
    std::vector<std::string> args{"plan", scenarios, "--json", "--refine", "off"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = mpirun(ranks, args);
    ASSERT_EQ(r.code, 0) << describe(r);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("stats").at("executor"), extra[1]);
    EXPECT_EQ(j.at("status"), serial.at("status"));
    EXPECT_EQ(j.at("legs"), serial.at("legs"));
    EXPECT_EQ(j.at("objective"), serial.at("objective"));
    EXPECT_EQ(j.at("scenarios"), serial.at("scenarios"));
    EXPECT_EQ(j.at("stats").at("labels_created"), serial.at("stats").at("labels_created"));
    EXPECT_EQ(j.at("stats").at("labels_expanded"), serial.at("stats").at("labels_expanded"));
    if (extra[1] == "hybrid") {  // lookahead 1: the very same flights
      EXPECT_EQ(j.at("stats").at("profile_evaluations"), serial.at("stats").at("profile_evaluations"));
    }
  }
}

TEST_F(Mpi, NoopStartsAndExits) {
  const CliRun r = mpirun(3, {"mpi-noop"});
  EXPECT_EQ(r.code, 0) << describe(r);
}

TEST_F(Mpi, OneRankIsAnInputError) {
  const CliRun r = mpirun(1, {"plan", mission, "--executor", "mpi"});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "needs at least 2 ranks")) << r.err;
}

}  // namespace
