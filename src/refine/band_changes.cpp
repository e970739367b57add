// Band choice with a cost per band change (include/auvplan/refine.hpp;
// docs/design.md, "Band changes").
#include <cmath>
#include <optional>

#include "auvplan/error.hpp"
#include "auvplan/refine.hpp"

namespace auvplan {

BandChoice choose_bands(const EdgeTraverser& traverser, std::span<const Vec2> points, double depart,
                        double change_cost, TraverseCounters& counters) {
  if (points.size() < 2) throw Error(ErrorCode::internal, "choose_bands: a route needs two points");
  if (!(change_cost >= 0.0) || !std::isfinite(change_cost)) {
    throw Error(ErrorCode::internal, "choose_bands: change_cost must be finite and >= 0");
  }
  const std::size_t legs = points.size() - 1;
  const std::size_t P = traverser.profile_count();
  // band[i][p]: the band profile p flies on leg i (nullopt: not flyable there).
  std::vector<std::vector<std::optional<DiveProfile>>> band(legs);
  for (std::size_t i = 0; i < legs; ++i) {
    for (std::size_t p = 0; p < P; ++p) band[i].push_back(traverser.band_on_edge(points[i], points[i + 1], p));
  }
  const auto same = [](const std::optional<DiveProfile>& a, const std::optional<DiveProfile>& b) {
    return a && b && a->climb_to == b->climb_to && a->dive_to == b->dive_to;
  };
  // arrive[i][p]: earliest arrival at points[i + 1] with leg i on p; from[i][p]
  // the profile of leg i - 1 it came from, leave[i][p] its departure.
  std::vector<std::vector<double>> arrive(legs, std::vector<double>(P, infeasible_time));
  std::vector<std::vector<double>> leave(legs, std::vector<double>(P, infeasible_time));
  std::vector<std::vector<int>> from(legs, std::vector<int>(P, -1));
  for (std::size_t i = 0; i < legs; ++i) {
    for (std::size_t p = 0; p < P; ++p) {
      if (!band[i][p]) continue;
      double d = infeasible_time;
      int q_best = -1;
      if (i == 0) {
        d = depart;
      } else {
        // The same band first (no change), then the others in index order.
        for (std::size_t q = 0; q < P; ++q) {
          if (!std::isfinite(arrive[i - 1][q]) || !same(band[i - 1][q], band[i][p])) continue;
          if (arrive[i - 1][q] < d) {
            d = arrive[i - 1][q];
            q_best = static_cast<int>(q);
          }
        }
        for (std::size_t q = 0; q < P; ++q) {
          if (!std::isfinite(arrive[i - 1][q]) || same(band[i - 1][q], band[i][p])) continue;
          if (arrive[i - 1][q] + change_cost < d) {
            d = arrive[i - 1][q] + change_cost;
            q_best = static_cast<int>(q);
          }
        }
      }
      if (!std::isfinite(d)) continue;
      const double dt = traverser.travel_time(points[i], points[i + 1], d, p, counters);
      if (!std::isfinite(dt)) continue;
      arrive[i][p] = d + dt;
      leave[i][p] = d;
      from[i][p] = q_best;
    }
  }
  BandChoice out;
  out.profiles.assign(legs, -1);
  out.depart.assign(legs, infeasible_time);
  out.arrive.assign(legs, infeasible_time);
  int p = -1;
  for (std::size_t q = 0; q < P; ++q) {
    if (std::isfinite(arrive[legs - 1][q]) && (p < 0 || arrive[legs - 1][q] < arrive[legs - 1][static_cast<std::size_t>(p)])) {
      p = static_cast<int>(q);
    }
  }
  if (p < 0) return out;
  for (std::size_t i = legs; i-- > 0;) {
    const auto k = static_cast<std::size_t>(p);
    out.profiles[i] = p;
    out.depart[i] = leave[i][k];
    out.arrive[i] = arrive[i][k];
    if (i > 0) {
      const int q = from[i][k];
      if (!same(band[i - 1][static_cast<std::size_t>(q)], band[i][k])) ++out.changes;
      p = q;
    }
  }
  return out;
}

}  // namespace auvplan
