// The waypoint sweeps of the refinement (docs/design.md, "Refinement"), over
// any model of how a chain of legs is flown: one ocean with the best profile
// of each leg (route_refiner.cpp), or several scenarios with one committed
// profile per leg (scenarios/robust_refiner.cpp).
//
// A Model provides
//   using State = ...;                 the arrival at a waypoint
//   void begin_sweep(const Chain<State>& route);
//   void cost(std::span<const ChainLeg<State>> legs, std::vector<State>& out);
//   double score(const State& s, std::size_t waypoint) const;
//   double objective(const State& s) const;
//   std::uint64_t evaluations() const;
// cost() flies each leg from its `from` state (not at all when `fly` is false:
// out is then a state whose score is infinite); score() is what a waypoint's
// arrival is worth, smaller is better, infinite when it cannot be reached. At
// the last waypoint it must be objective(), the route's true value; elsewhere
// it may be an estimate (begin_sweep is told the route a sweep starts from),
// because a sweep is kept only if the objective at the goal improves.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "auvplan/geometry.hpp"
#include "auvplan/refine.hpp"
#include "auvplan/search.hpp"

namespace auvplan::refine_detail {

/// A polyline and the state of the vehicle at each of its points.
template <class State>
struct Chain {
  std::vector<Vec2> points;
  std::vector<State> at;  // at[0]: the departure
};

/// One leg to cost: `leg` is its index in the route (its committed profile,
/// where the model has them); `bound` the state the previous sweep reached at
/// `to` (a cut-off, where the model uses one).
template <class State>
struct ChainLeg {
  Vec2 from;
  Vec2 to;
  State depart;
  bool fly = true;
  std::size_t leg = 0;
  State bound;
};

/// The longest leg of a polyline (length units).
double longest_leg(std::span<const Vec2> points);

/// Splits every leg longer than `leg` into equal parts no longer than it,
/// where the new points are admissible. `parent`, when given, gets the index
/// of the old leg each new leg is part of.
std::vector<Vec2> split_legs(std::span<const Vec2> points, double leg, const WaypointCheck& admissible,
                             std::vector<std::size_t>* parent = nullptr);

template <class Model>
class ChainSweeper {
 public:
  using State = typename Model::State;

  ChainSweeper(const WaypointCheck& admissible, const RefineSettings& settings, Model& model, SearchProgress* progress)
      : admissible_(admissible), settings_(settings), model_(model), progress_(progress) {
    min_step_ = settings.min_step > 0.0 ? settings.min_step : 1e-3 * settings.leg_length;
  }

  [[nodiscard]] bool budget_left() const { return model_.evaluations() < settings_.max_evaluations; }
  [[nodiscard]] double arrival(const Chain<State>& route) const {
    return route.at.empty() ? infeasible_time : model_.objective(route.at.back());
  }
  [[nodiscard]] bool feasible(const Chain<State>& route) const { return std::isfinite(arrival(route)); }
  int sweeps = 0;

  // Sweeps a route at its resolution until it stops gaining (at most
  // `max_sweeps` sweeps).
  Chain<State> level(Chain<State> route, int max_sweeps) {
    const std::size_t n = route.points.size() - 1;  // legs
    std::vector<double> steps(route.points.size(), 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      const double shorter = std::min(norm(route.points[k] - route.points[k - 1]),
                                      norm(route.points[k + 1] - route.points[k]));
      steps[k] = 0.25 * shorter;
    }
    const double depart = model_.objective(route.at.front());
    for (int s = 0; s < max_sweeps && n >= 2 && feasible(route) && budget_left(); ++s) {
      ++sweeps;
      Chain<State> next = sweep(route, steps);
      const bool gained = feasible(next) && arrival(next) < arrival(route);
      // The best of every route swept so far: what the refinement returns.
      best_ = std::min(best_, gained ? arrival(next) : arrival(route));
      if (progress_) progress_->on_refine(model_.evaluations(), settings_.max_evaluations, best_);
      if (gained) {
        const double gain = (arrival(route) - arrival(next)) / (arrival(route) - depart);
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
  Chain<State> sweep(const Chain<State>& old, std::vector<double>& steps) {
    const std::size_t n = old.points.size() - 1;
    model_.begin_sweep(old);
    Chain<State> route = old;
    std::vector<ChainLeg<State>> legs;
    std::vector<State> first;
    std::vector<State> second;
    std::vector<double> score;
    std::vector<Vec2> candidates;
    // The leg into waypoint 1 at the departure: known from the route.
    State into = route.at[1];
    for (std::size_t k = 1; k < n; ++k) {
      const Vec2 a = route.points[k - 1];
      const Vec2 p = route.points[k];
      const Vec2 b = route.points[k + 1];
      const State& t = route.at[k - 1];
      const State& bound = old.at[k + 1];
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
        legs.push_back({a, candidates[c], t, usable(candidates[c], a, b), k - 1, bound});
      }
      model_.cost(legs, first);
      first.insert(first.begin(), into);
      // Stage 2: legs out of them.
      legs.clear();
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        legs.push_back({candidates[c], b, first[c], std::isfinite(model_.score(first[c], k)), k, bound});
      }
      model_.cost(legs, second);
      score.clear();
      for (const State& s : second) score.push_back(model_.score(s, k + 1));

      std::size_t best = 0;
      for (std::size_t c = 1; c < candidates.size(); ++c) {
        if (score[c] < score[best]) best = c;
      }
      // The Newton step of the quadratic fitted to the stencil.
      bool newton_won = false;
      double newton_length = 0.0;
      if (const auto step = settled ? std::nullopt : newton(score)) {
        const Vec2 q = p + h * (step->x * u + step->y * w);
        newton_length = h * norm(*step);
        if (usable(q, a, b)) {
          std::vector<State> one;
          const ChainLeg<State> in{a, q, t, true, k - 1, bound};
          model_.cost({&in, 1}, one);
          std::vector<State> two;
          const ChainLeg<State> out{q, b, one[0], std::isfinite(model_.score(one[0], k)), k, bound};
          model_.cost({&out, 1}, two);
          const double s = model_.score(two[0], k + 1);
          if (s < score[best]) {
            candidates.push_back(q);
            first.push_back(one[0]);
            second.push_back(two[0]);
            score.push_back(s);
            best = candidates.size() - 1;
            newton_won = true;
          }
        }
      }
      if (!std::isfinite(score[best])) {
        route.at.back() = second[best];  // the sweep fails; the caller keeps the old route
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
      route.at[k] = first[best];
      route.at[k + 1] = second[best];
      into = second[best];
    }
    return route;
  }

  // A candidate waypoint: admissible and not on a neighbour.
  bool usable(Vec2 q, Vec2 a, Vec2 b) const {
    return norm(q - a) > 0.5 * min_step_ && norm(q - b) > 0.5 * min_step_ && admissible_(q);
  }

  // The minimiser of the quadratic through the stencil's scores along each
  // axis (in units of the stencil step), when both are convex; at most 2
  // steps along each.
  static std::optional<Vec2> newton(const std::vector<double>& f) {
    for (const double c : f) {
      if (!std::isfinite(c)) return std::nullopt;
    }
    // f[0] is the centre, then -u, +u, -w, +w.
    const double hu = f[1] - 2.0 * f[0] + f[2];
    const double hw = f[3] - 2.0 * f[0] + f[4];
    if (!(hu > 0.0) || !(hw > 0.0)) return std::nullopt;
    const Vec2 s{std::clamp(-0.5 * (f[2] - f[1]) / hu, -2.0, 2.0), std::clamp(-0.5 * (f[4] - f[3]) / hw, -2.0, 2.0)};
    if (!(norm(s) > 0.0)) return std::nullopt;
    return s;
  }

  const WaypointCheck& admissible_;
  const RefineSettings& settings_;
  Model& model_;
  SearchProgress* progress_;
  double best_ = infeasible_time;
  double min_step_ = 0.0;
};

}  // namespace auvplan::refine_detail
