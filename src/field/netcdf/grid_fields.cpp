// Static fields on the node grid: bottom depth h, free surface zeta (when the
// vertical coordinate needs it), land/sea mask and grid angle, by override,
// CF standard_name or common names.
#include <numbers>

#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {

const Var* find_grid_field(const Context& c, const std::string& key,
                           std::initializer_list<std::string_view> standard_names,
                           std::initializer_list<std::string_view> names, Found& found, bool with_time) {
  const Schema& s = c.s;
  if (const Var* o = override_var(c.f, c.overrides, key)) {
    found = {o->name, "override"};
    return o;
  }
  const auto fits = [&](const Var& var) {
    if (!var.has_dim(s.y_dim) || !var.has_dim(s.x_dim)) return false;
    for (std::size_t d = 0; d < var.rank(); ++d) {
      const auto& dim = var.dims[d];
      if (dim == s.y_dim || dim == s.x_dim || var.shape[d] <= 1) continue;
      if (with_time && dim == s.t_dim) continue;
      return false;
    }
    return true;
  };
  for (const auto& var : c.f.variables()) {
    if (fits(var) && one_of(lower(var.standard_name), standard_names)) {
      found = {var.name, "standard_name " + var.standard_name};
      return &var;
    }
  }
  for (const auto& var : c.f.variables()) {
    if (fits(var) && one_of(var.name, names)) {
      found = {var.name, "name"};
      return &var;
    }
  }
  return nullptr;
}

void grid_fields(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  // Bottom depth: the one the vertical coordinate names, else by CF or name.
  if (c.bottom_term && !has_override(c.overrides, "h")) {
    if (f.find(c.bottom_term.name) == nullptr) f.fail(c.bottom_term.name, "(" + c.bottom_what + ") is not in the file");
    s.h = c.bottom_term;
  } else {
    (void)find_grid_field(c, "h",
                          {"sea_floor_depth_below_sea_level", "sea_floor_depth_below_geoid", "sea_floor_depth",
                           "sea_floor_depth_below_mean_sea_level", "model_sea_floor_depth_below_sea_level"},
                          {"h", "bathymetry", "deptho", "bathy", "depth_bottom"}, s.h, false);
  }
  // Free surface.
  if (c.needs_surface) {
    if (!has_override(c.overrides, "zeta") && c.surface_term) {
      s.zeta = c.surface_term;
    } else {
      (void)find_grid_field(c, "zeta",
                            {"sea_surface_height", "sea_surface_elevation", "sea_surface_height_above_geoid",
                             "sea_surface_height_above_sea_level"},
                            {"zeta", "ssh", "zos"}, s.zeta, true);
    }
  }
  // Land mask: the grid convention's own, else by CF or name.
  const Var* mv = nullptr;
  if (!c.mask.name.empty() && !has_override(c.overrides, "mask") && f.find(c.mask.name)) {
    mv = f.find(c.mask.name);
    s.mask = {c.mask.name, c.mask.how};
  } else {
    mv = find_grid_field(c, "mask", {"sea_binary_mask", "land_binary_mask", "area_type"},
                         {"mask", "land_mask", "landmask", "sea_mask", "tmask"}, s.mask, false);
  }
  c.mask_var = mv;
  if (mv != nullptr) {
    s.mask_land_is_one = lower(mv->standard_name) == "land_binary_mask";
    if (mv->option_1.find("land") != std::string::npos) s.mask_land_is_one = true;
    const auto meanings = split_words(lower(mv->flag_meanings));
    if (meanings.size() == mv->flag_values.size()) {
      for (std::size_t k = 0; k < meanings.size(); ++k) {
        if (meanings[k].find("land") != std::string::npos) s.mask_land_is_one = mv->flag_values[k] >= 0.5;
      }
    }
  }
  // Grid angle (x axis counterclockwise from east).
  c.angle_var = find_grid_field(c, "angle", {}, {"angle"}, s.angle, false);
  if (c.angle_var != nullptr) {
    const std::string au = lower(c.angle_var->units);
    s.angle_to_rad = starts_with(au, "deg") ? std::numbers::pi / 180.0 : 1.0;
  }
}

}  // namespace auvplan::field::nc::detect
