// ROMS/CROCO terrain-following s-coordinate: s_rho, the stretching curve
// C(s) and the critical depth hc (variables or CROCO global attributes, named
// by the CF formula_terms where present), Vtransform; the bottom depth and
// free surface the transform needs are named for grid_fields.
#include <cmath>
#include <utility>

#include "field/netcdf/detect.hpp"
#include "field/roms_vertical.hpp"

namespace auvplan::field::nc::detect {
namespace {

// A file with only some of the run's s-levels (a subset of s_rho) whose C(s)
// covers all N levels (CROCO's global attribute Cs_r): keeps the values of the
// levels present, matched by s to the run's own levels, the global sc_r or
// ROMS's s_k = (k - N + 1/2) / N. Leaves `cs` as it is when a level does not match.
void pick_present_levels(Context& c, const Var& z, std::vector<double>& cs) {
  const std::size_t n = cs.size();
  std::vector<double> s_all(n);
  if (auto g = c.f.global_numbers("sc_r"); g && g->size() == n) {
    s_all = *g;
  } else {
    for (std::size_t k = 0; k < n; ++k) s_all[k] = (static_cast<double>(k) - static_cast<double>(n) + 0.5) / static_cast<double>(n);
  }
  std::vector<double> picked;
  for (double value : c.s.s_rho) {
    for (std::size_t k = 0; k < n; ++k) {
      if (std::abs(s_all[k] - value) <= 1e-5 / static_cast<double>(n)) {
        picked.push_back(cs[k]);
        break;
      }
    }
  }
  if (picked.size() != c.s.s_rho.size()) return;
  cs = std::move(picked);
  c.s.cs_r_var.how += ", the " + std::to_string(cs.size()) + " of " + std::to_string(n) + " levels in " + z.name +
                      " matched by s";
}

}  // namespace

bool roms_s_levels(Context& c, const Var& z) {
  const File& f = c.f;
  Schema& s = c.s;
  auto& terms = c.formula_terms;
  const std::string sn = lower(z.standard_name);
  if (!(starts_with(sn, "ocean_s_coordinate") || z.name == "s_rho" || terms.count("C") > 0)) return false;
  s.vertical_kind = VerticalKind::s_levels;
  s.s_rho = f.read_all(z);
  for (double value : s.s_rho) {
    if (!(value >= -1.0 - 1e-9 && value <= 1e-9)) f.fail(z, "(s-coordinate) has a value outside [-1, 0]");
  }
  // Stretching curve C(s): a variable, or a global attribute (CROCO).
  std::string cs_name = terms.count("C") ? terms["C"] : "Cs_r";
  std::string cs_how = terms.count("C") ? "formula_terms of " + z.name : "name";
  if (has_override(c.overrides, "Cs_r")) {
    cs_name = c.overrides.at("Cs_r");
    cs_how = "override";
  }
  // Some CROCO versions call it Cs_rho.
  if (!terms.count("C") && !has_override(c.overrides, "Cs_r") && !f.find(cs_name) && !f.global_numbers(cs_name) &&
      (f.find("Cs_rho") || f.global_numbers("Cs_rho")))
    cs_name = "Cs_rho";
  if (const Var* v = f.find(cs_name)) {
    s.cs_r = f.read_all(*v);
    s.cs_r_var = {cs_name, cs_how};
  } else if (auto g = f.global_numbers(cs_name)) {
    s.cs_r = *g;
    s.cs_r_var = {cs_name, "global attribute"};
  } else {
    f.fail(cs_name, "(s-coordinate stretching curve of '" + z.name + "') is not in the file");
  }
  if (s.cs_r.size() > s.nz) pick_present_levels(c, z, s.cs_r);
  if (s.cs_r.size() != s.nz)
    f.fail(cs_name, "has " + std::to_string(s.cs_r.size()) + " values, not " + std::to_string(s.nz));
  for (double value : s.cs_r) {
    if (!std::isfinite(value)) f.fail(cs_name, "has a missing value");
  }
  // Critical depth hc.
  std::string hc_name = terms.count("depth_c") ? terms["depth_c"] : "hc";
  if (has_override(c.overrides, "hc")) hc_name = c.overrides.at("hc");
  if (const Var* v = f.find(hc_name)) {
    s.hc = f.read_scalar(*v);
    s.hc_var = {hc_name, terms.count("depth_c") ? "formula_terms of " + z.name : "name"};
  } else if (auto g = f.global_numbers(hc_name)) {
    s.hc = g->front();
    s.hc_var = {hc_name, "global attribute"};
  } else {
    f.fail(hc_name, "(s-coordinate critical depth) is not in the file");
  }
  if (!std::isfinite(s.hc) || s.hc < 0.0) f.fail(hc_name, "(critical depth) must be a number >= 0");
  // Vtransform.
  std::string vt_name = has_override(c.overrides, "Vtransform") ? c.overrides.at("Vtransform") : "Vtransform";
  if (const Var* v = f.find(vt_name)) {
    s.vtransform = static_cast<int>(std::lround(f.read_scalar(*v)));
    s.vtransform_var = {vt_name, "variable"};
  } else if (auto g = f.global_numbers(vt_name)) {
    s.vtransform = static_cast<int>(std::lround(g->front()));
    s.vtransform_var = {vt_name, "global attribute"};
  } else if (sn == "ocean_s_coordinate_g1" || sn == "ocean_s_coordinate_g2") {
    s.vtransform = sn.back() == '1' ? 1 : 2;
    s.vtransform_var = {z.name, "standard_name " + z.standard_name};
  } else if (auto t = f.global_text("VertCoordType")) {
    s.vtransform = lower(trim(*t)) == "new" ? 2 : 1;
    s.vtransform_var = {"VertCoordType", "global attribute"};
  } else {
    s.vtransform = 1;
    s.vtransform_var = {"Vtransform", "absent: 1 assumed (the ROMS default)"};
  }
  if (!roms::supported_vtransform(s.vtransform))
    f.fail(vt_name, "= " + std::to_string(s.vtransform) + ": only Vtransform 1 and 2 are supported");
  s.vertical_how = "ROMS s-coordinate, Vtransform " + std::to_string(s.vtransform);

  // The transform needs the bottom depth h (required) and the free surface zeta.
  const bool h_term = terms.count("depth") > 0;
  c.bottom_term = {h_term ? terms["depth"] : "h", h_term ? "formula_terms of " + s.vertical.name : "name"};
  c.bottom_what = "bottom depth of the s-coordinate";
  c.needs_surface = true;
  if (terms.count("eta") && f.find(terms["eta"])) c.surface_term = {terms["eta"], "formula_terms of " + s.vertical.name};
  return true;
}

}  // namespace auvplan::field::nc::detect
