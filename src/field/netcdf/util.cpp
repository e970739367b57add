// Text, units and variable helpers shared by the schema detection steps.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "auvplan/error.hpp"
#include "field/netcdf/detect.hpp"

namespace auvplan::field::nc::detect {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split_words(std::string_view s) {
  std::vector<std::string> words;
  std::istringstream in{std::string(s)};
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.substr(0, prefix.size()) == prefix;
}

bool one_of(std::string_view s, std::initializer_list<std::string_view> list) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

double time_unit_seconds(const std::string& unit) {
  const std::string u = lower(unit);
  if (one_of(u, {"seconds", "second", "secs", "sec", "s"})) return 1.0;
  if (one_of(u, {"minutes", "minute", "mins", "min"})) return 60.0;
  if (one_of(u, {"hours", "hour", "hrs", "hr", "h"})) return 3600.0;
  if (one_of(u, {"days", "day", "d"})) return 86400.0;
  if (one_of(u, {"weeks", "week"})) return 7.0 * 86400.0;
  return std::numeric_limits<double>::quiet_NaN();
}

double length_unit_metres(const std::string& units) {
  const std::string u = lower(trim(units));
  if (u.empty() || one_of(u, {"m", "meter", "meters", "metre", "metres"})) return 1.0;
  if (one_of(u, {"km", "kilometer", "kilometers", "kilometre", "kilometres"})) return 1000.0;
  if (one_of(u, {"cm", "centimeter", "centimeters"})) return 0.01;
  return std::numeric_limits<double>::quiet_NaN();
}

bool is_lon_var(const Var& v) {
  const std::string sn = lower(v.standard_name);
  const std::string un = lower(v.units);
  return sn == "longitude" || one_of(un, {"degrees_east", "degree_east", "degree_e", "degrees_e", "degreee"}) ||
         one_of(v.name, {"lon", "longitude", "nav_lon", "lon_rho", "glamt", "Longitude"});
}

bool is_lat_var(const Var& v) {
  const std::string sn = lower(v.standard_name);
  const std::string un = lower(v.units);
  return sn == "latitude" || one_of(un, {"degrees_north", "degree_north", "degree_n", "degrees_n", "degreen"}) ||
         one_of(v.name, {"lat", "latitude", "nav_lat", "lat_rho", "gphit", "Latitude"});
}

bool is_time_units(const std::string& units) { return lower(units).find(" since ") != std::string::npos; }

const Var* override_var(const File& f, const Overrides& overrides, const std::string& key) {
  const auto it = overrides.find(key);
  if (it == overrides.end() || it->second.empty()) return nullptr;
  const Var* v = f.find(it->second);
  if (v == nullptr) {
    throw InputError(f.path() + ": variable '" + it->second + "' (given for '" + key + "') is not in the file");
  }
  return v;
}

bool has_override(const Overrides& overrides, const std::string& key) {
  const auto it = overrides.find(key);
  return it != overrides.end() && !it->second.empty();
}

bool on_dims(const Var& v, const std::string& ydim, const std::string& xdim) {
  if (!v.has_dim(ydim) || !v.has_dim(xdim)) return false;
  for (std::size_t d = 0; d < v.rank(); ++d) {
    if (v.dims[d] != ydim && v.dims[d] != xdim && v.shape[d] > 1) return false;
  }
  return true;
}

std::map<std::string, std::string> parse_formula_terms(const std::string& text) {
  std::map<std::string, std::string> terms;
  const auto words = split_words(text);
  for (std::size_t i = 0; i + 1 < words.size(); ++i) {
    if (!words[i].empty() && words[i].back() == ':') {
      terms[words[i].substr(0, words[i].size() - 1)] = words[i + 1];
      ++i;
    }
  }
  return terms;
}

}  // namespace auvplan::field::nc::detect
