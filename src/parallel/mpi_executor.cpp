// The MPI master/worker executor. The only file that includes <mpi.h>.
#include <mpi.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <sys/resource.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <sstream>
#include <string>
#include <thread>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "auvplan/error.hpp"
#include "auvplan/mpi.hpp"
#include "parallel/chunked_executor.hpp"
#include "parallel/tsan_annotations.hpp"

namespace auvplan {
namespace {

// Message tags. Payloads are arrays of doubles (counts stay below 2^53, so exact).
enum Tag : int {
  tag_task = 1,            // master -> worker: chunks, 9 doubles each (ax ay bx by t0 first count cutoff scenario)
  tag_result = 2,          // worker -> master: travel times of the chunks, then 2 counters
  tag_wake = 3,            // master -> worker: poll without sleeping (a parallel phase begins)
  tag_sleep = 4,           // master -> worker: sleep between polls (a serial phase begins)
  tag_mission = 5,         // master -> worker: [departure time, has start, start x, start y]
  tag_mission_result = 6,  // worker -> master: [departure, status, travel time, profile evals, steps]
  tag_stop = 7,            // master -> worker: quit; the worker answers tag_stopped
  tag_stopped = 8,         // worker -> master: [cpu seconds]
  tag_error = 9,           // worker -> master: an error message (chars)
};

constexpr int doubles_per_chunk = 9;

// Bundles per worker a window batch is dealt in (expansion level): one
// message per chunk (an edge's profiles) cost the master more than the finer
// balance gained, and the master's messages take CPU from the workers; 1
// was a little faster than 2 on 2 cores (docs/parallel.md).
constexpr int bundles_per_worker = 1;
// Bundles in flight per worker when ranks outnumber cores: enough to cover
// the master's sleep between probes, few enough that a worker slowed by
// sharing its core does not sit on work the other could take (32 left one
// worker idle for a third of the search; docs/parallel.md).
constexpr int oversubscribed_in_flight = 4;

// The oversubscribed master's sleep between probes (us), after a short spin.
// Measured on the paper's mission at spacing 0.1 with 2 workers on 2 cores
// (docs/parallel.md): 10 us sleeps cost 25 % of the search in wake-ups;
// 100 to 500 us with deep queues are alike and best.
constexpr long oversubscribed_sleep_us = 200;

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// AUVPLAN_MPI_PROFILE=1: every rank prints where its time went to stderr
// when it stops (docs/parallel.md, "Where the time goes").
bool profiling() {
  static const bool on = [] {
    const char* v = std::getenv("AUVPLAN_MPI_PROFILE");
    return v != nullptr && *v != '\0' && *v != '0';
  }();
  return on;
}
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void send_doubles(const std::vector<double>& data, int destination, int tag) {
  MPI_Send(data.data(), static_cast<int>(data.size()), MPI_DOUBLE, destination, tag, MPI_COMM_WORLD);
}

void send_signal(int destination, int tag) { MPI_Send(nullptr, 0, MPI_DOUBLE, destination, tag, MPI_COMM_WORLD); }

class MpiMaster final : public MpiExecutor {
 public:
  MpiMaster(const EdgeTraverser& traverser, const ExecutorConfig& config, int ranks, bool oversubscribed)
      : traverser_(traverser), config_(config), ranks_(ranks), oversubscribed_(oversubscribed) {
    config_.workers = ranks - 1;
    if (config_.workers < 1) {
      throw InputError("--executor mpi: needs at least 2 ranks (a master and a worker); run it under mpirun -np N");
    }
    // The profiles level deals one bundle per worker per round. Otherwise two
    // bundles in flight hide the master's reply. A master that shares cores
    // with its workers answers late (it sleeps between probes, and it must
    // wait for a core), so it deals a few more (oversubscribed_in_flight).
    if (config_.level == ParallelLevel::profiles) {
      in_flight_limit_ = 1;
    } else {
      in_flight_limit_ = oversubscribed_ ? oversubscribed_in_flight : 2;
    }
    // Short sleeps must be short: the default 50 us timer slack would add that
    // much latency to every wait (Linux; harmless elsewhere).
    prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL);
    bundle_ = static_cast<std::size_t>(std::max(1, config_.threads_per_worker));
    pending_.resize(static_cast<std::size_t>(ranks_));
  }
  ~MpiMaster() override {
    try {
      shutdown();
    } catch (...) {
      // Destructors must not throw; shutdown errors were reported already.
    }
  }

  void begin_search(const NodePositions& nodes) override {
    grid_ = &nodes;
    if (profiling()) {
      profile_.search_begin = now_seconds();
      profile_.cpu_begin = process_cpu_seconds();
    }
    if (config_.idle.kind == IdlePolicy::Kind::sleep) broadcast(tag_wake);
  }
  void end_search() override {
    if (profiling() && profile_.search_begin > 0.0) {
      profile_.search_seconds += now_seconds() - profile_.search_begin;
      profile_.search_cpu += process_cpu_seconds() - profile_.cpu_begin;
      profile_.search_begin = 0.0;
    }
    if (config_.idle.kind == IdlePolicy::Kind::sleep) broadcast(tag_sleep);
  }

  void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    check_usable();
    // Every worker thread is a worker to the profiles level: a hybrid rank
    // takes one profile per thread per round.
    const auto threads = static_cast<std::uint32_t>(config_.workers) * static_cast<std::uint32_t>(bundle_);
    splitter_.evaluate(*grid_, traverser_, config_.level, threads, threads, tasks, costs,
                       [this](std::span<const parallel::EdgeJob> edges, std::span<const parallel::ProfileChunk> chunks,
                              std::span<double> times) {
                         // The expansion level's batches go out in bundles by cost, as submitted ones.
                         round_steps_.clear();
                         if (config_.level == ParallelLevel::expansion) {
                           for (const parallel::EdgeJob& e : edges) {
                             round_steps_.push_back(traverser_.steps_for_length(norm(e.to - e.from)));
                           }
                         }
                         wait(enqueue(edges, chunks, times, {}, nullptr, round_steps_));
                       });
  }

  // The window lookahead's batches: queued and dealt as workers have room;
  // results are taken in whenever the master waits or polls. The profiles
  // level stays synchronous (its rounds are the point of it).
  Ticket submit(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    if (config_.level == ParallelLevel::profiles) return EdgeCostExecutor::submit(tasks, costs);
    check_usable();
    std::unique_ptr<parallel::SplitBatch> batch = take_batch();
    batch->prepare(*grid_, traverser_, tasks);
    parallel::WorkSplitter::expansion_chunks(batch->steps, static_cast<std::uint32_t>(traverser_.profile_count()),
                                             static_cast<std::uint32_t>(config_.workers * static_cast<int>(bundle_)),
                                             batch->chunks);
    ++submitted_;
    const auto edges = std::span<const parallel::EdgeJob>(batch->edges);
    const auto chunks = std::span<const parallel::ProfileChunk>(batch->chunks);
    const auto times = std::span<double>(batch->times);
    const auto steps = std::span<const int>(batch->steps);
    return enqueue(edges, chunks, times, costs, std::move(batch), steps);
  }
  void wait(Ticket ticket) override {
    check_usable();
    if (done(ticket)) return;
    const double t0 = profiling() ? now_seconds() : 0.0;
    while (!done(ticket)) {
      back_up(ticket);
      take_result(true);
    }
    if (profiling()) {
      profile_.wait_seconds += now_seconds() - t0;
      ++profile_.blocking_waits;
    }
  }
  bool ready(Ticket ticket) override {
    check_usable();
    while (!done(ticket) && take_result(false)) {
    }
    return done(ticket);
  }

  // Chunks of any scenario (EdgeJob::scenario), costed at once: the
  // scenario executor's batches. times[e * P + p] for every chunk's profiles.
  // Chunks go out in bundles of enough of them that each worker gets about
  // 4 (a chunk may be one profile, too little to be worth a message).
  void run_chunks(std::span<const parallel::EdgeJob> edges, std::span<const parallel::ProfileChunk> chunks,
                  std::span<double> times) {
    check_usable();
    const std::size_t own_bundle = bundle_;
    const std::size_t parts = 4 * static_cast<std::size_t>(config_.workers);
    bundle_ = std::max(own_bundle, (chunks.size() + parts - 1) / parts);
    try {
      wait(enqueue(edges, chunks, times, {}, nullptr));
    } catch (...) {
      bundle_ = own_bundle;
      throw;
    }
    bundle_ = own_bundle;
    ++scenario_rounds_;
  }

  TraverseCounters counters() const override { return counters_; }
  std::uint64_t dispatch_rounds() const override { return splitter_.rounds() + submitted_ + mission_rounds_ + scenario_rounds_; }
  const ExecutorConfig& config() const override { return config_; }
  double worker_cpu_seconds() const override { return worker_cpu_; }

  std::vector<DepartureCandidate> sweep_departures(std::span<const double> departures, std::optional<Vec2> start,
                                                   SearchProgress* progress) override {
    std::vector<DepartureCandidate> out(departures.size());
    std::size_t next = 0;
    std::size_t done = 0;
    std::vector<int>& busy = sweep_busy_;
    busy.assign(static_cast<std::size_t>(ranks_), 0);
    drain_backups();  // a departure's answers must not meet a bundle's
    std::vector<double> message{0.0, start ? 1.0 : 0.0, start ? start->x : 0.0, start ? start->y : 0.0};
    const auto hand_out = [&](int worker) {
      message[0] = departures[next];
      send_doubles(message, worker, tag_mission);
      busy[static_cast<std::size_t>(worker)] = static_cast<int>(next) + 1;
      ++next;
    };
    if (config_.idle.kind == IdlePolicy::Kind::sleep) broadcast(tag_wake);
    for (int w = 1; w < ranks_ && next < departures.size(); ++w) hand_out(w);
    while (done < departures.size()) {
      const int worker = receive(tag_mission_result);
      const std::size_t index = static_cast<std::size_t>(busy[static_cast<std::size_t>(worker)] - 1);
      out[index] = {buffer_[0], buffer_[1] == 0.0 ? SearchStatus::ok : SearchStatus::no_route, buffer_[2]};
      counters_.profile_evaluations += static_cast<std::uint64_t>(buffer_[3]);
      counters_.integration_steps += static_cast<std::uint64_t>(buffer_[4]);
      ++done;
      ++mission_rounds_;
      if (progress) progress->on_departures(done, departures.size());
      busy[static_cast<std::size_t>(worker)] = 0;
      if (next < departures.size()) hand_out(worker);
    }
    if (config_.idle.kind == IdlePolicy::Kind::sleep) broadcast(tag_sleep);
    busy.clear();
    return out;
  }

  void shutdown() override {
    if (stopped_) return;
    if (!failed_) drain_backups();
    stopped_ = true;
    if (profiling()) {
      std::fprintf(stderr,
                   "mpi-profile master: search %.4f s, waiting %.4f s in %llu waits, %llu sleeps, %llu bundles, "
                   "%llu tickets, cpu %.4f s (%.4f s in searches), %llu backup bundles, %llu answers dropped\n",
                   profile_.search_seconds, profile_.wait_seconds,
                   static_cast<unsigned long long>(profile_.blocking_waits),
                   static_cast<unsigned long long>(profile_.sleeps), static_cast<unsigned long long>(profile_.bundles),
                   static_cast<unsigned long long>(submitted_), process_cpu_seconds(), profile_.search_cpu,
                   static_cast<unsigned long long>(profile_.backups),
                   static_cast<unsigned long long>(profile_.backups_dropped));
    }
    broadcast(tag_stop);
    for (int w = 1; w < ranks_; ++w) {
      // Results of an aborted round may still be queued ahead of the answer.
      receive(tag_stopped, w);
      worker_cpu_ += buffer_.empty() ? 0.0 : buffer_[0];
    }
  }

 private:
  void broadcast(int tag) {
    for (int w = 1; w < ranks_; ++w) send_signal(w, tag);
  }

  // "rank 2" or "ranks 1, 3": the workers the master waits on (work in flight).
  std::string waiting_ranks() const {
    std::vector<int> ranks;
    for (int w = 1; w < ranks_; ++w) {
      const auto i = static_cast<std::size_t>(w);
      if (!pending_[i].empty() || (i < sweep_busy_.size() && sweep_busy_[i] != 0)) ranks.push_back(w);
    }
    if (ranks.empty()) {
      for (int w = 1; w < ranks_; ++w) ranks.push_back(w);
    }
    std::string text = ranks.size() == 1 ? "rank " : "ranks ";
    for (std::size_t k = 0; k < ranks.size(); ++k) text += (k ? ", " : "") + std::to_string(ranks[k]);
    return text;
  }

  // Waits for a message with `tag` (from `source`, or anyone). With a core of
  // its own the master spins: the least latency. When ranks outnumber cores it
  // sleeps between probes after a short spin, because a spinning or yielding
  // process stays runnable and takes a share of a core from the workers for
  // the whole round; each wake-up also preempts a worker, so the sleeps are
  // long (oversubscribed_sleep_us) and the workers' queues deep enough
  // (in_flight_limit_) that nobody starves meanwhile. Fails on a worker error
  // or when no message arrives within the timeout.
  int receive(int tag, int source = MPI_ANY_SOURCE, bool block = true) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.worker_timeout_s);
    std::uint64_t idle_polls = 0;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        if (status.MPI_TAG == tag_error) {
          int length = 0;
          MPI_Get_count(&status, MPI_CHAR, &length);
          std::string text(static_cast<std::size_t>(length), '\0');
          MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, tag_error, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          abandon();  // a failed worker cannot be stopped politely
          throw Error(ErrorCode::worker_failed,
                      "MPI worker rank " + std::to_string(status.MPI_SOURCE) + " failed: " + text);
        }
        int count = 0;
        MPI_Get_count(&status, MPI_DOUBLE, &count);
        buffer_.resize(static_cast<std::size_t>(count));
        MPI_Recv(buffer_.data(), count, MPI_DOUBLE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        if (status.MPI_TAG == tag) return status.MPI_SOURCE;
        continue;  // a stale result while stopping: drop it
      }
      if (!block) return -1;
      ++idle_polls;
      if (oversubscribed_ ? idle_polls > 64 : idle_polls > 20000000) {
        ++profile_.sleeps;
        std::this_thread::sleep_for(std::chrono::microseconds(idle_polls < 200000 ? oversubscribed_sleep_us : 1000));
      }
      if ((idle_polls & 255u) == 0 && std::chrono::steady_clock::now() > deadline) {
        abandon();
        std::ostringstream msg;
        msg << "no answer from MPI worker " << (source == MPI_ANY_SOURCE ? waiting_ranks() : "rank " + std::to_string(source))
            << " within " << config_.worker_timeout_s << " s (lost worker; see --worker-timeout)";
        throw Error(ErrorCode::worker_failed, msg.str());
      }
    }
  }

  // A batch of chunks in the master's hands, in ticket order. Its chunks are
  // dealt as workers have room (in_flight_limit_ bundles each, largest chunks
  // first), and each answer is met with the next bundle of whatever batch is
  // next. Submitted batches own their layout and are reduced into `costs`
  // when complete; a synchronous round's layout belongs to its caller.
  struct Job {
    std::unique_ptr<parallel::SplitBatch> own;
    std::span<const parallel::EdgeJob> edges;
    std::span<const parallel::ProfileChunk> chunks;
    std::span<double> times;
    std::span<EdgeCost> costs;
    std::span<const int> steps;  // estimated steps per edge: bundles by cost (empty: bundle_ chunks each)
    double bundle_cost = 0.0;    // steps x profiles a bundle aims at
    std::vector<char> answered;  // by a bundle's first chunk: its answer is in (jobs with steps)
    std::size_t next = 0;        // first chunk not dealt yet
    std::size_t remaining = 0;   // chunks not answered yet
  };
  // A bundle of chunks [first, end) of one job, in flight to a worker.
  struct Bundle {
    Ticket ticket = 0;
    std::size_t first = 0;
    std::size_t end = 0;
    MPI_Request request = MPI_REQUEST_NULL;
    std::vector<double> message;
    bool backed_up = false;  // a copy went to another worker (or this is the copy)
  };

  [[nodiscard]] bool done(Ticket ticket) const {
    return ticket < first_ticket_ || jobs_[static_cast<std::size_t>(ticket - first_ticket_)].remaining == 0;
  }

  Ticket enqueue(std::span<const parallel::EdgeJob> edges, std::span<const parallel::ProfileChunk> chunks,
                 std::span<double> times, std::span<EdgeCost> costs, std::unique_ptr<parallel::SplitBatch> own,
                 std::span<const int> steps = {}) {
    double bundle_cost = 0.0;
    if (!steps.empty()) {
      // A batch goes out in about bundles_per_worker bundles per worker: one
      // message per chunk (an edge) cost the master more than the workers'
      // gain from the finer balance (docs/parallel.md, "Where the time goes").
      double total = 0.0;
      for (const parallel::ProfileChunk& c : chunks) total += parallel::WorkSplitter::chunk_cost(steps, c);
      bundle_cost = total / static_cast<double>(bundles_per_worker * config_.workers);
    }
    jobs_.push_back(Job{std::move(own), edges, chunks, times, costs, steps, bundle_cost,
                        std::vector<char>(steps.empty() ? 0 : chunks.size(), 0), 0, chunks.size()});
    const Ticket ticket = first_ticket_ + jobs_.size() - 1;
    if (chunks.empty()) finish(jobs_.back());
    deal();
    retire_finished();
    return ticket;
  }

  // Hands out chunks while some worker has room, to the one with the fewest
  // bundles in flight (the lowest rank on ties).
  void deal() {
    while (undealt_ < jobs_.size()) {
      Job& job = jobs_[undealt_];
      if (job.next == job.chunks.size()) {
        ++undealt_;
        continue;
      }
      int worker = -1;
      for (int w = 1; w < ranks_; ++w) {
        const std::size_t depth = pending_[static_cast<std::size_t>(w)].size();
        if (depth < static_cast<std::size_t>(in_flight_limit_) &&
            (worker < 0 || depth < pending_[static_cast<std::size_t>(worker)].size())) {
          worker = w;
        }
      }
      if (worker < 0) return;
      hand_out(worker, job, first_ticket_ + undealt_);
    }
  }

  void hand_out(int worker, Job& job, Ticket ticket) {
    // At least bundle_ chunks (a hybrid rank's threads); by cost when the
    // job has estimates (chunks are sorted largest first, so later bundles hold more of them).
    const std::size_t end = job.steps.empty() ? std::min(job.chunks.size(), job.next + bundle_)
                                              : parallel::WorkSplitter::bundle_end(job.steps, job.chunks, job.next,
                                                                                   bundle_, job.bundle_cost);
    Bundle bundle{ticket, job.next, end, MPI_REQUEST_NULL, take_buffer()};
    for (std::size_t i = job.next; i < end; ++i) {
      const parallel::ProfileChunk& c = job.chunks[i];
      const parallel::EdgeJob& e = job.edges[c.edge];
      bundle.message.insert(bundle.message.end(), {e.from.x, e.from.y, e.to.x, e.to.y, e.depart,
                                                   static_cast<double>(c.first), static_cast<double>(c.count),
                                                   e.cutoff, static_cast<double>(e.scenario)});
    }
    // Non-blocking: a large bundle goes by rendezvous, and a blocking send
    // would deadlock against a worker that is sending a large result.
    MPI_Isend(bundle.message.data(), static_cast<int>(bundle.message.size()), MPI_DOUBLE, worker, tag_task,
              MPI_COMM_WORLD, &bundle.request);
    pending_[static_cast<std::size_t>(worker)].push_back(std::move(bundle));
    job.next = end;
    ++profile_.bundles;
  }

  // Takes in one worker's answer (waiting for it if `block`); false if none
  // was there.
  bool take_result(bool block) {
    const int worker = receive(tag_result, MPI_ANY_SOURCE, block);
    if (worker < 0) return false;
    auto& queue = pending_[static_cast<std::size_t>(worker)];
    Bundle answered = std::move(queue.front());
    queue.pop_front();
    MPI_Wait(&answered.request, MPI_STATUS_IGNORE);  // the worker has it, so this returns at once
    spare_buffers_.push_back(std::move(answered.message));
    // The second answer to a backed-up bundle: its job may be finished, its
    // layout reused; the first answer's times and counters were taken.
    const auto index = static_cast<std::size_t>(answered.ticket - first_ticket_);
    if (answered.backed_up && (answered.ticket < first_ticket_ || jobs_[index].remaining == 0 ||
                               jobs_[index].answered[answered.first] != 0)) {
      ++profile_.backups_dropped;
      deal();
      return true;
    }
    Job& job = jobs_[index];
    if (!job.answered.empty()) job.answered[answered.first] = 1;
    std::size_t offset = 0;
    for (std::size_t i = answered.first; i < answered.end; ++i) {
      const parallel::ProfileChunk& c = job.chunks[i];
      const std::size_t base = static_cast<std::size_t>(c.edge) * traverser_.profile_count() + c.first;
      for (std::uint32_t k = 0; k < c.count; ++k) job.times[base + k] = buffer_[offset++];
    }
    counters_.profile_evaluations += static_cast<std::uint64_t>(buffer_[offset]);
    counters_.integration_steps += static_cast<std::uint64_t>(buffer_[offset + 1]);
    job.remaining -= answered.end - answered.first;
    if (job.remaining == 0) finish(job);
    deal();
    retire_finished();
    return true;
  }

  // Backup tasks: when everything submitted is dealt and a worker has
  // nothing left while the master waits for `ticket`, that worker gets a copy
  // of the first unanswered bundle of the ticket that another worker holds
  // (slowed by sharing its core, it would keep the idle one waiting).
  // Whichever answer arrives first is taken, the other dropped; a bundle's
  // times and counters are a pure function of its tasks, so results and
  // counters do not depend on which. Expansion-level jobs only (with steps).
  void back_up(Ticket ticket) {
    if (undealt_ < jobs_.size() || ticket < first_ticket_) return;
    const Job& job = jobs_[static_cast<std::size_t>(ticket - first_ticket_)];
    if (job.answered.empty() || job.remaining == 0) return;
    for (int idle = 1; idle < ranks_; ++idle) {
      if (!pending_[static_cast<std::size_t>(idle)].empty()) continue;
      Bundle* original = nullptr;
      for (int w = 1; w < ranks_ && original == nullptr; ++w) {
        for (Bundle& b : pending_[static_cast<std::size_t>(w)]) {
          if (b.ticket == ticket && !b.backed_up && job.answered[b.first] == 0) {
            original = &b;
            break;
          }
        }
      }
      if (original == nullptr) return;
      original->backed_up = true;
      Bundle copy{ticket, original->first, original->end, MPI_REQUEST_NULL, take_buffer(), true};
      copy.message.assign(original->message.begin(), original->message.end());
      MPI_Isend(copy.message.data(), static_cast<int>(copy.message.size()), MPI_DOUBLE, idle, tag_task, MPI_COMM_WORLD,
                &copy.request);
      pending_[static_cast<std::size_t>(idle)].push_back(std::move(copy));
      ++profile_.backups;
    }
  }

  // Takes in the answers still due to backed-up bundles whose jobs are done.
  void drain_backups() {
    for (;;) {
      bool due = false;
      for (const auto& queue : pending_) due = due || !queue.empty();
      if (!due) return;
      take_result(true);
    }
  }

  void finish(Job& job) {
    if (job.own) {
      job.own->reduce(job.costs, static_cast<std::uint32_t>(traverser_.profile_count()));
      spare_batches_.push_back(std::move(job.own));
    }
    // Its layout may be reused from here on: keep no view of it.
    job = Job{};
  }

  // After a worker failure the batches in flight are dropped: their costs
  // point into a search that is unwinding. Bundles still being sent keep
  // their buffers (pending_); the run ends anyway.
  void abandon() {
    stopped_ = true;
    failed_ = true;
    jobs_.clear();
    undealt_ = 0;
  }
  void check_usable() const {
    if (failed_) throw Error(ErrorCode::worker_failed, "MPI executor: a worker failed earlier; it cannot be used again");
    if (grid_ == nullptr) throw Error(ErrorCode::internal, "executor: begin_search was not called");
  }

  // Finished jobs leave the front of the queue (tickets below first_ticket_ are done).
  void retire_finished() {
    while (!jobs_.empty() && jobs_.front().remaining == 0 && undealt_ > 0) {
      jobs_.pop_front();
      ++first_ticket_;
      --undealt_;
    }
  }

  std::unique_ptr<parallel::SplitBatch> take_batch() {
    if (spare_batches_.empty()) return std::make_unique<parallel::SplitBatch>();
    std::unique_ptr<parallel::SplitBatch> b = std::move(spare_batches_.back());
    spare_batches_.pop_back();
    return b;
  }

  std::vector<double> take_buffer() {
    if (spare_buffers_.empty()) return {};
    std::vector<double> b = std::move(spare_buffers_.back());
    spare_buffers_.pop_back();
    b.clear();
    return b;
  }

  const EdgeTraverser& traverser_;
  ExecutorConfig config_;
  int ranks_;
  bool oversubscribed_;
  int in_flight_limit_ = 2;
  std::size_t bundle_ = 1;
  const NodePositions* grid_ = nullptr;
  bool stopped_ = false;
  bool failed_ = false;
  double worker_cpu_ = 0.0;
  std::uint64_t mission_rounds_ = 0;
  std::uint64_t scenario_rounds_ = 0;
  TraverseCounters counters_;
  parallel::BatchSplitter splitter_;
  std::uint64_t submitted_ = 0;
  std::deque<Job> jobs_;
  Ticket first_ticket_ = 1;  // ticket of jobs_.front(); 0 is always done
  std::size_t undealt_ = 0;  // jobs_[undealt_] is the first with chunks not dealt yet
  std::vector<double> buffer_;
  std::vector<int> round_steps_;  // a synchronous round's estimated steps per edge
  std::vector<std::deque<Bundle>> pending_;
  std::vector<int> sweep_busy_;  // per rank: 1 + the departure it plans, 0 when idle
  std::vector<std::vector<double>> spare_buffers_;
  std::vector<std::unique_ptr<parallel::SplitBatch>> spare_batches_;
  struct Profile {
    double search_begin = 0.0;
    double cpu_begin = 0.0;
    double search_cpu = 0.0;
    double search_seconds = 0.0;
    double wait_seconds = 0.0;
    std::uint64_t blocking_waits = 0;
    std::uint64_t sleeps = 0;
    std::uint64_t bundles = 0;
    std::uint64_t backups = 0;
    std::uint64_t backups_dropped = 0;
  } profile_;
};

// One worker rank.
class MpiWorker {
 public:
  // `planner`: the missions level's (null for <scenarios>); `traversers`:
  // one per scenario (the planner's alone otherwise).
  MpiWorker(const Planner* planner, std::vector<const EdgeTraverser*> traversers, const ExecutorConfig& config,
            int rank)
      : planner_(planner), traversers_(std::move(traversers)), config_(config), rank_(rank),
        scenario_worker_(planner == nullptr),
        sleeping_(config.idle.kind == IdlePolicy::Kind::sleep),
        arena_(std::max(1, config.threads_per_worker)) {}

  void serve() {
    for (;;) {
      MPI_Status status;
      const double t0 = profiling() ? now_seconds() : 0.0;
      MPI_Message message = wait_for_message(status);
      if (profiling()) {
        const double idle = now_seconds() - t0;
        profile_.idle_seconds += idle;
        if (idle > 20e-6) ++profile_.starved;
      }
      int count = 0;
      MPI_Get_count(&status, MPI_DOUBLE, &count);
      buffer_.resize(static_cast<std::size_t>(count));
      MPI_Mrecv(buffer_.data(), count, MPI_DOUBLE, &message, MPI_STATUS_IGNORE);
      switch (status.MPI_TAG) {
        case tag_wake: sleeping_ = false; break;
        case tag_sleep: sleeping_ = config_.idle.kind == IdlePolicy::Kind::sleep; break;
        case tag_task: {
          const double t1 = profiling() ? now_seconds() : 0.0;
          guarded([&] { compute_tasks(); });
          if (profiling()) {
            if (profile_.first_task == 0.0) {
              profile_.first_task = t1;
              profile_.cpu_first_task = process_cpu_seconds();
            }
            profile_.last_task = now_seconds();
            profile_.cpu_last_task = process_cpu_seconds();
            profile_.compute_seconds += profile_.last_task - t1;
            ++profile_.bundles;
            profile_.chunks += buffer_.size() / doubles_per_chunk;
          }
          break;
        }
        case tag_mission: guarded([&] { plan_mission(); }); break;
        case tag_stop:
          complete_sends();
          if (profiling()) {
            std::fprintf(stderr,
                         "mpi-profile worker %d: computing %.4f s of %.4f s from first to last task, "
                         "waiting for work %.4f s (%llu waits over 20 us), "
                         "%llu bundles, %llu chunks, cpu %.4f s (%.4f s from first to last task)\n",
                         rank_, profile_.compute_seconds, profile_.last_task - profile_.first_task,
                         profile_.idle_seconds,
                         static_cast<unsigned long long>(profile_.starved),
                         static_cast<unsigned long long>(profile_.bundles),
                         static_cast<unsigned long long>(profile_.chunks), process_cpu_seconds(),
                         profile_.cpu_last_task - profile_.cpu_first_task);
          }
          send_doubles({process_cpu_seconds()}, 0, tag_stopped);
          return;
        default: break;
      }
    }
  }

 private:
  // Busy: a blocking probe (Open MPI polls inside it). Sleeping: the paper's
  // non-blocking probe with a sleep between polls. Matched probes, so the
  // receive need not match the message again.
  MPI_Message wait_for_message(MPI_Status& status) {
    MPI_Message message = MPI_MESSAGE_NULL;
    if (!sleeping_) {
      // Also when ranks outnumber cores: sleeping between probes there (16
      // probes, then 50 us sleeps) helped under other processes' load but
      // cost 3 % of the search with a core free (docs/parallel.md).
      MPI_Mprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &message, &status);
      return message;
    }
    for (;;) {
      int flag = 0;
      MPI_Improbe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &message, &status);
      if (flag) return message;
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(config_.idle.sleep_ms));
    }
  }

  template <class Work>
  void guarded(Work&& work) {
    try {
      work();
    } catch (const std::exception& e) {
      const std::string text = e.what();
      MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag_error, MPI_COMM_WORLD);
    }
  }

  void count_task() {
    ++tasks_done_;
    if (rank_ != 1 || config_.fault.kind == FaultInjection::Kind::none ||
        config_.fault.kind == FaultInjection::Kind::slow || tasks_done_ != config_.fault.after_tasks) {
      return;
    }
    switch (config_.fault.kind) {
      case FaultInjection::Kind::throw_error:
        throw Error(ErrorCode::worker_failed, "injected fault after " + std::to_string(tasks_done_) + " tasks");
      case FaultInjection::Kind::hang:
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
      case FaultInjection::Kind::exit_process:
        std::_Exit(17);
      case FaultInjection::Kind::kill_process:
        std::raise(SIGKILL);  // as the kernel's OOM killer would
        break;
      case FaultInjection::Kind::none:
      case FaultInjection::Kind::slow:
        break;
    }
  }

  void compute_tasks() {
    if (rank_ == 1 && config_.fault.kind == FaultInjection::Kind::slow) {
      std::this_thread::sleep_for(std::chrono::milliseconds(config_.fault.after_tasks));  // a worker on a busy core
    }
    const std::size_t chunks = buffer_.size() / doubles_per_chunk;
    offsets_.assign(chunks + 1, 0);
    for (std::size_t i = 0; i < chunks; ++i) {
      const double* d = &buffer_[i * doubles_per_chunk];
      // Checked before any cast: a negative or fractional double cast to an
      // index is undefined, and a profile range past the end would overrun.
      if (!(d[8] >= 0.0 && d[8] < static_cast<double>(traversers_.size()) && d[8] == std::floor(d[8]))) {
        throw Error(ErrorCode::internal, "MPI worker: a task names a scenario this worker does not have");
      }
      const double profiles = static_cast<double>(traversers_[static_cast<std::size_t>(d[8])]->profile_count());
      if (!(d[5] >= 0.0 && d[6] >= 0.0 && d[5] == std::floor(d[5]) && d[6] == std::floor(d[6]) &&
            d[5] + d[6] <= profiles)) {
        throw Error(ErrorCode::internal, "MPI worker: a task's profile range is outside the profiles");
      }
      offsets_[i + 1] = offsets_[i] + static_cast<std::size_t>(d[6]);
    }
    result_.assign(offsets_[chunks] + 2, 0.0);
    TraverseCounters counters;
    const auto one = [&](std::size_t i, TraverseCounters& c) {
      const double* d = &buffer_[i * doubles_per_chunk];
      const auto first = static_cast<std::size_t>(d[5]);
      const auto count = static_cast<std::size_t>(d[6]);
      const EdgeTraverser& traverser = *traversers_[static_cast<std::size_t>(d[8])];
      // The robust search's flights report bounds past their cut-offs (its
      // flight memory keeps them), as the local scenario executors do.
      traverser.travel_times({d[0], d[1]}, {d[2], d[3]}, d[4], first, {&result_[offsets_[i]], count}, c, d[7],
                             scenario_worker_);
    };
    for (std::size_t i = 0; i < chunks; ++i) count_task();
    if (chunks > 1 && config_.threads_per_worker > 1) {
      std::vector<TraverseCounters> per_chunk(chunks);
      AUVPLAN_TSAN_BEGIN_ROUND();
      arena_.execute([&] {
        tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t i) {
          AUVPLAN_TSAN_BEGIN_TASK();
          one(i, per_chunk[i]);
          AUVPLAN_TSAN_END_TASK();
        });
      });
      AUVPLAN_TSAN_END_ROUND();
      for (const auto& c : per_chunk) counters += c;
    } else {
      for (std::size_t i = 0; i < chunks; ++i) one(i, counters);
    }
    result_[offsets_[chunks]] = static_cast<double>(counters.profile_evaluations);
    result_[offsets_[chunks] + 1] = static_cast<double>(counters.integration_steps);
    send_result();
  }

  // Results go out non-blocking: a blocking send of a message that does not
  // fit the shared-memory fast path waits for the master to make progress,
  // and a master that shares cores with its workers may be asleep
  // (docs/parallel.md). The buffers are recycled once their sends complete.
  void send_result() {
    Outgoing out{MPI_REQUEST_NULL, std::move(result_)};
    MPI_Isend(out.data.data(), static_cast<int>(out.data.size()), MPI_DOUBLE, 0, tag_result, MPI_COMM_WORLD,
              &out.request);
    outgoing_.push_back(std::move(out));
    result_ = take_result_buffer();
  }
  std::vector<double> take_result_buffer() {
    while (!outgoing_.empty()) {
      int flag = 0;
      MPI_Test(&outgoing_.front().request, &flag, MPI_STATUS_IGNORE);
      if (!flag) break;
      spare_results_.push_back(std::move(outgoing_.front().data));
      outgoing_.pop_front();
    }
    if (spare_results_.empty()) return {};
    std::vector<double> b = std::move(spare_results_.back());
    spare_results_.pop_back();
    return b;
  }
  void complete_sends() {
    for (Outgoing& out : outgoing_) MPI_Wait(&out.request, MPI_STATUS_IGNORE);
    outgoing_.clear();
  }

  void plan_mission() {
    count_task();
    if (planner_ == nullptr) throw Error(ErrorCode::internal, "MPI worker: no planner for the missions level");
    PlanRequest request;
    request.depart_time = buffer_.at(0);
    if (buffer_.at(1) != 0.0) request.start = Vec2{buffer_.at(2), buffer_.at(3)};
    const PlanResult r = planner_->plan(request);
    send_doubles({r.depart_time, r.status == SearchStatus::ok ? 0.0 : 1.0, r.travel_time,
                  static_cast<double>(r.stats.profile_evaluations), static_cast<double>(r.stats.integration_steps)},
                 0, tag_mission_result);
  }

  const Planner* planner_;
  std::vector<const EdgeTraverser*> traversers_;
  ExecutorConfig config_;
  int rank_;
  bool scenario_worker_;  // serves the robust search (no planner)
  bool sleeping_;
  tbb::task_arena arena_;
  std::uint64_t tasks_done_ = 0;
  std::vector<double> buffer_;
  std::vector<double> result_;
  std::vector<std::size_t> offsets_;
  struct Outgoing {
    MPI_Request request = MPI_REQUEST_NULL;
    std::vector<double> data;
  };
  std::deque<Outgoing> outgoing_;
  std::vector<std::vector<double>> spare_results_;
  struct Profile {
    double compute_seconds = 0.0;
    double idle_seconds = 0.0;
    double first_task = 0.0;
    double last_task = 0.0;
    double cpu_first_task = 0.0;
    double cpu_last_task = 0.0;
    std::uint64_t starved = 0;
    std::uint64_t bundles = 0;
    std::uint64_t chunks = 0;
  } profile_;
};

// The scenario executor over MPI (missions with <scenarios>): the robust
// search's batches, cut into runs of consecutive profiles of one edge in one
// scenario (as the local scenario executors do; a pair's time does not depend
// on its run), flown by the workers, each holding every scenario's traverser.
class MpiScenarioMaster final : public MpiScenarioExecutor {
 public:
  MpiScenarioMaster(std::vector<const EdgeTraverser*> traversers, const ExecutorConfig& config, int ranks,
                    bool oversubscribed)
      : traversers_(std::move(traversers)), master_(*traversers_.front(), config, ranks, oversubscribed) {}

  void begin_search(std::span<const Vec2> positions) override {
    nodes_.positions.assign(positions.begin(), positions.end());
    master_.begin_search(nodes_);
  }
  // Idle workers sleep through the master-only phases (refinement, reporting).
  void end_search() override { master_.end_search(); }
  TraverseCounters counters() const override { return master_.counters(); }
  const ExecutorConfig& config() const override { return master_.config(); }
  void for_each(std::size_t count, const std::function<void(std::size_t)>& job) override {
    for (std::size_t i = 0; i < count; ++i) job(i);  // on the master: the workers serve flights only
  }
  void shutdown() override { master_.shutdown(); }
  double worker_cpu_seconds() const override { return master_.worker_cpu_seconds(); }

  void evaluate(std::size_t scenario, std::span<const ScenarioEdgeTask> tasks, std::span<double> arrivals) override {
    scenarios_.assign(tasks.size(), static_cast<std::uint32_t>(scenario));
    evaluate_mixed(scenarios_, tasks, arrivals);
  }
  void evaluate_mixed(std::span<const std::uint32_t> scenarios, std::span<const ScenarioEdgeTask> tasks,
                      std::span<double> arrivals) override {
    const std::size_t P = traversers_.front()->profile_count();
    edges_.clear();
    chunks_.clear();
    first_task_.clear();
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const ScenarioEdgeTask& t = tasks[i];
      if (scenarios[i] >= traversers_.size()) throw Error(ErrorCode::internal, "scenario executor: no such scenario");
      if (t.from >= nodes_.positions.size() || t.to >= nodes_.positions.size()) {
        throw Error(ErrorCode::internal, "scenario executor: begin_search was not called for this graph");
      }
      if (!chunks_.empty()) {
        parallel::ProfileChunk& last = chunks_.back();
        const ScenarioEdgeTask& p = tasks[i - 1];
        if (edges_.back().scenario == scenarios[i] && p.from == t.from && p.to == t.to && p.depart == t.depart &&
            p.cutoff == t.cutoff && p.profile + 1 == t.profile) {
          ++last.count;
          continue;
        }
      }
      edges_.push_back({nodes_.positions[t.from], nodes_.positions[t.to], t.depart, t.cutoff, scenarios[i]});
      chunks_.push_back({static_cast<std::uint32_t>(edges_.size() - 1), t.profile, 1});
      first_task_.push_back(i);
    }
    times_.assign(edges_.size() * P, infeasible_time);
    master_.run_chunks(edges_, chunks_, times_);
    for (std::size_t e = 0; e < chunks_.size(); ++e) {
      const parallel::ProfileChunk& c = chunks_[e];
      for (std::uint32_t j = 0; j < c.count; ++j) {
        const std::size_t i = first_task_[e] + j;
        arrivals[i] = tasks[i].depart + times_[e * P + c.first + j];  // as the local executors
      }
    }
  }

 private:
  struct Positions final : NodePositions {
    std::vector<Vec2> positions;
    Vec2 position(NodeId id) const override { return positions[id]; }
  };
  std::vector<const EdgeTraverser*> traversers_;
  MpiMaster master_;
  Positions nodes_;
  std::vector<std::uint32_t> scenarios_;
  std::vector<parallel::EdgeJob> edges_;
  std::vector<parallel::ProfileChunk> chunks_;
  std::vector<std::size_t> first_task_;
  std::vector<double> times_;
};

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  // Ranks on this node (collective: every rank builds a session).
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  int node_ranks = 1;
  MPI_Comm_size(node, &node_ranks);
  MPI_Comm_free(&node);
  oversubscribed_ = node_ranks > static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::abort(int exit_code) const {
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}

std::unique_ptr<MpiExecutor> make_mpi_executor(const MpiSession& session, const EdgeTraverser& traverser,
                                               const ExecutorConfig& config) {
  if (!session.is_master()) throw Error(ErrorCode::internal, "make_mpi_executor: only rank 0 is the master");
  return std::make_unique<MpiMaster>(traverser, config, session.size(), session.oversubscribed());
}

void serve_mpi_worker(const MpiSession& session, const Planner& planner, const ExecutorConfig& config) {
  MpiWorker worker(&planner, {&planner.traverser()}, config, session.rank());
  worker.serve();
}

int mpi_noop(int argc, char** argv) {
  MpiSession session(argc, argv);
  return 0;
}

std::unique_ptr<MpiScenarioExecutor> make_mpi_scenario_executor(const MpiSession& session,
                                                               std::vector<const EdgeTraverser*> traversers,
                                                               const ExecutorConfig& config) {
  if (!session.is_master()) throw Error(ErrorCode::internal, "make_mpi_scenario_executor: only rank 0 is the master");
  if (traversers.empty()) throw Error(ErrorCode::internal, "scenario executor: no scenario");
  return std::make_unique<MpiScenarioMaster>(std::move(traversers), config, session.size(), session.oversubscribed());
}

void serve_mpi_scenario_worker(const MpiSession& session, std::vector<const EdgeTraverser*> traversers,
                               const ExecutorConfig& config) {
  MpiWorker worker(nullptr, std::move(traversers), config, session.rank());
  worker.serve();
}

}  // namespace auvplan
