#include <cctype>
#include <cmath>
#include <sstream>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/times.hpp"

namespace auvplan {
namespace {

// A finite number filling the whole text, or nullopt.
std::optional<double> whole_number(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::logic_error&) {
    return std::nullopt;
  }
}

// "6h" -> 21600 (s); nullopt when the text is not a number followed by a unit.
std::optional<double> duration_seconds(const std::string& text) {
  std::size_t end = text.size();
  while (end > 0 && std::isalpha(static_cast<unsigned char>(text[end - 1]))) --end;
  if (end == 0 || end == text.size()) return std::nullopt;
  const std::string unit = text.substr(end);
  const std::optional<double> value = whole_number(text.substr(0, end));
  if (!value) return std::nullopt;
  double scale = 0.0;
  if (unit == "s") scale = 1.0;
  else if (unit == "min") scale = 60.0;
  else if (unit == "h") scale = 3600.0;
  else if (unit == "d") scale = 86400.0;
  else return std::nullopt;
  return *value * scale;
}

bool looks_iso(const std::string& text) {
  return text.size() >= 10 && std::isdigit(static_cast<unsigned char>(text[0])) && text[4] == '-' && text[7] == '-';
}

std::string accepted(const MissionClock& clock) {
  std::string s = "expected ";
  if (clock.epoch_of_zero) s += "an ISO 8601 UTC time (2016-02-02T12:00Z), ";
  if (clock.seconds_per_unit) s += "a duration (90s, 30min, 6h, 2d) or ";
  s += "a number in the mission's time unit";
  if (clock.seconds_per_unit && *clock.seconds_per_unit == 1.0) s += " (s)";
  return s;
}

std::optional<double> try_time(const std::string& text, const MissionClock& clock, const std::string& what) {
  if (const auto v = whole_number(text)) return *v;
  if (const auto s = duration_seconds(text)) {
    if (!clock.seconds_per_unit) {
      throw InputError(what + " '" + text +
                       "': this mission's time unit is not the second (an analytic model): give a plain number");
    }
    return *s / *clock.seconds_per_unit;
  }
  if (looks_iso(text)) {
    if (!clock.epoch_of_zero) {
      throw InputError(what + " '" + text + "': this mission has no UTC time origin: give a number" +
                       (clock.seconds_per_unit ? std::string(" or a duration") : std::string()));
    }
    try {
      return (parse_iso8601_utc(text, what) - *clock.epoch_of_zero) / clock.seconds_per_unit.value_or(1.0);
    } catch (const InputError&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::optional<double> try_duration(const std::string& text, const MissionClock& clock, const std::string& what) {
  if (looks_iso(text)) return std::nullopt;
  return try_time(text, clock, what);
}

}  // namespace

MissionClock mission_clock(const Mission& mission) {
  MissionClock clock;
  if (mission.geodetic) {
    clock.seconds_per_unit = 1.0;
    clock.epoch_of_zero = mission.geodetic->start_epoch;
  } else if (mission.current.model == "netcdf") {
    clock.seconds_per_unit = 1.0;
    clock.epoch_of_zero = mission.time_origin_epoch;
  }
  return clock;
}

double parse_mission_time(const std::string& text, const MissionClock& clock, const std::string& what) {
  if (const auto t = try_time(text, clock, what)) return *t;
  throw InputError(what + " '" + text + "': " + accepted(clock));
}

double parse_mission_duration(const std::string& text, const MissionClock& clock, const std::string& what) {
  if (const auto t = try_duration(text, clock, what)) return *t;
  throw InputError(what + " '" + text + "': expected a duration (90s, 30min, 6h, 2d)" +
                   std::string(clock.seconds_per_unit ? "" : " (not for this mission)") +
                   " or a number in the mission's time unit");
}

DepartureWindow parse_departure_window(const std::string& text, const MissionClock& clock) {
  const std::string what = "--depart-window";
  std::vector<std::size_t> colons;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == ':') colons.push_back(i);
  }
  std::optional<DepartureWindow> found;
  for (std::size_t a = 0; a < colons.size() && !found; ++a) {
    for (std::size_t b = a + 1; b < colons.size() && !found; ++b) {
      const std::string first = text.substr(0, colons[a]);
      const std::string last = text.substr(colons[a] + 1, colons[b] - colons[a] - 1);
      const std::string step = text.substr(colons[b] + 1);
      const auto t0 = try_time(first, clock, what);
      const auto t1 = t0 ? try_time(last, clock, what) : std::nullopt;
      const auto dt = t1 ? try_duration(step, clock, what) : std::nullopt;
      if (dt) found = DepartureWindow{*t0, *t1, *dt};
    }
  }
  if (!found) {
    throw InputError(what + " '" + text + "': expected START:END:STEP, START and END " +
                     accepted(clock).substr(std::string("expected ").size()) + ", STEP a duration or a number");
  }
  const DepartureWindow w = *found;
  if (!(w.last >= w.first)) throw InputError(what + " '" + text + "': needs START <= END");
  if (!(w.step > 0.0)) throw InputError(what + " '" + text + "': STEP must be > 0");
  if (!std::isfinite(w.first) || !std::isfinite(w.last) || !std::isfinite(w.step)) {
    throw InputError(what + " '" + text + "': needs finite START, END and STEP");
  }
  // The count departure_times() plans: floor(...) + 1.
  if (std::floor((w.last - w.first) / w.step * (1.0 + 1e-12)) + 1.0 > 1e5) {
    throw InputError(what + " '" + text + "': more than 100000 departures");
  }
  return w;
}

std::string format_utc_minutes(double epoch_seconds) {
  const std::string s = format_iso8601_utc(std::round(epoch_seconds / 60.0) * 60.0);
  // "YYYY-MM-DDTHH:MM:SSZ" -> "YYYY-MM-DDTHH:MMZ"
  return s.size() == 20 ? s.substr(0, 16) + "Z" : s;
}

std::string format_mission_time(double t, const MissionClock& clock) {
  if (!std::isfinite(t)) return "never";
  if (clock.epoch_of_zero && (*clock.epoch_of_zero != 0.0 || t > 1e8)) {
    return format_utc_minutes(*clock.epoch_of_zero + t * clock.seconds_per_unit.value_or(1.0));
  }
  std::ostringstream out;
  out << t;
  return out.str();
}

}  // namespace auvplan
