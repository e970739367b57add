// The part every executor shares: turning a batch of edges into rounds of
// (edge, profile range) chunks according to the level, and reducing the travel
// times to the best profile per edge in profile order (so the result does not
// depend on who computed what). Subclasses only run rounds.
#pragma once

#include <cstddef>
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
  std::uint32_t scenario = 0;  // whose traverser flies it (missions with <scenarios>; else 0)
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
  /// Estimated cost of a chunk: edge steps (at least 1) x profiles.
  static double chunk_cost(std::span<const int> edge_steps, const ProfileChunk& chunk);
  /// The end of the bundle that starts at chunk `first`: at least `min_chunks`
  /// chunks (fewer only at the end), then more while the bundle's cost stays
  /// within `target_cost` (a chunk is taken if half of it still fits).
  static std::size_t bundle_end(std::span<const int> edge_steps, std::span<const ProfileChunk> chunks,
                                std::size_t first, std::size_t min_chunks, double target_cost);
};

/// One batch laid out for the workers: its edges, their estimated steps, its
/// chunks and the travel time of every (edge, profile).
struct SplitBatch {
  std::vector<EdgeJob> edges;
  std::vector<int> steps;
  std::vector<ProfileChunk> chunks;
  std::vector<double> times;  // times[e * P + p]

  /// Lays out `tasks` (chunks are left to the caller).
  void prepare(const NodePositions& grid, const EdgeTraverser& traverser, std::span<const EdgeTask> tasks);
  /// The best profile of every edge, in profile order.
  void reduce(std::span<EdgeCost> costs, std::uint32_t profiles) const;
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
  void evaluate(const NodePositions& grid, const EdgeTraverser& traverser, ParallelLevel level, std::uint32_t workers,
                std::uint32_t expansion_parallelism, std::span<const EdgeTask> tasks, std::span<EdgeCost> costs,
                RunRound&& run_round) {
    const auto profiles = static_cast<std::uint32_t>(traverser.profile_count());
    batch_.prepare(grid, traverser, tasks);
    const auto edges = std::span<const EdgeJob>(batch_.edges);
    if (level == ParallelLevel::profiles) {
      const std::uint32_t rounds = WorkSplitter::rounds_per_edge(profiles, workers);
      for (std::uint32_t e = 0; e < edges.size(); ++e) {
        for (std::uint32_t r = 0; r < rounds; ++r) {
          WorkSplitter::profile_round(e, r, profiles, workers, batch_.chunks);
          run_round(edges, std::span<const ProfileChunk>(batch_.chunks), std::span<double>(batch_.times));
          ++rounds_;
        }
      }
    } else {
      WorkSplitter::expansion_chunks(batch_.steps, profiles, expansion_parallelism, batch_.chunks);
      run_round(edges, std::span<const ProfileChunk>(batch_.chunks), std::span<double>(batch_.times));
      ++rounds_;
    }
    batch_.reduce(costs, profiles);
  }

  [[nodiscard]] std::uint64_t rounds() const noexcept { return rounds_; }

 private:
  std::uint64_t rounds_ = 0;
  SplitBatch batch_;
};

/// Computes one chunk with the traverser (the code every worker runs).
inline void compute_chunk(const EdgeTraverser& traverser, const EdgeJob& edge, const ProfileChunk& chunk,
                          std::span<double> times, TraverseCounters& counters) {
  const std::size_t base = static_cast<std::size_t>(chunk.edge) * traverser.profile_count() + chunk.first;
  traverser.travel_times(edge.from, edge.to, edge.depart, chunk.first, times.subspan(base, chunk.count), counters,
                         edge.cutoff);
}

}  // namespace auvplan::parallel
