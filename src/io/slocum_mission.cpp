// Slocum mission files (.mi) for routes that change dive band: one mission
// per band segment, each a goto_list + yo pair, run one after another with
// GliderDOS `sequence` (docs/exports.md, "Slocum missions").
//
// A yo band change needs a mission change, and a Slocum changes mission at
// the surface: each mission ends at its segment's last waypoint (surface
// behaviour on heading idle, end_action quit), where the next one begins.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/export.hpp"
#include "auvplan/times.hpp"
#include "auvplan/version.hpp"
#include "io/export_detail.hpp"

namespace auvplan::io {
namespace {

std::string two(int n) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02d", n);
  return buf;
}

std::string arg(const std::string& name, const std::string& value, const std::string& comment) {
  std::string line = "    b_arg: " + name + " " + value;
  if (line.size() < 44) line.append(44 - line.size(), ' ');
  return line + "  # " + comment + "\n";
}

std::string depth(double m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", m);
  return buf;
}

std::string when(const PlanResult& r, double t) { return format_iso8601_utc(r.geo->start_epoch + t, 0); }

// The legs first..last of a result, as a result of their own (for the goto
// and yo writers).
PlanResult part_of(const PlanResult& r, int first, int last) {
  PlanResult p = r;
  p.legs.assign(r.legs.begin() + first, r.legs.begin() + last + 1);
  p.depart_time = p.legs.front().depart;
  p.arrival_time = p.legs.back().arrive;
  p.travel_time = p.arrival_time - p.depart_time;
  return p;
}

}  // namespace

std::vector<OutputFile> mission_files(const PlanResult& result, const std::string& path, const ExportOptions& options,
                                      std::vector<std::string>& warnings) {
  const std::vector<GotoWaypoint> wps = goto_waypoints(result, options);
  std::string folder = path;
  if (!folder.empty() && folder.back() != '/') folder += '/';
  const std::vector<DiveProfile> depths = route_depths(result);
  // Parts: runs of waypoints on one band, at most max_waypoints each.
  struct Part {
    std::size_t lo, hi;  // waypoints [lo, hi)
    int band;
    bool band_changes;   // the next part is on another band
  };
  std::vector<Part> parts;
  for (std::size_t k = 0; k < wps.size();) {
    std::size_t j = k + 1;
    while (j < wps.size() && same_depths(wps[j].depths, wps[k].depths) &&
           j - k < static_cast<std::size_t>(options.max_waypoints)) {
      ++j;
    }
    parts.push_back({k, j, depth_index(depths, wps[k].depths),
                     j < wps.size() && !same_depths(wps[j].depths, wps[k].depths)});
    k = j;
  }
  const int count = static_cast<int>(parts.size());
  if (options.first_goto_number + count - 1 > 99) {
    throw InputError("mission export: " + std::to_string(count) + " band segments need goto files from goto_l" +
                     two(options.first_goto_number) + ".ma on, past goto_l99.ma; start lower (first_goto_number)");
  }
  if (count > 99) throw InputError("mission export: " + std::to_string(count) + " band segments, more than 99 missions");
  const std::string mission = options.mission_name.empty() ? result.mission_name : options.mission_name;

  std::vector<OutputFile> out;
  // The yo files, as the yo export numbers them (its dive plan is for one goto list: not written).
  {
    std::vector<OutputFile> yo = yo_files(result, folder, options, warnings);
    yo.resize(depths.size());
    out.insert(out.end(), yo.begin(), yo.end());
  }
  std::ostringstream plan;
  plan << "auvplan " << version_string << " mission plan, mission \"" << mission << "\"\n";
  plan << "start " << when(result, result.legs.front().depart) << "\n\n";
  plan << "The route in " << count << " Slocum missions, one per band segment: each flies its goto file\n"
          "on its yo file and ends at the surface at its last waypoint, where the next begins (a yo\n"
          "band can change only at a surfacing). Send every file below before the first, then run\n  sequence";
  for (int k = 0; k < count; ++k) plan << " band" << two(k + 1) << ".mi";
  plan << "\nor send and run each mission at the surfacing that ends the one before.\n\n";
  plan << "  mission    goto file    waypoints  yo file    climb-dive (m)  depart (UTC)          arrive (UTC)"
          "          then\n";
  // Every surface behaviour waits the same for its GPS fix and the pilot.
  const std::string surface_waits = arg("gps_wait_time(sec)", "300", "wait this long for a GPS fix") +
                                    arg("keystroke_wait_time(sec)", "300", "wait this long for the pilot");
  for (int k = 0; k < count; ++k) {
    const Part& p = parts[static_cast<std::size_t>(k)];
    const GotoWaypoint& first = wps[p.lo];
    const GotoWaypoint& last = wps[p.hi - 1];
    const int goto_number = options.first_goto_number + k;
    const int yo_number = options.first_yo_number + p.band;
    const std::string goto_name = "goto_l" + two(goto_number) + ".ma";
    const std::string yo_name = "yo" + two(yo_number) + ".ma";
    const std::string mi_name = "band" + two(k + 1) + ".mi";
    // The part's own goto file: its legs, its band's yo number in the comments.
    ExportOptions o = options;
    o.max_waypoints = static_cast<int>(p.hi - p.lo);
    o.first_yo_number = yo_number;
    o.initial_wpt = 0;
    if (!options.guided_arrivals.empty()) {
      o.guided_arrivals.clear();
      for (int leg = first.first_leg; leg <= last.last_leg; ++leg) {
        o.guided_arrivals.push_back(static_cast<std::size_t>(leg) < options.guided_arrivals.size()
                                        ? options.guided_arrivals[static_cast<std::size_t>(leg)]
                                        : infeasible_time);
      }
    }
    std::vector<std::string> ignored;
    std::vector<OutputFile> goto_file = goto_list_files(part_of(result, first.first_leg, last.last_leg),
                                                        folder + goto_name, o, ignored);
    out.push_back(std::move(goto_file.front()));

    const DiveProfile& band = depths[static_cast<std::size_t>(p.band)];
    const char* then = k + 1 == count ? "goal" : p.band_changes ? "band change" : "next goto file";
    std::ostringstream s;
    s << "# " << mi_name << ": part " << k + 1 << " of " << count << " of mission \"" << mission
      << "\", written by auvplan " << version_string << "\n";
    s << "# flies " << goto_name << " (waypoints " << p.lo + 1 << "-" << p.hi << " of " << wps.size() << ") on "
      << yo_name << " (climb " << depth(band.climb_to) << " m, dive " << depth(band.dive_to) << " m)\n";
    s << "# planned: depart " << when(result, first.depart) << ", arrive " << when(result, last.arrive) << "\n";
    s << "# ends at the surface at its last waypoint (" << then << ")";
    if (k + 1 < count) s << "; the next mission is band" << two(k + 2) << ".mi";
    s << "\n\n";
    s << "sensor: u_use_current_correction(nodim) " << (options.mi_current_correction ? 1 : 0)
      << "  # Slocum's current correction\n\n";
    s << "behavior: abend\n";
    s << arg("overdepth(m)", depth(band.dive_to + options.mi_overdepth_margin_m),
             "abort this far below the band's dive-to; clipped to F_MAX_WORKING_DEPTH");
    s << arg("overtime(sec)", "-1", "< 0: off");
    s << "\n";
    s << "behavior: surface\n";
    s << arg("start_when(enum)", "3", "3: BAW_HEADING_IDLE: the goto_list's last waypoint is reached");
    s << arg("end_action(enum)", "0", "0: quit: the mission ends at the surface; sequence runs the next");
    s << surface_waits;
    s << "\n";
    if (options.mi_surface_at_waypoints) {
      s << "behavior: surface\n";
      s << arg("start_when(enum)", "8", "8: BAW_WHEN_HIT_WAYPOINT");
      s << arg("end_action(enum)", "2", "2: resume");
      s << surface_waits;
      s << "\n";
    }
    s << "behavior: surface\n";
    s << arg("start_when(enum)", "9", "9: every when_secs");
    s << arg("when_secs(sec)", format_number(options.mi_surface_interval_s), "the longest underwater segment");
    s << arg("end_action(enum)", "2", "2: resume");
    s << surface_waits;
    s << "\n";
    s << "behavior: goto_list\n";
    s << arg("args_from_file(enum)", std::to_string(goto_number), "read " + goto_name);
    s << arg("start_when(enum)", "0", "0: BAW_IMMEDIATELY");
    s << "\n";
    s << "behavior: yo\n";
    s << arg("args_from_file(enum)", std::to_string(yo_number), "read " + yo_name);
    s << arg("start_when(enum)", "2", "2: BAW_PITCH_IDLE");
    s << arg("end_action(enum)", "2", "2: resume");
    s << "\n";
    s << "behavior: prepare_to_dive\n";
    s << arg("start_when(enum)", "0", "0: BAW_IMMEDIATELY");
    s << arg("wait_time(sec)", "720", "wait up to 12 min for a GPS fix before diving");
    s << "\n";
    s << "behavior: sensors_in\n";
    out.push_back({folder + mi_name, s.str()});

    char line[320];
    std::snprintf(line, sizeof line, "  %-9s  %-11s  %3zu-%-3zu    %-9s  %6s-%-7s  %-20s  %-20s  %s\n", mi_name.c_str(),
                  goto_name.c_str(), p.lo + 1, p.hi, yo_name.c_str(), depth(band.climb_to).c_str(),
                  depth(band.dive_to).c_str(), when(result, first.depart).c_str(), when(result, last.arrive).c_str(),
                  then);
    plan << line;
  }
  std::size_t changes = 0;
  for (const Part& p : parts) changes += p.band_changes ? 1 : 0;
  plan << "\n" << changes << " band change(s), each a surfacing and a mission change";
  if (result.band_change_cost > 0.0) {
    plan << "; planned with " << format_number(result.band_change_cost) << " s charged per change";
  }
  plan << ".\n";
  out.push_back({folder + "mission_plan.txt", plan.str()});
  return out;
}

}  // namespace auvplan::io
