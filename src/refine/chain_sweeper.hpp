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
#include <array>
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

/// Every point of a -> b at most `step` apart (length units), and at least
/// `points` of them, is admissible (a and b are taken to be).
bool segment_admissible(const WaypointCheck& admissible, Vec2 a, Vec2 b, double step, double points = 1.0);

/// segment_admissible for every leg of a polyline.
bool polyline_admissible(const WaypointCheck& admissible, std::span<const Vec2> points, double step,
                         double points_per_leg);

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
  // `max_sweeps` sweeps). Sweeps alternate between moves across the chord of
  // a waypoint's neighbours and moves along it, each axis with its own steps.
  Chain<State> level(Chain<State> route, int max_sweeps) {
    const std::size_t n = route.points.size() - 1;  // legs
    Steps steps;
    for (std::vector<double>& axis : steps) axis.assign(route.points.size(), 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      const double shorter = std::min(norm(route.points[k] - route.points[k - 1]),
                                      norm(route.points[k + 1] - route.points[k]));
      // Across the chord the route is already near its best (the graph's or
      // the coarser level's optimum): small first moves there; along it, a
      // split's new waypoint is at the middle of its leg, wherever that is.
      steps[0][k] = shorter / 32.0;
      steps[1][k] = 0.25 * shorter;
    }
    const double depart = model_.objective(route.at.front());
    for (int s = 0; s < max_sweeps && n >= 2 && feasible(route) && budget_left(); ++s) {
      ++sweeps;
      const Axis axis = s % 2 == 0 ? Axis::across : Axis::along;
      Chain<State> next = sweep(route, axis, steps);
      const bool gained = feasible(next) && arrival(next) < arrival(route);
      // The best of every route swept so far: what the refinement returns.
      best_ = std::min(best_, gained ? arrival(next) : arrival(route));
      if (progress_) progress_->on_refine(model_.evaluations(), settings_.max_evaluations, best_);
      if (gained) {
        const double gain = (arrival(route) - arrival(next)) / (arrival(route) - depart);
        route = std::move(next);
        // Both axes must have had their turn before a small gain ends the level.
        if (s > 0 && gain < settings_.min_gain) break;
      } else if (!(feasible(next) && arrival(next) == arrival(route))) {
        // A sweep that loses (possible only where a leg's feasibility changes
        // with its departure, or where the model's score is an estimate): try
        // again with smaller moves. (One where no waypoint moved has already
        // halved its axis's steps.)
        for (std::vector<double>& a : steps) {
          for (double& h : a) h *= 0.5;
        }
      }
      const auto settled = [&](const std::vector<double>& a) {
        return std::all_of(a.begin() + 1, a.end() - 1, [&](double h) { return h < min_step_; });
      };
      if (settled(steps[0]) && settled(steps[1])) break;
    }
    return route;
  }

 private:
  enum class Axis { across = 0, along = 1 };
  using Steps = std::array<std::vector<double>, 2>;  // per axis, per waypoint (length units)

  // One forward sweep: waypoints 1..n-1 in turn, each moved to the best point
  // of a 3-point stencil on one axis (across or along the chord of its
  // neighbours) or of the Newton step of the parabola through it, judged by
  // the arrival at the next waypoint: with the later waypoints fixed, the
  // goal's arrival depends on this waypoint only through that arrival, and
  // grows with it (FIFO legs).
  Chain<State> sweep(const Chain<State>& old, Axis axis, Steps& steps) {
    const std::size_t n = old.points.size() - 1;
    model_.begin_sweep(old);
    Chain<State> route = old;
    std::vector<ChainLeg<State>> legs;
    std::vector<State> first;
    std::vector<State> second;
    std::vector<double> score;
    std::vector<Vec2> candidates;
    std::vector<double>& own = steps[static_cast<std::size_t>(axis)];
    // The leg into waypoint 1 at the departure: known from the route.
    State into = route.at[1];
    for (std::size_t k = 1; k < n; ++k) {
      const Vec2 a = route.points[k - 1];
      const Vec2 p = route.points[k];
      const Vec2 b = route.points[k + 1];
      const State& t = route.at[k - 1];
      const State& bound = old.at[k + 1];
      const double h = own[k];
      Vec2 u = b - a;
      const double chord = norm(u);
      u = chord > 0.0 ? (1.0 / chord) * u : Vec2{1.0, 0.0};
      const Vec2 d = axis == Axis::along ? u : Vec2{-u.y, u.x};
      candidates.clear();
      candidates.push_back(p);
      // Both ways along the axis; a waypoint whose step fell below the
      // smallest has settled on this axis and is only flown.
      const bool settled = h < min_step_;
      if (!settled) {
        candidates.push_back(p - h * d);
        candidates.push_back(p + h * d);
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
      // The Newton step of the parabola through the stencil.
      bool newton_won = false;
      double newton_length = 0.0;
      if (const auto step = settled ? std::nullopt : newton(score)) {
        const Vec2 q = p + (h * *step) * d;
        newton_length = h * std::abs(*step);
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
        own[k] = 0.5 * h;
      } else {
        own[k] = newton_won ? std::clamp(newton_length, 0.25 * h, 2.0 * h) : 1.5 * h;
        // A waypoint that moved unsettles its neighbours, on both axes.
        const double moved = norm(candidates[best] - p);
        for (std::vector<double>& other : steps) {
          other[k - 1] = std::max(other[k - 1], 0.5 * moved);
          other[k + 1] = std::max(other[k + 1], 0.5 * moved);
        }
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

  // The minimiser of the parabola through the stencil's scores (centre, -1,
  // +1; in units of the stencil step), when it is convex; at most 2 steps.
  static std::optional<double> newton(const std::vector<double>& f) {
    if (f.size() < 3 || !std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2])) return std::nullopt;
    const double curvature = f[1] - 2.0 * f[0] + f[2];
    if (!(curvature > 0.0)) return std::nullopt;
    const double step = std::clamp(-0.5 * (f[2] - f[1]) / curvature, -2.0, 2.0);
    if (!(step != 0.0)) return std::nullopt;
    return step;
  }

  const WaypointCheck& admissible_;
  const RefineSettings& settings_;
  Model& model_;
  SearchProgress* progress_;
  double best_ = infeasible_time;
  double min_step_ = 0.0;
};

}  // namespace auvplan::refine_detail
