// Longitude/latitude coordinates of the node grid: CF 1-D axes lon(x), lat(y)
// or 2-D lon(y, x), lat(y, x) (named in the velocity's `coordinates`, or found
// by standard_name, units or common names).
#include <cmath>

#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {
namespace {

const Var* find_lonlat_2d(const Context& c, bool lon) {
  const File& f = c.f;
  const Schema& s = c.s;
  const auto test = [&](const Var& v) { return lon ? is_lon_var(v) : is_lat_var(v); };
  // Named in the velocity's `coordinates` attribute, on the node grid.
  for (const auto& name : split_words(c.u->coordinates)) {
    if (const Var* v = f.find(name); v != nullptr && test(*v) && v->rank() == 2 && on_dims(*v, s.y_dim, s.x_dim))
      return v;
  }
  for (const auto& v : f.variables()) {
    if (v.rank() == 2 && on_dims(v, s.y_dim, s.x_dim) && test(v)) return &v;
  }
  return nullptr;
}

}  // namespace

void lonlat_coordinates(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  const Var* lon = override_var(f, c.overrides, "lon");
  const Var* lat = override_var(f, c.overrides, "lat");
  std::string lon_how = lon ? "override" : "";
  std::string lat_how = lat ? "override" : "";
  if (lon == nullptr && !c.lon.name.empty() && f.find(c.lon.name)) {
    lon = f.find(c.lon.name);
    lon_how = c.lon.how;
  }
  if (lat == nullptr && !c.lat.name.empty() && f.find(c.lat.name)) {
    lat = f.find(c.lat.name);
    lat_how = c.lat.how;
  }
  const Var* xc = c.x_axis;
  const Var* yc = c.y_axis;
  if (lon == nullptr && xc != nullptr && is_lon_var(*xc)) {
    lon = xc;
    lon_how = xc->standard_name == "longitude" ? "standard_name longitude" : "units " + xc->units;
  }
  if (lat == nullptr && yc != nullptr && is_lat_var(*yc)) {
    lat = yc;
    lat_how = yc->standard_name == "latitude" ? "standard_name latitude" : "units " + yc->units;
  }
  if (lon == nullptr) {
    lon = find_lonlat_2d(c, true);
    if (lon) lon_how = lon->standard_name == "longitude" ? "standard_name longitude" : "name";
  }
  if (lat == nullptr) {
    lat = find_lonlat_2d(c, false);
    if (lat) lat_how = lat->standard_name == "latitude" ? "standard_name latitude" : "name";
  }
  if ((lon == nullptr) != (lat == nullptr)) {
    f.fail(lon ? "lat" : "lon", "not found although '" + std::string(lon ? lon->name : lat->name) + "' is");
  }
  if (lon == nullptr) return;
  const bool r1 = lon->rank() == 1 && lat->rank() == 1 && lon->dims[0] == s.x_dim && lat->dims[0] == s.y_dim;
  const bool r2 = on_dims(*lon, s.y_dim, s.x_dim) && on_dims(*lat, s.y_dim, s.x_dim);
  if (!r1 && !r2) f.fail(*lon, "is not on the grid of '" + c.u->name + "' (" + s.y_dim + ", " + s.x_dim + ")");
  s.lonlat_rank = r1 ? 1 : 2;
  s.lon = {lon->name, lon_how};
  s.lat = {lat->name, lat_how};
}

void longitude_wrap(Context& c) {
  Schema& s = c.s;
  if (s.lonlat_rank != 1) return;
  const auto lon_values = c.f.read_all(c.f.get(s.lon.name));
  if (lon_values.size() >= 2) {
    const double span = std::abs(lon_values.back() - lon_values.front());
    const double step = span / static_cast<double>(lon_values.size() - 1);
    s.lon_global = span + step >= 360.0 - 1e-6 * 360.0 && span < 360.0 + 0.5 * step;
  }
}

}  // namespace auvplan::field::nc::detect
