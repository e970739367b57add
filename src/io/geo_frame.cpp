#include <GeographicLib/TransverseMercator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"

namespace auvplan {
namespace {

const GeographicLib::TransverseMercator& projection() {
  // Scale 1 on the central meridian: frame metres are true metres there.
  static const GeographicLib::TransverseMercator tm(GeographicLib::Constants::WGS84_a(),
                                                     GeographicLib::Constants::WGS84_f(), 1.0);
  return tm;
}

}  // namespace

LocalFrame::LocalFrame(double lon0, double lat0) : origin_{lon0, lat0} {
  double x = 0.0;
  projection().Forward(lon0, lat0, lon0, x, y0_);
}

Vec2 LocalFrame::to_frame(GeoPoint p) const {
  double x = 0.0;
  double y = 0.0;
  projection().Forward(origin_.lon, p.lat, p.lon, x, y);
  return {x, y - y0_};
}

GeoPoint LocalFrame::to_geo(Vec2 p) const {
  GeoPoint g;
  projection().Reverse(origin_.lon, p.x, p.y + y0_, g.lat, g.lon);
  return g;
}

Vec2 LocalFrame::east_north_to_frame(GeoPoint p, Vec2 en) const {
  double x = 0.0;
  double y = 0.0;
  double gamma = 0.0;  // meridian convergence (degrees): frame north is gamma clockwise of true north
  double k = 1.0;
  projection().Forward(origin_.lon, p.lat, p.lon, x, y, gamma, k);
  // GeographicLib's gamma is the bearing of grid north from true north, so a
  // vector with bearing b from true north has bearing b - gamma from frame north.
  const double g = gamma * std::numbers::pi / 180.0;
  const double c = std::cos(g);
  const double s = std::sin(g);
  return {en.x * c - en.y * s, en.x * s + en.y * c};
}

double LocalFrame::scale(GeoPoint p) const {
  double x = 0.0;
  double y = 0.0;
  double gamma = 0.0;
  double k = 1.0;
  projection().Forward(origin_.lon, p.lat, p.lon, x, y, gamma, k);
  return k;
}

long days_from_civil(long y, unsigned m, unsigned d) noexcept {
  // Howard Hinnant's days_from_civil algorithm.
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

namespace {

// A small cursor over the text of a time stamp.
class TimeText {
 public:
  explicit TimeText(const std::string& text) : text_(text) {}
  [[nodiscard]] bool done() const { return pos_ >= text_.size(); }
  [[nodiscard]] char peek() const { return done() ? '\0' : text_[pos_]; }
  bool accept(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  void skip_blanks() {
    while (!done() && (peek() == ' ' || peek() == '\t')) ++pos_;
  }
  // Reads min..max decimal digits; false when there are fewer than min.
  bool digits(int min, int max, long& value) {
    value = 0;
    int n = 0;
    while (n < max && !done() && peek() >= '0' && peek() <= '9') {
      value = value * 10 + (text_[pos_++] - '0');
      ++n;
    }
    return n >= min;
  }
  bool fraction(double& value) {
    value = 0.0;
    double scale = 0.1;
    while (!done() && peek() >= '0' && peek() <= '9') {
      value += scale * (text_[pos_++] - '0');
      scale *= 0.1;
    }
    return true;
  }

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
};

}  // namespace

double parse_iso8601_utc(const std::string& text, const std::string& what) {
  const auto bad = [&](const char* why) {
    return InputError(what + "='" + text + "': " + why + " (expected an ISO 8601 UTC time such as 2016-02-02T12:00:00Z)");
  };
  TimeText in(text);
  in.skip_blanks();
  const bool negative_year = in.accept('-');
  long year = 0, month = 0, day = 0, hour = 0, minute = 0;
  double second = 0.0;
  if (!in.digits(4, 4, year) || !in.accept('-') || !in.digits(1, 2, month) || !in.accept('-') ||
      !in.digits(1, 2, day)) {
    throw bad("not a date");
  }
  if (negative_year) year = -year;
  if (in.accept('T') || in.accept(' ')) {
    if (!in.digits(1, 2, hour) || !in.accept(':') || !in.digits(2, 2, minute)) throw bad("not a time of day");
    if (in.accept(':')) {
      long whole = 0;
      if (!in.digits(2, 2, whole)) throw bad("not a time of day");
      double part = 0.0;
      if (in.accept('.')) in.fraction(part);
      second = static_cast<double>(whole) + part;
    }
  }
  in.skip_blanks();
  double offset = 0.0;
  if (in.accept('Z')) {
    // UTC
  } else if (in.accept('U')) {
    if (!in.accept('T') || !in.accept('C')) throw bad("unknown time zone");
  } else if (in.peek() == '+' || in.peek() == '-') {
    const int sign = in.accept('-') ? -1 : (in.accept('+'), 1);
    long zh = 0, zm = 0;
    if (!in.digits(2, 2, zh)) throw bad("bad UTC offset");
    in.accept(':');
    if (!in.digits(2, 2, zm)) throw bad("bad UTC offset");
    offset = sign * (static_cast<double>(zh) * 3600.0 + static_cast<double>(zm) * 60.0);
  }
  in.skip_blanks();
  if (!in.done()) throw bad("unexpected text after the time");
  static const long month_days[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  if (month < 1 || month > 12 || day < 1 || day > month_days[month - 1] || (month == 2 && day == 29 && !leap) ||
      hour > 23 || minute > 59 || second >= 61.0) {
    throw bad("not a valid date and time");
  }
  return static_cast<double>(days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day))) *
             86400.0 +
         static_cast<double>(hour) * 3600.0 + static_cast<double>(minute) * 60.0 + second - offset;
}

std::string format_iso8601_utc(double epoch_seconds, int decimals) {
  // Whole ticks of the printed precision, so 59.9996 s can never print as 60.000.
  const int digits = std::clamp(decimals, 0, 6);
  long long ticks_per_second = 1;
  for (int i = 0; i < digits; ++i) ticks_per_second *= 10;
  const auto ticks = static_cast<long long>(std::llround(epoch_seconds * static_cast<double>(ticks_per_second)));
  const long long ticks_per_day = 86400LL * ticks_per_second;
  const long long day_floor = ticks >= 0 ? ticks / ticks_per_day : -((-ticks + ticks_per_day - 1) / ticks_per_day);
  const long days = static_cast<long>(day_floor);
  long long rest = ticks - day_floor * ticks_per_day;  // ticks into the day, >= 0
  // civil_from_days
  const long z = days + 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  long y = static_cast<long>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned mo = mp < 10 ? mp + 3 : mp - 9;
  y += mo <= 2;
  const auto hour = static_cast<int>(rest / (3600LL * ticks_per_second));
  rest -= hour * 3600LL * ticks_per_second;
  const auto minute = static_cast<int>(rest / (60LL * ticks_per_second));
  rest -= minute * 60LL * ticks_per_second;
  const auto second = static_cast<int>(rest / ticks_per_second);
  const long long fraction = rest % ticks_per_second;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04ld-%02u-%02uT%02d:%02d:%02d", y, mo, d, hour, minute, second);
  std::string text = buffer;
  if (digits > 0) {
    std::string decimals_text = std::to_string(fraction);
    decimals_text.insert(0, static_cast<std::size_t>(digits) - decimals_text.size(), '0');
    text += "." + decimals_text;
  }
  return text + "Z";
}

}  // namespace auvplan
