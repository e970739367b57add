// Export formats by file name, for "--export route.kml" without FORMAT:.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "auvplan/error.hpp"
#include "auvplan/export.hpp"

namespace auvplan {

std::optional<ExportFormat> export_format_for_path(const std::string& path) {
  const std::filesystem::path p(path);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string stem = p.stem().string();
  if (ext == ".kml") return ExportFormat::kml;
  if (ext == ".gpx") return ExportFormat::gpx;
  if (ext == ".geojson" || ext == ".json") return ExportFormat::geojson;
  if (ext == ".csv") return ExportFormat::csv;
  if (ext == ".nc") return ExportFormat::netcdf;
  if (ext == ".ma" && stem.rfind("goto_l", 0) == 0) return ExportFormat::goto_list;
  if (ext == ".ma" && stem.rfind("yo", 0) == 0) return ExportFormat::yo;
  return std::nullopt;
}

ExportRequest parse_export_spec(const std::string& spec, const std::string& option) {
  const auto colon = spec.find(':');
  if (colon != std::string::npos) {
    try {
      (void)parse_export_format(spec.substr(0, colon));
      return parse_export_request(spec, option);
    } catch (const InputError&) {
      // Not a format name: maybe a path with a colon; fall through to its extension.
    }
  }
  if (const auto format = export_format_for_path(spec)) return ExportRequest{*format, spec};
  throw InputError(option + " '" + spec +
                   "': give FORMAT:PATH or a file name whose extension names the format "
                   "(.kml .gpx .geojson .json .csv .nc, goto_lNN.ma, yoNN.ma); formats: goto yo kml geojson gpx csv "
                   "netcdf mission (auvplan --formats)");
}

std::vector<std::pair<std::string, std::string>> export_format_descriptions() {
  return {
      {"goto", "Slocum goto_list mission files goto_lNN.ma (geodetic; a folder or a first file name)"},
      {"yo", "Slocum yo mission files yoNN.ma, one per dive profile (geodetic)"},
      {"mission", "Slocum missions bandNN.mi, one per band segment, with their goto_lNN.ma and yoNN.ma (geodetic; a folder)"},
      {"kml", "KML for Google Earth: the route line and a placemark per waypoint (geodetic; .kml)"},
      {"geojson", "GeoJSON LineString and waypoint points (.geojson, .json)"},
      {"gpx", "GPX 1.1 route <rte> of <rtept> (geodetic; .gpx)"},
      {"csv", "one row per leg: positions, times, profile, depths (.csv)"},
      {"netcdf", "CF-1.8 trajectory (time, lat, lon, depth range, profile) in NetCDF (geodetic; .nc)"},
  };
}

}  // namespace auvplan
