// Search progress for people: settled nodes against an estimate of how many an
// A* search settles, with the time left.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "auvplan/geometry.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/search.hpp"

namespace auvplan {

/// About how many nodes a search of the mission settles. A* settles the nodes
/// u with g(u) + h(u) <= T, T the travel time, h = |u - goal| / (V + c) its
/// bound (c the current's speed bound). Taking g(u) ~ |start - u| / V and T ~
/// |start - goal| / V (still water) gives the oval |start - u| + |u - goal|
/// V / (V + c) <= |start - goal| (+ one spacing); Dijkstra (h = 0) settles the
/// disc |start - u| <= the same length. At least one node.
[[nodiscard]] std::uint64_t estimated_settled_nodes(const Planner& planner, std::optional<Vec2> start = std::nullopt);

/// "4928 of ~5200 nodes settled (95 %), 3.2 s, about 0.2 s left"; past the
/// estimate: "6100 nodes settled (estimate 5200 passed), 4.0 s".
[[nodiscard]] std::string progress_line(std::uint64_t settled, std::uint64_t estimate, double elapsed_s);

/// "refining: 1200 of at most 4352 edges (27 %), best arrival 7.91, 0.4 s":
/// the route refinement after the search (its budget bounds the work).
[[nodiscard]] std::string refine_progress_line(std::uint64_t evaluations, std::uint64_t budget, double best_arrival,
                                               double elapsed_s);

/// "departures: 3 of 12 planned (25 %), 4.0 s, about 12 s left": a sweep whose
/// searches run at once (the missions level).
[[nodiscard]] std::string departures_progress_line(std::size_t done, std::size_t total, double elapsed_s);

/// Writes progress_line (and, after the search, refine_progress_line) to a stream, at most every 200 ms (every second when
/// not a terminal, one line each) and only once a search has run a second.
class ProgressReporter final : public SearchProgress {
 public:
  ProgressReporter(std::FILE* out, bool terminal, std::uint64_t estimate);
  ~ProgressReporter() override;
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;
  /// Starts the count of a new search (a departure of a sweep), with a label
  /// such as "departure 3 of 12".
  void next_search(std::string label);
  void on_progress(std::uint64_t expanded, std::uint64_t nodes) override;
  void on_refine(std::uint64_t evaluations, std::uint64_t budget, double best_arrival) override;
  void on_departures(std::size_t done, std::size_t total) override;
  void on_search(std::size_t index, std::size_t total) override;  // next_search("departure I of N")

 private:
  // Writes a line under the rate limit (none in a run's first second).
  void show(const std::string& text);

  std::FILE* out_;
  bool terminal_;
  std::uint64_t estimate_;
  std::string label_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point search_start_ = start_;
  std::optional<std::chrono::steady_clock::time_point> refine_start_;  // the current search's refinement
  std::chrono::steady_clock::time_point last_{};
  bool shown_ = false;
};

}  // namespace auvplan
