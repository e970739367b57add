// Planning on real ocean forecasts: the paper's mission on its meandering jet
// written to a CF NetCDF file (round trip, split files), the Lofoten ROMS file
// with land and bottom, the Arctic z-level file through the CLI, and bad files.
//
// Fixtures are written at run time in temporary folders (nothing under tests/data).
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "auvplan/auvplan.hpp"
#include "field/analytic_fields.hpp"
#include "route_checks.hpp"
#include "test_support.hpp"

namespace {

using auvplan::CurrentField;
using auvplan::DiveProfile;
using auvplan::GeoPoint;
using auvplan::InputError;
using auvplan::Leg;
using auvplan::LocalFrame;
using auvplan::Mission;
using auvplan::PlanResult;
using auvplan::Planner;
using auvplan::SearchStatus;
using auvplan::Vec2;
using auvplan::testing::contains;
using auvplan::testing::describe;
using auvplan::testing::run_cli;
namespace fs = std::filesystem;

constexpr double epoch_2000 = 946684800.0;  // 2000-01-01T00:00:00Z

// Normalised as the mission reader normalises <file path> (messages show that form).
std::string shared_data(const std::string& name) {
  return (fs::path(AUVPLAN_DATA_DIR) / name).lexically_normal().string();
}

// A scratch folder tagged by the caller (a fixture's folder outlives one test).
using Scratch = auvplan::testing::TempDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the one occurrence of `what` in `text`; throws when it is not there once.
std::string replace_once(std::string text, const std::string& what, const std::string& with) {
  const auto at = text.find(what);
  if (at == std::string::npos || text.find(what, at + 1) != std::string::npos) {
    throw std::runtime_error("'" + what + "' is not in the text exactly once");
  }
  return text.replace(at, what.size(), with);
}

// ---------------------------------------------------------------------------------
// A small CF NetCDF writer (NetCDF-C API).

void nc_ok(int status, const std::string& what) {
  if (status != NC_NOERR) throw std::runtime_error(what + ": " + nc_strerror(status));
}

class NcWriter {
 public:
  explicit NcWriter(const std::string& path) : path_(path) {
    nc_ok(nc_create(path.c_str(), NC_CLOBBER | NC_64BIT_OFFSET, &id_), "create " + path);
  }
  ~NcWriter() {
    if (id_ >= 0) nc_close(id_);
  }
  NcWriter(const NcWriter&) = delete;
  NcWriter& operator=(const NcWriter&) = delete;

  void dimension(const std::string& name, std::size_t length) {
    int d = 0;
    nc_ok(nc_def_dim(id_, name.c_str(), length, &d), "dimension " + name);
  }
  void variable(const std::string& name, const std::vector<std::string>& dims,
                const std::vector<std::pair<std::string, std::string>>& attributes) {
    std::vector<int> ids;
    for (const std::string& d : dims) {
      int id = 0;
      nc_ok(nc_inq_dimid(id_, d.c_str(), &id), "dimension " + d);
      ids.push_back(id);
    }
    int v = 0;
    nc_ok(nc_def_var(id_, name.c_str(), NC_DOUBLE, static_cast<int>(ids.size()), ids.data(), &v), "variable " + name);
    for (const auto& [key, text] : attributes) {
      nc_ok(nc_put_att_text(id_, v, key.c_str(), text.size(), text.c_str()), "attribute " + key);
    }
  }
  void end_definitions() { nc_ok(nc_enddef(id_), "enddef " + path_); }
  void put(const std::string& name, const std::vector<double>& values) {
    int v = 0;
    nc_ok(nc_inq_varid(id_, name.c_str(), &v), "variable " + name);
    nc_ok(nc_put_var_double(id_, v, values.data()), "put " + name);
  }
  void close() {
    if (id_ >= 0) nc_ok(nc_close(id_), "close " + path_);
    id_ = -1;
  }

 private:
  std::string path_;
  int id_ = -1;
};

// ---------------------------------------------------------------------------------
// The paper's meandering jet, written as a forecast.

const auvplan::field::MeanderingJetField& jet() {
  static const std::shared_ptr<const CurrentField> field = [] {
    auvplan::CurrentConfig config;
    config.model = "meandering_jet";
    return auvplan::make_field(config);
  }();
  return dynamic_cast<const auvplan::field::MeanderingJetField&>(*field);
}

// The lattice of the synthetic forecast: the paper's region (x 0..10, y -4..4)
// with half a unit of margin (the loader adds one cell around the region).
struct JetLattice {
  double h = 0.1;    // node spacing in x and y (the file's "m" are the mission's length units)
  double dt = 0.25;  // record spacing (the file's seconds are the mission's time units)
  double x0 = -0.5, x1 = 10.5, y0 = -4.5, y1 = 4.5;
  std::size_t records = 41;  // t = 0 .. 10
  // Exact for the surface layer: max(1 - z/15, 0) is linear between these levels
  // and zero below 15 m, and the jet does not depend on depth.
  std::vector<double> depths{0.0, 2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 20.0, 50.0, 100.0, 150.0, 200.0};
  [[nodiscard]] std::size_t nx() const { return static_cast<std::size_t>(std::lround((x1 - x0) / h)) + 1; }
  [[nodiscard]] std::size_t ny() const { return static_cast<std::size_t>(std::lround((y1 - y0) / h)) + 1; }
  // Multiplying (not accumulating) keeps every file's coordinates the same doubles.
  [[nodiscard]] double x(std::size_t i) const { return x0 + static_cast<double>(i) * h; }
  [[nodiscard]] double y(std::size_t j) const { return y0 + static_cast<double>(j) * h; }
  [[nodiscard]] double t(std::size_t r) const { return static_cast<double>(r) * dt; }
};

// Records [first, first + count) of the jet on `lattice`: CF projected X/Y axes in
// m, depth positive down, time in seconds since 2000-01-01.
void write_jet_forecast(const std::string& path, const JetLattice& lattice, std::size_t first, std::size_t count) {
  const std::size_t nx = lattice.nx(), ny = lattice.ny(), nz = lattice.depths.size();
  NcWriter o(path);
  o.dimension("time", count);
  o.dimension("depth", nz);
  o.dimension("y", ny);
  o.dimension("x", nx);
  o.variable("x", {"x"}, {{"standard_name", "projection_x_coordinate"}, {"units", "m"}, {"axis", "X"}});
  o.variable("y", {"y"}, {{"standard_name", "projection_y_coordinate"}, {"units", "m"}, {"axis", "Y"}});
  o.variable("depth", {"depth"}, {{"standard_name", "depth"}, {"units", "m"}, {"positive", "down"}});
  o.variable("time", {"time"}, {{"standard_name", "time"}, {"units", "seconds since 2000-01-01 00:00:00"}});
  o.variable("uo", {"time", "depth", "y", "x"}, {{"standard_name", "eastward_sea_water_velocity"}, {"units", "m s-1"}});
  o.variable("vo", {"time", "depth", "y", "x"}, {{"standard_name", "northward_sea_water_velocity"}, {"units", "m s-1"}});
  o.end_definitions();
  std::vector<double> xs(nx), ys(ny), ts(count);
  for (std::size_t i = 0; i < nx; ++i) xs[i] = lattice.x(i);
  for (std::size_t j = 0; j < ny; ++j) ys[j] = lattice.y(j);
  for (std::size_t r = 0; r < count; ++r) ts[r] = lattice.t(first + r);
  o.put("x", xs);
  o.put("y", ys);
  o.put("depth", lattice.depths);
  o.put("time", ts);
  std::vector<double> u(count * nz * ny * nx), v(u.size());
  std::size_t q = 0;
  for (std::size_t r = 0; r < count; ++r) {
    for (double z : lattice.depths) {
      for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i, ++q) {
          const Vec2 w = jet().velocity(xs[i], ys[j], z, ts[r]);
          u[q] = w.x;
          v[q] = w.y;
        }
      }
    }
  }
  o.put("uo", u);
  o.put("vo", v);
  o.close();
}

// The paper's mission (examples/paper-meandering-jet.xml) on the forecast files:
// a cartesian netcdf mission whose time 0 is 2000-01-01T00:00:00Z.
std::string jet_forecast_mission(const std::vector<std::string>& files) {
  std::string xml = read_text(auvplan::testing::source_path("examples/paper-meandering-jet.xml"));
  std::string current = "<current model=\"netcdf\">";
  for (const std::string& f : files) current += "<file path=\"" + f + "\"/>";
  current += "</current>";
  xml = replace_once(xml, "<current model=\"meandering_jet\"/>", current);
  xml = replace_once(xml, "<start x=\"0\" y=\"0\" time=\"0\"/>", "<start x=\"0\" y=\"0\" time=\"2000-01-01T00:00:00Z\"/>");
  return xml;
}

// Max |second derivative| in x, y and t of the jet's u and v over the region and
// the times, sampled with central differences (step 1e-3) on a 0.05 lattice and
// every 0.1 time units; the wind layer separately (exact).
struct JetCurvature {
  double uxx = 0, uyy = 0, utt = 0, vxx = 0, vyy = 0, vtt = 0, wind_tt = 0;
};

JetCurvature jet_curvature(double t_end) {
  JetCurvature c;
  const double e = 1e-3;
  const auto& f = jet();
  for (double t = 0.0; t <= t_end + 1e-9; t += 0.1) {
    for (double x = 0.0; x <= 10.0 + 1e-9; x += 0.05) {
      for (double y = -4.0; y <= 4.0 + 1e-9; y += 0.05) {
        const Vec2 f0 = f.jet_velocity(x, y, t);
        const Vec2 fxx = (1.0 / (e * e)) * (f.jet_velocity(x + e, y, t) + f.jet_velocity(x - e, y, t) - 2.0 * f0);
        const Vec2 fyy = (1.0 / (e * e)) * (f.jet_velocity(x, y + e, t) + f.jet_velocity(x, y - e, t) - 2.0 * f0);
        const Vec2 ftt = (1.0 / (e * e)) * (f.jet_velocity(x, y, t + e) + f.jet_velocity(x, y, t - e) - 2.0 * f0);
        c.uxx = std::max(c.uxx, std::abs(fxx.x));
        c.uyy = std::max(c.uyy, std::abs(fyy.x));
        c.utt = std::max(c.utt, std::abs(ftt.x));
        c.vxx = std::max(c.vxx, std::abs(fxx.y));
        c.vyy = std::max(c.vyy, std::abs(fyy.y));
        c.vtt = std::max(c.vtt, std::abs(ftt.y));
      }
    }
  }
  const auto& p = f.parameters();
  c.wind_tt = std::abs(p.W0) * (p.d * p.omega) * (p.d * p.omega);  // |W''(t)|, depth weight <= 1
  return c;
}



// ---------------------------------------------------------------------------------
// How far the arrival time of a fixed route can move when the current is off by
// at most eps (|c_file - c_jet| <= eps for every band mean, at every point and time).
//
// On a leg with unit direction e the ground speed is g = c.e + sqrt(V^2 - c_n^2),
// c_n = e x c. A current error dc changes g by at most |dc| K, K = 1 + |c_n| /
// sqrt(V^2 - c_n^2) (first order), so the pace 1/g by eps K / g^2. Along the leg
// the time error dt(s) also feeds back through the time dependence of the
// current: d(dt)/ds = -(g_t / g^2) dt + (pace error). By Gronwall, a leg flown
// on a fixed band moves its arrival by at most
//     G * delta_in + G * int eps K / g^2 ds,   G = exp(int |g_t| / g^2 ds),
// where delta_in is how far its departure moved. A leg flown on the best band
// of the table: min over bands moves by at most the max over the two bands the
// two fields pick (sandwich: min_B <= B(p_A) <= A(p_A) + d_A = min_A + d_A and
// vice versa). Summed over the legs this is a first-order bound; it is
// evaluated here along the jet's own trajectory (the integrals are taken with
// the analytic field, 400 RK4 steps per leg).
struct LegSensitivity {
  double growth = 1.0;  // G: how a departure delay grows over the leg
  double shift = 0.0;   // G * int eps K / g^2 ds: the arrival shift from the current error
};

LegSensitivity leg_sensitivity(Vec2 a, Vec2 b, double t0, const DiveProfile& band, double speed, double eps) {
  const double length = norm(b - a);
  const Vec2 e = (1.0 / length) * (b - a);
  const auto state = [&](double s, double t, double& g, double& k) {
    const Vec2 p = a + (s / length) * (b - a);
    const Vec2 c = jet().band_mean(p.x, p.y, band.climb_to, band.dive_to, t);
    const double c_n = cross(e, c);
    const double root = std::sqrt(speed * speed - c_n * c_n);
    g = dot(c, e) + root;
    k = 1.0 + std::abs(c_n) / root;
  };
  const auto pace = [&](double s, double t) {
    double g = 0, k = 0;
    state(s, t, g, k);
    return 1.0 / g;
  };
  const auto integrands = [&](double s, double t, double& error_term, double& growth_term) {
    double g = 0, k = 0, g_plus = 0, g_minus = 0, unused = 0;
    state(s, t, g, k);
    const double dt = 1e-5;
    state(s, t + dt, g_plus, unused);
    state(s, t - dt, g_minus, unused);
    error_term = eps * k / (g * g);
    growth_term = std::abs(g_plus - g_minus) / (2.0 * dt) / (g * g);
  };
  const int steps = 400;
  const double ds = length / steps;
  double t = t0;
  double error_integral = 0.0, growth_integral = 0.0;
  double e0 = 0, g0 = 0;
  integrands(0.0, t, e0, g0);
  for (int i = 0; i < steps; ++i) {
    const double s = i * ds;
    const double k1 = pace(s, t);
    const double k2 = pace(s + 0.5 * ds, t + 0.5 * ds * k1);
    const double k3 = pace(s + 0.5 * ds, t + 0.5 * ds * k2);
    const double k4 = pace(s + ds, t + ds * k3);
    t += ds / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    double e1 = 0, g1 = 0;
    integrands(s + ds, t, e1, g1);
    error_integral += 0.5 * ds * (e0 + e1);
    growth_integral += 0.5 * ds * (g0 + g1);
    e0 = e1;
    g0 = g1;
  }
  LegSensitivity out;
  out.growth = std::exp(growth_integral);
  out.shift = out.growth * error_integral;
  return out;
}

// The first-order bound on |arrival in the file's field - arrival in the jet's| of
// the route `points`, flown from `departs` (the jet's timeline) on the best band,
// which is profiles_a[i] in the jet and profiles_b[i] in the file.
double route_shift_bound(const std::vector<Vec2>& points, const std::vector<double>& departs,
                         const std::vector<int>& profiles_a, const std::vector<int>& profiles_b,
                         const std::vector<DiveProfile>& table, double speed, double eps) {
  double delta = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    double next = 0.0;
    for (int p : {profiles_a[i], profiles_b[i]}) {
      const LegSensitivity s =
          leg_sensitivity(points[i], points[i + 1], departs[i], table[static_cast<std::size_t>(p)], speed, eps);
      next = std::max(next, s.growth * delta + s.shift);
    }
    delta = next;
  }
  return delta;
}

std::vector<int> leg_profiles(const PlanResult& r) {
  std::vector<int> out;
  for (const Leg& leg : r.legs) out.push_back(leg.profile);
  return out;
}
std::vector<double> leg_departures(const PlanResult& r) {
  std::vector<double> out;
  for (const Leg& leg : r.legs) out.push_back(leg.depart);
  return out;
}

// The paper's dive behaviour: against the wind-driven surface layer a leg stays
// below it (climb_to >= z_surface = 15 m); with it, it flies in it. Legs during
// which the wind W(t) = W0 cos(d omega t) changes sign, or that run due north or
// south (the layer is then a cross current), are not classified.
enum class Wind { head, tail, mixed };
Wind wind_on_leg(const Leg& leg) {
  const auto& p = jet().parameters();
  const double w = p.d * p.omega;
  const double pi = std::acos(-1.0);
  // Zeros of W: t = (pi/2 + k pi) / w.
  const double k = std::ceil((leg.depart * w - pi / 2.0) / pi);
  const double zero = (pi / 2.0 + k * pi) / w;
  const double dx = leg.to.x - leg.from.x;
  if (zero < leg.arrive || std::abs(dx) < 1e-9 * leg.length) return Wind::mixed;
  return jet().wind_amplitude(0.5 * (leg.depart + leg.arrive)) * dx < 0.0 ? Wind::head : Wind::tail;
}

void expect_paper_dive_behaviour(const PlanResult& r, const std::string& what) {
  const double z_surface = jet().parameters().z_surface;
  int head = 0, tail = 0;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& leg = r.legs[i];
    const Wind w = wind_on_leg(leg);
    if (w == Wind::head) {
      ++head;
      EXPECT_GE(leg.climb_to, z_surface) << what << ": leg " << i << " flies into the headwind layer";
    } else if (w == Wind::tail) {
      ++tail;
      EXPECT_LT(leg.climb_to, z_surface) << what << ": leg " << i << " does not use the tailwind layer";
    }
  }
  EXPECT_GE(head, 3) << what;
  EXPECT_GE(tail, 3) << what;
}

// ---------------------------------------------------------------------------------
// Lofoten (the Nordic-4km ROMS subset): land, bottom and C-grid velocities.

const std::string nordic_file = shared_data("Nordic_subset.nc");
const std::string arctic_file = shared_data("Arctic20_1to5Feb_2016.nc");

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

struct LofotenSpec {
  double lon_min = 12.6, lon_max = 15.0, lat_min = 66.8, lat_max = 67.9;
  // In water on either side of the peninsula at 67.3 N, 14.4-15.0 E (the straight
  // line crosses it: the route goes round by the west), 31 km apart.
  GeoPoint start{14.5, 67.5};
  GeoPoint goal{14.8, 67.25};
  std::string time = "2016-02-02T12:00:00Z";
  std::string file = nordic_file;
};

// The paper's dive profiles, a 0.35 m/s glider keeping 10 m off the bottom, a 2 km grid.
std::string lofoten_xml(const LofotenSpec& s) {
  std::ostringstream x;
  x << "<mission name=\"lofoten\">\n"
    << "  <region lon_min=\"" << number_text(s.lon_min) << "\" lon_max=\"" << number_text(s.lon_max)
    << "\" lat_min=\"" << number_text(s.lat_min) << "\" lat_max=\"" << number_text(s.lat_max) << "\"/>\n"
    << "  <start lon=\"" << number_text(s.start.lon) << "\" lat=\"" << number_text(s.start.lat) << "\" time=\""
    << s.time << "\"/>\n"
    << "  <goal lon=\"" << number_text(s.goal.lon) << "\" lat=\"" << number_text(s.goal.lat) << "\"/>\n"
    << "  <grid sectors=\"3\" spacing=\"2000\"/>\n"
    << "  <vehicle speed=\"0.35\" bottom_margin=\"10\"/>\n"
    << "  <dive_profiles z_min=\"0\" z_max=\"200\" z_climb_to_max=\"40\" z_min_range=\"50\"\n"
    << "                 n_climb_to_levels=\"4\" n_dive_to_levels=\"6\"/>\n"
    << "  <current model=\"netcdf\"><file path=\"" << s.file << "\"/></current>\n"
    << "</mission>\n";
  return x.str();
}

// examples/lofoten-roms.xml when the repository has it, else the mission above.
std::string lofoten_mission(const Scratch& dir, bool* own = nullptr) {
  const std::string example = auvplan::testing::source_path("examples/lofoten-roms.xml");
  if (own) *own = !fs::exists(example);
  if (fs::exists(example)) return example;
  const std::string path = dir.file("lofoten.xml");
  write_text(path, lofoten_xml(LofotenSpec{}));
  return path;
}

LocalFrame frame_of(const Mission& m) { return LocalFrame(m.geodetic->origin.lon, m.geodetic->origin.lat); }

// Expects an InputError whose message has every one of `parts`.
template <class F>
void expect_input_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const std::string& p : parts) EXPECT_TRUE(contains(e.what(), p)) << "'" << p << "' not in: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
  }
}

}  // namespace

// ================================ the jet as a forecast ================================

class JetForecast : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new Scratch("jet");
    lattice_ = new JetLattice;
    write_jet_forecast(dir_->file("jet.nc"), *lattice_, 0, lattice_->records);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete lattice_;
    dir_ = nullptr;
    lattice_ = nullptr;
  }
  static Scratch* dir_;
  static JetLattice* lattice_;
};
Scratch* JetForecast::dir_ = nullptr;
JetLattice* JetForecast::lattice_ = nullptr;


// The paper's mission planned on its jet and on the jet written to a CF file
// (h = 0.1, dt = 0.25, 12 z-levels; 111 x 91 nodes, 41 records).
//
// Interpolation error. Bilinear in x, y and linear in t of f has error
//   |err| <= hx^2/8 max|f_xx| + hy^2/8 max|f_yy| + dt^2/8 max|f_tt|,
// and the vertical interpolant is exact (the layer is linear between the levels,
// zero below 15 m; the jet does not depend on depth), which band means keep.
// Sampled over the region and t = 0..10 (plus 20 % for the sampling):
//   u: |u_xx| <= 1.30, |u_yy| <= 2.00, |u_tt| <= 0.050, wind |W''| <= W0 (d omega)^2 = 0.32
//   v: |v_xx| <= 1.73, |v_yy| <= 0.96, |v_tt| <= 0.057
// so eps_u = 1.2 (0.01/8 (1.30 + 2.00) + 0.0625/8 0.050) + 0.0625/8 0.32 = 7.9e-3,
//    eps_v = 1.2 (0.01/8 (1.73 + 0.96) + 0.0625/8 0.057) = 4.6e-3, eps = |(eps_u, eps_v)| = 9.1e-3.
// Travel time. Both plans run on the same grid, so each field's optimum is at
// most the other's route flown in it (T_file <= E_file(route_jet), T_jet <=
// E_jet(route_file)), and |T_file - T_jet| <= max over the two routes of how
// far a fixed route's arrival moves (route_shift_bound above: 9.0e-2 on the
// paper's route, 1.1e-2 relative; the growth factors G stay below 1.05), times
// 1.25 for the terms of second order in eps / V (eps / V = 0.018), plus 1e-5
// relative for the two integrations: 0.112, 1.4e-2 relative. (A plain eps /
// ground speed, 1.33, would say 6.9e-3 relative; it ignores crabbing and the
// time shift.) Measured: 4.7e-3, 5.8e-4 relative.
TEST_F(JetForecast, PaperMissionMatchesTheAnalyticJetWithinTheInterpolationBound) {
  const Planner analytic(auvplan::read_mission(auvplan::testing::source_path("examples/paper-meandering-jet.xml")));
  write_text(dir_->file("paper-netcdf.xml"), jet_forecast_mission({dir_->file("jet.nc")}));
  const Planner forecast(auvplan::read_mission(dir_->file("paper-netcdf.xml")));
  ASSERT_EQ(forecast.mission().time_origin_epoch, epoch_2000);
  ASSERT_EQ(forecast.field().model_name(), "netcdf");
  // Graph routes: each is the optimum of its field's graph, which the bound needs.
  auvplan::PlanRequest graph_only;
  graph_only.refine = false;
  const PlanResult a = analytic.plan(graph_only);
  const PlanResult b = forecast.plan(graph_only);
  ASSERT_EQ(a.status, SearchStatus::ok);
  ASSERT_EQ(b.status, SearchStatus::ok);
  // The same grid: every vertex of the region has data.
  EXPECT_EQ(b.stats.nodes_dropped, 0u);
  EXPECT_EQ(b.stats.grid_nodes, a.stats.grid_nodes);

  // The current error bound, and a check that it holds.
  const JetCurvature c = jet_curvature(10.0);
  const JetLattice& l = *lattice_;
  const double eps_u = 1.2 * (l.h * l.h / 8.0 * (c.uxx + c.uyy) + l.dt * l.dt / 8.0 * c.utt) + l.dt * l.dt / 8.0 * c.wind_tt;
  const double eps_v = 1.2 * (l.h * l.h / 8.0 * (c.vxx + c.vyy) + l.dt * l.dt / 8.0 * c.vtt);
  const double eps = std::hypot(eps_u, eps_v);
  {
    std::uint64_t state = auvplan::testing::test_seed();
    const auto uniform = [&state](double lo, double hi) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    double worst_u = 0.0, worst_v = 0.0;
    for (int n = 0; n < 4000; ++n) {
      const double x = uniform(0.0, 10.0), y = uniform(-4.0, 4.0), t = uniform(0.0, 10.0);
      const double top = uniform(0.0, 40.0), bottom = top + uniform(0.0, 160.0);
      const Vec2 got = forecast.field().band_mean(x, y, top, bottom, t);
      const Vec2 want = jet().band_mean(x, y, top, bottom, t);
      worst_u = std::max(worst_u, std::abs(got.x - want.x));
      worst_v = std::max(worst_v, std::abs(got.y - want.y));
    }
    EXPECT_LE(worst_u, eps_u);
    EXPECT_LE(worst_v, eps_v);
    std::printf("current error: u %.2e (bound %.2e), v %.2e (bound %.2e)\n", worst_u, eps_u, worst_v, eps_v);
  }

  // Each optimum is no slower than the other field's route flown in it.
  const std::vector<Vec2> route_a = auvplan::route_positions(a);
  const std::vector<Vec2> route_b = auvplan::route_positions(b);
  const PlanResult b_on_a = forecast.evaluate(route_a);
  const PlanResult a_on_b = analytic.evaluate(route_b);
  ASSERT_EQ(b_on_a.status, SearchStatus::ok);
  ASSERT_EQ(a_on_b.status, SearchStatus::ok);
  EXPECT_LE(b.arrival_time, b_on_a.arrival_time * (1.0 + 1e-6));
  EXPECT_LE(a.arrival_time, a_on_b.arrival_time * (1.0 + 1e-6));

  const double speed = analytic.mission().vehicle.speed;
  const auto& table = analytic.profiles();
  const double shift_a = route_shift_bound(route_a, leg_departures(a), leg_profiles(a), leg_profiles(b_on_a), table, speed, eps);
  const double shift_b =
      route_shift_bound(route_b, leg_departures(a_on_b), leg_profiles(a_on_b), leg_profiles(b), table, speed, eps);
  const double bound = 1.25 * std::max(shift_a, shift_b) + 1e-5 * a.travel_time;
  const double error = std::abs(b.travel_time - a.travel_time);
  std::printf("travel time: jet %.9f, file %.9f, |difference| %.3e (%.2e relative); bound %.3e (%.2e relative); "
              "eps / ground speed: %.2e relative\n",
              a.travel_time, b.travel_time, error, error / a.travel_time, bound, bound / a.travel_time,
              eps / (a.distance / a.travel_time));
  EXPECT_LE(error, bound);
  EXPECT_GT(error, 0.0);  // the file is an approximation: equal times would mean the jet was not read

  // The same dive behaviour: against the surface layer below it, with it in it.
  expect_paper_dive_behaviour(a, "jet");
  expect_paper_dive_behaviour(b, "file");
  if (route_a == route_b) {
    for (std::size_t i = 0; i < a.legs.size(); ++i) {
      EXPECT_EQ(a.legs[i].climb_to < 15.0, b.legs[i].climb_to < 15.0) << "leg " << i;
    }
  }
}

// The forecast split into files of a few records (and one of a single record),
// given in any order, gives the route of the joined file, bit for bit.
TEST_F(JetForecast, SplitFilesGiveTheJoinedFilesRoute) {
  const JetLattice& l = *lattice_;
  std::vector<std::string> parts;
  for (std::size_t first = 0; first < l.records; first += 5) {
    const std::size_t count = std::min<std::size_t>(5, l.records - first);
    parts.push_back(dir_->file("part" + std::to_string(first) + ".nc"));
    write_jet_forecast(parts.back(), l, first, count);
  }
  ASSERT_EQ(parts.size(), 9u);  // 8 x 5 records and the last one alone
  std::vector<std::string> shuffled = parts;
  std::rotate(shuffled.begin(), shuffled.begin() + 4, shuffled.end());
  std::swap(shuffled[0], shuffled[3]);
  write_text(dir_->file("joined.xml"), jet_forecast_mission({dir_->file("jet.nc")}));
  write_text(dir_->file("split.xml"), jet_forecast_mission(shuffled));
  const PlanResult joined = Planner(auvplan::read_mission(dir_->file("joined.xml"))).plan();
  const PlanResult split = Planner(auvplan::read_mission(dir_->file("split.xml"))).plan();
  ASSERT_EQ(joined.status, SearchStatus::ok);
  ASSERT_EQ(split.status, SearchStatus::ok);
  EXPECT_EQ(split.arrival_time, joined.arrival_time);
  ASSERT_EQ(split.legs.size(), joined.legs.size());
  for (std::size_t i = 0; i < joined.legs.size(); ++i) {
    EXPECT_EQ(split.legs[i].from, joined.legs[i].from) << i;
    EXPECT_EQ(split.legs[i].to, joined.legs[i].to) << i;
    EXPECT_EQ(split.legs[i].depart, joined.legs[i].depart) << i;
    EXPECT_EQ(split.legs[i].arrive, joined.legs[i].arrive) << i;
    EXPECT_EQ(split.legs[i].profile, joined.legs[i].profile) << i;
    EXPECT_EQ(split.legs[i].dive_to, joined.legs[i].dive_to) << i;
  }
  EXPECT_EQ(split.stats.edges_evaluated, joined.stats.edges_evaluated);
}


// ================================ Lofoten: land and bottom ================================

namespace {

struct LegClearance {
  bool in_water = true;
  double shallowest = std::numeric_limits<double>::infinity();  // least water depth at 201 points (m)
  double at = 0.0;                                                // where, as a fraction of the leg
};

LegClearance leg_clearance(const CurrentField& field, const Leg& leg) {
  LegClearance c;
  for (int k = 0; k <= 200; ++k) {
    const Vec2 p = leg.from + (k / 200.0) * (leg.to - leg.from);
    if (!field.is_water(p.x, p.y)) c.in_water = false;
    const double depth = field.water_depth(p.x, p.y);
    if (depth < c.shallowest) {
      c.shallowest = depth;
      c.at = k / 200.0;
    }
  }
  return c;
}

}  // namespace

// examples/lofoten-roms.xml (or, without it, the mission above): no leg crosses
// land, every band keeps the bottom margin and the least band width. The
// margin is checked against the field's own water depth at 201 points of each
// leg (BottomMarginHoldsAllAlongEachLeg below checks it on a mission of its own).
TEST(LofotenForecast, RoutesStayInTheWaterAndOffTheBottom) {
  const Scratch dir("lofoten");
  bool own = false;
  const std::string path = lofoten_mission(dir, &own);
  const Planner planner(auvplan::read_mission(path));
  const Mission& m = planner.mission();
  ASSERT_TRUE(m.geodetic.has_value());
  ASSERT_TRUE(m.dive_profiles.has_value());
  const PlanResult r = planner.plan();
  ASSERT_EQ(r.status, SearchStatus::ok) << path;
  ASSERT_FALSE(r.legs.empty());
  EXPECT_GT(r.stats.nodes_dropped, 0u);  // land vertices are off the grid
  const CurrentField& field = planner.field();
  const double margin = m.vehicle.bottom_margin;
  const double min_range = m.dive_profiles->z_min_range;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& leg = r.legs[i];
    const LegClearance c = leg_clearance(field, leg);
    EXPECT_TRUE(c.in_water) << "leg " << i << " crosses land";
    EXPECT_LE(leg.dive_to, c.shallowest - margin + 1e-6) << "leg " << i << " dives into the bottom";
    EXPECT_LE(leg.dive_to, m.dive_profiles->z_max);
    EXPECT_GE(leg.dive_to - leg.climb_to, min_range - 1e-9) << "leg " << i;
    EXPECT_GE(leg.climb_to, 0.0);
  }
  if (own) {
    // The straight line crosses the peninsula: the route had to go round it.
    int on_land = 0;
    for (int k = 0; k <= 200; ++k) {
      const Vec2 p = m.start + (k / 200.0) * (m.goal - m.start);
      on_land += field.is_water(p.x, p.y) ? 0 : 1;
    }
    EXPECT_GT(on_land, 50);
    EXPECT_GT(r.distance, 1.3 * norm(m.goal - m.start));
  }
}

// The NetCDF kernel's lockstep integration (expect_lockstep_equals_alone) on
// edges of the Lofoten grid: tabulated bands, bands the bottom clips or
// forbids (only some profiles fly), land (none does).
TEST(LofotenForecast, LockstepProfilesEqualOneAtATime) {
  const Scratch dir("lofoten-lockstep");
  const Planner planner(auvplan::read_mission(lofoten_mission(dir)));
  const Mission& m = planner.mission();
  const std::uint64_t seed = auvplan::testing::test_seed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed + 11);
  std::uniform_real_distribution<double> ux(m.region.x_min, m.region.x_max), uy(m.region.y_min, m.region.y_max),
      ua(0.0, 2.0 * std::numbers::pi), ut(0.0, 12.0 * 3600.0);
  auvplan::testing::LockstepCounts total;
  int some_fly = 0;  // edges where only some profiles fly
  int none_fly = 0;
  for (int i = 0; i < 60; ++i) {
    SCOPED_TRACE("edge " + std::to_string(i));
    const Vec2 a{ux(rng), uy(rng)};
    const double angle = ua(rng);
    const Vec2 b{a.x + m.grid.spacing * std::cos(angle), a.y + m.grid.spacing * std::sin(angle)};
    const auto counts = auvplan::testing::expect_lockstep_equals_alone(planner.traverser(), a, b, m.start_time + ut(rng));
    total.finite += counts.finite;
    total.cut += counts.cut;
    const std::size_t n = planner.profiles().size();
    some_fly += counts.finite > 0 && static_cast<std::size_t>(counts.finite) < n ? 1 : 0;
    none_fly += counts.finite == 0 ? 1 : 0;
  }
  EXPECT_GT(total.finite, 100);
  EXPECT_GT(total.cut, 10);
  EXPECT_GT(some_fly, 0);
  EXPECT_GT(none_fly, 0);
}

// The bottom margin holds all along a leg: dive_to <= (least water depth on the
// leg) - bottom_margin. (Regression: the traverser once clipped the band at the
// least depth of samples about 1 km apart, and the bilinear depth between two
// samples can be lower than both; on this mission leg 4 kept 9.55 m of a 10 m
// margin. It now clips at the shallowest corner of every cell it samples.)
TEST(LofotenForecast, BottomMarginHoldsAllAlongEachLeg) {
  const Scratch dir("lofoten_bottom");
  write_text(dir.file("lofoten.xml"), lofoten_xml(LofotenSpec{}));
  const Planner planner(auvplan::read_mission(dir.file("lofoten.xml")));
  const PlanResult r = planner.plan();
  ASSERT_EQ(r.status, SearchStatus::ok);
  const double margin = planner.mission().vehicle.bottom_margin;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const LegClearance c = leg_clearance(planner.field(), r.legs[i]);
    EXPECT_LE(r.legs[i].dive_to, c.shallowest - margin + 1e-6)
        << "leg " << i << " (" << r.legs[i].from.x << ", " << r.legs[i].from.y << ") -> (" << r.legs[i].to.x << ", "
        << r.legs[i].to.y << "): " << c.shallowest << " m of water at " << c.at << " of the leg";
  }
}

// The refined robust route keeps to the water and off the bottom in every
// scenario, as a single-scenario route does (regression: the robust
// refinement once checked its legs for land only at the traverser's samples).
TEST(LofotenForecast, RefinedRobustRouteStaysInTheWaterAndOffTheBottom) {
  const Scratch dir("lofoten_robust");
  const std::string current = "model=\"netcdf\"><file path=\"" + nordic_file + "\"/></current>\n";
  write_text(dir.file("k2.xml"),
             "<mission name=\"lofoten-two-days\">\n"
             "  <region lon_min=\"12.7\" lon_max=\"13.9\" lat_min=\"66.8\" lat_max=\"67.35\"/>\n"
             "  <start lon=\"13.45\" lat=\"66.95\" time=\"2016-02-02T12:00:00Z\"/>\n"
             "  <goal lon=\"13.0\" lat=\"67.2\"/>\n"
             "  <grid sectors=\"3\" spacing=\"8000\"/>\n"
             "  <vehicle speed=\"0.35\" bottom_margin=\"10\"/>\n"
             "  <dive_profiles z_min=\"0\" z_max=\"200\" z_climb_to_max=\"40\" z_min_range=\"50\"\n"
             "                 n_climb_to_levels=\"4\" n_dive_to_levels=\"6\"/>\n"
             "  <scenarios objective=\"worst\">\n"
             "    <current name=\"day-1\" record=\"0\" " + current +
             "    <current name=\"day-2\" record=\"1\" " + current +
             "  </scenarios>\n"
             "</mission>\n");
  const Mission m = auvplan::read_mission(dir.file("k2.xml"));
  const PlanResult r = auvplan::ScenarioPlanner(m).plan();
  ASSERT_EQ(r.status, SearchStatus::ok);
  ASSERT_FALSE(r.legs.empty());
  EXPECT_LT(r.travel_time, r.graph_travel_time);  // the route was refined
  for (std::size_t k = 0; k < 2; ++k) {
    const Planner one(auvplan::scenario_mission(m, k));
    for (std::size_t i = 0; i < r.legs.size(); ++i) {
      const LegClearance c = leg_clearance(one.field(), r.legs[i]);
      EXPECT_TRUE(c.in_water) << "scenario " << k << ", leg " << i << " crosses land";
      EXPECT_LE(r.legs[i].dive_to, c.shallowest - m.vehicle.bottom_margin + 1e-6)
          << "scenario " << k << ", leg " << i << ": " << c.shallowest << " m of water at " << c.at;
    }
  }
}

TEST(LofotenForecast, StartOnLandAndGoalOutsideTheDataNameTheMissionAndThePoint) {
  const Scratch dir("lofoten_land");
  const LofotenSpec spec;
  write_text(dir.file("ok.xml"), lofoten_xml(spec));
  const Planner planner(auvplan::read_mission(dir.file("ok.xml")));
  const LocalFrame frame = frame_of(planner.mission());
  // A land point of the region (Lofoten's islands, the mainland), on a 0.1 x 0.05 degree lattice.
  std::optional<GeoPoint> land;
  for (int i = 0; i <= 24 && !land; ++i) {
    for (int j = 0; j <= 22 && !land; ++j) {
      const GeoPoint g{std::round((spec.lon_min + 0.1 * i) * 100.0) / 100.0,
                       std::round((spec.lat_min + 0.05 * j) * 100.0) / 100.0};
      const Vec2 p = frame.to_frame(g);
      if (!planner.field().is_water(p.x, p.y)) land = g;
    }
  }
  ASSERT_TRUE(land.has_value());
  {
    LofotenSpec s = spec;
    s.start = *land;
    const std::string path = dir.file("start-on-land.xml");
    write_text(path, lofoten_xml(s));
    expect_input_error([&] { (void)Planner(auvplan::read_mission(path)); },
                       {path, "<start lon=\"" + number_text(land->lon) + "\" lat=\"" + number_text(land->lat) + "\">",
                        "on land or outside the current data", nordic_file});
  }
  {
    // A region reaching west of the file's footprint (12.3 E at the most), the goal there.
    LofotenSpec s = spec;
    s.lon_min = 11.0;
    s.goal = {11.5, 67.3};
    const std::string path = dir.file("goal-outside.xml");
    write_text(path, lofoten_xml(s));
    expect_input_error([&] { (void)Planner(auvplan::read_mission(path)); },
                       {path, "<goal lon=\"11.5\" lat=\"67.3\">", "outside the current data"});
  }
}

// ================================ Arctic z-levels through the CLI ================================

TEST(ArcticForecast, JsonSummaryHasLonLatPositionsAndUtcTimes) {
  const Scratch dir("arctic");
  const std::string mission = dir.file("arctic.xml");
  write_text(mission, std::string(R"(<mission name="barents">
  <region lon_min="19.5" lon_max="21.5" lat_min="72.0" lat_max="72.8"/>
  <start lon="20" lat="72.2" time="2016-02-01T12:00:00Z"/>
  <goal lon="21" lat="72.6"/>
  <grid sectors="3" spacing="5000"/>
  <vehicle speed="0.35" bottom_margin="10"/>
  <dive_profiles z_min="0" z_max="200" z_climb_to_max="40" z_min_range="50" n_climb_to_levels="4" n_dive_to_levels="6"/>
  <current model="netcdf"><file path=")") + arctic_file + R"("/></current>
</mission>
)");
  const auto run = run_cli({"plan", mission, "--json", "-q"});
  ASSERT_EQ(run.code, 0) << describe(run);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j.at("status"), "ok");
  const double start_epoch = auvplan::parse_iso8601_utc("2016-02-01T12:00:00Z", "test");
  EXPECT_EQ(j.at("start_utc").get<std::string>().substr(0, 19), "2016-02-01T12:00:00");
  const auto& legs = j.at("legs");
  ASSERT_GE(legs.size(), 5u);
  // Positions are [lon, lat]: the first leg leaves the start, the last reaches the goal.
  EXPECT_NEAR(legs.front().at("from")[0].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(legs.front().at("from")[1].get<double>(), 72.2, 1e-9);
  EXPECT_NEAR(legs.back().at("to")[0].get<double>(), 21.0, 1e-9);
  EXPECT_NEAR(legs.back().at("to")[1].get<double>(), 72.6, 1e-9);
  const auto iso = [](const std::string& text) {
    // YYYY-MM-DDTHH:MM:SS[.fff]Z with the fields in range.
    if (text.size() < 20 || text.back() != 'Z' || text[4] != '-' || text[7] != '-' || text[10] != 'T' ||
        text[13] != ':' || text[16] != ':') {
      return false;
    }
    const double second = std::stod(text.substr(17, text.size() - 18));
    return std::stoi(text.substr(11, 2)) < 24 && std::stoi(text.substr(14, 2)) < 60 && second >= 0.0 && second < 60.0;
  };
  double previous = 0.0;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const auto& leg = legs[i];
    for (const char* key : {"from", "to"}) {
      const double lon = leg.at(key)[0].get<double>(), lat = leg.at(key)[1].get<double>();
      EXPECT_GE(lon, 19.5 - 1e-9) << i;
      EXPECT_LE(lon, 21.5 + 1e-9) << i;
      EXPECT_GE(lat, 72.0 - 1e-9) << i;
      EXPECT_LE(lat, 72.8 + 1e-9) << i;
    }
    if (i > 0) {
      EXPECT_EQ(leg.at("from"), legs[i - 1].at("to"));
    }
    const double depart = leg.at("depart").get<double>(), arrive = leg.at("arrive").get<double>();
    EXPECT_EQ(depart, previous) << i;
    EXPECT_GT(arrive, depart) << i;
    previous = arrive;
    for (const auto& [key, seconds] : {std::pair{"depart_utc", depart}, std::pair{"arrive_utc", arrive}}) {
      const std::string text = leg.at(key).get<std::string>();
      EXPECT_TRUE(iso(text)) << text;
      EXPECT_NEAR(auvplan::parse_iso8601_utc(text, key) - start_epoch, seconds, 0.5e-3 + 1e-6) << key << " " << i;
    }
  }
  EXPECT_EQ(j.at("arrival_time").get<double>(), previous);
  EXPECT_NEAR(auvplan::parse_iso8601_utc(j.at("arrival_utc").get<std::string>(), "arrival_utc") - start_epoch, previous,
              0.5e-3 + 1e-6);
  // 2016-02-01T12Z + about two days: inside the file's records (to 2016-02-05T12Z).
  EXPECT_GT(previous, 86400.0);
  EXPECT_LT(previous, 4.0 * 86400.0);
}

// The JSON's UTC times carry milliseconds; a time just under a whole minute
// must not print as second 60.
// Regression: format_iso8601_utc(epoch, 3) once printed the seconds with %06.3f after
// splitting off hours and minutes unrounded, so 12:00:59.9996 prints as
// "2016-02-01T12:00:60.000Z" (src/io/geo_frame.cpp); a leg time that falls
// within half a millisecond of a whole minute gets an invalid ISO 8601 time.
TEST(ArcticForecast, UtcTimesWithMillisecondsNeverShowSecond60) {
  const double t = auvplan::parse_iso8601_utc("2016-02-01T12:00:00Z", "test") + 59.9996;
  EXPECT_EQ(auvplan::format_iso8601_utc(t, 3), "2016-02-01T12:01:00.000Z");
}

// ================================ bad forecast files through the CLI ================================

namespace {

// A small CF file on 1-D lon/lat axes off Lofoten with time units `time_units`.
void write_lonlat_forecast(const std::string& path, const std::string& time_units) {
  NcWriter o(path);
  o.dimension("time", 2);
  o.dimension("depth", 2);
  o.dimension("lat", 15);
  o.dimension("lon", 17);
  o.variable("lon", {"lon"}, {{"standard_name", "longitude"}, {"units", "degrees_east"}});
  o.variable("lat", {"lat"}, {{"standard_name", "latitude"}, {"units", "degrees_north"}});
  o.variable("depth", {"depth"}, {{"standard_name", "depth"}, {"units", "m"}, {"positive", "down"}});
  o.variable("time", {"time"}, {{"standard_name", "time"}, {"units", time_units}});
  o.variable("uo", {"time", "depth", "lat", "lon"}, {{"standard_name", "eastward_sea_water_velocity"}, {"units", "m s-1"}});
  o.variable("vo", {"time", "depth", "lat", "lon"}, {{"standard_name", "northward_sea_water_velocity"}, {"units", "m s-1"}});
  o.end_definitions();
  std::vector<double> lon(17), lat(15);
  for (std::size_t i = 0; i < lon.size(); ++i) lon[i] = 12.0 + 0.25 * static_cast<double>(i);
  for (std::size_t j = 0; j < lat.size(); ++j) lat[j] = 66.6 + 0.1 * static_cast<double>(j);
  o.put("lon", lon);
  o.put("lat", lat);
  o.put("depth", {0.0, 300.0});
  o.put("time", {0.0, 1.0});
  o.put("uo", std::vector<double>(2 * 2 * 15 * 17, 0.1));
  o.put("vo", std::vector<double>(2 * 2 * 15 * 17, -0.05));
  o.close();
}

}  // namespace

TEST(BadForecastFiles, EachExitsTwoNamingTheFileAndWritesNothing) {
  const Scratch dir("bad_files");
  const Scratch out("bad_files_out");
  const std::string text_file = dir.file("notes.nc");
  write_text(text_file, "this is a text file, not NetCDF\n");
  const std::string truncated = dir.file("nordic_cut.nc");
  {
    std::string bytes = read_text(nordic_file);
    ASSERT_GT(bytes.size(), 1000u);
    bytes.resize(bytes.size() * 6 / 10);
    write_text(truncated, bytes);
  }
  const std::string truncated_late = dir.file("nordic_cut_late.nc");
  {
    std::string bytes = read_text(nordic_file);
    bytes.resize(bytes.size() * 95 / 100);
    write_text(truncated_late, bytes);
  }
  const std::string no_velocity = dir.file("temperature.nc");
  {
    NcWriter o(no_velocity);
    o.dimension("lat", 3);
    o.dimension("lon", 3);
    o.variable("lat", {"lat"}, {{"standard_name", "latitude"}, {"units", "degrees_north"}});
    o.variable("lon", {"lon"}, {{"standard_name", "longitude"}, {"units", "degrees_east"}});
    o.variable("temp", {"lat", "lon"}, {{"standard_name", "sea_water_temperature"}});
    o.end_definitions();
    o.put("lat", {66.8, 67.3, 67.9});
    o.put("lon", {12.6, 13.8, 15.0});
    o.put("temp", std::vector<double>(9, 4.0));
    o.close();
  }
  const std::string bad_time = dir.file("badtime.nc");
  write_lonlat_forecast(bad_time, "fortnights since the flood");
  {
    // The same file with good units plans (the mission itself is fine).
    const std::string good = dir.file("goodtime.nc");
    write_lonlat_forecast(good, "days since 2016-02-02 00:00:00");
    LofotenSpec s;
    s.file = good;
    write_text(dir.file("good.xml"), lofoten_xml(s));
    const Planner p(auvplan::read_mission(dir.file("good.xml")));
    EXPECT_TRUE(p.field().is_water(p.mission().start.x, p.mission().start.y));
  }

  struct Case {
    std::string name;
    LofotenSpec spec;
    std::vector<std::string> parts;  // in the message, besides the file
  };
  std::vector<Case> cases;
  {
    LofotenSpec s;
    s.file = text_file;
    cases.push_back({"text file", s, {"not a readable NetCDF file"}});
    s.file = truncated;
    cases.push_back({"truncated", s, {"truncated"}});  // netCDF-4: the HDF5 file does not open
    s.file = truncated_late;
    cases.push_back({"truncated late", s, {"truncated"}});
    s.file = no_velocity;
    cases.push_back({"no velocity", s, {"variable 'u'", "velocity"}});
    s.file = bad_time;
    cases.push_back({"time units", s, {"variable 'time'", "fortnights"}});
  }
  {
    LofotenSpec s;  // the Norwegian Sea far south-west of the subset
    s.lon_min = 2.0, s.lon_max = 4.0, s.lat_min = 62.0, s.lat_max = 63.0;
    s.start = {2.5, 62.5};
    s.goal = {3.5, 62.5};
    cases.push_back({"region outside", s, {"variable 'lon_rho/lat_rho'", "outside the file's footprint"}});
  }
  {
    LofotenSpec s;
    s.time = "2016-01-15T00:00:00Z";
    cases.push_back({"start before the records", s, {"'ocean_time' (time)", "outside", "2016-02-02T12:00:00Z"}});
    s.time = "2016-02-05T00:00:00Z";
    cases.push_back({"start after the records", s, {"'ocean_time' (time)", "outside"}});
  }
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string mission = dir.file("bad" + std::to_string(n++) + ".xml");
    write_text(mission, lofoten_xml(c.spec));
    const auto run = run_cli({"plan", mission, "-o", out.file("route.xml"), "--export", "kml:" + out.file("route.kml"), "-q"});
    EXPECT_EQ(run.code, 2) << describe(run);
    EXPECT_TRUE(contains(run.err, c.spec.file)) << run.err;
    EXPECT_TRUE(contains(run.err, mission)) << run.err;
    for (const std::string& p : c.parts) EXPECT_TRUE(contains(run.err, p)) << "'" << p << "' not in: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;  // one line
    EXPECT_TRUE(run.out.empty()) << run.out;
    EXPECT_TRUE(out.entries().empty());  // no result, no export, no temporary file
  }
}
