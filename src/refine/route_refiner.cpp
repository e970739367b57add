// Route refinement (include/auvplan/refine.hpp; docs/design.md explains the method).
#include <algorithm>
#include <cmath>
#include <optional>

#include "auvplan/error.hpp"
#include "auvplan/refine.hpp"
#include "refine/chain_sweeper.hpp"

namespace auvplan {
namespace refine_detail {

double longest_leg(std::span<const Vec2> points) {
  double longest = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) longest = std::max(longest, norm(points[i + 1] - points[i]));
  return longest;
}

bool segment_admissible(const WaypointCheck& admissible, Vec2 a, Vec2 b, double step, double points) {
  const double parts = std::max(points, std::ceil(norm(b - a) / step));
  if (!(parts < 1e6)) return false;
  const auto n = static_cast<int>(parts);
  for (int k = 1; k < n; ++k) {
    if (!admissible(a + (static_cast<double>(k) / n) * (b - a))) return false;
  }
  return true;
}

bool polyline_admissible(const WaypointCheck& admissible, std::span<const Vec2> points, double step,
                         double points_per_leg) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    if (!segment_admissible(admissible, points[i], points[i + 1], step, points_per_leg)) return false;
  }
  return true;
}

std::vector<Vec2> split_legs(std::span<const Vec2> points, double leg, const WaypointCheck& admissible,
                             std::vector<std::size_t>* parent) {
  std::vector<Vec2> out{points.front()};
  if (parent) parent->clear();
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
    if (parent) parent->resize(out.size() - 1, i);
  }
  return out;
}

}  // namespace refine_detail

bool RoutePlan::feasible() const noexcept {
  return points.size() >= 2 && times.size() == points.size() && std::isfinite(times.back());
}

double RoutePlan::arrival() const noexcept { return feasible() ? times.back() : infeasible_time; }

namespace {

using refine_detail::Chain;
using refine_detail::ChainLeg;
using refine_detail::ChainSweeper;
using refine_detail::longest_leg;
using refine_detail::split_legs;

// The positions of the legs of one batch: leg i runs from node 2i to node 2i + 1.
class LegNodes final : public NodePositions {
 public:
  Vec2 position(NodeId id) const override { return points[id]; }
  std::vector<Vec2> points;
};

// Costs legs through the executor; the executor's search runs as long as this lives.
class Coster {
 public:
  explicit Coster(EdgeCostExecutor& executor, const WaypointCheck* admissible = nullptr, double land_step = 0.0)
      : executor_(executor), admissible_(admissible), land_step_(land_step) {
    executor_.begin_search(nodes_);
  }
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
      if (!std::isfinite(leg.depart) || leg.from == leg.to || !in_water(leg.from, leg.to)) continue;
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
  // Every point of a -> b at most land_step_ apart is admissible (a and b are).
  bool in_water(Vec2 a, Vec2 b) const {
    return admissible_ == nullptr || !(land_step_ > 0.0) ||
           refine_detail::segment_admissible(*admissible_, a, b, land_step_);
  }

  EdgeCostExecutor& executor_;
  const WaypointCheck* admissible_;
  double land_step_;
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

// One ocean: each leg flown on its best profile at its departure (the state
// at a waypoint is the arrival there and the profile of the leg into it).
class OneOcean {
 public:
  using State = EdgeCost;
  explicit OneOcean(Coster& coster) : coster_(coster) {}

  void begin_sweep(const Chain<State>& /*route*/) {}
  void cost(std::span<const ChainLeg<State>> legs, std::vector<State>& out) {
    legs_.clear();
    for (const ChainLeg<State>& leg : legs) {
      // Cut off at the previous sweep's arrival at the leg's far waypoint.
      legs_.push_back({leg.from, leg.to, leg.fly ? leg.depart.arrive : infeasible_time, leg.bound.arrive});
    }
    coster_.cost(legs_, out);
  }
  [[nodiscard]] double score(const State& s, std::size_t /*waypoint*/) const { return s.arrive; }
  [[nodiscard]] double objective(const State& s) const { return s.arrive; }
  [[nodiscard]] std::uint64_t evaluations() const { return coster_.evaluations; }

 private:
  Coster& coster_;
  std::vector<Coster::Leg> legs_;
};

Chain<EdgeCost> to_chain(const RoutePlan& route) {
  Chain<EdgeCost> chain{route.points, {}};
  for (std::size_t i = 0; i < route.points.size(); ++i) {
    chain.at.push_back({route.times[i], i == 0 ? -1 : route.profiles[i - 1]});
  }
  return chain;
}

RoutePlan to_route(const Chain<EdgeCost>& chain) {
  RoutePlan route{chain.points, {}, {}};
  for (std::size_t i = 0; i < chain.at.size(); ++i) {
    route.times.push_back(chain.at[i].arrive);
    if (i > 0) route.profiles.push_back(chain.at[i].profile);
  }
  return route;
}

// The sweeps of one ocean, on RoutePlans.
class Refiner {
 public:
  Refiner(const WaypointCheck& admissible, const RefineSettings& settings, Coster& coster, SearchProgress* progress)
      : model_(coster), sweeper_(admissible, settings, model_, progress) {}
  [[nodiscard]] bool budget_left() const { return sweeper_.budget_left(); }
  [[nodiscard]] int sweeps() const { return sweeper_.sweeps; }
  RoutePlan level(const RoutePlan& route, int max_sweeps) {
    return to_route(sweeper_.level(to_chain(route), max_sweeps));
  }

 private:
  OneOcean model_;
  ChainSweeper<OneOcean> sweeper_;
};

// Drops the waypoints that lie on the chord of their neighbours (within
// `tolerance`, length units) where flying the chord reaches the next waypoint
// no later than flying through them: with FIFO legs nothing after is then
// later. One forward pass; legs after a drop are flown again (the route's own
// are reused while the departure is unchanged), so the times stay exact
// re-simulations. The route itself where the result would be slower (a leg
// whose feasibility changes with its departure).
RoutePlan drop_collinear(const RoutePlan& route, double tolerance, Coster& coster) {
  const std::size_t n = route.points.size() - 1;  // legs
  if (route.points.size() < 3 || !route.feasible()) return route;
  const auto fly = [&](Vec2 a, Vec2 b, double depart) {
    std::vector<EdgeCost> one;
    const Coster::Leg leg{a, b, depart};
    coster.cost({&leg, 1}, one);
    return one[0];
  };
  RoutePlan out{{route.points[0]}, {route.times[0]}, {}};
  EdgeCost into{route.times[1], route.profiles[0]};  // the leg from out's last point into points[i]
  bool dropped = false;
  for (std::size_t i = 1; i < n; ++i) {
    const Vec2 a = out.points.back();
    const Vec2 p = route.points[i];
    const Vec2 b = route.points[i + 1];
    // On from p: the route's own leg while p is reached when the route says.
    const EdgeCost via = into.arrive == route.times[i] ? EdgeCost{route.times[i + 1], route.profiles[i]}
                                                       : fly(p, b, into.arrive);
    const Vec2 chord = b - a;
    const double length = norm(chord);
    if (length > 0.0 && std::abs(cross(chord, p - a)) / length <= tolerance) {
      const EdgeCost direct = fly(a, b, out.times.back());
      if (direct.arrive <= via.arrive) {
        into = direct;
        dropped = true;
        continue;
      }
    }
    out.points.push_back(p);
    out.times.push_back(into.arrive);
    out.profiles.push_back(into.profile);
    into = via;
  }
  out.points.push_back(route.points[n]);
  out.times.push_back(into.arrive);
  out.profiles.push_back(into.profile);
  return dropped && out.arrival() <= route.arrival() ? out : route;
}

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

  Coster coster(executor, &admissible, settings.land_step);
  Refiner refiner(admissible, settings, coster, progress);
  const double coarse = settings.coarse_leg_length > 0.0 ? settings.coarse_leg_length : 8.0 * settings.leg_length;
  const double depart = route.times.front();
  // A starting route more than 5 % slower than the best is not refined: the
  // sweeps gain a few percent (docs/design.md), and the straight line on the
  // real-data examples (17-20 % slower) never caught up.
  const double slowest = depart + 1.05 * (route.arrival() - depart);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (!starts[i].feasible() || starts[i].points.size() < 3 || starts[i].arrival() > slowest) continue;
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
  // Every improvement, in order: the result is the last that passes the
  // final land check.
  std::vector<RoutePlan> kept{starts[static_cast<std::size_t>(best)]};
  std::vector<int> kept_start{best};
  const auto keep = [&] {
    const RoutePlan& last = kept.back();
    if (route.arrival() < last.arrival() ||
        (route.arrival() == last.arrival() && route.points.size() < last.points.size())) {
      kept.push_back(route);
      kept_start.push_back(st.start);
    }
  };
  keep();
  // Finer and finer: split the legs, sweep again.
  ++st.levels;
  route = refiner.level(std::move(route), settings.max_sweeps);
  keep();
  for (double leg = longest_leg(route.points); leg > settings.leg_length && refiner.budget_left();) {
    leg = std::max(0.5 * leg, settings.leg_length);
    const std::vector<Vec2> points = split_legs(route.points, leg, admissible);
    ++st.levels;
    // The finest level sweeps until it converges (or the budget ends).
    const int sweeps = leg <= settings.leg_length ? 4 * settings.max_sweeps : settings.max_sweeps;
    if (points.size() == route.points.size()) {
      route = refiner.level(std::move(route), sweeps);
      keep();
      continue;
    }
    // Split legs may fly a hair slower (integration rounding): the finer
    // route is swept first and kept only if it then gains.
    RoutePlan finer = refiner.level(coster.fly(points, depart), sweeps);
    if (finer.arrival() < route.arrival()) route = std::move(finer);
    keep();
  }
  // Waypoints on a straight stretch, to within the smallest move the sweeps
  // make, are dropped where that is no slower.
  route = drop_collinear(route, settings.min_step > 0.0 ? settings.min_step : 1e-3 * settings.leg_length, coster);
  keep();
  st.evaluations = coster.evaluations;
  st.sweeps = refiner.sweeps();
  // The final land check, 32 times as fine as the candidates' and at 256
  // points of every leg at least: a leg that slipped past a corner of the
  // coast between the candidates' samples falls back to an earlier route
  // (the starting route itself is the search's and is not checked).
  const auto in_water = [&](const RoutePlan& r) {
    return !(settings.land_step > 0.0) ||
           refine_detail::polyline_admissible(admissible, r.points, settings.land_step / 32.0, 256.0);
  };
  std::size_t k = kept.size() - 1;
  while (k > 0 && !in_water(kept[k])) --k;
  st.start = kept_start[k];
  return std::move(kept[k]);
}

}  // namespace auvplan
