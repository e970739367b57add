// Writers and readers of result files (docs/file-formats.md).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "auvplan/field.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/planner.hpp"

namespace auvplan {

/// Writes `content` to `path` through a temporary file beside the target and a
/// rename (following symlinks; a device or FIFO is written directly), so a failed
/// run never leaves a partial file (auvplan/safe_io.hpp). Throws Error(output_failed).
void write_file_atomically(const std::string& path, const std::string& content);

/// The result XML: summary, statistics, the profile table and every leg, with
/// numbers printed to round-trip exactly.
[[nodiscard]] std::string result_xml(const PlanResult& result);
/// Reads a result XML back (for evaluation and for tools). Throws InputError.
/// The file is read as by read_input_file (a regular file within the size limit).
[[nodiscard]] PlanResult read_result_xml(const std::string& path);
/// Parses the text of a result XML; `path` names it in messages. Throws InputError.
[[nodiscard]] PlanResult parse_result_xml(const std::string& text, const std::string& path);

/// The JSON summary printed by `auvplan plan --json`. With a departure sweep,
/// `departures` lists every candidate; `cpu_seconds` (< 0: unknown) is the CPU
/// time of every process of the run, the energy proxy of the benchmarks.
[[nodiscard]] std::string result_json(const PlanResult& result, std::span<const DepartureCandidate> departures = {},
                                      double cpu_seconds = -1.0, int indent = 2);

/// result_json plus the flight of the guidance model: "guidance" (model, times,
/// time at the surface, each waypoint's arrival), "surfacings" (each with its
/// fix, dead-reckoned position, drift and current estimate) and "track" (the
/// start and the positions at every surfacing and dive).
[[nodiscard]] std::string guided_result_json(const PlanResult& result, const GuidedFlight& flight,
                                             const GuidedRoute& route, const GuidanceConfig& config,
                                             std::span<const DepartureCandidate> departures = {},
                                             double cpu_seconds = -1.0, int indent = 2);

/// The profile table as JSON: [{"index", "climb_to", "dive_to"}, ...].
[[nodiscard]] std::string profiles_json(const std::vector<DiveProfile>& profiles, int indent = 2);

/// Samples a field's band mean on a regular nx x ny lattice over `region` at
/// each time, for plots: {"x": [...], "y": [...], "times": [...], "band": [top, bottom],
/// "u": [[row-major ny*nx] per time], "v": [...]}.
struct FieldSampling {
  int nx = 60;
  int ny = 40;
  double z_top = 0.0;     // m
  double z_bottom = 0.0;  // m
  std::vector<double> times;
};
/// With a frame (geodetic missions) the JSON also has "lon" and "lat" per
/// lattice point (row-major). Points that are not water have null u and v.
[[nodiscard]] std::string sample_field_json(const CurrentField& field, const Region& region,
                                            const FieldSampling& sampling, const LocalFrame* frame = nullptr);

}  // namespace auvplan
