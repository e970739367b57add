// Slocum glider mission files: goto_list (goto_lNN.ma) and yo (yoNN.ma) files,
// the dive plan that ties them together, the [-]DDDMM.MMMM coordinates and the
// goto_list reader (docs/exports.md).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/export.hpp"
#include "auvplan/version.hpp"
#include "io/export_detail.hpp"
#include "io/xml_attributes.hpp"

namespace auvplan {

namespace {

constexpr long long ticks_per_degree = 600000;  // 1e-4 minute ticks
constexpr long long ticks_per_minute = 10000;

std::string two_digits(int n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d", n);
  return buf;
}

}  // namespace

std::string format_slocum_coordinate(double degrees) {
  if (!std::isfinite(degrees) || std::abs(degrees) > 360.0) {
    throw InputError("cannot write " + std::to_string(degrees) + " degrees as a Slocum coordinate");
  }
  // Round once, in whole 1e-4 minute ticks, so that the minutes can never read 60.
  const auto ticks = static_cast<long long>(std::llround(std::abs(degrees) * static_cast<double>(ticks_per_degree)));
  const bool negative = degrees < 0.0 && ticks != 0;
  const long long whole_degrees = ticks / ticks_per_degree;
  const long long rest = ticks % ticks_per_degree;
  const long long whole_minutes = rest / ticks_per_minute;
  const long long fraction = rest % ticks_per_minute;
  char buf[64];
  if (whole_degrees > 0) {
    std::snprintf(buf, sizeof buf, "%s%lld%02lld.%04lld", negative ? "-" : "", whole_degrees, whole_minutes, fraction);
  } else {
    std::snprintf(buf, sizeof buf, "%s%lld.%04lld", negative ? "-" : "", whole_minutes, fraction);
  }
  return buf;
}

std::optional<double> parse_slocum_coordinate(const std::string& text) {
  const std::optional<double> value = io::parse_finite_number(text);
  if (!value) return std::nullopt;
  const double a = std::abs(*value);
  const double whole_degrees = std::floor(a / 100.0);
  const double minutes = a - 100.0 * whole_degrees;
  if (minutes < 0.0 || minutes >= 60.0) return std::nullopt;
  const double degrees = whole_degrees + minutes / 60.0;
  return *value < 0.0 ? -degrees : degrees;
}

namespace io {

std::string format_number(double value) {
  if (value == 0.0) return "0";  // also -0
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) return std::to_string(value);
  return std::string(buf, end);
}

std::string at_line(const std::string& path, std::size_t line, const std::string& message) {
  return path + ": line " + std::to_string(line) + ": " + message;
}

bool same_depths(const DiveProfile& a, const DiveProfile& b) noexcept {
  return std::abs(a.climb_to - b.climb_to) <= 1e-9 && std::abs(a.dive_to - b.dive_to) <= 1e-9;
}

std::vector<DiveProfile> route_depths(const PlanResult& result) {
  std::vector<DiveProfile> table;
  for (const Leg& leg : result.legs) {
    const DiveProfile d{leg.climb_to, leg.dive_to};
    if (depth_index(table, d) < 0) table.push_back(d);
  }
  return table;
}

int depth_index(const std::vector<DiveProfile>& table, const DiveProfile& depths) noexcept {
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (same_depths(table[i], depths)) return static_cast<int>(i);
  }
  return -1;
}

std::string NumberedNames::file_name(int k) const { return prefix + two_digits(first + k) + extension; }

NumberedNames numbered_names(const std::string& path, const std::string& default_prefix, int default_first,
                             const char* format) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(std::string(format) + " export: the output path is empty");
  NumberedNames names;
  std::error_code ec;
  if (path.back() == '/' || fs::is_directory(path, ec)) {
    names.folder = path.back() == '/' ? path : path + "/";
    names.prefix = default_prefix;
    names.first = default_first;
    names.extension = ".ma";
  } else {
    const fs::path p(path);
    const std::string name = p.filename().string();
    const auto bad = [&]() {
      return InputError(std::string(format) + " export: '" + path + "' is neither a folder nor a file name like " +
                        default_prefix + "10.ma (two digits before .ma)");
    };
    if (name.size() < 5) throw bad();
    std::string extension = name.substr(name.size() - 3);
    std::string lower = extension;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower != ".ma") throw bad();
    const std::string stem = name.substr(0, name.size() - 3);
    const std::size_t n = stem.size();
    const auto digit = [&](std::size_t i) { return std::isdigit(static_cast<unsigned char>(stem[i])) != 0; };
    if (n < 2 || !digit(n - 1) || !digit(n - 2) || (n > 2 && digit(n - 3))) throw bad();
    names.prefix = stem.substr(0, n - 2);
    names.first = std::stoi(stem.substr(n - 2));
    names.extension = extension;
    names.folder = p.parent_path().string();
    if (!names.folder.empty()) names.folder += "/";
  }
  if (names.first < 0 || names.first > 99) {
    throw InputError(std::string(format) + " export: the first file number " + std::to_string(names.first) +
                     " is not in 0..99");
  }
  return names;
}

void check_export_options(const ExportOptions& o) {
  const auto fail = [](const std::string& what) { throw InputError("export option " + what); };
  if (o.max_waypoints < 1) fail("max_waypoints = " + std::to_string(o.max_waypoints) + " must be at least 1");
  if (!(o.list_when_wpt_dist_m > 0.0) || !std::isfinite(o.list_when_wpt_dist_m)) {
    fail("list_when_wpt_dist_m = " + format_number(o.list_when_wpt_dist_m) + " must be a positive distance (m)");
  }
  if (o.num_legs_to_run == 0 || o.num_legs_to_run < -2) {
    fail("num_legs_to_run = " + std::to_string(o.num_legs_to_run) + " must be -2, -1 or at least 1");
  }
  if (o.initial_wpt < -2) fail("initial_wpt = " + std::to_string(o.initial_wpt) + " must be -2, -1 or 0..N-1");
  if (!(o.merge_tolerance_deg >= 0.0 && o.merge_tolerance_deg < 90.0)) {
    fail("merge_tolerance_deg = " + format_number(o.merge_tolerance_deg) + " must be in [0, 90)");
  }
  if (!(o.merge_max_offset_m >= 0.0) || !std::isfinite(o.merge_max_offset_m)) {
    fail("merge_max_offset_m = " + format_number(o.merge_max_offset_m) + " must be a distance >= 0 (m)");
  }
  if (o.first_goto_number < 0 || o.first_goto_number > 99) fail("first_goto_number must be in 0..99");
  if (o.first_yo_number < 0 || o.first_yo_number > 99) fail("first_yo_number must be in 0..99");
  if (!(o.mi_surface_interval_s > 0.0) || !std::isfinite(o.mi_surface_interval_s)) {
    fail("mi_surface_interval_s must be a time > 0 (s)");
  }
  if (!(o.mi_overdepth_margin_m >= 0.0) || !std::isfinite(o.mi_overdepth_margin_m)) {
    fail("mi_overdepth_margin_m must be a depth >= 0 (m)");
  }
  if (!(o.yo_min_climb_depth_m >= 0.0) || !std::isfinite(o.yo_min_climb_depth_m)) {
    fail("yo_min_climb_depth_m must be a depth >= 0 (m)");
  }
  if (!std::isfinite(o.yo_dive_altitude_m)) fail("yo_dive_altitude_m must be finite");
  if (!(o.yo_pitch_deg > 0.0 && o.yo_pitch_deg < 90.0)) fail("yo_pitch_deg must be in (0, 90) degrees");
  if (!(o.yo_bpump_cc > 0.0) || !std::isfinite(o.yo_bpump_cc)) fail("yo_bpump_cc must be positive (cc)");
}

}  // namespace io

// ---------------------------------------------------------------------------
// Waypoint merging

namespace {

constexpr double degenerate_leg_m = 1e-3;  // legs shorter than this have no direction

double bearing_deg(Vec2 from, Vec2 to) {
  double b = std::atan2(to.x - from.x, to.y - from.y) * 180.0 / std::numbers::pi;
  if (b < 0.0) b += 360.0;
  return b;
}

double angle_between_deg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  if (len2 <= 0.0) return norm(p - a);
  const double s = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
  return norm(p - (a + s * ab));
}

void require_route(const PlanResult& result, const char* what) {
  if (result.legs.empty()) {
    throw InputError(std::string(what) + ": nothing to export, the result has no route (status " +
                     to_string(result.status) + ")");
  }
}

}  // namespace

std::vector<GotoWaypoint> goto_waypoints(const PlanResult& result, const ExportOptions& options) {
  require_route(result, "goto");
  if (!result.geo) throw InputError("format goto needs a geodetic mission (lon/lat)");
  const LocalFrame frame = result.geo->frame();
  const std::vector<Leg>& legs = result.legs;
  const std::size_t n = legs.size();
  std::vector<GotoWaypoint> waypoints;
  std::size_t i = 0;
  while (i < n) {
    const Vec2 start = legs[i].from;
    const DiveProfile depths{legs[i].climb_to, legs[i].dive_to};
    std::optional<double> reference;  // bearing of the run's first leg with a direction
    if (norm(legs[i].to - legs[i].from) > degenerate_leg_m) reference = bearing_deg(legs[i].from, legs[i].to);
    std::size_t j = i;
    while (j + 1 < n) {
      const Leg& next = legs[j + 1];
      if (!io::same_depths(depths, {next.climb_to, next.dive_to})) break;  // keep a waypoint where the yo changes
      const bool has_direction = norm(next.to - next.from) > degenerate_leg_m;
      if (has_direction && reference &&
          angle_between_deg(bearing_deg(next.from, next.to), *reference) > options.merge_tolerance_deg) {
        break;
      }
      bool close = true;
      for (std::size_t k = i; k <= j && close; ++k) {
        close = distance_to_segment(legs[k].to, start, next.to) <= options.merge_max_offset_m;
      }
      if (!close) break;
      if (!reference && has_direction) reference = bearing_deg(next.from, next.to);
      ++j;
    }
    GotoWaypoint w;
    w.frame_position = legs[j].to;
    w.position = frame.to_geo(legs[j].to);
    w.first_leg = static_cast<int>(i);
    w.last_leg = static_cast<int>(j);
    w.depart = legs[i].depart;
    w.arrive = legs[j].arrive;
    w.profile = legs[i].profile;
    w.depths = depths;
    waypoints.push_back(w);
    i = j + 1;
  }
  return waypoints;
}

// ---------------------------------------------------------------------------
// goto_list and yo files

namespace io {
namespace {

std::string utc(const PlanResult& r, double t) { return format_iso8601_utc(r.geo->start_epoch + t, 0); }

std::string slocum_pair(GeoPoint p) {
  return format_slocum_coordinate(p.lon) + " " + format_slocum_coordinate(p.lat);
}

std::string yo_name(const ExportOptions& o, int index) {
  return NumberedNames{"", "yo", o.first_yo_number, ".ma"}.file_name(index);
}

std::string mission_of(const PlanResult& r, const ExportOptions& o) {
  return o.mission_name.empty() ? r.mission_name : o.mission_name;
}

std::string depth_text(double m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", m);
  return buf;
}

std::string legs_text(int first, int last) {
  return first == last ? std::to_string(first) : std::to_string(first) + "-" + std::to_string(last);
}

// "1-3, 7, 9-10" of sorted numbers.
std::string ranges_text(const std::vector<int>& numbers) {
  std::string text;
  for (std::size_t i = 0; i < numbers.size();) {
    std::size_t j = i;
    while (j + 1 < numbers.size() && numbers[j + 1] == numbers[j] + 1) ++j;
    if (!text.empty()) text += ", ";
    text += legs_text(numbers[i], numbers[j]);
    i = j + 1;
  }
  return text;
}

// A "b_arg: name(unit) value  # comment" line.
std::string b_arg(const std::string& name, const std::string& value, const std::string& comment = "") {
  std::string line = "    b_arg: " + name + " " + value;
  if (!comment.empty()) {
    if (line.size() < 44) line.append(44 - line.size(), ' ');
    line += "  # " + comment;
  }
  return line + "\n";
}

struct YoDepths {
  double c_target = 0.0;
  double d_target = 0.0;
  bool raised = false;
};

YoDepths yo_depths(const DiveProfile& d, const ExportOptions& o) {
  YoDepths y;
  y.c_target = std::max(d.climb_to, o.yo_min_climb_depth_m);
  y.d_target = d.dive_to;
  y.raised = y.c_target > d.climb_to;
  if (!(y.d_target > y.c_target)) {
    throw InputError("yo export: the profile climb to " + depth_text(d.climb_to) + " m, dive to " +
                     depth_text(d.dive_to) + " m dives no deeper than the climb depth " + depth_text(y.c_target) +
                     " m (yo_min_climb_depth_m)");
  }
  return y;
}

}  // namespace

std::vector<OutputFile> goto_list_files(const PlanResult& result, const std::string& path,
                                        const ExportOptions& options, std::vector<std::string>& warnings) {
  const std::vector<GotoWaypoint> wps = goto_waypoints(result, options);
  const NumberedNames names = numbered_names(path, "goto_l", options.first_goto_number, "goto");
  const std::vector<DiveProfile> depths = route_depths(result);
  const int n = static_cast<int>(wps.size());
  const int per_file = options.max_waypoints;
  const int files = (n + per_file - 1) / per_file;
  if (names.first + files - 1 > 99) {
    throw InputError("goto export: " + std::to_string(n) + " waypoints need " + std::to_string(files) +
                     " files from " + names.file_name(0) + " on, past number 99; raise max_waypoints or start lower");
  }
  if (options.initial_wpt >= std::min(n, per_file)) {
    throw InputError("export option initial_wpt = " + std::to_string(options.initial_wpt) +
                     " is not a waypoint of every goto file (0.." + std::to_string(std::min(n, per_file) - 1) + ")");
  }
  if (files > 1) {
    warnings.push_back("goto: the route has " + std::to_string(n) + " waypoints, more than the " +
                       std::to_string(per_file) + " a goto_list takes (max_waypoints): written as " +
                       std::to_string(files) + " files " + names.file_name(0) + " .. " +
                       names.file_name(files - 1) + "; load the next one when the glider reaches the last waypoint of " +
                       "the one before");
  }
  const LocalFrame frame = result.geo->frame();
  const GeoPoint start = frame.to_geo(result.legs.front().from);
  const std::string mission = mission_of(result, options);
  std::vector<OutputFile> out;
  for (int f = 0; f < files; ++f) {
    const int lo = f * per_file;
    const int hi = std::min(n, lo + per_file);
    const GeoPoint from = f == 0 ? start : wps[static_cast<std::size_t>(lo - 1)].position;
    const double depart = f == 0 ? result.legs.front().depart : wps[static_cast<std::size_t>(lo - 1)].arrive;
    std::ostringstream s;
    s << "behavior_name=goto_list\n";
    s << "# " << names.file_name(f) << ": route of mission \"" << mission << "\" (part " << f + 1 << " of " << files
      << "), written by auvplan " << version_string << "\n";
    s << "# waypoints " << lo + 1 << "-" << hi << " of " << n << " (lon lat, [-]DDDMM.MMMM); depart "
      << utc(result, depart) << ", arrive " << utc(result, wps[static_cast<std::size_t>(hi - 1)].arrive) << "\n";
    s << "# auvplan start: " << slocum_pair(from) << "\n";
    if (f + 1 < files) s << "# next file: " << names.file_name(f + 1) << "\n";
    s << "# after each waypoint: the yo file to fly to it (see dive_plan.txt of the yo export)\n";
    s << "<start:b_arg>\n";
    const char* legs_comment = options.num_legs_to_run == -2   ? "-2: traverse the list once, stop at the last"
                               : options.num_legs_to_run == -1 ? "-1: loop forever"
                                                               : "this many waypoints";
    s << b_arg("num_legs_to_run(nodim)", std::to_string(options.num_legs_to_run), legs_comment);
    s << b_arg("start_when(enum)", "0", "0: BAW_IMMEDIATELY");
    s << b_arg("list_stop_when(enum)", "7", "7: BAW_WHEN_WPT_DIST");
    const char* initial_comment = options.initial_wpt == -2   ? "-2: closest"
                                  : options.initial_wpt == -1 ? "-1: one after the last reached"
                                                              : "this waypoint (0-based)";
    s << b_arg("initial_wpt(enum)", std::to_string(options.initial_wpt), initial_comment);
    s << b_arg("num_waypoints(nodim)", std::to_string(hi - lo));
    s << b_arg("list_when_wpt_dist(m)", format_number(options.list_when_wpt_dist_m), "reached within this distance");
    s << "<end:b_arg>\n";
    s << "<start:waypoints>\n";
    for (int k = lo; k < hi; ++k) {
      const GotoWaypoint& w = wps[static_cast<std::size_t>(k)];
      const int yo = depth_index(depths, w.depths);
      std::string guided;
      const auto end = static_cast<std::size_t>(w.last_leg);
      if (end < options.guided_arrivals.size() && std::isfinite(options.guided_arrivals[end])) {
        guided = " (" + options.guided_model + " guidance: " + utc(result, options.guided_arrivals[end]) + ")";
      }
      s << slocum_pair(w.position) << "  # " << k + 1 << ": arrive " << utc(result, w.arrive) << guided << ", "
        << yo_name(options, yo) << " (climb " << depth_text(w.depths.climb_to) << " m, dive "
        << depth_text(w.depths.dive_to) << " m), legs " << legs_text(w.first_leg, w.last_leg) << "\n";
    }
    s << "<end:waypoints>\n";
    out.push_back({names.path(f), s.str()});
  }
  return out;
}

std::vector<OutputFile> yo_files(const PlanResult& result, const std::string& path, const ExportOptions& options,
                                 std::vector<std::string>& warnings) {
  const std::vector<GotoWaypoint> wps = goto_waypoints(result, options);
  const NumberedNames names = numbered_names(path, "yo", options.first_yo_number, "yo");
  const NumberedNames goto_names{"", "goto_l", options.first_goto_number, ".ma"};
  const std::vector<DiveProfile> depths = route_depths(result);
  const int count = static_cast<int>(depths.size());
  if (names.first + count - 1 > 99) {
    throw InputError("yo export: " + std::to_string(count) + " dive profiles need files from " + names.file_name(0) +
                     " on, past number 99");
  }
  const int goto_files = (static_cast<int>(wps.size()) + options.max_waypoints - 1) / options.max_waypoints;
  if (options.first_goto_number + goto_files - 1 > 99) {
    throw InputError("yo export: the dive plan's goto files would run past goto_l99.ma");
  }
  const std::string mission = mission_of(result, options);
  const LocalFrame frame = result.geo->frame();
  const GeoPoint start = frame.to_geo(result.legs.front().from);
  const double pitch_rad = options.yo_pitch_deg * std::numbers::pi / 180.0;
  char pitch_text[32];
  std::snprintf(pitch_text, sizeof pitch_text, "%.4f", pitch_rad);
  const std::string pitch_deg = depth_text(options.yo_pitch_deg);

  std::vector<OutputFile> out;
  std::vector<YoDepths> targets;
  for (int p = 0; p < count; ++p) {
    const DiveProfile& d = depths[static_cast<std::size_t>(p)];
    const YoDepths y = yo_depths(d, options);
    targets.push_back(y);
    std::vector<int> wpt_numbers;
    std::vector<int> leg_numbers;
    for (std::size_t k = 0; k < wps.size(); ++k) {
      if (same_depths(wps[k].depths, d)) wpt_numbers.push_back(static_cast<int>(k) + 1);
    }
    for (std::size_t k = 0; k < result.legs.size(); ++k) {
      if (same_depths({result.legs[k].climb_to, result.legs[k].dive_to}, d)) leg_numbers.push_back(static_cast<int>(k));
    }
    if (y.raised) {
      warnings.push_back("yo: " + names.file_name(p) + ": climb_to " + depth_text(d.climb_to) + " m raised to c_target_depth " +
                         depth_text(y.c_target) + " m (yo_min_climb_depth_m)");
    }
    std::ostringstream s;
    s << "behavior_name=yo\n";
    s << "# " << names.file_name(p) << ": dive profile " << p + 1 << " of " << count << " of mission \"" << mission
      << "\", written by auvplan " << version_string << "\n";
    s << "# planned: climb to " << depth_text(d.climb_to) << " m, dive to " << depth_text(d.dive_to) << " m";
    if (y.raised) s << " (climb depth raised to " << depth_text(y.c_target) << " m)";
    s << "\n";
    s << "# fly it to waypoints " << ranges_text(wpt_numbers) << " (legs " << ranges_text(leg_numbers)
      << "): see dive_plan.txt\n";
    s << "<start:b_arg>\n";
    s << b_arg("start_when(enum)", "2", "2: BAW_PITCH_IDLE");
    s << b_arg("num_half_cycles_to_do(nodim)", "-1", "< 0: never ends; the goto_list ends the segment");
    s << b_arg("d_target_depth(m)", depth_text(y.d_target), "dive to");
    s << b_arg("d_target_altitude(m)", depth_text(options.yo_dive_altitude_m),
               options.yo_dive_altitude_m < 0.0 ? "< 0: altimeter off" : "inflect this far above the bottom");
    s << b_arg("d_use_bpump(enum)", "2", "2: buoyancy pump absolute");
    s << b_arg("d_bpump_value(X)", "-" + depth_text(options.yo_bpump_cc), "cc, clipped to the pump's limit");
    s << b_arg("d_use_pitch(enum)", "3", "3: servo on pitch");
    s << b_arg("d_pitch_value(X)", std::string("-") + pitch_text, "rad, -" + pitch_deg + " deg");
    s << b_arg("c_target_depth(m)", depth_text(y.c_target), "climb to");
    s << b_arg("c_target_altitude(m)", "-1", "< 0: off");
    s << b_arg("c_use_bpump(enum)", "2", "2: buoyancy pump absolute");
    s << b_arg("c_bpump_value(X)", depth_text(options.yo_bpump_cc), "cc, clipped to the pump's limit");
    s << b_arg("c_use_pitch(enum)", "3", "3: servo on pitch");
    s << b_arg("c_pitch_value(X)", pitch_text, "rad, " + pitch_deg + " deg");
    s << b_arg("end_action(enum)", "2", "2: resume");
    s << "<end:b_arg>\n";
    out.push_back({names.path(p), s.str()});
  }

  // The dive plan: which goto waypoint (and which legs) each yo file flies.
  std::ostringstream csv;
  csv << "waypoint,goto_file,goto_index,lon_slocum,lat_slocum,lon,lat,first_leg,last_leg,depart_s,arrive_s,"
         "depart_utc,arrive_utc,yo_file,climb_to_m,dive_to_m,c_target_depth_m,d_target_depth_m\n";
  std::ostringstream txt;
  txt << "auvplan " << version_string << " dive plan, mission \"" << mission << "\"\n";
  txt << "start " << utc(result, result.legs.front().depart) << " at " << slocum_pair(start)
      << " (lon lat, [-]DDDMM.MMMM)\n\n";
  txt << "Each row is a goto waypoint; its yo file flies the way to it from the waypoint before.\n"
         "Make that yo file active before the glider leaves for the waypoint (at the latest at the\n"
         "surfacing on reaching the waypoint before).\nGoto files from " << goto_names.file_name(0) << ", "
      << options.max_waypoints << " waypoints each; idx counts from 0, as initial_wpt does.\n\n";
  txt << "yo files\n";
  for (int p = 0; p < count; ++p) {
    const DiveProfile& d = depths[static_cast<std::size_t>(p)];
    std::vector<int> wpt_numbers;
    for (std::size_t k = 0; k < wps.size(); ++k) {
      if (same_depths(wps[k].depths, d)) wpt_numbers.push_back(static_cast<int>(k) + 1);
    }
    char line[256];
    std::snprintf(line, sizeof line, "  %-9s climb to %6s m, dive to %6s m   waypoints %s\n",
                  names.file_name(p).c_str(), depth_text(targets[static_cast<std::size_t>(p)].c_target).c_str(),
                  depth_text(d.dive_to).c_str(), ranges_text(wpt_numbers).c_str());
    txt << line;
  }
  txt << "\nwaypoints\n";
  txt << "  wpt  goto file    idx  lon          lat         arrive (UTC)          legs     yo file    climb-dive (m)\n";
  for (std::size_t k = 0; k < wps.size(); ++k) {
    const GotoWaypoint& w = wps[k];
    const int file = static_cast<int>(k) / options.max_waypoints;
    const int index = static_cast<int>(k) % options.max_waypoints;
    const int yo = depth_index(depths, w.depths);
    const YoDepths& y = targets[static_cast<std::size_t>(yo)];
    const std::string lon = format_slocum_coordinate(w.position.lon);
    const std::string lat = format_slocum_coordinate(w.position.lat);
    csv << k + 1 << "," << goto_names.file_name(file) << "," << index << "," << lon << "," << lat << ","
        << format_number(w.position.lon) << "," << format_number(w.position.lat) << "," << w.first_leg << ","
        << w.last_leg << "," << format_number(w.depart) << "," << format_number(w.arrive) << ","
        << utc(result, w.depart) << "," << utc(result, w.arrive) << "," << names.file_name(yo) << ","
        << format_number(w.depths.climb_to) << "," << format_number(w.depths.dive_to) << ","
        << format_number(y.c_target) << "," << format_number(y.d_target) << "\n";
    char line[320];
    std::snprintf(line, sizeof line, "  %3zu  %-11s %4d  %-11s  %-10s  %-20s  %-7s  %-9s  %s-%s\n", k + 1,
                  goto_names.file_name(file).c_str(), index, lon.c_str(), lat.c_str(), utc(result, w.arrive).c_str(),
                  legs_text(w.first_leg, w.last_leg).c_str(), names.file_name(yo).c_str(),
                  depth_text(y.c_target).c_str(), depth_text(y.d_target).c_str());
    txt << line;
  }
  out.push_back({names.folder + "dive_plan.csv", csv.str()});
  out.push_back({names.folder + "dive_plan.txt", txt.str()});
  return out;
}

// ---------------------------------------------------------------------------
// Reading a goto_list file back

namespace {

using io::trim;

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> words;
  std::istringstream in(s);
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

GeoPoint parse_pair(const std::vector<std::string>& words, const std::string& path, std::size_t line) {
  const std::optional<double> lon = parse_slocum_coordinate(words[0]);
  const std::optional<double> lat = parse_slocum_coordinate(words[1]);
  if (!lon) throw InputError(at_line(path, line, "longitude '" + words[0] + "' is not a [-]DDDMM.MMMM coordinate"));
  if (!lat) throw InputError(at_line(path, line, "latitude '" + words[1] + "' is not a [-]DDMM.MMMM coordinate"));
  if (std::abs(*lon) > 180.0) throw InputError(at_line(path, line, "longitude '" + words[0] + "' is beyond 180 degrees"));
  if (std::abs(*lat) > 90.0) throw InputError(at_line(path, line, "latitude '" + words[1] + "' is beyond 90 degrees"));
  return {*lon, *lat};
}

}  // namespace

RouteWaypoints parse_goto_list_ma(const std::string& text, const std::string& path) {
  enum class State { behavior, header, b_arg, waypoints, done };
  State state = State::behavior;
  RouteWaypoints route;
  route.geodetic = true;
  route.format = "goto_list";
  std::optional<GeoPoint> start;
  std::size_t start_line = 0;
  std::vector<GeoPoint> targets;
  std::vector<std::size_t> target_lines;
  std::optional<double> num_waypoints;
  std::size_t num_waypoints_line = 0;
  std::size_t line_number = 0;
  bool any_content = false;
  std::istringstream in(text);
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_number;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string stripped = trim(raw);
    if (!stripped.empty()) any_content = true;
    static const std::string start_marker = "# auvplan start:";
    if (stripped.rfind(start_marker, 0) == 0) {
      const std::vector<std::string> words = split_words(stripped.substr(start_marker.size()));
      if (words.size() != 2) {
        throw InputError(at_line(path, line_number, "malformed start line: expected '" + start_marker + " LON LAT'"));
      }
      start = parse_pair(words, path, line_number);
      start_line = line_number;
      continue;
    }
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    switch (state) {
      case State::behavior: {
        const std::size_t eq = line.find('=');
        if (eq == std::string::npos || trim(line.substr(0, eq)) != "behavior_name") {
          throw InputError(at_line(path, line_number, "expected 'behavior_name=goto_list', found '" + line + "'"));
        }
        const std::string behavior = trim(line.substr(eq + 1));
        if (behavior != "goto_list") {
          throw InputError(at_line(path, line_number, "a '" + behavior + "' behavior file, not a goto_list"));
        }
        state = State::header;
        break;
      }
      case State::header:
        if (line == "<start:b_arg>") {
          state = State::b_arg;
        } else if (line == "<start:waypoints>") {
          state = State::waypoints;
        } else {
          throw InputError(at_line(path, line_number, "expected <start:b_arg> or <start:waypoints>, found '" + line + "'"));
        }
        break;
      case State::b_arg: {
        if (line == "<end:b_arg>") {
          state = State::header;
          break;
        }
        // b_arg: NAME(UNIT) VALUE
        const auto malformed = [&]() {
          return InputError(at_line(path, line_number, "malformed b_arg line '" + line +
                                                           "': expected 'b_arg: NAME(UNIT) VALUE'"));
        };
        if (line.rfind("b_arg:", 0) != 0) throw malformed();
        const std::vector<std::string> words = split_words(line.substr(6));
        if (words.size() != 2) throw malformed();
        const std::string& name = words[0];
        const std::size_t open = name.find('(');
        if (open == std::string::npos || open == 0 || name.back() != ')') throw malformed();
        const std::optional<double> value = parse_finite_number(words[1]);
        if (!value) {
          throw InputError(at_line(path, line_number, "b_arg " + name + ": '" + words[1] + "' is not a number"));
        }
        if (name.substr(0, open) == "num_waypoints") {
          num_waypoints = *value;
          num_waypoints_line = line_number;
        }
        break;
      }
      case State::waypoints: {
        if (line == "<end:waypoints>") {
          state = State::done;
          break;
        }
        const std::vector<std::string> words = split_words(line);
        if (words.size() != 2) {
          throw InputError(at_line(path, line_number, "malformed waypoint line '" + line +
                                                           "': expected 'LON LAT' in [-]DDDMM.MMMM"));
        }
        targets.push_back(parse_pair(words, path, line_number));
        target_lines.push_back(line_number);
        break;
      }
      case State::done:
        throw InputError(at_line(path, line_number, "unexpected '" + line + "' after <end:waypoints>"));
    }
  }
  if (!any_content) throw InputError(at_line(path, 1, "the file is empty"));
  const std::size_t last = std::max<std::size_t>(line_number, 1);
  switch (state) {
    case State::behavior: throw InputError(at_line(path, last, "no 'behavior_name=goto_list' line"));
    case State::header: throw InputError(at_line(path, last, "no <start:waypoints> section"));
    case State::b_arg: throw InputError(at_line(path, last, "missing <end:b_arg>"));
    case State::waypoints: throw InputError(at_line(path, last, "missing <end:waypoints>"));
    case State::done: break;
  }
  if (targets.empty()) throw InputError(at_line(path, last, "the goto_list has no waypoints"));
  if (num_waypoints && *num_waypoints != static_cast<double>(targets.size())) {
    throw InputError(at_line(path, num_waypoints_line,
                             "num_waypoints(nodim) " + format_number(*num_waypoints) + " but the list has " +
                                 std::to_string(targets.size()) + " waypoints"));
  }
  route.includes_start = start.has_value();
  if (start) route.lonlat.push_back(*start);
  if (start) route.lines.push_back(start_line);
  route.lines.insert(route.lines.end(), target_lines.begin(), target_lines.end());
  route.lonlat.insert(route.lonlat.end(), targets.begin(), targets.end());
  return route;
}

}  // namespace io
}  // namespace auvplan

namespace auvplan::io {

std::string trim(const std::string& s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace auvplan::io
