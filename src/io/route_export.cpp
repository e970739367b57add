// Route exports: KML, GeoJSON, GPX, CSV and a CF trajectory in NetCDF, and the
// dispatcher that writes every format through write_file_atomically
// (docs/exports.md). The Slocum files are in slocum_format.cpp.
#include <netcdf.h>
#include <netcdf_mem.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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
#include "auvplan/version.hpp"
#include "io/export_detail.hpp"

namespace auvplan {

namespace {

struct FormatName {
  ExportFormat format;
  const char* name;
};
constexpr FormatName format_names[] = {
    {ExportFormat::goto_list, "goto"}, {ExportFormat::yo, "yo"},   {ExportFormat::kml, "kml"},
    {ExportFormat::geojson, "geojson"}, {ExportFormat::gpx, "gpx"}, {ExportFormat::csv, "csv"},
    {ExportFormat::netcdf, "netcdf"}, {ExportFormat::mission, "mission"},
};

std::string format_list() {
  std::string list;
  for (const FormatName& f : format_names) list += (list.empty() ? "" : ", ") + std::string(f.name);
  return list;
}

std::optional<ExportFormat> find_format(const std::string& name) {
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const FormatName& f : format_names) {
    if (lower == f.name) return f.format;
  }
  if (lower == "goto_list") return ExportFormat::goto_list;
  return std::nullopt;
}

}  // namespace

ExportFormat parse_export_format(const std::string& name) {
  if (const auto f = find_format(name)) return *f;
  throw InputError("unknown export format '" + name + "' (one of " + format_list() + ")");
}

const char* to_string(ExportFormat format) noexcept {
  for (const FormatName& f : format_names) {
    if (f.format == format) return f.name;
  }
  return "?";
}

bool needs_geodetic(ExportFormat format) noexcept {
  return format != ExportFormat::csv && format != ExportFormat::geojson;
}

ExportRequest parse_export_request(const std::string& spec, const std::string& option) {
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size()) {
    throw InputError(option + " '" + spec + "': expected FORMAT:PATH (FORMAT one of " + format_list() + ")");
  }
  const std::string name = spec.substr(0, colon);
  const auto format = find_format(name);
  if (!format) {
    throw InputError(option + " '" + spec + "': unknown format '" + name + "' (one of " + format_list() + ")");
  }
  return {*format, spec.substr(colon + 1)};
}

namespace {

using io::format_number;
using io::OutputFile;

// The route's points (start, then every leg end) with their times and the legs
// on either side.
struct RoutePoint {
  Vec2 xy;
  GeoPoint lonlat;          // geodetic results only
  double time = 0.0;        // arrival (departure at the start)
  const Leg* in = nullptr;  // leg ending here (null at the start)
  const Leg* out = nullptr; // leg leaving here (null at the goal)
};

std::vector<RoutePoint> route_points(const PlanResult& r) {
  std::optional<LocalFrame> frame;
  if (r.geo) frame = r.geo->frame();
  std::vector<RoutePoint> points;
  points.reserve(r.legs.size() + 1);
  for (std::size_t i = 0; i <= r.legs.size(); ++i) {
    RoutePoint p;
    p.in = i > 0 ? &r.legs[i - 1] : nullptr;
    p.out = i < r.legs.size() ? &r.legs[i] : nullptr;
    p.xy = p.out ? p.out->from : p.in->to;
    p.time = p.in ? p.in->arrive : p.out->depart;
    if (frame) p.lonlat = frame->to_geo(p.xy);
    points.push_back(p);
  }
  return points;
}

std::string mission_of(const PlanResult& r, const ExportOptions& o) {
  if (!o.mission_name.empty()) return o.mission_name;
  return r.mission_name.empty() ? std::string("route") : r.mission_name;
}

std::string utc(const PlanResult& r, double t) { return format_iso8601_utc(r.geo->start_epoch + t, 0); }

std::string depths_text(const Leg& leg) {
  return "climb to " + format_number(leg.climb_to) + " m, dive to " + format_number(leg.dive_to) + " m (profile " +
         std::to_string(leg.profile) + ")";
}

std::string point_name(std::size_t i, std::size_t count) {
  std::string digits = std::to_string(i);
  const std::size_t width = std::to_string(count - 1).size();
  return "WP" + std::string(width > digits.size() ? width - digits.size() : 0, '0') + digits;
}

struct StringWriter final : pugi::xml_writer {
  std::string text;
  void write(const void* data, std::size_t size) override { text.append(static_cast<const char*>(data), size); }
};

std::string xml_text(const pugi::xml_document& doc) {
  StringWriter writer;
  doc.save(writer, "  ", pugi::format_default, pugi::encoding_utf8);
  return writer.text;
}

void text_child(pugi::xml_node parent, const char* name, const std::string& text) {
  parent.append_child(name).text().set(text.c_str());
}

std::string summary_text(const PlanResult& r) {
  double distance = 0.0;
  for (const Leg& leg : r.legs) distance += norm(leg.to - leg.from);
  char text[256];
  std::snprintf(text, sizeof text, "%zu legs, %.1f km, depart %s, arrive %s (%.2f h); written by auvplan %s",
                r.legs.size(), distance / 1000.0, utc(r, r.legs.front().depart).c_str(),
                utc(r, r.legs.back().arrive).c_str(), (r.legs.back().arrive - r.legs.front().depart) / 3600.0,
                version_string);
  return text;
}

// --- KML ---------------------------------------------------------------------

std::string kml(const PlanResult& r, const ExportOptions& o) {
  const std::vector<RoutePoint> points = route_points(r);
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version").set_value("1.0");
  decl.append_attribute("encoding").set_value("UTF-8");
  pugi::xml_node root = doc.append_child("kml");
  root.append_attribute("xmlns").set_value("http://www.opengis.net/kml/2.2");
  pugi::xml_node document = root.append_child("Document");
  text_child(document, "name", mission_of(r, o));
  text_child(document, "description", summary_text(r));

  pugi::xml_node route_style = document.append_child("Style");
  route_style.append_attribute("id").set_value("route");
  pugi::xml_node line_style = route_style.append_child("LineStyle");
  text_child(line_style, "color", "ff00a5ff");  // aabbggrr: orange
  text_child(line_style, "width", "3");
  pugi::xml_node point_style = document.append_child("Style");
  point_style.append_attribute("id").set_value("waypoint");
  pugi::xml_node icon_style = point_style.append_child("IconStyle");
  text_child(icon_style, "scale", "0.8");
  text_child(icon_style.append_child("Icon"), "href", "http://maps.google.com/mapfiles/kml/shapes/placemark_circle.png");

  pugi::xml_node line_mark = document.append_child("Placemark");
  text_child(line_mark, "name", "route");
  text_child(line_mark, "styleUrl", "#route");
  pugi::xml_node span = line_mark.append_child("TimeSpan");
  text_child(span, "begin", utc(r, points.front().time));
  text_child(span, "end", utc(r, points.back().time));
  pugi::xml_node line = line_mark.append_child("LineString");
  text_child(line, "tessellate", "1");
  text_child(line, "altitudeMode", "clampToGround");
  std::string coordinates = "\n";
  for (const RoutePoint& p : points) {
    coordinates += format_number(p.lonlat.lon) + "," + format_number(p.lonlat.lat) + ",0\n";
  }
  text_child(line, "coordinates", coordinates);

  pugi::xml_node folder = document.append_child("Folder");
  text_child(folder, "name", "waypoints");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RoutePoint& p = points[i];
    pugi::xml_node mark = folder.append_child("Placemark");
    std::string name = point_name(i, points.size());
    if (!p.in) name += " (start)";
    if (!p.out) name += " (goal)";
    text_child(mark, "name", name);
    text_child(mark.append_child("TimeStamp"), "when", utc(r, p.time));
    std::string description = (p.in ? "arrive " : "depart ") + utc(r, p.time) + " (" + format_number(p.time) + " s)";
    if (p.in) description += "\nfrom leg " + std::to_string(i - 1) + ": " + depths_text(*p.in);
    if (p.out) description += "\nnext leg " + std::to_string(i) + ": " + depths_text(*p.out);
    text_child(mark, "description", description);
    text_child(mark, "styleUrl", "#waypoint");
    pugi::xml_node data = mark.append_child("ExtendedData");
    const auto datum = [&](const char* key, const std::string& value) {
      pugi::xml_node d = data.append_child("Data");
      d.append_attribute("name").set_value(key);
      text_child(d, "value", value);
    };
    datum("index", std::to_string(i));
    datum("time_s", format_number(p.time));
    const Leg* leg = p.in ? p.in : p.out;  // the profile flown to get here (the first one at the start)
    datum("climb_to_m", format_number(leg->climb_to));
    datum("dive_to_m", format_number(leg->dive_to));
    datum("profile", std::to_string(leg->profile));
    text_child(mark.append_child("Point"), "coordinates",
               format_number(p.lonlat.lon) + "," + format_number(p.lonlat.lat) + ",0");
  }
  return xml_text(doc);
}

// --- GPX ---------------------------------------------------------------------

std::string gpx(const PlanResult& r, const ExportOptions& o) {
  const std::vector<RoutePoint> points = route_points(r);
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version").set_value("1.0");
  decl.append_attribute("encoding").set_value("UTF-8");
  pugi::xml_node root = doc.append_child("gpx");
  root.append_attribute("version").set_value("1.1");
  root.append_attribute("creator").set_value((std::string("auvplan ") + version_string).c_str());
  root.append_attribute("xmlns").set_value("http://www.topografix.com/GPX/1/1");
  root.append_attribute("xmlns:xsi").set_value("http://www.w3.org/2001/XMLSchema-instance");
  root.append_attribute("xsi:schemaLocation")
      .set_value("http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd");
  pugi::xml_node metadata = root.append_child("metadata");
  text_child(metadata, "name", mission_of(r, o));
  text_child(metadata, "desc", summary_text(r));
  text_child(metadata, "time", utc(r, points.front().time));

  pugi::xml_node rte = root.append_child("rte");
  text_child(rte, "name", mission_of(r, o));
  text_child(rte, "desc", summary_text(r));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RoutePoint& p = points[i];
    pugi::xml_node pt = rte.append_child("rtept");
    pt.append_attribute("lat").set_value(format_number(p.lonlat.lat).c_str());
    pt.append_attribute("lon").set_value(format_number(p.lonlat.lon).c_str());
    text_child(pt, "time", utc(r, p.time));  // wptType order: time before name
    text_child(pt, "name", point_name(i, points.size()));
    std::string desc = p.in ? "arrive " + utc(r, p.time) + "; " + depths_text(*p.in) : "start " + utc(r, p.time);
    if (p.out) desc += "; next: " + depths_text(*p.out);
    text_child(pt, "desc", desc);
  }
  return xml_text(doc);
}

// --- GeoJSON -------------------------------------------------------------------

nlohmann::ordered_json leg_profile(const Leg* leg) {
  if (!leg) return nullptr;
  return {{"profile", leg->profile}, {"climb_to", leg->climb_to}, {"dive_to", leg->dive_to}};
}

std::string geojson(const PlanResult& r, const ExportOptions& o) {
  const std::vector<RoutePoint> points = route_points(r);
  const bool geo = r.geo.has_value();
  const auto position = [&](const RoutePoint& p) {
    return geo ? nlohmann::ordered_json::array({p.lonlat.lon, p.lonlat.lat}) : nlohmann::ordered_json::array({p.xy.x, p.xy.y});
  };
  nlohmann::ordered_json coordinates = nlohmann::ordered_json::array();
  nlohmann::ordered_json seconds = nlohmann::ordered_json::array();
  nlohmann::ordered_json times = nlohmann::ordered_json::array();
  for (const RoutePoint& p : points) {
    coordinates.push_back(position(p));
    seconds.push_back(p.time);
    if (geo) times.push_back(utc(r, p.time));
  }
  nlohmann::ordered_json profiles = nlohmann::ordered_json::array();
  nlohmann::ordered_json climb = nlohmann::ordered_json::array();
  nlohmann::ordered_json dive = nlohmann::ordered_json::array();
  for (const Leg& leg : r.legs) {
    profiles.push_back(leg.profile);
    climb.push_back(leg.climb_to);
    dive.push_back(leg.dive_to);
  }
  nlohmann::ordered_json line_props = {{"name", mission_of(r, o)},
                               {"kind", "route"},
                               {"profiles", profiles},
                               {"climb_to", climb},
                               {"dive_to", dive},
                               {"source", std::string("auvplan ") + version_string}};
  if (geo) {
    line_props["times"] = times;
    line_props["seconds"] = seconds;
    line_props["start_utc"] = format_iso8601_utc(r.geo->start_epoch, 3);
    line_props["frame_origin"] = {r.geo->origin.lon, r.geo->origin.lat};
  } else {
    line_props["t"] = seconds;  // mission time units
  }
  const std::string local_note =
      "coordinates are x/y of the mission's local cartesian frame (mission length units), not WGS84 lon/lat; "
      "times are mission time units";
  if (!geo) {
    line_props["frame"] = "local";
    line_props["crs"] = local_note;
  }
  nlohmann::ordered_json features = nlohmann::ordered_json::array();
  features.push_back({{"type", "Feature"},
                      {"geometry", {{"type", "LineString"}, {"coordinates", coordinates}}},
                      {"properties", line_props}});
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RoutePoint& p = points[i];
    nlohmann::ordered_json props = {{"kind", "waypoint"},
                            {"index", i},
                            {"name", point_name(i, points.size())},
                            {"profile_in", leg_profile(p.in)},
                            {"profile_out", leg_profile(p.out)}};
    const Leg* leg = p.in ? p.in : p.out;
    props["profile"] = leg->profile;
    props["climb_to"] = leg->climb_to;
    props["dive_to"] = leg->dive_to;
    if (geo) {
      props["arrival"] = utc(r, p.time);
      props["arrival_s"] = p.time;
    } else {
      props["arrival_t"] = p.time;
      props["frame"] = "local";
    }
    features.push_back(
        {{"type", "Feature"}, {"geometry", {{"type", "Point"}, {"coordinates", position(p)}}}, {"properties", props}});
  }
  nlohmann::ordered_json j = {{"type", "FeatureCollection"}, {"features", features}};
  if (!geo) {
    // RFC 7946 has no "crs"; the 2008 member tells older readers the same as the properties.
    j["crs"] = {{"type", "name"}, {"properties", {{"name", "auvplan:local-frame"}, {"note", local_note}}}};
  }
  return j.dump(2) + "\n";
}

// --- CSV -------------------------------------------------------------------------

std::string csv(const PlanResult& r) {
  const bool geo = r.geo.has_value();
  std::optional<LocalFrame> frame;
  if (geo) frame = r.geo->frame();
  std::ostringstream s;
  if (geo) {
    s << "leg,from_lon,from_lat,to_lon,to_lat,depart_s,arrive_s,depart_utc,arrive_utc,profile,climb_to_m,dive_to_m,"
         "heading_deg,ground_speed_m_s,length_m\n";
  } else {
    s << "leg,from_x,from_y,to_x,to_y,depart,arrive,profile,climb_to_m,dive_to_m,heading_deg,ground_speed,length\n";
  }
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& leg = r.legs[i];
    s << i << ",";
    if (geo) {
      const GeoPoint a = frame->to_geo(leg.from);
      const GeoPoint b = frame->to_geo(leg.to);
      s << format_number(a.lon) << "," << format_number(a.lat) << "," << format_number(b.lon) << ","
        << format_number(b.lat) << "," << format_number(leg.depart) << "," << format_number(leg.arrive) << ","
        << utc(r, leg.depart) << "," << utc(r, leg.arrive) << ",";
    } else {
      s << format_number(leg.from.x) << "," << format_number(leg.from.y) << "," << format_number(leg.to.x) << ","
        << format_number(leg.to.y) << "," << format_number(leg.depart) << "," << format_number(leg.arrive) << ",";
    }
    s << leg.profile << "," << format_number(leg.climb_to) << "," << format_number(leg.dive_to) << ","
      << format_number(leg.heading_deg) << "," << format_number(leg.ground_speed) << "," << format_number(leg.length)
      << "\n";
  }
  return s.str();
}

// --- NetCDF (CF-1.8 trajectory) -----------------------------------------------

class NcFile {
 public:
  explicit NcFile(const std::string& path) : path_(path) {
    check(nc_create_mem(path.c_str(), NC_CLOBBER, 16384, &id_), "create");
  }
  ~NcFile() {
    if (open_) nc_abort(id_);
  }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  void check(int status, const char* what) const {
    if (status != NC_NOERR) {
      throw Error(ErrorCode::output_failed, path_ + ": NetCDF " + what + " failed: " + nc_strerror(status));
    }
  }
  [[nodiscard]] int id() const noexcept { return id_; }
  int dim(const char* name, std::size_t length) {
    int d = 0;
    check(nc_def_dim(id_, name, length, &d), "dimension");
    return d;
  }
  int var(const char* name, nc_type type, int dimension) {
    int v = 0;
    check(nc_def_var(id_, name, type, 1, &dimension, &v), "variable");
    return v;
  }
  void text(int var, const char* name, const std::string& value) {
    check(nc_put_att_text(id_, var, name, value.size(), value.c_str()), "attribute");
  }
  void number(int var, const char* name, double value) {
    check(nc_put_att_double(id_, var, name, NC_DOUBLE, 1, &value), "attribute");
  }
  void integer(int var, const char* name, int value) {
    check(nc_put_att_int(id_, var, name, NC_INT, 1, &value), "attribute");
  }
  std::string close() {
    NC_memio memory{};
    open_ = false;
    check(nc_close_memio(id_, &memory), "close");
    std::string bytes(static_cast<const char*>(memory.memory), memory.size);
    std::free(memory.memory);
    return bytes;
  }

 private:
  std::string path_;
  int id_ = -1;
  bool open_ = true;
};

std::string netcdf(const PlanResult& r, const ExportOptions& o, const std::string& path) {
  const std::vector<RoutePoint> points = route_points(r);
  const std::size_t n = points.size();
  std::vector<double> time(n), lat(n), lon(n), depth_min(n), depth_max(n);
  std::vector<int> profile(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RoutePoint& p = points[i];
    const Leg* leg = p.in ? p.in : p.out;  // the band of the leg ending here (the first leg's at the start)
    time[i] = p.time;
    lat[i] = p.lonlat.lat;
    lon[i] = p.lonlat.lon;
    depth_min[i] = leg->climb_to;
    depth_max[i] = leg->dive_to;
    profile[i] = leg->profile;
  }
  const std::string id = mission_of(r, o);
  const std::string start_iso =
      format_iso8601_utc(r.geo->start_epoch, r.geo->start_epoch == std::floor(r.geo->start_epoch) ? 0 : 3);

  NcFile nc(path);
  const int obs = nc.dim("obs", n);
  const int strlen_dim = nc.dim("name_strlen", id.size());
  const int traj = nc.var("trajectory", NC_CHAR, strlen_dim);
  nc.text(traj, "cf_role", "trajectory_id");
  nc.text(traj, "long_name", "route identifier (mission name)");
  const int t = nc.var("time", NC_DOUBLE, obs);
  nc.text(t, "standard_name", "time");
  nc.text(t, "long_name", "planned time at the route point (departure at the start, arrival elsewhere)");
  nc.text(t, "units", "seconds since " + start_iso);
  nc.text(t, "calendar", "standard");
  nc.text(t, "axis", "T");
  const int la = nc.var("lat", NC_DOUBLE, obs);
  nc.text(la, "standard_name", "latitude");
  nc.text(la, "long_name", "latitude of the route point");
  nc.text(la, "units", "degrees_north");
  const int lo = nc.var("lon", NC_DOUBLE, obs);
  nc.text(lo, "standard_name", "longitude");
  nc.text(lo, "long_name", "longitude of the route point");
  nc.text(lo, "units", "degrees_east");
  const int dmin = nc.var("depth_min", NC_DOUBLE, obs);
  nc.text(dmin, "long_name", "climb-to depth of the yo-yo on the leg ending at the point (the first leg's at the start)");
  nc.text(dmin, "units", "m");
  nc.text(dmin, "positive", "down");
  nc.text(dmin, "coordinates", "time lat lon");
  const int dmax = nc.var("depth_max", NC_DOUBLE, obs);
  nc.text(dmax, "long_name", "dive-to depth of the yo-yo on the leg ending at the point (the first leg's at the start)");
  nc.text(dmax, "units", "m");
  nc.text(dmax, "positive", "down");
  nc.text(dmax, "coordinates", "time lat lon");
  const int prof = nc.var("profile", NC_INT, obs);
  nc.text(prof, "long_name", "dive profile index of the leg ending at the point (the first leg's at the start)");
  nc.integer(prof, "_FillValue", -1);
  nc.text(prof, "coordinates", "time lat lon");

  nc.text(NC_GLOBAL, "Conventions", "CF-1.8");
  nc.text(NC_GLOBAL, "featureType", "trajectory");
  nc.text(NC_GLOBAL, "title", "auvplan planned glider route: " + id);
  nc.text(NC_GLOBAL, "source", std::string("auvplan ") + version_string);
  nc.text(NC_GLOBAL, "history", "written by auvplan " + std::string(version_string));
  nc.text(NC_GLOBAL, "comment", summary_text(r));
  nc.text(NC_GLOBAL, "mission", id);
  nc.text(NC_GLOBAL, "start_utc", format_iso8601_utc(r.geo->start_epoch, 3));
  nc.number(NC_GLOBAL, "frame_origin_lon", r.geo->origin.lon);
  nc.number(NC_GLOBAL, "frame_origin_lat", r.geo->origin.lat);
  nc.text(NC_GLOBAL, "time_coverage_start", utc(r, time.front()));
  nc.text(NC_GLOBAL, "time_coverage_end", utc(r, time.back()));
  nc.number(NC_GLOBAL, "geospatial_lat_min", *std::min_element(lat.begin(), lat.end()));
  nc.number(NC_GLOBAL, "geospatial_lat_max", *std::max_element(lat.begin(), lat.end()));
  nc.number(NC_GLOBAL, "geospatial_lon_min", *std::min_element(lon.begin(), lon.end()));
  nc.number(NC_GLOBAL, "geospatial_lon_max", *std::max_element(lon.begin(), lon.end()));
  nc.check(nc_enddef(nc.id()), "enddef");

  nc.check(nc_put_var_text(nc.id(), traj, id.c_str()), "write trajectory");
  nc.check(nc_put_var_double(nc.id(), t, time.data()), "write time");
  nc.check(nc_put_var_double(nc.id(), la, lat.data()), "write lat");
  nc.check(nc_put_var_double(nc.id(), lo, lon.data()), "write lon");
  nc.check(nc_put_var_double(nc.id(), dmin, depth_min.data()), "write depth_min");
  nc.check(nc_put_var_double(nc.id(), dmax, depth_max.data()), "write depth_max");
  nc.check(nc_put_var_int(nc.id(), prof, profile.data()), "write profile");
  return nc.close();
}

// --- checks and writing ---------------------------------------------------------

void check_result(const PlanResult& r, ExportFormat format) {
  const std::string name = to_string(format);
  if (r.legs.empty()) {
    throw InputError("format " + name + ": nothing to export, the result has no route (status " +
                     to_string(r.status) + ")");
  }
  if (needs_geodetic(format) && !r.geo) throw InputError("format " + name + " needs a geodetic mission (lon/lat)");
  if (r.geo && !(std::isfinite(r.geo->start_epoch) && std::isfinite(r.geo->origin.lon) &&
                 std::isfinite(r.geo->origin.lat))) {
    throw InputError("format " + name + ": the result's geo reference is not finite");
  }
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& l = r.legs[i];
    const double values[] = {l.from.x, l.from.y, l.to.x, l.to.y, l.depart, l.arrive, l.climb_to, l.dive_to};
    for (double v : values) {
      if (!std::isfinite(v)) {
        throw InputError("format " + name + ": leg " + std::to_string(i) + " has a value that is not finite");
      }
    }
  }
}

}  // namespace

namespace {

bool is_folder_export(ExportFormat format, const std::string& path) {
  if (format != ExportFormat::goto_list && format != ExportFormat::yo) return false;
  std::error_code ec;
  return !path.empty() && (path.back() == '/' || std::filesystem::is_directory(path, ec));
}

}  // namespace

void add_export(OutputTransaction& out, const PlanResult& result, ExportFormat format, const std::string& path,
                const ExportOptions& options, std::vector<std::string>* warnings) {
  io::check_export_options(options);
  check_result(result, format);
  if (path.empty()) throw InputError(std::string("format ") + to_string(format) + ": the output path is empty");
  std::vector<std::string> notes;
  std::vector<OutputFile> files;
  switch (format) {
    case ExportFormat::goto_list: files = io::goto_list_files(result, path, options, notes); break;
    case ExportFormat::yo: files = io::yo_files(result, path, options, notes); break;
    case ExportFormat::kml: files.push_back({path, kml(result, options)}); break;
    case ExportFormat::geojson: files.push_back({path, geojson(result, options)}); break;
    case ExportFormat::gpx: files.push_back({path, gpx(result, options)}); break;
    case ExportFormat::csv: files.push_back({path, csv(result)}); break;
    case ExportFormat::netcdf: files.push_back({path, netcdf(result, options, path)}); break;
    case ExportFormat::mission: files = io::mission_files(result, path, options, notes); break;
  }
  if (format == ExportFormat::mission) {
    // Always a folder; earlier missions' files of the three families go.
    const std::string folder = path.back() == '/' ? path : path + "/";
    out.add_folder(folder);
    std::vector<std::string> keep;
    for (const OutputFile& f : files) keep.push_back(f.path);
    const std::pair<const char*, const char*> families[] = {{"goto_l", ".ma"}, {"yo", ".ma"}, {"band", ".mi"}};
    for (const auto& [prefix, extension] : families) {
      for (std::string& stale : stale_numbered_files(folder, prefix, extension, keep)) {
        out.remove_after_commit(std::move(stale));
      }
    }
  } else if (is_folder_export(format, path)) {
    const bool go = format == ExportFormat::goto_list;
    const io::NumberedNames names = io::numbered_names(path, go ? "goto_l" : "yo",
                                                       go ? options.first_goto_number : options.first_yo_number,
                                                       to_string(format));
    out.add_folder(names.folder);
    std::vector<std::string> keep;
    for (const OutputFile& f : files) keep.push_back(f.path);
    for (std::string& stale : stale_numbered_files(names.folder, names.prefix, names.extension, keep)) {
      out.remove_after_commit(std::move(stale));
    }
  }
  for (OutputFile& f : files) out.add(std::move(f.path), std::move(f.content));
  if (warnings) warnings->insert(warnings->end(), notes.begin(), notes.end());
}

std::string render_export(const PlanResult& result, ExportFormat format, const ExportOptions& options) {
  io::check_export_options(options);
  check_result(result, format);
  switch (format) {
    case ExportFormat::kml: return kml(result, options);
    case ExportFormat::geojson: return geojson(result, options);
    case ExportFormat::gpx: return gpx(result, options);
    case ExportFormat::csv: return csv(result);
    default: break;
  }
  throw InputError(std::string("format ") + to_string(format) + ": not a one-file text export (kml geojson gpx csv)");
}

void check_export_destination(ExportFormat format, const std::string& path, const ExportOptions& options) {
  if (path.empty()) throw InputError(std::string("format ") + to_string(format) + ": the output path is empty");
  if (format == ExportFormat::mission) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec)) {
      throw InputError("format mission: '" + path + "' is a file; give a folder (it may not exist yet)");
    }
    if (std::filesystem::is_directory(path, ec)) check_output_folder(path);
    return;
  }
  if (format == ExportFormat::goto_list || format == ExportFormat::yo) {
    const bool go = format == ExportFormat::goto_list;
    const io::NumberedNames names = io::numbered_names(path, go ? "goto_l" : "yo",
                                                       go ? options.first_goto_number : options.first_yo_number,
                                                       to_string(format));
    if (is_folder_export(format, path)) {
      check_output_folder(names.folder);
    } else {
      check_output_file(names.path(0));
    }
    return;
  }
  check_output_file(path);
}

std::vector<std::string> export_route(const PlanResult& result, ExportFormat format, const std::string& path,
                                      const ExportOptions& options, std::vector<std::string>* warnings) {
  // All or nothing: a failed export leaves none of its files behind.
  OutputTransaction out;
  std::vector<std::string> notes;
  add_export(out, result, format, path, options, &notes);
  std::vector<std::string> written = out.commit();
  if (warnings) warnings->insert(warnings->end(), notes.begin(), notes.end());
  return written;
}

}  // namespace auvplan
