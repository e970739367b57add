// Serial and threads executors of the scenario search: (edge, profile) pairs
// flown in one scenario's traverser. Consecutive tasks of one edge with the
// same departure and cut-off and consecutive profiles form one run, flown by
// one traverser call (the edge's land and depth are sampled once); a pair's
// time does not depend on the run it is in, so any split gives the same bits.
#include <algorithm>
#include <string>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "auvplan/error.hpp"
#include "auvplan/scenarios.hpp"
#include "parallel/tsan_annotations.hpp"

namespace auvplan {
namespace {

struct Run {
  std::size_t first = 0;     // first task
  std::size_t count = 0;     // tasks (consecutive profiles)
  std::size_t scenario = 0;  // whose traverser flies them
};

class LocalScenarioExecutor : public ScenarioExecutor {
 public:
  LocalScenarioExecutor(std::vector<const EdgeTraverser*> traversers, const ExecutorConfig& config)
      : traversers_(std::move(traversers)), config_(config) {}
  void begin_search(std::span<const Vec2> positions) override { positions_.assign(positions.begin(), positions.end()); }
  const ExecutorConfig& config() const override { return config_; }

  // The runs are the call's own (concurrent executors are called from several
  // threads at once).
  void evaluate(std::size_t scenario, std::span<const ScenarioEdgeTask> tasks, std::span<double> arrivals) override {
    if (scenario >= traversers_.size()) throw Error(ErrorCode::internal, "scenario executor: no such scenario");
    std::vector<Run> runs;
    for (std::size_t i = 0; i < tasks.size(); ++i) add(runs, tasks, i, scenario);
    run_all(runs, tasks, arrivals);
  }
  void evaluate_mixed(std::span<const std::uint32_t> scenarios, std::span<const ScenarioEdgeTask> tasks,
                      std::span<double> arrivals) override {
    std::vector<Run> runs;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      if (scenarios[i] >= traversers_.size()) throw Error(ErrorCode::internal, "scenario executor: no such scenario");
      add(runs, tasks, i, scenarios[i]);
    }
    run_all(runs, tasks, arrivals);
  }

 protected:
  // Task i joins the last run if it continues it (same edge, departure,
  // cut-off and scenario, the next profile).
  static void add(std::vector<Run>& runs, std::span<const ScenarioEdgeTask> tasks, std::size_t i,
                  std::size_t scenario) {
    const ScenarioEdgeTask& t = tasks[i];
    if (!runs.empty()) {
      Run& last = runs.back();
      const ScenarioEdgeTask& p = tasks[last.first + last.count - 1];
      if (last.scenario == scenario && p.from == t.from && p.to == t.to && p.depart == t.depart &&
          p.cutoff == t.cutoff && p.profile + 1 == t.profile) {
        ++last.count;
        return;
      }
    }
    runs.push_back({i, 1, scenario});
  }
  void fly(const Run& run, std::span<const ScenarioEdgeTask> tasks,
           std::span<double> arrivals, TraverseCounters& counters) const {
    const EdgeTraverser& traverser = *traversers_[run.scenario];
    const ScenarioEdgeTask& t = tasks[run.first];
    if (t.from >= positions_.size() || t.to >= positions_.size()) {
      throw Error(ErrorCode::internal, "scenario executor: begin_search was not called for this graph");
    }
    const std::span<double> out = arrivals.subspan(run.first, run.count);
    // Bounds for the cut-off flights: the search's flight memory keeps them.
    traverser.travel_times(positions_[t.from], positions_[t.to], t.depart, t.profile, out, counters, t.cutoff, true);
    for (double& a : out) a = t.depart + a;  // as the plain search: departure + travel time
  }
  virtual void run_all(std::span<const Run> runs, std::span<const ScenarioEdgeTask> tasks,
                       std::span<double> arrivals) = 0;

  std::vector<const EdgeTraverser*> traversers_;
  ExecutorConfig config_;
  std::vector<Vec2> positions_;
};

class SerialScenarioExecutor final : public LocalScenarioExecutor {
 public:
  using LocalScenarioExecutor::LocalScenarioExecutor;
  TraverseCounters counters() const override { return counters_; }
  void for_each(std::size_t count, const std::function<void(std::size_t)>& job) override {
    for (std::size_t i = 0; i < count; ++i) job(i);
  }

 private:
  void run_all(std::span<const Run> runs, std::span<const ScenarioEdgeTask> tasks,
               std::span<double> arrivals) override {
    for (const Run& run : runs) fly(run, tasks, arrivals, counters_);
  }
  TraverseCounters counters_;
};

class ThreadScenarioExecutor final : public LocalScenarioExecutor {
 public:
  ThreadScenarioExecutor(std::vector<const EdgeTraverser*> traversers, const ExecutorConfig& config)
      : LocalScenarioExecutor(std::move(traversers), config), arena_(config.workers) {}
  TraverseCounters counters() const override {
    TraverseCounters total;
    for (const TraverseCounters& c : per_thread_) total += c;
    return total;
  }
  // A job may call evaluate: its runs then go to the same workers (TBB's
  // nesting), so a worker done with its own job helps with another's flights.
  bool concurrent() const noexcept override { return true; }
  void for_each(std::size_t count, const std::function<void(std::size_t)>& job) override {
    AUVPLAN_TSAN_BEGIN_ROUND();
    try {
      arena_.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, count, 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
              AUVPLAN_TSAN_BEGIN_TASK();
              for (std::size_t i = range.begin(); i != range.end(); ++i) job(i);
              AUVPLAN_TSAN_END_TASK();
            },
            tbb::simple_partitioner());
      });
    } catch (const Error&) {
      AUVPLAN_TSAN_END_ROUND();
      throw;
    } catch (const std::exception& e) {  // as run_all's: a failed worker, exit 5
      AUVPLAN_TSAN_END_ROUND();
      throw Error(ErrorCode::worker_failed, std::string("worker thread failed: ") + e.what());
    }
    AUVPLAN_TSAN_END_ROUND();
  }

 private:
  void run_all(std::span<const Run> runs, std::span<const ScenarioEdgeTask> tasks,
               std::span<double> arrivals) override {
    AUVPLAN_TSAN_BEGIN_ROUND();
    try {
      arena_.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, runs.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
              AUVPLAN_TSAN_BEGIN_TASK();
              TraverseCounters& counters = per_thread_.local();
              for (std::size_t i = range.begin(); i != range.end(); ++i) fly(runs[i], tasks, arrivals, counters);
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
  tbb::task_arena arena_;
  tbb::enumerable_thread_specific<TraverseCounters> per_thread_;
};

}  // namespace

std::unique_ptr<ScenarioExecutor> make_scenario_executor(std::vector<const EdgeTraverser*> traversers,
                                                         const ExecutorConfig& config) {
  if (traversers.empty()) throw Error(ErrorCode::internal, "scenario executor: no scenario");
  switch (config.kind) {
    case ExecutorKind::serial:
      return std::make_unique<SerialScenarioExecutor>(std::move(traversers), config);
    case ExecutorKind::threads:
      if (config.workers < 1 || config.workers > 4096) {
        throw InputError("--workers " + std::to_string(config.workers) + ": must be 1..4096 for the threads executor");
      }
      return std::make_unique<ThreadScenarioExecutor>(std::move(traversers), config);
    case ExecutorKind::mpi:
    case ExecutorKind::hybrid:
      break;
  }
  throw InputError(std::string("--executor ") + to_string(config.kind) +
                   ": the scenario executor of MPI comes from make_mpi_scenario_executor (auvplan/mpi.hpp), "
                   "on rank 0 under mpirun");
}

}  // namespace auvplan
