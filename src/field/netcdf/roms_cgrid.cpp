// ROMS/CROCO Arakawa C-grid: nodes at rho points, u and v on the faces between
// them, masks on each kind of point, and which rho points each face lies between.
#include <array>
#include <cmath>

#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {

bool roms_c_grid_dims(Context& c) {
  Schema& s = c.s;
  if (!(starts_with(c.u_roles.x, "xi_u") && starts_with(c.v_roles.y, "eta_v") && c.f.has_dim("xi_rho") &&
        c.f.has_dim("eta_rho")))
    return false;
  s.c_grid = true;
  s.x_dim = "xi_rho";
  s.y_dim = "eta_rho";
  const std::string how = "name (ROMS rho points)";
  c.lon = {"lon_rho", how};
  c.lat = {"lat_rho", how};
  c.x = {"x_rho", how};
  c.y = {"y_rho", how};
  c.mask = {"mask_rho", how};
  return true;
}

void roms_face_masks(Context& c) {
  Schema& s = c.s;
  if (!s.c_grid) return;
  if (const Var* m = c.f.find("mask_u"); m != nullptr && on_dims(*m, s.u_y_dim, s.u_x_dim))
    s.mask_u = {"mask_u", "name (ROMS u points)"};
  if (const Var* m = c.f.find("mask_v"); m != nullptr && on_dims(*m, s.v_y_dim, s.v_x_dim))
    s.mask_v = {"mask_v", "name (ROMS v points)"};
}

namespace {

// Which rho points a face lies between: u[k] between rho k-1+shift and
// k+shift. Checked against the masks where the file has them: a face mask is
// the product of the rho masks of its two neighbours.
void face_shift(const Context& c, bool along_x, std::size_t n_face, std::size_t n_rho, const Found& face_mask,
                int& shift, std::string& how_out) {
  const File& f = c.f;
  const Schema& s = c.s;
  const Var* mv = c.mask_var;
  const std::string face_dim = along_x ? s.u_x_dim : s.v_y_dim;
  const std::string rho_dim = along_x ? s.x_dim : s.y_dim;
  std::string how = face_dim + " = " + std::to_string(n_face) + ", " + rho_dim + " = " + std::to_string(n_rho);
  shift = 1;
  if (face_mask && mv != nullptr) {
    const auto rho = f.read_all(*mv);
    const auto face = f.read_all(f.get(face_mask.name));
    const Var& fm = f.get(face_mask.name);
    const bool fm_yx = fm.dim_index(along_x ? s.u_y_dim : s.v_y_dim) < fm.dim_index(along_x ? s.u_x_dim : s.v_x_dim);
    const bool rho_yx = mv->dim_index(s.y_dim) < mv->dim_index(s.x_dim);
    const std::size_t face_cols = along_x ? n_face : s.nx;
    const std::size_t face_rows = along_x ? s.ny : n_face;
    const auto rho_at = [&](std::size_t j, std::size_t i) { return rho_yx ? rho[j * s.nx + i] : rho[i * s.ny + j]; };
    const auto face_at = [&](std::size_t j, std::size_t i) {
      return fm_yx ? face[j * face_cols + i] : face[i * face_rows + j];
    };
    std::array<std::size_t, 2> mismatch{};
    std::array<std::size_t, 2> tested{};
    for (int sh = 0; sh <= 1; ++sh) {
      for (std::size_t j = 0; j < face_rows; ++j) {
        for (std::size_t i = 0; i < face_cols; ++i) {
          const std::size_t k = along_x ? i : j;
          const long a = static_cast<long>(k) - 1 + sh;
          const long b = static_cast<long>(k) + sh;
          if (a < 0 || b >= static_cast<long>(n_rho)) continue;
          const double ra = along_x ? rho_at(j, static_cast<std::size_t>(a)) : rho_at(static_cast<std::size_t>(a), i);
          const double rb = along_x ? rho_at(j, static_cast<std::size_t>(b)) : rho_at(static_cast<std::size_t>(b), i);
          const double fv = face_at(j, i);
          if (std::isnan(ra) || std::isnan(rb) || std::isnan(fv)) continue;
          const bool wet_faces = (ra >= 0.5) && (rb >= 0.5);
          ++tested[static_cast<std::size_t>(sh)];
          if (wet_faces != (fv >= 0.5)) ++mismatch[static_cast<std::size_t>(sh)];
        }
      }
    }
    shift = mismatch[0] < mismatch[1] ? 0 : 1;
    const auto si = static_cast<std::size_t>(shift);
    how += ": " + face_mask.name + " is the product of the " + mv->name + " of its two rho neighbours at " +
           std::to_string(tested[si] - mismatch[si]) + " of " + std::to_string(tested[si]) + " points with " +
           (along_x ? "u[i] between rho i" : "v[j] between rho j") + (shift == 1 ? " and +1" : " and -1") + " (at " +
           std::to_string(tested[1 - si] - mismatch[1 - si]) + " of " + std::to_string(tested[1 - si]) +
           " the other way)";
  } else {
    how += std::string(": ") + (along_x ? "u[i] taken between rho i and +1" : "v[j] taken between rho j and +1") +
           " (the ROMS convention; no masks to check)";
  }
  how_out += (how_out.empty() ? "" : "; ") + how;
}

}  // namespace

void roms_c_grid_layout(Context& c) {
  Schema& s = c.s;
  if (!s.c_grid) return;
  const File& f = c.f;
  const std::size_t nxu = f.dim_length(s.u_x_dim);
  const std::size_t nyu = f.dim_length(s.u_y_dim);
  const std::size_t nxv = f.dim_length(s.v_x_dim);
  const std::size_t nyv = f.dim_length(s.v_y_dim);
  if (nyu != s.ny) f.fail(*c.u, "has " + std::to_string(nyu) + " rows (" + s.u_y_dim + "), rho points have " +
                                    std::to_string(s.ny));
  if (nxv != s.nx) f.fail(*c.v, "has " + std::to_string(nxv) + " columns (" + s.v_x_dim + "), rho points have " +
                                    std::to_string(s.nx));
  face_shift(c, true, nxu, s.nx, s.mask_u, s.u_shift, s.c_grid_how);
  face_shift(c, false, nyv, s.ny, s.mask_v, s.v_shift, s.c_grid_how);
}

}  // namespace auvplan::field::nc::detect
