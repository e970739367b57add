// Route exports (Slocum goto_list / yo, KML, GeoJSON, GPX, CSV, NetCDF) and the
// route readers (docs/exports.md).
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <unistd.h>

#include "auvplan/auvplan.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;
namespace fs = std::filesystem;

// A fresh, empty folder under the system temp folder, removed afterwards.
using auvplan::testing::TempDir;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

const double start_2016 = parse_iso8601_utc("2016-02-02T12:00:00Z", "test");

// A geodetic result whose legs join the frame points `xy` (m) of a frame centred
// on `origin`, flown at 0.5 m/s, leg i with depths[i] (the last one repeats).
PlanResult geo_route(GeoPoint origin, const std::vector<Vec2>& xy, const std::vector<DiveProfile>& depths) {
  PlanResult r;
  r.status = SearchStatus::ok;
  r.mission_name = "export-test";
  r.geo = GeoReference{origin, start_2016};
  double t = 600.0;  // departs 10 minutes after the result's time 0
  r.depart_time = t;
  for (std::size_t i = 0; i + 1 < xy.size(); ++i) {
    Leg leg;
    leg.from = xy[i];
    leg.to = xy[i + 1];
    leg.length = norm(leg.to - leg.from);
    leg.depart = t;
    leg.arrive = t + leg.length / 0.5;
    t = leg.arrive;
    const DiveProfile d = depths[std::min(i, depths.size() - 1)];
    int index = -1;
    for (std::size_t k = 0; k < r.profiles.size(); ++k) {
      if (r.profiles[k].climb_to == d.climb_to && r.profiles[k].dive_to == d.dive_to) index = static_cast<int>(k);
    }
    if (index < 0) {
      index = static_cast<int>(r.profiles.size());
      r.profiles.push_back(d);
    }
    leg.profile = index;
    leg.climb_to = d.climb_to;
    leg.dive_to = d.dive_to;
    leg.heading_deg = std::fmod(std::atan2(leg.to.x - leg.from.x, leg.to.y - leg.from.y) * 180.0 / std::numbers::pi + 360.0, 360.0);
    leg.ground_speed = 0.5;
    r.distance += leg.length;
    r.legs.push_back(leg);
  }
  r.arrival_time = t;
  r.travel_time = t - r.depart_time;
  return r;
}

// A zigzag of n legs of ~2 km, each turning 60 degrees from the one before (no merging).
std::vector<Vec2> zigzag(int legs) {
  std::vector<Vec2> xy{{0.0, 0.0}};
  for (int i = 0; i < legs; ++i) {
    const double bearing = (i % 2 == 0 ? 30.0 : 90.0) * std::numbers::pi / 180.0;
    xy.push_back(xy.back() + 2000.0 * Vec2{std::sin(bearing), std::cos(bearing)});
  }
  return xy;
}

std::vector<GeoPoint> route_lonlat(const PlanResult& r) {
  const LocalFrame f = r.geo->frame();
  std::vector<GeoPoint> points{f.to_geo(r.legs.front().from)};
  for (const Leg& leg : r.legs) points.push_back(f.to_geo(leg.to));
  return points;
}

// The waypoint lines of a .ma file's <start:waypoints> section, comments stripped.
std::vector<std::string> waypoint_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == "<start:waypoints>") {
      inside = true;
    } else if (line == "<end:waypoints>") {
      inside = false;
    } else if (inside) {
      lines.push_back(line.substr(0, line.find('#')));
    }
  }
  return lines;
}

template <typename F>
std::string input_error_message(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

constexpr double minute_deg = 1.0 / 60.0;
constexpr DiveProfile shallow{0.0, 50.0};
constexpr DiveProfile deep{10.0, 100.0};

// --- Slocum coordinates --------------------------------------------------------

TEST(SlocumCoordinate, FormatsDegreesAndMinutesWithHemisphereSigns) {
  EXPECT_EQ(format_slocum_coordinate(-(73.0 + 53.7601 / 60.0)), "-7353.7601");
  EXPECT_EQ(format_slocum_coordinate(40.0 + 22.5520 / 60.0), "4022.5520");
  EXPECT_EQ(format_slocum_coordinate(13.6), "1336.0000");     // E
  EXPECT_EQ(format_slocum_coordinate(-13.6), "-1336.0000");   // W
  EXPECT_EQ(format_slocum_coordinate(67.3), "6718.0000");     // N
  EXPECT_EQ(format_slocum_coordinate(-67.3), "-6718.0000");   // S
  EXPECT_EQ(format_slocum_coordinate(-179.5), "-17930.0000");
  EXPECT_EQ(format_slocum_coordinate(0.5), "30.0000");
  EXPECT_EQ(format_slocum_coordinate(-0.5), "-30.0000");
  EXPECT_EQ(format_slocum_coordinate(5.0 + 3.25 / 60.0), "503.2500");
  EXPECT_EQ(format_slocum_coordinate(0.0), "0.0000");
  EXPECT_EQ(format_slocum_coordinate(-1e-9), "0.0000");  // rounds to zero: no "-0.0000"
}

TEST(SlocumCoordinate, MinutesNeverPrintAsSixty) {
  EXPECT_EQ(format_slocum_coordinate(10.0 + 59.99999 / 60.0), "1100.0000");
  EXPECT_EQ(format_slocum_coordinate(-(10.0 + 59.99999 / 60.0)), "-1100.0000");
  EXPECT_EQ(format_slocum_coordinate(179.0 + 59.99996 / 60.0), "18000.0000");
  EXPECT_EQ(format_slocum_coordinate(0.0 + 59.99999 / 60.0), "100.0000");
  EXPECT_EQ(format_slocum_coordinate(10.0 + 59.99994 / 60.0), "1059.9999");
  std::mt19937_64 rng(auvplan::testing::test_seed());
  std::uniform_real_distribution<double> any(-180.0, 180.0);
  for (int i = 0; i < 20000; ++i) {
    const double deg = i % 2 == 0 ? any(rng) : std::round(any(rng)) - 1e-7 * (i % 7);  // near whole degrees too
    const std::string text = format_slocum_coordinate(deg);
    // [-]D*MM.MMMM: four decimals, and the two digits before the point (the whole minutes) below 60.
    const std::size_t point = text.find('.');
    ASSERT_NE(point, std::string::npos) << text;
    ASSERT_EQ(text.size() - point - 1, 4u) << text;
    const std::string whole = text.substr(text[0] == '-' ? 1 : 0, point - (text[0] == '-' ? 1 : 0));
    ASSERT_FALSE(whole.empty()) << text;
    ASSERT_TRUE(std::all_of(whole.begin(), whole.end(), [](char c) { return c >= '0' && c <= '9'; })) << text;
    const int minutes = std::stoi(whole.size() > 2 ? whole.substr(whole.size() - 2) : whole);
    ASSERT_LT(minutes, 60) << text << " for " << deg;
    const auto back = parse_slocum_coordinate(text);
    ASSERT_TRUE(back) << text;
    ASSERT_NEAR(*back, deg, 0.5e-4 * minute_deg + 1e-12) << text;
  }
}

TEST(SlocumCoordinate, ParsesAndRejects) {
  EXPECT_NEAR(*parse_slocum_coordinate("-7353.7601"), -(73.0 + 53.7601 / 60.0), 1e-12);
  EXPECT_NEAR(*parse_slocum_coordinate("4022.5520"), 40.0 + 22.5520 / 60.0, 1e-12);
  EXPECT_NEAR(*parse_slocum_coordinate("-30.0000"), -0.5, 1e-12);
  EXPECT_FALSE(parse_slocum_coordinate("4060.0000"));  // 60 minutes
  EXPECT_FALSE(parse_slocum_coordinate("40x22"));
  EXPECT_FALSE(parse_slocum_coordinate(""));
}

// --- goto_list -------------------------------------------------------------------

TEST(GotoExport, RoundTripInAllFourQuadrants) {
  const std::vector<std::pair<std::string, GeoPoint>> quadrants = {
      {"NE", {13.6, 67.3}}, {"NW", {-73.9, 40.4}}, {"SE", {151.2, -33.9}}, {"SW", {-58.4, -34.6}}};
  for (const auto& [name, origin] : quadrants) {
    SCOPED_TRACE(name);
    TempDir dir;
    const PlanResult r = geo_route(origin, zigzag(5), {shallow});
    std::vector<std::string> warnings;
    const auto files = export_route(r, ExportFormat::goto_list, dir.folder(), {}, &warnings);
    ASSERT_EQ(files.size(), 1u);
    EXPECT_EQ(fs::path(files[0]).filename(), "goto_l10.ma");
    EXPECT_TRUE(warnings.empty());
    const std::string text = read_text(files[0]);
    EXPECT_EQ(text.rfind("behavior_name=goto_list\n", 0), 0u);
    for (const char* arg : {"b_arg: num_legs_to_run(nodim) -2", "b_arg: start_when(enum) 0",
                            "b_arg: list_stop_when(enum) 7", "b_arg: initial_wpt(enum) -2",
                            "b_arg: num_waypoints(nodim) 5", "b_arg: list_when_wpt_dist(m) 100", "<start:b_arg>",
                            "<end:b_arg>", "<start:waypoints>", "<end:waypoints>"}) {
      EXPECT_NE(text.find(arg), std::string::npos) << arg;
    }
    // Hemisphere signs: W and S negative, E and N positive, on every waypoint line.
    const std::vector<std::string> lines = waypoint_lines(text);
    ASSERT_EQ(lines.size(), 5u);
    for (const std::string& line : lines) {
      std::istringstream words(line);
      std::string lon, lat;
      words >> lon >> lat;
      EXPECT_EQ(lon[0] == '-', origin.lon < 0.0) << line;
      EXPECT_EQ(lat[0] == '-', origin.lat < 0.0) << line;
    }
    const RouteWaypoints back = read_route(files[0]);
    EXPECT_TRUE(back.geodetic);
    EXPECT_TRUE(back.includes_start);
    EXPECT_EQ(back.format, "goto_list");
    const std::vector<GeoPoint> expected = route_lonlat(r);
    ASSERT_EQ(back.lonlat.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_NEAR(back.lonlat[i].lon, expected[i].lon, 1e-4 * minute_deg) << i;
      EXPECT_NEAR(back.lonlat[i].lat, expected[i].lat, 1e-4 * minute_deg) << i;
    }
  }
}

TEST(GotoExport, SplitsRoutesAboveTheWaypointLimit) {
  TempDir dir;
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(20), {shallow});
  std::vector<std::string> warnings;
  const auto files = export_route(r, ExportFormat::goto_list, dir.folder(), {}, &warnings);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "goto_l10.ma");
  EXPECT_EQ(fs::path(files[1]).filename(), "goto_l11.ma");
  EXPECT_EQ(fs::path(files[2]).filename(), "goto_l12.ma");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("20 waypoints"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("goto_l12.ma"), std::string::npos) << warnings[0];
  // Each file <= 8 waypoints; read back in order they give the whole route.
  const std::vector<GeoPoint> expected = route_lonlat(r);
  std::vector<GeoPoint> joined;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const std::string text = read_text(files[f]);
    const std::size_t count = waypoint_lines(text).size();
    EXPECT_LE(count, 8u);
    EXPECT_NE(text.find("b_arg: num_waypoints(nodim) " + std::to_string(count)), std::string::npos);
    const RouteWaypoints part = read_route(files[f]);
    ASSERT_TRUE(part.includes_start);
    if (f == 0) {
      joined = part.lonlat;
    } else {
      // Each file starts where the one before ended.
      EXPECT_NEAR(part.lonlat.front().lon, joined.back().lon, 1e-12);
      EXPECT_NEAR(part.lonlat.front().lat, joined.back().lat, 1e-12);
      joined.insert(joined.end(), part.lonlat.begin() + 1, part.lonlat.end());
    }
  }
  ASSERT_EQ(joined.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(joined[i].lon, expected[i].lon, 1e-4 * minute_deg);
    EXPECT_NEAR(joined[i].lat, expected[i].lat, 1e-4 * minute_deg);
  }

  // A first file name sets the numbers; a smaller limit gives more files.
  TempDir other;
  ExportOptions options;
  options.max_waypoints = 6;
  const auto named = export_route(r, ExportFormat::goto_list, other.file("goto_l20.ma"), options);
  ASSERT_EQ(named.size(), 4u);
  EXPECT_EQ(other.entries(), (std::vector<std::string>{"goto_l20.ma", "goto_l21.ma", "goto_l22.ma", "goto_l23.ma"}));
  for (const std::string& f : named) EXPECT_LE(waypoint_lines(read_text(f)).size(), 6u);

  // Not a folder nor a numbered name.
  EXPECT_NE(input_error_message([&] { (void)export_route(r, ExportFormat::goto_list, other.file("route.ma")); })
                .find("goto_l10.ma"),
            std::string::npos);
}

TEST(GotoExport, MergesLegsThatContinueInTheSameDirection) {
  const GeoPoint origin{13.6, 67.3};
  // Six 1 km legs due north-east, the middle ones bent by 0.3 degrees: one waypoint.
  std::vector<Vec2> straight{{0.0, 0.0}};
  for (int i = 0; i < 6; ++i) {
    const double b = (45.0 + (i % 2 == 0 ? 0.0 : 0.3)) * std::numbers::pi / 180.0;
    straight.push_back(straight.back() + 1000.0 * Vec2{std::sin(b), std::cos(b)});
  }
  const PlanResult one = geo_route(origin, straight, {shallow});
  const std::vector<GotoWaypoint> merged = goto_waypoints(one);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].first_leg, 0);
  EXPECT_EQ(merged[0].last_leg, 5);
  EXPECT_DOUBLE_EQ(merged[0].arrive, one.legs.back().arrive);
  const GeoPoint goal = one.geo->frame().to_geo(one.legs.back().to);
  EXPECT_NEAR(merged[0].position.lon, goal.lon, 1e-12);
  EXPECT_NEAR(merged[0].position.lat, goal.lat, 1e-12);

  // A dive-profile change keeps its waypoint even on a straight line.
  const PlanResult two = geo_route(origin, straight, {shallow, shallow, shallow, deep, deep, deep});
  const std::vector<GotoWaypoint> kept = goto_waypoints(two);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].last_leg, 2);
  EXPECT_EQ(kept[1].first_leg, 3);
  EXPECT_EQ(kept[1].depths.dive_to, 100.0);

  // A 2 degree turn is a new waypoint; a wider tolerance merges it.
  std::vector<Vec2> bent{{0.0, 0.0}, {0.0, 1000.0}};
  const double b = 2.0 * std::numbers::pi / 180.0;
  bent.push_back(bent.back() + 1000.0 * Vec2{std::sin(b), std::cos(b)});
  const PlanResult turn = geo_route(origin, bent, {shallow});
  EXPECT_EQ(goto_waypoints(turn).size(), 2u);
  ExportOptions wide;
  wide.merge_tolerance_deg = 3.0;
  EXPECT_EQ(goto_waypoints(turn, wide).size(), 1u);
  // ... unless a dropped point would lie too far from the merged leg (here ~17 m).
  wide.merge_max_offset_m = 5.0;
  EXPECT_EQ(goto_waypoints(turn, wide).size(), 2u);

  // Small turns that add up do not merge without bound: the run keeps its first bearing.
  std::vector<Vec2> curve{{0.0, 0.0}};
  for (int i = 0; i < 10; ++i) {
    const double c = 0.3 * i * std::numbers::pi / 180.0;
    curve.push_back(curve.back() + 1000.0 * Vec2{std::sin(c), std::cos(c)});
  }
  EXPECT_GE(goto_waypoints(geo_route(origin, curve, {shallow})).size(), 5u);

  // The written file has the merged waypoint only.
  TempDir dir;
  const auto files = export_route(two, ExportFormat::goto_list, dir.folder());
  EXPECT_EQ(waypoint_lines(read_text(files[0])).size(), 2u);
  EXPECT_NE(read_text(files[0]).find("b_arg: num_waypoints(nodim) 2"), std::string::npos);
}

// --- yo ----------------------------------------------------------------------------------

TEST(YoExport, OneFilePerDiveProfileWithTheRouteDepths) {
  TempDir dir;
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(4), {shallow, deep, deep, shallow});
  std::vector<std::string> warnings;
  const auto files = export_route(r, ExportFormat::yo, dir.folder(), {}, &warnings);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"dive_plan.csv", "dive_plan.txt", "yo10.ma", "yo11.ma"}));
  ASSERT_EQ(files.size(), 4u);
  const std::string yo10 = read_text(dir.file("yo10.ma"));
  const std::string yo11 = read_text(dir.file("yo11.ma"));
  EXPECT_EQ(yo10.rfind("behavior_name=yo\n", 0), 0u);
  EXPECT_NE(yo10.find("b_arg: d_target_depth(m) 50"), std::string::npos) << yo10;
  EXPECT_NE(yo10.find("b_arg: c_target_depth(m) 3"), std::string::npos) << yo10;  // 0 m raised to 3 m
  EXPECT_NE(yo11.find("b_arg: d_target_depth(m) 100"), std::string::npos) << yo11;
  EXPECT_NE(yo11.find("b_arg: c_target_depth(m) 10"), std::string::npos) << yo11;
  for (const char* arg : {"b_arg: start_when(enum) 2", "b_arg: num_half_cycles_to_do(nodim) -1",
                          "b_arg: end_action(enum) 2", "b_arg: d_use_bpump(enum) 2", "b_arg: d_use_pitch(enum) 3",
                          "b_arg: d_pitch_value(X) -0.4538", "b_arg: c_pitch_value(X) 0.4538", "<start:b_arg>",
                          "<end:b_arg>"}) {
    EXPECT_NE(yo11.find(arg), std::string::npos) << arg;
  }
  ASSERT_EQ(warnings.size(), 1u);  // the raised climb depth
  EXPECT_NE(warnings[0].find("yo10.ma"), std::string::npos);

  // The dive plan: one row per goto waypoint, naming its goto file, index and yo file.
  std::istringstream csv(read_text(dir.file("dive_plan.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("waypoint,goto_file,goto_index,", 0), 0u);
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);  // the zigzag turns at every leg end: four waypoints
  EXPECT_NE(rows[0].find(",goto_l10.ma,0,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[3].find(",goto_l10.ma,3,"), std::string::npos) << rows[3];
  const char* yo[] = {",yo10.ma,", ",yo11.ma,", ",yo11.ma,", ",yo10.ma,"};
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_NE(rows[i].find(yo[i]), std::string::npos) << rows[i];
  const std::string text = read_text(dir.file("dive_plan.txt"));
  EXPECT_NE(text.find("yo11.ma"), std::string::npos);
  EXPECT_NE(text.find("goto_l10.ma"), std::string::npos);

  // A first file name sets the numbers; the dive plan goes next to it.
  TempDir named;
  const auto numbered = export_route(r, ExportFormat::yo, named.file("yo20.ma"));
  EXPECT_EQ(named.entries(), (std::vector<std::string>{"dive_plan.csv", "dive_plan.txt", "yo20.ma", "yo21.ma"}));
  EXPECT_NE(read_text(named.file("dive_plan.csv")).find(",yo21.ma,"), std::string::npos);
  EXPECT_EQ(numbered.size(), 4u);
}

// --- Slocum missions (.mi) ----------------------------------------------------------------

TEST(MissionExport, OneMissionPerBandSegmentRunInSequence) {
  TempDir dir;
  // shallow, deep, deep, shallow: three segments, two band changes.
  PlanResult r = geo_route({13.6, 67.3}, zigzag(4), {shallow, deep, deep, shallow});
  std::vector<std::string> warnings;
  ExportOptions options;
  options.mi_surface_interval_s = 7200.0;
  options.mi_surface_at_waypoints = false;
  const auto files = export_route(r, ExportFormat::mission, dir.folder(), options, &warnings);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"band01.mi", "band02.mi", "band03.mi", "goto_l10.ma",
                                                      "goto_l11.ma", "goto_l12.ma", "mission_plan.txt", "yo10.ma",
                                                      "yo11.ma"}));
  EXPECT_EQ(files.size(), 9u);
  const char* yo_of[] = {"10", "11", "10"};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const std::string mi = read_text(dir.file("band0" + std::to_string(k + 1) + ".mi"));
    for (const std::string& arg :
         {std::string("behavior: abend\n"), std::string("behavior: goto_list\n    b_arg: args_from_file(enum) 1") +
                                                 std::to_string(k),
          std::string("behavior: yo\n    b_arg: args_from_file(enum) ") + yo_of[k],
          std::string("b_arg: start_when(enum) 3 "), std::string("b_arg: end_action(enum) 0 "),
          std::string("b_arg: when_secs(sec) 7200 "), std::string("sensor: u_use_current_correction(nodim) 1"),
          std::string("behavior: prepare_to_dive\n"), std::string("behavior: sensors_in\n")}) {
      EXPECT_NE(mi.find(arg), std::string::npos) << arg << "\n" << mi;
    }
    // No surfacing at every waypoint when the guidance does not surface there.
    EXPECT_EQ(mi.find("b_arg: start_when(enum) 8"), std::string::npos) << mi;
    // No line but comments, sensor:, behavior: and b_arg: lines.
    std::istringstream lines(mi);
    for (std::string line; std::getline(lines, line);) {
      const auto first = line.find_first_not_of(" \t");
      const std::string t = first == std::string::npos ? std::string() : line.substr(first);
      if (t.empty() || t[0] == '#') continue;
      EXPECT_TRUE(t.rfind("sensor: ", 0) == 0 || t.rfind("behavior: ", 0) == 0 || t.rfind("b_arg: ", 0) == 0) << t;
    }
  }
  // The goto files round-trip: together they are the goto export's waypoints,
  // each part starting where the one before ended.
  const std::vector<GotoWaypoint> all = goto_waypoints(r);
  std::vector<GeoPoint> back;
  for (int k = 0; k < 3; ++k) {
    const RouteWaypoints part = read_route(dir.file("goto_l1" + std::to_string(k) + ".ma"));
    ASSERT_TRUE(part.includes_start);
    if (k > 0) {
      EXPECT_NEAR(part.lonlat.front().lon, back.back().lon, 1e-4 * minute_deg);
      EXPECT_NEAR(part.lonlat.front().lat, back.back().lat, 1e-4 * minute_deg);
    }
    back.insert(back.end(), part.lonlat.begin() + 1, part.lonlat.end());
  }
  ASSERT_EQ(back.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_NEAR(back[i].lon, all[i].position.lon, 1e-4 * minute_deg);  // DDDMM.MMMM
    EXPECT_NEAR(back[i].lat, all[i].position.lat, 1e-4 * minute_deg);
  }
  // The plan says which to run when.
  const std::string plan = read_text(dir.file("mission_plan.txt"));
  EXPECT_NE(plan.find("sequence band01.mi band02.mi band03.mi"), std::string::npos) << plan;
  EXPECT_NE(plan.find("2 band change(s)"), std::string::npos) << plan;
  // One band: one mission; a second export into the folder removes the stale ones.
  r = geo_route({13.6, 67.3}, zigzag(4), {deep});
  (void)export_route(r, ExportFormat::mission, dir.folder());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"band01.mi", "goto_l10.ma", "mission_plan.txt", "yo10.ma"}));
  EXPECT_NE(read_text(dir.file("band01.mi")).find("b_arg: start_when(enum) 8"), std::string::npos);
  EXPECT_EQ(parse_export_format("mission"), ExportFormat::mission);
  // A cartesian result cannot be flown by a Slocum mission.
  PlanResult flat = r;
  flat.geo.reset();
  EXPECT_THROW((void)export_route(flat, ExportFormat::mission, dir.folder()), InputError);
}

// --- KML, GeoJSON, GPX ---------------------------------------------------------------------

std::vector<GeoPoint> parse_kml_coordinates(const std::string& text) {
  std::vector<GeoPoint> points;
  std::istringstream in(text);
  std::string tuple;
  while (in >> tuple) {
    GeoPoint p;
    char comma = 0;
    std::istringstream t(tuple);
    t >> p.lon >> comma >> p.lat;
    points.push_back(p);
  }
  return points;
}

TEST(KmlExport, WellFormedWithTheLegCoordinatesAndTimes) {
  TempDir dir;
  const PlanResult r = geo_route({-73.9, 40.4}, zigzag(6), {shallow, deep});
  const auto files = export_route(r, ExportFormat::kml, dir.file("route.kml"));
  ASSERT_EQ(files, std::vector<std::string>{dir.file("route.kml")});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(files[0].c_str()));
  const pugi::xml_node document = doc.child("kml").child("Document");
  ASSERT_TRUE(document);
  EXPECT_STREQ(doc.child("kml").attribute("xmlns").value(), "http://www.opengis.net/kml/2.2");
  const std::vector<GeoPoint> expected = route_lonlat(r);
  const pugi::xml_node line = document.child("Placemark").child("LineString");
  const std::vector<GeoPoint> coords = parse_kml_coordinates(line.child_value("coordinates"));
  ASSERT_EQ(coords.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(coords[i].lon, expected[i].lon, 1e-9);
    EXPECT_NEAR(coords[i].lat, expected[i].lat, 1e-9);
  }
  std::size_t i = 0;
  for (const pugi::xml_node mark : document.child("Folder").children("Placemark")) {
    ASSERT_LT(i, expected.size());
    const double t = i == 0 ? r.legs[0].depart : r.legs[i - 1].arrive;
    EXPECT_EQ(std::string(mark.child("TimeStamp").child_value("when")), format_iso8601_utc(start_2016 + t));
    const std::vector<GeoPoint> p = parse_kml_coordinates(mark.child("Point").child_value("coordinates"));
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NEAR(p[0].lon, expected[i].lon, 1e-9);
    EXPECT_NEAR(p[0].lat, expected[i].lat, 1e-9);
    const std::string description = mark.child_value("description");
    EXPECT_NE(description.find("climb to"), std::string::npos);
    EXPECT_NE(description.find("dive to"), std::string::npos);
    ++i;
  }
  EXPECT_EQ(i, expected.size());
}

TEST(GeoJsonExport, FeatureCollectionWithTimesAndWaypoints) {
  TempDir dir;
  const PlanResult r = geo_route({151.2, -33.9}, zigzag(5), {shallow, deep});
  const auto files = export_route(r, ExportFormat::geojson, dir.file("route.geojson"));
  const nlohmann::json j = nlohmann::json::parse(read_text(files.at(0)));
  EXPECT_EQ(j["type"], "FeatureCollection");
  const nlohmann::json& line = j["features"][0];
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  const std::vector<GeoPoint> expected = route_lonlat(r);
  ASSERT_EQ(line["geometry"]["coordinates"].size(), expected.size());
  ASSERT_EQ(line["properties"]["times"].size(), expected.size());
  ASSERT_EQ(line["properties"]["seconds"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(line["geometry"]["coordinates"][i][0].get<double>(), expected[i].lon, 1e-9);
    EXPECT_NEAR(line["geometry"]["coordinates"][i][1].get<double>(), expected[i].lat, 1e-9);
    const double t = i == 0 ? r.legs[0].depart : r.legs[i - 1].arrive;
    EXPECT_DOUBLE_EQ(line["properties"]["seconds"][i].get<double>(), t);
    EXPECT_EQ(line["properties"]["times"][i], format_iso8601_utc(start_2016 + t));
  }
  ASSERT_EQ(j["features"].size(), expected.size() + 1);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const nlohmann::json& f = j["features"][i + 1];
    EXPECT_EQ(f["geometry"]["type"], "Point");
    EXPECT_NEAR(f["geometry"]["coordinates"][0].get<double>(), expected[i].lon, 1e-9);
    EXPECT_NEAR(f["geometry"]["coordinates"][1].get<double>(), expected[i].lat, 1e-9);
    EXPECT_TRUE(f["properties"]["arrival"].is_string());
    const Leg& leg = i == 0 ? r.legs[0] : r.legs[i - 1];
    EXPECT_EQ(f["properties"]["climb_to"].get<double>(), leg.climb_to);
    EXPECT_EQ(f["properties"]["dive_to"].get<double>(), leg.dive_to);
  }
  // Read back: the same points and the per-leg profiles.
  const RouteWaypoints back = read_route(files[0]);
  EXPECT_TRUE(back.geodetic);
  ASSERT_EQ(back.lonlat.size(), expected.size());
  EXPECT_NEAR(back.lonlat[3].lat, expected[3].lat, 1e-12);
  ASSERT_EQ(back.profiles.size(), r.legs.size());
  EXPECT_EQ(back.profiles[1], r.legs[1].profile);
  ASSERT_EQ(back.depths.size(), r.legs.size());
  EXPECT_EQ(back.depths[1].dive_to, 100.0);
}

TEST(GpxExport, RouteWithNamedTimedPoints) {
  TempDir dir;
  const PlanResult r = geo_route({-58.4, -34.6}, zigzag(4), {deep});
  const auto files = export_route(r, ExportFormat::gpx, dir.file("route.gpx"));
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(files.at(0).c_str()));
  const pugi::xml_node gpx = doc.child("gpx");
  EXPECT_STREQ(gpx.attribute("version").value(), "1.1");
  EXPECT_STREQ(gpx.attribute("xmlns").value(), "http://www.topografix.com/GPX/1/1");
  const std::vector<GeoPoint> expected = route_lonlat(r);
  std::size_t i = 0;
  for (const pugi::xml_node pt : gpx.child("rte").children("rtept")) {
    ASSERT_LT(i, expected.size());
    EXPECT_NEAR(pt.attribute("lat").as_double(), expected[i].lat, 1e-9);
    EXPECT_NEAR(pt.attribute("lon").as_double(), expected[i].lon, 1e-9);
    EXPECT_FALSE(std::string(pt.child_value("name")).empty());
    const double t = i == 0 ? r.legs[0].depart : r.legs[i - 1].arrive;
    EXPECT_EQ(std::string(pt.child_value("time")), format_iso8601_utc(start_2016 + t));
    ++i;
  }
  EXPECT_EQ(i, expected.size());
}

// --- CSV ------------------------------------------------------------------------------------

TEST(CsvExport, OneRowPerLegAndReadsBack) {
  TempDir dir;
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(7), {shallow, deep});
  const auto files = export_route(r, ExportFormat::csv, dir.file("route.csv"));
  std::istringstream in(read_text(files.at(0)));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "leg,from_lon,from_lat,to_lon,to_lat,depart_s,arrive_s,depart_utc,arrive_utc,profile,climb_to_m,dive_to_m,"
            "heading_deg,ground_speed_m_s,length_m");
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), r.legs.size());
  const std::vector<GeoPoint> expected = route_lonlat(r);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream s(rows[i]);
    std::string field;
    while (std::getline(s, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 15u);
    EXPECT_EQ(f[0], std::to_string(i));
    EXPECT_NEAR(std::stod(f[3]), expected[i + 1].lon, 1e-9);
    EXPECT_NEAR(std::stod(f[4]), expected[i + 1].lat, 1e-9);
    EXPECT_DOUBLE_EQ(std::stod(f[6]), r.legs[i].arrive);
    EXPECT_EQ(f[8], format_iso8601_utc(start_2016 + r.legs[i].arrive));
    EXPECT_DOUBLE_EQ(std::stod(f[11]), r.legs[i].dive_to);
    EXPECT_DOUBLE_EQ(std::stod(f[14]), r.legs[i].length);
  }
  const RouteWaypoints back = read_route(files[0]);
  EXPECT_EQ(back.format, "csv");
  ASSERT_EQ(back.lonlat.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_DOUBLE_EQ(back.lonlat[i].lon, expected[i].lon);
    EXPECT_DOUBLE_EQ(back.lonlat[i].lat, expected[i].lat);
  }
  ASSERT_EQ(back.profiles.size(), r.legs.size());
  EXPECT_EQ(back.profiles[1], 1);
  // And to frame positions again.
  const LocalFrame frame = r.geo->frame();
  const std::vector<Vec2> xy = route_frame_positions(back, &frame);
  EXPECT_NEAR(xy.back().x, r.legs.back().to.x, 1e-6);
  EXPECT_NEAR(xy.back().y, r.legs.back().to.y, 1e-6);
  EXPECT_THROW((void)route_frame_positions(back, nullptr), InputError);
}

// --- NetCDF ------------------------------------------------------------------------------------

std::string text_attribute(int nc, int var, const char* name) {
  std::size_t length = 0;
  if (nc_inq_attlen(nc, var, name, &length) != NC_NOERR) return "<missing>";
  std::string value(length, '\0');
  nc_get_att_text(nc, var, name, value.data());
  return value;
}

TEST(NetcdfExport, CfTrajectoryReadableWithNetcdf) {
  TempDir dir;
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(5), {shallow, deep});
  const auto files = export_route(r, ExportFormat::netcdf, dir.file("route.nc"));
  int nc = -1;
  ASSERT_EQ(nc_open(files.at(0).c_str(), NC_NOWRITE, &nc), NC_NOERR);
  EXPECT_EQ(text_attribute(nc, NC_GLOBAL, "featureType"), "trajectory");
  EXPECT_EQ(text_attribute(nc, NC_GLOBAL, "Conventions"), "CF-1.8");
  int obs = -1;
  std::size_t n = 0;
  ASSERT_EQ(nc_inq_dimid(nc, "obs", &obs), NC_NOERR);
  nc_inq_dimlen(nc, obs, &n);
  const std::vector<GeoPoint> expected = route_lonlat(r);
  ASSERT_EQ(n, expected.size());
  const auto values = [&](const char* name) {
    int var = -1;
    EXPECT_EQ(nc_inq_varid(nc, name, &var), NC_NOERR) << name;
    std::vector<double> v(n);
    EXPECT_EQ(nc_get_var_double(nc, var, v.data()), NC_NOERR) << name;
    return std::make_pair(var, v);
  };
  const auto [time_var, time] = values("time");
  const auto [lat_var, lat] = values("lat");
  const auto [lon_var, lon] = values("lon");
  const auto [min_var, depth_min] = values("depth_min");
  const auto [max_var, depth_max] = values("depth_max");
  EXPECT_EQ(text_attribute(nc, time_var, "units"), "seconds since 2016-02-02T12:00:00Z");
  EXPECT_EQ(text_attribute(nc, time_var, "standard_name"), "time");
  EXPECT_EQ(text_attribute(nc, lat_var, "standard_name"), "latitude");
  EXPECT_EQ(text_attribute(nc, lon_var, "standard_name"), "longitude");
  EXPECT_EQ(text_attribute(nc, lat_var, "units"), "degrees_north");
  EXPECT_EQ(text_attribute(nc, lon_var, "units"), "degrees_east");
  EXPECT_EQ(text_attribute(nc, min_var, "positive"), "down");
  for (std::size_t i = 0; i < n; ++i) {
    const Leg& leg = i == 0 ? r.legs[0] : r.legs[i - 1];
    EXPECT_DOUBLE_EQ(time[i], i == 0 ? leg.depart : leg.arrive);
    EXPECT_NEAR(lat[i], expected[i].lat, 1e-12);
    EXPECT_NEAR(lon[i], expected[i].lon, 1e-12);
    EXPECT_EQ(depth_min[i], leg.climb_to);
    EXPECT_EQ(depth_max[i], leg.dive_to);
  }
  int traj = -1;
  ASSERT_EQ(nc_inq_varid(nc, "trajectory", &traj), NC_NOERR);
  EXPECT_EQ(text_attribute(nc, traj, "cf_role"), "trajectory_id");
  std::size_t id_length = 0;
  int id_dims[NC_MAX_VAR_DIMS];
  nc_inq_vardimid(nc, traj, id_dims);
  nc_inq_dimlen(nc, id_dims[0], &id_length);
  std::string id(id_length, '\0');
  nc_get_var_text(nc, traj, id.data());
  EXPECT_EQ(id, "export-test");
  nc_close(nc);
}

// --- cartesian results, option parsing, errors -------------------------------------------------

TEST(CartesianExport, CsvAndGeoJsonInTheLocalFrameOthersRefuse) {
  TempDir dir;
  PlanResult r = geo_route({13.6, 67.3}, {{0.0, 0.0}, {0.4, 0.0}, {0.8, 0.3}, {1.0, 1.0}}, {shallow});
  r.geo.reset();
  const auto csv = export_route(r, ExportFormat::csv, dir.file("route.csv"));
  std::istringstream in(read_text(csv.at(0)));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("leg,from_x,from_y,to_x,to_y,", 0), 0u) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, r.legs.size());

  const auto geojson = export_route(r, ExportFormat::geojson, dir.file("route.geojson"));
  const nlohmann::json j = nlohmann::json::parse(read_text(geojson.at(0)));
  EXPECT_EQ(j["crs"]["properties"]["name"], "auvplan:local-frame");
  const nlohmann::json& line = j["features"][0];
  EXPECT_EQ(line["properties"]["frame"], "local");
  EXPECT_NE(line["properties"]["crs"].get<std::string>().find("local"), std::string::npos);
  EXPECT_EQ(line["geometry"]["coordinates"][1][0].get<double>(), 0.4);
  EXPECT_EQ(line["geometry"]["coordinates"][3][1].get<double>(), 1.0);
  EXPECT_FALSE(line["properties"].contains("times"));

  for (const std::string& path : csv) {
    const RouteWaypoints back = read_route(path);
    EXPECT_FALSE(back.geodetic);
    ASSERT_EQ(back.xy.size(), 4u);
    EXPECT_EQ(back.xy[2].y, 0.3);
    EXPECT_EQ(route_frame_positions(back, nullptr).size(), 4u);
  }
  const RouteWaypoints back = read_route(geojson[0]);
  EXPECT_FALSE(back.geodetic);
  EXPECT_EQ(back.xy[2].x, 0.8);

  for (const ExportFormat f : {ExportFormat::kml, ExportFormat::gpx, ExportFormat::goto_list, ExportFormat::yo,
                               ExportFormat::netcdf}) {
    const std::string message = input_error_message([&] { (void)export_route(r, f, dir.folder() + "x"); });
    EXPECT_NE(message.find(std::string("format ") + to_string(f) + " needs a geodetic mission (lon/lat)"),
              std::string::npos)
        << message;
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"route.csv", "route.geojson"}));
}

TEST(ExportRequest, ParsesFormatAndPath) {
  const ExportRequest a = parse_export_request("goto:out/");
  EXPECT_EQ(a.format, ExportFormat::goto_list);
  EXPECT_EQ(a.path, "out/");
  const ExportRequest b = parse_export_request("kml:C:/maps/route.kml");
  EXPECT_EQ(b.format, ExportFormat::kml);
  EXPECT_EQ(b.path, "C:/maps/route.kml");
  for (const char* name : {"goto", "yo", "kml", "geojson", "gpx", "csv", "netcdf"}) {
    EXPECT_STREQ(to_string(parse_export_format(name)), name);
  }
  for (const char* bad : {"kml", "kml:", ":route.kml", "shapefile:route.shp", ""}) {
    const std::string message = input_error_message([&] { (void)parse_export_request(bad); });
    EXPECT_NE(message.find("--export"), std::string::npos) << bad << ": " << message;
  }
  EXPECT_NE(input_error_message([] { (void)parse_export_request("shp:x", "-e"); }).find("unknown format 'shp'"),
            std::string::npos);
  EXPECT_THROW((void)parse_export_format("pdf"), InputError);
}

TEST(ExportErrors, NoRouteAndBadOptionsAreInputErrors) {
  TempDir dir;
  PlanResult none;
  none.geo = GeoReference{{13.6, 67.3}, start_2016};
  EXPECT_THROW((void)export_route(none, ExportFormat::kml, dir.file("a.kml")), InputError);
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(3), {shallow});
  ExportOptions bad;
  bad.max_waypoints = 0;
  EXPECT_THROW((void)export_route(r, ExportFormat::goto_list, dir.folder(), bad), InputError);
  bad = {};
  bad.list_when_wpt_dist_m = -1.0;
  EXPECT_THROW((void)export_route(r, ExportFormat::goto_list, dir.folder(), bad), InputError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ExportErrors, FailuresLeaveNoPartialFiles) {
  TempDir dir;
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(20), {shallow, deep});
  // A folder that does not exist: output_failed, nothing written anywhere.
  for (const ExportFormat f : {ExportFormat::kml, ExportFormat::geojson, ExportFormat::gpx, ExportFormat::csv,
                               ExportFormat::netcdf}) {
    try {
      (void)export_route(r, f, dir.file("missing/route.out"));
      ADD_FAILURE() << "no error for " << to_string(f);
    } catch (const InputError&) {
      ADD_FAILURE() << "an InputError for " << to_string(f);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::output_failed);
    }
  }
  EXPECT_TRUE(dir.entries().empty());
  // The third goto file cannot be written (a folder is in its place): the first two go too.
  fs::create_directory(dir.file("goto_l12.ma"));
  try {
    (void)export_route(r, ExportFormat::goto_list, dir.folder());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::output_failed);
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"goto_l12.ma"});
  // The dive plan cannot be written: the yo files go too.
  fs::create_directory(dir.file("dive_plan.txt"));
  EXPECT_THROW((void)export_route(r, ExportFormat::yo, dir.folder()), Error);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"dive_plan.txt", "goto_l12.ma"}));
}

// --- route readers ------------------------------------------------------------------------------

TEST(ReadRoute, ResultXmlAndSimpleCsv) {
  TempDir dir;
  const PlanResult r = geo_route({13.6, 67.3}, zigzag(3), {shallow, deep});
  write_text(dir.file("result.xml"), result_xml(r));
  const RouteWaypoints xml = read_route(dir.file("result.xml"));
  EXPECT_EQ(xml.format, "result_xml");
  EXPECT_TRUE(xml.geodetic);
  const std::vector<GeoPoint> expected = route_lonlat(r);
  ASSERT_EQ(xml.lonlat.size(), expected.size());
  EXPECT_NEAR(xml.lonlat[2].lon, expected[2].lon, 1e-12);
  EXPECT_EQ(xml.profiles, (std::vector<int>{0, 1, 1}));

  write_text(dir.file("simple.csv"), "# my route\nlon,lat\n13.6,67.3\n13.7, 67.35\n\n13.8,67.4\n");
  const RouteWaypoints simple = read_route(dir.file("simple.csv"));
  EXPECT_TRUE(simple.geodetic);
  ASSERT_EQ(simple.lonlat.size(), 3u);
  EXPECT_EQ(simple.lonlat[1].lat, 67.35);
  EXPECT_TRUE(simple.profiles.empty());

  write_text(dir.file("bare.txt"), "13.6,67.3\r\n-13.7,-67.35\r\n");
  const RouteWaypoints bare = read_route(dir.file("bare.txt"));
  ASSERT_EQ(bare.lonlat.size(), 2u);
  EXPECT_EQ(bare.lonlat[1].lon, -13.7);

  write_text(dir.file("xy.csv"), "x,y\n0,0\n0.5,1\n");
  const RouteWaypoints xy = read_route(dir.file("xy.csv"));
  EXPECT_FALSE(xy.geodetic);
  EXPECT_EQ(xy.xy[1].x, 0.5);

  // A hand-written goto list without the start line: targets only.
  write_text(dir.file("goto_l30.ma"),
             "behavior_name=goto_list\n<start:b_arg>\nb_arg: num_waypoints(nodim) 2\n<end:b_arg>\n"
             "<start:waypoints>\n-7353.7601 4022.5520 # first\n-7350.0000 4020.0000\n<end:waypoints>\n");
  const RouteWaypoints targets = read_route(dir.file("goto_l30.ma"));
  EXPECT_FALSE(targets.includes_start);
  ASSERT_EQ(targets.lonlat.size(), 2u);
  EXPECT_NEAR(targets.lonlat[0].lon, -(73.0 + 53.7601 / 60.0), 1e-12);
  EXPECT_NEAR(targets.lonlat[1].lat, 40.0 + 20.0 / 60.0, 1e-12);
}

TEST(ReadRoute, BadFilesNameTheLine) {
  TempDir dir;
  const auto message_for = [&](const std::string& name, const std::string& text) {
    write_text(dir.file(name), text);
    return input_error_message([&] { (void)read_route(dir.file(name)); });
  };
  const auto expect_line = [&](const std::string& message, const std::string& name, int line) {
    EXPECT_NE(message.find(dir.file(name) + ": line " + std::to_string(line) + ":"), std::string::npos) << message;
  };
  for (const char* name : {"empty.ma", "empty.csv", "empty.geojson", "empty.xml"}) {
    expect_line(message_for(name, " \n\n"), name, 1);
  }
  const std::string goto_head =
      "behavior_name=goto_list\n# comment\n<start:b_arg>\n    b_arg: num_waypoints(nodim) 2\n<end:b_arg>\n"
      "<start:waypoints>\n-7353.7601 4022.5520\n";
  expect_line(message_for("one.ma", goto_head + "-7350.0000\n<end:waypoints>\n"), "one.ma", 8);
  expect_line(message_for("text.ma", goto_head + "-7350.0000 north\n<end:waypoints>\n"), "text.ma", 8);
  expect_line(message_for("sixty.ma", goto_head + "-7360.0000 4020.0000\n<end:waypoints>\n"), "sixty.ma", 8);
  expect_line(message_for("barg.ma", "behavior_name=goto_list\n<start:b_arg>\nb_arg: num_waypoints 2\n"), "barg.ma", 3);
  expect_line(message_for("count.ma", goto_head + "-7350.0000 4020.0000\n-7340.0000 4010.0000\n<end:waypoints>\n"),
              "count.ma", 4);
  expect_line(message_for("open.ma", goto_head), "open.ma", 7);
  expect_line(message_for("yo.ma", "# a yo\nbehavior_name=yo\n"), "yo.ma", 2);

  expect_line(message_for("bad.csv", "lon,lat\n13.6,67.3\n13.7,abc\n"), "bad.csv", 3);
  expect_line(message_for("short.csv", "lon,lat\n13.6,67.3\n13.7\n"), "short.csv", 3);
  expect_line(message_for("range.csv", "lon,lat\n13.6,67.3\n13.7,97.3\n"), "range.csv", 3);
  expect_line(message_for("lonely.csv", "lon,lat\n13.6,67.3\n"), "lonely.csv", 2);

  expect_line(message_for("bad.geojson",
                          "{\"type\": \"LineString\",\n \"coordinates\": [\n  [13.6, 67.3],\n  [13.7, \"x\"]\n ]\n}\n"),
              "bad.geojson", 4);
  expect_line(message_for("syntax.geojson", "{\"type\": \"LineString\",\n \"coordinates\": [[13.6, 67.3],,]}\n"),
              "syntax.geojson", 2);
  const std::string leg_line = "<auvplan_result version=\"1\" status=\"ok\">\n<route>\n"
                               "<leg from_x=\"0\" from_y=\"0\" to_x=\"1\" to_y=\"1\" depart=\"0\" arrive=\"2\" "
                               "climb_to=\"0\" dive_to=\"50\"/>\n";
  expect_line(message_for("bad.xml", leg_line +
                                         "<leg from_x=\"1\" from_y=\"1\" to_x=\"east\" to_y=\"2\" depart=\"2\" "
                                         "arrive=\"3\" climb_to=\"0\" dive_to=\"50\"/>\n</route>\n</auvplan_result>\n"),
              "bad.xml", 4);
  expect_line(message_for("broken.xml", leg_line + "<leg\n</route>\n"), "broken.xml", 5);
  EXPECT_THROW((void)read_route(dir.file("does-not-exist.csv")), InputError);
}

}  // namespace
