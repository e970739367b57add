// Mission XML reading and result writing/reading (docs/mission-format.md,
// docs/file-formats.md).
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "auvplan/auvplan.hpp"
#include "test_support.hpp"

namespace {

using namespace auvplan;
namespace fs = std::filesystem;
using auvplan::testing::source_path;

const std::string example_path = source_path("examples/paper-meandering-jet.xml");

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty folder under the system temp folder, removed afterwards.
using auvplan::testing::TempDir;

// A small valid mission; `extra` goes inside <mission>, `current` replaces the <current> element.
std::string mission_xml(const std::string& extra = "",
                        const std::string& current = R"(<current model="meandering_jet"/>)") {
  return R"(<mission name="small">
  <region xmin="0" xmax="10" ymin="-4" ymax="4"/>
  <start x="0" y="0"/>
  <goal x="10" y="0"/>
  <grid spacing="1"/>
  <vehicle speed="0.5"/>
  )" + current + "\n  " +
         extra + "\n</mission>\n";
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Bit-for-bit equality of doubles (so that -0.0 != 0.0 and NaN == NaN would show).
#define EXPECT_BITS_EQ(a, b) EXPECT_EQ(bits(a), bits(b)) << #a " = " << (a) << ", " #b " = " << (b)

// Planning the example once is shared by the result tests (about 0.1 s).
const PlanResult& example_result() {
  static const PlanResult result = Planner(read_mission(example_path)).plan();
  return result;
}

PlanResult no_route_result() {
  // A current of -2 against a vehicle of speed 0.5 heading east: no edge is feasible.
  return Planner(parse_mission(mission_xml("", R"(<current model="uniform" u="-2"/>)"), "no-route")).plan();
}

// ---------------------------------------------------------------- parse_mission

TEST(MissionXml, ExampleGivesExactlyTheExpectedFields) {
  const Mission m = parse_mission(read_text(example_path), "example.xml");
  EXPECT_EQ(m.name, "paper-meandering-jet");
  EXPECT_EQ(m.source, "example.xml");
  EXPECT_EQ(m.region.x_min, 0.0);
  EXPECT_EQ(m.region.x_max, 10.0);
  EXPECT_EQ(m.region.y_min, -4.0);
  EXPECT_EQ(m.region.y_max, 4.0);
  EXPECT_EQ(m.start, (Vec2{0.0, 0.0}));
  EXPECT_EQ(m.start_time, 0.0);
  EXPECT_EQ(m.goal, (Vec2{10.0, 0.0}));
  EXPECT_EQ(m.grid.sectors, 3);
  EXPECT_EQ(m.grid.spacing, 0.4);
  EXPECT_EQ(m.vehicle.speed, 0.5);
  ASSERT_TRUE(m.dive_profiles.has_value());
  EXPECT_EQ(m.dive_profiles->z_min, 0.0);
  EXPECT_EQ(m.dive_profiles->z_max, 200.0);
  EXPECT_EQ(m.dive_profiles->z_climb_to_max, 40.0);
  EXPECT_EQ(m.dive_profiles->z_min_range, 50.0);
  EXPECT_EQ(m.dive_profiles->n_climb_to_levels, 4);
  EXPECT_EQ(m.dive_profiles->n_dive_to_levels, 6);
  EXPECT_EQ(m.current.model, "meandering_jet");
  EXPECT_TRUE(m.current.parameters.empty());
  EXPECT_EQ(m.current.source, "example.xml: <current>");
  EXPECT_EQ(m.search.algorithm, SearchAlgorithm::astar);
  EXPECT_EQ(m.integration.max_step, 0.0);
  EXPECT_EQ(m.integration.tolerance, 0.0);  // the model's default
}

TEST(MissionXml, ReadMissionEqualsParseMissionWithThePathAsSource) {
  const Mission m = read_mission(example_path);
  EXPECT_EQ(m.source, example_path);
  EXPECT_EQ(m.name, "paper-meandering-jet");
  EXPECT_EQ(m.grid.spacing, 0.4);
}

TEST(MissionXml, ReadMissionOfAMissingFileNamesIt) {
  try {
    (void)read_mission("/nonexistent/auvplan/mission.xml");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid_input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/auvplan/mission.xml"), std::string::npos) << e.what();
  }
}

TEST(MissionXml, OptionalElementsAndAttributesTakeTheirDefaults) {
  const Mission m = parse_mission(mission_xml(), "small");
  EXPECT_EQ(m.start_time, 0.0);
  EXPECT_EQ(m.grid.sectors, 3);
  EXPECT_FALSE(m.dive_profiles.has_value());
  EXPECT_EQ(m.search.algorithm, SearchAlgorithm::astar);
  EXPECT_EQ(m.integration.max_step, 0.0);
  EXPECT_EQ(m.integration.tolerance, IntegrationConfig{}.tolerance);
  EXPECT_EQ(m.integration.tolerance, 0.0);

  const Mission unnamed = parse_mission(
      R"(<mission><region xmin="0" xmax="1" ymin="0" ymax="1"/><start x="0" y="0"/><goal x="1" y="1"/>
         <grid spacing="0.5"/><vehicle speed="1"/><current model="uniform"/></mission>)",
      "unnamed");
  EXPECT_EQ(unnamed.name, "mission");
}

TEST(MissionXml, WithoutDiveProfilesOneBandSpansTheFieldsDepthRange) {
  const Mission m = parse_mission(mission_xml(), "small");
  const auto field = make_field(m.current);
  const std::vector<DiveProfile> profiles = mission_profiles(m, *field);
  ASSERT_EQ(profiles.size(), 1u);
  EXPECT_EQ(profiles[0].climb_to, field->depth_range().top);
  EXPECT_EQ(profiles[0].dive_to, field->depth_range().bottom);
  EXPECT_EQ(profiles[0].dive_to, 200.0);

  // The band follows the field: a shallower field gives a shallower band.
  const Mission shallow = parse_mission(mission_xml("", R"(<current model="uniform" depth_max="120"/>)"), "shallow");
  const auto shallow_field = make_field(shallow.current);
  const std::vector<DiveProfile> shallow_profiles = mission_profiles(shallow, *shallow_field);
  ASSERT_EQ(shallow_profiles.size(), 1u);
  EXPECT_EQ(shallow_profiles[0].climb_to, 0.0);
  EXPECT_EQ(shallow_profiles[0].dive_to, 120.0);
}

TEST(MissionXml, EmptyDiveProfilesElementTakesTableIDefaults) {
  const Mission m = parse_mission(mission_xml("<dive_profiles/>"), "small");
  ASSERT_TRUE(m.dive_profiles.has_value());
  const DiveProfileConfig defaults;
  EXPECT_EQ(m.dive_profiles->z_min, defaults.z_min);
  EXPECT_EQ(m.dive_profiles->z_max, defaults.z_max);
  EXPECT_EQ(m.dive_profiles->z_climb_to_max, defaults.z_climb_to_max);
  EXPECT_EQ(m.dive_profiles->z_min_range, defaults.z_min_range);
  EXPECT_EQ(m.dive_profiles->n_climb_to_levels, defaults.n_climb_to_levels);
  EXPECT_EQ(m.dive_profiles->n_dive_to_levels, defaults.n_dive_to_levels);
  EXPECT_EQ(mission_profiles(m, *make_field(m.current)).size(), 20u);
}

TEST(MissionXml, SearchAndIntegrationAreRead) {
  const Mission m = parse_mission(
      mission_xml(R"(<search algorithm="dijkstra"/><integration max_step="0.05" tolerance="1e-10"/>)"), "small");
  EXPECT_EQ(m.search.algorithm, SearchAlgorithm::dijkstra);
  EXPECT_EQ(m.integration.max_step, 0.05);
  EXPECT_EQ(m.integration.tolerance, 1e-10);

  const Mission astar = parse_mission(mission_xml(R"(<search algorithm="astar"/>)"), "small");
  EXPECT_EQ(astar.search.algorithm, SearchAlgorithm::astar);
  const Mission no_algorithm = parse_mission(mission_xml("<search/>"), "small");
  EXPECT_EQ(no_algorithm.search.algorithm, SearchAlgorithm::astar);
  // Refinement is on unless the mission turns it off.
  EXPECT_TRUE(no_algorithm.search.refine);
  EXPECT_TRUE(parse_mission(mission_xml(R"(<search refine="on"/>)"), "small").search.refine);
  EXPECT_FALSE(parse_mission(mission_xml(R"(<search refine="off"/>)"), "small").search.refine);
}

TEST(MissionXml, StartTimeAndNumberSyntax) {
  // Leading '+', exponents and surrounding blanks are accepted.
  const Mission m = parse_mission(
      R"(<mission><region xmin="-1e1" xmax=" +10 " ymin="-4" ymax="4"/><start x="-10" y="0" time="2.5e-1"/>
         <goal x="10" y="0"/><grid sectors="4" spacing="1"/><vehicle speed="0.5"/><current model="uniform"/></mission>)",
      "syntax");
  EXPECT_EQ(m.region.x_min, -10.0);
  EXPECT_EQ(m.region.x_max, 10.0);
  EXPECT_EQ(m.start_time, 0.25);
  EXPECT_EQ(m.grid.sectors, 4);
}

TEST(MissionXml, ModelParameterOverridesReachTheField) {
  const Mission defaults = parse_mission(mission_xml(), "small");
  const Mission stronger = parse_mission(mission_xml("", R"(<current model="meandering_jet" W0="0.7"/>)"), "small");
  ASSERT_EQ(stronger.current.parameters.size(), 1u);
  EXPECT_EQ(stronger.current.parameters[0].first, "W0");
  EXPECT_EQ(stronger.current.parameters[0].second, 0.7);

  const auto f_default = make_field(defaults.current);
  const auto f_stronger = make_field(stronger.current);
  // At t = 0 the wind current is W0 at the surface and 0 below z_surface (15 m),
  // so surface minus deep velocity is W0 in x.
  const double x = 3.0;
  const double y = 0.5;
  const Vec2 deep = f_stronger->velocity(x, y, 100.0, 0.0);
  EXPECT_EQ(deep, f_default->velocity(x, y, 100.0, 0.0));
  EXPECT_NEAR(f_stronger->velocity(x, y, 0.0, 0.0).x - deep.x, 0.7, 1e-12);
  EXPECT_NEAR(f_default->velocity(x, y, 0.0, 0.0).x - deep.x, 0.5, 1e-12);
  EXPECT_NE(f_stronger->velocity(x, y, 0.0, 0.0), f_default->velocity(x, y, 0.0, 0.0));

  // z_surface moves where the surface layer ends.
  const Mission deeper_layer =
      parse_mission(mission_xml("", R"(<current model="meandering_jet" z_surface="30"/>)"), "small");
  const auto f_deeper = make_field(deeper_layer.current);
  EXPECT_EQ(f_default->velocity(x, y, 20.0, 0.0), f_default->velocity(x, y, 100.0, 0.0));
  EXPECT_NEAR(f_deeper->velocity(x, y, 20.0, 0.0).x - f_deeper->velocity(x, y, 100.0, 0.0).x,
              0.5 * (1.0 - 20.0 / 30.0), 1e-12);
}

TEST(MissionXml, UniformAndLinearShearParametersReachTheField) {
  const Mission uniform =
      parse_mission(mission_xml("", R"(<current model="uniform" u="0.25" v="-0.125" depth_max="80"/>)"), "u");
  const auto fu = make_field(uniform.current);
  EXPECT_EQ(fu->model_name(), "uniform");
  EXPECT_EQ(fu->velocity(1.0, 2.0, 10.0, 3.0), (Vec2{0.25, -0.125}));
  EXPECT_EQ(fu->depth_range().bottom, 80.0);

  const Mission oscillating = parse_mission(
      mission_xml("", R"(<current model="uniform" u="0.25" amplitude_u="0.5" omega="2"/>)"), "u");
  const auto fo = make_field(oscillating.current);
  EXPECT_NEAR(fo->velocity(0.0, 0.0, 0.0, 0.5).x, 0.25 + 0.5 * std::cos(1.0), 1e-15);

  const Mission shear = parse_mission(mission_xml("", R"(<current model="linear_shear" shear="0.5"/>)"), "s");
  const auto fs_ = make_field(shear.current);
  EXPECT_EQ(fs_->model_name(), "linear_shear");
  EXPECT_EQ(fs_->velocity(4.0, 2.0, 0.0, 0.0), (Vec2{1.0, 0.0}));
  EXPECT_EQ(fs_->velocity(4.0, -3.0, 50.0, 7.0), (Vec2{-1.5, 0.0}));
}

TEST(MissionXml, ErrorsNameTheSourceElementAttributeAndValue) {
  struct Case {
    std::string xml;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {mission_xml("", R"(<current model="meandering_jet" W0="strong"/>)"),
       {"src: <current W0=\"strong\">", "not a finite number"}},
      {mission_xml("", R"(<current model="gulf_stream"/>)"), {"src: <current model=\"gulf_stream\">", "unknown"}},
      {mission_xml("", R"(<current model="uniform" W0="0.7"/>)"), {"src: <current W0=\"0.7\">", "unknown"}},
      {mission_xml("", R"(<current model="meandering_jet" z_surface="0"/>)"), {"src: <current>", "z_surface", "0"}},
      {mission_xml(R"(<integration tolerance="-1"/>)"), {"src: <integration tolerance=\"-1\">"}},
      {mission_xml(R"(<integration min_steps="4"/>)"), {"src: <integration min_steps=\"4\">", "unknown"}},
      {mission_xml(R"(<search algorithm="bfs"/>)"), {"src: <search algorithm=\"bfs\">"}},
      {mission_xml(R"(<search refine="yes"/>)"), {"src: <search refine=\"yes\">", "'on' or 'off'"}},
      {mission_xml(R"(<dive_profiles z_max="-1"/>)"), {"src: <dive_profiles> z_max=-1"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.xml);
    try {
      (void)parse_mission(c.xml, "src");
      ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
      for (const std::string& s : c.expected) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------- result XML

TEST(ResultXml, RoundTripIsBitForBit) {
  const PlanResult& r = example_result();
  ASSERT_EQ(r.status, SearchStatus::ok);
  ASSERT_FALSE(r.legs.empty());

  const TempDir dir;
  const std::string path = (dir.path() / "result.xml").string();
  const std::string xml = result_xml(r);
  write_file_atomically(path, xml);
  EXPECT_EQ(read_text(path), xml);
  const PlanResult back = read_result_xml(path);

  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.mission_name, "paper-meandering-jet");
  EXPECT_BITS_EQ(back.depart_time, r.depart_time);
  EXPECT_BITS_EQ(back.arrival_time, r.arrival_time);
  EXPECT_BITS_EQ(back.travel_time, r.travel_time);
  EXPECT_BITS_EQ(back.distance, r.distance);
  ASSERT_EQ(back.profiles.size(), r.profiles.size());
  for (std::size_t i = 0; i < r.profiles.size(); ++i) {
    EXPECT_BITS_EQ(back.profiles[i].climb_to, r.profiles[i].climb_to);
    EXPECT_BITS_EQ(back.profiles[i].dive_to, r.profiles[i].dive_to);
  }
  ASSERT_EQ(back.legs.size(), r.legs.size());
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    SCOPED_TRACE("leg " + std::to_string(i));
    const Leg& a = r.legs[i];
    const Leg& b = back.legs[i];
    EXPECT_BITS_EQ(b.from.x, a.from.x);
    EXPECT_BITS_EQ(b.from.y, a.from.y);
    EXPECT_BITS_EQ(b.to.x, a.to.x);
    EXPECT_BITS_EQ(b.to.y, a.to.y);
    EXPECT_BITS_EQ(b.depart, a.depart);
    EXPECT_BITS_EQ(b.arrive, a.arrive);
    EXPECT_EQ(b.profile, a.profile);
    EXPECT_BITS_EQ(b.climb_to, a.climb_to);
    EXPECT_BITS_EQ(b.dive_to, a.dive_to);
    EXPECT_BITS_EQ(b.heading_deg, a.heading_deg);
    EXPECT_BITS_EQ(b.ground_speed, a.ground_speed);
    EXPECT_BITS_EQ(b.length, a.length);
  }
  // Legs chain: each starts where and when the previous one ended.
  for (std::size_t i = 1; i < back.legs.size(); ++i) {
    EXPECT_EQ(back.legs[i].from, back.legs[i - 1].to);
    EXPECT_BITS_EQ(back.legs[i].depart, back.legs[i - 1].arrive);
  }
  EXPECT_BITS_EQ(back.legs.back().arrive, back.arrival_time);
}

TEST(ResultXml, NumbersArePrintedWith17SignificantDigits) {
  const PlanResult& r = example_result();
  const std::string xml = result_xml(r);
  char text[64];
  std::snprintf(text, sizeof text, "arrive=\"%.17g\"", r.legs.front().arrive);
  EXPECT_NE(xml.find(text), std::string::npos) << text;
  std::snprintf(text, sizeof text, "arrival_time=\"%.17g\"", r.arrival_time);
  EXPECT_NE(xml.find(text), std::string::npos) << text;
  EXPECT_NE(xml.find("<auvplan_result version=\"1\" mission=\"paper-meandering-jet\" status=\"ok\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<stats algorithm=\"astar\""), std::string::npos);
}

TEST(ResultXml, NoRouteRoundTripsWithInfiniteTimes) {
  const PlanResult r = no_route_result();
  ASSERT_EQ(r.status, SearchStatus::no_route);
  EXPECT_TRUE(r.legs.empty());
  EXPECT_TRUE(std::isinf(r.arrival_time));
  const std::string xml = result_xml(r);
  EXPECT_EQ(xml.find("arrival_time"), std::string::npos);  // no number for a missing route
  const TempDir dir;
  const std::string path = (dir.path() / "none.xml").string();
  write_file_atomically(path, xml);
  const PlanResult back = read_result_xml(path);
  EXPECT_EQ(back.status, SearchStatus::no_route);
  EXPECT_TRUE(back.legs.empty());
  EXPECT_TRUE(std::isinf(back.arrival_time));
  EXPECT_TRUE(std::isinf(back.travel_time));
  EXPECT_EQ(back.profiles.size(), 1u);
}

TEST(ResultXml, ReadingABadFileThrowsInputError) {
  const TempDir dir;
  const std::string garbage = (dir.path() / "garbage.xml").string();
  write_file_atomically(garbage, "<auvplan_result status=\"ok\"><route><leg from_x=\"1\"");
  EXPECT_THROW((void)read_result_xml(garbage), InputError);
  const std::string other_root = (dir.path() / "mission.xml").string();
  write_file_atomically(other_root, read_text(example_path));
  EXPECT_THROW((void)read_result_xml(other_root), InputError);
  EXPECT_THROW((void)read_result_xml((dir.path() / "absent.xml").string()), InputError);
  const std::string bad_number = (dir.path() / "bad_number.xml").string();
  write_file_atomically(bad_number,
                        "<auvplan_result status=\"ok\"><route><leg from_x=\"0\" from_y=\"0\" to_x=\"1\" to_y=\"0\" "
                        "depart=\"0\" arrive=\"nan\" climb_to=\"0\" dive_to=\"50\"/></route></auvplan_result>");
  try {
    (void)read_result_xml(bad_number);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("<leg arrive=\"nan\">"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- JSON

TEST(ResultJson, HasTheSummaryLegsAndStats) {
  const PlanResult& r = example_result();
  const nlohmann::json j = nlohmann::json::parse(result_json(r));
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("mission"), "paper-meandering-jet");
  EXPECT_EQ(j.at("travel_time").get<double>(), r.travel_time);
  EXPECT_EQ(j.at("arrival_time").get<double>(), r.arrival_time);
  EXPECT_EQ(j.at("depart_time").get<double>(), r.depart_time);
  EXPECT_EQ(j.at("distance").get<double>(), r.distance);
  const nlohmann::json& legs = j.at("legs");
  ASSERT_TRUE(legs.is_array());
  ASSERT_EQ(legs.size(), r.legs.size());
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    SCOPED_TRACE("leg " + std::to_string(i));
    const nlohmann::json& l = legs[i];
    ASSERT_TRUE(l.at("from").is_array());
    ASSERT_EQ(l.at("from").size(), 2u);
    EXPECT_EQ(l.at("from")[0].get<double>(), r.legs[i].from.x);
    EXPECT_EQ(l.at("from")[1].get<double>(), r.legs[i].from.y);
    EXPECT_EQ(l.at("to")[0].get<double>(), r.legs[i].to.x);
    EXPECT_EQ(l.at("to")[1].get<double>(), r.legs[i].to.y);
    EXPECT_EQ(l.at("depart").get<double>(), r.legs[i].depart);
    EXPECT_EQ(l.at("arrive").get<double>(), r.legs[i].arrive);
    EXPECT_EQ(l.at("climb_to").get<double>(), r.legs[i].climb_to);
    EXPECT_EQ(l.at("dive_to").get<double>(), r.legs[i].dive_to);
    EXPECT_EQ(l.at("profile").get<int>(), r.legs[i].profile);
  }
  const nlohmann::json& stats = j.at("stats");
  EXPECT_EQ(stats.at("nodes_expanded").get<std::uint64_t>(), r.stats.nodes_expanded);
  EXPECT_EQ(stats.at("edges_evaluated").get<std::uint64_t>(), r.stats.edges_evaluated);
  EXPECT_EQ(stats.at("profile_evaluations").get<std::uint64_t>(), r.stats.profile_evaluations);
  EXPECT_GT(stats.at("nodes_expanded").get<std::uint64_t>(), 0u);
  EXPECT_GT(stats.at("profile_evaluations").get<std::uint64_t>(), 0u);
  EXPECT_EQ(stats.at("algorithm"), "astar");
}

TEST(ResultJson, NoRouteHasNullTimes) {
  const nlohmann::json j = nlohmann::json::parse(result_json(no_route_result()));
  EXPECT_EQ(j.at("status"), "no_route");
  EXPECT_TRUE(j.at("travel_time").is_null());
  EXPECT_TRUE(j.at("arrival_time").is_null());
  EXPECT_TRUE(j.at("legs").is_array());
  EXPECT_TRUE(j.at("legs").empty());
}

TEST(ProfilesJson, GivesTheTwentyTableIProfiles) {
  const std::vector<DiveProfile> profiles = make_dive_profiles(DiveProfileConfig{});
  const nlohmann::json j = nlohmann::json::parse(profiles_json(profiles));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 20u);
  for (std::size_t i = 0; i < j.size(); ++i) {
    EXPECT_EQ(j[i].at("index").get<std::size_t>(), i);
    EXPECT_EQ(j[i].at("climb_to").get<double>(), profiles[i].climb_to);
    EXPECT_EQ(j[i].at("dive_to").get<double>(), profiles[i].dive_to);
  }
  EXPECT_EQ(j.front().at("climb_to").get<double>(), 0.0);
  EXPECT_EQ(j.front().at("dive_to").get<double>(), 200.0);
  EXPECT_EQ(j.back().at("climb_to").get<double>(), 40.0);
  EXPECT_EQ(j.back().at("dive_to").get<double>(), 110.0);
}

TEST(SampleJson, HasTheLatticeAndOneGridPerTime) {
  const Mission m = parse_mission(mission_xml("", R"(<current model="uniform" u="0.25" v="-0.5"/>)"), "s");
  const auto field = make_field(m.current);
  FieldSampling sampling;
  sampling.nx = 3;
  sampling.ny = 2;
  sampling.z_top = 0.0;
  sampling.z_bottom = 50.0;
  sampling.times = {0.0, 1.0};
  const nlohmann::json j = nlohmann::json::parse(sample_field_json(*field, m.region, sampling));
  EXPECT_EQ(j.at("x"), nlohmann::json({0.0, 5.0, 10.0}));
  EXPECT_EQ(j.at("y"), nlohmann::json({-4.0, 4.0}));
  EXPECT_EQ(j.at("times"), nlohmann::json({0.0, 1.0}));
  EXPECT_EQ(j.at("band"), nlohmann::json({0.0, 50.0}));
  EXPECT_EQ(j.at("model"), "uniform");
  ASSERT_EQ(j.at("u").size(), 2u);
  ASSERT_EQ(j.at("v").size(), 2u);
  ASSERT_EQ(j.at("u")[0].size(), 6u);
  EXPECT_EQ(j.at("u")[1][5].get<double>(), 0.25);
  EXPECT_EQ(j.at("v")[0][0].get<double>(), -0.5);
}

// ---------------------------------------------------------------- write_file_atomically

TEST(WriteFileAtomically, WritesAndReplacesLeavingNoTemporaryFile) {
  const TempDir dir;
  const std::string path = (dir.path() / "out.txt").string();
  write_file_atomically(path, "first\n");
  EXPECT_EQ(read_text(path), "first\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(read_text(path), "second\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(WriteFileAtomically, UnwritablePathThrowsOutputFailed) {
  const TempDir dir;
  const std::string path = (dir.path() / "no_such_folder" / "out.xml").string();
  try {
    write_file_atomically(path, "content");
    FAIL() << "no exception";
  } catch (const InputError&) {
    FAIL() << "an unwritable output is not an input error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::output_failed);
    EXPECT_EQ(exit_code(e.code()), 4);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteFileAtomically, ATargetThatIsAFolderThrowsAndLeavesNoTemporaryFile) {
  const TempDir dir;
  fs::create_directory(dir.path() / "taken");
  fs::create_directory(dir.path() / "taken" / "child");
  try {
    write_file_atomically((dir.path() / "taken").string(), "content");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::output_failed);
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken"});
}

}  // namespace
