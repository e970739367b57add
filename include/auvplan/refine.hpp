// Route refinement: moves the waypoints of a route off the grid, toward the
// continuous optimum, after the graph search (docs/design.md, "Refinement").
//
// A route is a polyline start -> goal flown leg by leg, each leg on its best
// dive profile at its departure time. The refiner takes one or more starting
// routes (the graph route, the straight line, ...), keeps the best, and
// improves it by forward sweeps: each interior waypoint in turn is moved to
// the point of a small stencil around it (or of a Newton step fitted to that
// stencil) that gives the earliest arrival at the next waypoint. Coarse
// routes are refined first; legs are then split and refined again, until no
// leg is longer than `RefineSettings::leg_length`. Only improving moves are
// kept, so the result is never slower than any starting route and more effort
// never gives a worse route.
//
// Every leg is costed by the executor's EdgeTraverser, exactly as the search
// costs edges: reported times are re-simulations. Waypoints must satisfy
// `admissible` (region, land); legs crossing land, clipped below the least
// band or infeasible (crab limit, stall) are never used. The work done depends
// only on the inputs, so every executor gives the same route bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "auvplan/geometry.hpp"
#include "auvplan/parallel.hpp"
#include "auvplan/search.hpp"
#include "auvplan/traverse.hpp"

namespace auvplan {

/// A route: points[0] is the start, points.back() the goal; times[i] is the
/// arrival at points[i] (times[0] the departure, time units) and profiles[i]
/// the profile of the leg points[i] -> points[i + 1].
struct RoutePlan {
  std::vector<Vec2> points;    // frame coordinates (length units)
  std::vector<double> times;   // time units
  std::vector<int> profiles;   // indices into the traverser's profiles
  [[nodiscard]] bool feasible() const noexcept;
  [[nodiscard]] double arrival() const noexcept;  // infeasible_time when not feasible
};

struct RefineSettings {
  /// Longest leg of the refined route (length units), > 0: legs are split
  /// until none is longer.
  double leg_length = 0.0;
  /// Coarsest level's longest leg (length units); 0: 8 * leg_length.
  double coarse_leg_length = 0.0;
  /// Smallest waypoint move tried (length units); 0: 1e-3 * leg_length.
  double min_step = 0.0;
  /// Most forward sweeps per level (4 times as many at the finest).
  int max_sweeps = 8;
  /// Most edge evaluations (each costs every profile) of the whole refinement.
  std::uint64_t max_evaluations = 20000;
  /// A level stops when a sweep gains less than this fraction of the travel time.
  double min_gain = 1e-7;
  /// > 0: a leg the refinement makes (not the starting routes' own) is used
  /// only if its points this far apart (length units) are all admissible. The
  /// traverser samples land more coarsely, which a free leg can slip between
  /// at a corner of the coast; 0: no such check.
  double land_step = 0.0;
};

struct RefineStats {
  std::uint64_t evaluations = 0;  // edges costed (each with every profile)
  int sweeps = 0;                 // forward sweeps, all levels
  int levels = 0;                 // leg-length levels refined
  int start = -1;                 // index of the starting route the result grew from
};

/// Whether a waypoint may be used (inside the region, in the water).
using WaypointCheck = std::function<bool(Vec2)>;

/// Flies `points` from `depart`, each leg on its best profile at its
/// departure, costed through `executor` one leg at a time. Times after an
/// infeasible leg are infinite, and so are those of a leg of zero length.
[[nodiscard]] RoutePlan fly_route(std::span<const Vec2> points, double depart, EdgeCostExecutor& executor);

/// Refines the best of `starts` (each a feasible or infeasible RoutePlan with
/// the same start, goal and departure). Returns a route no slower than any of
/// them; when none is feasible, the first one unchanged. `progress`, when
/// given, is told after every sweep (SearchProgress::on_refine).
[[nodiscard]] RoutePlan refine_route(std::span<const RoutePlan> starts, const WaypointCheck& admissible,
                                     const RefineSettings& settings, EdgeCostExecutor& executor,
                                     RefineStats* stats = nullptr, SearchProgress* progress = nullptr);

/// Each leg's profile for fixed waypoints when a change of band between
/// consecutive legs costs `change_cost` (time units; a Slocum changes its yo
/// only at a surfacing). `depart[i]` is when leg i leaves points[i]: the
/// arrival there, plus change_cost where leg i's band differs from leg i-1's
/// (bands compared as flown, clipped by the bottom: EdgeTraverser::band_on_edge).
struct BandChoice {
  std::vector<int> profiles;   // per leg; -1 where the route is infeasible
  std::vector<double> depart;  // per leg (time units)
  std::vector<double> arrive;  // per leg (time units); infeasible_time when infeasible
  std::size_t changes = 0;     // band changes, each charged change_cost
  [[nodiscard]] double arrival() const noexcept { return arrive.empty() ? infeasible_time : arrive.back(); }
};

/// The exact dynamic programme over (leg, profile) (docs/design.md, "Band
/// changes"): with FIFO legs the earliest arrival at waypoint i + 1 on
/// profile p comes from the earliest departure on p, which is the earliest of
/// arriving on the same band and arriving on any other plus change_cost. Ties
/// go to no change, then to the lower profile index. Costs every profile of
/// every leg once (serially: the result is the same on every executor).
[[nodiscard]] BandChoice choose_bands(const EdgeTraverser& traverser, std::span<const Vec2> points, double depart,
                                      double change_cost, TraverseCounters& counters);

/// The rest of a route being flown, for replanning from `from` on: `from`,
/// then the route's waypoints after the point of the route nearest to `from`
/// (the first such point where several are equally near), the last one
/// replaced by `goal`. Empty when the route has fewer than two points or ends
/// farther than `goal_tolerance` (length units) from `goal`: it is then not a
/// route to this goal.
[[nodiscard]] std::vector<Vec2> rest_of_route(std::span<const Vec2> route, Vec2 from, Vec2 goal,
                                              double goal_tolerance);

}  // namespace auvplan
