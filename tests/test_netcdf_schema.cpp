// Tests of the NetCDF schema detection, one suite per convention step
// (src/field/netcdf/): velocity variables and dimension roles, CF lon/lat,
// projected x/y, time axis, z-levels, ROMS/CROCO C-grid and s-levels, and the
// grid fields. Each writes a small file with the NetCDF-C API and checks what
// its step found, and how. Then CROCO history files (time without a date and
// time_origin, a subset of s-levels, bands outside the levels), loaded and
// planned on.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "field/netcdf/detect.hpp"
#include "field/netcdf_field.hpp"
#include "field/netcdf_reader.hpp"
#include "netcdf_writer.hpp"
#include "test_support.hpp"

namespace {

using auvplan::InputError;
using auvplan::testing::NcFile;
using auvplan::testing::TempDir;
namespace nc = auvplan::field::nc;
namespace detect = auvplan::field::nc::detect;
using Attrs = std::vector<std::pair<std::string, std::string>>;

std::vector<double> range(double a, double step, std::size_t n) {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = a + step * static_cast<double>(i);
  return out;
}

// Expects an InputError whose message contains every one of `parts`.
template <class F>
void expect_input_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

// A rectilinear file: velocity `u_name`/`v_name` on (time, depth, lat, lon)
// with 1-D lon/lat axes; `extra` defines more (after the base), `fill` writes
// more data (after the base's).
struct Base {
  std::string u_name = "uo", v_name = "vo";
  Attrs u_attrs{{"standard_name", "eastward_sea_water_velocity"}};
  Attrs v_attrs{{"standard_name", "northward_sea_water_velocity"}};
  Attrs lon_attrs{{"units", "degrees_east"}};
  Attrs lat_attrs{{"units", "degrees_north"}};
  Attrs time_attrs{{"units", "hours since 2000-01-01 00:00:00"}};
  Attrs depth_attrs{{"units", "m"}, {"positive", "down"}};
  std::vector<double> lon = range(10.0, 0.5, 4), lat = range(60.0, 0.25, 3), depth{0.0, 10.0}, time{0.0, 6.0};
  std::function<void(NcFile&)> extra;
  std::function<void(NcFile&)> fill;
};

std::string write_base(const TempDir& dir, const Base& b, const std::string& name = "f.nc") {
  const std::string path = dir.file(name);
  NcFile o(path);
  o.dim("time", b.time.size());
  o.dim("depth", b.depth.size());
  o.dim("lat", b.lat.size());
  o.dim("lon", b.lon.size());
  o.var("time", {"time"}, b.time_attrs);
  o.var("depth", {"depth"}, b.depth_attrs);
  o.var("lat", {"lat"}, b.lat_attrs);
  o.var("lon", {"lon"}, b.lon_attrs);
  o.var(b.u_name, {"time", "depth", "lat", "lon"}, b.u_attrs);
  o.var(b.v_name, {"time", "depth", "lat", "lon"}, b.v_attrs);
  if (b.extra) b.extra(o);
  o.end_definitions();
  o.put("time", b.time);
  o.put("depth", b.depth);
  o.put("lat", b.lat);
  o.put("lon", b.lon);
  if (b.fill) b.fill(o);
  o.close();
  return path;
}

// Runs the steps of detect_schema up to the vertical coordinate (included
// when `vertical`), as detect_schema does.
struct Detected {
  nc::File file;
  detect::Overrides overrides;
  nc::Schema s;
  detect::Context c;
  Detected(const std::string& path, detect::Overrides o) : file(path), overrides(std::move(o)), c(file, overrides, s) {
    s.path = path;
  }
  Detected& grid() {
    detect::velocity_variables(c);
    detect::roms_c_grid_dims(c);
    detect::node_grid(c);
    return *this;
  }
  Detected& coordinates() {
    grid();
    detect::lonlat_coordinates(c);
    detect::projected_coordinates(c);
    detect::longitude_wrap(c);
    return *this;
  }
  Detected& vertical() {
    coordinates();
    detect::time_axis(c);
    if (s.z_dim.empty()) {
      detect::surface_level(c);
    } else {
      const nc::Var& z = detect::vertical_coordinate(c);
      if (!detect::roms_s_levels(c, z)) detect::z_levels(c, z);
    }
    return *this;
  }
};

}  // namespace

// ============================== util ==============================

TEST(SchemaUtil, FormulaTermsUnitsAndDimensions) {
  const auto terms = detect::parse_formula_terms("s: s_rho C: Cs_r eta: zeta depth: h depth_c: hc");
  ASSERT_EQ(terms.size(), 5u);
  EXPECT_EQ(terms.at("s"), "s_rho");
  EXPECT_EQ(terms.at("depth_c"), "hc");
  EXPECT_TRUE(detect::parse_formula_terms("no terms here").empty());
  EXPECT_EQ(detect::length_unit_metres(" km "), 1000.0);
  EXPECT_EQ(detect::length_unit_metres(""), 1.0);
  EXPECT_TRUE(std::isnan(detect::length_unit_metres("degrees")));
  EXPECT_EQ(detect::time_unit_seconds("Days"), 86400.0);
  EXPECT_EQ(detect::time_unit_seconds("second"), 1.0);
  EXPECT_TRUE(std::isnan(detect::time_unit_seconds("fortnights")));
  EXPECT_TRUE(detect::is_time_units("days since 1950-01-01"));
  EXPECT_FALSE(detect::is_time_units("second"));
  nc::Var v;
  v.dims = {"time", "eta", "xi"};
  v.shape = {1, 4, 5};
  EXPECT_TRUE(detect::on_dims(v, "eta", "xi"));  // time of length 1 does not count
  v.shape = {2, 4, 5};
  EXPECT_FALSE(detect::on_dims(v, "eta", "xi"));
}

// ============================== velocity ==============================

TEST(SchemaVelocity, StandardNamesWinOverPlainNamesAndSayTheOrientation) {
  TempDir dir;
  Base b;
  b.extra = [](NcFile& o) {
    o.var("u", {"time", "depth", "lat", "lon"});
    o.var("v", {"time", "depth", "lat", "lon"});
  };
  Detected d(write_base(dir, b), {});
  d.coordinates();
  detect::velocity_kind(d.c);
  EXPECT_EQ(d.s.u.name, "uo");
  EXPECT_EQ(d.s.u.how, "standard_name eastward_sea_water_velocity");
  EXPECT_EQ(d.s.v.name, "vo");
  EXPECT_EQ(d.s.t_dim, "time");
  EXPECT_EQ(d.s.z_dim, "depth");
  EXPECT_EQ(d.s.x_dim, "lon");
  EXPECT_EQ(d.s.y_dim, "lat");
  EXPECT_EQ(d.s.nx, 4u);
  EXPECT_EQ(d.s.ny, 3u);
  EXPECT_EQ(d.s.nz, 2u);
  EXPECT_EQ(d.s.nt, 2u);
  EXPECT_EQ(d.s.velocity_kind, nc::VelocityKind::east_north);
  // The plain names when asked for.
  Detected o(write_base(dir, b, "g.nc"), {{"u", "u"}, {"v", "v"}});
  o.grid();
  EXPECT_EQ(o.s.u.name, "u");
  EXPECT_EQ(o.s.u.how, "override");
}

TEST(SchemaVelocity, UnnamedDimensionsTakeTheCfOrder) {
  TempDir dir;
  const std::string path = dir.file("roles.nc");
  {
    NcFile o(path);
    o.dim("my_time", 2);
    o.dim("k", 3);
    o.dim("row", 4);
    o.dim("col", 5);
    o.var("u", {"my_time", "k", "row", "col"});
    o.var("v", {"my_time", "k", "row", "col"});
    o.end_definitions();
  }
  const nc::File f(path);
  const detect::Roles r = detect::velocity_roles(f, f.get("u"));
  EXPECT_EQ(r.t, "my_time");
  EXPECT_EQ(r.z, "k");
  EXPECT_EQ(r.y, "row");
  EXPECT_EQ(r.x, "col");
}

TEST(SchemaVelocity, MixedOrientationsAndMissingComponentsAreErrors) {
  TempDir dir;
  Base b;
  b.v_attrs = {{"standard_name", "sea_water_y_velocity"}};
  const std::string mixed = write_base(dir, b);
  expect_input_error([&] { Detected(mixed, {}).grid(); }, {mixed, "variable 'vo'", "grid-relative", "east/north"});
  Base c;
  c.v_name = "temperature";
  c.v_attrs = {};
  const std::string no_v = write_base(dir, c, "no_v.nc");
  expect_input_error([&] { Detected(no_v, {}).grid(); }, {no_v, "variable 'v'", "no current velocity"});
}

TEST(SchemaVelocity, PlainNamesAreEastNorthOnLonLatAndGridRelativeWithAnAngle) {
  TempDir dir;
  Base b;
  b.u_name = "u";
  b.v_name = "v";
  b.u_attrs = {};
  b.v_attrs = {};
  {
    Detected d(write_base(dir, b), {});
    d.coordinates();
    detect::grid_fields(d.c);
    detect::velocity_kind(d.c);
    EXPECT_EQ(d.s.velocity_kind, nc::VelocityKind::east_north);
    EXPECT_NE(d.s.velocity_kind_how.find("longitude/latitude grid"), std::string::npos);
  }
  b.extra = [](NcFile& o) { o.var("angle", {"lat", "lon"}, {{"units", "degrees"}}); };
  {
    Detected d(write_base(dir, b, "angle.nc"), {});
    d.coordinates();
    detect::grid_fields(d.c);
    detect::velocity_kind(d.c);
    EXPECT_EQ(d.s.velocity_kind, nc::VelocityKind::grid_relative);
    EXPECT_NE(d.s.velocity_kind_how.find("'angle'"), std::string::npos);
    EXPECT_DOUBLE_EQ(d.s.angle_to_rad, std::acos(-1.0) / 180.0);
  }
  {
    Detected d(write_base(dir, b, "angle.nc"), {{"velocity_kind", "east_north"}});
    d.coordinates();
    detect::grid_fields(d.c);
    detect::velocity_kind(d.c);
    EXPECT_EQ(d.s.velocity_kind, nc::VelocityKind::east_north);
    EXPECT_EQ(d.s.velocity_kind_how, "override");
  }
  {
    Detected d(write_base(dir, b, "angle.nc"), {{"velocity_kind", "sideways"}});
    d.coordinates();
    expect_input_error([&] { detect::velocity_kind(d.c); }, {"angle.nc", "velocity_kind='sideways'"});
  }
}

// ============================== CF lon/lat ==============================

TEST(SchemaCfLonLat, AxesByUnitsAndAGlobalLongitude) {
  TempDir dir;
  Base b;
  b.lon = range(0.0, 1.0, 360);
  Detected d(write_base(dir, b), {});
  d.coordinates();
  EXPECT_EQ(d.s.lonlat_rank, 1);
  EXPECT_EQ(d.s.lon.name, "lon");
  EXPECT_EQ(d.s.lon.how, "units degrees_east");
  EXPECT_EQ(d.s.lat.how, "units degrees_north");
  EXPECT_TRUE(d.s.lon_global);
  EXPECT_EQ(d.s.xy_rank, 0);
  Base regional;
  Detected r(write_base(dir, regional, "regional.nc"), {});
  r.coordinates();
  EXPECT_FALSE(r.s.lon_global);
}

TEST(SchemaCfLonLat, TwoDimensionalCoordinatesNamedByTheVelocity) {
  TempDir dir;
  const std::string path = dir.file("curvilinear.nc");
  {
    NcFile o(path);
    o.dim("y", 3);
    o.dim("x", 4);
    o.var("lon_a", {"y", "x"}, {{"standard_name", "longitude"}});
    o.var("lat_a", {"y", "x"}, {{"standard_name", "latitude"}});
    o.var("lon_b", {"y", "x"}, {{"standard_name", "longitude"}});
    o.var("lat_b", {"y", "x"}, {{"standard_name", "latitude"}});
    o.var("uo", {"y", "x"}, {{"standard_name", "eastward_sea_water_velocity"}, {"coordinates", "lat_b lon_b"}});
    o.var("vo", {"y", "x"}, {{"standard_name", "northward_sea_water_velocity"}});
    o.end_definitions();
  }
  Detected d(path, {});
  d.grid();
  detect::lonlat_coordinates(d.c);
  EXPECT_EQ(d.s.lonlat_rank, 2);
  EXPECT_EQ(d.s.lon.name, "lon_b");
  EXPECT_EQ(d.s.lat.name, "lat_b");
  EXPECT_EQ(d.s.lon.how, "standard_name longitude");
}

TEST(SchemaCfLonLat, LongitudeWithoutLatitudeIsAnError) {
  TempDir dir;
  const std::string path = dir.file("lon_only.nc");
  {
    NcFile o(path);
    o.dim("y", 3);
    o.dim("x", 4);
    o.var("nav_lon", {"y", "x"}, {{"standard_name", "longitude"}});
    o.var("u", {"y", "x"});
    o.var("v", {"y", "x"});
    o.end_definitions();
  }
  Detected d(path, {});
  d.grid();
  expect_input_error([&] { detect::lonlat_coordinates(d.c); }, {path, "variable 'lat'", "although 'nav_lon' is"});
}

// ============================== projected x/y ==============================

TEST(SchemaProjectedXY, AxesInKilometresAndTwoDimensionalCoordinates) {
  TempDir dir;
  const std::string path = dir.file("projected.nc");
  {
    NcFile o(path);
    o.dim("Y", 3);
    o.dim("X", 4);
    o.var("X", {"X"}, {{"axis", "X"}, {"units", "km"}});
    o.var("Y", {"Y"}, {{"axis", "Y"}, {"units", "km"}});
    o.var("u", {"Y", "X"});
    o.var("v", {"Y", "X"});
    o.end_definitions();
    o.put("X", range(0.0, 4.0, 4));
    o.put("Y", range(0.0, 4.0, 3));
  }
  Detected d(path, {});
  d.coordinates();
  EXPECT_EQ(d.s.xy_rank, 1);
  EXPECT_EQ(d.s.xy_to_m, 1000.0);
  EXPECT_EQ(d.s.x.how, "axis X/Y");
  EXPECT_EQ(d.s.lonlat_rank, 0);

  const std::string two = dir.file("projected2d.nc");
  {
    NcFile o(two);
    o.dim("j", 3);
    o.dim("i", 4);
    o.var("xc", {"j", "i"}, {{"standard_name", "projection_x_coordinate"}, {"units", "m"}});
    o.var("yc", {"j", "i"}, {{"standard_name", "projection_y_coordinate"}, {"units", "m"}});
    o.var("u", {"j", "i"});
    o.var("v", {"j", "i"});
    o.end_definitions();
  }
  Detected e(two, {});
  e.coordinates();
  EXPECT_EQ(e.s.xy_rank, 2);
  EXPECT_EQ(e.s.x.name, "xc");
  EXPECT_EQ(e.s.y.how, "standard_name projection_y_coordinate");
}

TEST(SchemaProjectedXY, AxesInDegreesAreNoProjectionAndNoCoordinatesIsAnError) {
  TempDir dir;
  const std::string path = dir.file("nocoords.nc");
  {
    NcFile o(path);
    o.dim("Y", 3);
    o.dim("X", 4);
    o.var("X", {"X"}, {{"axis", "X"}, {"units", "degrees"}});
    o.var("Y", {"Y"}, {{"axis", "Y"}, {"units", "degrees"}});
    o.var("u", {"Y", "X"});
    o.var("v", {"Y", "X"});
    o.end_definitions();
  }
  Detected d(path, {});
  d.grid();
  detect::projected_coordinates(d.c);
  EXPECT_EQ(d.s.xy_rank, 0);
  const nc::File f(path);
  expect_input_error([&] { (void)nc::detect_schema(f, {}); }, {path, "variable 'X'", "lon=... lat=... or x=... y=..."});
}

// ============================== time axis ==============================

TEST(SchemaTimeAxis, UnitsWithAnOffsetAndACoordinateFoundByItsUnits) {
  TempDir dir;
  Base b;
  b.time_attrs = {{"units", "hours since 2000-01-01T06:00:00+02:00"}};
  Detected d(write_base(dir, b), {});
  d.vertical();
  EXPECT_EQ(d.s.time.name, "time");
  EXPECT_EQ(d.s.time.how, "coordinate variable of dimension time");
  ASSERT_EQ(d.s.times.size(), 2u);
  EXPECT_DOUBLE_EQ(d.s.times[0], 946684800.0 + 4 * 3600.0);
  EXPECT_DOUBLE_EQ(d.s.times[1], 946684800.0 + 10 * 3600.0);

  // No coordinate variable named like the dimension: the one with time units.
  const std::string other = dir.file("valid.nc");
  {
    NcFile o(other);
    o.dim("time", 2);
    o.dim("lat", 2);
    o.dim("lon", 2);
    o.var("valid", {"time"}, {{"units", "days since 2000-01-02"}});
    o.var("lat", {"lat"}, {{"units", "degrees_north"}});
    o.var("lon", {"lon"}, {{"units", "degrees_east"}});
    o.var("uo", {"time", "lat", "lon"}, {{"standard_name", "eastward_sea_water_velocity"}});
    o.var("vo", {"time", "lat", "lon"}, {{"standard_name", "northward_sea_water_velocity"}});
    o.end_definitions();
    o.put("valid", {0.0, 0.5});
  }
  Detected e(other, {});
  e.vertical();
  EXPECT_EQ(e.s.time.name, "valid");
  EXPECT_EQ(e.s.time.how, "units");
  EXPECT_DOUBLE_EQ(e.s.times[1], 946684800.0 + 1.5 * 86400.0);
}

TEST(SchemaTimeAxis, OtherCalendarsAndMissingTimesAreErrors) {
  TempDir dir;
  Base b;
  b.time_attrs = {{"units", "days since 2000-01-01"}, {"calendar", "360_day"}};
  const std::string cal = write_base(dir, b);
  expect_input_error([&] { Detected(cal, {}).vertical(); }, {cal, "variable 'time'", "calendar '360_day'"});
  Base m;
  m.time = {0.0, -1.0};
  m.time_attrs = {{"units", "days since 2000-01-01"}};
  m.extra = [](NcFile& o) { o.att("time", "missing_value", std::vector<double>{-1.0}); };
  const std::string missing = write_base(dir, m, "missing.nc");
  expect_input_error([&] { Detected(missing, {}).vertical(); }, {missing, "variable 'time'", "missing value at record 1"});
}

// ============================== z-levels ==============================

TEST(SchemaZLevels, HeightsAndNegativeDepthsAreFlippedAndUnitsConverted) {
  TempDir dir;
  Base b;
  b.depth = {0.0, -0.01, -0.05};
  b.depth_attrs = {{"units", "km"}, {"positive", "up"}};
  Detected d(write_base(dir, b), {});
  d.vertical();
  EXPECT_EQ(d.s.vertical_kind, nc::VerticalKind::z_levels);
  ASSERT_EQ(d.s.z_depth.size(), 3u);
  EXPECT_DOUBLE_EQ(d.s.z_depth[2], 50.0);
  EXPECT_EQ(d.s.vertical_how, "positive=up: flipped to depth");
  b.depth_attrs = {{"units", "m"}};
  b.depth = {0.0, -10.0, -50.0};
  Detected e(write_base(dir, b, "negative.nc"), {});
  e.vertical();
  EXPECT_DOUBLE_EQ(e.s.z_depth[1], 10.0);
  EXPECT_NE(e.s.vertical_how.find("values <= 0: flipped"), std::string::npos);
}

TEST(SchemaZLevels, ALevelTwiceOrNotALengthIsAnError) {
  TempDir dir;
  Base b;
  b.depth = {5.0, 5.0};
  const std::string twice = write_base(dir, b);
  expect_input_error([&] { Detected(twice, {}).vertical(); }, {twice, "variable 'depth'", "a level twice"});
  Base c;
  c.depth_attrs = {{"units", "degC"}};
  const std::string degc = write_base(dir, c, "degc.nc");
  expect_input_error([&] { Detected(degc, {}).vertical(); }, {degc, "variable 'depth'", "'degC', not a length"});
}

TEST(SchemaZLevels, NoVerticalDimensionIsOneSurfaceLevel) {
  TempDir dir;
  const std::string path = dir.file("surface.nc");
  {
    NcFile o(path);
    o.dim("lat", 2);
    o.dim("lon", 2);
    o.var("lat", {"lat"}, {{"units", "degrees_north"}});
    o.var("lon", {"lon"}, {{"units", "degrees_east"}});
    o.var("uo", {"lat", "lon"}, {{"standard_name", "eastward_sea_water_velocity"}});
    o.var("vo", {"lat", "lon"}, {{"standard_name", "northward_sea_water_velocity"}});
    o.end_definitions();
  }
  Detected d(path, {});
  d.vertical();
  EXPECT_EQ(d.s.vertical_kind, nc::VerticalKind::surface);
  EXPECT_EQ(d.s.z_depth, std::vector<double>{0.0});
  EXPECT_TRUE(d.s.times.empty());
}

// ============================== ROMS/CROCO C-grid and s-levels ==============================

namespace {

// A ROMS-like history file: rho grid ny x nx, u on (eta_u, xi_u) with
// xi_u = nx - 1 + xi_extra, v on (eta_v, xi_v); s-levels with the given
// attributes. `extra`/`fill` as in Base.
struct Roms {
  std::size_t nx = 5, ny = 4, nz = 3;
  std::size_t xi_extra = 0;  // 1: xi_u = xi_rho (a subset cut at the same start index)
  Attrs s_attrs{{"standard_name", "ocean_s_coordinate_g2"}};
  std::string s_name = "s_rho";
  std::vector<double> s_rho{-5.0 / 6.0, -0.5, -1.0 / 6.0};
  bool cs_variable = true, hc_variable = true;
  std::vector<double> mask_rho;  // empty: no masks
  std::function<void(NcFile&)> extra;
  std::function<void(NcFile&)> fill;
};

std::string write_roms(const TempDir& dir, const Roms& r, const std::string& name = "roms.nc") {
  const std::string path = dir.file(name);
  const std::size_t nxu = r.nx - 1 + r.xi_extra;
  NcFile o(path);
  o.dim("ocean_time", 1);
  o.dim("s_rho", r.nz);
  o.dim("eta_rho", r.ny);
  o.dim("xi_rho", r.nx);
  o.dim("eta_u", r.ny);
  o.dim("xi_u", nxu);
  o.dim("eta_v", r.ny - 1);
  o.dim("xi_v", r.nx);
  o.var("ocean_time", {"ocean_time"}, {{"units", "seconds since 1970-01-01"}});
  o.var(r.s_name, {"s_rho"}, r.s_attrs);
  if (r.cs_variable) o.var("Cs_r", {"s_rho"});
  if (r.hc_variable) o.var("hc", {});
  for (const char* v : {"lon_rho", "lat_rho", "h"}) o.var(v, {"eta_rho", "xi_rho"});
  o.var("zeta", {"ocean_time", "eta_rho", "xi_rho"});
  if (!r.mask_rho.empty()) {
    o.var("mask_rho", {"eta_rho", "xi_rho"});
    o.var("mask_u", {"eta_u", "xi_u"});
    o.var("mask_v", {"eta_v", "xi_v"});
  }
  o.var("u", {"ocean_time", "s_rho", "eta_u", "xi_u"});
  o.var("v", {"ocean_time", "s_rho", "eta_v", "xi_v"});
  if (r.extra) r.extra(o);
  o.end_definitions();
  o.put("ocean_time", {1e9});
  o.put(r.s_name, r.s_rho);
  if (r.cs_variable) o.put("Cs_r", {-0.7, -0.3, -0.05});
  if (r.hc_variable) o.put("hc", {5.0});
  if (!r.mask_rho.empty()) {
    // The face masks of the stagger given by xi_extra: u[i] between rho
    // i - 1 + shift and i + shift, shift = 1 - xi_extra.
    const long shift = r.xi_extra == 0 ? 1 : 0;
    std::vector<double> mu(r.ny * nxu, 0.0), mv((r.ny - 1) * r.nx, 0.0);
    for (std::size_t j = 0; j < r.ny; ++j)
      for (std::size_t i = 0; i < nxu; ++i) {
        const long a = static_cast<long>(i) - 1 + shift;
        const long b = static_cast<long>(i) + shift;
        if (a >= 0 && b < static_cast<long>(r.nx))
          mu[j * nxu + i] = r.mask_rho[j * r.nx + static_cast<std::size_t>(a)] * r.mask_rho[j * r.nx + static_cast<std::size_t>(b)];
      }
    for (std::size_t j = 0; j + 1 < r.ny; ++j)
      for (std::size_t i = 0; i < r.nx; ++i) mv[j * r.nx + i] = r.mask_rho[j * r.nx + i] * r.mask_rho[(j + 1) * r.nx + i];
    o.put("mask_rho", r.mask_rho);
    o.put("mask_u", mu);
    o.put("mask_v", mv);
  }
  if (r.fill) r.fill(o);
  o.close();
  return path;
}

}  // namespace

TEST(SchemaRomsCGrid, RhoPointsAreTheNodesAndRomsNamesArePreferred) {
  TempDir dir;
  Roms r;
  r.mask_rho.assign(r.ny * r.nx, 1.0);
  Detected d(write_roms(dir, r), {});
  d.vertical();
  detect::grid_fields(d.c);
  detect::roms_face_masks(d.c);
  detect::velocity_kind(d.c);
  EXPECT_TRUE(d.s.c_grid);
  EXPECT_EQ(d.s.x_dim, "xi_rho");
  EXPECT_EQ(d.s.y_dim, "eta_rho");
  EXPECT_EQ(d.s.u_x_dim, "xi_u");
  EXPECT_EQ(d.s.v_y_dim, "eta_v");
  EXPECT_EQ(d.s.lon.name, "lon_rho");
  EXPECT_EQ(d.s.lon.how, "name (ROMS rho points)");
  EXPECT_EQ(d.s.mask.name, "mask_rho");
  EXPECT_EQ(d.s.mask_u.name, "mask_u");
  EXPECT_EQ(d.s.mask_v.name, "mask_v");
  EXPECT_EQ(d.s.velocity_kind, nc::VelocityKind::grid_relative);
  EXPECT_NE(d.s.velocity_kind_how.find("ROMS grid"), std::string::npos);
  // Without xi_rho/eta_rho it is not a C-grid.
  TempDir other;
  const std::string path = other.file("plain.nc");
  {
    NcFile o(path);
    o.dim("eta_u", 3);
    o.dim("xi_u", 4);
    o.var("u", {"eta_u", "xi_u"});
    o.var("v", {"eta_u", "xi_u"});
    o.end_definitions();
  }
  Detected p(path, {});
  p.grid();
  EXPECT_FALSE(p.s.c_grid);
  EXPECT_EQ(p.s.x_dim, "xi_u");
}

// The stagger is read from the masks: both layouts, with land placed so that
// only the right one explains mask_u and mask_v.
TEST(SchemaRomsCGrid, FaceStaggerFoundFromTheMasks) {
  for (std::size_t xi_extra : {0u, 1u}) {
    SCOPED_TRACE(xi_extra);
    TempDir dir;
    Roms r;
    r.xi_extra = xi_extra;
    r.mask_rho.assign(r.ny * r.nx, 1.0);
    r.mask_rho[1 * r.nx + 2] = 0.0;
    r.mask_rho[2 * r.nx + 0] = 0.0;
    Detected d(write_roms(dir, r), {});
    d.vertical();
    detect::grid_fields(d.c);
    detect::roms_face_masks(d.c);
    detect::roms_c_grid_layout(d.c);
    EXPECT_EQ(d.s.u_shift, xi_extra == 0 ? 1 : 0) << d.s.c_grid_how;
    EXPECT_EQ(d.s.v_shift, 1) << d.s.c_grid_how;
    EXPECT_NE(d.s.c_grid_how.find("mask_u is the product of the mask_rho"), std::string::npos) << d.s.c_grid_how;
  }
  // No masks: the ROMS convention.
  TempDir dir;
  Roms r;
  Detected d(write_roms(dir, r), {});
  d.vertical();
  detect::grid_fields(d.c);
  detect::roms_face_masks(d.c);
  detect::roms_c_grid_layout(d.c);
  EXPECT_EQ(d.s.u_shift, 1);
  EXPECT_NE(d.s.c_grid_how.find("no masks to check"), std::string::npos);
}

TEST(SchemaRomsSLevels, VariablesOrGlobalAttributesAndTheVtransform) {
  TempDir dir;
  {
    Roms r;
    Detected d(write_roms(dir, r), {});
    d.vertical();
    detect::grid_fields(d.c);
    EXPECT_EQ(d.s.vertical_kind, nc::VerticalKind::s_levels);
    EXPECT_EQ(d.s.s_rho, r.s_rho);
    EXPECT_EQ(d.s.cs_r, (std::vector<double>{-0.7, -0.3, -0.05}));
    EXPECT_EQ(d.s.hc, 5.0);
    EXPECT_EQ(d.s.vtransform, 2);
    EXPECT_EQ(d.s.vtransform_var.how, "standard_name ocean_s_coordinate_g2");
    EXPECT_EQ(d.s.h.name, "h");
    EXPECT_EQ(d.s.zeta.name, "zeta");
  }
  // CROCO: Cs_r and hc as global attributes, VertCoordType NEW.
  {
    Roms r;
    r.s_attrs = {};
    r.cs_variable = false;
    r.hc_variable = false;
    r.extra = [](NcFile& o) {
      o.att("", "Cs_r", std::vector<double>{-0.6, -0.2, -0.01});
      o.att("", "hc", std::vector<double>{10.0});
      o.att("", "VertCoordType", "NEW");
    };
    Detected d(write_roms(dir, r, "croco.nc"), {});
    d.vertical();
    EXPECT_EQ(d.s.cs_r_var.how, "global attribute");
    EXPECT_EQ(d.s.cs_r[0], -0.6);
    EXPECT_EQ(d.s.hc, 10.0);
    EXPECT_EQ(d.s.vtransform, 2);
    EXPECT_EQ(d.s.vtransform_var.name, "VertCoordType");
  }
  // CF formula_terms name the parts.
  {
    Roms r;
    r.s_name = "sigma_levels";
    r.s_attrs = {{"formula_terms", "s: sigma_levels C: stretch eta: zeta depth: h depth_c: critical"}};
    r.cs_variable = false;
    r.hc_variable = false;
    r.extra = [](NcFile& o) {
      o.var("stretch", {"s_rho"});
      o.var("critical", {});
    };
    r.fill = [](NcFile& o) {
      o.put("stretch", {-0.5, -0.25, -0.1});
      o.put("critical", {3.0});
    };
    Detected d(write_roms(dir, r, "terms.nc"), {{"depth", "sigma_levels"}});
    d.vertical();
    detect::grid_fields(d.c);
    EXPECT_EQ(d.s.vertical_kind, nc::VerticalKind::s_levels);
    EXPECT_EQ(d.s.cs_r_var.name, "stretch");
    EXPECT_EQ(d.s.vertical.how, "override");
    EXPECT_EQ(d.s.cs_r_var.how, "formula_terms of sigma_levels");
    EXPECT_EQ(d.s.hc, 3.0);
    EXPECT_EQ(d.s.vtransform, 1);  // absent: the ROMS default
    EXPECT_EQ(d.s.h.how, "formula_terms of sigma_levels");
    EXPECT_EQ(d.s.zeta.how, "formula_terms of sigma_levels");
  }
}

TEST(SchemaRomsSLevels, BadSValuesMissingPartsAndMissingBottomAreErrors) {
  TempDir dir;
  Roms r;
  r.s_rho = {-1.5, -0.5, -0.1};
  const std::string bad_s = write_roms(dir, r, "bad_s.nc");
  expect_input_error([&] { Detected(bad_s, {}).vertical(); }, {bad_s, "variable 's_rho'", "outside [-1, 0]"});
  Roms no_cs;
  no_cs.cs_variable = false;
  const std::string missing = write_roms(dir, no_cs, "no_cs.nc");
  expect_input_error([&] { Detected(missing, {}).vertical(); }, {missing, "variable 'Cs_r'", "stretching curve"});
  Roms no_hc;
  no_hc.hc_variable = false;
  const std::string no_hc_path = write_roms(dir, no_hc, "no_hc.nc");
  expect_input_error([&] { Detected(no_hc_path, {}).vertical(); }, {no_hc_path, "variable 'hc'", "critical depth"});
  Roms r2;
  r2.s_attrs = {{"formula_terms", "s: s_rho C: Cs_r depth: bottom depth_c: hc"}};
  const std::string no_h = write_roms(dir, r2, "no_h.nc");
  Detected d(no_h, {});
  d.vertical();
  expect_input_error([&] { detect::grid_fields(d.c); }, {no_h, "variable 'bottom'", "bottom depth of the s-coordinate"});
}

// ============================== grid fields ==============================

TEST(SchemaGridFields, BottomMaskAndAngleByStandardNameOrName) {
  TempDir dir;
  Base b;
  b.extra = [](NcFile& o) {
    o.var("depth_of_sea", {"lat", "lon"}, {{"standard_name", "sea_floor_depth_below_sea_level"}});
    o.var("landmask", {"lat", "lon"}, {{"flag_meanings", "sea land"}});
    o.att("landmask", "flag_values", std::vector<double>{0.0, 1.0});
    o.var("angle", {"lat", "lon"});
    o.var("zeta", {"time", "lat", "lon"});
  };
  Detected d(write_base(dir, b), {});
  d.vertical();
  detect::grid_fields(d.c);
  EXPECT_EQ(d.s.h.name, "depth_of_sea");
  EXPECT_EQ(d.s.h.how, "standard_name sea_floor_depth_below_sea_level");
  EXPECT_EQ(d.s.mask.name, "landmask");
  EXPECT_TRUE(d.s.mask_land_is_one);
  EXPECT_EQ(d.s.angle.name, "angle");
  EXPECT_EQ(d.s.angle_to_rad, 1.0);
  EXPECT_FALSE(d.s.zeta) << "z-levels need no free surface";
  // Overrides; one naming nothing is an error.
  Detected o(write_base(dir, b, "o.nc"), {{"mask", "angle"}});
  o.vertical();
  detect::grid_fields(o.c);
  EXPECT_EQ(o.s.mask.name, "angle");
  EXPECT_EQ(o.s.mask.how, "override");
  Detected bad(write_base(dir, b, "bad.nc"), {{"h", "no_such"}});
  bad.vertical();
  expect_input_error([&] { detect::grid_fields(bad.c); }, {"bad.nc", "no_such", "given for 'h'"});
}

// ============================== CROCO history files ==============================

namespace {

// A CROCO-like history file: `time` (or only `scrum_time`) in seconds since
// the run's initialisation without a date, 2 of the run's 4 s-levels (the
// upper two: CROCO's global Cs_r has all 4, or a Cs_rho variable the 2),
// a scalar hc, h and zeta, a float mask_rho, the classic C-grid. The current
// is uniform along x: 0.1 (r + 1) m/s at record r, 0.05 m/s more on the upper level.
struct Croco {
  std::size_t nx = 14, ny = 10;
  std::vector<double> time{0.0, 3600.0, 7200.0, 10800.0, 14400.0, 18000.0, 21600.0};
  std::string time_name = "time";
  std::string time_units = "second";
  bool cs_rho_variable = false;  // false: CROCO's global Cs_r of all levels
  std::vector<double> s_rho{-3.0 / 8.0, -1.0 / 8.0};  // levels 2 and 3 of the run's 4
};
constexpr std::size_t croco_levels = 4;
const std::vector<double> croco_s_all{-7.0 / 8.0, -5.0 / 8.0, -3.0 / 8.0, -1.0 / 8.0};  // (k - N + 0.5) / N
const std::vector<double> croco_cs_all{-0.8, -0.5, -0.25, -0.05};
double croco_lon(std::size_t i) { return 5.0 + 0.02 * static_cast<double>(i); }
double croco_lat(std::size_t j) { return 60.0 + 0.01 * static_cast<double>(j); }
// As stored (float).
double croco_u(std::size_t r, std::size_t k) {
  return static_cast<double>(static_cast<float>(0.1 * static_cast<double>(r + 1) + (k == 1 ? 0.05 : 0.0)));
}

std::string write_croco(const TempDir& dir, const Croco& c, const std::string& name = "croco_his.nc") {
  const std::string path = dir.file(name);
  const std::size_t nx = c.nx, ny = c.ny, nt = c.time.size(), nz = 2;
  NcFile o(path);
  o.dim("time", nt);
  o.dim("s_rho", nz);
  o.dim("eta_rho", ny);
  o.dim("xi_rho", nx);
  o.dim("eta_u", ny);
  o.dim("xi_u", nx - 1);
  o.dim("eta_v", ny - 1);
  o.dim("xi_v", nx);
  o.var(c.time_name, {"time"}, {{"long_name", "time since initialization"}, {"units", c.time_units}});
  o.var("s_rho", {"s_rho"}, {{"long_name", "S-coordinate at RHO-points"}});
  if (c.cs_rho_variable) {
    o.var("Cs_rho", {"s_rho"});
  } else {
    o.att("", "Cs_r", croco_cs_all);
  }
  o.att("", "VertCoordType", "NEW");
  o.var("hc", {});
  o.var("lon_rho", {"eta_rho", "xi_rho"});
  o.var("lat_rho", {"eta_rho", "xi_rho"});
  o.var("h", {"eta_rho", "xi_rho"});
  o.var("mask_rho", {"eta_rho", "xi_rho"}, {}, NC_FLOAT);
  o.var("zeta", {"time", "eta_rho", "xi_rho"}, {}, NC_FLOAT);
  o.var("u", {"time", "s_rho", "eta_u", "xi_u"}, {}, NC_FLOAT);
  o.var("v", {"time", "s_rho", "eta_v", "xi_v"}, {}, NC_FLOAT);
  o.end_definitions();
  o.put(c.time_name, c.time);
  o.put("s_rho", c.s_rho);
  if (c.cs_rho_variable) o.put("Cs_rho", {croco_cs_all[2], croco_cs_all[3]});
  o.put("hc", {10.0});
  std::vector<double> lon(ny * nx), lat(ny * nx), h(ny * nx, 200.0), mask(ny * nx, 1.0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      lon[j * nx + i] = croco_lon(i);
      lat[j * nx + i] = croco_lat(j);
    }
  mask[ny / 2 * nx + nx - 2] = 0.0;  // one land node, away from the mission
  o.put("lon_rho", lon);
  o.put("lat_rho", lat);
  o.put("h", h);
  o.put("mask_rho", mask);
  o.put("zeta", std::vector<double>(nt * ny * nx, 0.0));
  std::vector<double> u(nt * nz * ny * (nx - 1)), v(nt * nz * (ny - 1) * nx, 0.0);
  std::size_t q = 0;
  for (std::size_t r = 0; r < nt; ++r)
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t n = 0; n < ny * (nx - 1); ++n) u[q++] = croco_u(r, k);
  o.put("u", u);
  o.put("v", v);
  o.close();
  return path;
}

constexpr double croco_init = 946684800.0;  // 2000-01-01T00:00:00Z, the run's initialisation in these tests

auvplan::field::NetcdfFieldConfig croco_config(const std::string& path, const auvplan::LocalFrame& frame,
                                               double begin) {
  auvplan::field::NetcdfFieldConfig c;
  c.files = {path};
  c.frame = &frame;
  c.region = {-3e3, 3e3, -3e3, 3e3};
  c.time_origin_epoch = begin;
  c.time_begin_epoch = begin;
  c.time_end_epoch = begin + 3600.0;
  return c;
}

}  // namespace

TEST(CrocoFile, DatelessTimeWithTimeOriginMapsTheStartToItsRecord) {
  TempDir dir;
  const std::string path = write_croco(dir, Croco{});
  const auvplan::LocalFrame frame(croco_lon(6), croco_lat(5));
  // The mission starts one hour after the run's initialisation: record 1.
  auto config = croco_config(path, frame, croco_init + 3600.0);
  config.time_origins = {"2000-01-01T00:00:00Z"};
  const auto field = auvplan::field::load_netcdf_field(config);
  ASSERT_GE(field->info().record_epochs.size(), 2u);
  EXPECT_EQ(field->info().record_epochs[0], croco_init + 3600.0);
  EXPECT_EQ(field->info().record_epochs[1], croco_init + 7200.0);
  EXPECT_EQ(field->info().variables.at("time"), "time (coordinate variable of dimension time)");
  // Uniform along x: the speed is record r's whatever the grid rotation; at
  // t = 0 record 1, half an hour later halfway to record 2 (upper level).
  const auto speed = [&](double t, double z) {
    const auvplan::Vec2 w = field->velocity(0.0, 0.0, z, t);
    return std::hypot(w.x, w.y);
  };
  EXPECT_NEAR(speed(0.0, 0.0), croco_u(1, 1), 1e-6);
  EXPECT_NEAR(speed(1800.0, 0.0), 0.5 * (croco_u(1, 1) + croco_u(2, 1)), 1e-6);
  // The same through the dataset-wide override (auvplan field --variable time_origin=...).
  auto overall = croco_config(path, frame, croco_init + 3600.0);
  overall.variables = {{"time_origin", "2000-01-01T00:00:00Z"}};
  EXPECT_EQ(auvplan::field::load_netcdf_field(overall)->info().record_epochs[0], croco_init + 3600.0);
}

TEST(CrocoFile, DatelessTimeWithoutTimeOriginNamesTheAttributeAndItsSyntax) {
  TempDir dir;
  const std::string path = write_croco(dir, Croco{});
  const auvplan::LocalFrame frame(croco_lon(6), croco_lat(5));
  const auto config = croco_config(path, frame, croco_init);
  expect_input_error([&] { (void)auvplan::field::load_netcdf_field(config); },
                     {path, "variable 'time'", "'second'", "no reference date", "time_origin=\"2000-01-01T00:00:00Z\"",
                      "<file path="});
  // A time origin that is not an ISO time.
  auto bad = croco_config(path, frame, croco_init);
  bad.time_origins = {"yesterday"};
  expect_input_error([&] { (void)auvplan::field::load_netcdf_field(bad); }, {path, "time_origin", "yesterday"});
}

TEST(CrocoFile, TimeOriginDisagreeingWithTheFilesDateIsAnError) {
  TempDir dir;
  Croco c;
  c.time_units = "seconds since 2000-01-01 00:00:00";
  const std::string path = write_croco(dir, c);
  const auvplan::LocalFrame frame(croco_lon(6), croco_lat(5));
  auto same = croco_config(path, frame, croco_init);
  same.time_origins = {"2000-01-01T00:00:00Z"};
  EXPECT_EQ(auvplan::field::load_netcdf_field(same)->info().record_epochs[0], croco_init);
  auto other = croco_config(path, frame, croco_init);
  other.time_origins = {"2000-01-02T00:00:00Z"};
  expect_input_error([&] { (void)auvplan::field::load_netcdf_field(other); },
                     {path, "variable 'time'", "2000-01-02T00:00:00Z", "2000-01-01T00:00:00Z", "disagrees"});
}

TEST(CrocoFile, ScrumTimeSubsetOfSLevelsCsRhoScalarHcAndFloatMask) {
  for (bool cs_rho : {false, true}) {
    SCOPED_TRACE(cs_rho);
    TempDir dir;
    Croco c;
    c.time_name = "scrum_time";
    c.cs_rho_variable = cs_rho;
    const std::string path = write_croco(dir, c);
    const nc::File f(path);
    const nc::Schema s = nc::detect_schema(f, {{"time_origin", "2000-01-01T00:00:00Z"}});
    EXPECT_EQ(s.time.name, "scrum_time");
    EXPECT_EQ(s.times[3], croco_init + 10800.0);
    EXPECT_EQ(s.vertical_kind, nc::VerticalKind::s_levels);
    EXPECT_EQ(s.vtransform, 2);
    EXPECT_EQ(s.hc, 10.0);
    // The two levels present, with their own stretching values.
    ASSERT_EQ(s.cs_r.size(), 2u);
    EXPECT_EQ(s.cs_r[0], croco_cs_all[2]);
    EXPECT_EQ(s.cs_r[1], croco_cs_all[3]);
    EXPECT_EQ(s.cs_r_var.name, cs_rho ? "Cs_rho" : "Cs_r");
    if (!cs_rho) {
      EXPECT_NE(s.cs_r_var.how.find("the 2 of 4 levels in s_rho matched by s"), std::string::npos) << s.cs_r_var.how;
    }
    EXPECT_EQ(s.h.name, "h");
    EXPECT_EQ(s.zeta.name, "zeta");
    EXPECT_EQ(s.mask.name, "mask_rho");
    EXPECT_TRUE(s.c_grid);
  }
}

// s-levels that are not the run's own cannot be matched to its global Cs_r.
TEST(CrocoFile, SLevelsNotOfTheRunAreAnError) {
  TempDir dir;
  Croco c;
  c.s_rho = {-0.3, -0.1};
  const std::string path = write_croco(dir, c);
  const nc::File f(path);
  expect_input_error([&] { (void)nc::detect_schema(f, {{"time_origin", "2000-01-01T00:00:00Z"}}); },
                     {path, "variable 'Cs_r'", "has 4 values, not 2"});
}

// Outside the file's levels at a point the profile holds the nearest level:
// with only the upper 2 of 4 s-levels (about 11 and 51 m deep over 200 m of
// water, zeta 0), a band below the deepest level present is that level's
// current, a band above the shallowest is the shallowest's, and a band across
// the deepest is the exact mean of the linear-then-constant profile.
TEST(CrocoFile, BandsOutsideTheLevelsHoldTheNearestLevel) {
  TempDir dir;
  const std::string path = write_croco(dir, Croco{});
  const auvplan::LocalFrame frame(croco_lon(6), croco_lat(5));
  auto config = croco_config(path, frame, croco_init);
  config.time_origins = {"2000-01-01T00:00:00Z"};
  const auto field = auvplan::field::load_netcdf_field(config);
  const auto p = field->node_profile(0, 6, 5);
  ASSERT_TRUE(p.wet);
  ASSERT_EQ(p.depth.size(), 2u);
  // Vtransform 2 by hand: S = (hc s + h C) / (hc + h), depth = -(h S).
  const auto depth_of = [](std::size_t k) { return -200.0 * (10.0 * croco_s_all[k] + 200.0 * croco_cs_all[k]) / 210.0; };
  EXPECT_NEAR(p.depth[0], depth_of(3), 1e-9);
  EXPECT_NEAR(p.depth[1], depth_of(2), 1e-9);
  const double deep = croco_u(0, 0);     // the deeper level present (file level 0)
  const double shallow = croco_u(0, 1);
  const auto speed = [&](double top, double bottom) {
    const auvplan::Vec2 w = field->band_mean(0.0, 0.0, top, bottom, 0.0);
    return std::hypot(w.x, w.y);
  };
  const double d0 = p.depth[0], d1 = p.depth[1];
  EXPECT_NEAR(speed(d1 + 5.0, 195.0), deep, 1e-12);
  EXPECT_NEAR(speed(0.0, d0 - 1.0), shallow, 1e-12);
  EXPECT_NEAR(speed(0.0, 1.0), shallow, 1e-12);
  // Across the deepest level: (linear part + constant part) / band.
  const double top = 0.5 * (d0 + d1), bottom = d1 + 20.0;
  const double mid = 0.5 * (0.5 * (shallow + deep) + deep);
  EXPECT_NEAR(speed(top, bottom), (mid * (d1 - top) + deep * (bottom - d1)) / (bottom - top), 1e-12);
}

// The whole path: a geodetic mission on the CROCO file plans with time_origin
// on <file> and fails (exit 2, nothing written) without it.
TEST(CrocoFile, MissionPlansWithTimeOriginAndFailsWithoutIt) {
  TempDir dir;
  (void)write_croco(dir, Croco{});
  const auto mission = [&](const std::string& file_attributes) {
    const std::string path = dir.file("mission.xml");
    std::ofstream(path) << "<mission name=\"croco\">\n"
                           "  <region lon_min=\"5.06\" lon_max=\"5.18\" lat_min=\"60.02\" lat_max=\"60.07\"/>\n"
                           "  <start lon=\"5.08\" lat=\"60.045\" time=\"2000-01-01T01:00:00Z\"/>\n"
                           "  <goal lon=\"5.16\" lat=\"60.045\"/>\n"
                           "  <grid sectors=\"2\" spacing=\"1000\"/>\n"
                           "  <vehicle speed=\"0.4\"/>\n"
                           "  <current model=\"netcdf\"><file path=\"croco_his.nc\" " +
                               file_attributes +
                               "/></current>\n"
                               "</mission>\n";
    return path;
  };
  const std::string with = mission("time_origin=\"2000-01-01T00:00:00Z\"");
  const auto ok = auvplan::testing::run_cli({"plan", with, "--json", "-q"});
  ASSERT_EQ(ok.code, 0) << auvplan::testing::describe(ok);
  EXPECT_TRUE(auvplan::testing::contains(ok.out, "\"depart_utc\": \"2000-01-01T01:00:00.000Z\"")) << ok.out;
  // The origin decides which records the start meets: an hour earlier, the
  // start meets record 2 instead of 1 and the (growing) current is stronger.
  const auto earlier = auvplan::testing::run_cli(
      {"plan", mission("time_origin=\"1999-12-31T23:00:00Z\""), "--json", "-q"});
  ASSERT_EQ(earlier.code, 0) << auvplan::testing::describe(earlier);
  const auto arrival = [](const std::string& json) {
    const std::string key = "\"arrival_time\": ";
    const auto at = json.find(key);
    return at == std::string::npos ? 0.0 : std::stod(json.substr(at + key.size()));
  };
  EXPECT_GT(arrival(ok.out), 0.0);
  EXPECT_LT(arrival(earlier.out), arrival(ok.out));
  const std::string without = mission("");
  const std::string out = dir.file("route.xml");
  const auto bad = auvplan::testing::run_cli({"plan", without, "-o", out, "-q"});
  EXPECT_EQ(bad.code, 2) << auvplan::testing::describe(bad);
  EXPECT_TRUE(auvplan::testing::contains(bad.err, "croco_his.nc")) << bad.err;
  EXPECT_TRUE(auvplan::testing::contains(bad.err, "time_origin=\"")) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A time_origin that is not a time is the mission's error, naming the attribute.
  const auto typo = auvplan::testing::run_cli({"plan", mission("time_origin=\"2000-13-01\""), "-q"});
  EXPECT_EQ(typo.code, 2);
  EXPECT_TRUE(auvplan::testing::contains(typo.err, "time_origin")) << typo.err;
}
