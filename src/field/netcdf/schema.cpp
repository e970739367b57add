// detect_schema: the detection steps of detect.hpp in order.
#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc {

Schema detect_schema(const File& f, const std::map<std::string, std::string>& overrides) {
  Schema s;
  s.path = f.path();
  detect::Context c(f, overrides, s);
  detect::velocity_variables(c);
  detect::roms_c_grid_dims(c);
  detect::node_grid(c);

  detect::lonlat_coordinates(c);
  detect::projected_coordinates(c);
  if (s.lonlat_rank == 0 && s.xy_rank == 0) {
    f.fail(s.x_dim, "(x coordinate): no longitude/latitude or projection x/y coordinates found for the grid of '" +
                        c.u->name + "'; name them with variables lon=... lat=... or x=... y=...");
  }
  detect::longitude_wrap(c);

  detect::time_axis(c);

  if (s.z_dim.empty()) {
    detect::surface_level(c);
  } else {
    const Var& z = detect::vertical_coordinate(c);
    if (!detect::roms_s_levels(c, z)) detect::z_levels(c, z);
  }

  detect::grid_fields(c);
  detect::roms_face_masks(c);
  detect::velocity_kind(c);
  detect::roms_c_grid_layout(c);
  return s;
}

}  // namespace auvplan::field::nc
