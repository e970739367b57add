// The command-line tool, run as a real process (docs/cli.md): subcommands,
// options, exit codes, and the bad-input catalogue of tests/data/bad/.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "auvplan/auvplan.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using auvplan::testing::source_path;

const std::string example = source_path("examples/paper-meandering-jet.xml");
const std::string no_route_mission = source_path("tests/data/no-route.xml");
const std::string bad_folder = source_path("tests/data/bad");

using auvplan::testing::CliRun;
using auvplan::testing::contains;
using auvplan::testing::describe;
using auvplan::testing::read_text;
using auvplan::testing::run_cli;
using auvplan::testing::TempDir;

// ---------------------------------------------------------------- plan

// --refine on (the default) and off: both times in the JSON, the refined legs
// in the result XML, which evaluate flies to the same arrival bit for bit.
TEST(CliPlan, RefineOnAndOff) {
  const TempDir dir;
  const CliRun on = run_cli({"plan", example, "--json", "-o", dir.file("on.xml")});
  const CliRun off = run_cli({"plan", example, "--json", "--refine", "off"});
  ASSERT_EQ(on.code, 0) << describe(on);
  ASSERT_EQ(off.code, 0) << describe(off);
  const nlohmann::json a = nlohmann::json::parse(on.out);
  const nlohmann::json b = nlohmann::json::parse(off.out);
  EXPECT_EQ(b.at("travel_time").get<double>(), 8.077024456467045);  // the graph route, as before refinement
  EXPECT_EQ(b.at("graph_travel_time"), b.at("travel_time"));
  EXPECT_EQ(b.at("stats").at("refine_evaluations"), 0);
  EXPECT_EQ(b.at("stats").at("refine_seconds"), 0.0);
  EXPECT_EQ(a.at("graph_travel_time"), b.at("travel_time"));
  EXPECT_LT(a.at("travel_time").get<double>(), b.at("travel_time").get<double>());
  EXPECT_GT(a.at("stats").at("refine_evaluations").get<int>(), 0);
  EXPECT_EQ(a.at("stats").at("nodes_expanded"), b.at("stats").at("nodes_expanded"));

  const auvplan::PlanResult written = auvplan::read_result_xml(dir.file("on.xml"));
  EXPECT_EQ(written.graph_travel_time, b.at("travel_time").get<double>());
  EXPECT_EQ(written.legs.size(), a.at("legs").size());
  const CliRun flown = run_cli({"evaluate", example, dir.file("on.xml"), "--json"});
  ASSERT_EQ(flown.code, 0) << describe(flown);
  const nlohmann::json e = nlohmann::json::parse(flown.out);
  EXPECT_EQ(e.at("arrival_time"), a.at("arrival_time"));
  EXPECT_FALSE(e.contains("graph_travel_time"));

  // The mission's <search refine="off"> and the option that wins over it.
  std::string xml = read_text(example);
  const std::string search = "<search algorithm=\"astar\"/>";
  ASSERT_NE(xml.find(search), std::string::npos);
  xml.replace(xml.find(search), search.size(), "<search algorithm=\"astar\" refine=\"off\"/>");
  const std::string mission = dir.file("off.xml");
  std::ofstream(mission) << xml;
  const CliRun from_mission = run_cli({"plan", mission, "--json"});
  ASSERT_EQ(from_mission.code, 0) << describe(from_mission);
  EXPECT_EQ(nlohmann::json::parse(from_mission.out).at("travel_time"), b.at("travel_time"));
  const CliRun forced = run_cli({"plan", mission, "--json", "--refine", "on"});
  ASSERT_EQ(forced.code, 0) << describe(forced);
  EXPECT_EQ(nlohmann::json::parse(forced.out).at("travel_time"), a.at("travel_time"));

  const CliRun bad = run_cli({"plan", example, "--refine", "maybe"});
  EXPECT_EQ(bad.code, 2) << describe(bad);
}

TEST(CliPlan, ExampleWritesTheResultAndPrintsJson) {
  const TempDir dir;
  const std::string out = dir.file("route.xml");
  const CliRun r = run_cli({"plan", example, "--json", "-o", out});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(r.err.empty()) << r.err;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"route.xml"});  // no temporary file left

  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("mission"), "paper-meandering-jet");
  EXPECT_FALSE(j.at("legs").empty());
  EXPECT_GT(j.at("travel_time").get<double>(), 0.0);
  EXPECT_EQ(j.at("stats").at("algorithm"), "astar");

  const auvplan::PlanResult written = auvplan::read_result_xml(out);
  EXPECT_EQ(written.status, auvplan::SearchStatus::ok);
  EXPECT_EQ(written.legs.size(), j.at("legs").size());
  EXPECT_EQ(written.travel_time, j.at("travel_time").get<double>());
  EXPECT_EQ(written.arrival_time, j.at("arrival_time").get<double>());
  EXPECT_EQ(written.legs.back().to, (auvplan::Vec2{10.0, 0.0}));
}

TEST(CliPlan, WithoutJsonPrintsAOneLineSummary) {
  const CliRun r = run_cli({"plan", example});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "route found:")) << r.out;
  EXPECT_TRUE(contains(r.out, "travel time")) << r.out;
}

TEST(CliPlan, AlgorithmOptionOverridesTheMission) {
  const CliRun r = run_cli({"plan", example, "--json", "--algorithm", "dijkstra"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("stats").at("algorithm"), "dijkstra");

  const CliRun bad = run_cli({"plan", example, "--algorithm", "bfs"});
  EXPECT_EQ(bad.code, 2) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "--algorithm")) << bad.err;
}

TEST(CliPlan, LookaheadOptionGivesTheSameRouteAndReportsItself) {
  const CliRun plain = run_cli({"plan", example, "--json"});
  const CliRun ahead = run_cli({"plan", example, "--json", "--lookahead", "4"});
  ASSERT_EQ(plain.code, 0) << describe(plain);
  ASSERT_EQ(ahead.code, 0) << describe(ahead);
  const nlohmann::json a = nlohmann::json::parse(plain.out);
  const nlohmann::json b = nlohmann::json::parse(ahead.out);
  EXPECT_EQ(a.at("stats").at("lookahead"), 1);  // auto: 1 for the serial executor
  EXPECT_EQ(b.at("stats").at("lookahead"), 4);
  EXPECT_GT(b.at("stats").at("lookahead_hits").get<int>(), 0);
  EXPECT_LT(b.at("stats").at("dispatch_rounds"), a.at("stats").at("dispatch_rounds"));
  EXPECT_EQ(a.at("legs"), b.at("legs"));
  EXPECT_EQ(a.at("arrival_time"), b.at("arrival_time"));

  for (const char* bad : {"65", "-1", "x"}) {
    const CliRun r = run_cli({"plan", example, "--lookahead", bad});
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "--lookahead")) << r.err;
  }
}

TEST(CliPlan, LookaheadModeOptionGivesTheSameRouteAndReportsItself) {
  const CliRun batch = run_cli({"plan", example, "--json", "--lookahead", "4"});
  const CliRun window = run_cli({"plan", example, "--json", "--lookahead", "4", "--lookahead-mode", "window"});
  ASSERT_EQ(batch.code, 0) << describe(batch);
  ASSERT_EQ(window.code, 0) << describe(window);
  const nlohmann::json a = nlohmann::json::parse(batch.out);
  const nlohmann::json b = nlohmann::json::parse(window.out);
  EXPECT_EQ(a.at("stats").at("lookahead_mode"), "batch");  // auto: batch for the serial executor
  EXPECT_EQ(b.at("stats").at("lookahead_mode"), "window");
  EXPECT_EQ(a.at("legs"), b.at("legs"));
  EXPECT_EQ(a.at("arrival_time"), b.at("arrival_time"));
  // A window batch holds one expansion: more batches than the batch mode's.
  EXPECT_GT(b.at("stats").at("dispatch_rounds"), a.at("stats").at("dispatch_rounds"));

  const CliRun bad = run_cli({"plan", example, "--lookahead-mode", "pipeline"});
  EXPECT_EQ(bad.code, 2) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "--lookahead-mode")) << bad.err;
}

TEST(CliPlan, NoRouteExitsThreeWithStatusNoRoute) {
  const TempDir dir;
  const std::string out = dir.file("route.xml");
  const CliRun r = run_cli({"plan", no_route_mission, "--json", "-o", out});
  ASSERT_EQ(r.code, 3) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "no_route");
  EXPECT_TRUE(j.at("travel_time").is_null());
  EXPECT_TRUE(j.at("arrival_time").is_null());
  EXPECT_TRUE(j.at("legs").empty());
  // The result file is still written, and says so.
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(auvplan::read_result_xml(out).status, auvplan::SearchStatus::no_route);

  const CliRun text = run_cli({"plan", no_route_mission});
  EXPECT_EQ(text.code, 3) << describe(text);
  EXPECT_TRUE(contains(text.out, "no route found")) << text.out;
}

TEST(CliPlan, UnwritableOutputExitsFour) {
  const TempDir dir;
  const std::string out = dir.file("missing_folder/route.xml");
  const CliRun r = run_cli({"plan", example, "--json", "-o", out});
  ASSERT_EQ(r.code, 4) << describe(r);
  EXPECT_TRUE(contains(r.err, "auvplan: error: ")) << r.err;
  EXPECT_TRUE(contains(r.err, out)) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // no summary of a result that was not saved
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------- profiles, sample

TEST(CliProfiles, JsonGivesTheTwentyProfiles) {
  const CliRun r = run_cli({"profiles", example, "--json"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 20u);
  for (std::size_t i = 0; i < j.size(); ++i) {
    EXPECT_EQ(j[i].at("index").get<std::size_t>(), i);
    EXPECT_TRUE(j[i].at("climb_to").is_number());
    EXPECT_TRUE(j[i].at("dive_to").is_number());
    EXPECT_GE(j[i].at("dive_to").get<double>() - j[i].at("climb_to").get<double>(), 50.0 - 1e-9);
  }
}

TEST(CliProfiles, TableHasAHeaderAndOneLinePerProfile) {
  const CliRun r = run_cli({"profiles", example});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "climb_to_m")) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 21);
}

TEST(CliSample, WritesTheLatticeJson) {
  const TempDir dir;
  const std::string out = dir.file("field.json");
  const CliRun r =
      run_cli({"sample", example, "--times", "0,1.5", "--band", "0:50", "--nx", "3", "--ny", "2", "-o", out});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"field.json"});
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(j.at("x"), nlohmann::json({0.0, 5.0, 10.0}));
  EXPECT_EQ(j.at("y"), nlohmann::json({-4.0, 4.0}));
  EXPECT_EQ(j.at("times"), nlohmann::json({0.0, 1.5}));
  EXPECT_EQ(j.at("band"), nlohmann::json({0.0, 50.0}));
  EXPECT_EQ(j.at("model"), "meandering_jet");
  ASSERT_EQ(j.at("u").size(), 2u);
  EXPECT_EQ(j.at("u")[0].size(), 6u);
  EXPECT_EQ(j.at("v")[1].size(), 6u);

  const CliRun to_stdout = run_cli({"sample", example, "--nx", "2", "--ny", "2"});
  ASSERT_EQ(to_stdout.code, 0) << describe(to_stdout);
  const nlohmann::json s = nlohmann::json::parse(to_stdout.out);
  EXPECT_EQ(s.at("times"), nlohmann::json({0.0}));  // the mission's start time
  EXPECT_EQ(s.at("band"), nlohmann::json({0.0, 0.0}));
}

TEST(CliSample, BadOptionsExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"sample", example, "--band", "50:10"},
        std::vector<std::string>{"sample", example, "--band", "deep"},
        std::vector<std::string>{"sample", example, "--nx", "1"},
        std::vector<std::string>{"sample", example, "--times", "soon"}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args.back() << "\n" << describe(r);
    EXPECT_FALSE(r.err.empty());
  }
}

// ---------------------------------------------------------------- help, version, bad arguments

TEST(CliArguments, HelpExitsZero) {
  const CliRun r = run_cli({"--help"});
  ASSERT_EQ(r.code, 0) << describe(r);
  for (const char* word : {"plan", "profiles", "sample", "Exit codes"}) EXPECT_TRUE(contains(r.out, word)) << word;
  const CliRun plan_help = run_cli({"plan", "--help"});
  ASSERT_EQ(plan_help.code, 0) << describe(plan_help);
  for (const char* word : {"--json", "--output", "--algorithm"}) EXPECT_TRUE(contains(plan_help.out, word)) << word;
}

TEST(CliArguments, VersionExitsZero) {
  const CliRun r = run_cli({"--version"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, std::string("auvplan ") + auvplan::version_string)) << r.out;
}

TEST(CliArguments, UnknownSubcommandExitsTwo) {
  const CliRun r = run_cli({"frobnicate", example});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_FALSE(r.err.empty());
}

TEST(CliArguments, UnknownOptionExitsTwo) {
  const CliRun r = run_cli({"plan", example, "--frobnicate"});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "--frobnicate")) << r.err;
}

TEST(CliArguments, MissingSubcommandOrMissionExitsTwo) {
  EXPECT_EQ(run_cli({}).code, 2);
  const CliRun r = run_cli({"plan"});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "mission")) << r.err;
}

// ---------------------------------------------------------------- the bad-input catalogue

struct BadCase {
  std::string file;                   // in tests/data/bad/
  std::vector<std::string> expected;  // substrings of the message on stderr
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

// The file "does-not-exist.xml" must not exist; every other file must.
const std::vector<BadCase>& bad_cases() {
  static const std::vector<BadCase> cases = {
      {"does-not-exist.xml", {"cannot open the mission file"}},
      {"malformed-xml.xml", {"malformed XML at byte", "mismatch"}},
      {"empty-file.xml", {"malformed XML at byte 0", "No document element"}},
      {"wrong-root.xml", {"root element is <plan>, expected <mission>"}},
      {"missing-region.xml", {"<mission>: missing required element <region>"}},
      {"missing-start.xml", {"<mission>: missing required element <start>"}},
      {"missing-goal.xml", {"<mission>: missing required element <goal>"}},
      {"missing-grid.xml", {"<mission>: missing required element <grid>"}},
      {"missing-vehicle.xml", {"<mission>: missing required element <vehicle>"}},
      {"missing-current.xml", {"<mission>: missing required element <current>"}},
      {"duplicate-vehicle.xml", {"element <vehicle> appears more than once"}},
      {"region-missing-ymax.xml", {"<region ymax>: missing required attribute 'ymax'"}},
      {"region-xmax-not-above-xmin.xml", {"<region xmax=\"10\">", "must be greater than xmin"}},
      {"region-ymax-not-above-ymin.xml", {"<region ymax=\"-4\">", "must be greater than ymin"}},
      {"vehicle-missing-speed.xml", {"<vehicle speed>: missing required attribute 'speed'"}},
      {"vehicle-speed-not-a-number.xml", {"<vehicle speed=\"fast\">", "'fast' is not a finite number"}},
      {"vehicle-speed-nan.xml", {"<vehicle speed=\"nan\">", "'nan' is not a finite number"}},
      {"vehicle-speed-inf.xml", {"<vehicle speed=\"inf\">", "'inf' is not a finite number"}},
      {"vehicle-speed-trailing-text.xml", {"<vehicle speed=\"0.5m/s\">", "not a finite number"}},
      {"vehicle-speed-zero.xml", {"<vehicle speed=\"0\">", "must be > 0"}},
      {"vehicle-speed-negative.xml", {"<vehicle speed=\"-0.5\">", "must be > 0"}},
      {"start-x-outside.xml", {"<start x=\"-1\">", "outside the region [xmin, xmax]"}},
      {"start-y-outside.xml", {"<start y=\"4.5\">", "outside the region [ymin, ymax]"}},
      {"start-time-nan.xml", {"<start time=\"nan\">", "not a finite number"}},
      {"goal-x-outside.xml", {"<goal x=\"12\">", "outside the region [xmin, xmax]"}},
      {"goal-y-outside.xml", {"<goal y=\"-7\">", "outside the region [ymin, ymax]"}},
      {"goal-equals-start.xml", {"<goal x=\"0\">", "the goal equals the start"}},
      {"grid-spacing-zero.xml", {"<grid spacing=\"0\">", "must be > 0"}},
      {"grid-spacing-negative.xml", {"<grid spacing=\"-0.4\">", "must be > 0"}},
      {"grid-spacing-too-fine.xml", {"<grid spacing=\"1e-4\">", "more than 5e7 grid vertices"}},
      {"grid-sectors-zero.xml", {"<grid sectors=\"0\">", "must be 1, 2, 3 or 4"}},
      {"grid-sectors-five.xml", {"<grid sectors=\"5\">", "must be 1, 2, 3 or 4"}},
      {"grid-sectors-not-integer.xml", {"<grid sectors=\"2.5\">", "must be a whole number"}},
      {"profiles-z-max-not-above-z-min.xml", {"<dive_profiles> z_max=100", "must be greater than z_min"}},
      {"profiles-z-min-negative.xml", {"<dive_profiles> z_min=-5", "must be >= 0"}},
      {"profiles-z-min-range-zero.xml", {"<dive_profiles> z_min_range=0", "must be > 0"}},
      {"profiles-z-min-range-negative.xml", {"<dive_profiles> z_min_range=-10", "must be > 0"}},
      {"profiles-range-beyond-z-max.xml", {"<dive_profiles> z_min_range=95", "must be <= z_max - z_min"}},
      {"profiles-climb-to-max-beyond-z-max.xml", {"<dive_profiles> z_climb_to_max=250", "must be <= z_max"}},
      {"profiles-climb-to-max-above-z-min.xml", {"<dive_profiles> z_climb_to_max=20", "must be >= z_min"}},
      {"profiles-climb-levels-zero.xml", {"<dive_profiles> n_climb_to_levels=0", "must be >= 1"}},
      {"profiles-dive-levels-zero.xml", {"<dive_profiles> n_dive_to_levels=0", "must be >= 1"}},
      {"profiles-dive-levels-not-integer.xml", {"<dive_profiles n_dive_to_levels=\"six\">", "not a finite number"}},
      {"current-missing-model.xml", {"<current model>: missing required attribute 'model'"}},
      {"current-unknown-model.xml",
       {"<current model=\"gulf_stream\">", "unknown current model", "meandering_jet uniform linear_shear"}},
      {"current-unknown-parameter.xml", {"<current W1=\"0.7\">", "unknown attribute", "W0"}},
      {"current-parameter-not-a-number.xml", {"<current W0=\"strong\">", "'strong' is not a finite number"}},
      {"current-z-surface-zero.xml", {"<current>", "parameter 'z_surface'", "has value 0;", "must be > 0"}},
      {"current-z-surface-negative.xml", {"<current>", "parameter 'z_surface'", "has value -15;", "must be > 0"}},
      {"current-depth-max-zero.xml", {"<current>", "parameter 'depth_max'", "has value 0;", "must be > 0"}},
      {"unknown-element.xml", {"<obstacle>: unknown element in <mission>"}},
      {"unknown-attribute.xml", {"<vehicle sped=\"0.5\">", "unknown attribute (known: speed bottom_margin)"}},
      {"unknown-mission-attribute.xml", {"<mission author=\"me\">", "unknown attribute (known: name)"}},
      {"search-bad-algorithm.xml", {"<search algorithm=\"bfs\">", "must be 'astar' or 'dijkstra'"}},
      {"integration-max-step-negative.xml", {"<integration max_step=\"-0.1\">", "must be > 0"}},
      {"integration-tolerance-negative.xml", {"<integration tolerance=\"-1e-8\">", "must be in (0, 0.01)"}},
  };
  return cases;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsTwoNamesTheProblemAndWritesNothing) {
  const BadCase& c = GetParam();
  const std::string mission = bad_folder + "/" + c.file;
  ASSERT_EQ(fs::exists(mission), c.file != "does-not-exist.xml") << mission;
  const TempDir dir;
  const std::string out = dir.file("route.xml");
  const CliRun r = run_cli({"plan", mission, "--json", "-o", out});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "auvplan: error: " + mission + ": ")) << r.err;  // names the file first
  for (const std::string& part : c.expected) EXPECT_TRUE(contains(r.err, part)) << "want: " << part << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(dir.entries().empty());  // no temporary file either
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           std::string name = param_info.param.file.substr(0, param_info.param.file.rfind('.'));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(BadInputCatalogue, EveryFileInTheFolderHasACase) {
  std::set<std::string> listed;
  for (const BadCase& c : bad_cases()) EXPECT_TRUE(listed.insert(c.file).second) << "listed twice: " << c.file;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(bad_folder)) {
    ++files;
    EXPECT_TRUE(listed.count(e.path().filename().string())) << "no case for " << e.path();
  }
  EXPECT_EQ(files + 1, bad_cases().size());  // + the file that does not exist
}

TEST(BadInputCatalogue, OtherSubcommandsRejectBadMissionsToo) {
  const std::string mission = bad_folder + "/vehicle-speed-nan.xml";
  const TempDir dir;
  const CliRun profiles = run_cli({"profiles", mission, "--json"});
  EXPECT_EQ(profiles.code, 2) << describe(profiles);
  EXPECT_TRUE(contains(profiles.err, "<vehicle speed=\"nan\">")) << profiles.err;
  const CliRun sample = run_cli({"sample", mission, "-o", dir.file("field.json")});
  EXPECT_EQ(sample.code, 2) << describe(sample);
  EXPECT_TRUE(contains(sample.err, "<vehicle speed=\"nan\">")) << sample.err;
  EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
