#include "io/route_formats.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include <netcdf.h>
#include <pugixml.hpp>

#include "auvplan/error.hpp"
#include "io/xml_attributes.hpp"

namespace auvplan::io {
namespace {

// The whole text as one finite number.
std::optional<double> number(const std::string& text) {
  return parse_finite_number(text);
}

std::size_t line_at(const std::string& text, std::ptrdiff_t offset) {
  std::size_t line = 1;
  for (std::ptrdiff_t i = 0; i < offset && i < static_cast<std::ptrdiff_t>(text.size()); ++i) {
    if (text[static_cast<std::size_t>(i)] == '\n') ++line;
  }
  return line;
}

void check_point(const std::string& where, GeoPoint p) {
  if (!(std::abs(p.lon) <= 180.0) || !(std::abs(p.lat) <= 90.0)) {
    std::ostringstream msg;
    msg.precision(10);
    msg << where << ": lon " << p.lon << " lat " << p.lat << " is not a position on the Earth";
    throw InputError(msg.str());
  }
}

pugi::xml_node load(pugi::xml_document& doc, const std::string& text, const std::string& path, const char* root_name) {
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    throw InputError(path + ": line " + std::to_string(line_at(text, parsed.offset)) + ": not a readable " +
                     root_name + " file: " + parsed.description());
  }
  return doc.document_element();
}

void finish(RouteWaypoints& route, const std::string& path, const char* what) {
  if (route.lonlat.size() < 2) throw InputError(path + ": " + what + " with fewer than two points (no leg)");
}

// Local names without a namespace prefix ("kml:coordinates" -> "coordinates").
std::string local(const char* name) {
  const char* colon = std::strrchr(name, ':');
  return colon ? colon + 1 : name;
}

pugi::xml_node find_local(pugi::xml_node from, const std::string& name) {
  return from.find_node([&](pugi::xml_node n) { return local(n.name()) == name; });
}

}  // namespace

std::optional<std::string> sniff_route_content(const std::string& text, std::string* root) {
  if (text.rfind("CDF\x01", 0) == 0 || text.rfind("CDF\x02", 0) == 0 || text.rfind("CDF\x05", 0) == 0 ||
      text.rfind("\x89HDF\r\n\x1a\n", 0) == 0) {
    return "netcdf";
  }
  std::size_t i = text.find_first_not_of(" \t\r\n");
  if (i == std::string::npos || text[i] != '<') return std::nullopt;
  // Skip the declaration, comments and processing instructions to the root.
  while (i != std::string::npos && i + 1 < text.size() && text[i] == '<' &&
         (text[i + 1] == '?' || text[i + 1] == '!')) {
    const std::size_t end = text.compare(i, 4, "<!--") == 0 ? text.find("-->", i) : text.find('>', i);
    if (end == std::string::npos) return "other_xml";
    i = text.find('<', end);
  }
  if (i == std::string::npos) return "other_xml";
  std::size_t j = i + 1;
  while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_' || text[j] == ':' ||
                             text[j] == '-' || text[j] == '.')) {
    ++j;
  }
  const std::string name = local(text.substr(i + 1, j - i - 1).c_str());
  if (root) *root = name;
  if (name == "gpx") return "gpx";
  if (name == "kml") return "kml";
  if (name == "auvplan_result") return "result_xml";
  return "other_xml";
}

RouteWaypoints parse_gpx_route(const std::string& text, const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_node root = load(doc, text, path, "GPX");
  // The export writes a <rte>; a track (<trk><trkseg><trkpt>) is read too.
  pugi::xml_node container = root.child("rte");
  const char* point = "rtept";
  if (!container) {
    container = root.child("trk").child("trkseg");
    point = "trkpt";
  }
  if (!container) throw InputError(path + ": GPX without a <rte> of <rtept> or a <trk><trkseg> of <trkpt>");
  RouteWaypoints route;
  route.format = "gpx";
  route.geodetic = true;
  for (const pugi::xml_node& p : container.children(point)) {
    const std::size_t line = line_at(text, p.offset_debug());
    const auto lat = number(p.attribute("lat").value());
    const auto lon = number(p.attribute("lon").value());
    if (!lat || !lon) {
      throw InputError(path + ": line " + std::to_string(line) + ": <" + point + "> needs numeric lat and lon");
    }
    check_point(path + ": line " + std::to_string(line), {*lon, *lat});
    route.lonlat.push_back({*lon, *lat});
    route.lines.push_back(line);
  }
  finish(route, path, "GPX route");
  return route;
}

RouteWaypoints parse_kml_route(const std::string& text, const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_node root = load(doc, text, path, "KML");
  const pugi::xml_node line = find_local(root, "LineString");
  const pugi::xml_node coordinates = line ? find_local(line, "coordinates") : pugi::xml_node();
  if (!coordinates) throw InputError(path + ": KML without a <LineString><coordinates> (the route line)");
  RouteWaypoints route;
  route.format = "kml";
  route.geodetic = true;
  const std::size_t first_line = line_at(text, coordinates.offset_debug());
  const std::string body = coordinates.text().get();
  std::istringstream in(body);
  std::string tuple;
  std::size_t line_no = first_line;
  std::size_t scanned = 0;
  while (in >> tuple) {
    // Line of this tuple: count the newlines before it in the element text.
    const std::size_t at = body.find(tuple, scanned);
    for (std::size_t k = scanned; k < at && k < body.size(); ++k) {
      if (body[k] == '\n') ++line_no;
    }
    scanned = at + tuple.size();
    const std::size_t c1 = tuple.find(',');
    const std::size_t c2 = c1 == std::string::npos ? std::string::npos : tuple.find(',', c1 + 1);
    const auto lon = number(tuple.substr(0, c1));
    const auto lat = c1 == std::string::npos ? std::nullopt : number(tuple.substr(c1 + 1, c2 - c1 - 1));
    if (!lon || !lat) {
      throw InputError(path + ": line " + std::to_string(line_no) + ": KML coordinate '" + tuple +
                       "': expected lon,lat[,alt]");
    }
    check_point(path + ": line " + std::to_string(line_no), {*lon, *lat});
    route.lonlat.push_back({*lon, *lat});
    route.lines.push_back(line_no);
  }
  finish(route, path, "KML route line");
  return route;
}

RouteWaypoints read_netcdf_route(const std::string& path) {
  int id = -1;
  int status = nc_open(path.c_str(), NC_NOWRITE, &id);
  if (status != NC_NOERR) throw InputError(path + ": not a readable NetCDF file (" + nc_strerror(status) + ")");
  struct Closer {
    int id;
    ~Closer() { nc_close(id); }
  } closer{id};
  const auto values = [&](const char* name, bool required) {
    std::vector<double> out;
    int var = -1;
    if (nc_inq_varid(id, name, &var) != NC_NOERR) {
      if (required) {
        throw InputError(path + ": NetCDF without a '" + name +
                         "' variable: expected the CF trajectory of `auvplan plan --export netcdf:...`");
      }
      return out;
    }
    int ndims = 0;
    nc_inq_varndims(id, var, &ndims);
    int dim = -1;
    std::size_t n = 0;
    if (ndims != 1 || nc_inq_vardimid(id, var, &dim) != NC_NOERR || nc_inq_dimlen(id, dim, &n) != NC_NOERR) {
      throw InputError(path + ": variable '" + name + "' is not one-dimensional (expected obs)");
    }
    out.resize(n);
    if (n > 0 && nc_get_var_double(id, var, out.data()) != NC_NOERR) {
      throw InputError(path + ": variable '" + name + "' cannot be read");
    }
    return out;
  };
  const std::vector<double> lon = values("lon", true);
  const std::vector<double> lat = values("lat", true);
  if (lon.size() != lat.size()) throw InputError(path + ": 'lon' and 'lat' differ in length");
  RouteWaypoints route;
  route.format = "netcdf";
  route.geodetic = true;
  for (std::size_t i = 0; i < lon.size(); ++i) {
    if (!std::isfinite(lon[i]) || !std::isfinite(lat[i])) {
      throw InputError(path + ": point " + std::to_string(i + 1) + " has no finite lon/lat");
    }
    check_point(path + ": point " + std::to_string(i + 1), {lon[i], lat[i]});
    route.lonlat.push_back({lon[i], lat[i]});
  }
  // Per point: the profile of the leg ending there (the first leg's at the start).
  const std::vector<double> profile = values("profile", false);
  const std::vector<double> top = values("depth_min", false);
  const std::vector<double> bottom = values("depth_max", false);
  if (profile.size() == lon.size()) {
    for (std::size_t i = 1; i < profile.size(); ++i) route.profiles.push_back(static_cast<int>(profile[i]));
  }
  if (top.size() == lon.size() && bottom.size() == lon.size()) {
    for (std::size_t i = 1; i < top.size(); ++i) route.depths.push_back({top[i], bottom[i]});
  }
  finish(route, path, "NetCDF trajectory");
  return route;
}

}  // namespace auvplan::io
