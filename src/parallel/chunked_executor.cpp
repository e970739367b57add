#include "parallel/chunked_executor.hpp"

#include <algorithm>


namespace auvplan::parallel {

std::uint32_t WorkSplitter::rounds_per_edge(std::uint32_t profiles, std::uint32_t workers) {
  return (profiles + workers - 1) / workers;
}

void WorkSplitter::profile_round(std::uint32_t edge, std::uint32_t round, std::uint32_t profiles,
                                 std::uint32_t workers, std::vector<ProfileChunk>& out) {
  out.clear();
  const std::uint32_t first = round * workers;
  for (std::uint32_t p = first; p < std::min(profiles, first + workers); ++p) out.push_back({edge, p, 1});
}

void WorkSplitter::expansion_chunks(std::span<const int> edge_steps, std::uint32_t profiles, std::uint32_t workers,
                                    std::vector<ProfileChunk>& out) {
  out.clear();
  const auto edges = static_cast<std::uint32_t>(edge_steps.size());
  if (edges == 0) return;
  const std::uint32_t wanted = 4 * workers;
  const std::uint32_t pieces = std::clamp<std::uint32_t>((wanted + edges - 1) / edges, 1, profiles);
  for (std::uint32_t e = 0; e < edges; ++e) {
    for (std::uint32_t k = 0; k < pieces; ++k) {
      const std::uint32_t first = profiles * k / pieces;
      const std::uint32_t last = profiles * (k + 1) / pieces;
      if (last > first) out.push_back({e, first, last - first});
    }
  }
  // Largest first (stable, so the order is reproducible).
  std::stable_sort(out.begin(), out.end(), [&](const ProfileChunk& a, const ProfileChunk& b) {
    return static_cast<long>(edge_steps[a.edge]) * a.count > static_cast<long>(edge_steps[b.edge]) * b.count;
  });
}

double WorkSplitter::chunk_cost(std::span<const int> edge_steps, const ProfileChunk& chunk) {
  return static_cast<double>(std::max(1, edge_steps[chunk.edge])) * static_cast<double>(chunk.count);
}

std::size_t WorkSplitter::bundle_end(std::span<const int> edge_steps, std::span<const ProfileChunk> chunks,
                                     std::size_t first, std::size_t min_chunks, double target_cost) {
  std::size_t end = std::min(chunks.size(), first + std::max<std::size_t>(1, min_chunks));
  double cost = 0.0;
  for (std::size_t i = first; i < end; ++i) cost += chunk_cost(edge_steps, chunks[i]);
  while (end < chunks.size() && cost + 0.5 * chunk_cost(edge_steps, chunks[end]) <= target_cost) {
    cost += chunk_cost(edge_steps, chunks[end]);
    ++end;
  }
  return end;
}

void SplitBatch::prepare(const NodePositions& grid, const EdgeTraverser& traverser, std::span<const EdgeTask> tasks) {
  edges.clear();
  steps.clear();
  chunks.clear();
  for (const EdgeTask& t : tasks) {
    const EdgeJob job{grid.position(t.from), grid.position(t.to), t.depart, t.cutoff};
    edges.push_back(job);
    steps.push_back(traverser.steps_for_length(norm(job.to - job.from)));
  }
  times.assign(tasks.size() * traverser.profile_count(), infeasible_time);
}

void SplitBatch::reduce(std::span<EdgeCost> costs, std::uint32_t profiles) const {
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const BestProfile best = best_of(std::span<const double>(times).subspan(e * profiles, profiles));
    costs[e] = {edges[e].depart + best.travel_time, best.profile};
  }
}

}  // namespace auvplan::parallel
