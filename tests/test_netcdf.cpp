// Tests of the NetCDF current field: the two real MET Norway files (ROMS native
// s-levels on a C-grid; z-levels on a polar stereographic grid), synthetic CF
// files written here with the NetCDF-C API, and bad inputs.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/field.hpp"
#include "auvplan/geo.hpp"
#include "field/analytic_fields.hpp"
#include "field/netcdf_field.hpp"
#include "field/netcdf_reader.hpp"
#include "field/roms_vertical.hpp"
#include "test_support.hpp"

namespace {

using auvplan::GeoPoint;
using auvplan::InputError;
using auvplan::LocalFrame;
using auvplan::Region;
using auvplan::Vec2;
using auvplan::field::NetcdfField;
using auvplan::field::NetcdfFieldConfig;
namespace fs = std::filesystem;

constexpr double pi = std::numbers::pi;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string data_file(const std::string& name) { return std::string(AUVPLAN_DATA_DIR) + "/" + name; }
const std::string nordic = data_file("Nordic_subset.nc");
const std::string arctic = data_file("Arctic20_1to5Feb_2016.nc");

// A fresh temporary directory per test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("auvplan_netcdf_" + std::to_string(::getpid()) + "_" + std::string(info->name()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void nc_check(int status, const std::string& what) {
  if (status != NC_NOERR) throw std::runtime_error(what + ": " + nc_strerror(status));
}

// Minimal NetCDF writer for synthetic test files.
class NcOut {
 public:
  explicit NcOut(const std::string& path, int mode = NC_CLOBBER | NC_64BIT_OFFSET) {
    nc_check(nc_create(path.c_str(), mode, &id_), "create " + path);
  }
  ~NcOut() { close(); }
  NcOut(const NcOut&) = delete;
  NcOut& operator=(const NcOut&) = delete;

  void dim(const std::string& name, std::size_t len) {
    int d = 0;
    nc_check(nc_def_dim(id_, name.c_str(), len, &d), "dim " + name);
  }
  void var(const std::string& name, nc_type type, const std::vector<std::string>& dims) {
    std::vector<int> ids;
    for (const auto& d : dims) {
      int di = 0;
      nc_check(nc_inq_dimid(id_, d.c_str(), &di), "dimid " + d);
      ids.push_back(di);
    }
    int v = 0;
    nc_check(nc_def_var(id_, name.c_str(), type, static_cast<int>(ids.size()), ids.data(), &v), "var " + name);
  }
  void att(const std::string& var, const std::string& name, const std::string& text) {
    nc_check(nc_put_att_text(id_, vid(var), name.c_str(), text.size(), text.c_str()), "att " + name);
  }
  void att(const std::string& var, const std::string& name, double value, nc_type type = NC_DOUBLE) {
    if (type == NC_SHORT) {
      const auto s = static_cast<short>(value);
      nc_check(nc_put_att_short(id_, vid(var), name.c_str(), NC_SHORT, 1, &s), "att " + name);
    } else if (type == NC_FLOAT) {
      const auto f = static_cast<float>(value);
      nc_check(nc_put_att_float(id_, vid(var), name.c_str(), NC_FLOAT, 1, &f), "att " + name);
    } else {
      nc_check(nc_put_att_double(id_, vid(var), name.c_str(), NC_DOUBLE, 1, &value), "att " + name);
    }
  }
  void enddef() { nc_check(nc_enddef(id_), "enddef"); }
  void put(const std::string& var, const std::vector<double>& data) {
    nc_check(nc_put_var_double(id_, vid(var), data.data()), "put " + var);
  }
  void put_short(const std::string& var, const std::vector<short>& data) {
    nc_check(nc_put_var_short(id_, vid(var), data.data()), "put " + var);
  }
  void close() {
    if (id_ >= 0) nc_close(id_);
    id_ = -1;
  }

 private:
  int vid(const std::string& name) const {
    if (name.empty()) return NC_GLOBAL;
    int v = 0;
    nc_check(nc_inq_varid(id_, name.c_str(), &v), "varid " + name);
    return v;
  }
  int id_ = -1;
};

// Raw reading of the real files, for the hand unpacking.
class NcIn {
 public:
  explicit NcIn(const std::string& path) { nc_check(nc_open(path.c_str(), NC_NOWRITE, &id_), "open " + path); }
  ~NcIn() { nc_close(id_); }
  NcIn(const NcIn&) = delete;
  NcIn& operator=(const NcIn&) = delete;
  std::vector<short> shorts(const std::string& name) const {
    std::vector<short> out(size(name));
    nc_check(nc_get_var_short(id_, vid(name), out.data()), "get " + name);
    return out;
  }
  std::vector<double> doubles(const std::string& name) const {
    std::vector<double> out(size(name));
    nc_check(nc_get_var_double(id_, vid(name), out.data()), "get " + name);
    return out;
  }
  double att(const std::string& var, const std::string& name, double fallback) const {
    double value = fallback;
    if (nc_get_att_double(id_, vid(var), name.c_str(), &value) != NC_NOERR) return fallback;
    return value;
  }
  std::size_t size(const std::string& name) const {
    int nd = 0;
    int dims[NC_MAX_VAR_DIMS];
    nc_check(nc_inq_var(id_, vid(name), nullptr, nullptr, &nd, dims, nullptr), "inq " + name);
    std::size_t n = 1;
    for (int d = 0; d < nd; ++d) {
      std::size_t len = 0;
      nc_inq_dimlen(id_, dims[d], &len);
      n *= len;
    }
    return n;
  }
  // Unpacked by hand: raw * scale_factor + add_offset, NaN for _FillValue.
  std::vector<double> unpacked(const std::string& name) const {
    const auto raw = shorts(name);
    const double scale = att(name, "scale_factor", 1.0);
    const double offset = att(name, "add_offset", 0.0);
    const double fill = att(name, "_FillValue", nan);
    std::vector<double> out(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      out[i] = static_cast<double>(raw[i]) == fill ? nan : static_cast<double>(raw[i]) * scale + offset;
    }
    return out;
  }
  int id() const { return id_; }
  int vid(const std::string& name) const {
    int v = 0;
    nc_check(nc_inq_varid(id_, name.c_str(), &v), "varid " + name);
    return v;
  }

 private:
  int id_ = -1;
};

// Expects an InputError whose message contains every one of `parts`.
template <class F>
void expect_input_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "other exception: " << e.what();
  }
}

double epoch(const std::string& iso) { return auvplan::parse_iso8601_utc(iso, "test"); }

// The Nordic file's records: 2016-02-02T12Z, 02-03T12Z, 02-04T12Z.
NetcdfFieldConfig nordic_config(const LocalFrame& frame) {
  NetcdfFieldConfig c;
  c.files = {nordic};
  c.frame = &frame;
  c.region = {-100e3, 100e3, -100e3, 100e3};
  c.time_origin_epoch = epoch("2016-02-02T12:00:00Z");
  c.time_begin_epoch = epoch("2016-02-02T12:00:00Z");
  c.time_end_epoch = epoch("2016-02-04T12:00:00Z");
  return c;
}

NetcdfFieldConfig arctic_config(const LocalFrame& frame, double half_width = 250e3) {
  NetcdfFieldConfig c;
  c.files = {arctic};
  c.frame = &frame;
  c.region = {-half_width, half_width, -half_width, half_width};
  c.time_origin_epoch = epoch("2016-02-01T12:00:00Z");
  c.time_begin_epoch = epoch("2016-02-02T00:00:00Z");
  c.time_end_epoch = epoch("2016-02-02T18:00:00Z");
  return c;
}

Vec2 rotate(Vec2 v, double angle) {
  return {v.x * std::cos(angle) - v.y * std::sin(angle), v.x * std::sin(angle) + v.y * std::cos(angle)};
}

}  // namespace

// ============================== ROMS s-coordinates ==============================

TEST(RomsVertical, Vtransform2MatchesHandComputedValues) {
  using auvplan::field::roms::z_vtransform2;
  // s = -0.5, C = -0.3, hc = 30, h = 100, zeta = 0.5:
  // S = (30 * -0.5 + 100 * -0.3) / 130 = -45 / 130; z = 0.5 + 100.5 * S = -34.288461538...
  EXPECT_NEAR(z_vtransform2(-0.5, -0.3, 30.0, 100.0, 0.5), 0.5 + 100.5 * (-45.0 / 130.0), 1e-12);
  EXPECT_NEAR(z_vtransform2(-0.5, -0.3, 30.0, 100.0, 0.5), -34.28846153846154, 1e-11);
  // Bottom (s = C = -1) is -h, surface (s = C = 0) is zeta, whatever hc.
  EXPECT_NEAR(z_vtransform2(-1.0, -1.0, 30.0, 250.0, 0.7), -250.0, 1e-12);
  EXPECT_NEAR(z_vtransform2(0.0, 0.0, 30.0, 250.0, 0.7), 0.7, 1e-12);
  // hc = 0: z = zeta + (zeta + h) C. s = -0.25, C = -0.1, h = 80, zeta = -0.2: -0.2 + 79.8 * -0.1 = -8.18
  EXPECT_NEAR(z_vtransform2(-0.25, -0.1, 0.0, 80.0, -0.2), -8.18, 1e-12);
}

TEST(RomsVertical, Vtransform1MatchesHandComputedValues) {
  using auvplan::field::roms::z_vtransform1;
  // z0 = 30 * -0.5 + (100 - 30) * -0.3 = -36; z = -36 + 0.5 * (1 - 36/100) = -35.68
  EXPECT_NEAR(z_vtransform1(-0.5, -0.3, 30.0, 100.0, 0.5), -35.68, 1e-12);
  // zeta = 0: z = z0. s = -0.8, C = -0.6, hc = 10, h = 50: z0 = -8 + 40 * -0.6 = -32
  EXPECT_NEAR(z_vtransform1(-0.8, -0.6, 10.0, 50.0, 0.0), -32.0, 1e-12);
  EXPECT_NEAR(z_vtransform1(-1.0, -1.0, 10.0, 50.0, 1.0), -50.0, 1e-12);
  EXPECT_NEAR(z_vtransform1(0.0, 0.0, 10.0, 50.0, 1.0), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(z_vtransform1(-0.5, -0.5, 10.0, 0.0, 0.0)));
}

TEST(RomsVertical, LevelDepthsArePositiveDown) {
  const std::vector<double> s{-0.75, -0.25};
  const std::vector<double> C{-0.6, -0.1};
  std::vector<double> depth(2);
  auvplan::field::roms::level_depths(2, s, C, 20.0, 100.0, 0.0, depth);
  // S = (20 * -0.75 + 100 * -0.6) / 120 = -0.625 -> depth 62.5; S = (-5 - 10) / 120 = -0.125 -> 12.5
  EXPECT_NEAR(depth[0], 62.5, 1e-12);
  EXPECT_NEAR(depth[1], 12.5, 1e-12);
  auvplan::field::roms::level_depths(1, s, C, 20.0, 100.0, 0.0, depth);
  // z0 = -15 + 80 * -0.6 = -63; z0 = -5 + 80 * -0.1 = -13
  EXPECT_NEAR(depth[0], 63.0, 1e-12);
  EXPECT_NEAR(depth[1], 13.0, 1e-12);
  EXPECT_FALSE(auvplan::field::roms::supported_vtransform(3));
}

// ============================== time units ==============================

TEST(NetcdfTime, ParsesUnitsAndDateForms) {
  using auvplan::field::nc::parse_time_units;
  const double e2000 = 946684800.0;
  EXPECT_EQ(parse_time_units("seconds since 1970-01-01 00:00:00", "t"), std::make_pair(1.0, 0.0));
  EXPECT_EQ(parse_time_units("seconds since 1970-01-01T00:00:00Z", "t"), std::make_pair(1.0, 0.0));
  EXPECT_EQ(parse_time_units("days since 1970-1-1", "t"), std::make_pair(86400.0, 0.0));
  EXPECT_EQ(parse_time_units("hours since 2000-01-01 00:00:00.0", "t"), std::make_pair(3600.0, e2000));
  EXPECT_EQ(parse_time_units("minutes since 2000-01-01 01:00:00 +01:00", "t"), std::make_pair(60.0, e2000));
  EXPECT_EQ(parse_time_units("Hours Since 2000-1-1 0:0:0", "t"), std::make_pair(3600.0, e2000));
  EXPECT_EQ(parse_time_units("days since 2016-02-02 12:00:00 UTC", "t").second, epoch("2016-02-02T12:00:00Z"));
  expect_input_error([] { (void)parse_time_units("fortnights since 2000-01-01", "f.nc: variable 'time'"); },
                     {"f.nc", "'time'", "fortnights"});
  expect_input_error([] { (void)parse_time_units("seconds since yesterday", "f.nc: variable 'time'"); },
                     {"f.nc", "'time'", "do not parse"});
  expect_input_error([] { (void)parse_time_units("seconds since 2001-02-29", "f.nc: variable 'time'"); },
                     {"invalid date"});
}

// ============================== the real ROMS file ==============================

// Every node and level of the Nordic file against the file's shorts unpacked,
// C-grid-averaged and rotated by `angle` by hand; depths against the
// Vtransform 2 formula; and the frame velocity at the node.
TEST(NetcdfNordic, NodeValuesEqualHandUnpackedFile) {
  const LocalFrame frame(14.0, 67.35);
  const auto field = auvplan::field::load_netcdf_field(nordic_config(frame));
  const auto& info = field->info();
  constexpr std::size_t nx = 31, ny = 21, nz = 35, nt = 3;
  ASSERT_EQ(info.nx, nx);
  ASSERT_EQ(info.ny, ny);
  ASSERT_EQ(info.ni, nx);  // the region covers the whole subset
  ASSERT_EQ(info.nj, ny);
  ASSERT_EQ(info.record_epochs.size(), nt);
  EXPECT_EQ(info.variables.at("u"), "u (name)");
  EXPECT_EQ(info.variables.at("lon"), "lon_rho (name (ROMS rho points))");
  EXPECT_NE(info.variables.at("depth").find("ocean_s_coordinate_g2"), std::string::npos);

  NcIn in(nordic);
  const auto u = in.unpacked("u");
  const auto v = in.unpacked("v");
  const auto angle = in.unpacked("angle");
  const auto mask_rho = in.unpacked("mask_rho");
  const auto mask_u = in.unpacked("mask_u");
  const auto mask_v = in.unpacked("mask_v");
  const auto h = in.unpacked("h");
  const auto zeta = in.unpacked("zeta");
  const auto Cs_r = in.unpacked("Cs_r");
  const auto s_rho = in.doubles("s_rho");
  const auto lon = in.unpacked("lon_rho");
  const auto lat = in.unpacked("lat_rho");
  const double hc = in.unpacked("hc")[0];
  ASSERT_EQ(hc, 30.0);
  const auto m = [](double value) { return value > 0.5; };
  // What the subset actually has: eta_u/xi_u (and eta_v/xi_v) as large as the
  // rho dimensions, with u[j][i] between rho[j][i] and rho[j][i+1] (cut at the
  // same start index): mask_u = mask_rho(i) * mask_rho(i+1) everywhere.
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      ASSERT_EQ(m(mask_u[j * nx + i]), m(mask_rho[j * nx + i]) && m(mask_rho[j * nx + i + 1])) << j << " " << i;
    }
  }
  for (std::size_t j = 0; j + 1 < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      ASSERT_EQ(m(mask_v[j * nx + i]), m(mask_rho[j * nx + i]) && m(mask_rho[(j + 1) * nx + i]));
    }
  }
  EXPECT_NE(info.c_grid.find("630 of 630 points with u[i] between rho i and +1"), std::string::npos) << info.c_grid;
  EXPECT_NE(info.c_grid.find("620 of 620 points with v[j] between rho j and +1"), std::string::npos) << info.c_grid;

  std::size_t wet = 0;
  std::size_t compared = 0;
  for (std::size_t r = 0; r < nt; ++r) {
    const double t = info.record_epochs[r] - epoch("2016-02-02T12:00:00Z");
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const auto p = field->node_profile(r, i, j);
        ASSERT_TRUE(p.loaded);
        // By hand: water, and both faces inside the file (a land face is zero).
        const bool expect_wet = m(mask_rho[j * nx + i]) && i >= 1 && j >= 1;
        ASSERT_EQ(p.wet, expect_wet) << "node " << i << " " << j;
        EXPECT_NEAR(p.geo.lon, lon[j * nx + i], 1e-12);
        if (!expect_wet) {
          EXPECT_TRUE(p.depth.empty());
          EXPECT_FALSE(field->is_water(p.position.x, p.position.y));
          continue;
        }
        if (r == 0) ++wet;
        EXPECT_NEAR(p.bottom, h[j * nx + i], 1e-9);
        EXPECT_NEAR(p.grid_angle, angle[j * nx + i], 1e-15);
        ASSERT_EQ(p.depth.size(), nz);
        const auto face_u = [&](std::size_t k, std::size_t ii) {
          return m(mask_u[j * nx + ii]) ? u[((r * nz + k) * ny + j) * nx + ii] : 0.0;
        };
        const auto face_v = [&](std::size_t k, std::size_t jj) {
          return m(mask_v[jj * nx + i]) ? v[((r * nz + k) * ny + jj) * nx + i] : 0.0;
        };
        for (std::size_t q = 0; q < nz; ++q) {
          const std::size_t k = nz - 1 - q;  // s_rho runs bottom to top; the profile top to bottom
          const double ur = 0.5 * (face_u(k, i - 1) + face_u(k, i));
          const double vr = 0.5 * (face_v(k, j - 1) + face_v(k, j));
          const Vec2 en = rotate({ur, vr}, angle[j * nx + i]);
          EXPECT_NEAR(p.east_north[q].x, en.x, 1e-12);
          EXPECT_NEAR(p.east_north[q].y, en.y, 1e-12);
          const double hh = h[j * nx + i];
          const double ze = zeta[(r * ny + j) * nx + i];
          const double S = (hc * s_rho[k] + hh * Cs_r[k]) / (hc + hh);
          const double depth = -(ze + (ze + hh) * S);
          EXPECT_NEAR(p.depth[q], depth, 1e-9);
          // The field at the node, at that level's depth and the record's time.
          const Vec2 expected = frame.east_north_to_frame(p.geo, en);
          const Vec2 got = field->velocity(p.position.x, p.position.y, depth, t);
          EXPECT_NEAR(got.x, expected.x, 1e-9);
          EXPECT_NEAR(got.y, expected.y, 1e-9);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(info.wet_nodes, wet);
  EXPECT_GT(wet, 300u);
  EXPECT_EQ(compared, wet * nz * nt);
}

TEST(NetcdfNordic, BandMeansAreExactIntegralsOfTheProfile) {
  const LocalFrame frame(14.0, 67.35);
  const auto field = auvplan::field::load_netcdf_field(nordic_config(frame));
  // A wet interior node: the band mean over [a, b] equals the trapezoid
  // integral of the stored profile (constant above the top level).
  for (std::size_t j = 5; j < 21; ++j) {
    for (std::size_t i = 5; i < 31; ++i) {
      const auto p = field->node_profile(1, i, j);
      if (!p.wet) continue;
      const double t = 86400.0;
      const auto profile = [&](double z) {
        if (z <= p.depth.front()) return p.frame_velocity.front();
        if (z >= p.depth.back()) return p.frame_velocity.back();
        std::size_t k = 0;
        while (p.depth[k + 1] < z) ++k;
        const double a = (z - p.depth[k]) / (p.depth[k + 1] - p.depth[k]);
        return Vec2{p.frame_velocity[k].x + a * (p.frame_velocity[k + 1].x - p.frame_velocity[k].x),
                    p.frame_velocity[k].y + a * (p.frame_velocity[k + 1].y - p.frame_velocity[k].y)};
      };
      for (auto [a, b] : {std::pair{0.0, 40.0}, std::pair{3.0, 17.5}, std::pair{0.0, p.bottom},
                          std::pair{0.5 * p.bottom, p.bottom + 30.0}}) {
        // Midpoint rule on a fine grid of the piecewise-linear profile.
        constexpr int n = 20000;
        Vec2 sum{0.0, 0.0};
        for (int q = 0; q < n; ++q) sum = sum + profile(a + (b - a) * (q + 0.5) / n);
        const Vec2 expect = (1.0 / n) * sum;
        const Vec2 got = field->band_mean(p.position.x, p.position.y, a, b, t);
        EXPECT_NEAR(got.x, expect.x, 2e-6);
        EXPECT_NEAR(got.y, expect.y, 2e-6);
      }
      const Vec2 point = field->velocity(p.position.x, p.position.y, 12.0, t);
      const Vec2 band = field->band_mean(p.position.x, p.position.y, 12.0, 12.0, t);
      EXPECT_EQ(point, band);
      return;
    }
  }
  FAIL() << "no wet node";
}

// A small mission region loads a sub-box (plus one cell) whose nodes, C-grid
// averages included, equal those of the whole-grid load.
TEST(NetcdfNordic, SubBoxEqualsWholeGrid) {
  const LocalFrame frame(14.0, 67.35);
  const auto whole = auvplan::field::load_netcdf_field(nordic_config(frame));
  NetcdfFieldConfig c = nordic_config(frame);
  c.region = {-15e3, 10e3, -12e3, 8e3};
  c.time_end_epoch = epoch("2016-02-03T00:00:00Z");
  const auto part = auvplan::field::load_netcdf_field(c);
  const auto& info = part->info();
  EXPECT_LT(info.ni, 20u);
  EXPECT_LT(info.nj, 15u);
  EXPECT_GT(info.i0, 0u);
  EXPECT_GT(info.j0, 0u);
  EXPECT_EQ(info.record_epochs.size(), 2u);
  EXPECT_LT(info.memory_bytes, whole->info().memory_bytes / 4);
  std::size_t wet = 0;
  for (std::size_t j = info.j0; j < info.j0 + info.nj; ++j) {
    for (std::size_t i = info.i0; i < info.i0 + info.ni; ++i) {
      for (std::size_t r = 0; r < 2; ++r) {
        const auto a = whole->node_profile(r, i, j);
        const auto b = part->node_profile(r, i, j);
        ASSERT_TRUE(b.loaded);
        ASSERT_EQ(a.wet, b.wet) << i << " " << j;
        EXPECT_EQ(a.position, b.position);
        EXPECT_EQ(a.depth, b.depth);
        ASSERT_EQ(a.frame_velocity.size(), b.frame_velocity.size());
        for (std::size_t k = 0; k < a.frame_velocity.size(); ++k) EXPECT_EQ(a.frame_velocity[k], b.frame_velocity[k]);
        wet += b.wet ? 1 : 0;
      }
    }
  }
  EXPECT_GT(wet, 20u);
  EXPECT_FALSE(part->node_profile(0, info.i0 + info.ni, info.j0).loaded);
  // Inside the region both fields agree everywhere.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(c.region.x_min, c.region.x_max), uy(c.region.y_min, c.region.y_max);
  for (int n = 0; n < 2000; ++n) {
    const double x = ux(rng), y = uy(rng);
    ASSERT_EQ(whole->is_water(x, y), part->is_water(x, y));
    const Vec2 a = whole->band_mean(x, y, 2.0, 60.0, 30000.0);
    const Vec2 b = part->band_mean(x, y, 2.0, 60.0, 30000.0);
    if (std::isnan(a.x)) {
      EXPECT_TRUE(std::isnan(b.x));
    } else {
      EXPECT_NEAR(a.x, b.x, 1e-15);
      EXPECT_NEAR(a.y, b.y, 1e-15);
    }
  }
  EXPECT_LE(part->speed_bound(c.region), whole->speed_bound(c.region) + 1e-15);
}

// ============================== the real z-level file ==============================

// Grid-relative x_/y_sea_water_velocity on polar stereographic X/Y without an
// angle: the field's grid angle (from the lon/lat of the neighbours) must be
// the projection's, -(lon - 58 deg) for this +proj=stere +lon_0=58 grid.
TEST(NetcdfArctic, NodeValuesEqualHandUnpackedFileRotatedByTheGridAngle) {
  const LocalFrame frame(15.0, 73.0);
  const auto field = auvplan::field::load_netcdf_field(arctic_config(frame));
  const auto& info = field->info();
  constexpr std::size_t nx = 91, ny = 51, nz = 17;
  ASSERT_EQ(info.nx, nx);
  EXPECT_EQ(info.variables.at("u"), "u (standard_name x_sea_water_velocity)");
  EXPECT_EQ(info.variables.at("x"), "X (standard_name projection_x_coordinate)");
  EXPECT_NE(info.grid_type.find("projected"), std::string::npos);
  // Mission 2016-02-02 00:00 .. 18:00: records of 02-01 12:00, 02-02 12:00 and 02-03 12:00.
  ASSERT_EQ(info.record_epochs.size(), 3u);
  EXPECT_EQ(info.record_epochs.front(), epoch("2016-02-01T12:00:00Z"));
  EXPECT_LT(info.ni, nx);  // a sub-box only
  EXPECT_LT(info.nj, ny);

  NcIn in(arctic);
  const auto u = in.unpacked("u");
  const auto v = in.unpacked("v");
  const auto lon = in.doubles("longitude");
  const auto mask = in.doubles("mask");
  const auto depth = in.doubles("depth");
  std::size_t checked = 0;
  double worst_angle = 0.0;
  for (std::size_t r = 0; r < info.record_epochs.size(); ++r) {
    const std::size_t tr = r;  // the first loaded record is the file's first
    for (std::size_t j = info.j0; j < info.j0 + info.nj; ++j) {
      for (std::size_t i = info.i0; i < info.i0 + info.ni; ++i) {
        const auto p = field->node_profile(r, i, j);
        ASSERT_TRUE(p.loaded);
        std::vector<std::size_t> valid;
        for (std::size_t k = 0; k < nz; ++k) {
          if (!std::isnan(u[((tr * nz + k) * ny + j) * nx + i]) && !std::isnan(v[((tr * nz + k) * ny + j) * nx + i]))
            valid.push_back(k);
        }
        const bool expect_wet = mask[j * nx + i] > 0.5 && !valid.empty();
        ASSERT_EQ(p.wet, expect_wet) << i << " " << j;
        if (!expect_wet) continue;
        // Polar stereographic: the X axis points at -(lon - 58 deg) from east.
        const double analytic = -(lon[j * nx + i] - 58.0) * pi / 180.0;
        double diff = std::remainder(p.grid_angle - analytic, 2.0 * pi);
        worst_angle = std::max(worst_angle, std::abs(diff));
        ASSERT_EQ(p.depth.size(), valid.size());
        for (std::size_t q = 0; q < valid.size(); ++q) {
          const std::size_t k = valid[q];
          EXPECT_EQ(p.depth[q], depth[k]);
          const Vec2 raw{u[((tr * nz + k) * ny + j) * nx + i], v[((tr * nz + k) * ny + j) * nx + i]};
          const Vec2 en = rotate(raw, p.grid_angle);
          EXPECT_NEAR(p.east_north[q].x, en.x, 1e-12);
          EXPECT_NEAR(p.east_north[q].y, en.y, 1e-12);
          const Vec2 en_analytic = rotate(raw, analytic);
          EXPECT_NEAR(p.east_north[q].x, en_analytic.x, 1e-3 * (norm(raw) + 1e-3));
          EXPECT_NEAR(p.east_north[q].y, en_analytic.y, 1e-3 * (norm(raw) + 1e-3));
          const Vec2 expected = frame.east_north_to_frame(p.geo, en);
          const double t = info.record_epochs[r] - epoch("2016-02-01T12:00:00Z");
          const Vec2 got = field->velocity(p.position.x, p.position.y, depth[k], t);
          EXPECT_NEAR(got.x, expected.x, 1e-9);
          EXPECT_NEAR(got.y, expected.y, 1e-9);
          ++checked;
        }
      }
    }
  }
  EXPECT_LT(worst_angle, 2e-4);
  EXPECT_GT(checked, 5000u);
}

// A cartesian mission on the file's projection axes: X/Y (km) are the frame
// (m) and the grid-relative components are the frame components, unrotated.
TEST(NetcdfArctic, CartesianMissionUsesProjectionAxesDirectly) {
  NetcdfFieldConfig c = arctic_config(LocalFrame(0.0, 0.0));
  c.frame = nullptr;
  c.region = {-1200e3, -800e3, -1300e3, -900e3};
  const auto field = auvplan::field::load_netcdf_field(c);
  const auto& info = field->info();
  NcIn in(arctic);
  const auto X = in.doubles("X");
  const auto Y = in.doubles("Y");
  const auto u = in.unpacked("u");
  const auto v = in.unpacked("v");
  std::size_t checked = 0;
  for (std::size_t j = info.j0; j < info.j0 + info.nj; ++j) {
    for (std::size_t i = info.i0; i < info.i0 + info.ni; ++i) {
      const auto p = field->node_profile(0, i, j);
      EXPECT_EQ(p.position.x, X[i] * 1000.0);
      EXPECT_EQ(p.position.y, Y[j] * 1000.0);
      if (!p.wet) continue;
      EXPECT_EQ(p.grid_angle, 0.0);
      EXPECT_EQ(p.frame_rotation, 0.0);
      EXPECT_EQ(p.frame_velocity[0].x, u[(0 * 51 + j) * 91 + i]);  // record 0, level 0 (0 m)
      EXPECT_EQ(p.frame_velocity[0].y, v[(0 * 51 + j) * 91 + i]);
      ++checked;
    }
  }
  EXPECT_GT(checked, 200u);
  // Region nodes are 20 km apart in the frame: the first cell spans (X[i], X[i+1]).
  EXPECT_LE(X[info.i0] * 1000.0, c.region.x_min - 20e3 + 1e-6);
}

// Interpolation is linear: midpoints in index space (frame midpoint of an edge
// of a cell, the mean of a cell's corners), in depth between levels and in
// time between records give the means.
TEST(NetcdfArctic, InterpolationIsLinearBetweenNodesLevelsAndRecords) {
  const LocalFrame frame(15.0, 73.0);
  const auto field = auvplan::field::load_netcdf_field(arctic_config(frame));
  const auto& info = field->info();
  const double t1 = info.record_epochs[1] - epoch("2016-02-01T12:00:00Z");
  std::size_t cells = 0;
  for (std::size_t j = info.j0 + 1; j + 1 < info.j0 + info.nj; j += 3) {
    for (std::size_t i = info.i0 + 1; i + 1 < info.i0 + info.ni; i += 3) {
      const NetcdfField::NodeProfile c[4] = {field->node_profile(1, i, j), field->node_profile(1, i + 1, j),
                                             field->node_profile(1, i, j + 1), field->node_profile(1, i + 1, j + 1)};
      if (!(c[0].wet && c[1].wet && c[2].wet && c[3].wet)) continue;
      const double z = 10.0;  // a level of the file: the values are the nodes'
      const auto at = [&](const NetcdfField::NodeProfile& p) {
        return field->velocity(p.position.x, p.position.y, z, t1);
      };
      const Vec2 mid_edge = 0.5 * (c[0].position + c[1].position);
      const Vec2 e = field->velocity(mid_edge.x, mid_edge.y, z, t1);
      const Vec2 e_expect = 0.5 * (at(c[0]) + at(c[1]));
      EXPECT_NEAR(e.x, e_expect.x, 1e-9);
      EXPECT_NEAR(e.y, e_expect.y, 1e-9);
      const Vec2 centre = 0.25 * (c[0].position + c[1].position + c[2].position + c[3].position);
      const Vec2 g = field->velocity(centre.x, centre.y, z, t1);
      const Vec2 g_expect = 0.25 * (at(c[0]) + at(c[1]) + at(c[2]) + at(c[3]));
      EXPECT_NEAR(g.x, g_expect.x, 1e-9);
      EXPECT_NEAR(g.y, g_expect.y, 1e-9);
      // Between levels 10 and 15 m.
      const Vec2 zm = field->velocity(c[0].position.x, c[0].position.y, 12.5, t1);
      const Vec2 z_expect = 0.5 * (field->velocity(c[0].position.x, c[0].position.y, 10.0, t1) +
                                   field->velocity(c[0].position.x, c[0].position.y, 15.0, t1));
      EXPECT_NEAR(zm.x, z_expect.x, 1e-12);
      EXPECT_NEAR(zm.y, z_expect.y, 1e-12);
      // Between records 1 and 2, a quarter of the way.
      const double t2 = info.record_epochs[2] - epoch("2016-02-01T12:00:00Z");
      const Vec2 tq = field->band_mean(centre.x, centre.y, 0.0, 50.0, 0.75 * t1 + 0.25 * t2);
      const Vec2 t_expect = 0.75 * field->band_mean(centre.x, centre.y, 0.0, 50.0, t1) +
                            0.25 * field->band_mean(centre.x, centre.y, 0.0, 50.0, t2);
      EXPECT_NEAR(tq.x, t_expect.x, 1e-12);
      EXPECT_NEAR(tq.y, t_expect.y, 1e-12);
      ++cells;
    }
  }
  EXPECT_GT(cells, 20u);
  // Never extrapolated in time.
  const auto p = field->node_profile(0, info.i0 + info.ni / 2, info.j0 + info.nj / 2);
  const double t_last = info.record_epochs.back() - epoch("2016-02-01T12:00:00Z");
  EXPECT_TRUE(std::isnan(field->band_mean(p.position.x, p.position.y, 0.0, 10.0, t_last + 1.0).x));
  EXPECT_TRUE(std::isnan(field->band_mean(p.position.x, p.position.y, 0.0, 10.0, -1.0).x));
  EXPECT_FALSE(std::isnan(field->band_mean(p.position.x, p.position.y, 0.0, 10.0, t_last).x));
}

// Land rule, bounds, depths.
TEST(NetcdfArctic, LandRuleSpeedBoundAndDepths) {
  const LocalFrame frame(15.0, 73.0);
  const auto field = auvplan::field::load_netcdf_field(arctic_config(frame, 400e3));
  const Region region{-400e3, 400e3, -400e3, 400e3};
  const double bound = field->speed_bound(region);
  EXPECT_GT(bound, 0.1);
  EXPECT_LT(bound, 3.0);
  const auto range = field->depth_range();
  EXPECT_EQ(range.top, 0.0);
  EXPECT_GT(range.bottom, 1000.0);
  {
    // 0 .. the deepest bottom of the loaded wet nodes (h exceeds the last level, 3000 m, in places).
    NcIn in(arctic);
    const auto h = in.doubles("h");
    const auto& info = field->info();
    double deepest = 0.0;
    for (std::size_t j = info.j0; j < info.j0 + info.nj; ++j)
      for (std::size_t i = info.i0; i < info.i0 + info.ni; ++i)
        if (field->node_profile(0, i, j).wet) deepest = std::max(deepest, h[j * 91 + i]);
    EXPECT_DOUBLE_EQ(range.bottom, std::max(deepest, 3000.0));
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-400e3, 400e3);
  std::uniform_real_distribution<double> zz(0.0, 400.0);
  std::uniform_real_distribution<double> tt(43200.0, 2 * 86400.0);
  std::size_t water = 0;
  std::size_t land = 0;
  for (int n = 0; n < 20000; ++n) {
    const double x = xy(rng);
    const double y = xy(rng);
    const double a = zz(rng);
    const double b = a + zz(rng);
    const Vec2 m = field->band_mean(x, y, a, b, tt(rng));
    if (field->is_water(x, y)) {
      ++water;
      ASSERT_TRUE(std::isfinite(m.x) && std::isfinite(m.y)) << x << " " << y;
      EXPECT_LE(norm(m), bound * (1.0 + 1e-12));
      EXPECT_GT(field->water_depth(x, y), 0.0);
    } else {
      ++land;
      EXPECT_TRUE(std::isnan(m.x) && std::isnan(m.y));
      EXPECT_EQ(field->water_depth(x, y), 0.0);
    }
  }
  EXPECT_GT(water, 10000u);
  EXPECT_GT(land, 100u);  // Bear Island, Svalbard and the Norwegian coast are in the region
  // Water depth at a wet node is its h.
  NcIn in(arctic);
  const auto h = in.doubles("h");
  const auto& info = field->info();
  std::size_t nodes = 0;
  for (std::size_t j = info.j0; j < info.j0 + info.nj; ++j) {
    for (std::size_t i = info.i0; i < info.i0 + info.ni; ++i) {
      const auto p = field->node_profile(0, i, j);
      if (!p.wet || !field->is_water(p.position.x, p.position.y)) continue;
      EXPECT_NEAR(field->water_depth(p.position.x, p.position.y), h[j * 91 + i], 1e-6);
      ++nodes;
    }
  }
  EXPECT_GT(nodes, 100u);
  // Edges are sampled for land at a quarter of the ~20 km cells.
  EXPECT_GT(field->land_sampling_step(), 4e3);
  EXPECT_LT(field->land_sampling_step(), 5.5e3);
}

// ============================== synthetic files ==============================

namespace {

// A 1-D lon/lat CF file; velocities given by `fu`, `fv` at (lon, lat, depth, record).
struct LonLatSpec {
  std::vector<double> lon, lat, depth{0.0, 10.0, 50.0}, time{0.0, 3600.0, 7200.0};
  std::string u_name = "uo", v_name = "vo";
  std::string u_standard = "eastward_sea_water_velocity", v_standard = "northward_sea_water_velocity";
  std::string time_units = "seconds since 2000-01-01 00:00:00";
  bool angle = false;
  double angle_value = 0.0;  // rad
  bool two_d = false;        // 2-D lon/lat given by lon2/lat2
  std::vector<double> lon2, lat2;
  std::string depth_positive = "down";  // empty: no attribute
  bool no_time = false;                 // no time dimension at all
};

template <class FU, class FV>
void write_lonlat(const std::string& path, const LonLatSpec& s, FU fu, FV fv) {
  NcOut o(path);
  const std::size_t nx = s.two_d ? s.lon2.size() / s.lat.size() : s.lon.size();
  const std::size_t ny = s.lat.size();
  if (!s.no_time) o.dim("time", s.time.size());
  o.dim("depth", s.depth.size());
  o.dim(s.two_d ? "y" : "lat", ny);
  o.dim(s.two_d ? "x" : "lon", nx);
  const std::string yd = s.two_d ? "y" : "lat";
  const std::string xd = s.two_d ? "x" : "lon";
  if (!s.no_time) {
    o.var("time", NC_DOUBLE, {"time"});
    o.att("time", "units", s.time_units);
    o.att("time", "standard_name", "time");
  }
  o.var("depth", NC_DOUBLE, {"depth"});
  o.att("depth", "units", "m");
  if (!s.depth_positive.empty()) o.att("depth", "positive", s.depth_positive);
  if (s.two_d) {
    o.var("nav_lon", NC_DOUBLE, {"y", "x"});
    o.att("nav_lon", "standard_name", "longitude");
    o.att("nav_lon", "units", "degrees_east");
    o.var("nav_lat", NC_DOUBLE, {"y", "x"});
    o.att("nav_lat", "standard_name", "latitude");
    o.att("nav_lat", "units", "degrees_north");
  } else {
    o.var("lon", NC_DOUBLE, {"lon"});
    o.att("lon", "units", "degrees_east");
    o.var("lat", NC_DOUBLE, {"lat"});
    o.att("lat", "units", "degrees_north");
  }
  if (s.angle) {
    o.var("angle", NC_DOUBLE, {yd, xd});
    o.att("angle", "units", "radians");
  }
  const std::vector<std::string> vdims =
      s.no_time ? std::vector<std::string>{"depth", yd, xd} : std::vector<std::string>{"time", "depth", yd, xd};
  o.var(s.u_name, NC_DOUBLE, vdims);
  o.var(s.v_name, NC_DOUBLE, vdims);
  if (!s.u_standard.empty()) o.att(s.u_name, "standard_name", s.u_standard);
  if (!s.v_standard.empty()) o.att(s.v_name, "standard_name", s.v_standard);
  o.att(s.u_name, "_FillValue", -999.0);
  o.att(s.v_name, "_FillValue", -999.0);
  o.enddef();
  if (!s.no_time) o.put("time", s.time);
  o.put("depth", s.depth);
  if (s.two_d) {
    o.put("nav_lon", s.lon2);
    o.put("nav_lat", s.lat2);
  } else {
    o.put("lon", s.lon);
    o.put("lat", s.lat);
  }
  if (s.angle) o.put("angle", std::vector<double>(nx * ny, s.angle_value));
  const std::size_t nt = s.no_time ? 1 : s.time.size();
  std::vector<double> u(nt * s.depth.size() * ny * nx);
  std::vector<double> v(u.size());
  std::size_t q = 0;
  for (std::size_t r = 0; r < nt; ++r)
    for (std::size_t k = 0; k < s.depth.size(); ++k)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i, ++q) {
          const double lo = s.two_d ? s.lon2[j * nx + i] : s.lon[i];
          const double la = s.two_d ? s.lat2[j * nx + i] : s.lat[j];
          u[q] = fu(lo, la, s.depth[k], r);
          v[q] = fv(lo, la, s.depth[k], r);
        }
  o.put(s.u_name, u);
  o.put(s.v_name, v);
}

std::vector<double> range(double a, double step, std::size_t n) {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = a + step * static_cast<double>(i);
  return out;
}

NetcdfFieldConfig synthetic_config(const std::vector<std::string>& files, const LocalFrame* frame, Region region) {
  NetcdfFieldConfig c;
  c.files = files;
  c.frame = frame;
  c.region = region;
  c.time_origin_epoch = 946684800.0;  // 2000-01-01
  c.time_begin_epoch = 946684800.0;
  c.time_end_epoch = 946684800.0 + 7200.0;
  return c;
}

}  // namespace

// 1-D lon/lat: midpoints between nodes (in index space) give the mean.
TEST(NetcdfSynthetic, LonLatMidpointsAreMeans) {
  TempDir dir;
  LonLatSpec s;
  s.lon = range(-5.0, 0.25, 21);
  s.lat = range(58.0, 0.2, 16);
  const auto fu = [](double lo, double la, double z, std::size_t r) {
    return 0.3 * std::sin(lo) + 0.1 * la * la / 3000.0 - 0.001 * z + 0.05 * static_cast<double>(r);
  };
  const auto fv = [](double lo, double la, double z, std::size_t r) {
    return 0.2 * std::cos(la) * lo - 0.002 * z + 0.01 * static_cast<double>(r);
  };
  write_lonlat(dir.file("ll.nc"), s, fu, fv);
  const LocalFrame frame(-2.5, 59.5);
  const auto field = auvplan::field::load_netcdf_field(synthetic_config({dir.file("ll.nc")}, &frame,
                                                                        {-100e3, 100e3, -100e3, 100e3}));
  EXPECT_EQ(field->info().grid_type, "1-D lon/lat (rectilinear)");
  EXPECT_EQ(field->info().variables.at("u"), "uo (standard_name eastward_sea_water_velocity)");
  std::size_t checked = 0;
  for (std::size_t j = 3; j < 12; ++j) {
    for (std::size_t i = 3; i < 17; ++i) {
      const GeoPoint a{s.lon[i], s.lat[j]};
      const GeoPoint b{s.lon[i + 1], s.lat[j]};
      const GeoPoint c{s.lon[i], s.lat[j + 1]};
      const GeoPoint d{s.lon[i + 1], s.lat[j + 1]};
      const double z = 30.0;  // between the 10 and 50 m levels
      const double t = 1800.0;
      const auto node = [&](GeoPoint g) {
        const Vec2 p = frame.to_frame(g);
        return field->velocity(p.x, p.y, z, t);
      };
      // The node values are the file's, rotated into the frame.
      const Vec2 va = node(a);
      const auto en = [&](GeoPoint g) {
        Vec2 e{0.0, 0.0};
        for (std::size_t r = 0; r < 2; ++r) {
          for (const auto& [k, w] : {std::pair{1, 0.5}, std::pair{2, 0.5}}) {
            e.x += 0.5 * w * fu(g.lon, g.lat, s.depth[static_cast<std::size_t>(k)], r);
            e.y += 0.5 * w * fv(g.lon, g.lat, s.depth[static_cast<std::size_t>(k)], r);
          }
        }
        return e;
      };
      const Vec2 expect_a = frame.east_north_to_frame(a, en(a));
      EXPECT_NEAR(va.x, expect_a.x, 1e-12);
      EXPECT_NEAR(va.y, expect_a.y, 1e-12);
      // Frame midpoints of an edge and the cell centre, in index space.
      const Vec2 pa = frame.to_frame(a), pb = frame.to_frame(b), pc = frame.to_frame(c), pd = frame.to_frame(d);
      const Vec2 mid = 0.5 * (pa + pb);
      const Vec2 vm = field->velocity(mid.x, mid.y, z, t);
      const Vec2 expect_m = 0.5 * (node(a) + node(b));
      EXPECT_NEAR(vm.x, expect_m.x, 1e-12);
      EXPECT_NEAR(vm.y, expect_m.y, 1e-12);
      const Vec2 centre = 0.25 * (pa + pb + pc + pd);
      const Vec2 vc = field->velocity(centre.x, centre.y, z, t);
      const Vec2 expect_c = 0.25 * (node(a) + node(b) + node(c) + node(d));
      EXPECT_NEAR(vc.x, expect_c.x, 1e-12);
      EXPECT_NEAR(vc.y, expect_c.y, 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9u * 14u);
}

// Grid-relative components with a known `angle` come out east/north; without
// an angle the grid angle comes from the lon/lat of the neighbours.
TEST(NetcdfSynthetic, GridRelativeVelocityIsRotatedToEastNorth) {
  TempDir dir;
  const double alpha = 30.0 * pi / 180.0;
  {
    LonLatSpec s;
    s.lon = range(10.0, 0.2, 11);
    s.lat = range(60.0, 0.1, 11);
    s.u_name = "u";
    s.v_name = "v";
    s.u_standard = "x_sea_water_velocity";
    s.v_standard = "y_sea_water_velocity";
    s.angle = true;
    s.angle_value = alpha;
    write_lonlat(dir.file("angle.nc"), s, [](double, double, double, std::size_t) { return 0.4; },
                 [](double, double, double, std::size_t) { return 0.1; });
    const LocalFrame frame(11.0, 60.5);
    const auto field = auvplan::field::load_netcdf_field(
        synthetic_config({dir.file("angle.nc")}, &frame, {-20e3, 20e3, -20e3, 20e3}));
    // east = 0.4 cos 30 - 0.1 sin 30, north = 0.4 sin 30 + 0.1 cos 30
    const Vec2 en{0.4 * std::cos(alpha) - 0.1 * std::sin(alpha), 0.4 * std::sin(alpha) + 0.1 * std::cos(alpha)};
    const auto p = field->node_profile(0, 5, 5);
    ASSERT_TRUE(p.wet);
    EXPECT_NEAR(p.east_north[0].x, en.x, 1e-14);
    EXPECT_NEAR(p.east_north[0].y, en.y, 1e-14);
    const Vec2 f = field->velocity(p.position.x, p.position.y, 5.0, 100.0);
    const Vec2 expect = frame.east_north_to_frame(p.geo, en);
    EXPECT_NEAR(f.x, expect.x, 1e-14);
    EXPECT_NEAR(f.y, expect.y, 1e-14);
  }
  {
    // A grid rotated by alpha, 2-D lon/lat, no angle variable: grid x points alpha north of east.
    LonLatSpec s;
    s.two_d = true;
    s.lat = range(0.0, 1.0, 15);  // only its size is used
    const std::size_t nx = 17;
    const double lat0 = 62.0, lon0 = 5.0, step = 2000.0;  // m
    const double m_per_deg = 111195.0;
    for (std::size_t j = 0; j < s.lat.size(); ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const double a = (static_cast<double>(i) - 8.0) * step;
        const double b = (static_cast<double>(j) - 7.0) * step;
        const double east = a * std::cos(alpha) - b * std::sin(alpha);
        const double north = a * std::sin(alpha) + b * std::cos(alpha);
        s.lat2.push_back(lat0 + north / m_per_deg);
        s.lon2.push_back(lon0 + east / (m_per_deg * std::cos(lat0 * pi / 180.0)));
      }
    }
    s.u_name = "u";
    s.v_name = "v";
    s.u_standard = "x_sea_water_velocity";
    s.v_standard = "y_sea_water_velocity";
    write_lonlat(dir.file("rotated.nc"), s, [](double, double, double, std::size_t) { return 0.5; },
                 [](double, double, double, std::size_t) { return 0.0; });
    const LocalFrame frame(lon0, lat0);
    const auto field = auvplan::field::load_netcdf_field(
        synthetic_config({dir.file("rotated.nc")}, &frame, {-5e3, 5e3, -5e3, 5e3}));
    EXPECT_NE(field->info().grid_type.find("curvilinear"), std::string::npos);
    const auto p = field->node_profile(0, 8, 7);
    ASSERT_TRUE(p.wet);
    EXPECT_NEAR(p.grid_angle, alpha, 2e-4);  // the lon/lat above are a local approximation
    EXPECT_NEAR(p.east_north[0].x, 0.5 * std::cos(alpha), 1e-4);
    EXPECT_NEAR(p.east_north[0].y, 0.5 * std::sin(alpha), 1e-4);
  }
}

// The same field with longitudes in 0..360 and in -180..180 (a regional grid
// west of Greenwich, and a global grid around the Greenwich seam).
TEST(NetcdfSynthetic, Longitudes0To360AndPlusMinus180GiveTheSameField) {
  TempDir dir;
  const auto fu = [](double lo, double la, double z, std::size_t r) {
    const double l = std::remainder(lo, 360.0);
    return 0.2 * std::sin(0.5 * l) + 0.01 * (la - 50.0) - 0.001 * z + 0.01 * static_cast<double>(r);
  };
  const auto fv = [](double lo, double la, double, std::size_t) {
    return 0.1 * std::cos(0.3 * std::remainder(lo, 360.0)) * std::sin(la);
  };
  const LocalFrame frame(-6.0, 50.0);
  LonLatSpec a;
  a.lon = range(-12.0, 0.5, 25);  // -12 .. 0
  a.lat = range(47.0, 0.5, 13);
  LonLatSpec b = a;
  for (double& l : b.lon) l += 360.0;  // 348 .. 360
  write_lonlat(dir.file("pm180.nc"), a, fu, fv);
  write_lonlat(dir.file("0to360.nc"), b, fu, fv);
  const Region region{-150e3, 150e3, -150e3, 150e3};
  const auto fa = auvplan::field::load_netcdf_field(synthetic_config({dir.file("pm180.nc")}, &frame, region));
  const auto fb = auvplan::field::load_netcdf_field(synthetic_config({dir.file("0to360.nc")}, &frame, region));
  // Global grids, 2.5 degrees, around the seam at Greenwich (mission at 1 E).
  LonLatSpec g1;
  g1.lon = range(0.0, 2.5, 144);  // 0 .. 357.5
  g1.lat = range(40.0, 2.5, 9);
  LonLatSpec g2 = g1;
  g2.lon = range(-180.0, 2.5, 144);  // -180 .. 177.5
  write_lonlat(dir.file("global360.nc"), g1, fu, fv);
  write_lonlat(dir.file("global180.nc"), g2, fu, fv);
  const LocalFrame frame_g(1.0, 50.0);
  const Region region_g{-400e3, 400e3, -400e3, 400e3};
  const auto fg1 = auvplan::field::load_netcdf_field(synthetic_config({dir.file("global360.nc")}, &frame_g, region_g));
  const auto fg2 = auvplan::field::load_netcdf_field(synthetic_config({dir.file("global180.nc")}, &frame_g, region_g));
  EXPECT_NE(fg1->info().grid_type.find("global"), std::string::npos);
  EXPECT_NE(fg1->info().x_roll, 0u);  // the seam at 0/360 is inside the region: rolled away
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-150e3, 150e3);
  std::uniform_real_distribution<double> xyg(-400e3, 400e3);
  for (int n = 0; n < 2000; ++n) {
    const double x = xy(rng), y = xy(rng);
    const Vec2 va = fa->band_mean(x, y, 0.0, 30.0, 3000.0);
    const Vec2 vb = fb->band_mean(x, y, 0.0, 30.0, 3000.0);
    ASSERT_TRUE(std::isfinite(va.x));
    EXPECT_NEAR(va.x, vb.x, 1e-12);
    EXPECT_NEAR(va.y, vb.y, 1e-12);
    const double xg = xyg(rng), yg = xyg(rng);
    const Vec2 g1v = fg1->band_mean(xg, yg, 5.0, 20.0, 100.0);
    const Vec2 g2v = fg2->band_mean(xg, yg, 5.0, 20.0, 100.0);
    ASSERT_TRUE(std::isfinite(g1v.x)) << xg << " " << yg;
    EXPECT_NEAR(g1v.x, g2v.x, 1e-12);
    EXPECT_NEAR(g1v.y, g2v.y, 1e-12);
  }
  // Exactly on 0 E, at a node.
  const Vec2 p0 = frame_g.to_frame({0.0, 50.0});
  const Vec2 v0 = fg1->velocity(p0.x, p0.y, 0.0, 0.0);
  const Vec2 expect0 = frame_g.east_north_to_frame({0.0, 50.0}, {fu(0.0, 50.0, 0.0, 0), fv(0.0, 50.0, 0.0, 0)});
  EXPECT_NEAR(v0.x, expect0.x, 1e-12);
  EXPECT_NEAR(v0.y, expect0.y, 1e-12);
}


// Depth given as heights (positive="up", or negative values without a
// positive attribute) is flipped to depth; the three files give one field.
TEST(NetcdfSynthetic, DepthPositiveUpOrNegativeIsFlipped) {
  TempDir dir;
  const auto fu = [](double lo, double, double z, std::size_t r) { return 0.1 * lo - 0.002 * std::abs(z) + 0.01 * static_cast<double>(r); };
  const auto fv = [](double, double la, double z, std::size_t) { return 0.01 * la + 0.001 * std::abs(z); };
  LonLatSpec down;
  down.lon = range(4.0, 0.25, 9);
  down.lat = range(60.0, 0.125, 9);
  LonLatSpec up = down;
  up.depth = {0.0, -10.0, -50.0};
  up.depth_positive = "up";
  LonLatSpec negative = up;
  negative.depth_positive = "";
  write_lonlat(dir.file("down.nc"), down, fu, fv);
  write_lonlat(dir.file("up.nc"), up, fu, fv);
  write_lonlat(dir.file("negative.nc"), negative, fu, fv);
  const LocalFrame frame(5.0, 60.5);
  const Region region{-30e3, 30e3, -30e3, 30e3};
  const auto a = auvplan::field::load_netcdf_field(synthetic_config({dir.file("down.nc")}, &frame, region));
  const auto b = auvplan::field::load_netcdf_field(synthetic_config({dir.file("up.nc")}, &frame, region));
  const auto c = auvplan::field::load_netcdf_field(synthetic_config({dir.file("negative.nc")}, &frame, region));
  EXPECT_NE(auvplan::field::describe_netcdf({dir.file("up.nc")}).vertical.find("positive=up"), std::string::npos);
  EXPECT_NE(auvplan::field::describe_netcdf({dir.file("negative.nc")}).vertical.find("flipped"), std::string::npos);
  for (double z : {0.0, 5.0, 10.0, 30.0, 80.0}) {
    const Vec2 va = a->velocity(1000.0, -2000.0, z, 1000.0);
    const Vec2 vb = b->velocity(1000.0, -2000.0, z, 1000.0);
    const Vec2 vc = c->velocity(1000.0, -2000.0, z, 1000.0);
    ASSERT_TRUE(std::isfinite(va.x));
    EXPECT_EQ(va, vb);
    EXPECT_EQ(va, vc);
  }
  EXPECT_EQ(b->depth_range().bottom, 50.0);
}

// Explicit names override the CF search and are reported as such; a file
// without a time axis, or with a single record, is a steady field.
TEST(NetcdfSynthetic, OverridesAndSteadyFiles) {
  TempDir dir;
  LonLatSpec s;
  s.lon = range(4.0, 0.25, 9);
  s.lat = range(60.0, 0.125, 9);
  s.u_name = "cur_e";
  s.v_name = "cur_n";
  s.u_standard = "";
  s.v_standard = "";
  s.no_time = true;
  write_lonlat(dir.file("plain.nc"), s, [](double, double, double, std::size_t) { return 0.25; },
               [](double, double, double, std::size_t) { return -0.125; });
  const LocalFrame frame(5.0, 60.5);
  NetcdfFieldConfig c = synthetic_config({dir.file("plain.nc")}, &frame, {-20e3, 20e3, -20e3, 20e3});
  expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); }, {"plain.nc", "variable 'u'"});
  c.variables = {{"u", "cur_e"}, {"v", "cur_n"}};
  const auto f = auvplan::field::load_netcdf_field(c);
  EXPECT_EQ(f->info().variables.at("u"), "cur_e (override)");
  EXPECT_TRUE(f->info().steady);
  for (double t : {-1e9, 0.0, 1e9}) {
    const Vec2 v = f->band_mean(0.0, 0.0, 0.0, 20.0, t);
    const Vec2 expect = frame.east_north_to_frame(frame.to_geo({0.0, 0.0}), {0.25, -0.125});
    EXPECT_NEAR(v.x, expect.x, 1e-12);
    EXPECT_NEAR(v.y, expect.y, 1e-12);
  }
  const auto d = auvplan::field::describe_netcdf({dir.file("plain.nc")}, c.variables);
  EXPECT_NE(d.text.find("steady"), std::string::npos);
  EXPECT_EQ(d.records, 0u);
}

// A classic ROMS C-grid (xi_u = xi_rho - 1, eta_v = eta_rho - 1), Vtransform 1,
// masked faces, `angle`: node values and depths against hand computation.
TEST(NetcdfSynthetic, ClassicRomsStaggeringAndVtransform1) {
  TempDir dir;
  const std::string path = dir.file("roms.nc");
  constexpr std::size_t nx = 7, ny = 6, nz = 3, nt = 2;
  const std::vector<double> s_rho{-5.0 / 6.0, -0.5, -1.0 / 6.0};
  const std::vector<double> Cs_r{-0.7, -0.3, -0.05};
  const double hc = 5.0;
  const double angle = 0.2;
  std::vector<double> mask_rho(ny * nx, 1.0);
  mask_rho[3 * nx + 4] = 0.0;  // a land node
  mask_rho[1 * nx + 2] = 0.0;
  const auto h_at = [](std::size_t j, std::size_t i) { return 20.0 + 5.0 * static_cast<double>(i) + 3.0 * static_cast<double>(j); };
  const auto zeta_at = [](std::size_t r, std::size_t, std::size_t i) { return 0.1 * static_cast<double>(r) + 0.01 * static_cast<double>(i); };
  const auto u_at = [](std::size_t r, std::size_t k, std::size_t j, std::size_t i) {
    return 0.1 + 0.01 * static_cast<double>(i) - 0.02 * static_cast<double>(j) + 0.03 * static_cast<double>(k) + 0.05 * static_cast<double>(r);
  };
  const auto v_at = [](std::size_t r, std::size_t k, std::size_t j, std::size_t i) {
    return -0.2 + 0.02 * static_cast<double>(i) + 0.01 * static_cast<double>(j) - 0.01 * static_cast<double>(k) + 0.02 * static_cast<double>(r);
  };
  std::vector<double> mask_u(ny * (nx - 1)), mask_v((ny - 1) * nx);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) mask_u[j * (nx - 1) + i] = mask_rho[j * nx + i] * mask_rho[j * nx + i + 1];
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) mask_v[j * nx + i] = mask_rho[j * nx + i] * mask_rho[(j + 1) * nx + i];
  {
    NcOut o(path);
    o.dim("ocean_time", nt);
    o.dim("s_rho", nz);
    o.dim("eta_rho", ny);
    o.dim("xi_rho", nx);
    o.dim("eta_u", ny);
    o.dim("xi_u", nx - 1);
    o.dim("eta_v", ny - 1);
    o.dim("xi_v", nx);
    o.var("ocean_time", NC_DOUBLE, {"ocean_time"});
    o.att("ocean_time", "units", "seconds since 1970-01-01 00:00:00");
    o.var("s_rho", NC_DOUBLE, {"s_rho"});
    o.att("s_rho", "standard_name", "ocean_s_coordinate_g1");
    o.att("s_rho", "positive", "up");
    o.var("Cs_r", NC_DOUBLE, {"s_rho"});
    o.var("hc", NC_DOUBLE, {});
    o.var("Vtransform", NC_INT, {});
    for (const char* name : {"lon_rho", "lat_rho", "angle", "h", "mask_rho"}) o.var(name, NC_DOUBLE, {"eta_rho", "xi_rho"});
    o.att("lon_rho", "standard_name", "longitude");
    o.att("lat_rho", "standard_name", "latitude");
    o.var("mask_u", NC_DOUBLE, {"eta_u", "xi_u"});
    o.var("mask_v", NC_DOUBLE, {"eta_v", "xi_v"});
    o.var("zeta", NC_DOUBLE, {"ocean_time", "eta_rho", "xi_rho"});
    o.var("u", NC_DOUBLE, {"ocean_time", "s_rho", "eta_u", "xi_u"});
    o.var("v", NC_DOUBLE, {"ocean_time", "s_rho", "eta_v", "xi_v"});
    o.enddef();
    o.put("ocean_time", {1e9, 1e9 + 3600.0});
    o.put("s_rho", s_rho);
    o.put("Cs_r", Cs_r);
    o.put("hc", {hc});
    std::vector<double> lon(ny * nx), lat(ny * nx), h(ny * nx), zeta(nt * ny * nx);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        lon[j * nx + i] = 5.0 + 0.04 * static_cast<double>(i);
        lat[j * nx + i] = 60.0 + 0.02 * static_cast<double>(j);
        h[j * nx + i] = h_at(j, i);
        for (std::size_t r = 0; r < nt; ++r) zeta[(r * ny + j) * nx + i] = zeta_at(r, j, i);
      }
    o.put("lon_rho", lon);
    o.put("lat_rho", lat);
    o.put("angle", std::vector<double>(ny * nx, angle));
    o.put("h", h);
    o.put("mask_rho", mask_rho);
    o.put("mask_u", mask_u);
    o.put("mask_v", mask_v);
    o.put("zeta", zeta);
    std::vector<double> u(nt * nz * ny * (nx - 1)), v(nt * nz * (ny - 1) * nx);
    for (std::size_t r = 0; r < nt; ++r)
      for (std::size_t k = 0; k < nz; ++k) {
        for (std::size_t j = 0; j < ny; ++j)
          for (std::size_t i = 0; i + 1 < nx; ++i)  // land faces hold junk: the mask must win
            u[((r * nz + k) * ny + j) * (nx - 1) + i] = mask_u[j * (nx - 1) + i] > 0.5 ? u_at(r, k, j, i) : 7.0;
        for (std::size_t j = 0; j + 1 < ny; ++j)
          for (std::size_t i = 0; i < nx; ++i)
            v[((r * nz + k) * (ny - 1) + j) * nx + i] = mask_v[j * nx + i] > 0.5 ? v_at(r, k, j, i) : 7.0;
      }
    o.put("u", u);
    o.put("v", v);
    o.close();
    int nc = 0;
    nc_check(nc_open(path.c_str(), NC_WRITE, &nc), "reopen");
    int vt = 0;
    nc_inq_varid(nc, "Vtransform", &vt);
    const int one = 1;
    nc_check(nc_put_var_int(nc, vt, &one), "Vtransform");
    nc_close(nc);
  }
  const LocalFrame frame(5.12, 60.05);
  NetcdfFieldConfig c;
  c.files = {path};
  c.frame = &frame;
  c.region = {-20e3, 20e3, -20e3, 20e3};
  c.time_origin_epoch = 1e9;
  c.time_begin_epoch = 1e9;
  c.time_end_epoch = 1e9 + 3600.0;
  const auto field = auvplan::field::load_netcdf_field(c);
  EXPECT_NE(field->info().c_grid.find("xi_u = 6, xi_rho = 7"), std::string::npos) << field->info().c_grid;
  EXPECT_EQ(field->info().variables.at("Vtransform"), "Vtransform (variable)");
  std::size_t wet = 0;
  for (std::size_t r = 0; r < nt; ++r) {
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const auto p = field->node_profile(r, i, j);
        const bool expect_wet = mask_rho[j * nx + i] > 0.5 && i >= 1 && i + 1 < nx && j >= 1 && j + 1 < ny;
        ASSERT_EQ(p.wet, expect_wet) << i << " " << j;
        if (!expect_wet) continue;
        ++wet;
        ASSERT_EQ(p.depth.size(), nz);
        const auto fu = [&](std::size_t k, std::size_t ii) { return mask_u[j * (nx - 1) + ii] > 0.5 ? u_at(r, k, j, ii) : 0.0; };
        const auto fv = [&](std::size_t k, std::size_t jj) { return mask_v[jj * nx + i] > 0.5 ? v_at(r, k, jj, i) : 0.0; };
        for (std::size_t q = 0; q < nz; ++q) {
          const std::size_t k = nz - 1 - q;
          const Vec2 en = rotate({0.5 * (fu(k, i - 1) + fu(k, i)), 0.5 * (fv(k, j - 1) + fv(k, j))}, angle);
          EXPECT_NEAR(p.east_north[q].x, en.x, 1e-13);
          EXPECT_NEAR(p.east_north[q].y, en.y, 1e-13);
          // Vtransform 1 by hand: z0 = hc s + (h - hc) C, z = z0 + zeta (1 + z0 / h), depth = -z.
          const double hh = h_at(j, i);
          const double z0 = hc * s_rho[k] + (hh - hc) * Cs_r[k];
          const double z = z0 + zeta_at(r, j, i) * (1.0 + z0 / hh);
          EXPECT_NEAR(p.depth[q], -z, 1e-12);
        }
      }
    }
  }
  EXPECT_EQ(wet, nt * 18u);  // the 5 x 4 interior nodes (both faces in the file) minus the 2 land nodes
}

// ============================== round trip: the meandering jet ==============================

namespace {

struct JetFile {
  std::vector<double> x, y, depth, time;
};

// The paper's meandering jet with its surface layer on projected X/Y axes (m),
// z-levels and times in seconds since 2000-01-01.
JetFile write_jet(const std::string& path, const auvplan::field::MeanderingJetField& jet, double h, double dt,
                  std::size_t records, bool packed = false) {
  JetFile f;
  f.x = range(0.0, h, static_cast<std::size_t>(std::lround(6.0 / h)) + 1);
  f.y = range(-3.0, h, static_cast<std::size_t>(std::lround(6.0 / h)) + 1);
  f.depth = {0.0, 7.5, 15.0, 50.0, 200.0};  // 15 m = z_surface: the layer is piecewise linear between levels
  f.time = range(0.0, dt, records);
  NcOut o(path);
  o.dim("time", NC_UNLIMITED);
  o.dim("depth", f.depth.size());
  o.dim("Y", f.y.size());
  o.dim("X", f.x.size());
  o.var("X", NC_DOUBLE, {"X"});
  o.att("X", "standard_name", "projection_x_coordinate");
  o.att("X", "units", "m");
  o.att("X", "axis", "X");
  o.var("Y", NC_DOUBLE, {"Y"});
  o.att("Y", "standard_name", "projection_y_coordinate");
  o.att("Y", "units", "m");
  o.att("Y", "axis", "Y");
  o.var("depth", NC_DOUBLE, {"depth"});
  o.att("depth", "units", "m");
  o.att("depth", "positive", "down");
  o.att("depth", "standard_name", "depth");
  o.var("time", NC_DOUBLE, {"time"});
  o.att("time", "units", "seconds since 2000-01-01 00:00:00");
  o.att("time", "axis", "T");
  const nc_type type = packed ? NC_SHORT : NC_DOUBLE;
  for (const char* name : {"water_u", "water_v"}) {
    o.var(name, type, {"time", "depth", "Y", "X"});
    o.att(name, "units", "m/s");
    if (packed) {
      o.att(name, "scale_factor", 1e-4);
      o.att(name, "add_offset", 0.5);
      o.att(name, "_FillValue", -32767.0, NC_SHORT);
    }
  }
  o.att("water_u", "standard_name", "eastward_sea_water_velocity");
  o.att("water_v", "standard_name", "northward_sea_water_velocity");
  o.enddef();
  o.put("X", f.x);
  o.put("Y", f.y);
  o.put("depth", f.depth);
  const std::size_t nxy = f.x.size() * f.y.size();
  std::vector<double> u(records * f.depth.size() * nxy);
  std::vector<double> v(u.size());
  std::size_t q = 0;
  for (double t : f.time)
    for (double z : f.depth)
      for (double yy : f.y)
        for (double xx : f.x) {
          const Vec2 w = jet.velocity(xx, yy, z, t);
          u[q] = w.x;
          v[q++] = w.y;
        }
  int id = 0;
  (void)id;
  std::vector<double> tv = f.time;
  {
    // time is unlimited: write with put_vara.
    o.close();
    int nc = 0;
    nc_check(nc_open(path.c_str(), NC_WRITE, &nc), "reopen");
    int vt = 0, vu = 0, vv = 0;
    nc_inq_varid(nc, "time", &vt);
    nc_inq_varid(nc, "water_u", &vu);
    nc_inq_varid(nc, "water_v", &vv);
    const std::size_t start1[1] = {0};
    const std::size_t count1[1] = {records};
    nc_check(nc_put_vara_double(nc, vt, start1, count1, tv.data()), "time");
    const std::size_t start[4] = {0, 0, 0, 0};
    const std::size_t count[4] = {records, f.depth.size(), f.y.size(), f.x.size()};
    if (packed) {
      std::vector<short> su(u.size()), sv(v.size());
      for (std::size_t i = 0; i < u.size(); ++i) {
        su[i] = static_cast<short>(std::lround((u[i] - 0.5) / 1e-4));
        sv[i] = static_cast<short>(std::lround((v[i] - 0.5) / 1e-4));
      }
      nc_check(nc_put_vara_short(nc, vu, start, count, su.data()), "u");
      nc_check(nc_put_vara_short(nc, vv, start, count, sv.data()), "v");
    } else {
      nc_check(nc_put_vara_double(nc, vu, start, count, u.data()), "u");
      nc_check(nc_put_vara_double(nc, vv, start, count, v.data()), "v");
    }
    nc_close(nc);
  }
  return f;
}

const auvplan::field::MeanderingJetField& jet_field() {
  static const auto base = [] {
    auvplan::CurrentConfig config;
    config.model = "meandering_jet";
    return auvplan::make_field(config);
  }();
  return dynamic_cast<const auvplan::field::MeanderingJetField&>(*base);
}

}  // namespace

// Bilinear (x, y) x linear (t) x piecewise-linear (z) interpolation of f has
// error <= hx^2/8 max|f_xx| + hy^2/8 max|f_yy| + dt^2/8 max|f_tt| + (vertical,
// zero here: the surface layer is linear between the levels and zero below
// 15 m); averaging over a band keeps the bound. See docs/netcdf.md.
TEST(NetcdfRoundTrip, MeanderingJetBandMeansWithinTheInterpolationBound) {
  TempDir dir;
  const auto& jet = jet_field();
  const double h = 0.1;
  const double dt = 0.25;
  write_jet(dir.file("jet.nc"), jet, h, dt, 21);
  NetcdfFieldConfig c;
  c.files = {dir.file("jet.nc")};
  c.frame = nullptr;
  c.region = {0.5, 5.5, -2.5, 2.5};
  c.time_origin_epoch = 946684800.0;
  c.time_begin_epoch = 946684800.0 + 0.5;
  c.time_end_epoch = 946684800.0 + 4.5;
  const auto field = auvplan::field::load_netcdf_field(c);
  EXPECT_EQ(field->info().record_epochs.size(), 17u);  // 0.5 .. 4.5 every 0.25
  EXPECT_NE(field->info().grid_type.find("projected X/Y axes (m)"), std::string::npos);

  // max |second derivatives| of each component over the region and times,
  // sampled with central differences, 20 % safety for the sampling.
  double mxx[2] = {0, 0}, myy[2] = {0, 0}, mtt[2] = {0, 0};
  const double e = 1e-3;
  for (double t = 0.5; t <= 4.5 + 1e-9; t += 0.125) {
    for (double x = 0.4; x <= 5.6; x += 0.025) {
      for (double y = -2.6; y <= 2.6; y += 0.025) {
        const Vec2 f0 = jet.jet_velocity(x, y, t);
        const Vec2 fxx = (1.0 / (e * e)) * (jet.jet_velocity(x + e, y, t) + jet.jet_velocity(x - e, y, t) - 2.0 * f0);
        const Vec2 fyy = (1.0 / (e * e)) * (jet.jet_velocity(x, y + e, t) + jet.jet_velocity(x, y - e, t) - 2.0 * f0);
        const Vec2 ftt = (1.0 / (e * e)) * (jet.jet_velocity(x, y, t + e) + jet.jet_velocity(x, y, t - e) - 2.0 * f0);
        mxx[0] = std::max(mxx[0], std::abs(fxx.x));
        mxx[1] = std::max(mxx[1], std::abs(fxx.y));
        myy[0] = std::max(myy[0], std::abs(fyy.x));
        myy[1] = std::max(myy[1], std::abs(fyy.y));
        mtt[0] = std::max(mtt[0], std::abs(ftt.x));
        mtt[1] = std::max(mtt[1], std::abs(ftt.y));
      }
    }
  }
  const auto& p = jet.parameters();
  const double wind_tt = std::abs(p.W0) * (p.d * p.omega) * (p.d * p.omega);  // |W''| <= W0 (d omega)^2, weight <= 1
  const double bound_u = 1.2 * (h * h / 8.0 * (mxx[0] + myy[0]) + dt * dt / 8.0 * mtt[0]) + dt * dt / 8.0 * wind_tt;
  const double bound_v = 1.2 * (h * h / 8.0 * (mxx[1] + myy[1]) + dt * dt / 8.0 * mtt[1]);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.5, 5.5), uy(-2.5, 2.5), ut(0.5, 4.5), uz(0.0, 60.0);
  double worst_u = 0.0, worst_v = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double x = ux(rng), y = uy(rng), t = ut(rng);
    double a = uz(rng), b = uz(rng);
    if (a > b) std::swap(a, b);
    if (n % 4 == 0) b = a;  // point values too
    const Vec2 got = field->band_mean(x, y, a, b, t);
    const Vec2 want = jet.band_mean(x, y, a, b, t);
    worst_u = std::max(worst_u, std::abs(got.x - want.x));
    worst_v = std::max(worst_v, std::abs(got.y - want.y));
    ASSERT_LE(std::abs(got.x - want.x), bound_u) << x << " " << y << " " << a << " " << b << " " << t;
    ASSERT_LE(std::abs(got.y - want.y), bound_v) << x << " " << y << " " << a << " " << b << " " << t;
  }
  std::printf("jet round trip: worst |error| u %.2e (bound %.2e), v %.2e (bound %.2e)\n", worst_u, bound_u, worst_v,
              bound_v);
  EXPECT_GT(worst_u, 0.05 * bound_u);  // the bound is not vacuous
  // At the nodes and records, exact (the vertical interpolant is exact).
  const Vec2 node = field->band_mean(2.0, 1.0, 3.0, 40.0, 1.0);
  const Vec2 want = jet.band_mean(2.0, 1.0, 3.0, 40.0, 1.0);
  EXPECT_NEAR(node.x, want.x, 1e-12);
  EXPECT_NEAR(node.y, want.y, 1e-12);
  EXPECT_TRUE(std::isnan(field->band_mean(7.0, 0.0, 0.0, 10.0, 1.0).x));  // outside the file
  EXPECT_FALSE(field->is_water(7.0, 0.0));
  EXPECT_TRUE(field->is_water(3.0, 0.0));
  EXPECT_EQ(field->depth_range().bottom, 200.0);
  EXPECT_EQ(field->water_depth(3.0, 0.0), 200.0);  // no h: the deepest level
  EXPECT_EQ(field->model_name(), "netcdf");
  EXPECT_NEAR(field->land_sampling_step(), 0.025, 1e-12);  // a quarter of h = 0.1
}

// Packed shorts (scale_factor, add_offset, _FillValue) unpack to the values.
TEST(NetcdfRoundTrip, PackedShortsUnpack) {
  TempDir dir;
  const auto& jet = jet_field();
  write_jet(dir.file("packed.nc"), jet, 0.25, 0.5, 3, true);
  NetcdfFieldConfig c;
  c.files = {dir.file("packed.nc")};
  c.region = {1.0, 5.0, -2.0, 2.0};
  c.time_origin_epoch = 946684800.0;
  c.time_begin_epoch = 946684800.0;
  c.time_end_epoch = 946684800.0 + 1.0;
  const auto field = auvplan::field::load_netcdf_field(c);
  const Vec2 got = field->velocity(2.0, 1.0, 7.5, 0.5);
  const Vec2 want = jet.velocity(2.0, 1.0, 7.5, 0.5);
  EXPECT_NEAR(got.x, want.x, 0.6e-4);  // half a packing step
  EXPECT_NEAR(got.y, want.y, 0.6e-4);
}

// ============================== multi-file ==============================

TEST(NetcdfMultiFile, SplitForecastEqualsTheJoinedFile) {
  TempDir dir;
  const auto& jet = jet_field();
  const std::size_t records = 4;
  const JetFile jf = write_jet(dir.file("joined.nc"), jet, 0.25, 0.5, records);
  // One record per file, copied from the joined file with the NetCDF-C API.
  std::vector<std::string> parts;
  {
    NcIn in(dir.file("joined.nc"));
    const std::size_t n = jf.depth.size() * jf.y.size() * jf.x.size();
    for (std::size_t r = 0; r < records; ++r) {
      const std::string path = dir.file("day" + std::to_string(r) + ".nc");
      parts.push_back(path);
      NcOut o(path);
      o.dim("time", 1);
      o.dim("depth", jf.depth.size());
      o.dim("Y", jf.y.size());
      o.dim("X", jf.x.size());
      o.var("X", NC_DOUBLE, {"X"});
      o.att("X", "standard_name", "projection_x_coordinate");
      o.att("X", "units", "m");
      o.var("Y", NC_DOUBLE, {"Y"});
      o.att("Y", "standard_name", "projection_y_coordinate");
      o.att("Y", "units", "m");
      o.var("depth", NC_DOUBLE, {"depth"});
      o.att("depth", "positive", "down");
      o.att("depth", "units", "m");
      o.var("time", NC_DOUBLE, {"time"});
      // Each day file with its own reference date: 2000-01-01 plus r hours, times in hours.
      o.att("time", "units", "hours since 2000-01-01 0" + std::to_string(r) + ":00:00");
      o.var("water_u", NC_DOUBLE, {"time", "depth", "Y", "X"});
      o.att("water_u", "standard_name", "eastward_sea_water_velocity");
      o.var("water_v", NC_DOUBLE, {"time", "depth", "Y", "X"});
      o.att("water_v", "standard_name", "northward_sea_water_velocity");
      o.enddef();
      o.put("X", jf.x);
      o.put("Y", jf.y);
      o.put("depth", jf.depth);
      // joined time r*0.5 s = r hours + (r * 0.5 - 3600 r) s
      o.put("time", {(jf.time[r] - 3600.0 * static_cast<double>(r)) / 3600.0});
      for (const char* name : {"water_u", "water_v"}) {
        std::vector<double> buf(n);
        const std::size_t start[4] = {r, 0, 0, 0};
        const std::size_t count[4] = {1, jf.depth.size(), jf.y.size(), jf.x.size()};
        nc_check(nc_get_vara_double(in.id(), in.vid(name), start, count, buf.data()), "copy");
        o.put(name, buf);
      }
    }
  }
  NetcdfFieldConfig c;
  c.region = {1.0, 5.0, -2.0, 2.0};
  c.time_origin_epoch = 946684800.0;
  c.time_begin_epoch = 946684800.0;
  c.time_end_epoch = 946684800.0 + 1.5;
  c.files = {dir.file("joined.nc")};
  const auto joined = auvplan::field::load_netcdf_field(c);
  c.files = {parts[2], parts[0], parts[3], parts[1]};  // any order
  const auto split = auvplan::field::load_netcdf_field(c);
  ASSERT_EQ(split->info().files.size(), records);
  EXPECT_EQ(split->info().files.front(), parts[0]);  // sorted by time
  ASSERT_EQ(split->info().record_epochs, joined->info().record_epochs);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(1.0, 5.0), uy(-2.0, 2.0), ut(0.0, 1.5), uz(0.0, 100.0);
  for (int n = 0; n < 5000; ++n) {
    const double x = ux(rng), y = uy(rng), t = ut(rng), a = uz(rng), b = a + uz(rng);
    const Vec2 vj = joined->band_mean(x, y, a, b, t);
    const Vec2 vs = split->band_mean(x, y, a, b, t);
    ASSERT_TRUE(std::isfinite(vj.x));
    // Times are recomputed from other units and origins: equal up to rounding.
    EXPECT_NEAR(vj.x, vs.x, 1e-9);
    EXPECT_NEAR(vj.y, vs.y, 1e-9);
  }
  // A record given twice is rejected, naming the files and the time variable.
  c.files = {parts[0], parts[1], parts[1]};
  expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); }, {parts[1], "'time'", "twice"});
  c.files = {parts[0], dir.file("joined.nc")};
  expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); }, {parts[0], "joined.nc", "time"});
}

// ============================== bad files ==============================

TEST(NetcdfBadFiles, EachThrowsInputErrorNamingFileAndVariable) {
  TempDir dir;
  const LocalFrame frame(14.0, 67.35);
  const auto load = [&](const std::vector<std::string>& files) {
    NetcdfFieldConfig c = nordic_config(frame);
    c.files = files;
    (void)auvplan::field::load_netcdf_field(c);
  };
  // Not NetCDF.
  {
    const std::string path = dir.file("notes.nc");
    std::ofstream(path) << "this is a text file, not NetCDF\n";
    expect_input_error([&] { load({path}); }, {path, "not a readable NetCDF file"});
    expect_input_error([&] { load({dir.file("missing.nc")}); }, {"missing.nc", "no such file"});
  }
  // Truncated copies of the real files: classic (reads past the end would
  // silently give zeros) and netCDF-4/HDF5.
  {
    const auto cut = [&](const std::string& src, const std::string& dst, double fraction) {
      std::ifstream in(src, std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      bytes.resize(static_cast<std::size_t>(fraction * static_cast<double>(bytes.size())));
      std::ofstream(dst, std::ios::binary) << bytes;
    };
    cut(arctic, dir.file("arctic_cut.nc"), 0.6);
    const LocalFrame af(15.0, 73.0);
    NetcdfFieldConfig c = arctic_config(af);
    c.files = {dir.file("arctic_cut.nc")};
    expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); },
                       {dir.file("arctic_cut.nc"), "truncated", "variable '"});
    cut(nordic, dir.file("nordic_cut.nc"), 0.6);
    expect_input_error([&] { load({dir.file("nordic_cut.nc")}); }, {dir.file("nordic_cut.nc"), "truncated"});
  }
  // No velocity variables.
  {
    const std::string path = dir.file("temperature.nc");
    NcOut o(path);
    o.dim("lat", 3);
    o.dim("lon", 3);
    o.var("lat", NC_DOUBLE, {"lat"});
    o.var("lon", NC_DOUBLE, {"lon"});
    o.var("temp", NC_DOUBLE, {"lat", "lon"});
    o.att("temp", "standard_name", "sea_water_temperature");
    o.enddef();
    o.close();
    expect_input_error([&] { load({path}); }, {path, "variable 'u'", "velocity"});
  }
  // Time units that do not parse.
  {
    LonLatSpec s;
    s.lon = range(13.0, 0.5, 5);
    s.lat = range(67.0, 0.25, 5);
    s.time_units = "fortnights since the flood";
    const std::string path = dir.file("badtime.nc");
    write_lonlat(path, s, [](double, double, double, std::size_t) { return 0.1; },
                 [](double, double, double, std::size_t) { return 0.1; });
    expect_input_error([&] { load({path}); }, {path, "variable 'time'", "time units"});
  }
  // A variable override that names nothing.
  {
    NetcdfFieldConfig c = nordic_config(frame);
    c.variables = {{"u", "no_such_u"}};
    expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); }, {nordic, "no_such_u"});
  }
  // Mission region outside the file's footprint (500 km north).
  {
    NetcdfFieldConfig c = nordic_config(frame);
    c.region = {-50e3, 50e3, 450e3, 550e3};
    expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); },
                       {nordic, "lon_rho/lat_rho", "outside the file's footprint"});
  }
  // Mission start outside the forecast's time range.
  {
    NetcdfFieldConfig c = nordic_config(frame);
    c.time_begin_epoch = epoch("2016-01-15T00:00:00Z");
    c.time_end_epoch = epoch("2016-01-16T00:00:00Z");
    c.source = "mission.xml: <current>";
    expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); },
                       {"mission.xml: <current>", nordic, "'ocean_time' (time)", "2016-02-02T12:00:00Z"});
    c.time_begin_epoch = epoch("2016-02-05T00:00:00Z");
    expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); }, {nordic, "(time)", "outside"});
  }
  // A cartesian mission on a lon/lat-only file.
  {
    NetcdfFieldConfig c = nordic_config(frame);
    c.frame = nullptr;
    expect_input_error([&] { (void)auvplan::field::load_netcdf_field(c); }, {nordic, "variable 'x'"});
  }
}

// ============================== describe ==============================

TEST(NetcdfDescribe, ReportsVariablesGridTimeDepthLandAndSpeeds) {
  const auto n = auvplan::field::describe_netcdf({nordic});
  std::printf("%s\n", n.text.c_str());
  EXPECT_EQ(n.variables.at("u"), "u (name)");
  EXPECT_EQ(n.variables.at("mask"), "mask_rho (name (ROMS rho points))");
  EXPECT_NE(n.grid_type.find("curvilinear"), std::string::npos);
  EXPECT_NE(n.grid_type.find("C-grid"), std::string::npos);
  EXPECT_EQ(n.records, 3u);
  EXPECT_EQ(n.time_begin_epoch, epoch("2016-02-02T12:00:00Z"));
  EXPECT_EQ(n.time_end_epoch, epoch("2016-02-04T12:00:00Z"));
  EXPECT_EQ(n.levels.size(), 35u);
  EXPECT_NE(n.vertical.find("Vtransform 2"), std::string::npos);
  EXPECT_NEAR(n.lon_min, 12.3, 0.1);
  EXPECT_NEAR(n.lon_max, 15.7, 0.1);
  EXPECT_NEAR(n.lat_min, 66.7, 0.1);
  EXPECT_NEAR(n.lat_max, 68.0, 0.1);
  EXPECT_GT(n.land_fraction, 0.25);  // 28 % land plus the first row and column (no C-grid neighbour)
  EXPECT_LT(n.land_fraction, 0.40);
  EXPECT_GT(n.speed_max, 0.3);
  EXPECT_LT(n.speed_max, 1.0);
  EXPECT_LE(n.surface_speed_max, n.speed_max);
  EXPECT_LE(n.speed_min, n.speed_mean);
  EXPECT_NE(n.text.find("2016-02-02T12:00:00Z .. 2016-02-04T12:00:00Z"), std::string::npos);

  const auto a = auvplan::field::describe_netcdf({arctic});
  std::printf("%s\n", a.text.c_str());
  EXPECT_EQ(a.variables.at("u"), "u (standard_name x_sea_water_velocity)");
  EXPECT_EQ(a.variables.at("lon"), "longitude (standard_name longitude)");
  EXPECT_NE(a.grid_type.find("projected X/Y axes (km) with 2-D lon/lat"), std::string::npos);
  EXPECT_EQ(a.records, 5u);
  ASSERT_EQ(a.levels.size(), 17u);
  EXPECT_EQ(a.levels.back(), 3000.0);
  EXPECT_NEAR(a.lon_min, -10.7, 0.1);
  EXPECT_NEAR(a.lon_max, 52.2, 0.1);
  EXPECT_GT(a.land_fraction, 0.05);
  EXPECT_LT(a.land_fraction, 0.6);
  EXPECT_NE(a.text.find("computed from the neighbours' lon/lat"), std::string::npos);
}

// ============================== threads, cost, memory ==============================

namespace {

std::vector<std::array<double, 5>> water_samples(const NetcdfField& field, double half, double t0, double t1,
                                                 double zmax, std::size_t n) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> xy(-half, half), tt(t0, t1), zz(0.0, zmax);
  std::vector<std::array<double, 5>> out;
  while (out.size() < n) {
    const double x = xy(rng), y = xy(rng);
    if (!field.is_water(x, y)) continue;
    const double a = zz(rng);
    out.push_back({x, y, a, a + zz(rng), tt(rng)});
  }
  return out;
}

double ns_per_band_mean(const NetcdfField& field, const std::vector<std::array<double, 5>>& samples) {
  double sink = 0.0;
  const auto start = std::chrono::steady_clock::now();
  constexpr int repeats = 10;
  for (int rep = 0; rep < repeats; ++rep) {
    for (const auto& s : samples) {
      const Vec2 v = field.band_mean(s[0], s[1], s[2], s[3], s[4]);
      sink += v.x + v.y;
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(std::isfinite(sink));
  return ns / (repeats * static_cast<double>(samples.size()));
}

}  // namespace

TEST(NetcdfField, ConcurrentEvaluationIsConsistent) {
  const LocalFrame frame(14.0, 67.35);
  const auto field = auvplan::field::load_netcdf_field(nordic_config(frame));
  const auto samples = water_samples(*field, 70e3, 0.0, 2 * 86400.0, 300.0, 4000);
  std::vector<Vec2> serial;
  for (const auto& s : samples) serial.push_back(field->band_mean(s[0], s[1], s[2], s[3], s[4]));
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&] {
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const auto& s = samples[i];
        if (!(field->band_mean(s[0], s[1], s[2], s[3], s[4]) == serial[i])) ++mismatches;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(NetcdfField, EvaluationCostAndMemory) {
  const LocalFrame nf(14.0, 67.35);
  NetcdfFieldConfig nc = nordic_config(nf);
  nc.time_end_epoch = epoch("2016-02-03T06:00:00Z");  // an 18 h mission: 2 records
  const auto n = auvplan::field::load_netcdf_field(nc);
  EXPECT_EQ(n->info().record_epochs.size(), 2u);
  const LocalFrame af(15.0, 73.0);
  const auto a = auvplan::field::load_netcdf_field(arctic_config(af, 300e3));
  const auto ns_n = ns_per_band_mean(*n, water_samples(*n, 70e3, 0.0, 64800.0, 300.0, 20000));
  const auto ns_a = ns_per_band_mean(*a, water_samples(*a, 300e3, 43200.0, 129600.0, 1000.0, 20000));
  std::printf("band_mean: Nordic %.0f ns, Arctic %.0f ns per call\n", ns_n, ns_a);
  std::printf("memory: Nordic %zu bytes resident (%zu x %zu nodes, %zu records), peak during load ~%zu bytes\n",
              n->info().memory_bytes, n->info().ni, n->info().nj, n->info().record_epochs.size(),
              n->info().peak_load_bytes);
  std::printf("memory: Arctic %zu bytes resident (%zu x %zu nodes, %zu records), peak during load ~%zu bytes\n",
              a->info().memory_bytes, a->info().ni, a->info().nj, a->info().record_epochs.size(),
              a->info().peak_load_bytes);
  EXPECT_LT(ns_n, 20000.0);  // generous: a point evaluation costs about a microsecond
  EXPECT_LT(ns_a, 20000.0);
  // Resident memory: ~ records x nodes x levels x 40 bytes plus the grid.
  const auto expect_bytes = [](const auvplan::field::NetcdfFieldInfo& i) {
    return i.record_epochs.size() * i.ni * i.nj * i.levels * 40;
  };
  EXPECT_GT(n->info().memory_bytes, expect_bytes(n->info()));
  EXPECT_LT(n->info().memory_bytes, 2 * expect_bytes(n->info()) + 200000);
  EXPECT_LT(a->info().memory_bytes, 2 * expect_bytes(a->info()) + 200000);
  EXPECT_GE(a->info().peak_load_bytes, a->info().memory_bytes);
}

// The traverser's tabulated band means (per column, once per band) must give
// band_mean's values bit for bit, wherever the field is water, at any time.
TEST(NetcdfNordic, TabulatedBandMeansEqualBandMeanBitForBit) {
  const LocalFrame frame(14.0, 67.35);
  const auto field = auvplan::field::load_netcdf_field(nordic_config(frame));
  std::mt19937_64 rng(auvplan::testing::test_seed());
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed()));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0;
  for (const auto& [top, bottom] : std::vector<std::pair<double, double>>{{0.0, 200.0}, {13.3, 63.3}, {40.0, 90.0}}) {
    const std::vector<Vec2> table = field->column_band_means(top, bottom);
    ASSERT_EQ(table.size(), field->column_count());
    for (int i = 0; i < 3000; ++i) {
      const double x = -80e3 + 160e3 * unit(rng);
      const double y = -60e3 + 120e3 * unit(rng);
      const double t = 2 * 86400.0 * unit(rng);
      const Vec2 a = field->band_mean(x, y, top, bottom, t);
      const Vec2 b = field->band_mean_tabulated(x, y, t, table.data());
      if (std::isnan(a.x)) {
        EXPECT_TRUE(std::isnan(b.x));
        continue;
      }
      ++compared;
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_TRUE(field->column_band_means(10.0, 10.0).empty());  // a point: band_mean's own rule
}

// The traverser locates a point once for all profiles of an edge, trying the
// cell of the edge's start first, and keeps the column means of a clipped
// band: every way must give band_mean's values bit for bit.
TEST(NetcdfNordic, LocatedPointsGiveBandMeanBitForBit) {
  const LocalFrame frame(14.0, 67.35);
  const auto field = auvplan::field::load_netcdf_field(nordic_config(frame));
  std::mt19937_64 rng(auvplan::testing::test_seed());
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed()));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  using auvplan::field::NetcdfField;
  int compared = 0;
  int hinted_elsewhere = 0;
  for (const auto& [top, bottom] : std::vector<std::pair<double, double>>{{0.0, 200.0}, {13.3, 63.3}, {40.0, 40.0}}) {
    const std::vector<Vec2> table = field->column_band_means(top, bottom);
    NetcdfField::ColumnMemo memo;
    memo.reset();
    for (int i = 0; i < 3000; ++i) {
      // An edge start and a point up to 6 km from it (a few cells): the
      // start's cell is a hint that is right, wrong, or none at all.
      const double x0 = -80e3 + 160e3 * unit(rng);
      const double y0 = -60e3 + 120e3 * unit(rng);
      const double x = x0 + 12e3 * (unit(rng) - 0.5);
      const double y = y0 + 12e3 * (unit(rng) - 0.5);
      const double t = 2 * 86400.0 * unit(rng);
      const std::size_t hint = field->cell_of(x0, y0);
      if (hint != NetcdfField::no_cell && hint != field->cell_of(x, y)) ++hinted_elsewhere;
      const NetcdfField::Stencil plain = field->locate_point(x, y);
      const NetcdfField::Stencil hinted = field->locate_point(x, y, hint);
      ASSERT_EQ(plain.n, hinted.n);
      for (int k = 0; k < plain.n; ++k) {
        EXPECT_EQ(plain.node[k], hinted.node[k]);
        EXPECT_EQ(plain.weight[k], hinted.weight[k]);
      }
      const Vec2 a = field->band_mean(x, y, top, bottom, t);
      const Vec2 b = field->band_mean(hinted, top, bottom, t);
      const Vec2 c = field->band_mean(hinted, top, bottom, t, memo);
      if (std::isnan(a.x)) {
        EXPECT_EQ(hinted.n, 0);
        EXPECT_TRUE(std::isnan(b.x) && std::isnan(c.x));
        continue;
      }
      ++compared;
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.x, c.x);
      EXPECT_EQ(a.y, c.y);
      if (!table.empty()) {
        const Vec2 d = field->band_mean_tabulated(hinted, t, table.data());
        EXPECT_EQ(a.x, d.x);
        EXPECT_EQ(a.y, d.y);
      }
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(hinted_elsewhere, 100);  // the wrong-hint path was exercised
}
