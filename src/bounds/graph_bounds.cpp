#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "auvplan/bounds.hpp"
#include "auvplan/error.hpp"

namespace auvplan {

namespace {

// The tighter of two true component ranges (both hold everywhere in a tile).
ComponentRanges intersect(const ComponentRanges& a, const ComponentRanges& b) noexcept {
  return {std::max(a.u_min, b.u_min), std::min(a.u_max, b.u_max), std::max(a.v_min, b.v_min),
          std::min(a.v_max, b.v_max)};
}

// The largest c.e over the range's box of c, plus a relative 1e-12 for the
// rounding of the products (a bound close to -V must not come out below the
// truth), and never above the speed bound.
double along(const ComponentRanges& r, double speed, Vec2 e) noexcept {
  const double u = e.x >= 0.0 ? e.x * r.u_max : e.x * r.u_min;
  const double v = e.y >= 0.0 ? e.y * r.v_max : e.y * r.v_min;
  const double slack = 1e-12 * (std::abs(e.x) * std::max(std::abs(r.u_min), std::abs(r.u_max)) +
                                std::abs(e.y) * std::max(std::abs(r.v_min), std::abs(r.v_max)));
  const double c = u + v + slack;
  return c < speed ? c : speed;  // a NaN range gives the speed bound
}

// The weight of edge u -> v: a lower bound on its travel time. Weights are
// shrunk by a relative 1e-9 so that rounding in the sums of the backward
// search can never make a bound exceed a true travel time (an edge flown
// exactly at V + the bound, e.g. along a uniform current, takes its weight).
double edge_weight(const Grid& grid, const SpeedTiles& tiles, double vehicle_speed, EdgeBound edge_bound, NodeId u,
                   NodeId v) noexcept {
  constexpr double shrink = 1.0 - 1e-9;
  const Vec2 a = grid.position(u);
  const Vec2 b = grid.position(v);
  const double length = norm(b - a);
  const double x_min = std::min(a.x, b.x), x_max = std::max(a.x, b.x);
  const double y_min = std::min(a.y, b.y), y_max = std::max(a.y, b.y);
  if (edge_bound == EdgeBound::speed) return shrink * length / (vehicle_speed + tiles.bound(x_min, x_max, y_min, y_max));
  if (!(length > 0.0)) return 0.0;
  const double c = tiles.along_bound(x_min, x_max, y_min, y_max, (1.0 / length) * (b - a));
  const double speed = vehicle_speed + c;  // the fastest ground speed along the edge
  return speed > 0.0 ? shrink * length / speed : std::numeric_limits<double>::infinity();
}

}  // namespace

SpeedTiles::SpeedTiles(const CurrentField& field, const Region& region, double min_tile, int max_tiles,
                       std::span<const DepthRange> bands)
    : region_(region) {
  const double w = region.x_max - region.x_min;
  const double h = region.y_max - region.y_min;
  global_ = field.speed_bound(region);
  global_ranges_ = field.component_ranges(region, bands);
  if (!(w > 0.0) || !(h > 0.0) || !(min_tile > 0.0)) {
    max_.assign(1, global_);
    ranges_.assign(1, global_ranges_);
    return;
  }
  nx_ = std::clamp(static_cast<int>(std::floor(w / min_tile)), 1, max_tiles);
  ny_ = std::clamp(static_cast<int>(std::floor(h / min_tile)), 1, max_tiles);
  tile_x_ = w / nx_;
  tile_y_ = h / ny_;
  max_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  ranges_.resize(max_.size());
  // Each tile's box is widened a little so that rounding at its edges cannot
  // leave a point of the region in no tile's bound.
  const double pad_x = 1e-9 * tile_x_;
  const double pad_y = 1e-9 * tile_y_;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Region box{region.x_min + i * tile_x_ - pad_x, region.x_min + (i + 1) * tile_x_ + pad_x,
                       region.y_min + j * tile_y_ - pad_y, region.y_min + (j + 1) * tile_y_ + pad_y};
      // A tile's bound never exceeds the region's (both are true bounds).
      max_[static_cast<std::size_t>(j) * nx_ + i] = std::min(field.speed_bound(box), global_);
      ranges_[static_cast<std::size_t>(j) * nx_ + i] = intersect(field.component_ranges(box, bands), global_ranges_);
    }
  }
}

template <class Visit>
bool SpeedTiles::for_tiles(double x_min, double x_max, double y_min, double y_max, Visit&& visit) const noexcept {
  if (!(x_min >= region_.x_min && x_max <= region_.x_max && y_min >= region_.y_min && y_max <= region_.y_max)) {
    return false;
  }
  const auto index = [](double v, double lo, double tile, int n) {
    return std::clamp(static_cast<int>(std::floor((v - lo) / tile)), 0, n - 1);
  };
  const int i0 = std::max(index(x_min, region_.x_min, tile_x_, nx_) - 1, 0);
  const int i1 = std::min(index(x_max, region_.x_min, tile_x_, nx_) + 1, nx_ - 1);
  const int j0 = std::max(index(y_min, region_.y_min, tile_y_, ny_) - 1, 0);
  const int j1 = std::min(index(y_max, region_.y_min, tile_y_, ny_) + 1, ny_ - 1);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) visit(static_cast<std::size_t>(j) * nx_ + i);
  }
  return true;
}

double SpeedTiles::bound(double x_min, double x_max, double y_min, double y_max) const noexcept {
  double m = 0.0;
  // Outside the region (points on its border after rounding): the region's bound.
  if (!for_tiles(x_min, x_max, y_min, y_max, [&](std::size_t t) { m = std::max(m, max_[t]); })) return global_;
  return m;
}

double SpeedTiles::along_bound(double x_min, double x_max, double y_min, double y_max, Vec2 e) const noexcept {
  double m = -std::numeric_limits<double>::infinity();
  const auto visit = [&](std::size_t t) { m = std::max(m, along(ranges_[t], max_[t], e)); };
  if (!for_tiles(x_min, x_max, y_min, y_max, visit)) return along(global_ranges_, global_, e);
  return m;
}

std::vector<DepthRange> profile_bands(std::span<const DiveProfile> profiles) {
  std::vector<DepthRange> bands;
  bands.reserve(profiles.size());
  for (const DiveProfile& p : profiles) bands.push_back({p.climb_to, p.dive_to});
  return bands;
}

std::vector<double> graph_lower_bounds(const Grid& grid, const SpeedTiles& tiles, double vehicle_speed,
                                       EdgeBound edge_bound) {
  if (!(vehicle_speed > 0.0)) throw Error(ErrorCode::internal, "graph_lower_bounds: vehicle speed must be > 0");
  const std::size_t n = grid.node_count();
  const NodeId goal = grid.goal();
  const NodeId start = grid.start();
  // An off-grid start has out-edges only (a start on a vertex is an ordinary vertex).
  const bool off_grid_start = start >= static_cast<NodeId>(grid.columns() * grid.rows());
  const auto weight = [&](NodeId u, NodeId v) { return edge_weight(grid, tiles, vehicle_speed, edge_bound, u, v); };
  std::vector<double> bound(n, std::numeric_limits<double>::infinity());
  std::vector<NodeId> heads(grid.max_out_degree());
  // The tails of the goal: the nodes with an edge into it (the start aside).
  std::vector<NodeId> goal_tails;
  for (NodeId u = 0; u < n; ++u) {
    if ((off_grid_start && u == start) || u == goal) continue;
    const std::size_t degree = grid.out_edges(u, heads);
    for (std::size_t k = 0; k < degree; ++k) {
      if (heads[k] == goal) goal_tails.push_back(u);
    }
  }
  struct Entry {
    double key;
    NodeId node;
    bool operator>(const Entry& o) const noexcept { return key > o.key || (key == o.key && node > o.node); }
  };
  std::vector<Entry> heap;
  std::vector<char> done(n, 0);
  bound[goal] = 0.0;
  heap.push_back({0.0, goal});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
    const Entry e = heap.back();
    heap.pop_back();
    const NodeId v = e.node;
    if (done[v]) continue;
    done[v] = 1;
    // Tails of v: between grid vertices every edge runs both ways, so they are
    // v's heads; the goal's are collected above; an off-grid start is done last.
    std::size_t degree = 0;
    const NodeId* tails = heads.data();
    if (v == goal) {
      tails = goal_tails.data();
      degree = goal_tails.size();
    } else {
      degree = grid.out_edges(v, heads);
    }
    for (std::size_t k = 0; k < degree; ++k) {
      const NodeId u = tails[k];
      if (u == goal || done[u]) continue;
      const double b = bound[v] + weight(u, v);
      if (b < bound[u]) {
        bound[u] = b;
        heap.push_back({b, u});
        std::push_heap(heap.begin(), heap.end(), std::greater<>{});
      }
    }
  }
  if (off_grid_start) {
    double b = std::numeric_limits<double>::infinity();
    const std::size_t degree = grid.out_edges(start, heads);
    for (std::size_t k = 0; k < degree; ++k) b = std::min(b, bound[heads[k]] + weight(start, heads[k]));
    bound[start] = b;
  }
  return bound;
}

std::vector<double> edge_lower_bounds(const Grid& grid, const SpeedTiles& tiles, double vehicle_speed,
                                      EdgeBound edge_bound) {
  if (!(vehicle_speed > 0.0)) throw Error(ErrorCode::internal, "edge_lower_bounds: vehicle speed must be > 0");
  const std::size_t degree_max = grid.max_out_degree();
  std::vector<double> out(grid.node_count() * degree_max, 0.0);
  std::vector<NodeId> heads(degree_max);
  for (NodeId u = 0; u < grid.node_count(); ++u) {
    const std::size_t degree = grid.out_edges(u, heads);
    for (std::size_t i = 0; i < degree; ++i) {
      out[static_cast<std::size_t>(u) * degree_max + i] = edge_weight(grid, tiles, vehicle_speed, edge_bound, u, heads[i]);
    }
  }
  return out;
}

}  // namespace auvplan
