// The guided flight in the JSON summary (docs/guidance.md, docs/file-formats.md).
#include <cmath>

#include <nlohmann/json.hpp>

#include "auvplan/geo.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/io.hpp"
#include "auvplan/times.hpp"

namespace auvplan {
namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

std::string guided_result_json(const PlanResult& result, const GuidedFlight& flight, const GuidedRoute& route,
                               const GuidanceConfig& config, std::span<const DepartureCandidate> departures,
                               double cpu_seconds, int indent) {
  nlohmann::json j = nlohmann::json::parse(result_json(result, departures, cpu_seconds, indent));
  std::optional<LocalFrame> frame;
  if (result.geo) frame = result.geo->frame();
  // Geodetic positions as [lon, lat], cartesian ones as [x, y], as the legs give them.
  const auto position = [&](Vec2 p) {
    if (!frame) return nlohmann::json::array({p.x, p.y});
    const GeoPoint g = frame->to_geo(p);
    return nlohmann::json::array({g.lon, g.lat});
  };
  const auto utc = [&](nlohmann::json& o, const char* key, double t) {
    if (result.geo && std::isfinite(t)) o[key] = format_iso8601_utc(result.geo->start_epoch + t, 3);
  };
  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
    nlohmann::json w{{"position", position(route.waypoints[i])}};
    if (i == 0) {
      w["arrive"] = flight.depart;
      utc(w, "arrive_utc", flight.depart);
    } else {
      const WaypointArrival& a = flight.arrivals[i - 1];
      w["arrive"] = finite_or_null(a.time);
      utc(w, "arrive_utc", a.time);
      w["offset"] = std::isfinite(a.time) ? nlohmann::json(a.offset) : nlohmann::json();
      w["by_fix"] = a.by_fix;
      w["climb_to"] = route.bands[i - 1].climb_to;
      w["dive_to"] = route.bands[i - 1].dive_to;
    }
    waypoints.push_back(std::move(w));
  }
  nlohmann::json surfacings = nlohmann::json::array();
  nlohmann::json track = nlohmann::json::array({position(route.waypoints.front())});
  for (const GuidedSurfacing& s : flight.surfacings) {
    nlohmann::json o{{"time", s.time},
                     {"position", position(s.position)},
                     {"dead_reckoned", position(s.dead_reckoned)},
                     {"dive_time", s.dive_time},
                     {"dive_position", position(s.dive_position)},
                     {"current_estimate", {s.current_estimate.x, s.current_estimate.y}},
                     {"reason", s.reason},
                     {"active_waypoint", s.active_waypoint}};
    utc(o, "utc", s.time);
    surfacings.push_back(std::move(o));
    track.push_back(position(s.position));
    if (s.dive_time > s.time) track.push_back(position(s.dive_position));
  }
  nlohmann::json g{{"model", to_string(flight.model)},
                   {"reached", flight.reached},
                   {"travel_time", finite_or_null(flight.travel_time)},
                   {"arrival_time", finite_or_null(flight.arrival)},
                   {"time_at_surface", flight.time_at_surface},
                   {"surfacings", flight.surfacings.size()},
                   {"band_changes", flight.band_changes},
                   {"steps", flight.steps},
                   {"seconds", flight.seconds},
                   {"surface_interval", config.surface_interval},
                   {"surface_time", config.surface_time},
                   {"waypoint_radius", config.waypoint_radius},
                   {"current_correction", config.current_correction},
                   {"surface_at_waypoints", config.surface_at_waypoints},
                   {"initial_estimate", config.initial_estimate_forecast ? "forecast" : "none"},
                   {"waypoints", std::move(waypoints)}};
  utc(g, "arrival_utc", flight.arrival);
  if (!flight.reached) {
    g["reason"] = flight.reason;
    g["reason_message"] = flight.reason_message;
  }
  j["guidance"] = std::move(g);
  j["surfacings"] = std::move(surfacings);
  j["track"] = std::move(track);
  return j.dump(indent) + "\n";
}

}  // namespace auvplan
