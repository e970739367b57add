#include "field/netcdf_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "auvplan/error.hpp"
#include "field/netcdf_header_check.hpp"
#include "field/netcdf_reader.hpp"

namespace auvplan::field {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double deg = std::numbers::pi / 180.0;

// Wrapped longitude difference a - b in (-180, 180].
double lon_diff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

double normalise_lon(double lon) { return lon_diff(lon, 0.0); }

using Vec3 = std::array<double, 3>;

Vec3 unit_vector(GeoPoint g) {
  const double cl = std::cos(g.lat * deg);
  return {cl * std::cos(g.lon * deg), cl * std::sin(g.lon * deg), std::sin(g.lat * deg)};
}

// Direction (rad, counterclockwise from east) at p of a 3-D difference vector
// d of unit vectors (e.g. the chord from the previous to the next node),
// projected onto the local east and north. Accurate to O(h^2) for centred or
// second-order one-sided differences, valid near the poles and across the
// antimeridian, and independent of the projection the grid was built in.
double direction_at(GeoPoint p, const Vec3& d) {
  const double lon = p.lon * deg;
  const double lat = p.lat * deg;
  const Vec3 east{-std::sin(lon), std::cos(lon), 0.0};
  const Vec3 north{-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
  const double de = d[0] * east[0] + d[1] * east[1] + d[2] * east[2];
  const double dn = d[0] * north[0] + d[1] * north[1] + d[2] * north[2];
  return std::atan2(dn, de);
}

std::string fmt(double value, int decimals = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string found_text(const nc::Found& f) { return f.name + " (" + f.how + ")"; }

std::map<std::string, std::string> variable_table(const nc::Schema& s) {
  std::map<std::string, std::string> v;
  const auto add = [&](const std::string& role, const nc::Found& f) {
    if (f) v[role] = found_text(f);
  };
  add("u", s.u);
  add("v", s.v);
  add("lon", s.lon);
  add("lat", s.lat);
  add("x", s.x);
  add("y", s.y);
  add("time", s.time);
  add("depth", s.vertical);
  add("mask", s.mask);
  add("mask_u", s.mask_u);
  add("mask_v", s.mask_v);
  add("angle", s.angle);
  add("h", s.h);
  add("zeta", s.zeta);
  add("Cs_r", s.cs_r_var);
  add("hc", s.hc_var);
  add("Vtransform", s.vtransform_var);
  return v;
}

std::string grid_type_text(const nc::Schema& s) {
  std::string t;
  if (s.xy_rank == 1) {
    t = "projected X/Y axes (" + s.xy_units + ")";
    if (s.lonlat_rank == 2) t += " with 2-D lon/lat";
  } else if (s.lonlat_rank == 1) {
    t = "1-D lon/lat (rectilinear)";
    if (s.lon_global) t += ", global in longitude";
  } else if (s.lonlat_rank == 2) {
    t = "curvilinear 2-D lon/lat";
    if (s.xy_rank == 2) t += " (and 2-D x/y)";
  } else {
    t = "curvilinear 2-D x/y (" + s.xy_units + ")";
  }
  if (s.c_grid) t += ", ROMS C-grid (rho points)";
  return t;
}

std::string vertical_text(const nc::Schema& s) {
  switch (s.vertical_kind) {
    case nc::VerticalKind::surface: return "surface only (no vertical dimension)";
    case nc::VerticalKind::z_levels: {
      std::vector<double> d = s.z_depth;
      std::sort(d.begin(), d.end());
      std::string t = std::to_string(d.size()) + " z-levels (" + s.vertical_how + "):";
      for (double z : d) t += " " + fmt(z, z == std::round(z) ? 0 : 2);
      return t + " m";
    }
    case nc::VerticalKind::s_levels: {
      const auto [mn, mx] = std::minmax_element(s.s_rho.begin(), s.s_rho.end());
      return std::to_string(s.nz) + " s-levels (" + s.vertical.name + " " + fmt(*mn) + " .. " + fmt(*mx) +
             ", Vtransform " + std::to_string(s.vtransform) + ", hc " + fmt(s.hc, 1) + " m; depth = -z with " +
             (s.vtransform == 2 ? "z = zeta + (zeta + h) (hc s + h C) / (hc + h)"
                                : "z = z0 + zeta (1 + z0 / h), z0 = hc s + (h - hc) C") +
             ")";
    }
  }
  return {};
}

// Geographic extent of coordinates (lon normalised; reported in 0..360 when
// that gives the smaller range, e.g. across the antimeridian).
void lonlat_extent(const nc::GridCoordinates& c, double& lon_min, double& lon_max, double& lat_min, double& lat_max) {
  lon_min = lon_max = lat_min = lat_max = nan;
  if (c.lon.empty()) return;
  double a = 1e9, b = -1e9, a360 = 1e9, b360 = -1e9;
  for (double lon : c.lon) {
    if (std::isnan(lon)) continue;
    const double l = normalise_lon(lon);
    a = std::min(a, l);
    b = std::max(b, l);
    const double l360 = l < 0.0 ? l + 360.0 : l;
    a360 = std::min(a360, l360);
    b360 = std::max(b360, l360);
  }
  if (b360 - a360 < b - a) {
    a = a360;
    b = b360;
  }
  lon_min = a;
  lon_max = b;
  lat_min = 1e9;
  lat_max = -1e9;
  for (double lat : c.lat) {
    if (std::isnan(lat)) continue;
    lat_min = std::min(lat_min, lat);
    lat_max = std::max(lat_max, lat);
  }
}

template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

// ============================== evaluation ==============================

bool NetcdfField::solve_in_cell(std::size_t c, double x, double y, double& s, double& t) const noexcept {
  const CellBox& box = cell_box_[c];
  if (x < box.x_min || x > box.x_max || y < box.y_min || y > box.y_max) return false;
  const std::size_t ncx = ni_ - 1;
  const std::size_t ci = c % ncx;
  const std::size_t cj = c / ncx;
  const Vec2 p00 = pos_[cj * ni_ + ci];
  const Vec2 p10 = pos_[cj * ni_ + ci + 1];
  const Vec2 p01 = pos_[(cj + 1) * ni_ + ci];
  const Vec2 p11 = pos_[(cj + 1) * ni_ + ci + 1];
  // Newton on P(s, t) = p00 + s e + t f + s t g = (x, y).
  const Vec2 e = p10 - p00;
  const Vec2 f = p01 - p00;
  const Vec2 g = p11 - p10 - p01 + p00;
  const Vec2 r0 = Vec2{x, y} - p00;
  const double size = std::max(box.x_max - box.x_min, box.y_max - box.y_min);
  const double tol = 1e-12 * size;
  double ss = 0.5;
  double tt = 0.5;
  bool converged = false;
  for (int it = 0; it < 20; ++it) {
    const Vec2 res = Vec2{ss * e.x + tt * f.x + ss * tt * g.x, ss * e.y + tt * f.y + ss * tt * g.y} - r0;
    if (std::abs(res.x) <= tol && std::abs(res.y) <= tol) {
      converged = true;
      break;
    }
    const Vec2 ds = e + tt * g;  // dP/ds
    const Vec2 dt = f + ss * g;  // dP/dt
    const double det = cross(ds, dt);
    if (!(std::abs(det) > 0.0)) break;
    const double step_s = cross(res, dt) / det;
    const double step_t = cross(ds, res) / det;
    ss -= step_s;
    tt -= step_t;
    if (std::abs(step_s) < 1e-15 && std::abs(step_t) < 1e-15) {
      converged = true;
      break;
    }
    if (std::abs(ss) > 4.0 || std::abs(tt) > 4.0) break;  // far outside: not this cell
  }
  s = ss;
  t = tt;
  return converged;
}

bool NetcdfField::locate(double x, double y, std::size_t& cell, double& s, double& t) const noexcept {
  if (lattice_nx_ == 0) return false;
  const double fx = (x - lattice_x0_) * lattice_inv_dx_;
  const double fy = (y - lattice_y0_) * lattice_inv_dy_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(lattice_nx_) && fy < static_cast<double>(lattice_ny_)))
    return false;
  const std::size_t b = static_cast<std::size_t>(fy) * lattice_nx_ + static_cast<std::size_t>(fx);
  for (std::uint32_t k = lattice_start_[b]; k < lattice_start_[b + 1]; ++k) {
    const std::size_t c = lattice_cells_[k];
    double ss = 0.0;
    double tt = 0.0;
    constexpr double edge = 1e-9;
    if (solve_in_cell(c, x, y, ss, tt) && ss >= -edge && ss <= 1.0 + edge && tt >= -edge && tt <= 1.0 + edge) {
      cell = c;
      s = std::clamp(ss, 0.0, 1.0);
      t = std::clamp(tt, 0.0, 1.0);
      return true;
    }
  }
  return false;
}

std::size_t NetcdfField::cell_of(double x, double y) const noexcept {
  std::size_t c = 0;
  double s = 0.0;
  double t = 0.0;
  return locate(x, y, c, s, t) ? c : no_cell;
}

bool NetcdfField::locate_near(double x, double y, std::size_t hint, std::size_t& cell, double& s,
                              double& t) const noexcept {
  // Well inside the hinted cell, no other cell can take the point (cells of a
  // grid do not overlap; the lattice accepts 1e-9 outside a cell), so the
  // answer is the lattice's: the same cell, the same Newton iterates.
  constexpr double inside = 1e-6;
  double ss = 0.0;
  double tt = 0.0;
  if (hint != no_cell && solve_in_cell(hint, x, y, ss, tt) && ss >= inside && ss <= 1.0 - inside &&
      tt >= inside && tt <= 1.0 - inside) {
    cell = hint;
    s = ss;
    t = tt;
    return true;
  }
  return locate(x, y, cell, s, t);
}

bool NetcdfField::stencil(double x, double y, Stencil& out) const noexcept {
  std::size_t c = 0;
  double s = 0.0;
  double t = 0.0;
  if (!locate(x, y, c, s, t)) return false;
  return stencil_in_cell(c, s, t, out);
}

NetcdfField::Stencil NetcdfField::locate_point(double x, double y, std::size_t hint) const noexcept {
  Stencil st;
  std::size_t c = 0;
  double s = 0.0;
  double t = 0.0;
  if (!locate_near(x, y, hint, c, s, t) || !stencil_in_cell(c, s, t, st)) st.n = 0;
  return st;
}

bool NetcdfField::stencil_in_cell(std::size_t c, double s, double t, Stencil& out) const noexcept {
  const std::size_t ncx = ni_ - 1;
  const std::size_t ci = c % ncx;
  const std::size_t cj = c / ncx;
  const std::size_t nodes[4] = {cj * ni_ + ci, cj * ni_ + ci + 1, (cj + 1) * ni_ + ci, (cj + 1) * ni_ + ci + 1};
  const double w[4] = {(1.0 - s) * (1.0 - t), s * (1.0 - t), (1.0 - s) * t, s * t};
  const std::uint8_t bits = cell_wet_[c];
  double m = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (bits & (1u << k)) m += w[k];
  }
  if (!(m >= 0.5)) return false;
  out.n = 0;
  const double inv = bits == 0xF ? 1.0 : 1.0 / m;
  for (int k = 0; k < 4; ++k) {
    if ((bits & (1u << k)) && w[k] > 0.0) {
      out.node[out.n] = nodes[k];
      out.weight[out.n] = w[k] * inv;
      ++out.n;
    }
  }
  return out.n > 0;
}

bool NetcdfField::time_weights(double t, std::size_t& r0, double& w0, std::size_t& r1, double& w1) const noexcept {
  if (steady_) {
    r0 = r1 = 0;
    w0 = 1.0;
    w1 = 0.0;
    return true;
  }
  if (!(t >= times_.front() && t <= times_.back())) return false;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  std::size_t r = static_cast<std::size_t>(it - times_.begin());
  r = r == 0 ? 0 : r - 1;
  if (r + 1 >= nrec_) r = nrec_ - 2;
  const double alpha = (t - times_[r]) / (times_[r + 1] - times_[r]);
  r0 = r;
  r1 = r + 1;
  w0 = 1.0 - alpha;
  w1 = alpha;
  return true;
}

Vec2 NetcdfField::column_value(std::size_t column, double z) const noexcept {
  const std::size_t n = count_[column];
  const double* d = depth_.data() + column * nlev_;
  const Level* L = level_.data() + column * nlev_;
  if (n == 1 || z <= d[0]) return {L[0].u, L[0].v};
  if (z >= d[n - 1]) return {L[n - 1].u, L[n - 1].v};
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(d, d + n, z) - d) - 1;
  const double a = (z - d[k]) / (d[k + 1] - d[k]);
  return {L[k].u + a * (L[k + 1].u - L[k].u), L[k].v + a * (L[k + 1].v - L[k].v)};
}

Vec2 NetcdfField::column_mean(std::size_t column, double z_top, double z_bottom) const noexcept {
  const std::size_t n = count_[column];
  const double* d = depth_.data() + column * nlev_;
  const Level* L = level_.data() + column * nlev_;
  if (n == 1) return {L[0].u, L[0].v};
  // Integral of the profile from d[0] to z (negative above d[0]).
  const auto integral = [&](double z) -> Vec2 {
    if (z <= d[0]) return {L[0].u * (z - d[0]), L[0].v * (z - d[0])};
    if (z >= d[n - 1]) return {L[n - 1].iu + L[n - 1].u * (z - d[n - 1]), L[n - 1].iv + L[n - 1].v * (z - d[n - 1])};
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(d, d + n, z) - d) - 1;
    const double delta = z - d[k];
    const double half_slope = 0.5 * delta / (d[k + 1] - d[k]);
    return {L[k].iu + delta * (L[k].u + half_slope * (L[k + 1].u - L[k].u)),
            L[k].iv + delta * (L[k].v + half_slope * (L[k + 1].v - L[k].v))};
  };
  const Vec2 a = integral(z_top);
  const Vec2 b = integral(z_bottom);
  const double inv = 1.0 / (z_bottom - z_top);
  return {(b.x - a.x) * inv, (b.y - a.y) * inv};
}

template <class ColumnValue>
Vec2 NetcdfField::interpolate_at(const Stencil& st, double t, ColumnValue&& column_value_at) const noexcept {
  constexpr Vec2 none{nan, nan};
  std::size_t r0 = 0;
  std::size_t r1 = 0;
  double w0 = 0.0;
  double w1 = 0.0;
  if (st.n == 0 || !time_weights(t, r0, w0, r1, w1)) return none;
  const std::size_t nodes = ni_ * nj_;
  Vec2 acc{0.0, 0.0};
  for (int rec = 0; rec < 2; ++rec) {
    const double wt = rec == 0 ? w0 : w1;
    if (wt == 0.0) continue;
    const std::size_t base = (rec == 0 ? r0 : r1) * nodes;
    for (int k = 0; k < st.n; ++k) {
      const Vec2 value = column_value_at(base + st.node[k]);
      const double w = wt * st.weight[k];
      acc.x += w * value.x;
      acc.y += w * value.y;
    }
  }
  return acc;
}

Vec2 NetcdfField::evaluate(double x, double y, double z_top, double z_bottom, double t, bool point) const noexcept {
  Stencil st;
  if (!stencil(x, y, st)) return Vec2{nan, nan};
  return evaluate_at(st, z_top, z_bottom, t, point);
}

Vec2 NetcdfField::evaluate_at(const Stencil& where, double z_top, double z_bottom, double t,
                              bool point) const noexcept {
  if (z_bottom < z_top) std::swap(z_top, z_bottom);
  if (!point && !(z_bottom - z_top > 1e-6)) {
    point = true;
    z_top = 0.5 * (z_top + z_bottom);
  }
  if (std::isnan(z_top) || std::isnan(z_bottom)) return Vec2{nan, nan};
  return interpolate_at(where, t, [&](std::size_t column) {
    return point ? column_value(column, z_top) : column_mean(column, z_top, z_bottom);
  });
}

Vec2 NetcdfField::band_mean(const Stencil& where, double z_top, double z_bottom, double t) const noexcept {
  return evaluate_at(where, z_top, z_bottom, t, false);
}

Vec2 NetcdfField::band_mean(const Stencil& where, double z_top, double z_bottom, double t,
                            ColumnMemo& memo) const noexcept {
  if (z_bottom < z_top) std::swap(z_top, z_bottom);
  if (!(z_bottom - z_top > 1e-6) || std::isnan(z_top) || std::isnan(z_bottom)) {
    return band_mean(where, z_top, z_bottom, t);
  }
  return interpolate_at(where, t, [&](std::size_t column) {
    const std::size_t slot =
        static_cast<std::size_t>((static_cast<std::uint64_t>(column) * 0x9E3779B97F4A7C15ull) >> (64 - ColumnMemo::bits));
    if (memo.column[slot] != column) {
      memo.column[slot] = column;
      memo.mean[slot] = column_mean(column, z_top, z_bottom);
    }
    return memo.mean[slot];
  });
}

Vec2 NetcdfField::band_mean_tabulated(const Stencil& where, double t, const Vec2* table) const noexcept {
  return interpolate_at(where, t, [table](std::size_t column) { return table[column]; });
}

std::vector<Vec2> NetcdfField::column_band_means(double z_top, double z_bottom) const {
  std::vector<Vec2> table;
  if (!(z_bottom - z_top > 1e-6) || !std::isfinite(z_top) || !std::isfinite(z_bottom)) return table;
  const std::size_t nodes = ni_ * nj_;
  table.assign(column_count(), Vec2{nan, nan});
  for (std::size_t c = 0; c < table.size(); ++c) {
    if (wet_[c % nodes] && count_[c] > 0) table[c] = column_mean(c, z_top, z_bottom);
  }
  return table;
}

Vec2 NetcdfField::band_mean_tabulated(double x, double y, double t, const Vec2* table) const noexcept {
  // evaluate() with column_mean replaced by the table.
  Stencil st;
  if (!stencil(x, y, st)) return Vec2{nan, nan};
  return band_mean_tabulated(st, t, table);
}

Vec2 NetcdfField::velocity(double x, double y, double z, double t) const { return evaluate(x, y, z, z, t, true); }

Vec2 NetcdfField::band_mean(double x, double y, double z_top, double z_bottom, double t) const {
  return evaluate(x, y, z_top, z_bottom, t, false);
}

bool NetcdfField::is_water(double x, double y) const {
  Stencil st;
  return stencil(x, y, st);
}

double NetcdfField::water_depth(double x, double y) const {
  Stencil st;
  if (!stencil(x, y, st)) return 0.0;
  double h = 0.0;
  for (int k = 0; k < st.n; ++k) h += st.weight[k] * bottom_[st.node[k]];
  return h;
}

double NetcdfField::min_water_depth_near(double x, double y) const {
  Stencil st;
  if (!stencil(x, y, st)) return 0.0;
  double h = std::numeric_limits<double>::infinity();
  for (int k = 0; k < st.n; ++k) h = std::min(h, bottom_[st.node[k]]);
  return st.n > 0 ? h : 0.0;
}

double NetcdfField::cell_speed_bound(std::size_t c, const Region& region) const noexcept {
  const std::uint8_t bits = cell_wet_[c];
  const CellBox& box = cell_box_[c];
  if (bits == 0 || box.x_max < region.x_min || box.x_min > region.x_max || box.y_max < region.y_min ||
      box.y_min > region.y_max)
    return 0.0;
  const std::size_t ncx = ni_ - 1;
  const std::size_t ci = c % ncx;
  const std::size_t cj = c / ncx;
  const std::size_t nodes[4] = {cj * ni_ + ci, cj * ni_ + ci + 1, (cj + 1) * ni_ + ci, (cj + 1) * ni_ + ci + 1};
  double bound = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (bits & (1u << k)) bound = std::max(bound, node_speed_[nodes[k]]);
  }
  return bound;
}

double NetcdfField::speed_bound(const Region& region) const {
  double bound = 0.0;
  if (ni_ < 2 || nj_ < 2) return bound;
  for (std::size_t c = 0; c < cell_box_.size(); ++c) bound = std::max(bound, cell_speed_bound(c, region));
  return bound;
}

template <class Visit>
void NetcdfField::for_each_cell_near(const Region& region, Visit&& visit) const noexcept {
  if (lattice_nx_ == 0) return;
  const double fx0 = (region.x_min - lattice_x0_) * lattice_inv_dx_;
  const double fx1 = (region.x_max - lattice_x0_) * lattice_inv_dx_;
  const double fy0 = (region.y_min - lattice_y0_) * lattice_inv_dy_;
  const double fy1 = (region.y_max - lattice_y0_) * lattice_inv_dy_;
  const auto nx = static_cast<double>(lattice_nx_);
  const auto ny = static_cast<double>(lattice_ny_);
  if (!(fx1 >= 0.0 && fy1 >= 0.0 && fx0 < nx && fy0 < ny)) return;  // no located point there
  const auto index = [](double f, double n) { return static_cast<std::size_t>(std::clamp(std::floor(f), 0.0, n - 1.0)); };
  const std::size_t bx0 = index(fx0, nx), bx1 = index(fx1, nx), by0 = index(fy0, ny), by1 = index(fy1, ny);
  for (std::size_t by = by0; by <= by1; ++by) {
    for (std::size_t bx = bx0; bx <= bx1; ++bx) {
      const std::size_t b = by * lattice_nx_ + bx;
      for (std::uint32_t k = lattice_start_[b]; k < lattice_start_[b + 1]; ++k) visit(lattice_cells_[k]);
    }
  }
}

double NetcdfField::speed_bound_near(const Region& region) const noexcept {
  double bound = 0.0;
  for_each_cell_near(region, [&](std::size_t c) { bound = std::max(bound, cell_speed_bound(c, region)); });
  return bound;
}

ComponentRanges NetcdfField::component_ranges(const Region& region, std::span<const DepthRange>) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  ComponentRanges r{inf, -inf, inf, -inf};
  const std::size_t ncx = ni_ > 1 ? ni_ - 1 : 1;
  for_each_cell_near(region, [&](std::size_t c) {
    const std::uint8_t bits = cell_wet_[c];
    const CellBox& box = cell_box_[c];
    if (bits == 0 || box.x_max < region.x_min || box.x_min > region.x_max || box.y_max < region.y_min ||
        box.y_min > region.y_max)
      return;
    const std::size_t ci = c % ncx;
    const std::size_t cj = c / ncx;
    const std::size_t nodes[4] = {cj * ni_ + ci, cj * ni_ + ci + 1, (cj + 1) * ni_ + ci, (cj + 1) * ni_ + ci + 1};
    for (int k = 0; k < 4; ++k) {
      if (!(bits & (1u << k))) continue;
      const ComponentRanges& n = node_range_[nodes[k]];
      r = {std::min(r.u_min, n.u_min), std::max(r.u_max, n.u_max), std::min(r.v_min, n.v_min),
           std::max(r.v_max, n.v_max)};
    }
  });
  if (!(r.u_min <= r.u_max)) return {};  // no wet cell: no finite band mean there
  // The interpolations' weighted sums round: a relative margin.
  const double margin = 1e-9 * std::max({std::abs(r.u_min), std::abs(r.u_max), std::abs(r.v_min), std::abs(r.v_max)});
  return {r.u_min - margin, r.u_max + margin, r.v_min - margin, r.v_max + margin};
}

DepthRange NetcdfField::depth_range() const { return {0.0, depth_max_}; }

NetcdfField::NodeProfile NetcdfField::node_profile(std::size_t record, std::size_t i_file, std::size_t j_file) const {
  NodeProfile p;
  if (info_.nx == 0 || j_file < info_.j0 || j_file >= info_.j0 + nj_ || record >= nrec_) return p;
  const std::size_t i_local = (i_file + info_.nx - (info_.x_roll + info_.i0) % info_.nx) % info_.nx;
  if (i_local >= ni_) return p;
  const std::size_t node = (j_file - info_.j0) * ni_ + i_local;
  p.loaded = true;
  p.wet = wet_[node] != 0;
  p.position = pos_[node];
  p.geo = geo_[node];
  p.grid_angle = grid_angle_[node];
  p.frame_rotation = frame_rotation_[node];
  p.bottom = bottom_[node];
  const std::size_t column = record * ni_ * nj_ + node;
  const double c = std::cos(-p.frame_rotation);
  const double s = std::sin(-p.frame_rotation);
  for (std::size_t k = 0; k < count_[column]; ++k) {
    const Level& L = level_[column * nlev_ + k];
    p.depth.push_back(depth_[column * nlev_ + k]);
    p.frame_velocity.push_back({L.u, L.v});
    p.east_north.push_back({c * L.u - s * L.v, s * L.u + c * L.v});
  }
  return p;
}

// ============================== loading ==============================

std::shared_ptr<const NetcdfField> load_netcdf_field(const NetcdfFieldConfig& config) {
  try {
    const nc::Dataset data(config.files, config.variables, config.time_origins);
    const nc::Schema& s = data.schema();
    const auto& records = data.records();
    auto field = std::shared_ptr<NetcdfField>(new NetcdfField());
    NetcdfField& F = *field;
    NetcdfFieldInfo& info = F.info_;
    for (std::size_t i = 0; i < data.file_count(); ++i) info.files.push_back(data.file(i).path());
    info.variables = variable_table(s);
    info.grid_type = grid_type_text(s);
    info.velocity = s.velocity_kind == nc::VelocityKind::east_north ? "east/north (" + s.velocity_kind_how + ")"
                                                                      : "grid-relative (" + s.velocity_kind_how + ")";
    info.c_grid = s.c_grid_how;
    info.nx = s.nx;
    info.ny = s.ny;
    info.levels = s.nz;

    // ---- time records ----
    std::size_t r_first = 0;
    std::size_t r_last = 0;
    F.steady_ = records.size() <= 1 || config.record.has_value();
    if (config.record) {
      if (*config.record >= std::max<std::size_t>(records.size(), 1)) {
        throw InputError(config.source + ": record=\"" + std::to_string(*config.record) + "\": the forecast has " +
                         std::to_string(records.size()) + " time records (0-based)");
      }
      r_first = r_last = records.empty() ? 0 : *config.record;
    } else if (!F.steady_) {
      const double t0 = records.front().epoch;
      const double t1 = records.back().epoch;
      const double begin = config.time_begin_epoch;
      const double end = std::max(config.time_begin_epoch, config.time_end_epoch);
      if (!(begin >= t0 && begin <= t1)) {
        throw InputError(data.names() + ": variable '" + s.time.name + "' (time): the mission starts at " +
                         format_iso8601_utc(begin) + ", outside the forecast's time range " + format_iso8601_utc(t0) +
                         " .. " + format_iso8601_utc(t1));
      }
      while (r_first + 1 < records.size() && records[r_first + 1].epoch <= begin) ++r_first;
      r_last = r_first;
      while (r_last + 1 < records.size() && records[r_last].epoch < end) ++r_last;
      if (r_last == r_first) {  // keep an interval of positive length
        if (r_last + 1 < records.size()) {
          ++r_last;
        } else {
          --r_first;
        }
      }
    }
    const std::size_t nrec = F.steady_ ? 1 : r_last - r_first + 1;
    F.nrec_ = nrec;
    for (std::size_t r = 0; r < nrec; ++r) {
      const double epoch = records.empty() ? 0.0 : records[r_first + r].epoch;
      info.record_epochs.push_back(epoch);
      F.times_.push_back(epoch - config.time_origin_epoch);
    }
    info.steady = F.steady_;

    // ---- where the nodes are ----
    const LocalFrame* frame = config.frame;
    if (frame != nullptr && s.lonlat_rank == 0) {
      throw InputError(data.names() + ": variable 'lon' (longitude/latitude): not in the file, which has only "
                       "projection x/y ('" + s.x.name + "', '" + s.y.name +
                       "'); a geodetic mission needs longitude/latitude (or use a cartesian mission)");
    }
    if (frame == nullptr && s.xy_rank == 0) {
      throw InputError(data.names() + ": variable 'x' (projection x/y): not in the file, which has only "
                       "longitude/latitude ('" + s.lon.name + "', '" + s.lat.name +
                       "'); a cartesian mission needs projection x/y in m or km (or use a geodetic mission)");
    }
    const std::string coord_names = frame != nullptr ? s.lon.name + "/" + s.lat.name : s.x.name + "/" + s.y.name;
    const nc::GridCoordinates coords = nc::read_coordinates(data);
    const Region& region = config.region;
    if (!(region.x_max >= region.x_min && region.y_max >= region.y_min)) {
      throw InputError(data.names() + ": variable '" + coord_names + "': the mission region is empty");
    }
    const std::size_t nx = s.nx;
    const std::size_t ny = s.ny;
    // Global longitude axis: roll the columns so that the seam lies opposite the region.
    std::size_t roll = 0;
    if (frame != nullptr && s.lonlat_rank == 1 && s.lon_global) {
      const double lon_c = frame->to_geo({0.5 * (region.x_min + region.x_max), 0.5 * (region.y_min + region.y_max)}).lon;
      double farthest = -1.0;
      for (std::size_t i = 0; i < nx; ++i) {
        const double d = std::abs(lon_diff(coords.lon[i], lon_c));
        if (d > farthest) {
          farthest = d;
          roll = (i + 1) % nx;
        }
      }
    }
    const auto geo_of = [&](std::size_t fi, std::size_t fj) -> GeoPoint {
      if (s.lonlat_rank == 1) return {coords.lon[fi], coords.lat[fj]};
      return {coords.lon[fj * nx + fi], coords.lat[fj * nx + fi]};
    };
    const auto xy_of = [&](std::size_t fi, std::size_t fj) -> Vec2 {
      if (s.xy_rank == 1) return {coords.x[fi], coords.y[fj]};
      return {coords.x[fj * nx + fi], coords.y[fj * nx + fi]};
    };
    // Candidate nodes near the region (geodetic: prefiltered in lon/lat, so
    // that only those are projected).
    double lat_lo = -90.0, lat_hi = 90.0, off_lo = -180.0, off_hi = 180.0;
    double lon_ref = 0.0;
    bool lon_test = false;
    if (frame != nullptr) {
      lon_ref = frame->origin().lon;
      lat_lo = 90.0;
      lat_hi = -90.0;
      off_lo = 180.0;
      off_hi = -180.0;
      constexpr int samples = 16;
      for (int side = 0; side < 4; ++side) {
        for (int k = 0; k <= samples; ++k) {
          const double a = static_cast<double>(k) / samples;
          Vec2 p;
          switch (side) {
            case 0: p = {region.x_min + a * (region.x_max - region.x_min), region.y_min}; break;
            case 1: p = {region.x_min + a * (region.x_max - region.x_min), region.y_max}; break;
            case 2: p = {region.x_min, region.y_min + a * (region.y_max - region.y_min)}; break;
            default: p = {region.x_max, region.y_min + a * (region.y_max - region.y_min)}; break;
          }
          const GeoPoint g = frame->to_geo(p);
          lat_lo = std::min(lat_lo, g.lat);
          lat_hi = std::max(lat_hi, g.lat);
          const double off = lon_diff(g.lon, lon_ref);
          off_lo = std::min(off_lo, off);
          off_hi = std::max(off_hi, off);
        }
      }
      // Grid spacing (degrees of arc) for the margin.
      double spacing = 0.0;
      const auto arc = [](GeoPoint a, GeoPoint b) {
        return std::max(std::abs(a.lat - b.lat), std::abs(lon_diff(a.lon, b.lon)) * std::cos(0.5 * (a.lat + b.lat) * deg));
      };
      if (s.lonlat_rank == 1) {
        for (std::size_t i = 1; i < nx; ++i) spacing = std::max(spacing, std::abs(lon_diff(coords.lon[i], coords.lon[i - 1])));
        for (std::size_t j = 1; j < ny; ++j) spacing = std::max(spacing, std::abs(coords.lat[j] - coords.lat[j - 1]));
      } else {
        for (std::size_t j = 0; j < ny; ++j) {
          for (std::size_t i = 0; i < nx; ++i) {
            const GeoPoint g = geo_of(i, j);
            if (i + 1 < nx) {
              const double d = arc(g, geo_of(i + 1, j));
              if (std::isfinite(d)) spacing = std::max(spacing, d);
            }
            if (j + 1 < ny) {
              const double d = arc(g, geo_of(i, j + 1));
              if (std::isfinite(d)) spacing = std::max(spacing, d);
            }
          }
        }
      }
      const double margin = 2.0 * spacing + 0.01;
      lat_lo -= margin;
      lat_hi += margin;
      const double coslat = std::cos(std::min(89.0, std::max(std::abs(lat_lo), std::abs(lat_hi))) * deg);
      off_lo -= margin / coslat;
      off_hi += margin / coslat;
      const Vec2 north_pole = frame->to_frame({lon_ref, 90.0});
      const Vec2 south_pole = frame->to_frame({lon_ref, -90.0});
      lon_test = lat_hi < 89.0 && lat_lo > -89.0 && off_hi - off_lo < 300.0 && !region.contains(north_pole) &&
                 !region.contains(south_pole);
    }
    const auto candidate = [&](GeoPoint g) {
      if (!(g.lat >= lat_lo && g.lat <= lat_hi)) return false;
      if (!lon_test) return true;
      const double off = lon_diff(g.lon, lon_ref);
      return off >= off_lo && off <= off_hi;
    };
    // Frame positions of the full grid (NaN where not a candidate), in rolled index space.
    check_declared_allocation(static_cast<double>(nx) * static_cast<double>(ny), sizeof(Vec2), data.names(),
                              coord_names);
    std::vector<Vec2> full(nx * ny, Vec2{nan, nan});
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t fi = (i + roll) % nx;
        if (frame != nullptr) {
          const GeoPoint g = geo_of(fi, j);
          if (std::isfinite(g.lon) && std::isfinite(g.lat) && candidate(g)) full[j * nx + i] = frame->to_frame(g);
        } else {
          full[j * nx + i] = xy_of(fi, j);
        }
      }
    }
    // Cells meeting the region.
    std::size_t imin = nx, imax = 0, jmin = ny, jmax = 0;
    for (std::size_t j = 0; j + 1 < ny; ++j) {
      for (std::size_t i = 0; i + 1 < nx; ++i) {
        const Vec2 c[4] = {full[j * nx + i], full[j * nx + i + 1], full[(j + 1) * nx + i], full[(j + 1) * nx + i + 1]};
        double x0 = c[0].x, x1 = c[0].x, y0 = c[0].y, y1 = c[0].y;
        bool ok = true;
        for (const Vec2& p : c) {
          ok = ok && std::isfinite(p.x) && std::isfinite(p.y);
          x0 = std::min(x0, p.x);
          x1 = std::max(x1, p.x);
          y0 = std::min(y0, p.y);
          y1 = std::max(y1, p.y);
        }
        if (!ok || x1 < region.x_min || x0 > region.x_max || y1 < region.y_min || y0 > region.y_max) continue;
        imin = std::min(imin, i);
        imax = std::max(imax, i);
        jmin = std::min(jmin, j);
        jmax = std::max(jmax, j);
      }
    }
    if (imin > imax) {
      double lo0 = nan, lo1 = nan, la0 = nan, la1 = nan;
      lonlat_extent(coords, lo0, lo1, la0, la1);
      std::ostringstream msg;
      msg << data.names() << ": variable '" << coord_names << "': the mission region (x " << region.x_min << " .. "
          << region.x_max << ", y " << region.y_min << " .. " << region.y_max
          << " m) is outside the file's footprint";
      if (std::isfinite(lo0)) msg << " (lon " << fmt(lo0, 2) << " .. " << fmt(lo1, 2) << ", lat " << fmt(la0, 2) << " .. " << fmt(la1, 2) << ")";
      throw InputError(msg.str());
    }
    nc::Box box;
    box.nx = nx;
    box.x_roll = roll;
    box.i0 = imin > 0 ? imin - 1 : 0;
    box.j0 = jmin > 0 ? jmin - 1 : 0;
    box.ni = std::min(imax + 2, nx - 1) - box.i0 + 1;
    box.nj = std::min(jmax + 2, ny - 1) - box.j0 + 1;
    info.i0 = box.i0;
    info.j0 = box.j0;
    info.ni = box.ni;
    info.nj = box.nj;
    info.x_roll = roll;
    const std::size_t coords_bytes = bytes_of(coords.lon) + bytes_of(coords.lat) + bytes_of(coords.x) + bytes_of(coords.y);
    const std::size_t full_bytes = bytes_of(full);
    full.clear();
    full.shrink_to_fit();

    // ---- static fields and node placement ----
    const nc::StaticFields statics = nc::read_static(data, box, coords);
    const std::size_t ni = box.ni;
    const std::size_t nj = box.nj;
    const std::size_t nodes = ni * nj;
    F.ni_ = ni;
    F.nj_ = nj;
    F.nlev_ = s.nz;
    F.pos_.assign(nodes, Vec2{nan, nan});
    F.geo_.assign(nodes, GeoPoint{nan, nan});
    F.grid_angle_.assign(nodes, 0.0);
    F.frame_rotation_.assign(nodes, 0.0);
    for (std::size_t n = 0; n < nodes; ++n) {
      F.geo_[n] = {statics.lon[n], statics.lat[n]};
      if (frame != nullptr) {
        if (std::isfinite(statics.lon[n]) && std::isfinite(statics.lat[n])) F.pos_[n] = frame->to_frame(F.geo_[n]);
      } else {
        F.pos_[n] = {statics.x[n], statics.y[n]};
      }
    }
    // Rotation of the file's components into the frame: grid angle (grid-relative
    // data) then east/north -> frame (geodetic missions).
    const bool grid_relative = s.velocity_kind == nc::VelocityKind::grid_relative;
    // Neighbours along the grid's x index in the whole file (so that the loaded
    // box's edge nodes still get centred differences): file columns fi + k.
    const auto neighbour = [&](std::size_t fi, long k) -> std::optional<std::size_t> {
      const long c = static_cast<long>(fi) + k;
      if (s.lon_global && s.lonlat_rank == 1) return static_cast<std::size_t>((c + static_cast<long>(nx)) % static_cast<long>(nx));
      if (c < 0 || c >= static_cast<long>(nx)) return std::nullopt;
      return static_cast<std::size_t>(c);
    };
    const auto grid_direction = [&](std::size_t fi, std::size_t fj) -> double {
      // Centred difference, else second-order one-sided: -3 P0 + 4 P1 - P2.
      const auto prev = neighbour(fi, -1);
      const auto next = neighbour(fi, 1);
      if (frame != nullptr) {
        const GeoPoint g = geo_of(fi, fj);
        Vec3 d{nan, nan, nan};
        if (prev && next) {
          const Vec3 a = unit_vector(geo_of(*prev, fj));
          const Vec3 b = unit_vector(geo_of(*next, fj));
          d = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        } else {
          const long dir = next ? 1 : -1;
          const auto n1 = neighbour(fi, dir);
          const auto n2 = neighbour(fi, 2 * dir);
          if (!n1 || !n2) return nan;
          const Vec3 p0 = unit_vector(g);
          const Vec3 p1 = unit_vector(geo_of(*n1, fj));
          const Vec3 p2 = unit_vector(geo_of(*n2, fj));
          const double sd = static_cast<double>(dir);
          for (int q = 0; q < 3; ++q) {
            const auto uq = static_cast<std::size_t>(q);
            d[uq] = sd * (-3.0 * p0[uq] + 4.0 * p1[uq] - p2[uq]);
          }
        }
        return direction_at(g, d);
      }
      Vec2 d{nan, nan};
      if (prev && next) {
        d = xy_of(*next, fj) - xy_of(*prev, fj);
      } else {
        const long dir = next ? 1 : -1;
        const auto n1 = neighbour(fi, dir);
        const auto n2 = neighbour(fi, 2 * dir);
        if (!n1 || !n2) return nan;
        const Vec2 p0 = xy_of(fi, fj), p1 = xy_of(*n1, fj), p2 = xy_of(*n2, fj);
        d = static_cast<double>(dir) * Vec2{-3.0 * p0.x + 4.0 * p1.x - p2.x, -3.0 * p0.y + 4.0 * p1.y - p2.y};
      }
      return std::atan2(d.y, d.x);
    };
    for (std::size_t j = 0; j < nj; ++j) {
      for (std::size_t i = 0; i < ni; ++i) {
        const std::size_t n = j * ni + i;
        double theta = 0.0;
        if (grid_relative) {
          theta = statics.angle[n];
          if (std::isnan(theta)) {
            // Cartesian mission on projection axes: the file's x is the frame's x.
            // Otherwise the direction of increasing x index from the neighbours.
            theta = frame == nullptr && s.xy_rank == 1 ? 0.0 : grid_direction(box.file_i(i), box.file_j(j));
          }
        }
        double rot = 0.0;
        if (frame != nullptr && std::isfinite(F.geo_[n].lon) && std::isfinite(F.geo_[n].lat)) {
          const Vec2 east = frame->east_north_to_frame(F.geo_[n], {1.0, 0.0});
          rot = std::atan2(east.y, east.x);
        }
        F.grid_angle_[n] = theta;
        F.frame_rotation_[n] = rot;
      }
    }

    // ---- records: columns ----
    F.count_.assign(nrec * nodes, 0);
    F.depth_.assign(nrec * nodes * F.nlev_, nan);
    F.level_.assign(nrec * nodes * F.nlev_, NetcdfField::Level{nan, nan, nan, nan});
    F.node_speed_.assign(nodes, 0.0);
    F.node_range_.assign(nodes, ComponentRanges{std::numeric_limits<double>::infinity(),
                                                -std::numeric_limits<double>::infinity(),
                                                std::numeric_limits<double>::infinity(),
                                                -std::numeric_limits<double>::infinity()});
    std::vector<std::uint8_t> has_data(nodes, 1);
    nc::RecordFields rf;
    std::vector<std::size_t> order(F.nlev_);
    for (std::size_t r = 0; r < nrec; ++r) {
      nc::read_record(data, r_first + r, box, statics, rf);
      for (std::size_t n = 0; n < nodes; ++n) {
        const double phi = F.grid_angle_[n] + F.frame_rotation_[n];
        const double c = std::cos(phi);
        const double sn = std::sin(phi);
        std::size_t m = 0;
        for (std::size_t k = 0; k < F.nlev_; ++k) {
          const std::size_t idx = k * nodes + n;
          if (std::isfinite(rf.a[idx]) && std::isfinite(rf.b[idx]) && std::isfinite(rf.depth[idx]) &&
              std::isfinite(phi))
            order[m++] = k;
        }
        std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m),
                  [&](std::size_t p, std::size_t q) { return rf.depth[p * nodes + n] < rf.depth[q * nodes + n]; });
        const std::size_t column = r * nodes + n;
        double* d = F.depth_.data() + column * F.nlev_;
        NetcdfField::Level* L = F.level_.data() + column * F.nlev_;
        std::size_t count = 0;
        for (std::size_t q = 0; q < m; ++q) {
          const std::size_t idx = order[q] * nodes + n;
          const double z = rf.depth[idx];
          if (count > 0 && !(z > d[count - 1])) continue;  // a repeated depth: keep the first
          const double a = rf.a[idx];
          const double b = rf.b[idx];
          L[count].u = c * a - sn * b;
          L[count].v = sn * a + c * b;
          d[count] = z;
          if (count == 0) {
            L[count].iu = L[count].iv = 0.0;
          } else {
            const double w = z - d[count - 1];
            L[count].iu = L[count - 1].iu + 0.5 * w * (L[count - 1].u + L[count].u);
            L[count].iv = L[count - 1].iv + 0.5 * w * (L[count - 1].v + L[count].v);
          }
          F.node_speed_[n] = std::max(F.node_speed_[n], std::hypot(L[count].u, L[count].v));
          ComponentRanges& range = F.node_range_[n];
          range = {std::min(range.u_min, L[count].u), std::max(range.u_max, L[count].u),
                   std::min(range.v_min, L[count].v), std::max(range.v_max, L[count].v)};
          ++count;
        }
        F.count_[column] = static_cast<std::uint16_t>(count);
        if (count == 0) has_data[n] = 0;
      }
    }
    const std::size_t record_bytes = nc::record_read_bytes(s, box) + bytes_of(rf.a) + bytes_of(rf.b) + bytes_of(rf.depth);

    // ---- wet nodes, bottom ----
    F.wet_.assign(nodes, 0);
    F.bottom_.assign(nodes, 0.0);
    F.depth_max_ = 0.0;
    for (std::size_t n = 0; n < nodes; ++n) {
      const bool wet = statics.water[n] >= 0.5 && has_data[n] && std::isfinite(F.pos_[n].x) &&
                       std::isfinite(F.pos_[n].y);
      F.wet_[n] = wet ? 1 : 0;
      if (!wet) {
        for (std::size_t r = 0; r < nrec; ++r) F.count_[r * nodes + n] = 0;
        F.node_speed_[n] = 0.0;
        F.node_range_[n] = ComponentRanges{};
        continue;
      }
      ++info.wet_nodes;
      double deepest = 0.0;
      for (std::size_t r = 0; r < nrec; ++r) {
        const std::size_t column = r * nodes + n;
        deepest = std::max(deepest, F.depth_[column * F.nlev_ + F.count_[column] - 1]);
      }
      const double h = statics.h[n];
      F.bottom_[n] = std::isfinite(h) && h > 0.0 ? h : deepest;
      F.depth_max_ = std::max({F.depth_max_, F.bottom_[n], deepest});
    }

    // ---- cells and the bucket lattice ----
    const std::size_t ncx = ni - 1;
    const std::size_t ncy = nj - 1;
    F.cell_box_.assign(ncx * ncy, NetcdfField::CellBox{nan, nan, nan, nan});
    F.cell_wet_.assign(ncx * ncy, 0);
    double ext_x0 = std::numeric_limits<double>::infinity(), ext_x1 = -ext_x0, ext_y0 = ext_x0, ext_y1 = -ext_x0;
    double area = 0.0;
    std::size_t used = 0;
    for (std::size_t j = 0; j < ncy; ++j) {
      for (std::size_t i = 0; i < ncx; ++i) {
        const std::size_t c = j * ncx + i;
        const std::size_t nd[4] = {j * ni + i, j * ni + i + 1, (j + 1) * ni + i, (j + 1) * ni + i + 1};
        std::uint8_t bits = 0;
        bool finite = true;
        NetcdfField::CellBox b{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
        for (int k = 0; k < 4; ++k) {
          const Vec2 p = F.pos_[nd[k]];
          finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
          b.x_min = std::min(b.x_min, p.x);
          b.x_max = std::max(b.x_max, p.x);
          b.y_min = std::min(b.y_min, p.y);
          b.y_max = std::max(b.y_max, p.y);
          if (F.wet_[nd[k]]) bits = static_cast<std::uint8_t>(bits | (1u << k));
        }
        if (!finite) continue;
        F.cell_box_[c] = b;
        F.cell_wet_[c] = bits;
        if (bits == 0) continue;
        ext_x0 = std::min(ext_x0, b.x_min);
        ext_x1 = std::max(ext_x1, b.x_max);
        ext_y0 = std::min(ext_y0, b.y_min);
        ext_y1 = std::max(ext_y1, b.y_max);
        area += (b.x_max - b.x_min) * (b.y_max - b.y_min);
        ++used;
      }
    }
    {
      // Sampling step for land and bottom along edges.
      std::vector<double> edges;
      for (std::size_t j = 0; j < ncy; ++j) {
        for (std::size_t i = 0; i < ncx; ++i) {
          if (F.cell_wet_[j * ncx + i] == 0 || !std::isfinite(F.cell_box_[j * ncx + i].x_min)) continue;
          const Vec2 p00 = F.pos_[j * ni + i], p10 = F.pos_[j * ni + i + 1];
          const Vec2 p01 = F.pos_[(j + 1) * ni + i], p11 = F.pos_[(j + 1) * ni + i + 1];
          edges.push_back(std::min({norm(p10 - p00), norm(p01 - p00), norm(p11 - p10), norm(p11 - p01)}));
        }
      }
      if (!edges.empty()) {
        std::vector<double> sorted = edges;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
        const double median = sorted[sorted.size() / 2];
        double shortest = std::numeric_limits<double>::infinity();
        for (double e : edges) {
          if (e >= 0.1 * median) shortest = std::min(shortest, e);
        }
        F.land_step_ = 0.25 * shortest;
      }
    }
    if (used > 0) {
      const double w = std::max(ext_x1 - ext_x0, 1e-9);
      const double h = std::max(ext_y1 - ext_y0, 1e-9);
      double side = std::sqrt(std::max(area / static_cast<double>(used), 1e-18));
      auto bx = static_cast<std::size_t>(std::ceil(w / side));
      auto by = static_cast<std::size_t>(std::ceil(h / side));
      const std::size_t cap = 4 * used + 64;
      while (bx * by > cap) {
        side *= 1.25;
        bx = static_cast<std::size_t>(std::ceil(w / side));
        by = static_cast<std::size_t>(std::ceil(h / side));
      }
      bx = std::max<std::size_t>(bx, 1);
      by = std::max<std::size_t>(by, 1);
      F.lattice_nx_ = bx;
      F.lattice_ny_ = by;
      F.lattice_x0_ = ext_x0;
      F.lattice_y0_ = ext_y0;
      // Slightly larger than the extent, so that its far edge falls inside.
      F.lattice_inv_dx_ = static_cast<double>(bx) / (w * (1.0 + 1e-12));
      F.lattice_inv_dy_ = static_cast<double>(by) / (h * (1.0 + 1e-12));
      const auto bucket_range = [&](const NetcdfField::CellBox& b, std::size_t& x0, std::size_t& x1, std::size_t& y0,
                                    std::size_t& y1) {
        const auto clampi = [](double v, std::size_t n) {
          return static_cast<std::size_t>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1)));
        };
        x0 = clampi((b.x_min - F.lattice_x0_) * F.lattice_inv_dx_, bx);
        x1 = clampi((b.x_max - F.lattice_x0_) * F.lattice_inv_dx_, bx);
        y0 = clampi((b.y_min - F.lattice_y0_) * F.lattice_inv_dy_, by);
        y1 = clampi((b.y_max - F.lattice_y0_) * F.lattice_inv_dy_, by);
      };
      F.lattice_start_.assign(bx * by + 1, 0);
      for (int pass = 0; pass < 2; ++pass) {
        std::vector<std::uint32_t> fill;
        if (pass == 1) {
          for (std::size_t k = 0; k < bx * by; ++k) F.lattice_start_[k + 1] += F.lattice_start_[k];
          F.lattice_cells_.assign(F.lattice_start_.back(), 0);
          fill.assign(F.lattice_start_.begin(), F.lattice_start_.end() - 1);
        }
        for (std::size_t c = 0; c < F.cell_box_.size(); ++c) {
          if (F.cell_wet_[c] == 0) continue;
          std::size_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
          bucket_range(F.cell_box_[c], x0, x1, y0, y1);
          for (std::size_t yb = y0; yb <= y1; ++yb) {
            for (std::size_t xb = x0; xb <= x1; ++xb) {
              const std::size_t k = yb * bx + xb;
              if (pass == 0) {
                ++F.lattice_start_[k + 1];
              } else {
                F.lattice_cells_[fill[k]++] = static_cast<std::uint32_t>(c);
              }
            }
          }
        }
      }
    }

    info.memory_bytes = sizeof(NetcdfField) + bytes_of(F.pos_) + bytes_of(F.wet_) + bytes_of(F.bottom_) +
                        bytes_of(F.node_speed_) + bytes_of(F.node_range_) + bytes_of(F.count_) + bytes_of(F.depth_) + bytes_of(F.level_) +
                        bytes_of(F.times_) + bytes_of(F.cell_box_) + bytes_of(F.cell_wet_) +
                        bytes_of(F.lattice_start_) + bytes_of(F.lattice_cells_) + bytes_of(F.geo_) +
                        bytes_of(F.grid_angle_) + bytes_of(F.frame_rotation_);
    const std::size_t static_bytes = bytes_of(statics.lon) + bytes_of(statics.lat) + bytes_of(statics.x) +
                                     bytes_of(statics.y) + bytes_of(statics.water) + bytes_of(statics.h) +
                                     bytes_of(statics.angle) + bytes_of(statics.mask_u) + bytes_of(statics.mask_v);
    // Held together: the field, the grid coordinates, and either the full
    // grid's positions (finding the box) or the box's statics and one record's buffers.
    info.peak_load_bytes =
        info.memory_bytes + coords_bytes + std::max(full_bytes, static_bytes + record_bytes + bytes_of(has_data));
    if (info.wet_nodes == 0) {
      throw InputError(data.names() + ": variable '" + s.u.name +
                       "': no water with data in the mission region (all land or missing values)");
    }
    return field;
  } catch (const InputError& e) {
    if (config.source.empty()) throw;
    throw InputError(config.source + ": " + e.what());
  }
}

// ============================== describe ==============================

NetcdfDescription describe_netcdf(const std::vector<std::string>& files,
                                  const std::map<std::string, std::string>& variables) {
  const nc::Dataset data(files, variables);
  const nc::Schema& s = data.schema();
  NetcdfDescription d;
  for (std::size_t i = 0; i < data.file_count(); ++i) d.files.push_back(data.file(i).path());
  d.variables = variable_table(s);
  d.grid_type = grid_type_text(s);
  d.nx = s.nx;
  d.ny = s.ny;
  const nc::GridCoordinates coords = nc::read_coordinates(data);
  lonlat_extent(coords, d.lon_min, d.lon_max, d.lat_min, d.lat_max);
  d.records = data.records().size();
  if (d.records > 0) {
    d.time_begin_epoch = data.records().front().epoch;
    d.time_end_epoch = data.records().back().epoch;
  }
  d.vertical = vertical_text(s);
  if (s.vertical_kind == nc::VerticalKind::s_levels) {
    d.levels = s.s_rho;
  } else {
    d.levels = s.z_depth;
    std::sort(d.levels.begin(), d.levels.end());
  }

  // One record at a time over the whole grid.
  nc::Box box;
  box.nx = s.nx;
  box.ni = s.nx;
  box.nj = s.ny;
  check_declared_allocation(static_cast<double>(s.nx) * static_cast<double>(s.ny), sizeof(double), data.names(),
                            s.u.name);
  const nc::StaticFields statics = nc::read_static(data, box, coords);
  const std::size_t nodes = box.nodes();
  std::vector<std::uint8_t> has_data(nodes, 0);
  double s_min = std::numeric_limits<double>::infinity(), s_max = 0.0, s_sum = 0.0;
  double a_min = std::numeric_limits<double>::infinity(), a_max = 0.0, a_sum = 0.0;
  std::size_t s_n = 0, a_n = 0;
  double h_min = std::numeric_limits<double>::infinity(), h_max = 0.0;
  nc::RecordFields rf;
  const std::size_t nrec = std::max<std::size_t>(data.records().size(), 1);
  for (std::size_t r = 0; r < nrec; ++r) {
    nc::read_record(data, r, box, statics, rf);
    for (std::size_t n = 0; n < nodes; ++n) {
      double shallowest = std::numeric_limits<double>::infinity();
      double surface_speed = nan;
      for (std::size_t k = 0; k < s.nz; ++k) {
        const std::size_t idx = k * nodes + n;
        if (!std::isfinite(rf.a[idx]) || !std::isfinite(rf.b[idx]) || !std::isfinite(rf.depth[idx])) continue;
        const double speed = std::hypot(rf.a[idx], rf.b[idx]);
        has_data[n] = 1;
        a_min = std::min(a_min, speed);
        a_max = std::max(a_max, speed);
        a_sum += speed;
        ++a_n;
        if (rf.depth[idx] < shallowest) {
          shallowest = rf.depth[idx];
          surface_speed = speed;
        }
      }
      if (std::isfinite(surface_speed)) {
        s_min = std::min(s_min, surface_speed);
        s_max = std::max(s_max, surface_speed);
        s_sum += surface_speed;
        ++s_n;
      }
    }
  }
  std::size_t land = 0;
  std::size_t no_data = 0;
  for (std::size_t n = 0; n < nodes; ++n) {
    if (statics.water[n] < 0.5) {
      ++land;
    } else if (!has_data[n]) {
      ++no_data;
    } else if (std::isfinite(statics.h[n])) {
      h_min = std::min(h_min, statics.h[n]);
      h_max = std::max(h_max, statics.h[n]);
    }
  }
  d.land_fraction = static_cast<double>(land + no_data) / static_cast<double>(nodes);
  if (s_n > 0) {
    d.surface_speed_min = s_min;
    d.surface_speed_max = s_max;
    d.surface_speed_mean = s_sum / static_cast<double>(s_n);
  }
  if (a_n > 0) {
    d.speed_min = a_min;
    d.speed_max = a_max;
    d.speed_mean = a_sum / static_cast<double>(a_n);
  }

  std::ostringstream out;
  out << "NetCDF forecast: " << d.files.size() << " file" << (d.files.size() == 1 ? "" : "s") << "\n";
  for (std::size_t i = 0; i < d.files.size(); ++i) out << "  " << d.files[i] << " (" << data.file(i).format_name() << ")\n";
  out << "Variables (name, how identified):\n";
  for (const auto& [role, text] : d.variables) out << "  " << role << ": " << text << "\n";
  out << "Velocity: "
      << (s.velocity_kind == nc::VelocityKind::east_north ? "east/north components" : "grid-relative components")
      << " (" << s.velocity_kind_how << ")";
  if (s.velocity_kind == nc::VelocityKind::grid_relative) {
    out << (s.angle ? ", rotated to east/north by '" + s.angle.name + "'"
                    : ", rotated to east/north by the grid angle computed from the neighbours' lon/lat");
  }
  out << "\n";
  if (s.c_grid) out << "C-grid: " << s.c_grid_how << "; u/v averaged to rho points\n";
  out << "Grid: " << d.grid_type << ", " << d.nx << " x " << d.ny << " nodes";
  if (std::isfinite(d.lon_min)) {
    out << "; lon " << fmt(d.lon_min, 3) << " .. " << fmt(d.lon_max, 3) << ", lat " << fmt(d.lat_min, 3) << " .. "
        << fmt(d.lat_max, 3);
  }
  if (s.xy_rank > 0 && !coords.x.empty()) {
    const auto [x0, x1] = std::minmax_element(coords.x.begin(), coords.x.end());
    const auto [y0, y1] = std::minmax_element(coords.y.begin(), coords.y.end());
    out << "; x " << fmt(*x0 / 1000.0, 1) << " .. " << fmt(*x1 / 1000.0, 1) << " km, y " << fmt(*y0 / 1000.0, 1)
        << " .. " << fmt(*y1 / 1000.0, 1) << " km";
  }
  out << "\n";
  if (d.records > 0) {
    out << "Time: " << d.records << " record" << (d.records == 1 ? "" : "s") << ", "
        << format_iso8601_utc(d.time_begin_epoch) << " .. " << format_iso8601_utc(d.time_end_epoch);
    if (d.records > 1) {
      out << " (mean step " << fmt((d.time_end_epoch - d.time_begin_epoch) / static_cast<double>(d.records - 1) / 3600.0, 2)
          << " h)";
    }
    if (d.records == 1) out << "; a single record is used as a steady field";
    out << "\n";
  } else {
    out << "Time: no time axis (steady field)\n";
  }
  out << "Depth: " << d.vertical << "\n";
  if (std::isfinite(h_min)) out << "Bottom depth (" << s.h.name << "): " << fmt(h_min, 1) << " .. " << fmt(h_max, 1) << " m\n";
  // Cells without data (NaN, _FillValue) are land to the planner: CMEMS and
  // HYCOM mark their land that way, without a mask.
  out << "Land: " << fmt(100.0 * static_cast<double>(land + no_data) / static_cast<double>(nodes), 1) << " % of nodes";
  if (s.mask) {
    out << " (" << fmt(100.0 * static_cast<double>(land) / static_cast<double>(nodes), 1) << " % by " << s.mask.name;
    if (no_data > 0) out << ", " << fmt(100.0 * static_cast<double>(no_data) / static_cast<double>(nodes), 1) << " % cells without data";
    out << ")";
  } else {
    out << (no_data > 0 ? " (cells without data: NaN or _FillValue; no mask)" : " (no mask)");
  }
  out << "\n";
  out << "Current speed (m/s): surface min " << fmt(d.surface_speed_min) << ", mean " << fmt(d.surface_speed_mean)
      << ", max " << fmt(d.surface_speed_max) << "; all levels min " << fmt(d.speed_min) << ", mean "
      << fmt(d.speed_mean) << ", max " << fmt(d.speed_max) << "\n";
  d.text = out.str();
  return d;
}

}  // namespace auvplan::field
