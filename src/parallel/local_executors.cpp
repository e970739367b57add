// The serial and the shared-memory (oneTBB) executors.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "auvplan/error.hpp"
#include "parallel/chunked_executor.hpp"
#include "parallel/tsan_annotations.hpp"

namespace auvplan::parallel {
namespace {

// The serial and threads executors differ only in how they run a round.
class LocalExecutor : public EdgeCostExecutor {
 public:
  LocalExecutor(const EdgeTraverser& traverser, const ExecutorConfig& config)
      : traverser_(traverser), config_(config) {}
  void begin_search(const NodePositions& nodes) override { grid_ = &nodes; }
  std::uint64_t dispatch_rounds() const override { return splitter_.rounds(); }
  const ExecutorConfig& config() const override { return config_; }

 protected:
  template <class RunRound>
  void split(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs, std::uint32_t workers, RunRound&& run) {
    if (grid_ == nullptr) throw Error(ErrorCode::internal, "executor: begin_search was not called");
    // Threads steal work cheaply, so the expansion level is cut fine: per-task
    // costs vary a lot (cut-offs, adaptive steps) and coarse chunks leave
    // threads idle at the end of a batch.
    splitter_.evaluate(*grid_, traverser_, config_.level, workers, workers == 1 ? 1 : 16 * workers, tasks, costs, run);
  }

  const EdgeTraverser& traverser_;
  ExecutorConfig config_;

 private:
  const NodePositions* grid_ = nullptr;
  BatchSplitter splitter_;
};

class SerialExecutor final : public LocalExecutor {
 public:
  using LocalExecutor::LocalExecutor;
  TraverseCounters counters() const override { return counters_; }
  void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    split(tasks, costs, 1, [this](std::span<const EdgeJob> edges, std::span<const ProfileChunk> chunks,
                                  std::span<double> times) {
      for (const ProfileChunk& c : chunks) compute_chunk(traverser_, edges[c.edge], c, times, counters_);
    });
  }

 private:
  TraverseCounters counters_;
};

class ThreadExecutor final : public LocalExecutor {
 public:
  ThreadExecutor(const EdgeTraverser& traverser, const ExecutorConfig& config)
      : LocalExecutor(traverser, config), arena_(config.workers) {}

  TraverseCounters counters() const override {
    TraverseCounters total;
    for (const TraverseCounters& c : per_thread_) total += c;
    return total;
  }

  void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    split(tasks, costs, static_cast<std::uint32_t>(config_.workers),
          [this](std::span<const EdgeJob> edges, std::span<const ProfileChunk> chunks, std::span<double> times) {
            run_round(edges, chunks, times);
          });
  }

 private:
  void run_round(std::span<const EdgeJob> edges, std::span<const ProfileChunk> chunks, std::span<double> times) {
    AUVPLAN_TSAN_BEGIN_ROUND();
    try {
      arena_.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, chunks.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
              AUVPLAN_TSAN_BEGIN_TASK();
              TraverseCounters& counters = per_thread_.local();
              for (std::size_t i = range.begin(); i != range.end(); ++i) {
                maybe_inject_fault();
                compute_chunk(traverser_, edges[chunks[i].edge], chunks[i], times, counters);
              }
              AUVPLAN_TSAN_END_TASK();
            },
            tbb::simple_partitioner());
      });
    } catch (const Error&) {
      AUVPLAN_TSAN_END_ROUND();
      throw;
    } catch (const std::exception& e) {
      AUVPLAN_TSAN_END_ROUND();
      throw Error(ErrorCode::worker_failed, std::string("worker thread failed: ") + e.what());
    }
    AUVPLAN_TSAN_END_ROUND();
  }
  void maybe_inject_fault() {
    if (config_.fault.kind == FaultInjection::Kind::none) return;
    if (tasks_done_.fetch_add(1) + 1 == config_.fault.after_tasks) {
      throw Error(ErrorCode::worker_failed,
                  "worker thread failed: injected fault after " + std::to_string(config_.fault.after_tasks) +
                      " tasks");
    }
  }

  tbb::task_arena arena_;
  tbb::enumerable_thread_specific<TraverseCounters> per_thread_;
  std::atomic<std::uint64_t> tasks_done_{0};
};

}  // namespace

}  // namespace auvplan::parallel

namespace auvplan {

std::unique_ptr<EdgeCostExecutor> make_local_executor(const EdgeTraverser& traverser, const ExecutorConfig& config) {
  switch (config.kind) {
    case ExecutorKind::serial:
      return std::make_unique<parallel::SerialExecutor>(traverser, config);
    case ExecutorKind::threads:
      if (config.workers < 1 || config.workers > 4096) {
        throw InputError("--workers " + std::to_string(config.workers) + ": must be 1..4096 for the threads executor");
      }
      if (config.fault.kind == FaultInjection::Kind::hang || config.fault.kind == FaultInjection::Kind::exit_process ||
          config.fault.kind == FaultInjection::Kind::kill_process || config.fault.kind == FaultInjection::Kind::slow) {
        throw InputError("--inject-fault: only 'throw' applies to the threads executor");
      }
      return std::make_unique<parallel::ThreadExecutor>(traverser, config);
    case ExecutorKind::mpi:
    case ExecutorKind::hybrid:
      break;
  }
  throw InputError(std::string("executor '") + to_string(config.kind) + "' is not a local executor");
}

const char* to_string(ExecutorKind kind) noexcept {
  switch (kind) {
    case ExecutorKind::serial: return "serial";
    case ExecutorKind::threads: return "threads";
    case ExecutorKind::mpi: return "mpi";
    case ExecutorKind::hybrid: return "hybrid";
  }
  return "?";
}

const char* to_string(ParallelLevel level) noexcept {
  switch (level) {
    case ParallelLevel::profiles: return "profiles";
    case ParallelLevel::expansion: return "expansion";
    case ParallelLevel::missions: return "missions";
  }
  return "?";
}

int effective_lookahead(const ExecutorConfig& config) noexcept {
  if (config.lookahead > 0) return std::min(config.lookahead, max_lookahead);
  const bool parallel = config.kind != ExecutorKind::serial;
  return parallel && config.level == ParallelLevel::expansion ? default_parallel_lookahead : 1;
}

LookaheadMode effective_lookahead_mode(const ExecutorConfig& config) noexcept {
  if (config.lookahead_mode) return *config.lookahead_mode;
  const bool distributed = config.kind == ExecutorKind::mpi || config.kind == ExecutorKind::hybrid;
  return distributed && config.level == ParallelLevel::expansion ? LookaheadMode::window : LookaheadMode::batch;
}

LookaheadMode parse_lookahead_mode(const std::string& text) {
  if (text == "batch") return LookaheadMode::batch;
  if (text == "window") return LookaheadMode::window;
  throw InputError("--lookahead-mode '" + text + "': must be batch or window");
}

ExecutorKind parse_executor_kind(const std::string& text) {
  if (text == "serial") return ExecutorKind::serial;
  if (text == "threads") return ExecutorKind::threads;
  if (text == "mpi") return ExecutorKind::mpi;
  if (text == "hybrid") return ExecutorKind::hybrid;
  throw InputError("--executor '" + text + "': must be serial, threads, mpi or hybrid");
}

ParallelLevel parse_parallel_level(const std::string& text) {
  if (text == "profiles") return ParallelLevel::profiles;
  if (text == "expansion") return ParallelLevel::expansion;
  if (text == "missions") return ParallelLevel::missions;
  throw InputError("--level '" + text + "': must be profiles, expansion or missions");
}

namespace {
// "NAME:NUMBER" -> NUMBER, or throws naming the option.
double number_after_colon(const std::string& option, const std::string& text) {
  const auto colon = text.find(':');
  try {
    std::size_t used = 0;
    const std::string number = text.substr(colon + 1);
    const double value = std::stod(number, &used);
    if (used != number.size()) throw std::invalid_argument("trailing text");
    return value;
  } catch (const std::exception&) {
    throw InputError(option + " '" + text + "': the value after ':' is not a number");
  }
}
}  // namespace

IdlePolicy parse_idle_policy(const std::string& text) {
  IdlePolicy policy;
  if (text == "busy") return policy;
  if (text.rfind("sleep:", 0) == 0) {
    policy.kind = IdlePolicy::Kind::sleep;
    policy.sleep_ms = number_after_colon("--idle", text);
    if (!(policy.sleep_ms > 0.0) || policy.sleep_ms > 60000.0) {
      throw InputError("--idle '" + text + "': sleep time must be in (0, 60000] ms");
    }
    return policy;
  }
  throw InputError("--idle '" + text + "': must be busy or sleep:MS");
}

FaultInjection parse_fault_injection(const std::string& text) {
  FaultInjection fault;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind == "throw") {
    fault.kind = FaultInjection::Kind::throw_error;
  } else if (kind == "hang") {
    fault.kind = FaultInjection::Kind::hang;
  } else if (kind == "exit") {
    fault.kind = FaultInjection::Kind::exit_process;
  } else if (kind == "kill") {
    fault.kind = FaultInjection::Kind::kill_process;
  } else if (kind == "slow") {
    fault.kind = FaultInjection::Kind::slow;
  } else {
    throw InputError("--inject-fault '" + text + "': must be throw:N, hang:N, exit:N, kill:N or slow:MS");
  }
  const char* number = fault.kind == FaultInjection::Kind::slow ? "MS (milliseconds)" : "N";
  if (colon == std::string::npos) throw InputError("--inject-fault '" + text + "': missing :" + number);
  const double n = number_after_colon("--inject-fault", text);
  // Range first: casting a double beyond uint64 is undefined (found by fuzz_options).
  if (!(n >= 1 && n <= 1e15) || n != std::floor(n)) {
    throw InputError("--inject-fault '" + text + "': " + number + " must be a whole number >= 1");
  }
  fault.after_tasks = static_cast<std::uint64_t>(n);
  return fault;
}

}  // namespace auvplan
