// The rectangular n-sector grid (Eichhorn 2009) over the planning region.
//
// Vertices sit at (x_min + i*spacing, y_min + j*spacing) inside the region. For
// n sectors a vertex connects to every offset (dx, dy) in grid steps with
// max(|dx|, |dy|) <= n and gcd(|dx|, |dy|) = 1: 8, 16, 32 and 48 edges for
// n = 1..4, all with distinct directions.
//
// Start and goal: a start or goal that lies on a vertex (within 1e-9 spacing)
// is that vertex. Otherwise it becomes a node of its own, hooked to every
// vertex within n*spacing of it in both x and y (the square the n-sector
// stencil reaches): the start by edges from it, the goal by edges into it. If
// the goal is within that square of the start, a direct edge joins them too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "auvplan/geometry.hpp"

namespace auvplan {

using NodeId = std::uint32_t;
inline constexpr NodeId no_node = 0xffffffffu;

/// The graph a search runs on: nodes with positions and out-edges.
class SearchGraph {
 public:
  virtual ~SearchGraph() = default;
  [[nodiscard]] virtual std::size_t node_count() const = 0;
  /// Largest number of out-edges of any node: the capacity out_edges needs.
  [[nodiscard]] virtual std::size_t max_out_degree() const = 0;
  /// Writes the heads of u's out-edges to `heads` (capacity >= max_out_degree()),
  /// in a fixed order, and returns how many.
  virtual std::size_t out_edges(NodeId u, std::span<NodeId> heads) const = 0;
};

/// Where nodes are: what an executor needs to cost edges between them
/// (a search grid, or the free points of a route being refined).
class NodePositions {
 public:
  virtual ~NodePositions() = default;
  /// Frame coordinates of node `id` (length units).
  [[nodiscard]] virtual Vec2 position(NodeId id) const = 0;
};

struct GridConfig {
  int sectors = 3;       // n of the n-sector grid, 1..4
  double spacing = 0.0;  // vertex spacing (length units: dimensionless or m), > 0
};

struct GridOffset {
  int dx = 0;
  int dy = 0;
};

/// The offsets of the n-sector stencil, ordered by angle from +x counter-clockwise.
[[nodiscard]] std::vector<GridOffset> sector_offsets(int sectors);

class Grid final : public SearchGraph, public NodePositions {
 public:
  /// `navigable(p)` decides whether a vertex at p is kept (land and no-data
  /// points are not); it must accept the start and the goal. Throws InputError
  /// for bad configs, or a start or goal outside the region.
  Grid(const Region& region, const GridConfig& config, Vec2 start, Vec2 goal,
       const std::function<bool(Vec2)>& navigable = {});

  std::size_t node_count() const override { return positions_.size(); }
  std::size_t max_out_degree() const override { return max_degree_; }
  std::size_t out_edges(NodeId u, std::span<NodeId> heads) const override;

  [[nodiscard]] Vec2 position(NodeId id) const override { return positions_[id]; }
  [[nodiscard]] NodeId start() const noexcept { return start_; }
  [[nodiscard]] NodeId goal() const noexcept { return goal_; }
  [[nodiscard]] int columns() const noexcept { return columns_; }
  [[nodiscard]] int rows() const noexcept { return rows_; }
  [[nodiscard]] const GridConfig& config() const noexcept { return config_; }
  [[nodiscard]] const std::vector<GridOffset>& offsets() const noexcept { return offsets_; }
  /// Vertices removed because `navigable` rejected them.
  [[nodiscard]] std::size_t blocked_vertices() const noexcept { return blocked_count_; }
  [[nodiscard]] bool is_blocked(NodeId id) const { return id < blocked_.size() && blocked_[id]; }

 private:
  [[nodiscard]] NodeId vertex(int i, int j) const noexcept { return static_cast<NodeId>(j * columns_ + i); }
  NodeId attach(Vec2 p);
  [[nodiscard]] std::vector<NodeId> vertices_near(Vec2 p) const;

  Region region_;
  GridConfig config_;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<GridOffset> offsets_;
  std::vector<Vec2> positions_;
  std::vector<char> blocked_;
  std::size_t blocked_count_ = 0;
  NodeId start_ = no_node;
  NodeId goal_ = no_node;
  std::vector<NodeId> start_hooks_;  // heads of the start's edges when it is off-grid
  std::vector<char> hooked_to_goal_;  // per vertex: has an edge into an off-grid goal
  std::size_t max_degree_ = 0;
};

}  // namespace auvplan
