// Refinement of a robust route (src/scenarios/robust_refiner.hpp).
#include "scenarios/robust_refiner.hpp"

#include <algorithm>
#include <cmath>

#include "auvplan/scenarios.hpp"
#include "refine/chain_sweeper.hpp"

namespace auvplan {
namespace {

using refine_detail::Chain;
using refine_detail::ChainLeg;
using refine_detail::ChainSweeper;

// K scenarios, one committed profile per leg. The state at a waypoint is its
// arrival in every scenario.
class ScenarioOceans {
 public:
  using State = std::vector<double>;

  ScenarioOceans(std::span<const EdgeTraverser* const> traversers, ScenarioObjective objective,
                 std::span<const double> weights, const std::vector<int>& profiles, const WaypointCheck& admissible,
                 double land_step)
      : traversers_(traversers),
        objective_(objective),
        weights_(weights),
        profiles_(profiles),
        admissible_(admissible),
        land_step_(land_step) {}

  // As the single-scenario refinement checks its legs (RefineSettings::land_step).
  [[nodiscard]] bool in_water(Vec2 a, Vec2 b) const {
    return !(land_step_ > 0.0) || refine_detail::segment_admissible(admissible_, a, b, land_step_);
  }

  // A waypoint's arrivals are judged by the objective of the arrivals at the
  // goal they would give if every scenario's remaining time stayed what it
  // was on the route the sweep started from (exact at the goal, where it is 0).
  void begin_sweep(const Chain<State>& route) {
    const std::size_t K = traversers_.size();
    remaining_.assign(route.at.size() * K, 0.0);
    for (std::size_t i = 0; i < route.at.size(); ++i) {
      for (std::size_t k = 0; k < K; ++k) remaining_[i * K + k] = route.at.back()[k] - route.at[i][k];
    }
  }

  void cost(std::span<const ChainLeg<State>> legs, std::vector<State>& out) {
    const std::size_t K = traversers_.size();
    out.assign(legs.size(), State(K, infeasible_time));
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const ChainLeg<State>& leg = legs[i];
      if (!leg.fly || leg.from == leg.to || !in_water(leg.from, leg.to)) continue;
      const auto profile = static_cast<std::size_t>(profiles_[leg.leg]);
      for (std::size_t k = 0; k < K; ++k) {
        const double t = leg.depart[k];
        ++flights_;
        // As simulate_route flies it: the reported times are re-simulations.
        const double arrive = t + traversers_[k]->travel_time(leg.from, leg.to, t, profile, counters_);
        if (!std::isfinite(arrive)) break;  // the leg serves no route over every scenario
        out[i][k] = arrive;
      }
      if (!std::all_of(out[i].begin(), out[i].end(), [](double t) { return std::isfinite(t); })) {
        std::fill(out[i].begin(), out[i].end(), infeasible_time);
      }
    }
  }

  [[nodiscard]] double score(const State& s, std::size_t waypoint) const {
    const std::size_t K = traversers_.size();
    if (waypoint * K + K > remaining_.size()) return objective(s);
    estimate_.resize(K);
    for (std::size_t k = 0; k < K; ++k) estimate_[k] = s[k] + remaining_[waypoint * K + k];
    return objective(estimate_);
  }
  [[nodiscard]] double objective(const State& s) const {
    for (const double t : s) {
      if (!std::isfinite(t)) return infeasible_time;
    }
    return objective_value(objective_, weights_, s);
  }
  [[nodiscard]] std::uint64_t evaluations() const { return flights_; }

 private:
  std::span<const EdgeTraverser* const> traversers_;
  ScenarioObjective objective_;
  std::span<const double> weights_;
  const std::vector<int>& profiles_;
  const WaypointCheck& admissible_;
  double land_step_;
  std::vector<double> remaining_;
  mutable std::vector<double> estimate_;
  TraverseCounters counters_;
  std::uint64_t flights_ = 0;
};

Chain<std::vector<double>> to_chain(const RobustRoute& route, std::size_t K) {
  Chain<std::vector<double>> chain{route.points, {}};
  for (std::size_t i = 0; i < route.points.size(); ++i) {
    chain.at.emplace_back(route.times.begin() + static_cast<std::ptrdiff_t>(i * K),
                          route.times.begin() + static_cast<std::ptrdiff_t>(i * K + K));
  }
  return chain;
}

RobustRoute to_route(const Chain<std::vector<double>>& chain, const std::vector<int>& profiles) {
  RobustRoute route{chain.points, profiles, {}};
  for (const std::vector<double>& at : chain.at) route.times.insert(route.times.end(), at.begin(), at.end());
  return route;
}

// Flies `points` on `profiles` in every scenario from the route's departures.
RobustRoute fly(const std::vector<Vec2>& points, const std::vector<int>& profiles, const RobustRoute& like,
                ScenarioOceans& oceans, std::size_t K) {
  Chain<std::vector<double>> chain{points, {}};
  chain.at.emplace_back(like.times.begin(), like.times.begin() + static_cast<std::ptrdiff_t>(K));
  std::vector<std::vector<double>> one;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const ChainLeg<std::vector<double>> leg{points[i], points[i + 1], chain.at.back(),
                                            oceans.objective(chain.at.back()) < infeasible_time, i, {}};
    oceans.cost({&leg, 1}, one);
    chain.at.push_back(one[0]);
  }
  return to_route(chain, profiles);
}

double objective_at_goal(const RobustRoute& route, ScenarioOceans& oceans, std::size_t K) {
  if (route.times.size() < K) return infeasible_time;
  return oceans.objective(std::vector<double>(route.times.end() - static_cast<std::ptrdiff_t>(K), route.times.end()));
}

}  // namespace

RobustRoute refine_robust_route(const RobustRoute& start, std::span<const EdgeTraverser* const> traversers,
                                ScenarioObjective objective, std::span<const double> weights,
                                const WaypointCheck& admissible, const RefineSettings& settings,
                                const ProfileChooser& choose_profiles, RobustRefineStats* stats) {
  const std::size_t K = traversers.size();
  RobustRefineStats local;
  RobustRefineStats& st = stats ? *stats : local;
  st = RobustRefineStats{};
  std::vector<int> profiles = start.profiles;  // the model flies these; kept in step with `route`
  ScenarioOceans oceans(traversers, objective, weights, profiles, admissible, settings.land_step);
  ChainSweeper<ScenarioOceans> sweeper(admissible, settings, oceans, nullptr);
  RobustRoute route = start;
  if (!(objective_at_goal(route, oceans, K) < infeasible_time) || route.points.size() < 2) return route;

  // Sweeps at the route's resolution, then the profiles chosen again for the
  // moved waypoints; each kept only if it gains.
  const auto refine_level = [&](RobustRoute candidate, int sweeps) {
    profiles = candidate.profiles;
    ++st.levels;
    candidate = to_route(sweeper.level(to_chain(candidate, K), sweeps), profiles);
    if (std::optional<RobustRoute> chosen = choose_profiles(candidate.points)) {
      if (objective_at_goal(*chosen, oceans, K) < objective_at_goal(candidate, oceans, K)) candidate = std::move(*chosen);
    }
    return candidate;
  };
  route = refine_level(std::move(route), settings.max_sweeps);
  for (double leg = refine_detail::longest_leg(route.points); leg > settings.leg_length && sweeper.budget_left();) {
    leg = std::max(0.5 * leg, settings.leg_length);
    // Every leg longer than `leg` split into equal parts, on its own profile.
    std::vector<std::size_t> parent;
    const std::vector<Vec2> points = refine_detail::split_legs(route.points, leg, admissible, &parent);
    std::vector<int> split_profiles;
    for (const std::size_t i : parent) split_profiles.push_back(route.profiles[i]);
    const int sweeps = leg <= settings.leg_length ? 4 * settings.max_sweeps : settings.max_sweeps;
    if (points.size() == route.points.size()) {
      route = refine_level(std::move(route), sweeps);
      continue;
    }
    profiles = split_profiles;
    RobustRoute finer = refine_level(fly(points, split_profiles, route, oceans, K), sweeps);
    if (objective_at_goal(finer, oceans, K) < objective_at_goal(route, oceans, K)) route = std::move(finer);
  }
  st.flights = oceans.evaluations();
  st.sweeps = sweeper.sweeps;
  // The final land check, as the single-scenario refinement's: 32 times as
  // fine as the legs' and at 256 points of every leg at least; a route that
  // fails it gives way to the starting route (the search's own).
  if (settings.land_step > 0.0 &&
      !refine_detail::polyline_admissible(admissible, route.points, settings.land_step / 32.0, 256.0)) {
    return start;
  }
  return route;
}

}  // namespace auvplan
