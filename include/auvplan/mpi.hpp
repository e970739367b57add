// The MPI executor (Open MPI). Rank 0 is the master: it runs the search and
// hands out work. Ranks 1..N-1 are workers: each builds the same Planner from
// the same mission and serves tasks until the master stops it. Only compact
// tasks (edge end points, departure time, profile range) and results (travel
// times) cross the wire, never fields.
//
// This header does not include <mpi.h>; src/parallel/mpi_executor.cpp is the
// only file that does.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "auvplan/parallel.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/scenarios.hpp"

namespace auvplan {

/// Initialises MPI for the process's lifetime (MPI_Init_thread with FUNNELED)
/// and finalises it on destruction.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] bool is_master() const noexcept { return rank_ == 0; }
  /// Whether more ranks share this rank's node than it has cores.
  [[nodiscard]] bool oversubscribed() const noexcept { return oversubscribed_; }
  /// Ends every rank at once (MPI_Abort): for lost or hung workers.
  [[noreturn]] void abort(int exit_code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool oversubscribed_ = false;
};

/// The master's side of the MPI executor.
class MpiExecutor : public EdgeCostExecutor {
 public:
  /// The missions level: one serial search per departure on the workers,
  /// from `start` (frame coordinates) when given, else the mission's start;
  /// `progress` is told of each finished departure (on_departures).
  [[nodiscard]] virtual std::vector<DepartureCandidate> sweep_departures(std::span<const double> departures,
                                                                         std::optional<Vec2> start = {},
                                                                         SearchProgress* progress = nullptr) = 0;
  /// Stops the workers and collects their CPU time. Idempotent; the destructor calls it.
  virtual void shutdown() = 0;
  /// CPU seconds of all worker ranks, known after shutdown().
  [[nodiscard]] virtual double worker_cpu_seconds() const = 0;
};

/// Master side (rank 0). `config.workers` is set to size() - 1.
[[nodiscard]] std::unique_ptr<MpiExecutor> make_mpi_executor(const MpiSession& session, const EdgeTraverser& traverser,
                                                             const ExecutorConfig& config);

/// Worker side (ranks >= 1): serves tasks until the master says stop.
void serve_mpi_worker(const MpiSession& session, const Planner& planner, const ExecutorConfig& config);

/// The master's side for missions with <scenarios> (scenarios.hpp): the
/// robust search's (edge, profile, scenario) flights dealt to the workers,
/// which hold every scenario's traverser (serve_mpi_scenario_worker). The
/// expansion level only; for_each runs on the master.
class MpiScenarioExecutor : public ScenarioExecutor {
 public:
  /// Stops the workers and collects their CPU time. Idempotent; the destructor calls it.
  virtual void shutdown() = 0;
  /// CPU seconds of all worker ranks, known after shutdown().
  [[nodiscard]] virtual double worker_cpu_seconds() const = 0;
};
/// Master side (rank 0); `traversers` one per scenario, all with the same profiles.
[[nodiscard]] std::unique_ptr<MpiScenarioExecutor> make_mpi_scenario_executor(
    const MpiSession& session, std::vector<const EdgeTraverser*> traversers, const ExecutorConfig& config);
/// Worker side (ranks >= 1) for missions with <scenarios>: every scenario's
/// traverser, in the master's order; serves flights until the master says stop.
void serve_mpi_scenario_worker(const MpiSession& session, std::vector<const EdgeTraverser*> traversers,
                               const ExecutorConfig& config);
/// The paper's MPI-NOOP: starts, initialises MPI, and exits (launch overhead alone).
int mpi_noop(int argc, char** argv);

}  // namespace auvplan
