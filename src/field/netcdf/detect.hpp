// Schema detection of NetCDF forecast files, one convention per file
// (internal header).
//
// detect_schema (schema.cpp) runs the steps below in order on one Context;
// each step fills its part of the Schema and leaves what later steps need
// (the velocity variables, formula terms, mask and angle variables) in the
// Context:
//   velocity.cpp       u/v by override, CF standard_name or common names; the
//                      dimension roles (T, Z, Y, X) of each
//   roms_cgrid.cpp     ROMS/CROCO C-grid: rho-point node grid, u/v face masks,
//                      and the u/v stagger found from the masks
//   cf_lonlat.cpp      longitude/latitude coordinates (1-D axes or 2-D)
//   projected_xy.cpp   projection x/y coordinates (1-D axes or 2-D)
//   time_axis.cpp      the time coordinate and its CF units
//   roms_slevels.cpp   ROMS/CROCO s-coordinate (s_rho, Cs_r, hc, Vtransform)
//   cf_zlevels.cpp     fixed depth levels (positive up/down, units)
//   grid_fields.cpp    bottom depth, free surface, land mask, grid angle on the
//                      node grid
// A new convention (another grid or vertical coordinate) is one more file with
// one step, called from detect_schema where its facts are first needed.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "field/netcdf_reader.hpp"

namespace auvplan::field::nc::detect {

using Overrides = std::map<std::string, std::string>;

// ---- text and units (util.cpp) ----
[[nodiscard]] std::string lower(std::string_view s);
[[nodiscard]] std::string trim(std::string_view s);
[[nodiscard]] std::vector<std::string> split_words(std::string_view s);
[[nodiscard]] bool starts_with(std::string_view s, std::string_view prefix);
[[nodiscard]] bool one_of(std::string_view s, std::initializer_list<std::string_view> list);
/// Seconds per time unit word ("seconds", "hours", "days", ...); NaN if unknown.
[[nodiscard]] double time_unit_seconds(const std::string& unit);
/// Metres per length unit ("m", "km", "cm"; empty: m); NaN if not a length.
[[nodiscard]] double length_unit_metres(const std::string& units);

// ---- variables (util.cpp) ----
[[nodiscard]] bool is_lon_var(const Var& v);
[[nodiscard]] bool is_lat_var(const Var& v);
/// CF time units "UNITS since DATE".
[[nodiscard]] bool is_time_units(const std::string& units);
/// The variable an override names (nullptr without the override); an
/// override naming a variable not in the file is an InputError.
[[nodiscard]] const Var* override_var(const File& f, const Overrides& overrides, const std::string& key);
[[nodiscard]] bool has_override(const Overrides& overrides, const std::string& key);
/// `v` lies on (ydim, xdim), any other dimension of length 1.
[[nodiscard]] bool on_dims(const Var& v, const std::string& ydim, const std::string& xdim);
/// "s: s_rho C: Cs_r eta: zeta" -> {s: s_rho, C: Cs_r, eta: zeta}.
[[nodiscard]] std::map<std::string, std::string> parse_formula_terms(const std::string& text);

// ---- dimension roles (velocity.cpp) ----
struct Roles {
  std::string t, z, y, x;
};
/// The time, depth, y and x dimensions of a velocity variable: from the CF
/// axis/standard_name/units of its coordinate variables, then common names,
/// then CF order (T, Z, Y, X).
[[nodiscard]] Roles velocity_roles(const File& f, const Var& var);

/// State shared by the steps of one file's detection.
struct Context {
  Context(const File& file, const Overrides& given, Schema& schema) : f(file), overrides(given), s(schema) {}
  const File& f;
  const Overrides& overrides;
  Schema& s;
  const Var* u = nullptr;
  const Var* v = nullptr;
  int velocity_hint = -1;     // from u/v names: -1 undecided, 0 east/north, 1 grid-relative
  Roles u_roles, v_roles;
  const Var* x_axis = nullptr;  // 1-D coordinate variable of the node grid's x dimension, if any
  const Var* y_axis = nullptr;
  std::map<std::string, std::string> formula_terms;  // of the vertical coordinate
  // Names a grid convention prefers for the node grid's fields (ROMS: lon_rho,
  // ...), tried by the generic steps where the file has them; `how` says why.
  struct Preferred {
    std::string name, how;
  };
  Preferred lon, lat, x, y, mask;
  // What the vertical coordinate needs: a bottom depth (required when named)
  // and the free surface.
  Found bottom_term;
  std::string bottom_what;  // e.g. "bottom depth of the s-coordinate"
  bool needs_surface = false;
  Found surface_term;
  const Var* mask_var = nullptr;
  const Var* angle_var = nullptr;
};

/// A variable on the node grid (y, x; `with_time`: also the time dimension):
/// the override `key`, else the first with one of `standard_names`, else the
/// first with one of `names`. Sets `found`. (grid_fields.cpp)
const Var* find_grid_field(const Context& c, const std::string& key,
                           std::initializer_list<std::string_view> standard_names,
                           std::initializer_list<std::string_view> names, Found& found, bool with_time);

// ---- the steps, in the order detect_schema runs them ----
void velocity_variables(Context& c);        // velocity.cpp: s.u, s.v, t/z dims, u/v dims
/// ROMS/CROCO C-grid: u on (eta_u, xi_u), v on (eta_v, xi_v), nodes at rho
/// points. Sets s.c_grid, s.x_dim, s.y_dim and returns true when it is one.
bool roms_c_grid_dims(Context& c);          // roms_cgrid.cpp
void node_grid(Context& c);                 // velocity.cpp: x/y dims (unless C-grid), sizes
void lonlat_coordinates(Context& c);        // cf_lonlat.cpp
void projected_coordinates(Context& c);     // projected_xy.cpp
/// 1-D longitude axes: whether they go round the globe. (cf_lonlat.cpp)
void longitude_wrap(Context& c);
void time_axis(Context& c);                 // time_axis.cpp
/// The vertical coordinate of s.z_dim (override "depth" or coordinate variable).
/// Also parses its CF formula_terms into c.formula_terms.
const Var& vertical_coordinate(Context& c); // cf_zlevels.cpp
/// True (and fills the s-coordinate) when `z` is a ROMS/CROCO s-coordinate.
bool roms_s_levels(Context& c, const Var& z);  // roms_slevels.cpp
void z_levels(Context& c, const Var& z);    // cf_zlevels.cpp
void surface_level(Context& c);             // cf_zlevels.cpp: no vertical dimension
void grid_fields(Context& c);               // grid_fields.cpp: h, zeta, mask, angle
void roms_face_masks(Context& c);           // roms_cgrid.cpp: mask_u, mask_v
void velocity_kind(Context& c);             // velocity.cpp
void roms_c_grid_layout(Context& c);        // roms_cgrid.cpp: u_shift, v_shift

}  // namespace auvplan::field::nc::detect
