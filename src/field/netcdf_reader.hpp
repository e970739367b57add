// NetCDF reading for the NetCDF current field (internal header).
//
// Three layers:
//   File     RAII handle of one NetCDF file: metadata of every variable,
//            hyperslab reads unpacked (scale_factor, add_offset) with _FillValue
//            and missing_value turned into NaN, and a truncation check for the
//            classic formats (whose reads past the end of a cut file silently
//            return zeros).
//   Schema   what one file holds, found from CF metadata (standard_name, axis,
//            units, positive, formula_terms) with explicit name overrides: the
//            velocity components and how they are oriented, the horizontal
//            coordinates, time, the vertical coordinate, mask, angle, bottom
//            depth and free surface, and ROMS/CROCO C-grid layout.
//   Dataset  the files of one forecast joined along time.
// and the readers the field and `auvplan field` use: the full grid coordinates,
// the static fields of an index box, and one time record of an index box with
// the velocity at the grid nodes (ROMS: averaged from the C-grid u/v points)
// and the depth of every level (ROMS: from the s-coordinate transform).
//
// All errors are InputError naming the file and the variable.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace auvplan::field::nc {

/// Metadata of one variable.
struct Var {
  int id = -1;
  std::string name;
  int type = 0;                     // nc_type
  std::vector<std::string> dims;    // dimension names, storage order
  std::vector<std::size_t> shape;   // dimension lengths
  std::string standard_name, units, axis, positive, long_name, coordinates, calendar, formula_terms;
  std::string flag_meanings, option_0, option_1;
  std::vector<double> flag_values;
  double scale_factor = 1.0;
  double add_offset = 0.0;
  std::optional<double> fill_value;
  bool fill_type_differs = false;   // _FillValue given in another type than the data (compared unpacked too)
  std::vector<double> missing_values;

  [[nodiscard]] std::size_t rank() const noexcept { return dims.size(); }
  [[nodiscard]] int dim_index(std::string_view dim) const noexcept;
  [[nodiscard]] bool has_dim(std::string_view dim) const noexcept { return dim_index(dim) >= 0; }
  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] bool packed() const noexcept { return scale_factor != 1.0 || add_offset != 0.0; }
};

class File {
 public:
  /// Opens `path` read-only. Throws InputError when it is missing, not NetCDF,
  /// unreadable or (classic formats) shorter than its header says.
  explicit File(std::string path);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  File(File&& other) noexcept;
  File& operator=(File&& other) noexcept;

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] const std::vector<Var>& variables() const noexcept { return vars_; }
  [[nodiscard]] const Var* find(std::string_view name) const noexcept;
  [[nodiscard]] const Var& get(std::string_view name) const;  // throws naming the variable
  [[nodiscard]] bool has_dim(std::string_view name) const noexcept;
  [[nodiscard]] std::size_t dim_length(std::string_view name) const noexcept;  // 0 if absent
  [[nodiscard]] std::optional<std::string> global_text(const std::string& name) const;
  [[nodiscard]] std::optional<std::vector<double>> global_numbers(const std::string& name) const;
  /// Name of the format ("netCDF-4", "classic", "64-bit offset", ...).
  [[nodiscard]] std::string format_name() const;

  /// Reads the hyperslab start/count (storage order) unpacked into `out`
  /// (storage order, row-major); missing values become NaN.
  void read(const Var& var, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
            double* out) const;
  [[nodiscard]] std::vector<double> read_all(const Var& var) const;
  /// First element, unpacked (NaN when missing).
  [[nodiscard]] double read_scalar(const Var& var) const;

  /// "PATH: variable 'NAME'"
  [[nodiscard]] std::string where(const Var& var) const;
  [[nodiscard]] std::string where(std::string_view var_name) const;
  [[noreturn]] void fail(const Var& var, const std::string& what) const;
  [[noreturn]] void fail(std::string_view var_name, const std::string& what) const;

 private:
  void check_classic_size() const;

  std::string path_;
  std::shared_ptr<const std::vector<unsigned char>> memory_;  // in-memory datasets: their bytes
  int ncid_ = -1;
  std::vector<Var> vars_;
  std::map<std::string, std::size_t, std::less<>> dims_;
};

enum class VelocityKind {
  east_north,     // eastward/northward components
  grid_relative,  // along the grid's X (xi) and Y (eta) index directions
};
enum class VerticalKind {
  surface,   // no vertical dimension: one level at depth 0
  z_levels,  // fixed depths
  s_levels,  // ROMS/CROCO terrain-following s-coordinates
};

/// A variable found in the file and how it was identified
/// ("standard_name x_sea_water_velocity", "name", "override", ...).
struct Found {
  std::string name;
  std::string how;
  [[nodiscard]] bool found() const noexcept { return !name.empty(); }
  explicit operator bool() const noexcept { return found(); }
};

/// What one file holds and where.
struct Schema {
  std::string path;
  Found u, v, lon, lat, x, y, time, vertical, mask, mask_u, mask_v, angle, h, zeta;
  Found cs_r_var, hc_var, vtransform_var;  // ROMS s-coordinate parameters
  VelocityKind velocity_kind = VelocityKind::east_north;
  std::string velocity_kind_how;

  // Node grid (ROMS: rho points). Dimension names; empty when absent.
  std::string x_dim, y_dim, t_dim, z_dim;
  std::size_t nx = 0, ny = 0, nz = 1, nt = 0;
  // Dimensions of u and v (differ from the node grid's on a ROMS C-grid).
  std::string u_x_dim, u_y_dim, v_x_dim, v_y_dim;

  // ROMS/CROCO C-grid: u[k] lies between nodes k - 1 + u_shift and k + u_shift
  // along x (u_shift 1 is the classic ROMS layout, xi_u = xi_rho - 1, and also
  // a subset cut at the same start index in xi_u and xi_rho); v likewise along y.
  bool c_grid = false;
  int u_shift = 1, v_shift = 1;
  std::string c_grid_how;

  int lonlat_rank = 0;  // 0 none, 1 (lon(x), lat(y)), 2 (lon(y,x), lat(y,x))
  int xy_rank = 0;      // 0 none, 1 projection axes X(x), Y(y), 2 x(y,x), y(y,x)
  double xy_to_m = 1.0;
  std::string xy_units;
  bool lon_global = false;  // 1-D longitude axis going round the globe

  VerticalKind vertical_kind = VerticalKind::surface;
  std::vector<double> z_depth;  // z-levels: depth (m, positive down), file order
  std::string vertical_how;     // e.g. "positive=down", "values negative: flipped"
  int vtransform = 0;
  double hc = 0.0;
  std::vector<double> s_rho, cs_r;  // file order

  std::vector<double> times;  // epoch seconds, file order (empty: no time axis)
  std::string time_units;

  bool mask_land_is_one = false;  // land_binary_mask
  double angle_to_rad = 1.0;
  double depth_to_m = 1.0;        // units of the vertical coordinate / h
};

/// Finds the variables of one file. `overrides` maps "u", "v", "lon", "lat",
/// "x", "y", "depth", "time", "mask", "angle", "h", "zeta" (and "Cs_r", "hc",
/// "Vtransform") to variable names; "time_origin" gives the reference date
/// (ISO 8601 UTC) of time units without one. Throws InputError naming the file
/// and the variable.
[[nodiscard]] Schema detect_schema(const File& file, const std::map<std::string, std::string>& overrides);

/// Parses CF time units "UNITS since DATE" into (seconds per unit, epoch of
/// DATE). Throws InputError with `what` (file and variable) in the message.
[[nodiscard]] std::pair<double, double> parse_time_units(const std::string& units, const std::string& what);

struct RecordRef {
  double epoch = 0.0;     // s since 1970-01-01Z
  std::size_t file = 0;   // index into Dataset files (sorted by time)
  std::size_t index = 0;  // record index in that file
};

/// The files of one forecast joined along time: files sorted by their first
/// time, records sorted by time; a time present twice (in one file or in two)
/// is an InputError. Static fields (coordinates, mask, h, angle, s-coordinate
/// parameters) come from the first file; every file must have the same grid.
/// `time_origins[i]` (ISO 8601 UTC, empty: none) is file i's "time_origin",
/// over the one in `overrides`.
class Dataset {
 public:
  Dataset(const std::vector<std::string>& paths, const std::map<std::string, std::string>& overrides,
          const std::vector<std::string>& time_origins = {});

  [[nodiscard]] const Schema& schema() const noexcept { return schemas_.front(); }
  [[nodiscard]] const Schema& schema(std::size_t file) const noexcept { return schemas_[file]; }
  [[nodiscard]] const File& file(std::size_t i) const noexcept { return files_[i]; }
  [[nodiscard]] std::size_t file_count() const noexcept { return files_.size(); }
  /// Sorted by time; empty when the files have no time axis.
  [[nodiscard]] const std::vector<RecordRef>& records() const noexcept { return records_; }
  /// The file name(s) for messages.
  [[nodiscard]] std::string names() const;

 private:
  std::vector<File> files_;
  std::vector<Schema> schemas_;
  std::vector<RecordRef> records_;
};

/// Horizontal coordinates of the whole node grid.
struct GridCoordinates {
  // lon/lat: rank 1: lon[nx], lat[ny]; rank 2: [ny * nx] (row j, column i).
  std::vector<double> lon, lat;
  // x/y (m): rank 1: x[nx], y[ny]; rank 2: [ny * nx].
  std::vector<double> x, y;
};
[[nodiscard]] GridCoordinates read_coordinates(const Dataset& data);

/// A box of nodes in the grid's index space. For a global longitude axis the
/// index space is rolled: file column = (i + x_roll) mod nx.
struct Box {
  std::size_t i0 = 0, ni = 0, j0 = 0, nj = 0;
  std::size_t x_roll = 0;
  std::size_t nx = 0;  // file columns (for the roll)
  [[nodiscard]] std::size_t file_i(std::size_t i_local) const noexcept { return (i0 + i_local + x_roll) % nx; }
  [[nodiscard]] std::size_t file_j(std::size_t j_local) const noexcept { return j0 + j_local; }
  [[nodiscard]] std::size_t nodes() const noexcept { return ni * nj; }
};

/// Static fields of the box's nodes, row-major [j * ni + i]; NaN where absent.
struct StaticFields {
  std::vector<double> lon, lat;  // degrees
  std::vector<double> x, y;      // m
  std::vector<double> water;     // 1 water, 0 land (1 everywhere without a mask)
  std::vector<double> h;         // bottom depth (m), NaN without h
  std::vector<double> angle;     // grid angle (rad, x axis counterclockwise from east), NaN without `angle`
  // ROMS C-grid: masks of the u/v points around the box (see RecordFields).
  std::vector<double> mask_u, mask_v;
};
[[nodiscard]] StaticFields read_static(const Dataset& data, const Box& box, const GridCoordinates& coords);

/// One time record of the box, per level k (file order) and node:
/// index (k * nj + j) * ni + i.
struct RecordFields {
  std::vector<double> a, b;  // velocity components as the schema's kind says (m/s); NaN missing
  std::vector<double> depth; // depth of each level (m, positive down); NaN where unknown
};
/// Reads record `record` (an index into data.records(), or 0 without a time
/// axis). ROMS C-grid: u/v averaged to the nodes where both neighbouring
/// faces are known (a land-masked face counts as zero velocity, a face missing
/// from the file or _FillValue does not); s-level depths from zeta of this record.
void read_record(const Dataset& data, std::size_t record, const Box& box, const StaticFields& statics,
                 RecordFields& out);

/// Bytes of the largest temporary buffers read_record allocates for a box.
[[nodiscard]] std::size_t record_read_bytes(const Schema& schema, const Box& box) noexcept;

}  // namespace auvplan::field::nc
