// Lower bounds on the remaining travel time to the goal, for A*.
//
// The graph bound is a backward Dijkstra search from the goal over the grid's
// edges, each weighted by its length over V + the largest current speed the
// edge can meet (any depth, any time): the field's speed_bound over the tiles
// the edge's bounding box touches. It is admissible (no route through the grid
// can be faster) and consistent (bound(u) <= weight(u, v) + bound(v) on every
// edge), so A* settles each node once and returns Dijkstra's arrival. Where the
// current is weak away from its fastest part, it is much tighter than
// distance / (V + the region's largest current).
#pragma once

#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/grid.hpp"

namespace auvplan {

/// Per-tile upper bounds of the current speed over a region.
class SpeedTiles {
 public:
  /// Tiles of side at least `min_tile` (length units), at most `max_tiles` per axis,
  /// each bounded with field.speed_bound(tile box).
  SpeedTiles(const CurrentField& field, const Region& region, double min_tile, int max_tiles = 96);
  /// Upper bound of the current speed (length units/time) anywhere in the box.
  [[nodiscard]] double bound(double x_min, double x_max, double y_min, double y_max) const noexcept;

 private:
  Region region_;
  double tile_x_ = 1.0;
  double tile_y_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  double global_ = 0.0;
  std::vector<double> max_;  // [j * nx + i]
};

/// Lower bounds (time units) on the travel time from every node of `grid` to its
/// goal at vehicle speed V (length units/time): the backward search above.
/// Nodes that cannot reach the goal get infinity. Grid vertices must be joined
/// both ways (the n-sector stencil is symmetric).
[[nodiscard]] std::vector<double> graph_lower_bounds(const Grid& grid, const SpeedTiles& tiles, double vehicle_speed);

}  // namespace auvplan
