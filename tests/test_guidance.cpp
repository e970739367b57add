// The Slocum guidance model (auvplan/guidance.hpp): closed forms of the
// surfacing schedule in uniform currents, no current = ideal + surface time,
// the waypoint radius, a current too strong to fly against, and agreement
// with an independent fine-step simulation of the same rules in a jet.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "auvplan/auvplan.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/refine.hpp"
#include "band_swap_field.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;

// A current of the test's own, depth-independent unless `shear` is set.
class TestField final : public CurrentField {
 public:
  enum class Kind { uniform, jet };
  TestField(Kind kind, Vec2 c) : kind_(kind), c_(c) {}
  Vec2 velocity(double, double y, double z, double) const override {
    if (kind_ == Kind::uniform) return {c_.x + shear_ * z, c_.y};
    // Background -0.15 m/s, a +0.20 m/s jet along x of half-width 1300 m at y = 0.
    const double s = 1.0 / std::cosh(y / 1300.0);
    return {-0.15 + 0.35 * s * s, 0.0};
  }
  Vec2 band_mean(double x, double y, double top, double bottom, double t) const override {
    return velocity(x, y, 0.5 * (top + bottom), t);  // exact for fields linear in z
  }
  double speed_bound(const Region&) const override { return 1.0; }
  DepthRange depth_range() const override { return {0.0, 200.0}; }
  std::string model_name() const override { return "test"; }
  double shear_ = 0.0;  // du/dz (1/s)

 private:
  Kind kind_;
  Vec2 c_;
};

GuidanceConfig slocum() {
  GuidanceConfig c;
  c.model = GuidanceModel::slocum;
  return c;
}

GuidedRoute route_of(std::vector<Vec2> points) {
  GuidedRoute r;
  r.waypoints = std::move(points);
  r.bands.assign(r.waypoints.size() - 1, DiveProfile{0.0, 200.0});
  return r;
}

GuidanceLimits limits(double speed, double limit = 1e7) {
  GuidanceLimits l;
  l.vehicle_speed = speed;
  l.time_limit = limit;
  return l;
}

TEST(Guidance, NoCurrentIsIdealPlusSurfaceTime) {
  const TestField field(TestField::Kind::uniform, {0.0, 0.0});
  const double V = 0.3;
  const GuidanceConfig c = slocum();
  // Collinear waypoints; the glider surfaces at each (surface_at_waypoints).
  const GuidedRoute route = route_of({{0, 0}, {10000, 0}, {20000, 0}, {30000, 0}});
  const GuidedFlight f = fly_guided(field, c, route, 0.0, limits(V));
  ASSERT_TRUE(f.reached) << f.reason_message;
  // Closed form: each leg starts where the last was reached (radius R short
  // of its waypoint) and is reached R short of the next; a surfacing every
  // full surface interval, and one at each intermediate waypoint.
  const double R = c.waypoint_radius;
  double t = 0.0, x = 0.0;
  int surfacings = 0;
  for (int k = 1; k <= 3; ++k) {
    const double dive = (10000.0 * k - R - x) / V;
    const int intervals = static_cast<int>(std::floor(dive / c.surface_interval));
    surfacings += intervals + (k < 3 ? 1 : 0);
    t += dive;
    x = 10000.0 * k - R;
  }
  EXPECT_NEAR(f.travel_time, t + surfacings * c.surface_time, 1e-6 * t);
  EXPECT_NEAR(f.time_at_surface, surfacings * c.surface_time, 1e-9);
  EXPECT_EQ(f.surfacings.size(), static_cast<std::size_t>(surfacings + 1));  // + the arrival
  EXPECT_EQ(f.surfacings.back().reason, "goal");
  // The ideal vehicle takes 30000 / V: guided = ideal - R / V (the last radius) + surface time.
  EXPECT_NEAR(f.travel_time, 30000.0 / V - R / V + f.time_at_surface, 1e-6 * t);
}

// The closed form of the schedule in a uniform current c: the first segment
// is flown without an estimate, so it drifts c * S off its dead reckoning;
// from then on the estimate is exact and the glider crabs straight at the
// waypoint at g = c.e + sqrt(V^2 - (e x c)^2), drifting c * Ts at each surfacing.
double uniform_closed_form(Vec2 c, double V, Vec2 goal, const GuidanceConfig& g, int& surfacings) {
  double t = g.surface_interval;
  Vec2 p = g.surface_interval * (Vec2{V, 0.0} + c);  // first heading: east, at the goal from (0, 0)
  surfacings = 0;
  for (;;) {
    // Surfacing: drift.
    p = p + g.surface_time * c;
    t += g.surface_time;
    ++surfacings;
    const Vec2 d = goal - p;
    const Vec2 e = (1.0 / norm(d)) * d;
    const double gs = dot(c, e) + std::sqrt(V * V - cross(e, c) * cross(e, c));
    const double dive = (norm(d) - g.waypoint_radius) / gs;
    if (dive <= g.surface_interval) return t + dive;
    p = p + (g.surface_interval * gs) * e;
    t += g.surface_interval;
  }
}

TEST(Guidance, UniformCurrentMatchesClosedForm) {
  const double V = 0.3;
  const GuidanceConfig c = slocum();
  const Vec2 goal{30000.0, 0.0};
  for (const Vec2 current : {Vec2{0.1, 0.0}, Vec2{0.0, 0.1}, Vec2{-0.08, 0.12}}) {
    SCOPED_TRACE(current.x);
    SCOPED_TRACE(current.y);
    const TestField field(TestField::Kind::uniform, current);
    const GuidedFlight f = fly_guided(field, c, route_of({{0, 0}, goal}), 0.0, limits(V));
    ASSERT_TRUE(f.reached) << f.reason_message;
    int surfacings = 0;
    const double expected = uniform_closed_form(current, V, goal, c, surfacings);
    EXPECT_NEAR(f.travel_time, expected, 1e-6 * expected);
    EXPECT_EQ(f.surfacings.size(), static_cast<std::size_t>(surfacings + 1));
    // The first surfacing's estimate is the current itself.
    EXPECT_NEAR(f.surfacings.front().current_estimate.x, current.x, 1e-9);
    EXPECT_NEAR(f.surfacings.front().current_estimate.y, current.y, 1e-9);
    // Without correction the glider is slower across the current.
    GuidanceConfig off = c;
    off.current_correction = false;
    const GuidedFlight g = fly_guided(field, off, route_of({{0, 0}, goal}), 0.0, limits(V));
    ASSERT_TRUE(g.reached);
    if (current.y != 0.0) {
      EXPECT_GT(g.travel_time, f.travel_time);
    }
  }
}

TEST(Guidance, ForecastEstimateMakesTheFirstSegmentExact) {
  const double V = 0.3;
  GuidanceConfig c = slocum();
  c.initial_estimate_forecast = true;
  const Vec2 current{0.0, 0.1};
  const TestField field(TestField::Kind::uniform, current);
  const GuidedFlight f = fly_guided(field, c, route_of({{0, 0}, {30000, 0}}), 0.0, limits(V));
  ASSERT_TRUE(f.reached);
  // Every segment crabs exactly: the dives add up to (30000 - R) / g along a
  // line that the drifts displace; the first surfacing is on the track.
  EXPECT_NEAR(f.surfacings.front().position.y, 0.0, 1e-6);
  EXPECT_NEAR(f.surfacings.front().position.x, c.surface_interval * std::sqrt(V * V - 0.01), 1e-6);
}

TEST(Guidance, DeadReckoningMissesTheGoalAndTheFixCorrectsIt) {
  // Across a 0.1 m/s current the uncorrected first dive "reaches" the goal by
  // dead reckoning 633 m off in truth: the fix says so and the glider goes on.
  const double V = 0.3;
  const GuidanceConfig c = slocum();
  const TestField field(TestField::Kind::uniform, {0.0, 0.1});
  const GuidedFlight f = fly_guided(field, c, route_of({{0, 0}, {2000, 0}}), 0.0, limits(V));
  ASSERT_TRUE(f.reached);
  ASSERT_EQ(f.surfacings.size(), 2u);
  EXPECT_EQ(f.surfacings[0].reason, "goal_missed");
  const double t1 = (2000.0 - c.waypoint_radius) / V;
  EXPECT_NEAR(f.surfacings[0].time, t1, 1e-6);
  EXPECT_NEAR(f.surfacings[0].position.y, 0.1 * t1, 1e-6);
  EXPECT_NEAR(f.surfacings[0].dead_reckoned.x, 2000.0 - c.waypoint_radius, 1e-6);
  EXPECT_EQ(f.surfacings[1].reason, "goal");
  // Second dive: exact estimate, straight at the goal from the drifted fix.
  const Vec2 p{1900.0, 0.1 * (t1 + c.surface_time)};
  const Vec2 d = Vec2{2000, 0} - p;
  const Vec2 e = (1.0 / norm(d)) * d;
  const Vec2 cur{0.0, 0.1};
  const double gs = dot(cur, e) + std::sqrt(V * V - cross(e, cur) * cross(e, cur));
  EXPECT_NEAR(f.travel_time, t1 + c.surface_time + (norm(d) - c.waypoint_radius) / gs, 1e-6);
  EXPECT_TRUE(f.arrivals.back().by_fix);
}

TEST(Guidance, WaypointWithinTheRadiusCountsAsReached) {
  const TestField field(TestField::Kind::uniform, {0.0, 0.0});
  GuidanceConfig c = slocum();
  c.surface_at_waypoints = false;
  const double V = 0.5;
  // The middle waypoint is passed 60 m to its side (inside the radius) on the
  // way to the goal: the glider counts it reached when 100 m from it, not on
  // passing it, and turns to the goal without a detour.
  const GuidedFlight f = fly_guided(field, c, route_of({{0, 0}, {5000, 60}, {10000, 0}}), 0.0, limits(V));
  ASSERT_TRUE(f.reached);
  const double first = (norm(Vec2{5000, 60}) - c.waypoint_radius) / V;
  EXPECT_NEAR(f.arrivals[0].time, first, 1e-6);
  EXPECT_NEAR(f.arrivals[0].offset, c.waypoint_radius, 1e-6);
  EXPECT_FALSE(f.arrivals[0].by_fix);
  EXPECT_LT(f.travel_time, 10000.0 / V + f.time_at_surface);
  // A goal already within the radius of the start is reached at once.
  const GuidedFlight g = fly_guided(field, c, route_of({{0, 0}, {50, 50}}), 0.0, limits(V));
  ASSERT_TRUE(g.reached);
  EXPECT_LT(g.travel_time, 1e-6);
}

TEST(Guidance, CurrentStrongerThanTheVehicleIsInfeasible) {
  const TestField field(TestField::Kind::uniform, {-0.5, 0.0});
  const GuidedFlight f =
      fly_guided(field, slocum(), route_of({{0, 0}, {10000, 0}}), 0.0, limits(0.3, 5.0 * 86400.0));
  EXPECT_FALSE(f.reached);
  EXPECT_EQ(f.reason, "time_limit");
  EXPECT_FALSE(std::isfinite(f.travel_time));
  // With a region, it is swept out of it first.
  GuidanceLimits l = limits(0.3, 5.0 * 86400.0);
  l.region = Region{-5000, 15000, -5000, 5000};
  const GuidedFlight g = fly_guided(field, slocum(), route_of({{0, 0}, {10000, 0}}), 0.0, l);
  EXPECT_FALSE(g.reached);
  EXPECT_EQ(g.reason, "outside_region");
}

TEST(Guidance, BandChangeMakesItSurface) {
  const TestField field(TestField::Kind::uniform, {0.0, 0.0});
  GuidanceConfig c = slocum();
  c.surface_at_waypoints = false;
  GuidedRoute route = route_of({{0, 0}, {1000, 0}, {6000, 0}});
  const GuidedFlight same = fly_guided(field, c, route, 0.0, limits(0.3));
  route.bands[1] = {10.0, 100.0};
  const GuidedFlight changed = fly_guided(field, c, route, 0.0, limits(0.3));
  ASSERT_TRUE(same.reached);
  ASSERT_TRUE(changed.reached);
  EXPECT_EQ(same.band_changes, 0u);
  EXPECT_EQ(changed.band_changes, 1u);
  EXPECT_EQ(changed.surfacings.front().reason, "band_change");
  EXPECT_NEAR(changed.travel_time - same.travel_time, c.surface_time, 1e-6);
}

TEST(Guidance, BandChangeCostAgreesWithTheGuidedSurfacing) {
  // The current swaps band at the middle waypoint: the planner's programme
  // (choose_bands, refine.hpp) with band_change_cost = surface_time changes
  // band there, and the guided glider, surfacing only for that change (no
  // interval, no waypoint surfacings, the forecast's estimate, a drift-free
  // surface), takes the same time, less about the radius reached early at
  // each end.
  const double L = 20000.0, V = 0.5, a = 0.1, cost = 900.0, radius = 1.0;
  // The swap a little before the waypoint: the glider surfaces there by dead
  // reckoning one radius early, and must meet the new band's current on
  // diving again (its estimate is the old band's).
  const double swap = L / 2 - 2.0 * radius;
  const auto field = std::make_shared<auvplan::testing::BandSwapField>(swap, a);
  TraverseSettings settings;
  settings.vehicle_speed = V;
  settings.max_step = 1000.0;
  const EdgeTraverser traverser(field, {{0.0, 200.0}, {0.0, 50.0}}, settings);
  const std::vector<Vec2> points{{0.0, 0.0}, {L / 2, 0.0}, {L, 0.0}};
  TraverseCounters counters;
  const BandChoice bands = choose_bands(traverser, points, 0.0, cost, counters);
  ASSERT_EQ(bands.changes, 1u);
  EXPECT_NEAR(bands.arrival(), swap / (V + a) + 2.0 * radius / V + cost + (L / 2) / (V + a), 1e-4);

  GuidanceConfig c = slocum();
  c.surface_interval = 1e6;
  c.surface_time = cost;
  c.waypoint_radius = radius;
  c.surface_at_waypoints = false;
  c.initial_estimate_forecast = true;
  GuidedRoute route;
  route.waypoints = points;
  for (const int p : bands.profiles) route.bands.push_back(traverser.profiles()[static_cast<std::size_t>(p)]);
  const GuidedFlight f = fly_guided(*field, c, route, 0.0, GuidanceLimits{V, 1e7, std::nullopt});
  ASSERT_TRUE(f.reached) << f.reason_message;
  EXPECT_EQ(f.band_changes, bands.changes);
  ASSERT_EQ(f.surfacings.size(), 2u);
  EXPECT_EQ(f.surfacings.front().reason, "band_change");
  EXPECT_EQ(f.time_at_surface, cost);
  // The guided glider is early by at most the two radii at its pace (and the
  // few metres before the middle waypoint flown on the deep band's estimate).
  EXPECT_NEAR(f.travel_time, bands.arrival(), 4.0 * radius / V);
}

TEST(Guidance, BandMeanCurrentIsWhatTheGliderMeets) {
  // u = 0.001 z: the band [0, 200] meets a mean of 0.1, the band [0, 20] 0.01.
  TestField field(TestField::Kind::uniform, {0.0, 0.0});
  field.shear_ = 0.001;
  const GuidanceConfig c = slocum();
  GuidedRoute deep = route_of({{0, 0}, {30000, 0}});
  GuidedRoute shallow = deep;
  shallow.bands[0] = {0.0, 20.0};
  const GuidedFlight fd = fly_guided(field, c, deep, 0.0, limits(0.3));
  const GuidedFlight fs = fly_guided(field, c, shallow, 0.0, limits(0.3));
  ASSERT_TRUE(fd.reached);
  ASSERT_TRUE(fs.reached);
  EXPECT_NEAR(fd.surfacings.front().current_estimate.x, 0.1, 1e-9);
  EXPECT_NEAR(fs.surfacings.front().current_estimate.x, 0.01, 1e-9);
  EXPECT_LT(fd.travel_time, fs.travel_time);
}

// The same rules written again, independently: forward Euler with 1 s steps,
// the heading recomputed at every step from the dead-reckoned position.
double fine_step_flight(const CurrentField& field, const std::vector<Vec2>& wps, double V, const GuidanceConfig& g,
                        int& surfacings) {
  const double dt = 1.0;
  Vec2 p = wps[0], q = wps[0], est{0, 0};
  double t = 0.0, seg = 0.0;
  std::size_t k = 1;
  surfacings = 0;
  for (int guard = 0; guard < 20000000; ++guard) {
    const Vec2 d = wps[k] - q;
    const Vec2 e = (1.0 / norm(d)) * d;
    const double cp = cross(e, est);
    const double gs = dot(est, e) + std::sqrt(V * V - cp * cp);
    const Vec2 w = (gs * e) - est;
    const Vec2 c = field.band_mean(p.x, p.y, 0.0, 200.0, t);
    p = p + dt * (w + c);
    q = q + dt * (w + est);
    t += dt;
    seg += dt;
    bool up = seg >= g.surface_interval - 1e-9;
    if (norm(q - wps[k]) <= g.waypoint_radius) {
      if (k + 1 < wps.size()) ++k;
      up = true;
    }
    if (!up) continue;
    est = est + (1.0 / seg) * (p - q);
    while (k < wps.size() && norm(p - wps[k]) <= 1.1 * g.waypoint_radius) ++k;  // a fix's 10 % allowance
    if (k == wps.size()) return t;
    ++surfacings;
    for (double s = 0.0; s < g.surface_time - 1e-9; s += dt) {
      p = p + dt * field.velocity(p.x, p.y, 0.0, t);
      t += dt;
    }
    q = p;
    seg = 0.0;
  }
  return -1.0;
}

TEST(Guidance, AgreesWithAnIndependentFineStepSimulationInAJet) {
  // The jet of docs/guidance.md: background -0.15 m/s, +0.20 m/s jet of 1.3 km
  // half-width; 0.265 m/s vehicle; 30 km across and along it.
  const TestField field(TestField::Kind::jet, {});
  const double V = 0.265;
  const GuidanceConfig c = slocum();
  const std::vector<Vec2> wps{{0, -4000}, {6000, -500}, {15000, 300}, {24000, -300}, {30000, 4000}};
  const GuidedFlight f = fly_guided(field, c, route_of(wps), 0.0, limits(V));
  ASSERT_TRUE(f.reached) << f.reason_message;
  int surfacings = 0;
  const double fine = fine_step_flight(field, wps, V, c, surfacings);
  ASSERT_GT(fine, 0.0);
  EXPECT_NEAR(f.travel_time, fine, 0.05 * fine);
  EXPECT_NEAR(f.travel_time, fine, 0.01 * fine);  // in fact far closer: the same rules
  EXPECT_EQ(static_cast<int>(f.surfacings.size()) - 1, surfacings);
}

TEST(Guidance, RejectsMalformedInput) {
  const TestField field(TestField::Kind::uniform, {0.0, 0.0});
  GuidedRoute r = route_of({{0, 0}, {1000, 0}});
  r.bands.clear();
  EXPECT_THROW((void)fly_guided(field, slocum(), r, 0.0, limits(0.3)), InputError);
  GuidanceConfig c = slocum();
  c.surface_interval = 0.0;
  EXPECT_THROW((void)fly_guided(field, c, route_of({{0, 0}, {1000, 0}}), 0.0, limits(0.3)), InputError);
}

// ------------------------------------------------------------ <guidance> and the CLI

// The Lofoten example, its forecast path absolute, with `extra` before </mission>.
std::string lofoten_mission(const std::string& extra) {
  std::string xml = auvplan::testing::read_text(auvplan::testing::source_path("examples/lofoten-roms.xml"));
  const std::string data = R"(path="data/)";
  xml.replace(xml.find(data), data.size(), std::string(R"(path=")") + AUVPLAN_DATA_DIR + "/");
  if (!extra.empty()) xml.replace(xml.find("</mission>"), 10, extra + "</mission>");
  return xml;
}

// lofoten_mission(extra) written to DIR/lofoten.xml; its path.
std::string write_lofoten_mission(const auvplan::testing::TempDir& dir, const std::string& extra) {
  const std::string path = dir.file("lofoten.xml");
  std::ofstream out(path);
  out << lofoten_mission(extra);
  return path;
}

std::string metric_mission(const std::string& guidance) {
  return R"(<mission name="metric">
  <region xmin="0" xmax="30000" ymin="-6000" ymax="6000"/>
  <start x="0" y="0"/>
  <goal x="30000" y="0"/>
  <grid spacing="3000"/>
  <vehicle speed="0.3"/>
  <current model="uniform" u="0.05" v="0.05"/>
  )" + guidance + "\n</mission>\n";
}

TEST(GuidanceMission, ElementIsReadWithDefaults) {
  EXPECT_FALSE(parse_mission(metric_mission(""), "m").guidance.has_value());
  const Mission d = parse_mission(metric_mission("<guidance/>"), "m");
  ASSERT_TRUE(d.guidance.has_value());
  EXPECT_EQ(d.guidance->model, GuidanceModel::slocum);
  EXPECT_EQ(d.guidance->surface_interval, 10800.0);
  EXPECT_EQ(d.guidance->surface_time, 600.0);
  EXPECT_EQ(d.guidance->waypoint_radius, 100.0);
  EXPECT_TRUE(d.guidance->current_correction);
  EXPECT_TRUE(d.guidance->surface_at_waypoints);
  EXPECT_FALSE(d.guidance->initial_estimate_forecast);
  const Mission m = parse_mission(
      metric_mission(R"(<guidance model="ideal" surface_interval="7200" surface_time="420" waypoint_radius="250"
        current_correction="false" surface_at_waypoints="false" initial_estimate="forecast" band_change_cost="900"/>)"),
      "m");
  EXPECT_EQ(m.guidance->model, GuidanceModel::ideal);
  EXPECT_EQ(m.guidance->surface_interval, 7200.0);
  EXPECT_EQ(m.guidance->surface_time, 420.0);
  EXPECT_EQ(m.guidance->waypoint_radius, 250.0);
  EXPECT_FALSE(m.guidance->current_correction);
  EXPECT_FALSE(m.guidance->surface_at_waypoints);
  EXPECT_TRUE(m.guidance->initial_estimate_forecast);
  EXPECT_EQ(m.guidance->band_change_cost, 900.0);
}

TEST(GuidanceMission, BadAttributesAreNamed) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {R"(<guidance model="seaglider"/>)", "model"},
      {R"(<guidance surface_interval="0"/>)", "surface_interval"},
      {R"(<guidance surface_interval="abc"/>)", "surface_interval"},
      {R"(<guidance surface_time="-1"/>)", "surface_time"},
      {R"(<guidance waypoint_radius="0"/>)", "waypoint_radius"},
      {R"(<guidance current_correction="yes"/>)", "current_correction"},
      {R"(<guidance surface_at_waypoints="1"/>)", "surface_at_waypoints"},
      {R"(<guidance initial_estimate="gps"/>)", "initial_estimate"},
      {R"(<guidance band_change_cost="-5"/>)", "band_change_cost"},
      {R"(<guidance radius="100"/>)", "radius"},
      {R"(<guidance>text</guidance>)", "guidance"},
  };
  for (const auto& [element, attribute] : bad) {
    SCOPED_TRACE(element);
    try {
      (void)parse_mission(metric_mission(element), "bad.xml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.xml"), std::string::npos) << what;
      EXPECT_NE(what.find("<guidance"), std::string::npos) << what;
      EXPECT_NE(what.find(attribute), std::string::npos) << what;
    }
  }
  EXPECT_THROW((void)parse_mission(metric_mission("<guidance/><guidance/>"), "bad.xml"), InputError);
}

TEST(GuidanceMission, CliRejectsBadGuidanceWithExitCode2) {
  const auvplan::testing::TempDir dir;
  const std::string path = dir.file("bad.xml");
  {
    std::ofstream out(path);
    out << metric_mission(R"(<guidance surface_time="soon"/>)");
  }
  const auto r = auvplan::testing::run_cli({"evaluate", path, "--straight", "--guidance", "slocum"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("surface_time"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("soon"), std::string::npos) << r.err;
  const std::string good = dir.file("good.xml");
  {
    std::ofstream out(good);
    out << metric_mission("");
  }
  const auto unknown = auvplan::testing::run_cli({"evaluate", good, "--straight", "--guidance", "seaglider"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("seaglider"), std::string::npos) << unknown.err;
}

TEST(GuidanceMission, EvaluateReportsTheGuidedFlight) {
  const auvplan::testing::TempDir dir;
  const std::string path = dir.file("m.xml");
  {
    std::ofstream out(path);
    out << metric_mission("");
  }
  const auto r = auvplan::testing::run_cli({"evaluate", path, "--straight", "--guidance", "slocum", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("guidance"));
  EXPECT_EQ(j["guidance"]["model"], "slocum");
  EXPECT_TRUE(j["guidance"]["reached"].get<bool>());
  const double guided = j["guidance"]["travel_time"].get<double>();
  // The same flight through the library.
  const Planner planner(parse_mission(metric_mission(""), "m"));
  EvaluateOptions options;
  const PlanResult ideal = planner.evaluate(straight_line(planner.mission()), options);
  GuidanceConfig c;
  c.model = GuidanceModel::slocum;
  const GuidedFlight f = fly_plan(planner, ideal, c);
  EXPECT_DOUBLE_EQ(guided, f.travel_time);
  EXPECT_EQ(j["surfacings"].size(), f.surfacings.size());
  EXPECT_EQ(j["track"].size(), 1 + 2 * (f.surfacings.size() - 1) + 1);
  EXPECT_EQ(j["guidance"]["waypoints"].size(), ideal.legs.size() + 1);
  EXPECT_GT(guided, ideal.travel_time);  // surface time and the lagged estimate cost time
  EXPECT_NEAR(j["guidance"]["time_at_surface"].get<double>(), 600.0 * static_cast<double>(f.surfacings.size() - 1), 1e-9);
  // The mission's element alone turns it on; --guidance ideal turns it off.
  const std::string with = dir.file("with.xml");
  {
    std::ofstream out(with);
    out << metric_mission(R"(<guidance surface_time="300"/>)");
  }
  const auto m = auvplan::testing::run_cli({"evaluate", with, "--straight", "--json"});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(nlohmann::json::parse(m.out)["guidance"]["surface_time"], 300.0);
  const auto off = auvplan::testing::run_cli({"evaluate", with, "--straight", "--json", "--guidance", "ideal"});
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_FALSE(nlohmann::json::parse(off.out).contains("guidance"));
}

// Regression: evaluate's goto export wrote the default radius (100 m) even
// when the mission's <guidance> gives another; plan's export already used it.
TEST(GuidanceMission, EvaluateExportsTheModelsRadius) {
  const auvplan::testing::TempDir dir;
  const std::string mission = write_lofoten_mission(dir, R"(<guidance waypoint_radius="250"/>)");
  const auto r = auvplan::testing::run_cli({"evaluate", mission, "--straight", "--export", "goto:" + dir.folder()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string goto_file = auvplan::testing::read_text(dir.file("goto_l10.ma"));
  EXPECT_NE(goto_file.find("list_when_wpt_dist(m) 250"), std::string::npos) << goto_file;
}

TEST(GuidanceMission, PlanChoosesAFlyableList) {
  Mission m = parse_mission(metric_mission("<guidance/>"), "m");
  const Planner planner(m);
  const PlanResult plan = planner.plan();
  ASSERT_EQ(plan.status, SearchStatus::ok);
  const FlyableList list = choose_flyable_list(planner, plan, *m.guidance);
  ASSERT_TRUE(list.flight.reached);
  // Never slower guided than the planned route itself, nor than the one-leg line, by more than the 1 % allowed.
  const GuidedFlight route = fly_plan(planner, plan, *m.guidance);
  EXPECT_LE(list.flight.travel_time, 1.01 * route.travel_time);
  EXPECT_LE(list.flight.travel_time, 1.01 * list.best_travel_time);
  EXPECT_LE(list.best_travel_time, route.travel_time);
  EXPECT_GE(list.waypoints.size(), 2u);
  EXPECT_EQ(list.waypoints.front(), m.start);
  EXPECT_EQ(list.waypoints.back(), m.goal);
}

TEST(GuidanceMission, LofotenExportIsTheFlyableListWithTheModelsRadius) {
  // The Lofoten example with <guidance waypoint_radius="150">: the goto export
  // writes the chosen list, list_when_wpt_dist 150 and each guided arrival.
  const auvplan::testing::TempDir dir;
  const std::string mission = write_lofoten_mission(dir, R"(<guidance waypoint_radius="150"/>)");
  const auto r = auvplan::testing::run_cli(
      {"plan", mission, "--quiet", "--json", "--max-waypoints", "40", "--export", "goto:" + dir.folder()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& g = j["guidance"];
  EXPECT_EQ(g["model"], "slocum");
  EXPECT_TRUE(g["reached"].get<bool>());
  EXPECT_EQ(g["waypoint_radius"], 150.0);
  // The list is no slower guided than the planned route guided (it is one of
  // the lists tried), where the route is flyable at all: the refined route,
  // surfacing at each of its ~100 waypoints, may not be (route_travel_time null).
  if (!g["route_travel_time"].is_null()) {
    EXPECT_LE(g["travel_time"].get<double>(), 1.01 * g["route_travel_time"].get<double>());
  }
  const std::string goto_file = auvplan::testing::read_text(dir.file("goto_l10.ma"));
  EXPECT_NE(goto_file.find("list_when_wpt_dist(m) 150"), std::string::npos) << goto_file;
  EXPECT_NE(goto_file.find("(slocum guidance: "), std::string::npos) << goto_file;
  // At most the chosen list's waypoints: goto merges collinear legs of one band, never adds any.
  std::size_t lines = 0;
  for (std::size_t at = goto_file.find("(slocum guidance: "); at != std::string::npos;
       at = goto_file.find("(slocum guidance: ", at + 1)) {
    ++lines;
  }
  EXPECT_GE(lines, 1u);
  EXPECT_LE(lines, g["waypoints"].size() - 1);
  // The straight line (start and goal only), guided, is no faster than the export.
  const std::string line = dir.file("line.csv");
  {
    std::ofstream out(line);
    out << "lon,lat\n13.45,66.95\n13.0,67.2\n";
  }
  const auto s = auvplan::testing::run_cli({"evaluate", mission, line, "--json"});
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_LT(g["travel_time"].get<double>(), nlohmann::json::parse(s.out)["guidance"]["travel_time"].get<double>());
}

TEST(GuidanceMission, ProfileSpeedsReachSearchGuidanceAndBounds) {
  // Still water, two bands: the deep one is the faster (0.4 against 0.3).
  const std::string profiles = R"(<dive_profiles z_min="0" z_max="200" z_climb_to_max="0" z_min_range="100"
      n_climb_to_levels="1" n_dive_to_levels="2"/>)";
  const auto mission = [&](const std::string& speeds) {
    std::string xml = metric_mission(profiles);
    const std::string from = R"(<current model="uniform" u="0.05" v="0.05"/>)";
    xml.replace(xml.find(from), from.size(), R"(<current model="uniform"/>)");
    const std::string vehicle = R"(<vehicle speed="0.3"/>)";
    xml.replace(xml.find(vehicle), vehicle.size(), R"(<vehicle speed="0.3" )" + speeds + "/>");
    return xml;
  };
  const Mission m = parse_mission(mission(R"(profile_speeds="0.4 0.3")"), "m");
  ASSERT_EQ(m.vehicle.profile_speeds.size(), 2u);
  EXPECT_EQ(fastest_speed(m.vehicle), 0.4);
  const Planner planner(m);
  ASSERT_EQ(planner.profiles().size(), 2u);
  EXPECT_EQ(planner.profiles()[0].speed, 0.4);
  PlanRequest request;
  request.refine = false;
  const PlanResult plan = planner.plan(request);
  ASSERT_EQ(plan.status, SearchStatus::ok);
  // The straight 30 km at the fast profile's speed (A* with the fastest speed stays exact).
  EXPECT_NEAR(plan.travel_time, 30000.0 / 0.4, 1e-6 * plan.travel_time);
  for (const Leg& leg : plan.legs) EXPECT_EQ(leg.profile, 0);
  GuidanceConfig c;
  c.model = GuidanceModel::slocum;
  const GuidedRoute route = guided_route(plan);
  ASSERT_EQ(route.speeds.size(), plan.legs.size());
  const GuidedFlight f = fly_plan(planner, plan, c);
  ASSERT_TRUE(f.reached);
  EXPECT_LT(f.travel_time, 30000.0 / 0.3);  // flown at 0.4, surfacings and all
  // One speed per profile, each a speed.
  for (const std::string bad : {R"(profile_speeds="0.4")", R"(profile_speeds="0.4 0")", R"(profile_speeds="0.4 fast")",
                                R"(profile_speeds="")"}) {
    SCOPED_TRACE(bad);
    try {
      (void)parse_mission(mission(bad), "bad.xml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("profile_speeds"), std::string::npos) << e.what();
    }
  }
}

TEST(GuidanceMission, BandSpeedTableResolvesToOneSpeedPerProfile) {
  // Three bands 0-200, 0-150, 0-100 m; the table by dive-to depth gives the
  // deepest 0.4 and the others 0.3 (first row that holds a band wins).
  const std::string profiles = R"(<dive_profiles z_min="0" z_max="200" z_climb_to_max="0" z_min_range="100"
      n_climb_to_levels="1" n_dive_to_levels="3"/>)";
  const auto mission = [&](const std::string& table, const std::string& attributes = "") {
    std::string xml = metric_mission(profiles);
    const std::string from = R"(<current model="uniform" u="0.05" v="0.05"/>)";
    xml.replace(xml.find(from), from.size(), R"(<current model="uniform"/>)");
    const std::string vehicle = R"(<vehicle speed="0.3"/>)";
    xml.replace(xml.find(vehicle), vehicle.size(), R"(<vehicle speed="0.3" )" + attributes + ">" + table + "</vehicle>");
    return xml;
  };
  const std::string table = R"(<band_speed dive_to_min="175" speed="0.4"/><band_speed dive_to_max="175" speed="0.3"/>)";
  const Mission m = parse_mission(mission(table), "m");
  EXPECT_EQ(m.vehicle.profile_speeds, (std::vector<double>{0.4, 0.3, 0.3}));
  EXPECT_EQ(fastest_speed(m.vehicle), 0.4);
  // The same as the list per profile, bit for bit, in the search.
  const Mission listed = parse_mission(mission("", R"(profile_speeds="0.4 0.3 0.3")"), "m");
  PlanRequest request;
  request.refine = false;
  const PlanResult a = Planner(m).plan(request);
  const PlanResult b = Planner(listed).plan(request);
  ASSERT_EQ(a.status, SearchStatus::ok);
  EXPECT_EQ(a.travel_time, b.travel_time);
  EXPECT_NEAR(a.travel_time, 30000.0 / 0.4, 1e-6 * a.travel_time);
  // Keyed by (climb_to, dive_to) ranges as well.
  const Mission keyed = parse_mission(
      mission(R"(<band_speed climb_to_min="0" climb_to_max="0" dive_to_min="150" dive_to_max="150" speed="0.35"/>
                 <band_speed speed="0.32"/>)"),
      "m");
  EXPECT_EQ(keyed.vehicle.profile_speeds, (std::vector<double>{0.32, 0.35, 0.32}));
  // Bad tables exit 2 naming the element, the attribute and the value.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"(<band_speed dive_to_max="150" speed="0.3"/>)", "no <band_speed> row holds the dive profile 0-200"},
      {R"(<band_speed speed="0"/>)", "<band_speed speed=\"0\">"},
      {R"(<band_speed speed="fast"/>)", "<band_speed speed=\"fast\">"},
      {R"(<band_speed/>)", "speed"},
      {R"(<band_speed dive_to_min="150" dive_to_max="100" speed="0.3"/>)", "dive_to_max"},
      {R"(<band_speed dive_to="100" speed="0.3"/>)", "dive_to"},
      {R"(<speed_row speed="0.3"/>)", "<speed_row>"},
  };
  for (const auto& [row, expect] : bad) {
    SCOPED_TRACE(row);
    try {
      (void)parse_mission(mission(row), "bad.xml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.xml"), std::string::npos) << e.what();
    }
  }
  try {
    (void)parse_mission(mission(table, R"(profile_speeds="0.4 0.3 0.3")"), "bad.xml");
    ADD_FAILURE() << "accepted both";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
  }
  // Without <dive_profiles> there is no table to key.
  std::string plain = metric_mission("");
  plain.replace(plain.find(R"(<vehicle speed="0.3"/>)"), 22, R"(<vehicle speed="0.3"><band_speed speed="0.3"/></vehicle>)");
  EXPECT_THROW((void)parse_mission(plain, "bad.xml"), InputError);
  // On the command line: exit code 2.
  const auvplan::testing::TempDir dir;
  const std::string file = dir.file("bad.xml");
  {
    std::ofstream out(file);
    out << mission(R"(<band_speed speed="-1"/>)");
  }
  const auto r = auvplan::testing::run_cli({"plan", file, "--quiet"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("<band_speed speed=\"-1\">"), std::string::npos) << r.err;
}

TEST(GuidanceMission, NoRouteDiagnosisUsesTheProfilesSpeed) {
  // A head current of 0.45 m/s stalls every band; the diagnosis names the
  // speed of the band that gets furthest (the first: 0.4), not the vehicle's 0.3.
  std::string xml = metric_mission(R"(<dive_profiles z_min="0" z_max="200" z_climb_to_max="0" z_min_range="100"
      n_climb_to_levels="1" n_dive_to_levels="2"/>)");
  const std::string from = R"(<current model="uniform" u="0.05" v="0.05"/>)";
  xml.replace(xml.find(from), from.size(), R"(<current model="uniform" u="-0.45"/>)");
  const std::string vehicle = R"(<vehicle speed="0.3"/>)";
  xml.replace(xml.find(vehicle), vehicle.size(),
              R"(<vehicle speed="0.3"><band_speed dive_to_min="200" speed="0.4"/><band_speed speed="0.35"/></vehicle>)");
  const Planner planner(parse_mission(xml, "m"));
  PlanRequest request;
  request.explain = true;
  const PlanResult r = planner.plan(request);
  ASSERT_EQ(r.status, SearchStatus::no_route);
  EXPECT_NE(r.reason_message.find("(speed 0.4"), std::string::npos) << r.reason_message;
  EXPECT_EQ(r.reason_message.find("(speed 0.3 "), std::string::npos) << r.reason_message;
}

TEST(GuidanceMission, BandChangeCostIsChargedOnTheLofotenForecast) {
  // The straight line of the Lofoten example in 12 legs, flown on the real
  // forecast: without a cost each leg takes its best band; with one, a leg
  // after a change departs exactly the cost after the arrival before it, and
  // the total is between the free choice and the free choice charged.
  const std::string xml = lofoten_mission("");
  const double cost = 1800.0;
  const std::string charged =
      lofoten_mission(R"(<guidance model="ideal" band_change_cost=")" + std::to_string(cost) + R"("/>)");
  const Planner free_planner(parse_mission(xml, "lofoten.xml"));
  const Planner charged_planner(parse_mission(charged, "lofoten.xml"));
  const Vec2 a = free_planner.mission().start;
  const Vec2 b = free_planner.mission().goal;
  std::vector<Vec2> points;
  for (int i = 0; i <= 12; ++i) points.push_back(a + (i / 12.0) * (b - a));
  const PlanResult f = free_planner.evaluate(points);
  const PlanResult c = charged_planner.evaluate(points);
  ASSERT_EQ(f.status, SearchStatus::ok);
  ASSERT_EQ(c.status, SearchStatus::ok);
  const auto changed = [](const Leg& x, const Leg& y) { return x.climb_to != y.climb_to || x.dive_to != y.dive_to; };
  std::size_t free_changes = 0;
  for (std::size_t i = 1; i < f.legs.size(); ++i) {
    free_changes += changed(f.legs[i - 1], f.legs[i]) ? 1 : 0;
    EXPECT_EQ(f.legs[i].depart, f.legs[i - 1].arrive);
  }
  ASSERT_GT(free_changes, 0u) << "the test needs a route whose best bands change";
  EXPECT_EQ(f.band_changes, 0u);
  EXPECT_EQ(c.band_change_cost, cost);
  std::size_t changes = 0;
  for (std::size_t i = 1; i < c.legs.size(); ++i) {
    const bool change = changed(c.legs[i - 1], c.legs[i]);
    changes += change ? 1 : 0;
    EXPECT_EQ(c.legs[i].depart, c.legs[i - 1].arrive + (change ? cost : 0.0)) << i;
  }
  EXPECT_EQ(c.band_changes, changes);
  EXPECT_LE(changes, free_changes);  // 30 min a change: no more changes than free
  EXPECT_GE(c.travel_time, f.travel_time - 1e-6 * f.travel_time);
  EXPECT_LE(c.travel_time, f.travel_time + cost * static_cast<double>(free_changes) + 1e-6 * f.travel_time);
  EXPECT_EQ(c.arrival_time, c.legs.back().arrive);
  // The JSON says what was charged; a mission without the cost says nothing.
  const auto j = nlohmann::json::parse(result_json(c));
  EXPECT_EQ(j["band_change_cost"], cost);
  EXPECT_EQ(j["band_changes"], changes);
  EXPECT_FALSE(nlohmann::json::parse(result_json(f)).contains("band_change_cost"));
}

TEST(GuidanceMission, MissionExportSurfacesAsTheGuidanceSays) {
  // evaluate --export mission: the .mi files take the mission's surface
  // interval, waypoint surfacings and current correction.
  const auvplan::testing::TempDir dir;
  const std::string mission = write_lofoten_mission(
      dir, R"(<guidance surface_interval="7200" surface_at_waypoints="false" current_correction="false"/>)");
  const std::string line = dir.file("line.csv");
  {
    std::ofstream csv(line);
    csv << "lon,lat\n13.45,66.95\n13.3,67.05\n13.0,67.2\n";
  }
  const std::string folder = dir.file("mi") + "/";
  const auto r = auvplan::testing::run_cli({"evaluate", mission, line, "--export", "mission:" + folder});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string mi = auvplan::testing::read_text(folder + "band01.mi");
  EXPECT_NE(mi.find("b_arg: when_secs(sec) 7200 "), std::string::npos) << mi;
  EXPECT_EQ(mi.find("b_arg: start_when(enum) 8 "), std::string::npos) << mi;
  EXPECT_NE(mi.find("sensor: u_use_current_correction(nodim) 0"), std::string::npos) << mi;
  EXPECT_NE(auvplan::testing::read_text(folder + "mission_plan.txt").find("sequence band01.mi"), std::string::npos);
}

}  // namespace
