// Projection x/y coordinates of the node grid: CF 1-D projection axes X(x),
// Y(y) (standard_name projection_x/y_coordinate, or axis X/Y with a length
// unit) or 2-D x(y, x), y(y, x); converted to metres.
#include <cmath>

#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {
namespace {

bool is_projection_axis(const Var* c) {
  if (c == nullptr || is_lon_var(*c) || is_lat_var(*c)) return false;
  const std::string sn = lower(c->standard_name);
  return sn == "projection_x_coordinate" || sn == "projection_y_coordinate" ||
         ((lower(c->axis) == "x" || lower(c->axis) == "y") && !std::isnan(length_unit_metres(c->units)));
}

}  // namespace

void projected_coordinates(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  const Var* px = override_var(f, c.overrides, "x");
  const Var* py = override_var(f, c.overrides, "y");
  std::string xy_how = "override";
  if (px == nullptr && py == nullptr && is_projection_axis(c.x_axis) && is_projection_axis(c.y_axis)) {
    px = c.x_axis;
    py = c.y_axis;
    xy_how = px->standard_name.empty() ? "axis X/Y" : "standard_name " + px->standard_name;
  }
  if (px == nullptr && py == nullptr && !c.x.name.empty() && f.find(c.x.name) && f.find(c.y.name)) {
    px = f.find(c.x.name);
    py = f.find(c.y.name);
    xy_how = c.x.how;
  }
  if (px == nullptr && py == nullptr) {
    for (const auto& var : f.variables()) {
      if (var.rank() == 2 && on_dims(var, s.y_dim, s.x_dim) && lower(var.standard_name) == "projection_x_coordinate")
        px = &var;
      if (var.rank() == 2 && on_dims(var, s.y_dim, s.x_dim) && lower(var.standard_name) == "projection_y_coordinate")
        py = &var;
    }
    if (px && py) xy_how = "standard_name projection_x_coordinate";
  }
  if ((px == nullptr) != (py == nullptr)) f.fail(px ? "y" : "x", "(projection coordinate) not found");
  if (px == nullptr) return;
  const bool r1 = px->rank() == 1 && py->rank() == 1 && px->dims[0] == s.x_dim && py->dims[0] == s.y_dim;
  const bool r2 = on_dims(*px, s.y_dim, s.x_dim) && on_dims(*py, s.y_dim, s.x_dim);
  if (!r1 && !r2) f.fail(*px, "is not on the grid of '" + c.u->name + "'");
  s.xy_rank = r1 ? 1 : 2;
  s.xy_to_m = length_unit_metres(px->units);
  if (std::isnan(s.xy_to_m)) f.fail(*px, "has units '" + px->units + "', not a length (m or km)");
  s.xy_units = px->units.empty() ? "m (no units attribute)" : px->units;
  const auto how_of = [&](const Var* v) {
    return xy_how.rfind("standard_name", 0) == 0 && !v->standard_name.empty() ? "standard_name " + v->standard_name
                                                                               : xy_how;
  };
  s.x = {px->name, how_of(px)};
  s.y = {py->name, how_of(py)};
}

}  // namespace auvplan::field::nc::detect
