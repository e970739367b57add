// Current fields: the ocean current as a function of position, depth and time.
//
// Thread safety: every method of CurrentField is const and safe to call from any
// number of threads at once. A field is built once and shared read-only.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/geometry.hpp"

namespace auvplan {

/// A closed depth interval [top, bottom] in metres, positive down (top <= bottom).
struct DepthRange {
  double top = 0.0;     // m
  double bottom = 0.0;  // m
};

/// Signed bounds of a current's components (x/y units per time unit):
/// u_min <= u <= u_max and v_min <= v <= v_max.
struct ComponentRanges {
  double u_min = 0.0;
  double u_max = 0.0;
  double v_min = 0.0;
  double v_max = 0.0;
};

class CurrentField {
 public:
  virtual ~CurrentField() = default;

  /// Current velocity (x/y units per time unit) at (x, y), depth z (m) and time t.
  [[nodiscard]] virtual Vec2 velocity(double x, double y, double z, double t) const = 0;

  /// Mean velocity over the depth band [z_top, z_bottom] (m) at (x, y, t): what a
  /// vehicle yo-yoing uniformly between those depths experiences. For
  /// z_top == z_bottom it equals velocity(x, y, z_top, t).
  [[nodiscard]] virtual Vec2 band_mean(double x, double y, double z_top, double z_bottom,
                                       double t) const = 0;

  /// A true upper bound on |velocity| (any depth, any time) over `region`
  /// (used by the A* heuristic and by the traversal's early stop under a
  /// cut-off, so it must never be exceeded).
  [[nodiscard]] virtual double speed_bound(const Region& region) const = 0;

  /// True signed bounds on the components of band_mean over `region`, at any
  /// time, for every band in `bands` (depth ranges, m; empty: any band). The
  /// graph bound (bounds.hpp) takes the current along an edge from them, so
  /// like speed_bound they must never be exceeded. A field with a bottom must
  /// also bound the bands its bottom clips (a band [top, x] with x above the
  /// band's bottom, as the traverser flies it); the analytic fields have none.
  /// Default: +-speed_bound.
  [[nodiscard]] virtual ComponentRanges component_ranges(const Region& region,
                                                         std::span<const DepthRange> bands) const {
    (void)bands;
    const double s = speed_bound(region);
    return {-s, s, -s, s};
  }

  /// Depths the field describes (m, positive down).
  [[nodiscard]] virtual DepthRange depth_range() const = 0;

  /// Whether (x, y) is navigable water with data: false on land (from the
  /// model's land mask) and outside the data's footprint. Analytic fields: true.
  [[nodiscard]] virtual bool is_water(double /*x*/, double /*y*/) const { return true; }

  /// Water depth (m, positive) at (x, y); infinity where the field has no bottom.
  [[nodiscard]] virtual double water_depth(double /*x*/, double /*y*/) const {
    return std::numeric_limits<double>::infinity();
  }

  /// A lower bound on the water depth (m) anywhere in the model cell that
  /// contains (x, y): what a vehicle may safely dive to near there. Fields
  /// with no bottom: water_depth.
  [[nodiscard]] virtual double min_water_depth_near(double x, double y) const { return water_depth(x, y); }

  /// Step (frame length units) at which an edge must be sampled to see every
  /// land cell and every change of water depth; 0 when the field has neither
  /// land nor bottom (the analytic models).
  [[nodiscard]] virtual double land_sampling_step() const { return 0.0; }

  /// Short model name, e.g. "meandering_jet".
  [[nodiscard]] virtual std::string model_name() const = 0;
};

/// How to build a field: a model name plus its parameters as name/value pairs,
/// exactly as they appear in the mission file (see docs/mission-format.md).
struct CurrentConfig {
  std::string model = "meandering_jet";
  std::vector<std::pair<std::string, double>> parameters;  // analytic models
  std::vector<std::string> files;                          // netcdf: forecast files (absolute paths)
  std::vector<std::pair<std::string, std::string>> variables;  // netcdf: role -> variable name overrides
  std::vector<std::string> file_time_origins;  // netcdf: per file, ISO 8601 UTC date of dateless time units ("" none)
  /// netcdf: use only this time record (0-based, in time order) as a steady field.
  std::optional<std::size_t> record;
  std::string source = "<current>";  // for error messages: where the config came from
};

/// Builds a field. Throws InputError naming the model or parameter when the
/// model is unknown or a parameter is unknown or out of range.
[[nodiscard]] std::shared_ptr<const CurrentField> make_field(const CurrentConfig& config);

/// The analytic models and their parameter names with defaults, for documentation
/// and for `auvplan --help`.
struct ModelParameterInfo {
  std::string name;
  double default_value;
  std::string meaning;
};
[[nodiscard]] std::vector<std::string> analytic_model_names();
[[nodiscard]] std::vector<ModelParameterInfo> model_parameters(const std::string& model);

}  // namespace auvplan
