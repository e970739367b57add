// The rest of a route being flown (include/auvplan/refine.hpp): replanning
// passes it to the refinement, so the new route is never slower than flying on.
#include <algorithm>
#include <cmath>
#include <limits>

#include "auvplan/refine.hpp"

namespace auvplan {

std::vector<Vec2> rest_of_route(std::span<const Vec2> route, Vec2 from, Vec2 goal, double goal_tolerance) {
  if (route.size() < 2 || !(norm(route.back() - goal) <= goal_tolerance)) return {};
  // The leg whose nearest point to `from` is nearest of all: flying on means
  // flying to its end.
  std::size_t leg = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const Vec2 a = route[i];
    const Vec2 d = route[i + 1] - a;
    const double dd = dot(d, d);
    const double f = dd > 0.0 ? std::clamp(dot(from - a, d) / dd, 0.0, 1.0) : 0.0;
    const double distance = norm(from - (a + f * d));
    if (distance < best) {
      best = distance;
      leg = i;
    }
  }
  std::vector<Vec2> rest{from};
  for (std::size_t i = leg + 1; i < route.size(); ++i) {
    const Vec2 p = i + 1 == route.size() ? goal : route[i];
    if (!(p == rest.back())) rest.push_back(p);
  }
  if (rest.size() < 2) rest.push_back(goal);  // `from` is the goal's neighbour on the route
  return rest;
}

}  // namespace auvplan
