// The time coordinate of the velocity's time dimension and its CF units
// ("UNITS since DATE", Gregorian calendar), converted to epoch seconds.
#include <cmath>
#include <optional>
#include <regex>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc {

std::pair<double, double> parse_time_units(const std::string& units, const std::string& what) {
  static const std::regex pattern(
      R"(^\s*([A-Za-z]+)\s+since\s+(-?\d{1,4})-(\d{1,2})-(\d{1,2})(?:(?:T|\s+)(\d{1,2}):(\d{1,2})(?::(\d{1,2}(?:\.\d*)?))?)?\s*(Z|UTC|GMT|[+-]\d{1,2}(?::?\d{2})?)?\s*$)",
      std::regex::icase);
  std::smatch m;
  const auto bad = [&](const std::string& why) -> InputError {
    return InputError(what + ": time units '" + units + "' " + why +
                      " (expected 'UNITS since DATE', e.g. 'seconds since 1970-01-01 00:00:00')");
  };
  if (!std::regex_match(units, m, pattern)) throw bad("do not parse");
  const double unit = detect::time_unit_seconds(m[1].str());
  if (std::isnan(unit)) throw bad("have an unknown unit '" + m[1].str() + "'");
  const long year = std::stol(m[2].str());
  const auto month = static_cast<unsigned>(std::stoul(m[3].str()));
  const auto day = static_cast<unsigned>(std::stoul(m[4].str()));
  const int hour = m[5].matched ? std::stoi(m[5].str()) : 0;
  const int minute = m[6].matched ? std::stoi(m[6].str()) : 0;
  const double second = m[7].matched ? std::stod(m[7].str()) : 0.0;
  static const unsigned month_days[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  if (month < 1 || month > 12 || day < 1 || day > month_days[month - 1] || (month == 2 && day == 29 && !leap) ||
      hour > 24 || minute > 59 || second >= 61.0)
    throw bad("have an invalid date");
  double offset = 0.0;
  if (m[8].matched) {
    const std::string z = m[8].str();
    if (z[0] == '+' || z[0] == '-') {
      const int sign = z[0] == '-' ? -1 : 1;
      std::string digits;
      for (char ch : z.substr(1)) {
        if (ch != ':') digits += ch;
      }
      int hh = 0;
      int mm = 0;
      if (digits.size() <= 2) {
        hh = std::stoi(digits);
      } else {
        hh = std::stoi(digits.substr(0, digits.size() - 2));
        mm = std::stoi(digits.substr(digits.size() - 2));
      }
      offset = sign * (hh * 3600.0 + mm * 60.0);
    }
  }
  const double epoch = static_cast<double>(days_from_civil(year, month, day)) * 86400.0 + hour * 3600.0 +
                       minute * 60.0 + second - offset;
  return {unit, epoch};
}

namespace detect {
namespace {

// The unit and the reference date of the time variable `t`: its CF units
// "UNITS since DATE", or a bare unit ("second": ROMS/CROCO time since the
// run's initialisation) with the date given as the time_origin override. A
// time_origin must agree with the file's own date where it has one.
std::pair<double, double> time_units_and_origin(const Context& c, const Var& t) {
  const File& f = c.f;
  const std::string what = f.where(t) + " (time)";
  std::optional<double> given;
  std::string given_text;
  if (const auto it = c.overrides.find("time_origin"); it != c.overrides.end() && !it->second.empty()) {
    given_text = it->second;
    given = parse_iso8601_utc(given_text, f.path() + ": time_origin");
  }
  const double bare_unit = time_unit_seconds(trim(t.units));
  if (!std::isnan(bare_unit)) {
    if (!given) {
      throw InputError(what + ": time units '" + t.units +
                       "' carry no reference date (time since the model run's start); give the date with the "
                       "time_origin attribute (ISO 8601 UTC) on the file's <file> element in the mission, e.g. "
                       "<file path=\"" + f.path() + "\" time_origin=\"2000-01-01T00:00:00Z\"/> (auvplan field: "
                       "--variable time_origin=2000-01-01T00:00:00Z)");
    }
    return {bare_unit, *given};
  }
  const auto units_origin = parse_time_units(t.units, what);
  if (given && std::abs(*given - units_origin.second) > 1e-3) {
    const auto iso = [](double epoch) { return format_iso8601_utc(epoch, epoch == std::floor(epoch) ? 0 : 3); };
    throw InputError(what + ": time_origin=\"" + given_text + "\" (" + iso(*given) +
                     ") disagrees with the file's own reference date " + iso(units_origin.second) +
                     " (units '" + t.units + "'); leave time_origin out or make the two agree");
  }
  return units_origin;
}

}  // namespace

void time_axis(Context& c) {
  const File& f = c.f;
  Schema& s = c.s;
  if (s.t_dim.empty()) return;
  const Var* t = override_var(f, c.overrides, "time");
  std::string how = "override";
  if (t == nullptr) {
    if (const Var* v = f.find(s.t_dim); v != nullptr && v->rank() == 1 && v->dims[0] == s.t_dim) {
      t = v;
      how = v->standard_name == "time" ? "standard_name time" : "coordinate variable of dimension " + s.t_dim;
    }
  }
  if (t == nullptr) {
    for (const auto& var : f.variables()) {
      if (var.rank() == 1 && var.dims[0] == s.t_dim && (var.standard_name == "time" || is_time_units(var.units))) {
        t = &var;
        how = "units";
        break;
      }
    }
  }
  if (t == nullptr) {
    // ROMS/CROCO history files: scrum_time or ocean_time, often in units
    // without a date ("second").
    for (const auto& var : f.variables()) {
      if (var.rank() == 1 && var.dims[0] == s.t_dim && one_of(var.name, {"scrum_time", "ocean_time"})) {
        t = &var;
        how = "name";
        break;
      }
    }
  }
  if (t == nullptr) f.fail(s.t_dim, "(time): no time coordinate for dimension '" + s.t_dim + "'");
  if (t->rank() != 1 || t->shape[0] != s.nt) f.fail(*t, "(time) is not a coordinate of dimension " + s.t_dim);
  s.time = {t->name, how};
  if (!t->calendar.empty() &&
      !one_of(t->calendar, {"gregorian", "standard", "proleptic_gregorian", "julian_gregorian"})) {
    f.fail(*t, "(time) has calendar '" + t->calendar + "'; only the Gregorian calendar is supported");
  }
  const auto [unit, origin] = time_units_and_origin(c, *t);
  s.time_units = t->units;
  const auto raw = f.read_all(*t);
  s.times.resize(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!std::isfinite(raw[i])) f.fail(*t, "(time) has a missing value at record " + std::to_string(i));
    s.times[i] = origin + raw[i] * unit;
  }
}

}  // namespace detect
}  // namespace auvplan::field::nc
