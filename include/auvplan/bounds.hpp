// Lower bounds on the remaining travel time to the goal, for A*.
//
// The graph bound is a backward Dijkstra search from the goal over the grid's
// edges, each weighted by its length over V + the largest current ALONG the
// edge that it can meet (any time, any of the vehicle's depth bands): the
// ground speed along a unit direction e is c.e + sqrt(V^2 - (c x e)^2) <= V +
// c.e. The current along e is bounded from the field's signed component
// ranges (and its speed_bound) over the tiles the edge's bounding box touches;
// an edge whose bound V + c.e is <= 0 cannot be flown (weight infinity). It is
// admissible (no route through the grid can be faster) and consistent
// (bound(u) <= weight(u, v) + bound(v) on every edge), so A* settles each node
// once and returns Dijkstra's arrival. Against or across a current it is much
// tighter than distance / (V + the region's largest current).
#pragma once

#include <span>
#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/grid.hpp"
#include "auvplan/profiles.hpp"

namespace auvplan {

/// Per-tile upper bounds of the current speed, and signed ranges of its
/// components, over a region.
class SpeedTiles {
 public:
  /// Tiles of side at least `min_tile` (length units), at most `max_tiles` per axis,
  /// each bounded with field.speed_bound(tile box) and field.component_ranges(tile
  /// box, bands): `bands` are the depth bands (m) the vehicle may fly, e.g. its
  /// dive profiles' [climb_to, dive_to]; empty: any.
  SpeedTiles(const CurrentField& field, const Region& region, double min_tile, int max_tiles = 96,
             std::span<const DepthRange> bands = {});
  /// Upper bound of the current speed (length units/time) anywhere in the box.
  [[nodiscard]] double bound(double x_min, double x_max, double y_min, double y_max) const noexcept;
  /// Upper bound of the current along the unit direction e (c.e, length
  /// units/time; may be negative) anywhere in the box: at most bound().
  [[nodiscard]] double along_bound(double x_min, double x_max, double y_min, double y_max, Vec2 e) const noexcept;

 private:
  // Calls visit(tile index) for the tiles a box meets, one more on each side
  // (rounding in the index); false, visiting none, for a box not inside the region.
  template <class Visit>
  bool for_tiles(double x_min, double x_max, double y_min, double y_max, Visit&& visit) const noexcept;

  Region region_;
  double tile_x_ = 1.0;
  double tile_y_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  double global_ = 0.0;
  ComponentRanges global_ranges_;
  std::vector<double> max_;              // [j * nx + i]
  std::vector<ComponentRanges> ranges_;  // [j * nx + i]
};

/// The depth bands (m) of dive profiles, [climb_to, dive_to] each: what
/// SpeedTiles needs to bound the currents those profiles meet.
[[nodiscard]] std::vector<DepthRange> profile_bands(std::span<const DiveProfile> profiles);

/// How an edge's weight bounds the current: by its speed (the tiles' bound:
/// length / (V + |c| max)) or along the edge (along_bound: length / (V + c.e
/// max), never smaller).
enum class EdgeBound { speed, along };

/// Lower bounds (time units) on the travel time from every node of `grid` to its
/// goal at vehicle speed V (length units/time): the backward search above.
/// Nodes that cannot reach the goal get infinity. Grid vertices must be joined
/// both ways (the n-sector stencil is symmetric).
[[nodiscard]] std::vector<double> graph_lower_bounds(const Grid& grid, const SpeedTiles& tiles, double vehicle_speed,
                                                     EdgeBound edge_bound = EdgeBound::along);

/// The weights of that search: a lower bound (time units) on the travel time
/// of every edge (any profile, any departure), infinity where no profile
/// makes headway, at [u * grid.max_out_degree() + i] for u's i-th out-edge in
/// grid.out_edges order (unused slots 0).
[[nodiscard]] std::vector<double> edge_lower_bounds(const Grid& grid, const SpeedTiles& tiles, double vehicle_speed,
                                                    EdgeBound edge_bound = EdgeBound::along);

}  // namespace auvplan
