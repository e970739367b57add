// The exported waypoint list for a guidance model (docs/guidance.md, "Flyable lists").
#include <algorithm>
#include <cmath>

#include "auvplan/error.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/planner.hpp"

namespace auvplan {
namespace {

// A list is kept when its guided time is within this of the best found.
constexpr double keep_within = 0.01;
// Aim-point search: moves tried per waypoint, as fractions of the route length.
constexpr double first_move = 1.0 / 32.0;
constexpr int move_levels = 3;
constexpr int sweeps = 3;
constexpr std::size_t most_lists_refined = 3;
// Most lists flown in all (each is an ideal evaluation plus a guided flight).
constexpr std::size_t most_lists = 800;
// Waypoints where the ideal vehicle is after these fractions of a surface
// interval: each leg then takes about one segment, so the glider surfaces at
// its waypoints and seldom between them.
constexpr double schedule_fractions[] = {0.95, 0.9, 0.8, 0.7, 0.6, 0.5};

struct Candidate {
  std::vector<Vec2> waypoints;
  PlanResult ideal;
  GuidedFlight flight;
  [[nodiscard]] double time() const { return flight.reached ? flight.travel_time : infeasible_time; }
};

// Points at equal steps of arc length along a polyline: `legs` legs.
std::vector<Vec2> resample(const std::vector<Vec2>& path, std::size_t legs) {
  std::vector<double> s{0.0};
  for (std::size_t i = 1; i < path.size(); ++i) s.push_back(s.back() + norm(path[i] - path[i - 1]));
  std::vector<Vec2> out{path.front()};
  std::size_t j = 1;
  for (std::size_t k = 1; k < legs; ++k) {
    const double target = s.back() * static_cast<double>(k) / static_cast<double>(legs);
    while (j + 1 < path.size() && s[j] < target) ++j;
    const double span = s[j] - s[j - 1];
    const double f = span > 0.0 ? (target - s[j - 1]) / span : 0.0;
    out.push_back(path[j - 1] + f * (path[j] - path[j - 1]));
  }
  out.push_back(path.back());
  return out;
}

// The planned route's positions every `interval` of its (ideal) flight time.
std::vector<Vec2> on_schedule(const PlanResult& plan, double interval) {
  std::vector<Vec2> out{plan.legs.front().from};
  double next = plan.depart_time + interval;
  for (const Leg& leg : plan.legs) {
    while (next < leg.arrive && leg.arrive - leg.depart > 0.0) {
      const double f = std::max(0.0, (next - leg.depart) / (leg.arrive - leg.depart));
      out.push_back(leg.from + f * (leg.to - leg.from));
      next += interval;
    }
  }
  // A last leg much shorter than the others is merged into the one before.
  if (out.size() > 1 && norm(plan.legs.back().to - out.back()) < 0.25 * norm(out.back() - out[out.size() - 2])) {
    out.pop_back();
  }
  out.push_back(plan.legs.back().to);
  return out;
}

class Chooser {
 public:
  Chooser(const Planner& planner, const GuidanceConfig& config, double depart)
      : planner_(planner), config_(config), depart_(depart) {}

  // Flies a list: nullopt when a waypoint is not admissible (land, outside).
  std::optional<Candidate> fly(const std::vector<Vec2>& waypoints) {
    ++tried_;
    Candidate c;
    c.waypoints = waypoints;
    EvaluateOptions options;
    options.depart_time = depart_;
    options.source = "flyable list";
    try {
      c.ideal = planner_.evaluate(waypoints, options);
    } catch (const InputError&) {
      return std::nullopt;
    }
    c.flight = fly_plan(planner_, c.ideal, config_);
    return c;
  }

  // Coordinate descent on the aim points: each interior waypoint moves across
  // and along the chord of its neighbours while the guided time improves.
  Candidate refine(Candidate best, double length) {
    for (int level = 0; level < move_levels; ++level) {
      const double step = length * first_move / std::pow(2.0, level);
      for (int sweep = 0; sweep < sweeps; ++sweep) {
        bool improved = false;
        for (std::size_t k = 1; k + 1 < best.waypoints.size(); ++k) {
          const Vec2 chord = best.waypoints[k + 1] - best.waypoints[k - 1];
          const double n = norm(chord);
          if (!(n > 0.0)) continue;
          const Vec2 along = (1.0 / n) * chord;
          const Vec2 across{-along.y, along.x};
          for (const Vec2 dir : {across, -1.0 * across, along, -1.0 * along}) {
            if (tried_ >= most_lists) return best;
            std::vector<Vec2> w = best.waypoints;
            w[k] = w[k] + step * dir;
            std::optional<Candidate> c = fly(w);
            if (c && c->time() < best.time()) {
              best = std::move(*c);
              improved = true;
            }
          }
        }
        if (!improved) break;
      }
    }
    return best;
  }

  [[nodiscard]] std::size_t tried() const { return tried_; }

 private:
  const Planner& planner_;
  const GuidanceConfig& config_;
  double depart_;
  std::size_t tried_ = 0;
};

}  // namespace

FlyableList choose_flyable_list(const Planner& planner, const PlanResult& plan, const GuidanceConfig& config) {
  const std::vector<Vec2> path = route_positions(plan);
  if (path.size() < 2) throw InputError("flyable list: the plan has no route");
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += norm(path[i] - path[i - 1]);
  Chooser chooser(planner, config, plan.depart_time);
  std::vector<Candidate> candidates;
  if (std::optional<Candidate> c = chooser.fly(path)) candidates.push_back(std::move(*c));
  // Legs shorter than half a segment give the estimate too little to go on.
  const double min_leg = 0.5 * planner.mission().vehicle.speed * config.surface_interval;
  const auto most_legs = static_cast<std::size_t>(std::clamp(std::floor(length / min_leg), 1.0, 64.0));
  for (std::size_t legs = 1; legs <= most_legs; ++legs) {
    if (std::optional<Candidate> c = chooser.fly(resample(path, legs))) candidates.push_back(std::move(*c));
  }
  for (const double fraction : schedule_fractions) {
    const std::vector<Vec2> w = on_schedule(plan, fraction * config.surface_interval);
    if (std::optional<Candidate> c = chooser.fly(w)) candidates.push_back(std::move(*c));
  }
  if (candidates.empty()) throw InputError("flyable list: no waypoint list along the route is admissible");
  // Aim points of the most promising lists.
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return candidates[a].time() < candidates[b].time(); });
  std::vector<Candidate> refined;
  for (std::size_t r = 0; r < std::min(most_lists_refined, order.size()); ++r) {
    if (!std::isfinite(candidates[order[r]].time())) break;
    refined.push_back(chooser.refine(candidates[order[r]], length));
  }
  for (Candidate& c : refined) candidates.push_back(std::move(c));
  double best = infeasible_time;
  for (const Candidate& c : candidates) best = std::min(best, c.time());
  // The fewest waypoints within 1 % of the best; among those the fastest.
  const Candidate* chosen = nullptr;
  for (const Candidate& c : candidates) {
    if (!(c.time() <= best * (1.0 + keep_within))) continue;
    if (chosen == nullptr || c.waypoints.size() < chosen->waypoints.size() ||
        (c.waypoints.size() == chosen->waypoints.size() && c.time() < chosen->time())) {
      chosen = &c;
    }
  }
  if (chosen == nullptr) chosen = &candidates.front();  // none reached: the planned route, as it is
  FlyableList out;
  out.waypoints = chosen->waypoints;
  out.route = guided_route(chosen->ideal);
  out.flight = chosen->flight;
  out.ideal_travel_time = chosen->ideal.travel_time;
  out.best_travel_time = best;
  out.lists_tried = chooser.tried();
  return out;
}

}  // namespace auvplan
