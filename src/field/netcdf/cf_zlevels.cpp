// The vertical coordinate variable (CF coordinate of the depth dimension) and
// fixed depth levels: units, positive up/down (or heights, or negative
// depths) converted to depth in metres, positive down.
#include <algorithm>
#include <cmath>

#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {

const Var& vertical_coordinate(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  const Var* z = override_var(f, c.overrides, "depth");
  std::string how = "override";
  if (z == nullptr) {
    if (const Var* v = f.find(s.z_dim); v != nullptr && v->rank() == 1 && v->dims[0] == s.z_dim) {
      z = v;
      how = !v->standard_name.empty() ? "standard_name " + v->standard_name
                                      : "coordinate variable of dimension " + s.z_dim;
    }
  }
  if (z == nullptr) f.fail(s.z_dim, "(depth): no vertical coordinate for dimension '" + s.z_dim + "'");
  if (z->rank() != 1 || z->shape[0] != s.nz) f.fail(*z, "(depth) is not a coordinate of dimension " + s.z_dim);
  s.vertical = {z->name, how};
  c.formula_terms = parse_formula_terms(z->formula_terms);
  return *z;
}

void z_levels(Context& c, const Var& z) {
  const File& f = c.f;
  Schema& s = c.s;
  const std::string sn = lower(z.standard_name);
  s.vertical_kind = VerticalKind::z_levels;
  s.depth_to_m = length_unit_metres(z.units);
  if (std::isnan(s.depth_to_m)) f.fail(z, "(depth) has units '" + z.units + "', not a length");
  s.z_depth = f.read_all(z);
  for (double& value : s.z_depth) {
    if (!std::isfinite(value)) f.fail(z, "(depth) has a missing value");
    value *= s.depth_to_m;
  }
  bool flip = false;
  if (z.positive == "up") {
    flip = true;
    s.vertical_how = "positive=up: flipped to depth";
  } else if (z.positive == "down") {
    s.vertical_how = "positive=down";
  } else if (one_of(sn, {"height", "altitude", "height_above_mean_sea_level"})) {
    flip = true;
    s.vertical_how = "standard_name " + sn + ": flipped to depth";
  } else {
    const bool all_nonpositive = std::all_of(s.z_depth.begin(), s.z_depth.end(), [](double d) { return d <= 0.0; });
    const bool some_negative = std::any_of(s.z_depth.begin(), s.z_depth.end(), [](double d) { return d < 0.0; });
    flip = all_nonpositive && some_negative;
    s.vertical_how =
        flip ? "no positive attribute, values <= 0: flipped to depth" : "no positive attribute, values >= 0: depth";
  }
  if (flip) {
    for (double& value : s.z_depth) value = -value;
  }
  std::vector<double> sorted = s.z_depth;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) f.fail(z, "(depth) has a level twice");
}

void surface_level(Context& c) {
  Schema& s = c.s;
  s.vertical_kind = VerticalKind::surface;
  s.vertical_how = "no vertical dimension: surface current at depth 0";
  s.z_depth = {0.0};
}

}  // namespace auvplan::field::nc::detect
