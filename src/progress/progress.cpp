#include "auvplan/progress.hpp"

#include <cmath>

namespace auvplan {

std::uint64_t estimated_settled_nodes(const Planner& planner, std::optional<Vec2> start_point) {
  const Mission& m = planner.mission();
  const Grid& grid = planner.grid();
  const Vec2 start = start_point.value_or(m.start);
  const Vec2 goal = m.goal;
  const double V = m.vehicle.speed;
  const double c = planner.field().speed_bound(m.region);
  // One spacing of slack keeps the nodes next to the straight line.
  const double reach = norm(goal - start) + m.grid.spacing;
  const double h_weight = m.search.algorithm == SearchAlgorithm::astar ? V / (V + c) : 0.0;
  std::uint64_t count = 0;
  for (NodeId u = 0; u < grid.node_count(); ++u) {
    if (grid.is_blocked(u)) continue;
    const Vec2 p = grid.position(u);
    const double length = norm(p - start) + h_weight * norm(goal - p);
    if (length <= reach) ++count;
  }
  return std::max<std::uint64_t>(count, 1);
}

std::string progress_line(std::uint64_t settled, std::uint64_t estimate, double elapsed_s) {
  char text[160];
  if (settled <= estimate) {
    const double fraction = static_cast<double>(settled) / static_cast<double>(std::max<std::uint64_t>(estimate, 1));
    const int percent = static_cast<int>(std::min(99.0, std::floor(100.0 * fraction)));
    if (settled > 0 && elapsed_s > 0.0) {
      const double left = elapsed_s * static_cast<double>(estimate - settled) / static_cast<double>(settled);
      std::snprintf(text, sizeof text, "%llu of ~%llu nodes settled (%d %%), %.1f s, about %.0f s left",
                    static_cast<unsigned long long>(settled), static_cast<unsigned long long>(estimate), percent,
                    elapsed_s, std::ceil(left));
    } else {
      std::snprintf(text, sizeof text, "%llu of ~%llu nodes settled (%d %%), %.1f s",
                    static_cast<unsigned long long>(settled), static_cast<unsigned long long>(estimate), percent,
                    elapsed_s);
    }
  } else {
    std::snprintf(text, sizeof text, "%llu nodes settled (estimate %llu passed), %.1f s",
                  static_cast<unsigned long long>(settled), static_cast<unsigned long long>(estimate), elapsed_s);
  }
  return text;
}

std::string refine_progress_line(std::uint64_t evaluations, std::uint64_t budget, double best_arrival,
                                 double elapsed_s) {
  char text[160];
  const double fraction =
      static_cast<double>(evaluations) / static_cast<double>(std::max<std::uint64_t>(budget, 1));
  const int percent = static_cast<int>(std::min(100.0, std::floor(100.0 * fraction)));
  std::snprintf(text, sizeof text, "refining: %llu of at most %llu edges (%d %%), best arrival %.6g, %.1f s",
                static_cast<unsigned long long>(evaluations), static_cast<unsigned long long>(budget), percent,
                best_arrival, elapsed_s);
  return text;
}

std::string departures_progress_line(std::size_t done, std::size_t total, double elapsed_s) {
  char text[160];
  const int percent = static_cast<int>(std::floor(100.0 * static_cast<double>(done) /
                                                  static_cast<double>(std::max<std::size_t>(total, 1))));
  if (done > 0 && done < total && elapsed_s > 0.0) {
    const double left = elapsed_s * static_cast<double>(total - done) / static_cast<double>(done);
    std::snprintf(text, sizeof text, "departures: %zu of %zu planned (%d %%), %.1f s, about %.0f s left", done, total,
                  percent, elapsed_s, std::ceil(left));
  } else {
    std::snprintf(text, sizeof text, "departures: %zu of %zu planned (%d %%), %.1f s", done, total, percent,
                  elapsed_s);
  }
  return text;
}

ProgressReporter::ProgressReporter(std::FILE* out, bool terminal, std::uint64_t estimate)
    : out_(out), terminal_(terminal), estimate_(estimate) {}

ProgressReporter::~ProgressReporter() {
  if (shown_ && terminal_) std::fputc('\n', out_);
}

void ProgressReporter::next_search(std::string label) {
  label_ = std::move(label);
  search_start_ = std::chrono::steady_clock::now();
  refine_start_.reset();
}

void ProgressReporter::on_progress(std::uint64_t expanded, std::uint64_t /*nodes*/) {
  const auto now = std::chrono::steady_clock::now();
  show(progress_line(expanded, estimate_, std::chrono::duration<double>(now - search_start_).count()));
}

void ProgressReporter::on_refine(std::uint64_t evaluations, std::uint64_t budget, double best_arrival) {
  const auto now = std::chrono::steady_clock::now();
  if (!refine_start_) refine_start_ = now;
  show(refine_progress_line(evaluations, budget, best_arrival,
                            std::chrono::duration<double>(now - *refine_start_).count()));
}

void ProgressReporter::on_departures(std::size_t done, std::size_t total) {
  const auto now = std::chrono::steady_clock::now();
  show(departures_progress_line(done, total, std::chrono::duration<double>(now - start_).count()));
}

void ProgressReporter::on_search(std::size_t index, std::size_t total) {
  next_search("departure " + std::to_string(index) + " of " + std::to_string(total));
}

void ProgressReporter::show(const std::string& text) {
  const auto now = std::chrono::steady_clock::now();
  const double total = std::chrono::duration<double>(now - start_).count();
  const auto interval = terminal_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(1000);
  if (total < 1.0 || now - last_ < interval) return;
  last_ = now;
  const std::string line = "auvplan: " + (label_.empty() ? std::string() : label_ + ": ") + text;
  if (terminal_) {
    std::fprintf(out_, "\r%s   ", line.c_str());
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
  shown_ = true;
}

}  // namespace auvplan
