// Times on the command line: one syntax for every time option (--at,
// --depart-window, sample --times), and times as a pilot reads them.
//
// A time is one of
//   - an ISO 8601 UTC time ("2016-02-02T12:00Z"), where the mission has a UTC
//     time origin (geodetic and netcdf missions);
//   - a duration with a unit, "90s", "30min", "6h", "2d" (also "1.5h"), counted
//     from the mission's time 0 (geodetic missions: the <start time>), where the
//     mission's time unit is the second;
//   - a plain number, in the mission's time unit.
#pragma once

#include <optional>
#include <string>

#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"

namespace auvplan {

/// How a mission counts time.
struct MissionClock {
  /// Seconds per mission time unit; nullopt where the unit is not a physical
  /// one (analytic cartesian missions), so durations with a unit are refused.
  std::optional<double> seconds_per_unit;
  /// Seconds since 1970-01-01T00:00:00Z of mission time 0; nullopt where the
  /// mission has no UTC origin, so ISO times are refused.
  std::optional<double> epoch_of_zero;
};

/// The clock of a mission: geodetic missions count seconds from <start time>;
/// cartesian netcdf missions count seconds from their time origin; analytic
/// cartesian missions count their own time units.
[[nodiscard]] MissionClock mission_clock(const Mission& mission);

/// A time point (mission time units) from any of the three forms. Throws
/// InputError naming `what` and what the mission accepts.
[[nodiscard]] double parse_mission_time(const std::string& text, const MissionClock& clock, const std::string& what);

/// A length of time (mission time units): a duration with a unit or a plain number.
[[nodiscard]] double parse_mission_duration(const std::string& text, const MissionClock& clock,
                                            const std::string& what);

/// "START:END:STEP", START and END in any form of parse_mission_time, STEP a
/// duration (ISO times contain colons: the split is the one whose three parts
/// all parse). Throws InputError.
[[nodiscard]] DepartureWindow parse_departure_window(const std::string& text, const MissionClock& clock);

/// "2016-02-02T12:00Z": a UTC time rounded to the minute.
[[nodiscard]] std::string format_utc_minutes(double epoch_seconds);

/// A mission time as a pilot reads it: UTC to the minute where the mission
/// has a UTC origin, else the number.
[[nodiscard]] std::string format_mission_time(double t, const MissionClock& clock);

}  // namespace auvplan
