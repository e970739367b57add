// The time syntax of every time option (times.hpp): ISO 8601 UTC, durations
// with a unit, plain numbers in the mission's time unit, departure windows.
#include <gtest/gtest.h>

#include "auvplan/auvplan.hpp"

namespace {

using auvplan::DepartureWindow;
using auvplan::InputError;
using auvplan::MissionClock;
using auvplan::parse_departure_window;
using auvplan::parse_mission_duration;
using auvplan::parse_mission_time;

const double epoch_2016_02_02_12 = 1454414400.0;  // 2016-02-02T12:00:00Z

MissionClock geodetic() { return MissionClock{1.0, epoch_2016_02_02_12}; }
MissionClock analytic() { return MissionClock{}; }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TimeSyntax, IsoTimesCountFromTheMissionsUtcOrigin) {
  EXPECT_EQ(parse_mission_time("2016-02-02T12:00:00Z", geodetic(), "--at"), 0.0);
  EXPECT_EQ(parse_mission_time("2016-02-02T12:00Z", geodetic(), "--at"), 0.0);
  EXPECT_EQ(parse_mission_time("2016-02-03T17:15Z", geodetic(), "--at"), 29.25 * 3600.0);
  EXPECT_EQ(parse_mission_time("2016-02-02T11:00Z", geodetic(), "--at"), -3600.0);
}

TEST(TimeSyntax, DurationsCarryTheirUnit) {
  for (const auto& [text, seconds] : std::vector<std::pair<std::string, double>>{
           {"90s", 90.0}, {"30min", 1800.0}, {"6h", 21600.0}, {"2d", 172800.0}, {"1.5h", 5400.0}, {"-1h", -3600.0}}) {
    EXPECT_EQ(parse_mission_time(text, geodetic(), "--at"), seconds) << text;
    EXPECT_EQ(parse_mission_duration(text, geodetic(), "STEP"), seconds) << text;
  }
  // A mission counting in minutes: 6 h is 360 of its units.
  EXPECT_EQ(parse_mission_time("6h", MissionClock{60.0, std::nullopt}, "--at"), 360.0);
}

TEST(TimeSyntax, PlainNumbersAreMissionTimeUnits) {
  EXPECT_EQ(parse_mission_time("24", geodetic(), "--at"), 24.0);
  EXPECT_EQ(parse_mission_time("1.5", analytic(), "--at"), 1.5);
  EXPECT_EQ(parse_mission_time("-2", analytic(), "--at"), -2.0);
}

TEST(TimeSyntax, AnalyticMissionsRefuseUnitsAndIsoTimesWithAReason) {
  EXPECT_NE(message_of([] { (void)parse_mission_time("6h", analytic(), "--at"); }).find("not the second"),
            std::string::npos);
  EXPECT_NE(message_of([] { (void)parse_mission_time("2016-02-02T12:00Z", analytic(), "--at"); })
                .find("no UTC time origin"),
            std::string::npos);
}

TEST(TimeSyntax, BadTextNamesTheOptionAndTheForms) {
  for (const std::string text : {"", "soon", "6 h", "6hours", "5x", "2016-13-40T00:00Z", "nan", "inf", "1e400"}) {
    const std::string m = message_of([&] { (void)parse_mission_time(text, geodetic(), "--at"); });
    EXPECT_NE(m.find("--at '" + text + "'"), std::string::npos) << text << ": " << m;
  }
  const std::string m = message_of([] { (void)parse_mission_time("soon", geodetic(), "--at"); });
  EXPECT_NE(m.find("ISO 8601"), std::string::npos) << m;
  EXPECT_NE(m.find("6h"), std::string::npos) << m;
}

TEST(DepartureWindowSyntax, IsoTimesWithColonsAndDurations) {
  const DepartureWindow w = parse_departure_window("2016-02-02T12:00Z:2016-02-03T00:00Z:2h", geodetic());
  EXPECT_EQ(w.first, 0.0);
  EXPECT_EQ(w.last, 43200.0);
  EXPECT_EQ(w.step, 7200.0);
  EXPECT_EQ(auvplan::departure_times(w).size(), 7u);

  const DepartureWindow d = parse_departure_window("0:24h:2h", geodetic());
  EXPECT_EQ(d.last, 86400.0);
  EXPECT_EQ(d.step, 7200.0);
  const DepartureWindow mixed = parse_departure_window("2016-02-02T12:00:00Z:6h:1800", geodetic());
  EXPECT_EQ(mixed.last, 21600.0);
  EXPECT_EQ(mixed.step, 1800.0);
}

TEST(DepartureWindowSyntax, PlainNumbersAsBefore) {
  const DepartureWindow w = parse_departure_window("0:24:2", analytic());
  EXPECT_EQ(w.first, 0.0);
  EXPECT_EQ(w.last, 24.0);
  EXPECT_EQ(w.step, 2.0);
  // The one-argument parser is the same function with a clock of plain units.
  const DepartureWindow v = parse_departure_window("0:6:1.5");
  EXPECT_EQ(v.last, 6.0);
  EXPECT_EQ(v.step, 1.5);
}

TEST(DepartureWindowSyntax, BadWindowsAreInputErrors) {
  for (const std::string text : {"0:24", "24:0:1", "0:24:0", "0:24:-1", "0:1e9:1e-3", "a:b:c", "0:24:2:3",
                                 "0:24:2016-02-02T12:00Z"}) {
    const std::string m = message_of([&] { (void)parse_departure_window(text, geodetic()); });
    EXPECT_NE(m.find("--depart-window '" + text + "'"), std::string::npos) << text << ": " << m;
  }
}

TEST(TimeFormatting, UtcToTheMinuteAndPlainNumbersWithoutOrigin) {
  EXPECT_EQ(auvplan::format_utc_minutes(epoch_2016_02_02_12 + 29.25 * 3600.0), "2016-02-03T17:15Z");
  EXPECT_EQ(auvplan::format_utc_minutes(epoch_2016_02_02_12 + 29.5), "2016-02-02T12:00Z");
  EXPECT_EQ(auvplan::format_utc_minutes(epoch_2016_02_02_12 + 30.0), "2016-02-02T12:01Z");  // rounds half up
  EXPECT_EQ(auvplan::format_mission_time(3600.0, geodetic()), "2016-02-02T13:00Z");
  EXPECT_EQ(auvplan::format_mission_time(12.5, analytic()), "12.5");
}

TEST(TimeSyntax, MissionClockFollowsTheMissionKind) {
  const auvplan::Mission paper = auvplan::parse_mission(R"(<mission name="m">
  <region xmin="0" xmax="10" ymin="-2" ymax="2"/><start x="0" y="0"/><goal x="10" y="0"/>
  <grid sectors="2" spacing="1"/><vehicle speed="1"/><current model="uniform" u="0.1"/></mission>)",
                                                        "m.xml");
  EXPECT_FALSE(auvplan::mission_clock(paper).seconds_per_unit.has_value());
  EXPECT_FALSE(auvplan::mission_clock(paper).epoch_of_zero.has_value());
  auvplan::Mission geo = paper;
  geo.geodetic = auvplan::GeodeticMission{};
  geo.geodetic->start_epoch = epoch_2016_02_02_12;
  EXPECT_EQ(auvplan::mission_clock(geo).seconds_per_unit, 1.0);
  EXPECT_EQ(auvplan::mission_clock(geo).epoch_of_zero, epoch_2016_02_02_12);
}

}  // namespace
