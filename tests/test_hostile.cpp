// Hostile and broken input and output (issue 17): one regression test per
// defect of the audit, named after it, plus the checks behind them. Devices are
// made only when running as root (as CI does); elsewhere those tests skip.
#include <netcdf.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "auvplan/auvplan.hpp"
#include "field/netcdf_header_check.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace auvplan;
using auvplan::testing::CliRun;
using auvplan::testing::contains;
using auvplan::testing::describe;
using auvplan::testing::quote;
using auvplan::testing::read_text;
using auvplan::testing::run_cli;
using auvplan::testing::run_command;
using auvplan::testing::source_path;
using auvplan::testing::TempDir;

const std::string mission = source_path("tests/data/paper-coarse.xml");
const std::string hostile = source_path("tests/data/hostile/");

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A device node made like /dev/null (1, 3) or /dev/full (1, 7), as root only.
bool make_device(const std::string& path, unsigned minor) {
  return ::geteuid() == 0 && ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

bool is_char_device(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// The CLI under `timeout`, so a run that blocks ends the test with 124, not a hang.
CliRun run_bounded(const std::vector<std::string>& args) {
  return run_command("timeout 60 " + quote(AUVPLAN_CLI_PATH), args);
}

// `text` with `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A mission: paper-coarse.xml with `from` replaced by `to`.
std::string mission_with(const std::string& from, const std::string& to) {
  return replaced(read_text(mission), from, to);
}

void expect_rejected(const std::string& xml, const std::string& message) {
  try {
    (void)parse_mission(xml, "m.xml");
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), message)) << e.what();
  }
}

// A geodetic result near Bodø zigzagging through `legs` legs: no two legs merge
// into one goto waypoint, so each leg end is a waypoint.
PlanResult zigzag_result(int legs) {
  PlanResult r;
  r.status = SearchStatus::ok;
  r.mission_name = "hostile";
  r.geo = GeoReference{{13.4, 67.3}, parse_iso8601_utc("2016-02-02T12:00:00Z", "test")};
  r.profiles = {{0.0, 100.0}};
  double t = 0.0;
  for (int i = 0; i < legs; ++i) {
    Leg leg;
    leg.from = {1000.0 * i, i % 2 == 0 ? 0.0 : 800.0};
    leg.to = {1000.0 * (i + 1), i % 2 == 0 ? 800.0 : 0.0};
    leg.length = norm(leg.to - leg.from);
    leg.depart = t;
    leg.arrive = t + leg.length / 0.5;
    t = leg.arrive;
    leg.profile = 0;
    leg.climb_to = 0.0;
    leg.dive_to = 100.0;
    leg.ground_speed = 0.5;
    r.legs.push_back(leg);
  }
  r.depart_time = 0.0;
  r.arrival_time = r.travel_time = t;
  return r;
}

// ------------------------------------------------ 1. devices and symlinks as outputs

TEST(Hostile, OutputToACharacterDeviceIsNotReplaced) {
  const TempDir dir;
  const std::string device = dir.file("d");
  if (!make_device(device, 3)) GTEST_SKIP() << "making a device node needs root";
  const CliRun r = run_cli({"plan", mission, "-o", device});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(is_char_device(device)) << "the device was replaced";
  const std::string csv_device = dir.file("e");
  ASSERT_TRUE(make_device(csv_device, 3));
  const CliRun e = run_cli({"plan", mission, "--export", "csv:" + csv_device});
  ASSERT_EQ(e.code, 0) << describe(e);
  EXPECT_TRUE(is_char_device(csv_device)) << "the export replaced the device";
}

TEST(Hostile, OutputToAFullDeviceIsExit4AndLeavesNothing) {
  const TempDir dir;
  const std::string device = dir.file("full");
  if (!make_device(device, 7)) GTEST_SKIP() << "making a device node needs root";
  const CliRun r = run_cli({"plan", mission, "-o", device, "--export", "csv:" + dir.file("r.csv")});
  EXPECT_EQ(r.code, 4) << describe(r);
  EXPECT_TRUE(contains(r.err, "No space left")) << r.err;
  EXPECT_TRUE(is_char_device(device));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"full"}) << "the csv export was left behind";
}

TEST(Hostile, OutputThroughASymlinkWritesItsTarget) {
  const TempDir dir;
  write_text(dir.file("target.xml"), "old");
  fs::create_symlink("target.xml", dir.file("link.xml"));
  fs::create_symlink("new.xml", dir.file("dangling.xml"));
  const CliRun r = run_cli({"plan", mission, "-o", dir.file("link.xml"), "--export", "csv:" + dir.file("dangling.xml")});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::is_symlink(dir.file("link.xml")));
  EXPECT_TRUE(fs::is_symlink(dir.file("dangling.xml")));
  EXPECT_TRUE(contains(read_text(dir.file("target.xml")), "<auvplan_result"));
  EXPECT_TRUE(contains(read_text(dir.file("new.xml")), "leg,from_x"));
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"dangling.xml", "link.xml", "new.xml", "target.xml"}));
}

TEST(Hostile, OutputToAFifoWithoutReaderIsExit4WithoutBlocking) {
  const TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("p").c_str(), 0600), 0);
  const CliRun r = run_bounded({"plan", mission, "-o", dir.file("p")});
  EXPECT_EQ(r.code, 4) << describe(r);
  EXPECT_TRUE(contains(r.err, "no reader")) << r.err;
}

TEST(Hostile, OutputToAFolderOrMissingFolderIsRefusedBeforePlanning) {
  const TempDir dir;
  const CliRun r = run_cli({"plan", mission, "--json", "-o", dir.path().string()});
  EXPECT_EQ(r.code, 4) << describe(r);
  EXPECT_TRUE(r.out.empty()) << "planned before refusing: " << r.out;
  const CliRun m = run_cli({"plan", mission, "--json", "-o", dir.file("nodir/r.xml")});
  EXPECT_EQ(m.code, 4) << describe(m);
  EXPECT_TRUE(contains(m.err, "does not exist")) << m.err;
}

// ------------------------------------------------ 2. endless and oversized input

TEST(Hostile, EndlessInputIsRefusedAtOnce) {
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    const CliRun p = run_bounded({"plan", device});
    EXPECT_EQ(p.code, 2) << describe(p);
    EXPECT_TRUE(contains(p.err, "character device")) << p.err;
    const CliRun e = run_bounded({"evaluate", mission, device});
    EXPECT_EQ(e.code, 2) << describe(e);
    EXPECT_TRUE(contains(e.err, std::string(device) + ": the route file is a character device")) << e.err;
  }
}

TEST(Hostile, InputLargerThanTheLimitIsRefusedBeforeReading) {
  const TempDir dir;
  const std::string big = dir.file("big.xml");
  { std::ofstream(big) << "<mission/>"; }
  fs::resize_file(big, max_text_input_bytes + 1);  // sparse: nothing is written
  const CliRun r = run_cli({"plan", big});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "more than the limit of 64 MiB")) << r.err;
  EXPECT_THROW((void)read_input_file(big, "mission file"), InputError);
}

TEST(Hostile, StandardInputIsReadWithDash) {
  const CliRun r = run_command("sh -c " + quote("cat " + quote(mission) + " | " + quote(AUVPLAN_CLI_PATH) + " profiles -"), {});
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "climb_to_m")) << r.out;
}

// ------------------------------------------------ 3. nested GeoJSON

TEST(Hostile, NestedGeoJsonIsRefusedInLinearTime) {
  const TempDir dir;
  const std::string path = dir.file("nested.geojson");
  write_text(path, "{\"type\": \"LineString\", \"coordinates\": " + std::string(50000, '[') + std::string(50000, ']') +
                       "}");
  try {
    (void)read_route(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "nested deeper than 64 levels")) << e.what();
    EXPECT_TRUE(contains(e.what(), path + ": line 1")) << e.what();
  }
}

// ------------------------------------------------ 4. damaged NetCDF headers

std::string patched_copy(const TempDir& dir, const std::string& source, std::size_t offset,
                         const std::vector<unsigned char>& bytes, const std::string& name) {
  std::string data = read_text(source);
  for (std::size_t i = 0; i < bytes.size(); ++i) data[offset + i] = static_cast<char>(bytes[i]);
  const std::string path = dir.file(name);
  write_text(path, data);
  return path;
}

TEST(Hostile, CorruptedClassicHeaderIsRefusedBeforeNcOpen) {
  const TempDir dir;
  const std::string arctic = source_path("examples/data/Arctic20_1to5Feb_2016.nc");
  const std::string original = read_text(arctic);
  ASSERT_EQ(static_cast<unsigned char>(original[3835]), 0x01);
  ASSERT_EQ(static_cast<unsigned char>(original[3836]), 0x80);
  const std::string path = patched_copy(dir, arctic, 3835, {0, 0, 0}, "arctic.nc");
  const CliRun r = run_bounded({"field", path});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "damaged NetCDF header")) << r.err;
  // The sound file passes the same check.
  EXPECT_EQ(field::check_classic_header(original, original.size(), arctic), field::HeaderCheck::ok);
  EXPECT_NO_THROW(field::check_netcdf_before_open(arctic));
}

TEST(Hostile, ClassicHeaderCountsBeyondTheFileAreDamage) {
  // CDF-1, no records, one dimension "x" of 4, no attributes, one variable "v"
  // (x, float) whose attribute count claims 2^31 entries.
  std::string h = std::string("CDF\x01", 4) + std::string(4, '\0');
  const auto u32 = [&](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) h += static_cast<char>((v >> s) & 0xFFu);
  };
  u32(0x0A); u32(1); u32(1); h += std::string("x\0\0\0", 4); u32(4);
  u32(0); u32(0);
  u32(0x0B); u32(1); u32(1); h += std::string("v\0\0\0", 4); u32(1); u32(0);
  u32(0x0C); u32(0x80000000u);
  EXPECT_THROW((void)field::check_classic_header(h, h.size() + 100, "h.nc"), InputError);
  // Cut short inside the header of a longer file: more bytes are needed.
  EXPECT_EQ(field::check_classic_header(h.substr(0, 12), 4096, "h.nc"), field::HeaderCheck::need_more);
  EXPECT_EQ(field::check_classic_header("\x89HDF\r\n", 4096, "h.nc"), field::HeaderCheck::not_classic);
}

TEST(Hostile, NetCdf4ByteFlipExitsCleanly) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "HDF5 itself reads freed memory on this file (not auvplan's code); release builds exit 2";
#endif
  const TempDir dir;
  const std::string nordic = source_path("examples/data/Nordic_subset.nc");
  ASSERT_EQ(read_text(nordic)[6488], '\0');
  const std::string path = patched_copy(dir, nordic, 6488, {0x01}, "nordic.nc");
  const CliRun r = run_bounded({"field", path});
  EXPECT_TRUE(r.code == 0 || r.code == 2) << describe(r);
}

// ------------------------------------------------ 5. huge declared grids

TEST(Hostile, HugeDeclaredGridNamesTheVariable) {
  const TempDir dir;
  const std::string path = dir.file("huge.nc");
  int nc = 0;
  ASSERT_EQ(nc_create(path.c_str(), NC_NETCDF4 | NC_CLOBBER, &nc), NC_NOERR);
  int lat_dim = 0, lon_dim = 0, time_dim = 0;
  nc_def_dim(nc, "time", 1, &time_dim);
  nc_def_dim(nc, "lat", 200000, &lat_dim);
  nc_def_dim(nc, "lon", 200000, &lon_dim);
  int time = 0, lat = 0, lon = 0, uo = 0, vo = 0;
  nc_def_var(nc, "time", NC_DOUBLE, 1, &time_dim, &time);
  nc_put_att_text(nc, time, "units", 32, "seconds since 2016-02-01 00:00:00");
  nc_def_var(nc, "lat", NC_FLOAT, 1, &lat_dim, &lat);
  nc_put_att_text(nc, lat, "units", 13, "degrees_north");
  nc_def_var(nc, "lon", NC_FLOAT, 1, &lon_dim, &lon);
  nc_put_att_text(nc, lon, "units", 12, "degrees_east");
  const int dims[3] = {time_dim, lat_dim, lon_dim};
  nc_def_var(nc, "uo", NC_FLOAT, 3, dims, &uo);
  nc_def_var(nc, "vo", NC_FLOAT, 3, dims, &vo);
  const std::size_t chunks[3] = {1, 1000, 1000};
  nc_def_var_chunking(nc, uo, NC_CHUNKED, chunks);
  nc_def_var_chunking(nc, vo, NC_CHUNKED, chunks);
  nc_put_att_text(nc, uo, "standard_name", 27, "eastward_sea_water_velocity");
  nc_put_att_text(nc, vo, "standard_name", 28, "northward_sea_water_velocity");
  nc_enddef(nc);
  std::vector<float> axis(200000);
  for (std::size_t i = 0; i < axis.size(); ++i) axis[i] = static_cast<float>(60.0 + 1e-4 * static_cast<double>(i));
  nc_put_var_float(nc, lat, axis.data());
  for (std::size_t i = 0; i < axis.size(); ++i) axis[i] = static_cast<float>(5.0 + 1e-4 * static_cast<double>(i));
  nc_put_var_float(nc, lon, axis.data());
  const double t0 = 0.0;
  nc_put_var_double(nc, time, &t0);
  ASSERT_EQ(nc_close(nc), NC_NOERR);

  const std::string m = dir.file("m.xml");
  write_text(m, "<mission name=\"huge\">\n"
                "  <region lon_min=\"5\" lon_max=\"24\" lat_min=\"60\" lat_max=\"79\"/>\n"
                "  <start lon=\"6\" lat=\"61\" time=\"2016-02-01T00:00:00Z\"/>\n"
                "  <goal lon=\"7\" lat=\"62\"/>\n"
                "  <grid spacing=\"20000\"/>\n"
                "  <vehicle speed=\"0.5\"/>\n"
                "  <current model=\"netcdf\"><file path=\"huge.nc\"/></current>\n"
                "</mission>\n");
  const CliRun r = run_bounded({"plan", m});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "variable '")) << r.err;
  EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
}

TEST(Hostile, DeclaredAllocationBudget) {
  EXPECT_NO_THROW(field::check_declared_allocation(1e8, 8, "f.nc", "uo"));
  try {
    field::check_declared_allocation(4e10, 8, "f.nc", "uo");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "f.nc: variable 'uo' declares 4e+10 values")) << e.what();
  }
}

// ------------------------------------------------ 6. text and numbers

TEST(Hostile, NonUtf8MissionNameIsExit2AndLeavesNoOutput) {
  const TempDir dir;
  const CliRun r = run_cli({"plan", hostile + "non_utf8_name.xml", "--json", "-o", dir.file("o.xml")});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "<mission name=\"\\xFF\">: not UTF-8")) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Hostile, GeoJsonNumberOutOfRangeIsExit2) {
  const CliRun r = run_cli({"evaluate", mission, hostile + "huge_number.geojson"});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "huge_number.geojson: line 1: not valid JSON: number overflow")) << r.err;
}

TEST(Hostile, Utf8Validation) {
  EXPECT_TRUE(is_valid_utf8("Bod\xC3\xB8 \xE2\x82\xAC \xF0\x9F\x8C\x8A"));
  EXPECT_FALSE(is_valid_utf8("\xFF"));
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xED\xA0\x80"));      // a surrogate
  EXPECT_FALSE(is_valid_utf8("\xF4\x90\x80\x80"));  // beyond U+10FFFF
  EXPECT_FALSE(is_valid_utf8("\xE2\x82"));          // cut short
  EXPECT_EQ(escape_invalid_utf8("a\xFF\xC3\xB8"), "a\\xFF\xC3\xB8");
}

// ------------------------------------------------ 7. FIFOs

TEST(Hostile, FifoRouteAndMissionAreRefusedWithoutBlocking) {
  const TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("r.csv").c_str(), 0600), 0);
  const CliRun r = run_bounded({"evaluate", mission, dir.file("r.csv")});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "is a FIFO; only regular files are read")) << r.err;
  ASSERT_EQ(::mkfifo(dir.file("m.xml").c_str(), 0600), 0);
  const CliRun m = run_bounded({"plan", dir.file("m.xml")});
  EXPECT_EQ(m.code, 2) << describe(m);
  EXPECT_TRUE(contains(m.err, "is a FIFO")) << m.err;
}

// ------------------------------------------------ 8. ignored content

TEST(Hostile, ContentInsideAttributeOnlyElementsIsRejected) {
  const std::string region = "<region xmin=\"0\" xmax=\"10\" ymin=\"-4\" ymax=\"4\"/>";
  expect_rejected(mission_with(region, "<region xmin=\"0\" xmax=\"10\" ymin=\"-4\" ymax=\"4\"><corner/></region>"),
                  "m.xml: <region>: unexpected element <corner> inside");
  expect_rejected(mission_with("<vehicle speed=\"0.5\"/>", "<vehicle speed=\"0.5\">fast please</vehicle>"),
                  "m.xml: <vehicle>: unexpected text \"fast please\" inside");
  expect_rejected(mission_with("<current model=\"meandering_jet\"/>",
                               "<current model=\"meandering_jet\"><file path=\"x.nc\"/></current>"),
                  "m.xml: <current>: unexpected element <file> inside");
  expect_rejected(mission_with("<search algorithm=\"astar\"/>", "<search algorithm=\"astar\"/>stray text"),
                  "<mission>: unexpected text inside");
  // Comments and white space stay allowed.
  EXPECT_NO_THROW((void)parse_mission(mission_with(region, "<region xmin=\"0\" xmax=\"10\" ymin=\"-4\" ymax=\"4\">\n"
                                                           "  <!-- a comment -->\n</region>"),
                                      "m.xml"));
}

// ------------------------------------------------ 9. stale exports

TEST(Hostile, StaleGotoFilesOfAnEarlierExportAreRemoved) {
  const TempDir dir;
  const PlanResult r = zigzag_result(8);
  write_text(dir.file("goto_l50.ma"), "behavior_name=goto_list\n# hand-written, not auvplan's\n");
  ExportOptions one;
  one.max_waypoints = 1;
  const auto first = export_route(r, ExportFormat::goto_list, dir.folder(), one);
  ASSERT_EQ(first.size(), 8u);
  EXPECT_TRUE(fs::exists(dir.file("goto_l17.ma")));
  ExportOptions eight;
  eight.max_waypoints = 8;
  const auto second = export_route(r, ExportFormat::goto_list, dir.folder(), eight);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"goto_l10.ma", "goto_l50.ma"}));
  EXPECT_TRUE(contains(read_text(dir.file("goto_l10.ma")), "(part 1 of 1)"));
  // The same for yo files: one profile now, where an earlier export left two.
  write_text(dir.file("yo11.ma"), "behavior_name=yo\n# yo11.ma: written by auvplan 0.1.0\n");
  (void)export_route(r, ExportFormat::yo, dir.folder());
  EXPECT_TRUE(fs::exists(dir.file("yo10.ma")));
  EXPECT_FALSE(fs::exists(dir.file("yo11.ma")));
}

// ------------------------------------------------ 10. all or nothing

TEST(Hostile, FailedExportLeavesNoOutputAndIsRefusedBeforePlanning) {
  const TempDir dir;
  const CliRun r =
      run_cli({"plan", mission, "--json", "-o", dir.file("out.xml"), "--export", "csv:" + dir.file("nodir/r.csv")});
  EXPECT_EQ(r.code, 4) << describe(r);
  EXPECT_TRUE(r.out.empty()) << "planned before refusing";
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Hostile, ExportFolderIsCreated) {
  const TempDir dir;
  const std::string result = dir.file("route.xml");
  write_text(result, result_xml(zigzag_result(3)));
  const std::string glider = dir.file("glider/");
  const CliRun r = run_cli({"export", result, "goto:" + glider, "yo:" + glider, "kml:" + dir.file("route.kml")});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(dir.file("glider/goto_l10.ma")));
  EXPECT_TRUE(fs::exists(dir.file("glider/yo10.ma")));
  EXPECT_TRUE(fs::exists(dir.file("route.kml")));
}

TEST(Hostile, TransactionUndoesEverythingWhenOneFileFails) {
  const TempDir dir;
  OutputTransaction out;
  out.add_folder(dir.file("made/deeper/"));
  out.add(dir.file("made/deeper/a.txt"), "a");
  out.add(dir.file("b.txt"), "b");
  out.add(dir.file("missing/c.txt"), "c");  // its folder does not exist
  try {
    (void)out.commit();
    FAIL() << "committed";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::output_failed);
  }
  EXPECT_TRUE(dir.entries().empty());
  OutputTransaction twice;
  twice.add(dir.file("x"), "1");
  EXPECT_THROW(twice.add(dir.file("./x"), "2"), InputError);
}

// ------------------------------------------------ 11. run-away values

TEST(Hostile, RunawayParametersAreRefused) {
  expect_rejected(mission_with("<vehicle speed=\"0.5\"/>", "<vehicle speed=\"1e155\"/>"), "must be <= 1e6");
  expect_rejected(mission_with("<search algorithm=\"astar\"/>", "<integration tolerance=\"1e-300\"/>"),
                  "must be >= 1e-12");
  expect_rejected(mission_with("<search algorithm=\"astar\"/>", "<integration max_step=\"1e-300\"/>"),
                  "must be >= spacing / 1000");
  expect_rejected(mission_with("xmax=\"10\"", "xmax=\"1e300\""), "<region xmax=\"1e300\">: must be within +-1e9");
  expect_rejected(mission_with("spacing=\"0.8\"", "spacing=\"0.004\""), "more than 4e6 grid vertices");
  expect_rejected(replaced(mission_with("n_dive_to_levels=\"6\"", "n_dive_to_levels=\"1000\""),
                           "spacing=\"0.8\"", "spacing=\"0.01\""),
                  "more than the limit of 4e9");
  // The shipped examples stay well inside every limit.
  for (const char* example : {"examples/paper-meandering-jet.xml", "examples/lofoten-roms.xml",
                              "examples/arctic-zlevels.xml"}) {
    EXPECT_NO_THROW((void)read_mission(source_path(example))) << example;
  }
}

// ------------------------------------------------ 12. lenient options

TEST(Hostile, LenientOptionsAreRefused) {
  const auto refused = [](const std::vector<std::string>& args, const std::string& message) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, message)) << r.err;
  };
  refused({"evaluate", mission, "--straight", "--profile", "0:inf"}, "--profile '0:inf'");
  refused({"evaluate", mission, "--straight", "--profile", "50:10"}, "--profile '50:10': needs 0 <= TOP <= BOTTOM");
  refused({"sample", mission, "--band", "0:inf"}, "--band '0:inf'");
  refused({"sample", mission, "--times", "nan"}, "--times 'nan': expected");
  refused({"plan", mission, "--at", "5x"}, "--at '5x': expected");
  refused({"plan", mission, "--depart-window", "0:100000:1"}, "more than 100000 departures");
  refused({"plan", mission, "--worker-timeout", "inf"}, "--worker-timeout");
  EXPECT_EQ(departure_times(parse_departure_window("0:99999:1")).size(), 100000u);
  EXPECT_THROW((void)parse_option_pair("--from", "1,"), InputError);
  EXPECT_THROW((void)parse_option_pair("--from", "1e400,0"), InputError);
  EXPECT_EQ(parse_option_band("--band", "0:50"), (std::pair<double, double>{0.0, 50.0}));
}

// Found by fuzz_options: a count beyond uint64 was cast (undefined behaviour).
TEST(Hostile, FaultInjectionCountBeyondRangeIsRefused) {
  EXPECT_THROW((void)parse_fault_injection("hang:1e+40"), InputError);
  EXPECT_THROW((void)parse_fault_injection("exit:2.5"), InputError);
  EXPECT_EQ(parse_fault_injection("kill:3").after_tasks, 3u);
}

}  // namespace
