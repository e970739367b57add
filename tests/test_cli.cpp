// The command-line tool, run as a real process (docs/cli.md): subcommands,
// options, exit codes, and the bad-input catalogue of tests/data/bad/.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <netcdf.h>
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
      {"grid-spacing-too-fine.xml", {"<grid spacing=\"1e-4\">", "more than 4e6 grid vertices"}},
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
      {"unknown-attribute.xml", {"<vehicle sped=\"0.5\">", "unknown attribute (known: speed bottom_margin profile_speeds)"}},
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

// ---------------------------------------------------------------- a pilot's first hour

namespace {

const std::string lofoten = source_path("examples/lofoten-roms.xml");
const std::string nordic = source_path("examples/data/Nordic_subset.nc");

nlohmann::json json_of(const CliRun& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << describe(r);
    return {};
  }
}

// A CMEMS-style CF file: 1-D lon/lat, two depths, three records 12 h apart from
// 2016-02-02T12Z, uo 0.2 m/s east; no mask: land is NaN, a block of columns in
// the middle of the eastern half.
void write_cmems_like(const std::string& path, bool pocket = false) {
  int id = -1;
  ASSERT_EQ(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &id), NC_NOERR);
  const std::size_t nt = 3, nz = 2, ny = 12, nx = 16;
  int dt, dz, dy, dx;
  nc_def_dim(id, "time", nt, &dt);
  nc_def_dim(id, "depth", nz, &dz);
  nc_def_dim(id, "latitude", ny, &dy);
  nc_def_dim(id, "longitude", nx, &dx);
  const auto var = [&](const char* name, std::vector<int> dims, std::vector<std::pair<const char*, std::string>> atts) {
    int v = -1;
    nc_def_var(id, name, NC_DOUBLE, static_cast<int>(dims.size()), dims.data(), &v);
    for (const auto& [k, t] : atts) nc_put_att_text(id, v, k, t.size(), t.c_str());
    return v;
  };
  const int vt = var("time", {dt}, {{"standard_name", "time"}, {"units", "hours since 2016-02-02 12:00:00"}});
  const int vz = var("depth", {dz}, {{"standard_name", "depth"}, {"units", "m"}, {"positive", "down"}});
  const int vy = var("latitude", {dy}, {{"standard_name", "latitude"}, {"units", "degrees_north"}});
  const int vx = var("longitude", {dx}, {{"standard_name", "longitude"}, {"units", "degrees_east"}});
  const int vu = var("uo", {dt, dz, dy, dx}, {{"standard_name", "eastward_sea_water_velocity"}, {"units", "m s-1"}});
  const int vv = var("vo", {dt, dz, dy, dx}, {{"standard_name", "northward_sea_water_velocity"}, {"units", "m s-1"}});
  nc_enddef(id);
  const std::vector<double> t{0.0, 12.0, 24.0}, z{0.0, 100.0};
  std::vector<double> lat(ny), lon(nx);
  for (std::size_t j = 0; j < ny; ++j) lat[j] = 60.0 + 0.05 * static_cast<double>(j);
  for (std::size_t i = 0; i < nx; ++i) lon[i] = 5.0 + 0.1 * static_cast<double>(i);
  std::vector<double> u(nt * nz * ny * nx, 0.2), v(nt * nz * ny * nx, 0.0);
  for (std::size_t k = 0; k < nt * nz; ++k) {
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 10; i < (pocket ? nx : 13); ++i) {
        // pocket: land from column 10 east, but for one wet node at (13, 6)
        if (!(pocket && i == 13 && j == 6)) u[(k * ny + j) * nx + i] = v[(k * ny + j) * nx + i] = NAN;
      }
    }
  }
  nc_put_var_double(id, vt, t.data());
  nc_put_var_double(id, vz, z.data());
  nc_put_var_double(id, vy, lat.data());
  nc_put_var_double(id, vx, lon.data());
  nc_put_var_double(id, vu, u.data());
  nc_put_var_double(id, vv, v.data());
  ASSERT_EQ(nc_close(id), NC_NOERR);
}

std::string cmems_mission(const std::string& file, const std::string& goal_lon) {
  return R"(<mission name="cmems">
  <region lon_min="5.1" lon_max="6.4" lat_min="60.1" lat_max="60.5"/>
  <start lon="5.3" lat="60.3" time="2016-02-02T12:00:00Z"/>
  <goal lon=")" + goal_lon + R"(" lat="60.3"/>
  <grid sectors="2" spacing="2000"/>
  <vehicle speed="0.5"/>
  <current model="netcdf"><file path=")" + file + R"("/></current>
</mission>)";
}

}  // namespace

TEST(CliReasons, NoRouteSaysWhyInTextJsonAndXml) {
  const TempDir dir;
  const std::string out = dir.file("r.xml");
  const CliRun r = run_cli({"plan", no_route_mission, "--json", "-o", out});
  ASSERT_EQ(r.code, 3) << describe(r);
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j.at("reason"), "current_too_strong");
  EXPECT_TRUE(contains(j.at("reason_message").get<std::string>(), "vehicle")) << j.dump();
  EXPECT_TRUE(j.at("straight_travel_time").is_null());
  EXPECT_EQ(j.at("straight_reason"), "current_too_strong");
  const std::string xml = read_text(out);
  EXPECT_TRUE(contains(xml, "reason=\"current_too_strong\"")) << xml;
  EXPECT_EQ(auvplan::read_result_xml(out).reason, "current_too_strong");

  const CliRun text = run_cli({"plan", no_route_mission});
  EXPECT_EQ(text.code, 3);
  EXPECT_TRUE(contains(text.out, "no route found (current_too_strong): ")) << text.out;
  EXPECT_TRUE(contains(text.out, "straight line: cannot be flown (current_too_strong)")) << text.out;
}

TEST(CliReasons, ForecastEndsNamesTheEndAndTheEarliestArrival) {
  const CliRun r = run_cli({"plan", lofoten, "--at", "2016-02-04T11:00Z", "--json", "-q"});
  ASSERT_EQ(r.code, 3) << describe(r);
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j.at("reason"), "forecast_ends");
  const std::string m = j.at("reason_message");
  EXPECT_TRUE(contains(m, "the forecast ends at 2016-02-04T12:00Z")) << m;
  EXPECT_TRUE(contains(m, "earliest possible arrival is 2016-02-")) << m;
}

TEST(CliReasons, AtOutsideTheForecastExitsTwoNamingBothRanges) {
  for (const std::string at : {"2016-02-10T00:00Z", "2016-02-01T00:00Z", "-1h"}) {
    const CliRun r = run_cli({"plan", lofoten, "--from", "13.4,67.0", "--at", at, "--json", "-q"});
    ASSERT_EQ(r.code, 2) << at << "\n" << describe(r);
    EXPECT_TRUE(r.out.empty());
    EXPECT_TRUE(contains(r.err, "--at " + at)) << r.err;
    EXPECT_TRUE(contains(r.err, "outside the forecast, which covers 2016-02-02T12:00Z")) << r.err;
    EXPECT_TRUE(contains(r.err, "2016-02-04T12:00Z")) << r.err;
  }
}

TEST(CliReasons, InfeasibleLegsHaveNoFakeTimes) {
  const TempDir dir;
  const std::string out = dir.file("straight.xml");
  const CliRun r = run_cli({"evaluate", lofoten, "--straight", "--at", "2016-02-04T06:00Z", "--json", "-o", out});
  ASSERT_EQ(r.code, 3) << describe(r);
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j.at("reason"), "forecast_ends");
  bool saw_null = false;
  for (const auto& leg : j.at("legs")) {
    if (leg.at("arrive").is_null()) {
      saw_null = true;
      EXPECT_TRUE(leg.at("arrive_utc").is_null()) << leg.dump();
    } else {
      EXPECT_TRUE(contains(leg.at("arrive_utc").get<std::string>(), "2016-02-0")) << leg.dump();
    }
  }
  EXPECT_TRUE(saw_null);
  const std::string xml = read_text(out);
  EXPECT_FALSE(contains(xml, "\"inf\"")) << xml;
  EXPECT_FALSE(contains(xml, "292278994")) << xml;
  const CliRun text = run_cli({"evaluate", lofoten, "--straight", "--at", "2016-02-04T06:00Z"});
  EXPECT_EQ(text.code, 3);
  EXPECT_TRUE(contains(text.out, "cannot be flown (forecast_ends): the forecast ends at 2016-02-04T12:00Z")) << text.out;
}

TEST(CliTimes, OneSyntaxForEveryTimeOption) {
  // --at as a duration from the start, and as ISO: the same departure.
  const CliRun a = run_cli({"plan", lofoten, "--at", "6h", "--json", "-q"});
  const CliRun b = run_cli({"plan", lofoten, "--at", "2016-02-02T18:00Z", "--json", "-q"});
  ASSERT_EQ(a.code, 0) << describe(a);
  ASSERT_EQ(b.code, 0) << describe(b);
  EXPECT_EQ(json_of(a).at("depart_time"), 21600.0);
  EXPECT_EQ(json_of(a).at("travel_time"), json_of(b).at("travel_time"));
  // sample --times in every form.
  const CliRun s = run_cli({"sample", lofoten, "--times", "0,90s,6h,2016-02-03T12:00Z", "--nx", "2", "--ny", "2"});
  ASSERT_EQ(s.code, 0) << describe(s);
  EXPECT_EQ(json_of(s).at("times"), nlohmann::json({0.0, 90.0, 21600.0, 86400.0}));
  // Units on an analytic mission are refused with the reason.
  const CliRun units = run_cli({"plan", example, "--depart-window", "0:2h:1h"});
  EXPECT_EQ(units.code, 2) << describe(units);
  EXPECT_TRUE(contains(units.err, "not the second")) << units.err;
  const CliRun plain = run_cli({"plan", example, "--depart-window", "0:2:1", "--json"});
  ASSERT_EQ(plain.code, 0) << describe(plain);
  EXPECT_EQ(json_of(plain).at("departure_sweep").size(), 3u);
}

TEST(CliTimes, GeodeticTextIsInHoursAndUtc) {
  const CliRun r = run_cli({"plan", lofoten, "-q"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = json_of(run_cli({"plan", lofoten, "--json", "-q"}));
  char expected[64];
  std::snprintf(expected, sizeof expected, "travel %.2f h, depart 2016-02-02T12:00Z, arrive ",
                j.at("travel_time").get<double>() / 3600.0);
  EXPECT_TRUE(contains(r.out, expected)) << r.out << "\nexpected: " << expected;
  EXPECT_TRUE(contains(r.out, "straight line: ")) << r.out;
}

TEST(CliStraightLine, PlanReportsWhatEvaluateStraightFlies) {
  const nlohmann::json plan = json_of(run_cli({"plan", example, "--json"}));
  const nlohmann::json line = json_of(run_cli({"evaluate", example, "--straight", "--json"}));
  ASSERT_TRUE(plan.contains("straight_travel_time")) << plan.dump();
  if (line.at("status") == "ok") {
    EXPECT_EQ(plan.at("straight_travel_time"), line.at("travel_time"));
  } else {
    EXPECT_TRUE(plan.at("straight_travel_time").is_null());
    EXPECT_EQ(plan.at("straight_reason"), line.at("reason"));
  }
}

TEST(CliStraightLine, AFasterStraightLineIsFlagged) {
  // Still water, (0, 0) to (10, 3): the 1-sector grid's best path is 7 steps east
  // and 3 diagonal, 7 + 3 sqrt(2); the straight line is sqrt(109) (speed 1).
  const TempDir dir;
  const std::string mission = dir.file("zigzag.xml");
  std::ofstream(mission) << R"(<mission name="zigzag">
  <region xmin="0" xmax="10" ymin="-1" ymax="4"/><start x="0" y="0"/><goal x="10" y="3"/>
  <grid sectors="1" spacing="1"/><vehicle speed="1"/><current model="uniform"/></mission>)";
  // The graph route alone (the refinement would take the straight line).
  const nlohmann::json j = json_of(run_cli({"plan", mission, "--json", "--refine", "off"}));
  EXPECT_NEAR(j.at("travel_time").get<double>(), 7.0 + 3.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(j.at("straight_travel_time").get<double>(), std::sqrt(109.0), 1e-9);
  const CliRun text = run_cli({"plan", mission, "--refine", "off"});
  ASSERT_EQ(text.code, 0) << describe(text);
  EXPECT_TRUE(contains(text.out, "faster than the route by 0.80")) << text.out;
  EXPECT_TRUE(contains(text.out, "--spacing and --sectors")) << text.out;
  // Refined, the route is never slower than the feasible straight line, and no warning.
  const nlohmann::json refined = json_of(run_cli({"plan", mission, "--json"}));
  EXPECT_LE(refined.at("travel_time").get<double>(), std::sqrt(109.0) * (1.0 + 1e-12));
  const CliRun refined_text = run_cli({"plan", mission});
  EXPECT_FALSE(contains(refined_text.out, "faster than the route")) << refined_text.out;
}

TEST(CliGrid, SpacingAndSectorsOverrideTheMission) {
  const nlohmann::json base = json_of(run_cli({"plan", example, "--json"}));
  const nlohmann::json fine = json_of(run_cli({"plan", example, "--json", "--spacing", "0.2", "--sectors", "2"}));
  ASSERT_EQ(fine.at("status"), "ok") << fine.dump();
  EXPECT_GT(fine.at("stats").at("grid_nodes").get<double>(), base.at("stats").at("grid_nodes").get<double>());
  for (const std::vector<std::string>& args : {std::vector<std::string>{"plan", example, "--sectors", "5"},
                                               std::vector<std::string>{"plan", example, "--spacing", "-1"},
                                               std::vector<std::string>{"plan", example, "--spacing", "x"}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, args[2])) << r.err;
  }
}

TEST(CliExports, EvaluateReadsEveryGeodeticExportByContent) {
  const TempDir dir;
  const CliRun plan = run_cli({"plan", lofoten, "--json", "-q", "--export", dir.file("route.gpx"), "--export",
                               dir.file("route.kml"), "--export", "netcdf:" + dir.file("route.nc"), "--export",
                               dir.file("route.geojson")});
  ASSERT_EQ(plan.code, 0) << describe(plan);
  const double planned = json_of(plan).at("travel_time");
  for (const std::string name : {"route.gpx", "route.kml", "route.nc", "route.geojson"}) {
    // Renamed without its extension: the content tells the format.
    const std::string renamed = dir.file(name + ".route");
    fs::copy_file(dir.file(name), renamed);
    for (const std::string& path : {dir.file(name), renamed}) {
      const CliRun r = run_cli({"evaluate", lofoten, path, "--json"});
      ASSERT_EQ(r.code, 0) << path << "\n" << describe(r);
      EXPECT_NEAR(json_of(r).at("travel_time").get<double>(), planned, 1e-6 * planned) << path;
    }
  }
  // A mission file is no route: the message names what was expected.
  const CliRun wrong = run_cli({"evaluate", lofoten, lofoten});
  EXPECT_EQ(wrong.code, 2) << describe(wrong);
  EXPECT_TRUE(contains(wrong.err, "root element is <mission>")) << wrong.err;
  EXPECT_TRUE(contains(wrong.err, "GPX")) << wrong.err;
  // A forecast file is NetCDF but no trajectory.
  const CliRun forecast = run_cli({"evaluate", lofoten, nordic});
  EXPECT_EQ(forecast.code, 2) << describe(forecast);
  EXPECT_TRUE(contains(forecast.err, "CF trajectory")) << forecast.err;
}

TEST(CliExports, FormatFromTheExtensionAndFormatsList) {
  const TempDir dir;
  const CliRun bad = run_cli({"plan", lofoten, "-q", "--export", dir.file("route.txt")});
  EXPECT_EQ(bad.code, 2) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "FORMAT:PATH")) << bad.err;
  EXPECT_TRUE(dir.entries().empty());
  const CliRun formats = run_cli({"--formats"});
  ASSERT_EQ(formats.code, 0) << describe(formats);
  for (const char* word : {"goto", "yo", "kml", "geojson", "gpx", "csv", "netcdf", "ISO 8601", "30min"}) {
    EXPECT_TRUE(contains(formats.out, word)) << word << "\n" << formats.out;
  }
}

TEST(CliArguments, UnknownSubcommandIsNamedWithASuggestion) {
  const CliRun r = run_cli({"plna", example});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "unknown subcommand 'plna'; did you mean 'plan'?")) << r.err;
  const CliRun far = run_cli({"frobnicate"});
  EXPECT_EQ(far.code, 2);
  EXPECT_TRUE(contains(far.err, "unknown subcommand 'frobnicate'")) << far.err;
  EXPECT_FALSE(contains(far.err, "did you mean")) << far.err;
}

TEST(CliArguments, HelpShowsDefaults) {
  const CliRun r = run_cli({"plan", "--help"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "FLOAT=300")) << r.out;   // --worker-timeout
  EXPECT_TRUE(contains(r.out, "}=serial")) << r.out;    // --executor
  EXPECT_TRUE(contains(r.out, "--spacing")) << r.out;
}

TEST(CliField, JsonDescribesTheForecast) {
  const CliRun r = run_cli({"field", nordic, "--json"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j.at("records"), 3);
  EXPECT_EQ(j.at("time_begin_utc"), "2016-02-02T12:00:00Z");
  EXPECT_EQ(j.at("time_end_utc"), "2016-02-04T12:00:00Z");
  EXPECT_EQ(j.at("nx"), 31);
  EXPECT_EQ(j.at("ny"), 21);
  EXPECT_GT(j.at("land_fraction").get<double>(), 0.1);
  EXPECT_TRUE(j.at("variables").contains("u"));
}

TEST(CliField, NanCellsOfCmemsFilesAreLand) {
  const TempDir dir;
  const std::string file = dir.file("cmems.nc");
  write_cmems_like(file);
  const CliRun text = run_cli({"field", file});
  ASSERT_EQ(text.code, 0) << describe(text);
  // 3 of 16 columns are NaN: 18.75 % of the nodes.
  EXPECT_TRUE(contains(text.out, "Land: 18.8 % of nodes (cells without data")) << text.out;
  EXPECT_FALSE(contains(text.out, "water without data")) << text.out;
  const nlohmann::json j = json_of(run_cli({"field", file, "--json"}));
  EXPECT_DOUBLE_EQ(j.at("land_fraction").get<double>(), 3.0 / 16.0);

  // The sample marks the NaN columns as land; the plan's reasons call them land.
  const std::string mission = dir.file("cmems.xml");
  std::ofstream(mission) << cmems_mission(file, "6.3");
  const CliRun sample = run_cli({"sample", mission, "--nx", "14", "--ny", "2"});
  ASSERT_EQ(sample.code, 0) << describe(sample);
  const nlohmann::json s = json_of(sample);
  ASSERT_EQ(s.at("land").size(), 28u);
  for (std::size_t k = 0; k < 28; ++k) {
    const double lon = s.at("lon")[k];
    const bool in_nan_block = lon > 6.05 && lon < 6.15;  // well inside columns 10..12 (lon 6.0 .. 6.2)
    if (in_nan_block) {
      EXPECT_TRUE(s.at("land")[k].get<bool>()) << lon;
    }
    if (!s.at("land")[k].get<bool>()) {
      EXPECT_FALSE(s.at("u")[0][k].is_null()) << lon;
    }
  }
  const CliRun plan = run_cli({"plan", mission, "--json", "-q"});
  ASSERT_EQ(plan.code, 3) << describe(plan);
  EXPECT_EQ(json_of(plan).at("reason"), "land") << plan.out;
  EXPECT_EQ(json_of(plan).at("straight_reason"), "land") << plan.out;
}

TEST(CliInstall, ManPageAndCompletionKnowEveryOption) {
  const std::string man = [] {
    std::string text = read_text(source_path("docs/auvplan.1"));
    std::string plain;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\\' && i + 1 < text.size() && text[i + 1] == '-') continue;  // troff "\-" is '-'
      plain += text[i];
    }
    return plain;
  }();
  const std::string completion = read_text(source_path("tools/auvplan-completion.bash"));
  std::size_t checked = 0;
  for (const std::string sub : {"plan", "evaluate", "export", "field", "profiles", "sample"}) {
    const CliRun help = run_cli({sub, "--help"});
    ASSERT_EQ(help.code, 0) << describe(help);
    EXPECT_TRUE(contains(man, ".B auvplan " + sub) || contains(man, "auvplan " + sub)) << sub;
    std::istringstream words(help.out);
    std::string word;
    while (words >> word) {
      const std::size_t dashes = word.find("--");  // "--json", "-o,--output"
      if (dashes == std::string::npos || (dashes > 0 && word[dashes - 1] != ',') || word.size() < dashes + 3) continue;
      const std::string option = word.substr(dashes, word.find_first_of(" ,=[:", dashes) - dashes);
      if (option == "--help" || option == "--inject-fault") continue;
      ++checked;
      EXPECT_TRUE(contains(completion, option)) << sub << " " << option << " not in the bash completion";
      if (sub == "plan") {
        EXPECT_TRUE(contains(man, option)) << option << " not in the man page";
      }
    }
  }
  EXPECT_GT(checked, 35u);  // the plan options alone are more than 20
}

TEST(CliReasons, AGoalInAPocketOfWaterIsUnreachable) {
  // One wet node (lon 6.3, lat 60.3) inside the land east of 6.0 E: the goal is
  // in water, but no grid vertex near it is.
  const TempDir dir;
  const std::string file = dir.file("pocket.nc");
  write_cmems_like(file, true);
  const std::string mission = dir.file("pocket.xml");
  std::string xml = cmems_mission(file, "6.3");
  xml.replace(xml.find("spacing=\"2000\""), 14, "spacing=\"7000\"");
  std::ofstream(mission) << xml;
  const CliRun r = run_cli({"plan", mission, "--json", "-q"});
  ASSERT_EQ(r.code, 3) << describe(r);
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j.at("reason"), "unreachable_goal") << j.dump();
  EXPECT_TRUE(contains(j.at("reason_message").get<std::string>(), "move the goal or use a finer grid")) << j.dump();
}

// plan --previous: replanning with the route being flown (a result XML or an
// export) reports flying on beside the new route, which is never slower.
TEST(CliReplan, PreviousRouteIsFlownOnAndNeverBeaten) {
  const TempDir dir;
  const std::string planned = dir.file("planned.xml");
  const std::string csv = dir.file("planned.csv");
  ASSERT_EQ(run_cli({"plan", example, "-o", planned, "--export", "csv:" + csv, "-q"}).code, 0);
  const auvplan::PlanResult first = auvplan::read_result_xml(planned);
  const auvplan::Leg& leg = first.legs[first.legs.size() / 2];
  const auvplan::Vec2 here = 0.5 * (leg.from + leg.to);
  std::ostringstream from;
  from.precision(17);
  from << here.x << "," << here.y;
  std::ostringstream at;
  at.precision(17);
  at << 0.5 * (leg.depart + leg.arrive);
  for (const std::string& route : {planned, csv}) {
    SCOPED_TRACE(route);
    std::vector<double> previous;
    for (const std::string refine : {"on", "off"}) {
      const CliRun r = run_cli({"plan", example, "--from", from.str(), "--at", at.str(), "--previous", route,
                                "--refine", refine, "--json", "-q"});
      ASSERT_EQ(r.code, 0) << describe(r);
      const nlohmann::json j = json_of(r);
      previous.push_back(j.at("previous_travel_time").get<double>());
      // The refinement starts from the rest of the route: never slower than it.
      if (refine == "on") {
        EXPECT_LE(j.at("travel_time").get<double>(), previous.back());
      }
    }
    // Flying on does not depend on how the new route is planned.
    EXPECT_EQ(previous[0], previous[1]);
    EXPECT_GT(previous[0], 0.0);
    EXPECT_LT(previous[0], first.travel_time);
  }
  const CliRun text = run_cli({"plan", example, "--from", from.str(), "--at", at.str(), "--previous", planned, "-q"});
  ASSERT_EQ(text.code, 0) << describe(text);
  EXPECT_TRUE(contains(text.out, "previous route: flying on takes ")) << text.out;
  EXPECT_TRUE(contains(text.out, "the new route saves ")) << text.out;
}

TEST(CliReplan, PreviousRouteRefusalsExitTwo) {
  const TempDir dir;
  const std::string planned = dir.file("planned.xml");
  ASSERT_EQ(run_cli({"plan", example, "-o", planned, "-q"}).code, 0);
  const CliRun alone = run_cli({"plan", example, "--previous", planned, "-q"});
  EXPECT_EQ(alone.code, 2);
  EXPECT_TRUE(contains(alone.err, "--previous " + planned + ": needs --from")) << alone.err;
  EXPECT_TRUE(alone.out.empty());
  // A route to somewhere else.
  const std::string elsewhere = dir.file("elsewhere.csv");
  {
    std::ofstream f(elsewhere);
    f << "x,y\n0.5,0.5\n3,2\n";
  }
  const CliRun wrong = run_cli({"plan", example, "--from", "1,1", "--previous", elsewhere, "-q"});
  EXPECT_EQ(wrong.code, 2) << describe(wrong);
  EXPECT_TRUE(contains(wrong.err, "--previous " + elsewhere + ": not a route to the mission's goal")) << wrong.err;
  const CliRun missing = run_cli({"plan", example, "--from", "1,1", "--previous", dir.file("none.xml"), "-q"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(contains(missing.err, "none.xml")) << missing.err;
}
