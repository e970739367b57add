// The part every executor shares: turning a batch of edges into rounds of
// (edge, profile range) chunks according to the level, and reducing the travel
// times to the best profile per edge in profile order (so the result does not
// depend on who computed what). Subclasses only run rounds.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "auvplan/parallel.hpp"

namespace auvplan::parallel {

/// One edge of the current batch, in frame coordinates.
struct EdgeJob {
  Vec2 from;
  Vec2 to;
  double depart = 0.0;
  double cutoff = infeasible_time;
};

/// A unit of work: profiles [first, first + count) of edge `edge`.
struct ProfileChunk {
  std::uint32_t edge = 0;
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

/// Splits a batch into chunks. `profiles` level: round r of edge e holds
/// profiles r*W .. r*W+W-1, one per worker. `expansion` level: every edge is
/// cut into enough pieces that there are about 4 chunks per worker, ordered
/// by estimated cost (integration steps x profiles), largest first, for balance.
class WorkSplitter {
 public:
  /// Chunks of the profiles level for one edge and one round.
  static void profile_round(std::uint32_t edge, std::uint32_t round, std::uint32_t profiles, std::uint32_t workers,
                            std::vector<ProfileChunk>& out);
  /// Number of rounds the profiles level needs per edge: ceil(P / W).
  static std::uint32_t rounds_per_edge(std::uint32_t profiles, std::uint32_t workers);
  /// All chunks of the expansion level; `edge_steps[e]` estimates edge e's integration steps.
  static void expansion_chunks(std::span<const int> edge_steps, std::uint32_t profiles, std::uint32_t workers,
                               std::vector<ProfileChunk>& out);
};

/// Turns batches into rounds of chunks and reduces the travel times to the
/// best profile per edge. Executors own one and say how to run a round.
class BatchSplitter {
 public:
  /// `run_round(edges, chunks, times)` must fill times[e * P + p] for every
  /// profile p of every chunk of edge e. `workers` is the dealing width of the
  /// profiles level; `expansion_parallelism` how many chunks the expansion
  /// level wants about 4 of per unit.
  template <class RunRound>
  void evaluate(const Grid& grid, const EdgeTraverser& traverser, ParallelLevel level, std::uint32_t workers,
                std::uint32_t expansion_parallelism, std::span<const EdgeTask> tasks, std::span<EdgeCost> costs,
                RunRound&& run_round) {
    const auto profiles = static_cast<std::uint32_t>(traverser.profile_count());
    prepare(grid, traverser, tasks);
    if (level == ParallelLevel::profiles) {
      const std::uint32_t rounds = WorkSplitter::rounds_per_edge(profiles, workers);
      for (std::uint32_t e = 0; e < edges_.size(); ++e) {
        for (std::uint32_t r = 0; r < rounds; ++r) {
          WorkSplitter::profile_round(e, r, profiles, workers, chunks_);
          run_round(std::span<const EdgeJob>(edges_), std::span<const ProfileChunk>(chunks_), std::span<double>(times_));
          ++rounds_;
        }
      }
    } else {
      WorkSplitter::expansion_chunks(steps_, profiles, expansion_parallelism, chunks_);
      run_round(std::span<const EdgeJob>(edges_), std::span<const ProfileChunk>(chunks_), std::span<double>(times_));
      ++rounds_;
    }
    reduce(tasks, costs, profiles);
  }

  [[nodiscard]] std::uint64_t rounds() const noexcept { return rounds_; }

 private:
  void prepare(const Grid& grid, const EdgeTraverser& traverser, std::span<const EdgeTask> tasks);
  void reduce(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs, std::uint32_t profiles) const;

  std::uint64_t rounds_ = 0;
  std::vector<EdgeJob> edges_;
  std::vector<int> steps_;
  std::vector<ProfileChunk> chunks_;
  std::vector<double> times_;
};

/// Computes one chunk with the traverser (the code every worker runs).
inline void compute_chunk(const EdgeTraverser& traverser, const EdgeJob& edge, const ProfileChunk& chunk,
                          std::span<double> times, TraverseCounters& counters) {
  const std::size_t base = static_cast<std::size_t>(chunk.edge) * traverser.profile_count() + chunk.first;
  traverser.travel_times(edge.from, edge.to, edge.depart, chunk.first, times.subspan(base, chunk.count), counters,
                         edge.cutoff);
}

}  // namespace auvplan::parallel
