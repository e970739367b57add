// Internals shared by the route exporters and readers (docs/exports.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "auvplan/export.hpp"
#include "auvplan/safe_io.hpp"

namespace auvplan::io {

/// One file to write: where and what.
using OutputFile = auvplan::OutputFile;

/// Shortest text that reads back as the same double ("13.6", "1e-05").
[[nodiscard]] std::string format_number(double value);

/// The distinct dive profiles (climb_to, dive_to) of a route in order of first
/// use: the yo files, yo{first}, yo{first+1}, ...
[[nodiscard]] std::vector<DiveProfile> route_depths(const PlanResult& result);
/// Index of `depths` in route_depths(result) (-1 when absent).
[[nodiscard]] int depth_index(const std::vector<DiveProfile>& table, const DiveProfile& depths) noexcept;
[[nodiscard]] bool same_depths(const DiveProfile& a, const DiveProfile& b) noexcept;

/// Where goto / yo files go: a folder (default names) or a first file name
/// PREFIXNN.ext whose number the following files count up from.
struct NumberedNames {
  std::string folder;  // with a trailing '/' when not empty
  std::string prefix;  // "goto_l", "yo"
  int first = 10;
  std::string extension;  // ".ma"
  [[nodiscard]] std::string file_name(int k) const;  // the k-th file name (no folder)
  [[nodiscard]] std::string path(int k) const { return folder + file_name(k); }
};
/// Throws InputError when `path` is neither a folder nor a PREFIXNN.ma name.
[[nodiscard]] NumberedNames numbered_names(const std::string& path, const std::string& default_prefix,
                                           int default_first, const char* format);

/// The goto_list files of a geodetic route (several when it has more than
/// max_waypoints waypoints; then a warning is appended).
[[nodiscard]] std::vector<OutputFile> goto_list_files(const PlanResult& result, const std::string& path,
                                                      const ExportOptions& options,
                                                      std::vector<std::string>& warnings);
/// The yo files, one per distinct dive profile, and the dive plan (CSV and text).
[[nodiscard]] std::vector<OutputFile> yo_files(const PlanResult& result, const std::string& path,
                                               const ExportOptions& options, std::vector<std::string>& warnings);

/// The Slocum missions of a route (src/io/slocum_mission.cpp): bandNN.mi, one
/// per band segment, each with its goto_lNN.ma, the yoNN.ma files and
/// mission_plan.txt, all in the folder `path`.
[[nodiscard]] std::vector<OutputFile> mission_files(const PlanResult& result, const std::string& path,
                                                    const ExportOptions& options, std::vector<std::string>& warnings);
/// Parses a goto_list .ma file's text. Throws InputError "PATH: line N: ...".
[[nodiscard]] RouteWaypoints parse_goto_list_ma(const std::string& text, const std::string& path);

/// "PATH: line N: message"
[[nodiscard]] std::string at_line(const std::string& path, std::size_t line, const std::string& message);

/// Checks the options every format uses. Throws InputError.
void check_export_options(const ExportOptions& options);

/// `s` without leading and trailing white space.
std::string trim(const std::string& s);

}  // namespace auvplan::io
