// Executors: how the (edge x dive profile) work of the search is spread.
//
//   serial   - the calling thread does everything.
//   threads  - shared memory, a oneTBB arena of `workers` threads.
//   mpi      - rank 0 is the master and runs the search; ranks 1..N-1 are
//              workers that rebuild the same field from the same mission, so
//              only tasks and results cross the wire (see parallel/mpi.hpp).
//   hybrid   - mpi, each worker rank running `threads_per_worker` threads.
//
// Levels (the paper's Figure 2):
//   profiles  - the paper's P-TVE: one edge at a time, its P profiles dealt to
//               the W workers in rounds, ceil(P/W) rounds per edge.
//   expansion - all (edge x profile) tasks of the expanded node form one batch,
//               balanced by cost: one round per expanded node.
//   missions  - independent searches (a departure-time sweep), one per task.
//
// Lookahead (beyond the paper): a batch may also hold the expansions of the
// next nodes in the search's queue, costed at their current arrival times
// and used only if those arrivals still hold when the nodes are settled (see
// time_dependent_search). Fewer, larger batches; the route is unchanged.
//
// Every executor, level and worker count returns bit-identical costs: each
// (edge, profile) travel time is a pure function of its inputs, and the best
// profile is reduced in profile order on the caller's side.
//
// Thread safety: an executor is used by one search at a time (the thread that
// owns it); it shares the immutable EdgeTraverser with its workers.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "auvplan/grid.hpp"
#include "auvplan/search.hpp"
#include "auvplan/traverse.hpp"

namespace auvplan {

enum class ExecutorKind { serial, threads, mpi, hybrid };
enum class ParallelLevel { profiles, expansion, missions };

/// What an idle MPI worker does while it waits for work.
struct IdlePolicy {
  enum class Kind {
    busy,   // blocking receive (Open MPI busy-polls inside it): least latency
    sleep,  // the paper's sleep mode: non-blocking probe, then sleep `sleep_ms`,
            // during serial phases; the master wakes workers for each search
  };
  Kind kind = Kind::busy;
  double sleep_ms = 100.0;  // ms between probes in sleep mode, > 0
};

/// Test-only fault injection for the failure tests: worker rank/thread 1 fails
/// after it has done `after_tasks` tasks.
struct FaultInjection {
  enum class Kind { none, throw_error, hang, exit_process, kill_process, slow };
  Kind kind = Kind::none;
  std::uint64_t after_tasks = 0;  // slow: the milliseconds worker rank 1 sleeps before each bundle
};

struct ExecutorConfig {
  ExecutorKind kind = ExecutorKind::serial;
  ParallelLevel level = ParallelLevel::expansion;
  int workers = 1;             // worker threads (threads) or worker ranks (mpi; taken from the ranks)
  int threads_per_worker = 1;  // hybrid: threads in each worker rank
  /// Expansions costed per batch, 1..max_lookahead: the expanded node and the
  /// next ones in the queue. 0: auto (default_parallel_lookahead for threads,
  /// mpi and hybrid at the expansion level; 1, exactly the paper's batches,
  /// otherwise).
  int lookahead = 0;
  /// How the lookahead hands work out (search.hpp). Unset: auto, the window
  /// for mpi and hybrid at the expansion level (their master is asynchronous
  /// and answers late, so a barrier per batch idles the workers), the batch
  /// otherwise (threads want few, large batches).
  std::optional<LookaheadMode> lookahead_mode;
  IdlePolicy idle;
  double worker_timeout_s = 300.0;  // a worker silent this long is lost (s), > 0
  FaultInjection fault;
};

inline constexpr int max_lookahead = 64;
/// Measured on the paper's mission at spacing 0.1 (docs/parallel.md): 4 cuts
/// the batches 4x at 0.5 % more edges; 8 wastes 8 %.
inline constexpr int default_parallel_lookahead = 4;

/// The lookahead `config` asks for, with auto resolved (1..max_lookahead).
[[nodiscard]] int effective_lookahead(const ExecutorConfig& config) noexcept;
/// The lookahead mode `config` asks for, with auto resolved.
[[nodiscard]] LookaheadMode effective_lookahead_mode(const ExecutorConfig& config) noexcept;

/// An EdgeCostBatch that also reports what it did.
class EdgeCostExecutor : public EdgeCostBatch {
 public:
  /// Called before a search on `nodes` (a grid, or a route being refined):
  /// tasks name its nodes, whose positions are read when a batch is costed.
  virtual void begin_search(const NodePositions& nodes) = 0;
  /// Called after the search (the start of a serial phase).
  virtual void end_search() {}
  [[nodiscard]] virtual TraverseCounters counters() const = 0;
  [[nodiscard]] virtual std::uint64_t dispatch_rounds() const = 0;
  [[nodiscard]] virtual const ExecutorConfig& config() const = 0;
};

/// Serial and threads executors. (MPI ones come from parallel/mpi.hpp.)
[[nodiscard]] std::unique_ptr<EdgeCostExecutor> make_local_executor(const EdgeTraverser& traverser,
                                                                    const ExecutorConfig& config);

[[nodiscard]] const char* to_string(ExecutorKind kind) noexcept;
[[nodiscard]] const char* to_string(ParallelLevel level) noexcept;
/// Parsers for the command line; throw InputError naming the option and value.
[[nodiscard]] ExecutorKind parse_executor_kind(const std::string& text);
[[nodiscard]] ParallelLevel parse_parallel_level(const std::string& text);
[[nodiscard]] LookaheadMode parse_lookahead_mode(const std::string& text);  // "batch" | "window"
[[nodiscard]] IdlePolicy parse_idle_policy(const std::string& text);  // "busy" | "sleep:MS"
[[nodiscard]] FaultInjection parse_fault_injection(const std::string& text);  // "throw:N" | "hang:N" | "exit:N" | "kill:N" | "slow:MS"

}  // namespace auvplan
