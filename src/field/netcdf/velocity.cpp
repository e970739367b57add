// The velocity variables, their dimension roles, the node grid they lie on and
// how their components are oriented (CF standard names, common names).
#include <algorithm>

#include "auvplan/error.hpp"
#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {
namespace {

enum class Role { unknown, t, z, y, x };

Role coordinate_role(const Var& c) {
  const std::string axis = lower(c.axis);
  if (axis == "t") return Role::t;
  if (axis == "z") return Role::z;
  if (axis == "y") return Role::y;
  if (axis == "x") return Role::x;
  const std::string sn = lower(c.standard_name);
  if (sn == "time" || is_time_units(c.units)) return Role::t;
  if (!c.positive.empty() || one_of(sn, {"depth", "height", "altitude"}) || starts_with(sn, "ocean_s_coordinate") ||
      starts_with(sn, "ocean_sigma") || starts_with(sn, "ocean_double_sigma"))
    return Role::z;
  if (sn == "projection_y_coordinate" || sn == "grid_latitude" || is_lat_var(c)) return Role::y;
  if (sn == "projection_x_coordinate" || sn == "grid_longitude" || is_lon_var(c)) return Role::x;
  return Role::unknown;
}

Role name_role(std::string_view dim) {
  const std::string d = lower(dim);
  if (one_of(d, {"time", "t", "ocean_time", "mt", "time_counter", "valid_time"})) return Role::t;
  if (one_of(d, {"s_rho", "s_w", "depth", "z", "lev", "level", "deptht", "depthu", "depthv", "zlev", "sigma"}))
    return Role::z;
  if (starts_with(d, "eta_") || one_of(d, {"y", "lat", "latitude", "j", "nj", "yc", "rlat"})) return Role::y;
  if (starts_with(d, "xi_") || one_of(d, {"x", "lon", "longitude", "i", "ni", "xc", "rlon"})) return Role::x;
  return Role::unknown;
}

Role dim_role(const File& f, const std::string& dim) {
  if (const Var* c = f.find(dim); c != nullptr && c->rank() == 1 && c->dims[0] == dim) {
    const Role r = coordinate_role(*c);
    if (r != Role::unknown) return r;
  }
  return name_role(dim);
}

// 0 east/north, 1 along the grid's x/y, -1 neither.
int standard_name_kind(const std::string& standard_name, bool x_component) {
  const std::string sn = lower(standard_name);
  if (x_component) {
    if (one_of(sn, {"eastward_sea_water_velocity", "surface_eastward_sea_water_velocity",
                    "eastward_sea_water_velocity_assuming_no_tide", "baroclinic_eastward_sea_water_velocity",
                    "eastward_water_velocity"}))
      return 0;
    if (one_of(sn, {"x_sea_water_velocity", "sea_water_x_velocity", "surface_x_sea_water_velocity",
                    "sea_water_x_velocity_at_u_location"}))  // CROCO
      return 1;
  } else {
    if (one_of(sn, {"northward_sea_water_velocity", "surface_northward_sea_water_velocity",
                    "northward_sea_water_velocity_assuming_no_tide", "baroclinic_northward_sea_water_velocity",
                    "northward_water_velocity"}))
      return 0;
    if (one_of(sn, {"y_sea_water_velocity", "sea_water_y_velocity", "surface_y_sea_water_velocity",
                    "sea_water_y_velocity_at_v_location"}))  // CROCO
      return 1;
  }
  return -1;
}

// Best candidate of one class: the variable with the most dimensions (a 3-D
// current over a surface one), first in the file on a tie.
const Var* best_of(const File& f, auto&& predicate) {
  const Var* best = nullptr;
  for (const auto& v : f.variables()) {
    if (v.rank() < 2 || !predicate(v)) continue;
    if (best == nullptr || v.rank() > best->rank()) best = &v;
  }
  return best;
}

struct Component {
  const Var* var = nullptr;
  std::string how;
  int kind = -1;
};

Component pick_component(const File& f, const Overrides& overrides, bool x_comp) {
  Component out;
  if (const Var* o = override_var(f, overrides, x_comp ? "u" : "v")) {
    return {o, "override", standard_name_kind(o->standard_name, x_comp)};
  }
  for (int wanted : {0, 1}) {
    const Var* c = best_of(f, [&](const Var& v) { return standard_name_kind(v.standard_name, x_comp) == wanted; });
    if (c != nullptr) return {c, "standard_name " + c->standard_name, wanted};
  }
  static const std::vector<std::string_view> east_u{"water_u", "uo", "ucur", "uoe"};
  static const std::vector<std::string_view> east_v{"water_v", "vo", "vcur", "von"};
  const auto in = [](std::string_view name, const std::vector<std::string_view>& list) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  if (const Var* c = best_of(f, [&](const Var& v) { return in(v.name, x_comp ? east_u : east_v); })) {
    return {c, "name", 0};
  }
  static const std::vector<std::string_view> plain_u{"u", "U"};
  static const std::vector<std::string_view> plain_v{"v", "V"};
  if (const Var* c = best_of(f, [&](const Var& v) { return in(v.name, x_comp ? plain_u : plain_v); })) {
    return {c, "name", -1};
  }
  return out;
}

}  // namespace

Roles velocity_roles(const File& f, const Var& var) {
  Roles r;
  std::vector<int> unknown;
  for (std::size_t d = 0; d < var.rank(); ++d) {
    std::string* slot = nullptr;
    switch (dim_role(f, var.dims[d])) {
      case Role::t: slot = &r.t; break;
      case Role::z: slot = &r.z; break;
      case Role::y: slot = &r.y; break;
      case Role::x: slot = &r.x; break;
      case Role::unknown: break;
    }
    if (slot != nullptr && slot->empty()) {
      *slot = var.dims[d];
    } else {
      unknown.push_back(static_cast<int>(d));
    }
  }
  // CF order (T, Z, Y, X): unresolved trailing dimensions are Y and X.
  std::vector<int> rest;
  for (auto it = unknown.rbegin(); it != unknown.rend(); ++it) {
    const auto& name = var.dims[static_cast<std::size_t>(*it)];
    if (r.x.empty() && var.shape[static_cast<std::size_t>(*it)] > 1) {
      r.x = name;
    } else if (r.y.empty() && var.shape[static_cast<std::size_t>(*it)] > 1) {
      r.y = name;
    } else {
      rest.insert(rest.begin(), *it);
    }
  }
  for (int d : rest) {
    const auto& name = var.dims[static_cast<std::size_t>(d)];
    if (var.shape[static_cast<std::size_t>(d)] <= 1) continue;
    if (r.t.empty() && (lower(name).find("time") != std::string::npos)) {
      r.t = name;
    } else if (r.z.empty()) {
      r.z = name;
    } else if (r.t.empty()) {
      r.t = name;
    } else {
      f.fail(var, "dimension '" + name + "' is neither time, depth, y nor x");
    }
  }
  if (r.x.empty() || r.y.empty()) f.fail(var, "has no horizontal (y, x) dimensions");
  return r;
}

void velocity_variables(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  const Component pu = pick_component(f, c.overrides, true);
  const Component pv = pick_component(f, c.overrides, false);
  if (pu.var == nullptr || pv.var == nullptr) {
    throw InputError(f.path() + ": no current velocity variables (variable '" + std::string(pu.var ? "v" : "u") +
                     "'): looked for standard_name eastward_/northward_sea_water_velocity or "
                     "x_/y_sea_water_velocity, names water_u/water_v, uo/vo, u/v; name them with "
                     "variables u=... v=...");
  }
  if (pu.kind >= 0 && pv.kind >= 0 && pu.kind != pv.kind) {
    f.fail(*pv.var, "is " + std::string(pv.kind == 0 ? "east/north" : "grid-relative") + " but '" + pu.var->name +
                        "' is " + (pu.kind == 0 ? "east/north" : "grid-relative"));
  }
  c.velocity_hint = pu.kind >= 0 ? pu.kind : pv.kind;
  c.u = pu.var;
  c.v = pv.var;
  s.u = {pu.var->name, pu.how};
  s.v = {pv.var->name, pv.how};

  c.u_roles = velocity_roles(f, *c.u);
  c.v_roles = velocity_roles(f, *c.v);
  const Roles& ur = c.u_roles;
  const Roles& vr = c.v_roles;
  s.t_dim = ur.t;
  s.z_dim = ur.z;
  s.u_x_dim = ur.x;
  s.u_y_dim = ur.y;
  s.v_x_dim = vr.x;
  s.v_y_dim = vr.y;
  if (vr.t != ur.t || vr.z != ur.z) f.fail(*c.v, "has other time or depth dimensions than '" + c.u->name + "'");
}

void node_grid(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  const Roles& ur = c.u_roles;
  const Roles& vr = c.v_roles;
  if (!s.c_grid) {
    if (vr.x != ur.x || vr.y != ur.y)
      f.fail(*c.v, "is on other horizontal dimensions (" + vr.y + ", " + vr.x + ") than '" + c.u->name + "' (" +
                       ur.y + ", " + ur.x + ")");
    s.x_dim = ur.x;
    s.y_dim = ur.y;
  }
  s.nx = f.dim_length(s.x_dim);
  s.ny = f.dim_length(s.y_dim);
  s.nz = s.z_dim.empty() ? 1 : f.dim_length(s.z_dim);
  s.nt = s.t_dim.empty() ? 0 : f.dim_length(s.t_dim);
  if (s.nx < 2 || s.ny < 2) f.fail(*c.u, "needs at least 2 x 2 grid nodes (has " + std::to_string(s.ny) + " x " +
                                             std::to_string(s.nx) + ")");
  // 1-D coordinate variables of the node grid's dimensions (axes), if any.
  c.x_axis = f.find(s.x_dim);
  c.y_axis = f.find(s.y_dim);
  if (c.x_axis != nullptr && (c.x_axis->rank() != 1 || c.x_axis->dims[0] != s.x_dim)) c.x_axis = nullptr;
  if (c.y_axis != nullptr && (c.y_axis->rank() != 1 || c.y_axis->dims[0] != s.y_dim)) c.y_axis = nullptr;
}

void velocity_kind(Context& c) {
  Schema& s = c.s;
  if (const auto it = c.overrides.find("velocity_kind"); it != c.overrides.end() && !it->second.empty()) {
    if (it->second == "east_north") {
      s.velocity_kind = VelocityKind::east_north;
    } else if (it->second == "grid_relative") {
      s.velocity_kind = VelocityKind::grid_relative;
    } else {
      throw InputError(c.f.path() + ": velocity_kind='" + it->second + "': expected east_north or grid_relative");
    }
    s.velocity_kind_how = "override";
  } else if (c.velocity_hint == 0) {
    s.velocity_kind = VelocityKind::east_north;
    s.velocity_kind_how = "standard_name or name says eastward/northward";
  } else if (c.velocity_hint == 1) {
    s.velocity_kind = VelocityKind::grid_relative;
    s.velocity_kind_how = "standard_name says along the grid's x/y";
  } else if (s.c_grid || c.angle_var != nullptr || (s.xy_rank > 0 && s.lonlat_rank != 1)) {
    s.velocity_kind = VelocityKind::grid_relative;
    s.velocity_kind_how = std::string("plain names u/v on a ") +
                          (s.c_grid ? "ROMS grid" : c.angle_var != nullptr ? "grid with 'angle'" : "projected grid") +
                          ": taken as grid-relative";
  } else {
    s.velocity_kind = VelocityKind::east_north;
    s.velocity_kind_how = "plain names u/v on a longitude/latitude grid: taken as east/north";
  }
}

}  // namespace auvplan::field::nc::detect
