// Readers of the GPX, KML and CF-NetCDF trajectory exports (for `auvplan
// evaluate`), and the content sniffing that tells route files apart.
#pragma once

#include <optional>
#include <string>

#include "auvplan/export.hpp"

namespace auvplan::io {

/// "netcdf", "gpx", "kml", "result_xml", "other_xml" (an XML root that is no
/// route, named in `root`) or nullopt (text: CSV, GeoJSON or goto list) by the
/// file's first bytes.
[[nodiscard]] std::optional<std::string> sniff_route_content(const std::string& text, std::string* root = nullptr);

[[nodiscard]] RouteWaypoints parse_gpx_route(const std::string& text, const std::string& path);
[[nodiscard]] RouteWaypoints parse_kml_route(const std::string& text, const std::string& path);
/// Opens `path` with NetCDF-C (the CF trajectory of the netcdf export).
[[nodiscard]] RouteWaypoints read_netcdf_route(const std::string& path);

}  // namespace auvplan::io
