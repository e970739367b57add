// Current fields read from NetCDF ocean forecasts (CF z-levels such as HYCOM and
// Copernicus, and ROMS/CROCO native s-coordinate output), behind CurrentField.
//
// Everything is converted once, at load time, into the planning frame:
// horizontal positions in frame metres (through LocalFrame for geodetic
// missions), velocities rotated to frame x/y (m/s), depths positive down (m),
// and times in seconds since the mission's time origin. After loading the field
// is immutable and shared read-only by every thread (all methods are const and
// thread-safe, and the evaluation path does not allocate).
//
// Outside the loaded data (land, no-data points, outside the footprint, or
// outside the loaded time records) band_mean() and velocity() return NaN
// components, which the traversal treats as infeasible; is_water() says where
// data exists.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <span>
#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/geo.hpp"

namespace auvplan::field {

struct NetcdfFieldConfig {
  /// Files of one forecast (absolute or cwd-relative paths), in any order;
  /// joined along time as one series.
  std::vector<std::string> files;
  /// Explicit variable names, overriding CF detection. Keys: "u", "v", "lon",
  /// "lat", "x", "y", "depth", "time", "mask", "angle", "h", "zeta" (and for
  /// ROMS "Cs_r", "hc", "Vtransform"; "velocity_kind" = "east_north" or
  /// "grid_relative" forces how u/v are oriented; "time_origin" = an ISO 8601
  /// UTC time, see time_origins). See docs/netcdf.md.
  std::map<std::string, std::string> variables;
  /// Reference date (ISO 8601 UTC, e.g. "2000-01-01T00:00:00Z"; empty: none)
  /// of files[i]'s time when its units carry none ("second": ROMS/CROCO time
  /// since initialisation); over variables["time_origin"], which gives it for
  /// every file. A file with its own date must agree with it.
  std::vector<std::string> time_origins;
  /// Geodetic missions: the frame lon/lat are projected into. Null for
  /// cartesian missions: the file's projection X/Y (converted to m) are the frame.
  const LocalFrame* frame = nullptr;
  /// Region to load, in frame coordinates (m); a margin of one grid cell is added.
  Region region;
  /// Field time t (s) = file time (s since 1970-01-01Z) - time_origin_epoch.
  double time_origin_epoch = 0.0;
  /// Times the mission needs (s since 1970-01-01Z): the records bracketing
  /// [time_begin_epoch, time_end_epoch] are loaded (clamped to the file's). A
  /// time_begin_epoch outside the file's time range is an InputError. A file
  /// without a time axis, or with a single record, is steady (valid at all times).
  double time_begin_epoch = 0.0;
  double time_end_epoch = 0.0;
  /// Only this record (0-based, in time order) is loaded, as a steady field;
  /// the time range above is then not used.
  std::optional<std::size_t> record;
  /// Names where the config came from in messages, e.g. "mission.xml: <current>".
  std::string source;
};

/// What `auvplan field FILE...` prints.
struct NetcdfDescription {
  std::string text;  // human-readable report

  // The same facts, structured (for tests and tools).
  std::vector<std::string> files;                   // sorted by time
  std::map<std::string, std::string> variables;     // role ("u", "lon", ...) -> "name (how identified)"
  std::string grid_type;                            // "1-D lon/lat", "curvilinear 2-D lon/lat", "projected X/Y ..."
  std::size_t nx = 0, ny = 0;                       // grid nodes
  double lon_min = 0.0, lon_max = 0.0, lat_min = 0.0, lat_max = 0.0;  // degrees (NaN without lon/lat)
  std::size_t records = 0;                          // time records (0: no time axis)
  double time_begin_epoch = 0.0, time_end_epoch = 0.0;
  std::string vertical;                             // "17 z-levels ..." or "35 s-levels ..."
  std::vector<double> levels;                       // z-levels: depths (m, ascending); s-levels: s_rho
  double land_fraction = 0.0;                       // nodes that are land by the mask (or have no data)
  double surface_speed_min = 0.0, surface_speed_mean = 0.0, surface_speed_max = 0.0;  // m/s
  double speed_min = 0.0, speed_mean = 0.0, speed_max = 0.0;                          // m/s, all levels
};

/// Facts about a loaded field.
struct NetcdfFieldInfo {
  std::vector<std::string> files;               // sorted by time
  std::map<std::string, std::string> variables; // role -> "name (how identified)"
  std::string grid_type;
  std::string velocity;                         // how velocities were oriented
  std::string c_grid;                           // ROMS C-grid layout found (empty otherwise)
  // Loaded index box: file column of local column i is (i0 + i + x_roll) % nx, file row j0 + j.
  std::size_t i0 = 0, j0 = 0, ni = 0, nj = 0, x_roll = 0, nx = 0, ny = 0;
  std::size_t levels = 0;                        // levels per column in the file
  std::vector<double> record_epochs;             // loaded records (s since 1970-01-01Z)
  bool steady = false;                           // no time axis or a single record: valid at all times
  std::size_t wet_nodes = 0;
  std::size_t memory_bytes = 0;                  // resident after load
  std::size_t peak_load_bytes = 0;               // estimated peak of the arrays held during load
};

/// A CurrentField read from NetCDF. Immutable after load_netcdf_field; every
/// method is const, thread-safe and (except the introspection at the bottom)
/// allocation-free.
///
/// Interpolation: linear in time between the two bracketing records (NaN
/// outside the loaded records, never extrapolated); bilinear in the grid's
/// index space (the frame point is located in its grid cell by a bucket
/// lattice and Newton's method on the cell's bilinear map); in depth,
/// piecewise linear between the valid levels of each column, constant above
/// the shallowest and below the deepest valid level. band_mean is the exact
/// mean of that interpolant over the band (prefix integrals per column).
///
/// Land rule: a node is wet when the mask says water and it has data at every
/// loaded record. In a cell, the wet fraction m = sum of the bilinear weights
/// of its wet corners; (x, y) is water iff m >= 0.5, and then the weights are
/// renormalised over the wet corners. Elsewhere (and outside the loaded box)
/// velocity and band_mean are NaN and is_water is false.
class NetcdfField final : public CurrentField {
 public:
  [[nodiscard]] Vec2 velocity(double x, double y, double z, double t) const override;
  [[nodiscard]] Vec2 band_mean(double x, double y, double z_top, double z_bottom, double t) const override;
  /// Max |velocity| over the wet nodes of the cells meeting `region` (all
  /// records and levels): a bound, since every interpolation weight is convex.
  [[nodiscard]] double speed_bound(const Region& region) const override;
  /// A bound on |band_mean| wherever band_mean is finite in a small region:
  /// the max |velocity| over the wet nodes of the lattice's cells whose box
  /// meets it (the cells a point there can be located in), cheap for an
  /// edge's box; at least that of speed_bound's cells for any region.
  [[nodiscard]] double speed_bound_near(const Region& region) const noexcept;
  /// The least and largest u and v over the wet nodes of the lattice's cells
  /// whose box meets `region` (all records and levels, so any band): every
  /// interpolation weight is convex. Zero where no such cell is wet.
  [[nodiscard]] ComponentRanges component_ranges(const Region& region,
                                                 std::span<const DepthRange> bands) const override;
  /// 0 .. the deepest bottom (h) or level of the loaded wet nodes.
  [[nodiscard]] DepthRange depth_range() const override;
  [[nodiscard]] bool is_water(double x, double y) const override;
  /// Bilinear (same weights as the velocity) of h, or of the deepest valid
  /// level without h; 0 where is_water is false.
  [[nodiscard]] double water_depth(double x, double y) const override;
  /// The shallowest bottom of the wet corners of the cell containing (x, y):
  /// the bilinear depth along an edge can dip below its samples, never below this.
  [[nodiscard]] double min_water_depth_near(double x, double y) const override;
  /// A quarter of the shortest cell edge (frame units) among the loaded cells
  /// with water: the land of a single dry node contains a disc of 0.41 cells
  /// around it, so an edge passing within 0.3 cells of the node crosses more
  /// than two steps of land; and every cell's bottom is sampled. Cells shorter
  /// than a tenth of the median edge (degenerate seams) are not counted.
  [[nodiscard]] double land_sampling_step() const override { return land_step_; }
  [[nodiscard]] std::string model_name() const override { return "netcdf"; }

  [[nodiscard]] const NetcdfFieldInfo& info() const noexcept { return info_; }

  /// The band mean of every column (record x node; NaN at dry nodes) for the
  /// band [z_top, z_bottom] (m): what band_mean integrates at the stencil's
  /// nodes, tabulated once for a band the traverser flies often. Empty when
  /// band_mean would treat the band as a point (thinner than 1e-6 m).
  [[nodiscard]] std::vector<Vec2> column_band_means(double z_top, double z_bottom) const;
  /// band_mean(x, y, z_top, z_bottom, t) from that band's column_band_means:
  /// the same arithmetic in the same order, so bit-identical, without the
  /// depth integration.
  [[nodiscard]] Vec2 band_mean_tabulated(double x, double y, double t, const Vec2* table) const noexcept;
  /// Entries of a column_band_means table.
  [[nodiscard]] std::size_t column_count() const noexcept { return nrec_ * ni_ * nj_; }

  /// A frame point located in its cell: the wet nodes and their renormalised
  /// bilinear weights (n = 0: no water there). What every evaluation at the
  /// point computes first, independent of time and band, so a caller that
  /// evaluates the same point many times (the profiles of an edge) locates it once.
  struct Stencil {
    std::size_t node[4];
    double weight[4];
    int n;
  };
  [[nodiscard]] Stencil locate_point(double x, double y) const noexcept {
    Stencil st;
    if (!stencil(x, y, st)) st.n = 0;
    return st;
  }
  static constexpr std::size_t no_cell = static_cast<std::size_t>(-1);
  /// The cell containing (x, y) (no_cell: none), a hint for locate_point.
  [[nodiscard]] std::size_t cell_of(double x, double y) const noexcept;
  /// locate_point(x, y), trying `hint` first: the same result (the hint is
  /// taken only well inside it), cheaper when the point is in that cell.
  [[nodiscard]] Stencil locate_point(double x, double y, std::size_t hint) const noexcept;
  /// band_mean_tabulated and band_mean at a located point (bit-identical to
  /// the calls with the point's coordinates).
  [[nodiscard]] Vec2 band_mean_tabulated(const Stencil& where, double t, const Vec2* table) const noexcept;
  [[nodiscard]] Vec2 band_mean(const Stencil& where, double z_top, double z_bottom, double t) const noexcept;
  /// The columns' band means of one band, remembered by the caller across
  /// calls (a band the bottom clips on one edge meets the same few columns
  /// at every step). Empty slots hold column SIZE_MAX; reset() for another band.
  struct ColumnMemo {
    static constexpr int bits = 5;
    static constexpr std::size_t slots = std::size_t{1} << bits;
    std::size_t column[slots];
    Vec2 mean[slots];
    void reset() noexcept {
      for (std::size_t& c : column) c = static_cast<std::size_t>(-1);
    }
  };
  /// band_mean(where, z_top, z_bottom, t) with the column means kept in
  /// `memo` (bit-identical: column_mean is a pure function of column and band).
  [[nodiscard]] Vec2 band_mean(const Stencil& where, double z_top, double z_bottom, double t,
                               ColumnMemo& memo) const noexcept;

  /// Test and diagnostic hook: the stored profile of the node at file indices
  /// (i_file, j_file) for loaded record `record` (0-based among the loaded).
  struct NodeProfile {
    bool loaded = false;          // inside the loaded box
    bool wet = false;
    Vec2 position;                // frame (m)
    GeoPoint geo;                 // lon/lat (NaN without)
    double grid_angle = 0.0;      // rad, the data's x axis counterclockwise from east (0: east/north data)
    double frame_rotation = 0.0;  // rad, east/north -> frame, counterclockwise
    double bottom = 0.0;          // m
    std::vector<double> depth;    // valid levels, ascending (m)
    std::vector<Vec2> frame_velocity;
    std::vector<Vec2> east_north;
  };
  [[nodiscard]] NodeProfile node_profile(std::size_t record, std::size_t i_file, std::size_t j_file) const;

 private:
  friend std::shared_ptr<const NetcdfField> load_netcdf_field(const NetcdfFieldConfig& config);
  NetcdfField() = default;

  struct Level {
    double u, v;    // frame velocity at the level (m/s)
    double iu, iv;  // integral from the shallowest valid level down to this one (m^2/s)
  };
  struct CellBox {
    double x_min, x_max, y_min, y_max;
  };
  /// Newton for (x, y) in cell c's bilinear map (false: outside its box or no convergence).
  [[nodiscard]] bool solve_in_cell(std::size_t c, double x, double y, double& s, double& t) const noexcept;
  [[nodiscard]] bool locate(double x, double y, std::size_t& cell, double& s, double& t) const noexcept;
  [[nodiscard]] bool locate_near(double x, double y, std::size_t hint, std::size_t& cell, double& s,
                                 double& t) const noexcept;
  [[nodiscard]] bool stencil(double x, double y, Stencil& out) const noexcept;
  [[nodiscard]] bool stencil_in_cell(std::size_t c, double s, double t, Stencil& out) const noexcept;
  [[nodiscard]] bool time_weights(double t, std::size_t& r0, double& w0, std::size_t& r1, double& w1) const noexcept;
  [[nodiscard]] Vec2 column_mean(std::size_t column, double z_top, double z_bottom) const noexcept;
  [[nodiscard]] Vec2 column_value(std::size_t column, double z) const noexcept;
  [[nodiscard]] Vec2 evaluate(double x, double y, double z_top, double z_bottom, double t, bool point) const noexcept;
  [[nodiscard]] Vec2 evaluate_at(const Stencil& where, double z_top, double z_bottom, double t,
                                 bool point) const noexcept;
  /// The largest speed at the wet nodes of cell c if its box meets `region`, else 0 (m/s).
  [[nodiscard]] double cell_speed_bound(std::size_t c, const Region& region) const noexcept;
  /// Calls visit(c) for each cell of the lattice's buckets that `region` meets.
  template <class Visit>
  void for_each_cell_near(const Region& region, Visit&& visit) const noexcept;
  /// The stencil's and the two records' weighted sum of a value per column.
  template <class ColumnValue>
  [[nodiscard]] Vec2 interpolate_at(const Stencil& st, double t, ColumnValue&& column_value_at) const noexcept;

  // Loaded box: ni_ x nj_ nodes, node index j * ni_ + i.
  std::size_t ni_ = 0, nj_ = 0, nlev_ = 0, nrec_ = 0;
  std::vector<Vec2> pos_;               // frame position of each node
  std::vector<std::uint8_t> wet_;       // node wet (see the land rule)
  std::vector<double> bottom_;          // water depth at each node (m)
  std::vector<double> node_speed_;      // max |velocity| at each node over levels and records
  std::vector<ComponentRanges> node_range_;  // least and largest u, v at each node over levels and records
  // Columns: column c = record * nodes + node; level slots c * nlev_ .. + count_[c].
  std::vector<std::uint16_t> count_;
  std::vector<double> depth_;
  std::vector<Level> level_;
  std::vector<double> times_;           // field time of the loaded records (s)
  bool steady_ = false;
  double depth_max_ = 0.0;
  double land_step_ = 0.0;
  // Cells: cell c = j * (ni_ - 1) + i with corners (i, j), (i+1, j), (i, j+1), (i+1, j+1).
  std::vector<CellBox> cell_box_;
  std::vector<std::uint8_t> cell_wet_;  // bit 0..3: corners 00, 10, 01, 11 wet
  // Bucket lattice over the frame: cells whose box meets each bucket (CSR).
  double lattice_x0_ = 0.0, lattice_y0_ = 0.0, lattice_inv_dx_ = 0.0, lattice_inv_dy_ = 0.0;
  std::size_t lattice_nx_ = 0, lattice_ny_ = 0;
  std::vector<std::uint32_t> lattice_start_;
  std::vector<std::uint32_t> lattice_cells_;
  // For node_profile.
  std::vector<GeoPoint> geo_;
  std::vector<double> grid_angle_, frame_rotation_;
  NetcdfFieldInfo info_;
};

/// Loads a field. Throws InputError naming the file and the variable for
/// unreadable files, missing velocity variables, unparsable time units, or a
/// region or time outside the file's.
[[nodiscard]] std::shared_ptr<const NetcdfField> load_netcdf_field(const NetcdfFieldConfig& config);

/// Describes forecast files for a pilot (variables found and how, grid type and
/// extent, time range, depth levels, land fraction, current speed statistics).
[[nodiscard]] NetcdfDescription describe_netcdf(const std::vector<std::string>& files,
                                                const std::map<std::string, std::string>& variables = {});

}  // namespace auvplan::field
