// Route exports for glider pilots (Slocum goto_list and yo mission files, KML,
// GeoJSON, GPX, CSV, a CF trajectory in NetCDF) and the route readers of
// `auvplan evaluate`. Formats, file names and rules: docs/exports.md.
#pragma once

#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "auvplan/geo.hpp"
#include "auvplan/geometry.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/profiles.hpp"
#include "auvplan/safe_io.hpp"

namespace auvplan {

enum class ExportFormat { goto_list, yo, kml, geojson, gpx, csv, netcdf, mission };

/// "goto", "yo", "kml", "geojson", "gpx", "csv", "netcdf" or "mission". Throws InputError.
[[nodiscard]] ExportFormat parse_export_format(const std::string& name);
/// The name parse_export_format accepts ("goto" for goto_list).
[[nodiscard]] const char* to_string(ExportFormat format) noexcept;
/// True for every format but csv and geojson: those need lon/lat (a result with `geo`).
[[nodiscard]] bool needs_geodetic(ExportFormat format) noexcept;

struct ExportOptions {
  // goto_list
  int max_waypoints = 8;                // most waypoints per goto_list file; more: several files and a warning
  // list_when_wpt_dist(m): a waypoint counts as reached this close. 100 m, not
  // Slocum's 10 m: a glider navigating by dead reckoning with a lagged current
  // estimate misses a 10 m circle and turns back for it (docs/guidance.md).
  double list_when_wpt_dist_m = 100.0;
  int num_legs_to_run = -2;             // -2: traverse the list once; -1: loop forever; N >= 1: N waypoints
  int initial_wpt = -2;                 // -2: closest; -1: one after the last reached; 0..N-1: that one
  double merge_tolerance_deg = 0.5;     // legs whose bearings differ by at most this merge into one waypoint
  double merge_max_offset_m = 100.0;    // ... if no dropped point is further than this from the merged leg
  int first_goto_number = 10;           // goto_l10.ma, goto_l11.ma, ... (path a folder; 0..99)
  // yo
  int first_yo_number = 10;             // yo10.ma, yo11.ma, ... (path a folder; 0..99)
  double yo_min_climb_depth_m = 3.0;    // c_target_depth is at least this (a glider cannot inflect at 0 m)
  double yo_dive_altitude_m = 5.0;      // d_target_altitude(m): inflect this far above the bottom; < 0: off
  double yo_pitch_deg = 26.0;           // d_pitch_value / c_pitch_value (servo on pitch), degrees
  double yo_bpump_cc = 1000.0;          // |d_bpump_value| = c_bpump_value (cc, the glider clips it)
  // mission (.mi): from the mission's <guidance> where it has one
  double mi_surface_interval_s = 10800.0;  // surface behaviour every when_secs (s), > 0
  bool mi_surface_at_waypoints = true;     // surface behaviour at every waypoint hit
  bool mi_current_correction = true;       // u_use_current_correction
  double mi_overdepth_margin_m = 20.0;     // abend overdepth: the band's dive-to plus this (m), >= 0
  // all
  std::string mission_name;             // empty: the result's mission name
  // goto: the guided arrival at each leg's end (time units, as the result's
  // times), written beside the planned one; empty: none (docs/guidance.md)
  std::vector<double> guided_arrivals;
  std::string guided_model;             // its model's name, e.g. "slocum"
};

/// One "--export FORMAT:PATH" of the command line.
struct ExportRequest {
  ExportFormat format = ExportFormat::csv;
  std::string path;
};
/// Parses "FORMAT:PATH" (split at the first ':'). Throws InputError naming `option`.
[[nodiscard]] ExportRequest parse_export_request(const std::string& spec, const std::string& option = "--export");
/// The format a file name implies: .kml, .gpx, .geojson/.json, .csv, .nc, and
/// goto_lNN.ma / yoNN.ma (a folder or other names: nullopt).
[[nodiscard]] std::optional<ExportFormat> export_format_for_path(const std::string& path);
/// "FORMAT:PATH", or a PATH whose extension names the format ("route.kml").
/// Throws InputError naming `option` when neither applies.
[[nodiscard]] ExportRequest parse_export_spec(const std::string& spec, const std::string& option = "--export");
/// Every export format with a one-line description (for `auvplan --formats`).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> export_format_descriptions();

/// Writes the route of `result` in `format` to `path` and returns the files
/// written, in order. goto and yo take a folder or a first file name (see
/// docs/exports.md) and may write several files; the others write `path`.
/// Warnings (a route split into several goto files, a climb depth raised) are
/// appended to `warnings` when given; the CLI prints them on stderr.
/// Throws InputError (no route, a geodetic-only format for a cartesian result,
/// bad options) before writing anything, and Error(output_failed) when a file
/// cannot be written; the files this call already wrote are then removed.
std::vector<std::string> export_route(const PlanResult& result, ExportFormat format, const std::string& path,
                                      const ExportOptions& options = {},
                                      std::vector<std::string>* warnings = nullptr);

/// Renders the export like export_route but only adds its files to `out`, which
/// writes them with the run's other outputs, all or nothing. A goto or yo export
/// into a folder also creates the folder when missing and removes the files of its
/// family (goto_lNN.ma, yoNN.ma) that an earlier auvplan export left there.
void add_export(OutputTransaction& out, const PlanResult& result, ExportFormat format, const std::string& path,
                const ExportOptions& options = {}, std::vector<std::string>* warnings = nullptr);

/// The text one-file export `format` (kml, geojson, gpx, csv) writes for the
/// route, without writing it. Throws InputError as add_export, and for the
/// other formats.
[[nodiscard]] std::string render_export(const PlanResult& result, ExportFormat format,
                                        const ExportOptions& options = {});

/// Checks before planning that an export's destination can be written: the
/// folder of a file, or a goto/yo folder (which may be created). Throws
/// InputError for a malformed path and Error(output_failed) otherwise.
void check_export_destination(ExportFormat format, const std::string& path, const ExportOptions& options = {});

// Slocum coordinates: [-]DDDMM.MMMM, degrees * 100 + minutes, sign for S and W.

/// 73°53.7601'W -> "-7353.7601". Minutes get 4 decimals, rounded half away from
/// zero, and never print as 60 (59.99999' carries into the degrees).
[[nodiscard]] std::string format_slocum_coordinate(double degrees);
/// "-7353.7601" -> -73.89600166...; nullopt when the text is not a number or its
/// minutes are 60 or more.
[[nodiscard]] std::optional<double> parse_slocum_coordinate(const std::string& text);

/// One waypoint of a goto_list: the end of a run of merged legs.
struct GotoWaypoint {
  GeoPoint position;       // degrees
  Vec2 frame_position;     // frame metres
  int first_leg = 0;       // legs first_leg..last_leg (0-based) lead from the previous waypoint to this one
  int last_leg = 0;
  double depart = 0.0;     // s since the result's time 0, at the previous waypoint
  double arrive = 0.0;     // s since the result's time 0
  int profile = -1;        // profile index of those legs
  DiveProfile depths;      // their climb_to / dive_to (m)
};
/// The goto_list waypoints of a geodetic route, the start excluded: consecutive
/// legs merge while they fly the same dive profile, their bearings stay within
/// merge_tolerance_deg of the first one's and every dropped point lies within
/// merge_max_offset_m of the merged leg. Throws InputError for a cartesian result.
[[nodiscard]] std::vector<GotoWaypoint> goto_waypoints(const PlanResult& result, const ExportOptions& options = {});

/// A route read back from a file, for `auvplan evaluate`.
struct RouteWaypoints {
  bool geodetic = false;
  std::vector<GeoPoint> lonlat;      // geodetic: the route's points, start first (degrees)
  std::vector<Vec2> xy;              // cartesian: the route's points (mission length units)
  std::vector<int> profiles;         // per leg (points - 1) when the file has them, else empty
  std::vector<DiveProfile> depths;   // per leg climb_to / dive_to when the file has them, else empty
  bool includes_start = true;        // false: a goto_list without the "# auvplan start:" line; points are targets
  std::string format;                // "result_xml", "geojson", "csv", "goto_list", "gpx", "kml", "netcdf"
  std::vector<std::size_t> lines;    // source line of each point (1-based), for messages
  [[nodiscard]] std::size_t size() const noexcept { return geodetic ? lonlat.size() : xy.size(); }
};

/// Reads a route: a result XML, a GeoJSON (the first LineString), a CSV (the
/// csv export, "lon,lat", "x,y", or headerless lon,lat), a Slocum goto_list
/// .ma file, or the GPX, KML and CF-NetCDF trajectory exports. NetCDF, GPX,
/// KML and result XML are told by content; the text formats by extension,
/// else by content.
/// Throws InputError naming the file and, for text formats, the line.
/// The file is a regular file (or "-": standard input) of at most 64 MiB.
[[nodiscard]] RouteWaypoints read_route(const std::string& path);
/// Parses route text; `path` names it in messages and its extension picks the format.
[[nodiscard]] RouteWaypoints parse_route(const std::string& text, const std::string& path);

/// The route's points in a planning frame: geodetic routes through `frame`,
/// cartesian ones as they are. Throws InputError when a geodetic route has no
/// frame or a cartesian one gets one.
[[nodiscard]] std::vector<Vec2> route_frame_positions(const RouteWaypoints& route, const LocalFrame* frame);

}  // namespace auvplan
