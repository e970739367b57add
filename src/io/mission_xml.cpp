// Reads mission files (docs/mission-format.md).
#include <algorithm>
#include <numeric>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <sstream>
#include <cstdio>
#include <string>
#include <vector>

#include <pugixml.hpp>

#include "auvplan/error.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/profiles.hpp"
#include "auvplan/safe_io.hpp"
#include "field/forecast_paths.hpp"
#include "io/xml_attributes.hpp"

namespace auvplan {
namespace {

using io::XmlElementReader;

constexpr double max_grid_vertices = 4e6;
constexpr double max_cartesian_coordinate = 1e9;  // length units
constexpr double max_vehicle_speed = 1e6;         // length units per time unit
constexpr double min_step_fraction = 1e-3;        // of the grid spacing
constexpr double min_tolerance = 1e-12;
constexpr double max_search_effort = 4e9;         // (edge, profile) travel times: 4e6 vertices, 48 neighbours, 20 profiles

pugi::xml_node required_child(const pugi::xml_node& parent, const char* name, const std::string& source) {
  const pugi::xml_node child = parent.child(name);
  if (!child) throw InputError(source + ": <mission>: missing required element <" + std::string(name) + ">");
  if (child.next_sibling(name)) {
    throw InputError(source + ": <mission>: element <" + std::string(name) + "> appears more than once");
  }
  return child;
}

// The frame box around a lon/lat region: the bounding box of its projected
// boundary, sampled densely (meridians and parallels are curves in the frame).
Region frame_box(const GeodeticMission& g, const LocalFrame& frame) {
  Region box{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  constexpr int samples = 64;
  for (int i = 0; i <= samples; ++i) {
    const double f = static_cast<double>(i) / samples;
    const double lon = g.lon_min + f * (g.lon_max - g.lon_min);
    const double lat = g.lat_min + f * (g.lat_max - g.lat_min);
    for (const GeoPoint p : {GeoPoint{lon, g.lat_min}, GeoPoint{lon, g.lat_max}, GeoPoint{g.lon_min, lat},
                             GeoPoint{g.lon_max, lat}}) {
      const Vec2 q = frame.to_frame(p);
      box.x_min = std::min(box.x_min, q.x);
      box.x_max = std::max(box.x_max, q.x);
      box.y_min = std::min(box.y_min, q.y);
      box.y_max = std::max(box.y_max, q.y);
    }
  }
  return box;
}

GeoPoint read_geo_point(const XmlElementReader& r, const GeodeticMission& g) {
  const GeoPoint p{r.required_number("lon"), r.required_number("lat")};
  if (p.lon < g.lon_min || p.lon > g.lon_max) r.fail("lon", "outside the region [lon_min, lon_max]");
  if (p.lat < g.lat_min || p.lat > g.lat_max) r.fail("lat", "outside the region [lat_min, lat_max]");
  return p;
}

// <region lon_min lon_max lat_min lat_max>, <start lon lat time="ISO">, <goal lon lat>.
void read_geodetic(const pugi::xml_node& root, const pugi::xml_node& region, const std::string& source, Mission& m) {
  const XmlElementReader r(region, source);
  r.reject_unknown_attributes({"lon_min", "lon_max", "lat_min", "lat_max"});
  r.reject_content();
  GeodeticMission g;
  g.lon_min = r.required_number("lon_min");
  g.lon_max = r.required_number("lon_max");
  g.lat_min = r.required_number("lat_min");
  g.lat_max = r.required_number("lat_max");
  if (g.lon_min < -180.0 || g.lon_min > 360.0) r.fail("lon_min", "must be in [-180, 360] degrees");
  if (!(g.lon_max > g.lon_min)) r.fail("lon_max", "must be greater than lon_min");
  if (g.lon_max - g.lon_min > 20.0) r.fail("lon_max", "the region may span at most 20 degrees of longitude");
  if (g.lat_min < -85.0) r.fail("lat_min", "must be >= -85 degrees");
  if (g.lat_max > 85.0) r.fail("lat_max", "must be <= 85 degrees");
  if (!(g.lat_max > g.lat_min)) r.fail("lat_max", "must be greater than lat_min");
  g.origin = {0.5 * (g.lon_min + g.lon_max), 0.5 * (g.lat_min + g.lat_max)};

  const XmlElementReader start(required_child(root, "start", source), source);
  start.reject_unknown_attributes({"lon", "lat", "time"});
  start.reject_content();
  g.start = read_geo_point(start, g);
  g.start_epoch = parse_iso8601_utc(start.required_text("time"), start.where("time"));
  const XmlElementReader goal(required_child(root, "goal", source), source);
  goal.reject_unknown_attributes({"lon", "lat"});
  goal.reject_content();
  g.goal = read_geo_point(goal, g);
  if (g.goal.lon == g.start.lon && g.goal.lat == g.start.lat) goal.fail("lon", "the goal equals the start");

  const LocalFrame frame(g.origin.lon, g.origin.lat);
  m.region = frame_box(g, frame);
  m.start = frame.to_frame(g.start);
  m.goal = frame.to_frame(g.goal);
  m.start_time = 0.0;
  m.geodetic = g;
}

void read_region(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader r(node, source);
  r.reject_unknown_attributes({"xmin", "xmax", "ymin", "ymax"});
  r.reject_content();
  m.region = {r.required_number("xmin"), r.required_number("xmax"), r.required_number("ymin"),
              r.required_number("ymax")};
  // Coordinates far beyond any ocean (in any unit) only make the search run away.
  for (const char* a : {"xmin", "xmax", "ymin", "ymax"}) {
    if (std::abs(r.required_number(a)) > max_cartesian_coordinate) {
      r.fail(a, "must be within +-1e9 (length units)");
    }
  }
  if (!(m.region.x_max > m.region.x_min)) r.fail("xmax", "must be greater than xmin");
  if (!(m.region.y_max > m.region.y_min)) r.fail("ymax", "must be greater than ymin");
}

Vec2 read_point(const XmlElementReader& r, const Region& region) {
  const Vec2 p{r.required_number("x"), r.required_number("y")};
  if (p.x < region.x_min || p.x > region.x_max) r.fail("x", "outside the region [xmin, xmax]");
  if (p.y < region.y_min || p.y > region.y_max) r.fail("y", "outside the region [ymin, ymax]");
  return p;
}

// <current model="netcdf"><file path="..."/>... <variable role="u" name="uo"/>...</current>
void read_netcdf_current(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader r(node, source);
  r.reject_unknown_attributes({"model", "record"});
  m.current.source = r.where();
  m.current.record.reset();
  if (node.attribute("record")) {
    const int record = r.integer_or("record", 0);
    if (record < 0) r.fail("record", "must be a time record index >= 0 (0-based)");
    m.current.record = static_cast<std::size_t>(record);
  }
  m.current.files.clear();
  m.current.file_time_origins.clear();
  m.current.variables.clear();
  const std::filesystem::path base = std::filesystem::path(source).parent_path();
  for (const pugi::xml_node& child : node.children()) {
    if (child.type() != pugi::node_element) continue;
    const XmlElementReader c(child, source);
    const std::string name = child.name();
    c.reject_content();
    if (name == "file") {
      c.reject_unknown_attributes({"path", "time_origin"});
      const std::string path = c.required_text("path");
      if (path.empty()) c.fail("path", "must not be empty");
      m.current.files.push_back(field::resolve_forecast_path(base.string(), path));
      // The date of time units without one (ROMS/CROCO "second"), checked now.
      const std::string origin = c.optional_text("time_origin").value_or("");
      if (!origin.empty()) (void)parse_iso8601_utc(origin, c.where("time_origin"));
      m.current.file_time_origins.push_back(origin);
    } else if (name == "variable") {
      c.reject_unknown_attributes({"role", "name"});
      static const char* roles[] = {"u", "v", "lon", "lat", "x", "y", "depth", "time", "mask", "angle", "h", "zeta"};
      const std::string role = c.required_text("role");
      if (std::none_of(std::begin(roles), std::end(roles), [&](const char* k) { return role == k; })) {
        c.fail("role", "must be one of u v lon lat x y depth time mask angle h zeta");
      }
      m.current.variables.emplace_back(role, c.required_text("name"));
    } else {
      throw InputError(source + ": <" + name + ">: unknown element in <current> (known: file variable)");
    }
  }
  for (const pugi::xml_node& child : node.children()) {
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      throw InputError(r.where() + ": unexpected text inside (<current> takes <file> and <variable> elements only)");
    }
  }
  if (m.current.files.empty()) r.fail("model", "model 'netcdf' needs at least one <file path=\"...\"/>");
}

void read_current(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader r(node, source);
  m.current.model = r.required_text("model");
  if (m.current.model == "netcdf") {
    read_netcdf_current(node, source, m);
    return;
  }
  // Model and parameter names are checked here so that the message shows the
  // attribute and its value, as every other mission message does.
  const std::vector<std::string> models = analytic_model_names();
  if (std::find(models.begin(), models.end(), m.current.model) == models.end()) {
    std::string list;
    for (const std::string& name : models) list += " " + name;
    r.fail("model", "unknown current model (known:" + list + ")");
  }
  std::vector<std::string> known{"model"};
  for (const ModelParameterInfo& p : model_parameters(m.current.model)) known.push_back(p.name);
  r.reject_unknown_attributes(known);
  r.reject_content();  // an analytic model reads no <file> or <variable>
  m.current.source = r.where();
  m.current.parameters.clear();
  for (const pugi::xml_attribute& a : node.attributes()) {
    if (std::string(a.name()) == "model") continue;
    const auto value = io::parse_finite_number(a.value());
    if (!value) r.fail(a.name(), "'" + std::string(a.value()) + "' is not a finite number");
    m.current.parameters.emplace_back(a.name(), *value);
  }
  // Builds the analytic field once to check the model and its parameters now,
  // with this file's name in any message.
  (void)make_field(m.current);
}

// <scenarios objective="worst|expected"><current name="..." weight="..." model="..."/>...</scenarios>
void read_scenarios(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader r(node, source);
  r.reject_unknown_attributes({"objective"});
  ScenarioSet set;
  const std::string objective = r.optional_text("objective").value_or("worst");
  if (objective == "worst") {
    set.objective = ScenarioObjective::worst;
  } else if (objective == "expected") {
    set.objective = ScenarioObjective::expected;
  } else {
    r.fail("objective", "unknown objective (known: worst expected)");
  }
  double total_weight = 0.0;
  for (const pugi::xml_node& child : node.children()) {
    if (child.type() != pugi::node_element) continue;
    if (std::string(child.name()) != "current") {
      throw InputError(source + ": <" + std::string(child.name()) + ">: unknown element in <scenarios> (known: current)");
    }
    const XmlElementReader c(child, source);
    Scenario scenario;
    scenario.name = c.optional_text("name").value_or("scenario-" + std::to_string(set.scenarios.size() + 1));
    if (scenario.name.empty()) c.fail("name", "must not be empty");
    for (const Scenario& other : set.scenarios) {
      if (other.name == scenario.name) c.fail("name", "two scenarios have this name");
    }
    scenario.weight = c.number_or("weight", 1.0);
    if (!(scenario.weight > 0.0)) c.fail("weight", "must be > 0 (weights are normalised to sum 1)");
    total_weight += scenario.weight;
    // The model reader knows nothing of name and weight: it reads a copy without them.
    pugi::xml_document copy;
    pugi::xml_node current = copy.append_copy(child);
    current.remove_attribute("name");
    current.remove_attribute("weight");
    try {
      read_current(current, source, m);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (scenario '" + scenario.name + "')");
    }
    scenario.current = m.current;
    scenario.current.source = source + ": <scenarios> <current name=\"" + scenario.name + "\">";
    set.scenarios.push_back(std::move(scenario));
  }
  if (set.scenarios.size() < 2) {
    r.fail("objective", "<scenarios> needs two or more <current> elements, found " +
                            std::to_string(set.scenarios.size()) + " (one forecast: use <current> alone)");
  }
  for (Scenario& scenario : set.scenarios) scenario.weight /= total_weight;
  m.current = set.scenarios.front().current;
  m.scenarios = std::move(set);
}

void read_dive_profiles(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader r(node, source);
  r.reject_unknown_attributes(
      {"z_min", "z_max", "z_climb_to_max", "z_min_range", "n_climb_to_levels", "n_dive_to_levels"});
  r.reject_content();
  DiveProfileConfig c;
  c.z_min = r.number_or("z_min", c.z_min);
  c.z_max = r.number_or("z_max", c.z_max);
  c.z_climb_to_max = r.number_or("z_climb_to_max", c.z_climb_to_max);
  c.z_min_range = r.number_or("z_min_range", c.z_min_range);
  c.n_climb_to_levels = r.integer_or("n_climb_to_levels", c.n_climb_to_levels);
  c.n_dive_to_levels = r.integer_or("n_dive_to_levels", c.n_dive_to_levels);
  const std::string where = source + ": <dive_profiles>";
  (void)make_dive_profiles(c, where.c_str());
  m.dive_profiles = c;
}

// <vehicle>'s speed table by band (<band_speed> children): resolved here, at
// load time, to one speed per dive profile, so that the search, the bounds,
// the guidance model and the exports all see profile_speeds only.
void read_band_speeds(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader vehicle(node, source);
  struct Row {
    double climb_min, climb_max, dive_min, dive_max, speed;
  };
  std::vector<Row> rows;
  for (const pugi::xml_node& child : node.children()) {
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      std::string text = child.value();
      if (text.find_first_not_of(" \t\r\n") != std::string::npos) {
        if (text.size() > 40) text = text.substr(0, 40) + "...";
        throw InputError(vehicle.where() + ": unexpected text \"" + escape_invalid_utf8(text) +
                         "\" inside (<vehicle> takes <band_speed> elements only)");
      }
      continue;
    }
    if (child.type() != pugi::node_element) continue;
    if (std::string(child.name()) != "band_speed") {
      throw InputError(vehicle.where() + ": unexpected element <" + std::string(child.name()) +
                       "> inside (<vehicle> takes <band_speed> elements only)");
    }
    const XmlElementReader r(child, source);
    r.reject_unknown_attributes({"climb_to_min", "climb_to_max", "dive_to_min", "dive_to_max", "speed"});
    r.reject_content();
    constexpr double inf = std::numeric_limits<double>::infinity();
    Row row{r.number_or("climb_to_min", -inf), r.number_or("climb_to_max", inf), r.number_or("dive_to_min", -inf),
            r.number_or("dive_to_max", inf), r.required_number("speed")};
    if (!(row.speed > 0.0) || row.speed > max_vehicle_speed) {
      r.fail("speed", "must be > 0 and <= 1e6 (length units per time unit; m/s)");
    }
    if (row.climb_min > row.climb_max) r.fail("climb_to_max", "must be >= climb_to_min (m)");
    if (row.dive_min > row.dive_max) r.fail("dive_to_max", "must be >= dive_to_min (m)");
    rows.push_back(row);
  }
  if (rows.empty()) return;
  if (vehicle.optional_text("profile_speeds")) {
    vehicle.fail("profile_speeds", "give either profile_speeds or <band_speed> rows, not both");
  }
  if (!m.dive_profiles) {
    throw InputError(vehicle.where() + ": <band_speed> needs <dive_profiles> (without it the one band is the "
                     "field's depth range; give <vehicle speed> instead)");
  }
  // Each profile takes the first row whose ranges (inclusive, m) hold its band.
  for (const DiveProfile& p : make_dive_profiles(*m.dive_profiles)) {
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
      return p.climb_to >= r.climb_min && p.climb_to <= r.climb_max && p.dive_to >= r.dive_min && p.dive_to <= r.dive_max;
    });
    if (row == rows.end()) {
      std::ostringstream band;
      band << p.climb_to << "-" << p.dive_to;
      throw InputError(vehicle.where() + ": no <band_speed> row holds the dive profile " + band.str() +
                       " m (climb_to-dive_to); every profile of <dive_profiles> needs one");
    }
    m.vehicle.profile_speeds.push_back(row->speed);
  }
}

bool read_bool(const XmlElementReader& r, const char* attribute, bool fallback) {
  const auto text = r.optional_text(attribute);
  if (!text) return fallback;
  if (*text == "true") return true;
  if (*text == "false") return false;
  r.fail(attribute, "must be 'true' or 'false'");
}

// <guidance model="slocum|ideal" surface_interval= surface_time= waypoint_radius=
//  current_correction= surface_at_waypoints= initial_estimate="none|forecast" band_change_cost=/>
void read_guidance(const pugi::xml_node& node, const std::string& source, Mission& m) {
  const XmlElementReader r(node, source);
  r.reject_unknown_attributes({"model", "surface_interval", "surface_time", "waypoint_radius", "current_correction",
                               "surface_at_waypoints", "initial_estimate", "band_change_cost"});
  r.reject_content();
  GuidanceConfig g;
  const std::string model = r.optional_text("model").value_or("slocum");
  if (model == "slocum") {
    g.model = GuidanceModel::slocum;
  } else if (model == "ideal") {
    g.model = GuidanceModel::ideal;
  } else {
    r.fail("model", "unknown guidance model (known: slocum ideal)");
  }
  g.surface_interval = r.number_or("surface_interval", g.surface_interval);
  if (!(g.surface_interval > 0.0) || g.surface_interval > 1e9) {
    r.fail("surface_interval", "must be > 0 and <= 1e9 (time units; s)");
  }
  g.surface_time = r.number_or("surface_time", g.surface_time);
  if (!(g.surface_time >= 0.0) || g.surface_time > 1e9) r.fail("surface_time", "must be >= 0 and <= 1e9 (time units; s)");
  g.waypoint_radius = r.number_or("waypoint_radius", g.waypoint_radius);
  if (!(g.waypoint_radius > 0.0) || g.waypoint_radius > max_cartesian_coordinate) {
    r.fail("waypoint_radius", "must be > 0 (length units; m)");
  }
  g.current_correction = read_bool(r, "current_correction", g.current_correction);
  g.surface_at_waypoints = read_bool(r, "surface_at_waypoints", g.surface_at_waypoints);
  const std::string initial = r.optional_text("initial_estimate").value_or("none");
  if (initial != "none" && initial != "forecast") r.fail("initial_estimate", "must be 'none' or 'forecast'");
  g.initial_estimate_forecast = initial == "forecast";
  g.band_change_cost = r.number_or("band_change_cost", g.band_change_cost);
  if (!(g.band_change_cost >= 0.0) || g.band_change_cost > 1e9) {
    r.fail("band_change_cost", "must be >= 0 and <= 1e9 (time units; s)");
  }
  m.guidance = g;
}

// The search settles each grid vertex once and costs every edge out of it for
// every profile: this bound on (edge, profile) evaluations keeps a plan in
// minutes and is refused up front rather than run away.
void check_search_effort(const Mission& m, const XmlElementReader& grid) {
  const double vertices = (std::floor((m.region.x_max - m.region.x_min) / m.grid.spacing) + 1) *
                          (std::floor((m.region.y_max - m.region.y_min) / m.grid.spacing) + 1);
  int neighbours = 0;
  for (int dy = -m.grid.sectors; dy <= m.grid.sectors; ++dy) {
    for (int dx = -m.grid.sectors; dx <= m.grid.sectors; ++dx) {
      if ((dx != 0 || dy != 0) && std::gcd(dx, dy) == 1) ++neighbours;
    }
  }
  const double profiles = m.dive_profiles ? static_cast<double>(make_dive_profiles(*m.dive_profiles).size()) : 1.0;
  const double effort = vertices * neighbours * profiles;
  if (effort > max_search_effort) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the search could cost %.3g (edge, profile) travel times, more than the limit of 4e9: "
                  "coarsen the grid or use fewer dive-profile levels", effort);
    grid.fail("spacing", text);
  }
}

}  // namespace

Mission parse_mission(const std::string& xml, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed) {
    std::ostringstream msg;
    msg << source << ": malformed XML at byte " << parsed.offset << ": " << parsed.description();
    throw InputError(msg.str());
  }
  io::check_utf8_document(doc, source);
  const pugi::xml_node root = doc.document_element();
  if (std::string(root.name()) != "mission") {
    throw InputError(source + ": root element is <" + std::string(root.name()) + ">, expected <mission>");
  }
  for (const pugi::xml_node& child : root.children()) {
    if (child.type() != pugi::node_element) continue;
    static const char* known[] = {"region", "start", "goal", "grid", "vehicle", "dive_profiles",
                                  "current", "scenarios", "search", "integration", "guidance"};
    bool found = false;
    for (const char* k : known) found = found || std::string(child.name()) == k;
    if (!found) throw InputError(source + ": <" + std::string(child.name()) + ">: unknown element in <mission>");
  }

  Mission m;
  m.source = source;
  const XmlElementReader mission_reader(root, source);
  mission_reader.reject_unknown_attributes({"name"});
  for (const pugi::xml_node& child : root.children()) {
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      throw InputError(source + ": <mission>: unexpected text inside (<mission> holds elements only)");
    }
  }
  m.name = mission_reader.optional_text("name").value_or("mission");

  const pugi::xml_node region = required_child(root, "region", source);
  if (region.attribute("lon_min") || region.attribute("lat_min") || region.attribute("lon_max") ||
      region.attribute("lat_max")) {
    read_geodetic(root, region, source, m);
  } else {
    read_region(region, source, m);

    const XmlElementReader start(required_child(root, "start", source), source);
    start.reject_unknown_attributes({"x", "y", "time"});
    start.reject_content();
    m.start = read_point(start, m.region);
    const auto time_text = start.optional_text("time");
    if (time_text && !io::parse_finite_number(*time_text) && time_text->find('-') != std::string::npos &&
        (root.child("current") ? root.child("current") : root.child("scenarios").child("current"))
                .attribute("model")
                .value() == std::string("netcdf")) {
      m.time_origin_epoch = parse_iso8601_utc(*time_text, start.where("time"));
    } else {
      m.start_time = start.number_or("time", 0.0);
    }

    const XmlElementReader goal(required_child(root, "goal", source), source);
    goal.reject_unknown_attributes({"x", "y"});
    goal.reject_content();
    m.goal = read_point(goal, m.region);
    if (m.goal == m.start) goal.fail("x", "the goal equals the start");
  }

  const XmlElementReader grid(required_child(root, "grid", source), source);
  grid.reject_unknown_attributes({"sectors", "spacing"});
  grid.reject_content();
  m.grid.sectors = grid.integer_or("sectors", 3);
  if (m.grid.sectors < 1 || m.grid.sectors > 4) grid.fail("sectors", "must be 1, 2, 3 or 4");
  m.grid.spacing = grid.required_number("spacing");
  if (!(m.grid.spacing > 0.0)) grid.fail("spacing", "must be > 0 (length units)");
  const double vertices = (std::floor((m.region.x_max - m.region.x_min) / m.grid.spacing) + 1) *
                          (std::floor((m.region.y_max - m.region.y_min) / m.grid.spacing) + 1);
  if (vertices > max_grid_vertices) grid.fail("spacing", "gives more than 4e6 grid vertices");

  const XmlElementReader vehicle(required_child(root, "vehicle", source), source);
  vehicle.reject_unknown_attributes({"speed", "bottom_margin", "profile_speeds"});
  m.vehicle.speed = vehicle.required_number("speed");
  if (!(m.vehicle.speed > 0.0)) vehicle.fail("speed", "must be > 0 (length units per time unit; m/s)");
  if (m.vehicle.speed > max_vehicle_speed) vehicle.fail("speed", "must be <= 1e6 (length units per time unit; m/s)");
  m.vehicle.bottom_margin = vehicle.number_or("bottom_margin", 0.0);
  if (m.vehicle.bottom_margin < 0.0) vehicle.fail("bottom_margin", "must be >= 0 (m)");
  if (m.vehicle.bottom_margin > 11000.0) vehicle.fail("bottom_margin", "must be <= 11000 (m)");
  if (const auto speeds = vehicle.optional_text("profile_speeds")) {
    std::istringstream words(*speeds);
    std::string word;
    while (words >> word) {
      const auto v = io::parse_finite_number(word);
      if (!v || !(*v > 0.0) || *v > max_vehicle_speed) {
        vehicle.fail("profile_speeds", "'" + word + "' is not a speed > 0 and <= 1e6 (length units per time unit; m/s)");
      }
      m.vehicle.profile_speeds.push_back(*v);
    }
    if (m.vehicle.profile_speeds.empty()) vehicle.fail("profile_speeds", "needs one speed per dive profile");
  }

  if (root.child("dive_profiles")) read_dive_profiles(required_child(root, "dive_profiles", source), source, m);
  read_band_speeds(required_child(root, "vehicle", source), source, m);
  if (!m.vehicle.profile_speeds.empty()) {
    const std::size_t profiles = m.dive_profiles ? make_dive_profiles(*m.dive_profiles).size() : 1;
    if (m.vehicle.profile_speeds.size() != profiles) {
      vehicle.fail("profile_speeds", "gives " + std::to_string(m.vehicle.profile_speeds.size()) +
                                         " speeds for " + std::to_string(profiles) +
                                         " dive profiles (one per profile, in the order of `auvplan profiles`)");
    }
  }
  if (root.child("scenarios")) {
    if (root.child("current")) {
      throw InputError(source + ": <mission>: give either <current> or <scenarios>, not both");
    }
    read_scenarios(required_child(root, "scenarios", source), source, m);
  } else {
    read_current(required_child(root, "current", source), source, m);
  }
  const auto check_geodetic = [&](const CurrentConfig& current) {
    if (m.geodetic && current.model != "netcdf") {
      throw InputError(source + ": <current model=\"" + current.model +
                       "\">: a geodetic (lon/lat) mission needs model=\"netcdf\"; the analytic models are cartesian");
    }
  };
  if (m.scenarios) {
    for (const Scenario& scenario : m.scenarios->scenarios) check_geodetic(scenario.current);
  } else {
    check_geodetic(m.current);
  }

  if (root.child("search")) {
    const XmlElementReader search(required_child(root, "search", source), source);
    search.reject_unknown_attributes({"algorithm", "refine"});
    search.reject_content();
    const std::string algorithm = search.optional_text("algorithm").value_or("astar");
    if (algorithm == "astar") {
      m.search.algorithm = SearchAlgorithm::astar;
    } else if (algorithm == "dijkstra") {
      m.search.algorithm = SearchAlgorithm::dijkstra;
    } else {
      search.fail("algorithm", "must be 'astar' or 'dijkstra'");
    }
    const std::string refine = search.optional_text("refine").value_or("on");
    if (refine != "on" && refine != "off") search.fail("refine", "must be 'on' or 'off'");
    m.search.refine = refine == "on";
  }
  if (root.child("integration")) {
    const XmlElementReader integration(required_child(root, "integration", source), source);
    integration.reject_unknown_attributes({"max_step", "tolerance"});
    integration.reject_content();
    m.integration.max_step = integration.number_or("max_step", 0.0);
    if (m.integration.max_step < 0.0) integration.fail("max_step", "must be > 0 (length units), or 0 for the default");
    // A step far below the grid spacing makes every edge take thousands of steps.
    if (m.integration.max_step > 0.0 && m.integration.max_step < m.grid.spacing * min_step_fraction) {
      integration.fail("max_step", "must be >= spacing / 1000 (length units), or 0 for the default");
    }
    m.integration.tolerance = integration.number_or("tolerance", m.integration.tolerance);
    if (!(m.integration.tolerance >= 0.0) || !(m.integration.tolerance < 1e-2)) {
      integration.fail("tolerance", "must be in (0, 0.01) (relative error per step), or 0 for the default");
    }
    if (m.integration.tolerance > 0.0 && m.integration.tolerance < min_tolerance) {
      integration.fail("tolerance", "must be >= 1e-12 (below, rounding errors dominate and steps shrink without end)");
    }
  }
  if (root.child("guidance")) read_guidance(required_child(root, "guidance", source), source, m);
  check_search_effort(m, grid);
  return m;
}

Mission read_mission(const std::string& path) {
  const std::string source = path == "-" ? std::string("<stdin>") : path;
  return parse_mission(read_input_file(path, "mission file", max_text_input_bytes, true), source);
}

}  // namespace auvplan
