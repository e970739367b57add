// Route refinement (include/auvplan/refine.hpp; docs/design.md explains the method).
#include <algorithm>
#include <cmath>
#include <optional>

#include "auvplan/error.hpp"
#include "auvplan/refine.hpp"

namespace auvplan {

bool RoutePlan::feasible() const noexcept {
  return points.size() >= 2 && times.size() == points.size() && std::isfinite(times.back());
}

double RoutePlan::arrival() const noexcept { return feasible() ? times.back() : infeasible_time; }

namespace {

// The positions of the legs of one batch: leg i runs from node 2i to node 2i + 1.
class LegNodes final : public NodePositions {
 public:
  Vec2 position(NodeId id) const override { return points[id]; }
  std::vector<Vec2> points;
};

// Costs legs through the executor; the executor's search runs as long as this lives.
class Coster {
 public:
  explicit Coster(EdgeCostExecutor& executor) : executor_(executor) { executor_.begin_search(nodes_); }
  ~Coster() { executor_.end_search(); }
  Coster(const Coster&) = delete;
  Coster& operator=(const Coster&) = delete;

  struct Leg {
    Vec2 from;
    Vec2 to;
    double depart = infeasible_time;  // infeasible_time: not costed, reported infeasible
    double cutoff = infeasible_time;
  };

  // Costs every leg in one batch. A leg that is not to be flown (infinite
  // departure) or has zero length is infeasible without being costed.
  void cost(std::span<const Leg> legs, std::vector<EdgeCost>& out) {
    nodes_.points.clear();
    tasks_.clear();
    index_.clear();
    out.assign(legs.size(), EdgeCost{});
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const Leg& leg = legs[i];
      if (!std::isfinite(leg.depart) || leg.from == leg.to) continue;
      const auto node = static_cast<NodeId>(nodes_.points.size());
      nodes_.points.push_back(leg.from);
      nodes_.points.push_back(leg.to);
      tasks_.push_back({node, node + 1, leg.depart, leg.cutoff});
      index_.push_back(i);
    }
    if (tasks_.empty()) return;
    costs_.assign(tasks_.size(), EdgeCost{});
    executor_.evaluate(tasks_, costs_);
    evaluations += tasks_.size();
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      // The cut-off is applied as the search applies it (the executor stops there).
      const EdgeCost c = costs_[k];
      out[index_[k]] = c.arrive <= tasks_[k].cutoff ? c : EdgeCost{};
    }
  }

  RoutePlan fly(std::span<const Vec2> points, double depart) {
    RoutePlan route;
    route.points.assign(points.begin(), points.end());
    route.times.assign(points.size(), infeasible_time);
    route.profiles.assign(points.empty() ? 0 : points.size() - 1, -1);
    if (points.empty()) return route;
    route.times[0] = depart;
    std::vector<EdgeCost> one;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const Leg leg{points[i], points[i + 1], route.times[i]};
      cost({&leg, 1}, one);
      route.times[i + 1] = one[0].arrive;
      route.profiles[i] = one[0].profile;
      if (!std::isfinite(one[0].arrive)) break;
    }
    return route;
  }

  std::uint64_t evaluations = 0;

 private:
  EdgeCostExecutor& executor_;
  LegNodes nodes_;
  std::vector<EdgeTask> tasks_;
  std::vector<EdgeCost> costs_;
  std::vector<std::size_t> index_;
};

double route_length(std::span<const Vec2> points) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) length += norm(points[i + 1] - points[i]);
  return length;
}

double longest_leg(std::span<const Vec2> points) {
  double longest = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) longest = std::max(longest, norm(points[i + 1] - points[i]));
  return longest;
}

// A coarse version of a route through some of its own points (which are
// admissible): the ones nearest to equal steps of arc length, no step longer
// than about `leg`.
std::vector<Vec2> coarsen(std::span<const Vec2> points, double leg) {
  const double total = route_length(points);
  const auto legs = static_cast<std::size_t>(std::max(1.0, std::ceil(total / leg)));
  std::vector<double> arc{0.0};
  for (std::size_t i = 0; i + 1 < points.size(); ++i) arc.push_back(arc.back() + norm(points[i + 1] - points[i]));
  std::vector<Vec2> out{points.front()};
  std::size_t last = 0;
  for (std::size_t k = 1; k < legs; ++k) {
    const double target = total * static_cast<double>(k) / static_cast<double>(legs);
    std::size_t best = last;
    for (std::size_t i = last + 1; i + 1 < points.size(); ++i) {
      if (std::abs(arc[i] - target) < std::abs(arc[best] - target)) best = i;
    }
    if (best != last) {
      out.push_back(points[best]);
      last = best;
    }
  }
  out.push_back(points.back());
  return out;
}

// Splits every leg longer than `leg` into equal parts no longer than it,
// where the new points are admissible.
std::vector<Vec2> split_legs(std::span<const Vec2> points, double leg, const WaypointCheck& admissible) {
  std::vector<Vec2> out{points.front()};
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec2 a = points[i];
    const Vec2 b = points[i + 1];
    const auto parts = static_cast<int>(std::ceil(norm(b - a) / leg - 1e-9));
    std::vector<Vec2> inner;
    bool ok = true;
    for (int k = 1; k < parts && ok; ++k) {
      const Vec2 p = a + (static_cast<double>(k) / parts) * (b - a);
      ok = admissible(p);
      inner.push_back(p);
    }
    if (ok) out.insert(out.end(), inner.begin(), inner.end());
    out.push_back(b);
  }
  return out;
}

class Refiner {
 public:
  Refiner(const WaypointCheck& admissible, const RefineSettings& settings, Coster& coster, SearchProgress* progress)
      : admissible_(admissible), settings_(settings), coster_(coster), progress_(progress) {
    min_step_ = settings.min_step > 0.0 ? settings.min_step : 1e-3 * settings.leg_length;
  }

  [[nodiscard]] bool budget_left() const { return coster_.evaluations < settings_.max_evaluations; }
  int sweeps = 0;

  // Sweeps a route at its resolution until it stops gaining (at most
  // `max_sweeps` sweeps).
  RoutePlan level(RoutePlan route, int max_sweeps) {
    const std::size_t n = route.points.size() - 1;  // legs
    std::vector<double> steps(route.points.size(), 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      const double shorter = std::min(norm(route.points[k] - route.points[k - 1]),
                                      norm(route.points[k + 1] - route.points[k]));
      steps[k] = 0.25 * shorter;
    }
    for (int s = 0; s < max_sweeps && n >= 2 && route.feasible() && budget_left(); ++s) {
      ++sweeps;
      RoutePlan next = sweep(route, steps);
      const bool gained = next.feasible() && next.arrival() < route.arrival();
      // The best of every route swept so far: what the refinement returns.
      best_ = std::min(best_, gained ? next.arrival() : route.arrival());
      if (progress_) progress_->on_refine(coster_.evaluations, settings_.max_evaluations, best_);
      if (gained) {
        const double gain = (route.arrival() - next.arrival()) / (route.arrival() - route.times.front());
        route = std::move(next);
        if (gain < settings_.min_gain) break;
      } else {
        // A sweep that does not gain (possible only where a leg's feasibility
        // changes with its departure): try again with smaller moves.
        for (double& h : steps) h *= 0.5;
      }
      if (std::all_of(steps.begin() + 1, steps.end() - 1, [&](double h) { return h < min_step_; })) break;
    }
    return route;
  }

 private:
  // One forward sweep: waypoints 1..n-1 in turn, each moved to the best point
  // of a 5-point stencil (along and across the chord of its neighbours) or of
  // the Newton step fitted to it, judged by the arrival at the next waypoint:
  // with the later waypoints fixed, the goal's arrival depends on this
  // waypoint only through that arrival, and grows with it (FIFO legs).
  RoutePlan sweep(const RoutePlan& old, std::vector<double>& steps) {
    const std::size_t n = old.points.size() - 1;
    RoutePlan route = old;
    std::vector<Coster::Leg> legs;
    std::vector<EdgeCost> first;
    std::vector<EdgeCost> second;
    std::vector<Vec2> candidates;
    // The leg into waypoint 1 at the departure: known from the route.
    EdgeCost into{route.times[1], route.profiles[0]};
    for (std::size_t k = 1; k < n; ++k) {
      const Vec2 a = route.points[k - 1];
      const Vec2 p = route.points[k];
      const Vec2 b = route.points[k + 1];
      const double t = route.times[k - 1];
      const double cutoff = old.times[k + 1];
      const double h = steps[k];
      Vec2 u = b - a;
      const double chord = norm(u);
      u = chord > 0.0 ? (1.0 / chord) * u : Vec2{1.0, 0.0};
      const Vec2 w{-u.y, u.x};
      candidates.clear();
      candidates.push_back(p);
      // Along the chord and across it, both ways; a waypoint whose step fell
      // below the smallest has settled and is only flown.
      const bool settled = h < min_step_;
      if (!settled) {
        for (const Vec2 d : {-1.0 * u, u, -1.0 * w, w}) candidates.push_back(p + h * d);
      }
      // Stage 1: legs into the candidates (the centre's is known).
      legs.clear();
      for (std::size_t c = 1; c < candidates.size(); ++c) {
        const bool ok = usable(candidates[c], a, b);
        legs.push_back({a, candidates[c], ok ? t : infeasible_time, cutoff});
      }
      coster_.cost(legs, first);
      first.insert(first.begin(), into);
      // Stage 2: legs out of them.
      legs.clear();
      for (std::size_t c = 0; c < candidates.size(); ++c) legs.push_back({candidates[c], b, first[c].arrive, cutoff});
      coster_.cost(legs, second);

      std::size_t best = 0;
      for (std::size_t c = 1; c < candidates.size(); ++c) {
        if (second[c].arrive < second[best].arrive) best = c;
      }
      // The Newton step of the quadratic fitted to the stencil.
      bool newton_won = false;
      double newton_length = 0.0;
      if (const auto step = settled ? std::nullopt : newton(second)) {
        const Vec2 q = p + h * (step->x * u + step->y * w);
        newton_length = h * norm(*step);
        if (usable(q, a, b)) {
          const Coster::Leg in{a, q, t, cutoff};
          std::vector<EdgeCost> one;
          coster_.cost({&in, 1}, one);
          const Coster::Leg out{q, b, one[0].arrive, cutoff};
          std::vector<EdgeCost> two;
          coster_.cost({&out, 1}, two);
          if (two[0].arrive < second[best].arrive) {
            candidates.push_back(q);
            first.push_back(one[0]);
            second.push_back(two[0]);
            best = candidates.size() - 1;
            newton_won = true;
          }
        }
      }
      if (!std::isfinite(second[best].arrive)) {
        route.times.back() = infeasible_time;  // the sweep fails; the caller keeps the old route
        return route;
      }
      if (best == 0) {
        steps[k] = 0.5 * h;
      } else {
        steps[k] = newton_won ? std::clamp(newton_length, 0.25 * h, 2.0 * h) : 1.5 * h;
        // A waypoint that moved unsettles its neighbours.
        const double moved = norm(candidates[best] - p);
        steps[k - 1] = std::max(steps[k - 1], 0.5 * moved);
        steps[k + 1] = std::max(steps[k + 1], 0.5 * moved);
      }
      route.points[k] = candidates[best];
      route.times[k] = first[best].arrive;
      route.profiles[k - 1] = first[best].profile;
      route.times[k + 1] = second[best].arrive;
      route.profiles[k] = second[best].profile;
      into = second[best];
    }
    return route;
  }

  // A candidate waypoint: admissible and not on a neighbour.
  bool usable(Vec2 q, Vec2 a, Vec2 b) const {
    return norm(q - a) > 0.5 * min_step_ && norm(q - b) > 0.5 * min_step_ && admissible_(q);
  }

  // The minimiser of the quadratic through the stencil's arrivals along each
  // axis (in units of the stencil step), when both are convex; at most 2
  // steps along each.
  static std::optional<Vec2> newton(const std::vector<EdgeCost>& f) {
    for (const EdgeCost& c : f) {
      if (!std::isfinite(c.arrive)) return std::nullopt;
    }
    // f[0] is the centre, then -u, +u, -w, +w.
    const double f0 = f[0].arrive;
    const double hu = f[1].arrive - 2.0 * f0 + f[2].arrive;
    const double hw = f[3].arrive - 2.0 * f0 + f[4].arrive;
    if (!(hu > 0.0) || !(hw > 0.0)) return std::nullopt;
    const Vec2 s{std::clamp(-0.5 * (f[2].arrive - f[1].arrive) / hu, -2.0, 2.0),
                 std::clamp(-0.5 * (f[4].arrive - f[3].arrive) / hw, -2.0, 2.0)};
    if (!(norm(s) > 0.0)) return std::nullopt;
    return s;
  }

  const WaypointCheck& admissible_;
  const RefineSettings& settings_;
  Coster& coster_;
  SearchProgress* progress_;
  double best_ = infeasible_time;
  double min_step_ = 0.0;
};

}  // namespace

RoutePlan fly_route(std::span<const Vec2> points, double depart, EdgeCostExecutor& executor) {
  Coster coster(executor);
  return coster.fly(points, depart);
}

RoutePlan refine_route(std::span<const RoutePlan> starts, const WaypointCheck& admissible,
                       const RefineSettings& settings, EdgeCostExecutor& executor, RefineStats* stats,
                       SearchProgress* progress) {
  if (starts.empty()) throw Error(ErrorCode::internal, "refine_route: no starting route");
  if (!(settings.leg_length > 0.0)) throw Error(ErrorCode::internal, "refine_route: leg_length must be > 0");
  RefineStats local;
  RefineStats& st = stats ? *stats : local;
  st = RefineStats{};

  // The best starting route, and the best coarse version of a starting route.
  int best = -1;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (starts[i].arrival() < (best < 0 ? infeasible_time : starts[static_cast<std::size_t>(best)].arrival())) {
      best = static_cast<int>(i);
    }
  }
  if (best < 0) return starts.front();
  st.start = best;
  RoutePlan route = starts[static_cast<std::size_t>(best)];

  Coster coster(executor);
  Refiner refiner(admissible, settings, coster, progress);
  const double coarse = settings.coarse_leg_length > 0.0 ? settings.coarse_leg_length : 8.0 * settings.leg_length;
  const double depart = route.times.front();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (!starts[i].feasible() || starts[i].points.size() < 3) continue;
    const std::vector<Vec2> points = coarsen(starts[i].points, coarse);
    if (points.size() == starts[i].points.size()) continue;
    RoutePlan candidate = coster.fly(points, depart);
    if (!candidate.feasible()) continue;
    candidate = refiner.level(std::move(candidate), settings.max_sweeps);
    if (candidate.arrival() < route.arrival()) {
      route = std::move(candidate);
      st.start = static_cast<int>(i);
    }
  }
  // Finer and finer: split the legs, sweep again.
  ++st.levels;
  route = refiner.level(std::move(route), settings.max_sweeps);
  for (double leg = longest_leg(route.points); leg > settings.leg_length && refiner.budget_left();) {
    leg = std::max(0.5 * leg, settings.leg_length);
    const std::vector<Vec2> points = split_legs(route.points, leg, admissible);
    ++st.levels;
    // The finest level sweeps until it converges (or the budget ends).
    const int sweeps = leg <= settings.leg_length ? 4 * settings.max_sweeps : settings.max_sweeps;
    if (points.size() == route.points.size()) {
      route = refiner.level(std::move(route), sweeps);
      continue;
    }
    // Split legs may fly a hair slower (integration rounding): the finer
    // route is swept first and kept only if it then gains.
    RoutePlan finer = refiner.level(coster.fly(points, depart), sweeps);
    if (finer.arrival() < route.arrival()) route = std::move(finer);
  }
  st.evaluations = coster.evaluations;
  st.sweeps = refiner.sweeps;
  return route;
}

}  // namespace auvplan
