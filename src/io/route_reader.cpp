// Route readers for `auvplan evaluate`: result XML, GeoJSON, CSV and Slocum
// goto_list files (docs/exports.md). Errors name the file and the line.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "auvplan/error.hpp"
#include "auvplan/export.hpp"
#include "auvplan/io.hpp"
#include "auvplan/safe_io.hpp"
#include "io/export_detail.hpp"
#include "io/route_formats.hpp"
#include "io/xml_attributes.hpp"

namespace auvplan {

namespace {

using io::at_line;
using io::trim;

constexpr int max_geojson_depth = 64;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}


void check_lonlat(GeoPoint p, const std::string& path, std::size_t line) {
  if (std::abs(p.lon) > 180.0) {
    throw InputError(at_line(path, line, "longitude " + io::format_number(p.lon) + " is beyond 180 degrees"));
  }
  if (std::abs(p.lat) > 90.0) {
    throw InputError(at_line(path, line, "latitude " + io::format_number(p.lat) + " is beyond 90 degrees"));
  }
}

void check_points(const RouteWaypoints& route, const std::string& path, std::size_t line) {
  if (route.size() < 2) throw InputError(at_line(path, line, "a route needs at least two points (one leg)"));
}

// --- result XML ---------------------------------------------------------------

std::size_t line_of_offset(const std::string& text, std::ptrdiff_t offset) {
  const auto end = text.begin() + std::clamp<std::ptrdiff_t>(offset, 0, static_cast<std::ptrdiff_t>(text.size()));
  return 1 + static_cast<std::size_t>(std::count(text.begin(), end, '\n'));
}

// read_result_xml names the element and attribute of a problem; this first
// pass adds the line: XML syntax errors and the leg attributes a route needs.
void check_result_xml_lines(const std::string& text, const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    throw InputError(at_line(path, line_of_offset(text, parsed.offset),
                             std::string("not a readable result XML: ") + parsed.description()));
  }
  const pugi::xml_node root = doc.child("auvplan_result");
  if (!root) return;  // read_result_xml says so
  for (const pugi::xml_node& leg : root.child("route").children("leg")) {
    for (const char* name : {"from_x", "from_y", "to_x", "to_y", "depart", "arrive", "climb_to", "dive_to"}) {
      const pugi::xml_attribute a = leg.attribute(name);
      const std::size_t line = line_of_offset(text, leg.offset_debug());
      if (!a) throw InputError(at_line(path, line, std::string("<leg>: the attribute ") + name + " is missing"));
      if (!io::parse_finite_number(a.value())) {
        throw InputError(at_line(path, line, std::string("<leg ") + name + "=\"" + a.value() +
                                                 "\">: not a finite number"));
      }
    }
  }
}

RouteWaypoints from_result_xml(const std::string& text, const std::string& path) {
  check_result_xml_lines(text, path);
  const PlanResult r = parse_result_xml(text, path);
  if (r.legs.empty()) {
    throw InputError(path + ": the result has no route (status " + std::string(to_string(r.status)) + ")");
  }
  RouteWaypoints route;
  route.format = "result_xml";
  route.geodetic = r.geo.has_value();
  std::optional<LocalFrame> frame;
  if (r.geo) frame = r.geo->frame();
  const auto add = [&](Vec2 p) {
    if (frame) {
      route.lonlat.push_back(frame->to_geo(p));
    } else {
      route.xy.push_back(p);
    }
  };
  add(r.legs.front().from);
  bool all_profiles = true;
  for (const Leg& leg : r.legs) {
    add(leg.to);
    route.profiles.push_back(leg.profile);
    route.depths.push_back({leg.climb_to, leg.dive_to});
    all_profiles = all_profiles && leg.profile >= 0;
  }
  if (!all_profiles) route.profiles.clear();
  return route;
}

// --- GeoJSON -----------------------------------------------------------------------

// Tracks the line of the last non-blank character nlohmann's lexer has read, so
// that parse-callback events know the line of the value just parsed.
struct LineState {
  const char* begin = nullptr;
  const char* last = nullptr;      // last non-blank character read
  const char* counted = nullptr;   // lines counted up to here
  std::size_t line = 1;
  std::size_t line_of_last() {
    const char* upto = last ? last : begin;
    for (; counted < upto; ++counted) line += *counted == '\n' ? 1u : 0u;
    return line;
  }
};

class TrackingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackingIterator(const char* p, LineState* state) : p_(p), state_(state) {}
  reference operator*() const {
    if (!std::isspace(static_cast<unsigned char>(*p_)) && (!state_->last || p_ > state_->last)) state_->last = p_;
    return *p_;
  }
  TrackingIterator& operator++() {
    ++p_;
    return *this;
  }
  TrackingIterator operator++(int) {
    TrackingIterator old = *this;
    ++p_;
    return old;
  }
  friend bool operator==(const TrackingIterator& a, const TrackingIterator& b) { return a.p_ == b.p_; }
  friend bool operator!=(const TrackingIterator& a, const TrackingIterator& b) { return a.p_ != b.p_; }

 private:
  const char* p_;
  LineState* state_;
};

// Parses JSON text and records the line of every value by its JSON pointer.
class JsonWithLines {
 public:
  JsonWithLines(const std::string& text, const std::string& path) {
    LineState state;
    state.begin = text.data();
    state.counted = text.data();
    struct Level {
      bool array = false;
      std::size_t index = 0;
      std::string key;
    };
    std::vector<Level> stack;
    // The pointer of the value about to complete at the current level.
    const auto pointer_here = [&]() {
      std::string p;
      for (const Level& l : stack) p += "/" + (l.array ? std::to_string(l.index) : l.key);
      return p;
    };
    const auto value_done = [&]() {
      if (!stack.empty() && stack.back().array) ++stack.back().index;
    };
    using event = nlohmann::json::parse_event_t;
    const nlohmann::json::parser_callback_t callback = [&](int depth, event e, nlohmann::json& parsed) {
      // GeoJSON nests a few levels; a cap keeps the pointer bookkeeping linear.
      if (depth > max_geojson_depth) {
        throw InputError(at_line(path, state.line_of_last(), "JSON nested deeper than " +
                                                                 std::to_string(max_geojson_depth) + " levels"));
      }
      switch (e) {
        case event::object_start:
        case event::array_start:
          lines_[pointer_here()] = state.line_of_last();
          stack.push_back({e == event::array_start, 0, {}});
          break;
        case event::object_end:
        case event::array_end:
          stack.pop_back();
          value_done();
          break;
        case event::key:
          if (!stack.empty()) stack.back().key = parsed.get<std::string>();
          break;
        case event::value:
          lines_[pointer_here()] = state.line_of_last();
          value_done();
          break;
      }
      return true;
    };
    try {
      json_ = nlohmann::json::parse(TrackingIterator(text.data(), &state),
                                    TrackingIterator(text.data() + text.size(), &state), callback);
    } catch (const nlohmann::json::parse_error& e) {
      const std::size_t byte = std::min<std::size_t>(e.byte, text.size());
      const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(),
                                                                        text.begin() + static_cast<std::ptrdiff_t>(byte > 0 ? byte - 1 : 0), '\n'));
      std::string message = e.what();
      if (const std::size_t colon = message.find("syntax error"); colon != std::string::npos) message = message.substr(colon);
      throw InputError(at_line(path, line, "not valid JSON: " + message));
    } catch (const nlohmann::json::exception& e) {
      // A number beyond the range of a double (1e400) and the like.
      std::string message = e.what();
      if (const std::size_t close = message.find("] "); close != std::string::npos) message = message.substr(close + 2);
      throw InputError(at_line(path, state.line_of_last(), "not valid JSON: " + message));
    }
  }
  [[nodiscard]] const nlohmann::json& json() const noexcept { return json_; }
  [[nodiscard]] std::size_t line(const std::string& pointer) const {
    const auto it = lines_.find(pointer);
    return it == lines_.end() ? 1 : it->second;
  }

 private:
  nlohmann::json json_;
  std::map<std::string, std::size_t> lines_;
};

// A member's text, or "" where it is absent or not a string (json::value would throw a type_error).
std::string string_member(const nlohmann::json& object, const char* key) {
  if (!object.is_object()) return {};
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

RouteWaypoints from_geojson(const std::string& text, const std::string& path) {
  const JsonWithLines doc(text, path);
  const nlohmann::json& j = doc.json();
  const auto fail = [&](const std::string& pointer, const std::string& message) {
    throw InputError(at_line(path, doc.line(pointer), (pointer.empty() ? std::string("/") : pointer) + ": " + message));
  };
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) fail("", "not a GeoJSON object (no \"type\")");

  // Find the first LineString: a FeatureCollection's feature, a Feature or a bare geometry.
  std::string base;              // pointer of the feature (or geometry)
  const nlohmann::json* feature = nullptr;
  const nlohmann::json* geometry = nullptr;
  const std::string type = j["type"].get<std::string>();
  const auto is_line_feature = [](const nlohmann::json& f) {
    return f.is_object() && f.contains("geometry") && f["geometry"].is_object() &&
           string_member(f["geometry"], "type") == "LineString";
  };
  bool local = false;
  if (type == "FeatureCollection") {
    if (!j.contains("features") || !j["features"].is_array()) fail("", "a FeatureCollection without \"features\"");
    const nlohmann::json& features = j["features"];
    for (std::size_t i = 0; i < features.size() && !feature; ++i) {
      if (is_line_feature(features[i])) {
        feature = &features[i];
        base = "/features/" + std::to_string(i);
      }
    }
    if (!feature) fail("/features", "no Feature with a LineString geometry");
    if (j.contains("crs") && j["crs"].is_object() && j["crs"].contains("properties") &&
        j["crs"]["properties"].is_object() &&
        string_member(j["crs"]["properties"], "name") == "auvplan:local-frame") {
      local = true;
    }
  } else if (type == "Feature") {
    if (!is_line_feature(j)) fail("/geometry", "the Feature's geometry is not a LineString");
    feature = &j;
  } else if (type == "LineString") {
    geometry = &j;
  } else {
    fail("/type", "'" + type + "': expected a FeatureCollection, a Feature or a LineString");
  }
  std::string geometry_pointer = base;
  const nlohmann::json* properties = nullptr;
  if (feature) {
    geometry = &(*feature)["geometry"];
    geometry_pointer = base + "/geometry";
    if (feature->contains("properties") && (*feature)["properties"].is_object()) {
      properties = &(*feature)["properties"];
      if (string_member(*properties, "frame") == "local") local = true;
    }
  }
  const std::string coords_pointer = geometry_pointer + "/coordinates";
  if (!geometry->contains("coordinates") || !(*geometry)["coordinates"].is_array()) {
    fail(geometry_pointer, "the LineString has no \"coordinates\" array");
  }
  RouteWaypoints route;
  route.format = "geojson";
  route.geodetic = !local;
  const nlohmann::json& coords = (*geometry)["coordinates"];
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const std::string p = coords_pointer + "/" + std::to_string(i);
    const nlohmann::json& c = coords[i];
    if (!c.is_array() || c.size() < 2) fail(p, "a position must be an array [lon, lat]");
    for (std::size_t k = 0; k < 2; ++k) {
      if (!c[k].is_number()) fail(p + "/" + std::to_string(k), "'" + c[k].dump() + "' is not a number");
      if (!std::isfinite(c[k].get<double>())) fail(p + "/" + std::to_string(k), "not a finite number");
    }
    const double a = c[0].get<double>();
    const double b = c[1].get<double>();
    if (route.geodetic) {
      check_lonlat({a, b}, path, doc.line(p));
      route.lonlat.push_back({a, b});
    } else {
      route.xy.push_back({a, b});
    }
    route.lines.push_back(doc.line(p));
  }
  check_points(route, path, doc.line(coords_pointer));
  // Optional per-leg profiles and depths (the geojson export writes them).
  const std::size_t legs = route.size() - 1;
  if (properties) {
    const auto numbers = [&](const char* key) -> std::optional<std::vector<double>> {
      if (!properties->contains(key)) return std::nullopt;
      const nlohmann::json& a = (*properties)[key];
      const std::string p = base + "/properties/" + key;
      if (!a.is_array() || a.size() != legs) fail(p, "must be an array of one number per leg (" + std::to_string(legs) + ")");
      std::vector<double> v;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (!a[i].is_number()) fail(p + "/" + std::to_string(i), "'" + a[i].dump() + "' is not a number");
        v.push_back(a[i].get<double>());
      }
      return v;
    };
    if (const auto profiles = numbers("profiles")) {
      bool valid = true;
      for (double v : *profiles) valid = valid && v >= 0.0 && v == std::floor(v) && v < 1e9;
      if (valid) {
        for (double v : *profiles) route.profiles.push_back(static_cast<int>(v));
      }
    }
    const auto climb = numbers("climb_to");
    const auto dive = numbers("dive_to");
    if (climb && dive) {
      for (std::size_t i = 0; i < legs; ++i) route.depths.push_back({(*climb)[i], (*dive)[i]});
    }
  }
  return route;
}

// --- CSV -----------------------------------------------------------------------------

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.push_back(trim(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(trim(field));
  return fields;
}

RouteWaypoints from_csv(const std::string& text, const std::string& path) {
  struct Row {
    std::size_t line;
    std::vector<std::string> fields;
  };
  std::vector<Row> rows;
  {
    std::istringstream in(text);
    std::string raw;
    std::size_t n = 0;
    while (std::getline(in, raw)) {
      ++n;
      if (n == 1 && raw.size() >= 3 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) raw.erase(0, 3);  // UTF-8 BOM
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      const std::string t = trim(raw);
      if (t.empty() || t[0] == '#') continue;
      rows.push_back({n, split_csv(t)});
    }
  }
  if (rows.empty()) throw InputError(at_line(path, 1, "the file has no route (only blank or comment lines)"));

  // Header or not: a first row with any non-number is the header.
  bool header = false;
  for (const std::string& f : rows.front().fields) header = header || !io::parse_finite_number(f);
  std::vector<std::string> columns;
  if (header) {
    for (const std::string& f : rows.front().fields) columns.push_back(lower(f));
  } else {
    if (rows.front().fields.size() != 2) {
      throw InputError(at_line(path, rows.front().line,
                               "a CSV without a header must have two columns, lon,lat (degrees)"));
    }
    columns = {"lon", "lat"};
  }
  const auto column = [&](std::initializer_list<const char*> names) -> int {
    for (const char* name : names) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it != columns.end()) return static_cast<int>(it - columns.begin());
    }
    return -1;
  };
  RouteWaypoints route;
  route.format = "csv";
  enum class Layout { legs, points } layout = Layout::points;
  int c_ax = -1, c_ay = -1, c_bx = -1, c_by = -1;
  if ((c_ax = column({"from_lon"})) >= 0) {
    c_ay = column({"from_lat"});
    c_bx = column({"to_lon"});
    c_by = column({"to_lat"});
    layout = Layout::legs;
    route.geodetic = true;
  } else if ((c_ax = column({"from_x"})) >= 0) {
    c_ay = column({"from_y"});
    c_bx = column({"to_x"});
    c_by = column({"to_y"});
    layout = Layout::legs;
    route.geodetic = false;
  } else if ((c_ax = column({"lon", "longitude"})) >= 0) {
    c_ay = column({"lat", "latitude"});
    route.geodetic = true;
  } else if ((c_ax = column({"x"})) >= 0) {
    c_ay = column({"y"});
    route.geodetic = false;
  }
  const bool complete = c_ax >= 0 && c_ay >= 0 && (layout == Layout::points || (c_bx >= 0 && c_by >= 0));
  if (!complete) {
    throw InputError(at_line(path, rows.front().line,
                             "header names no route columns: expected from_lon,from_lat,to_lon,to_lat (the csv "
                             "export), from_x,from_y,to_x,to_y, lon,lat or x,y"));
  }
  const int c_profile = column({"profile"});
  const int c_climb = column({"climb_to_m", "climb_to"});
  const int c_dive = column({"dive_to_m", "dive_to"});

  const std::size_t first = header ? 1 : 0;
  if (rows.size() <= first) throw InputError(at_line(path, rows.front().line, "a header but no rows"));
  const auto number = [&](const Row& row, int c) {
    const std::string& f = row.fields[static_cast<std::size_t>(c)];
    const std::optional<double> v = io::parse_finite_number(f);
    if (!v) {
      throw InputError(at_line(path, row.line, "column '" + columns[static_cast<std::size_t>(c)] + "': '" + f +
                                                   "' is not a number"));
    }
    return *v;
  };
  const auto add = [&](double a, double b, std::size_t line) {
    if (route.geodetic) {
      check_lonlat({a, b}, path, line);
      route.lonlat.push_back({a, b});
    } else {
      route.xy.push_back({a, b});
    }
    route.lines.push_back(line);
  };
  bool profiles_valid = c_profile >= 0;
  std::vector<int> profiles;
  std::vector<DiveProfile> depths;
  for (std::size_t r = first; r < rows.size(); ++r) {
    const Row& row = rows[r];
    if (row.fields.size() != columns.size()) {
      throw InputError(at_line(path, row.line, std::to_string(row.fields.size()) + " fields, the header has " +
                                                   std::to_string(columns.size())));
    }
    if (layout == Layout::points) {
      add(number(row, c_ax), number(row, c_ay), row.line);
      continue;
    }
    const double ax = number(row, c_ax);
    const double ay = number(row, c_ay);
    const double bx = number(row, c_bx);
    const double by = number(row, c_by);
    if (r == first) {
      add(ax, ay, row.line);
    } else {
      // Each leg starts where the one before ended.
      const double prev_x = route.geodetic ? route.lonlat.back().lon : route.xy.back().x;
      const double prev_y = route.geodetic ? route.lonlat.back().lat : route.xy.back().y;
      const double tolerance = route.geodetic ? 1e-7 : 1e-9 * std::max({1.0, std::abs(prev_x), std::abs(prev_y)});
      if (std::abs(ax - prev_x) > tolerance || std::abs(ay - prev_y) > tolerance) {
        throw InputError(at_line(path, row.line, "the leg does not start where the leg before ended"));
      }
    }
    add(bx, by, row.line);
    if (c_profile >= 0) {
      const double p = number(row, c_profile);
      if (p >= 0.0 && p == std::floor(p) && p < 1e9) {
        profiles.push_back(static_cast<int>(p));
      } else {
        profiles_valid = false;
      }
    }
    if (c_climb >= 0 && c_dive >= 0) depths.push_back({number(row, c_climb), number(row, c_dive)});
  }
  check_points(route, path, rows.back().line);
  if (profiles_valid) route.profiles = std::move(profiles);
  route.depths = std::move(depths);
  return route;
}

enum class RouteFormat { result_xml, geojson, csv, goto_list };

RouteFormat detect(const std::string& path, const std::string& text) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".xml") return RouteFormat::result_xml;
  if (ext == ".geojson" || ext == ".json") return RouteFormat::geojson;
  if (ext == ".csv") return RouteFormat::csv;
  if (ext == ".ma") return RouteFormat::goto_list;
  const std::string t = trim(text);
  if (!t.empty() && t[0] == '<') return RouteFormat::result_xml;
  if (!t.empty() && t[0] == '{') return RouteFormat::geojson;
  if (t.rfind("behavior_name", 0) == 0) return RouteFormat::goto_list;
  return RouteFormat::csv;
}

}  // namespace

RouteWaypoints read_route(const std::string& path) {
  return parse_route(read_input_file(path, "route file", max_text_input_bytes, true), path);
}

RouteWaypoints parse_route(const std::string& text, const std::string& path) {
  if (trim(text).empty()) throw InputError(at_line(path, 1, "the file is empty (no route)"));
  // The exports' binary and XML formats are told by content, whatever the extension.
  std::string root;
  if (const auto kind = io::sniff_route_content(text, &root)) {
    if (*kind == "netcdf") return io::read_netcdf_route(path);
    if (*kind == "gpx") return io::parse_gpx_route(text, path);
    if (*kind == "kml") return io::parse_kml_route(text, path);
    if (*kind == "other_xml") {
      throw InputError(path + ": the root element is <" + root +
                       ">, not a route: expected a result XML (<auvplan_result>), GPX (<gpx>) or KML (<kml>)");
    }
  }
  switch (detect(path, text)) {
    case RouteFormat::result_xml: return from_result_xml(text, path);
    case RouteFormat::geojson: return from_geojson(text, path);
    case RouteFormat::csv: return from_csv(text, path);
    case RouteFormat::goto_list: return io::parse_goto_list_ma(text, path);
  }
  throw InputError(path + ": unknown route format");
}

std::vector<Vec2> route_frame_positions(const RouteWaypoints& route, const LocalFrame* frame) {
  if (route.geodetic && !frame) {
    throw InputError("the route is in lon/lat but the mission is cartesian (no geodetic frame)");
  }
  if (!route.geodetic && frame) {
    throw InputError("the route is in local x/y but the mission is geodetic (lon/lat)");
  }
  if (!route.geodetic) return route.xy;
  std::vector<Vec2> positions;
  positions.reserve(route.lonlat.size());
  for (const GeoPoint& p : route.lonlat) positions.push_back(frame->to_frame(p));
  return positions;
}

}  // namespace auvplan
