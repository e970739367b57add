#include "auvplan/option_values.hpp"

#include <cmath>

#include "auvplan/error.hpp"
#include "io/xml_attributes.hpp"

namespace auvplan {

namespace {

constexpr double max_time = 1e12;    // time units: far past any forecast
constexpr double max_depth = 11000;  // m: the deepest ocean

}  // namespace

double parse_option_number(const std::string& option, const std::string& text, const char* what) {
  const auto value = io::parse_finite_number(text);
  if (!value) throw InputError(option + " '" + text + "': expected " + what + " (a finite number)");
  return *value;
}

Vec2 parse_option_pair(const std::string& option, const std::string& text) {
  const auto comma = text.find(',');
  const auto a = io::parse_finite_number(text.substr(0, comma));
  const auto b = comma == std::string::npos ? std::nullopt : io::parse_finite_number(text.substr(comma + 1));
  if (!a || !b) throw InputError(option + " '" + text + "': expected two finite numbers A,B");
  return {*a, *b};
}

std::pair<double, double> parse_option_band(const std::string& option, const std::string& text) {
  const auto colon = text.find(':');
  const auto top = io::parse_finite_number(text.substr(0, colon));
  const auto bottom = colon == std::string::npos ? std::nullopt : io::parse_finite_number(text.substr(colon + 1));
  if (!top || !bottom) throw InputError(option + " '" + text + "': expected TOP:BOTTOM, two finite depths in m");
  if (!(*top >= 0.0) || !(*bottom >= *top) || *bottom > max_depth) {
    throw InputError(option + " '" + text + "': needs 0 <= TOP <= BOTTOM <= 11000 (m)");
  }
  return {*top, *bottom};
}

double parse_option_time(const std::string& option, const std::string& text) {
  const double t = parse_option_number(option, text, "a time in mission time units");
  if (std::abs(t) > max_time) throw InputError(option + " '" + text + "': a time must be within +-1e12 time units");
  return t;
}

void check_option_times(const std::string& option, const std::vector<double>& times) {
  if (times.size() > 1000) throw InputError(option + ": at most 1000 times (" + std::to_string(times.size()) + " given)");
  for (double t : times) {
    if (!std::isfinite(t) || std::abs(t) > max_time) {
      throw InputError(option + ": " + std::to_string(t) + " is not a finite time within +-1e12 time units");
    }
  }
}

}  // namespace auvplan
