#include <cmath>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "auvplan/error.hpp"
#include "auvplan/io.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/safe_io.hpp"
#include "io/xml_attributes.hpp"

namespace auvplan {

// write_file_atomically: src/io/safe_output.cpp.

namespace {

void set(pugi::xml_node node, const char* name, double value) {
  node.append_attribute(name).set_value(value, 17);
}
void set(pugi::xml_node node, const char* name, std::uint64_t value) {
  node.append_attribute(name).set_value(static_cast<unsigned long long>(value));
}
void set(pugi::xml_node node, const char* name, int value) { node.append_attribute(name).set_value(value); }
void set(pugi::xml_node node, const char* name, const std::string& value) {
  node.append_attribute(name).set_value(value.c_str());
}

struct StringWriter final : pugi::xml_writer {
  std::string text;
  void write(const void* data, std::size_t size) override { text.append(static_cast<const char*>(data), size); }
};

nlohmann::json point(Vec2 p) { return nlohmann::json::array({p.x, p.y}); }

// Evaluated routes have no graph route.
bool from_search(const PlanResult& r) { return r.stats.algorithm != "evaluate"; }

// JSON has no infinity; a missing route's times are null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json utc_or_null(const GeoReference& geo, double t) {
  return std::isfinite(t) ? nlohmann::json(format_iso8601_utc(geo.start_epoch + t, 3)) : nlohmann::json();
}

}  // namespace

std::string result_xml(const PlanResult& r) {
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("auvplan_result");
  set(root, "version", 1);
  set(root, "mission", r.mission_name);
  set(root, "status", std::string(to_string(r.status)));

  std::optional<LocalFrame> frame;
  if (r.geo) {
    frame = r.geo->frame();
    pugi::xml_node geo = root.append_child("geo");
    set(geo, "origin_lon", r.geo->origin.lon);
    set(geo, "origin_lat", r.geo->origin.lat);
    set(geo, "start_epoch", r.geo->start_epoch);
    set(geo, "start_utc", format_iso8601_utc(r.geo->start_epoch, 3));
  }

  pugi::xml_node summary = root.append_child("summary");
  set(summary, "depart_time", r.depart_time);
  if (r.status == SearchStatus::ok) {
    set(summary, "arrival_time", r.arrival_time);
    set(summary, "travel_time", r.travel_time);
    set(summary, "distance", r.distance);
  } else if (!r.reason.empty()) {
    set(summary, "reason", r.reason);
    set(summary, "reason_message", r.reason_message);
  }
  if (from_search(r) && std::isfinite(r.graph_travel_time)) set(summary, "graph_travel_time", r.graph_travel_time);
  set(summary, "legs", static_cast<int>(r.legs.size()));

  if (r.scenarios) {
    // <scenarios objective value legs_scenario [no_route_scenario]> with one
    // <scenario name weight travel_time arrival_time> each (times absent when
    // the route cannot be flown there).
    const ScenarioSummary& sc = *r.scenarios;
    pugi::xml_node node = root.append_child("scenarios");
    set(node, "objective", sc.objective);
    if (std::isfinite(sc.value)) set(node, "value", sc.value);
    if (sc.label_cap > 0) {
      if (std::isfinite(sc.lower_bound)) set(node, "lower_bound", sc.lower_bound);
      set(node, "label_cap", sc.label_cap);
      set(node, "labels_discarded", sc.labels_discarded);
    }
    if (!sc.legs_scenario.empty()) set(node, "legs_scenario", sc.legs_scenario);
    if (!sc.no_route_scenario.empty()) set(node, "no_route_scenario", sc.no_route_scenario);
    for (const ScenarioTimes& t : sc.scenarios) {
      pugi::xml_node s = node.append_child("scenario");
      set(s, "name", t.name);
      set(s, "weight", t.weight);
      if (std::isfinite(t.arrival_time)) {
        set(s, "travel_time", t.travel_time);
        set(s, "arrival_time", t.arrival_time);
      }
    }
  }

  pugi::xml_node stats = root.append_child("stats");
  set(stats, "algorithm", r.stats.algorithm);
  set(stats, "executor", r.stats.executor);
  set(stats, "level", r.stats.level);
  set(stats, "workers", r.stats.workers);
  set(stats, "grid_nodes", r.stats.grid_nodes);
  set(stats, "nodes_dropped", r.stats.nodes_dropped);
  set(stats, "nodes_expanded", r.stats.nodes_expanded);
  set(stats, "edges_evaluated", r.stats.edges_evaluated);
  set(stats, "profile_evaluations", r.stats.profile_evaluations);
  set(stats, "integration_steps", r.stats.integration_steps);
  set(stats, "dispatch_rounds", r.stats.dispatch_rounds);
  set(stats, "lookahead", r.stats.lookahead);
  set(stats, "lookahead_mode", r.stats.lookahead_mode);
  set(stats, "lookahead_hits", r.stats.lookahead_hits);
  set(stats, "deferred_edges", r.stats.deferred_edges);
  set(stats, "recosted_edges", r.stats.recosted_edges);
  set(stats, "search_seconds", r.stats.search_seconds);
  set(stats, "refine_seconds", r.stats.refine_seconds);
  set(stats, "refine_evaluations", r.stats.refine_evaluations);
  set(stats, "total_seconds", r.stats.total_seconds);

  pugi::xml_node profiles = root.append_child("profiles");
  for (std::size_t i = 0; i < r.profiles.size(); ++i) {
    pugi::xml_node p = profiles.append_child("profile");
    set(p, "index", static_cast<int>(i));
    set(p, "climb_to", r.profiles[i].climb_to);
    set(p, "dive_to", r.profiles[i].dive_to);
  }

  pugi::xml_node route = root.append_child("route");
  for (const Leg& leg : r.legs) {
    pugi::xml_node l = route.append_child("leg");
    set(l, "from_x", leg.from.x);
    set(l, "from_y", leg.from.y);
    set(l, "to_x", leg.to.x);
    set(l, "to_y", leg.to.y);
    // A leg that cannot be flown has no times (never "inf" or a fake date).
    if (std::isfinite(leg.depart)) set(l, "depart", leg.depart);
    if (std::isfinite(leg.arrive)) set(l, "arrive", leg.arrive);
    set(l, "profile", leg.profile);
    set(l, "climb_to", leg.climb_to);
    set(l, "dive_to", leg.dive_to);
    set(l, "heading", leg.heading_deg);
    set(l, "ground_speed", leg.ground_speed);
    set(l, "length", leg.length);
    if (frame) {
      const GeoPoint from = frame->to_geo(leg.from);
      const GeoPoint to = frame->to_geo(leg.to);
      set(l, "from_lon", from.lon);
      set(l, "from_lat", from.lat);
      set(l, "to_lon", to.lon);
      set(l, "to_lat", to.lat);
      if (std::isfinite(leg.depart)) set(l, "depart_utc", format_iso8601_utc(r.geo->start_epoch + leg.depart, 3));
      if (std::isfinite(leg.arrive)) set(l, "arrive_utc", format_iso8601_utc(r.geo->start_epoch + leg.arrive, 3));
    }
  }
  StringWriter writer;
  doc.save(writer, "  ");
  return writer.text;
}

PlanResult read_result_xml(const std::string& path) {
  return parse_result_xml(read_input_file(path, "result file"), path);
}

PlanResult parse_result_xml(const std::string& text, const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    std::ostringstream msg;
    msg << path << ": not a readable result XML (byte " << parsed.offset << ": " << parsed.description() << ")";
    throw InputError(msg.str());
  }
  io::check_utf8_document(doc, path);
  const pugi::xml_node root = doc.child("auvplan_result");
  if (!root) throw InputError(path + ": root element <auvplan_result> not found");
  PlanResult r;
  const io::XmlElementReader root_reader(root, path);
  r.mission_name = root_reader.optional_text("mission").value_or("");
  const std::string status = root_reader.required_text("status");
  if (status != "ok" && status != "no_route") root_reader.fail("status", "must be 'ok' or 'no_route'");
  r.status = status == "ok" ? SearchStatus::ok : SearchStatus::no_route;

  if (const pugi::xml_node geo = root.child("geo")) {
    const io::XmlElementReader g(geo, path);
    r.geo = GeoReference{{g.required_number("origin_lon"), g.required_number("origin_lat")},
                         g.required_number("start_epoch")};
  }
  const io::XmlElementReader summary(root.child("summary"), path);
  r.depart_time = summary.number_or("depart_time", 0.0);
  r.arrival_time = summary.number_or("arrival_time", infeasible_time);
  r.travel_time = summary.number_or("travel_time", infeasible_time);
  r.distance = summary.number_or("distance", 0.0);
  r.reason = summary.optional_text("reason").value_or("");
  r.reason_message = summary.optional_text("reason_message").value_or("");
  r.graph_travel_time = summary.number_or("graph_travel_time", r.travel_time);

  if (const pugi::xml_node sc = root.child("scenarios")) {
    const io::XmlElementReader sr(sc, path);
    ScenarioSummary scenario_summary;
    scenario_summary.objective = sr.optional_text("objective").value_or("worst");
    scenario_summary.value = sr.number_or("value", infeasible_time);
    scenario_summary.legs_scenario = sr.optional_text("legs_scenario").value_or("");
    scenario_summary.no_route_scenario = sr.optional_text("no_route_scenario").value_or("");
    for (const pugi::xml_node& s : sc.children("scenario")) {
      const io::XmlElementReader t(s, path);
      scenario_summary.scenarios.push_back({t.required_text("name"), t.number_or("weight", 1.0),
                                   t.number_or("travel_time", infeasible_time),
                                   t.number_or("arrival_time", infeasible_time)});
    }
    r.scenarios = std::move(scenario_summary);
  }
  for (const pugi::xml_node& p : root.child("profiles").children("profile")) {
    const io::XmlElementReader pr(p, path);
    r.profiles.push_back({pr.required_number("climb_to"), pr.required_number("dive_to")});
  }
  for (const pugi::xml_node& l : root.child("route").children("leg")) {
    const io::XmlElementReader lr(l, path);
    Leg leg;
    leg.from = {lr.required_number("from_x"), lr.required_number("from_y")};
    leg.to = {lr.required_number("to_x"), lr.required_number("to_y")};
    leg.depart = lr.number_or("depart", infeasible_time);
    leg.arrive = lr.number_or("arrive", infeasible_time);
    leg.profile = lr.integer_or("profile", -1);
    leg.climb_to = lr.required_number("climb_to");
    leg.dive_to = lr.required_number("dive_to");
    leg.heading_deg = lr.number_or("heading", 0.0);
    leg.ground_speed = lr.number_or("ground_speed", 0.0);
    leg.length = lr.number_or("length", norm(leg.to - leg.from));
    r.legs.push_back(leg);
  }
  return r;
}

std::string result_json(const PlanResult& r, std::span<const DepartureCandidate> departures, double cpu_seconds,
                        int indent) {
  nlohmann::json j;
  j["mission"] = r.mission_name;
  j["status"] = to_string(r.status);
  j["depart_time"] = r.depart_time;
  j["travel_time"] = finite_or_null(r.travel_time);
  if (from_search(r)) j["graph_travel_time"] = finite_or_null(r.graph_travel_time);
  j["arrival_time"] = finite_or_null(r.arrival_time);
  j["distance"] = r.distance;
  if (r.band_change_cost > 0.0) {
    j["band_change_cost"] = r.band_change_cost;
    j["band_changes"] = r.band_changes;
  }
  std::optional<LocalFrame> frame;
  if (r.geo) {
    frame = r.geo->frame();
    j["start_utc"] = format_iso8601_utc(r.geo->start_epoch, 3);
    j["frame_origin"] = {r.geo->origin.lon, r.geo->origin.lat};
    if (std::isfinite(r.arrival_time)) j["arrival_utc"] = format_iso8601_utc(r.geo->start_epoch + r.arrival_time, 3);
  }
  // Geodetic legs give positions as [lon, lat]; cartesian ones as [x, y].
  const auto position = [&](Vec2 p) {
    if (!frame) return point(p);
    const GeoPoint g = frame->to_geo(p);
    return nlohmann::json::array({g.lon, g.lat});
  };
  nlohmann::json legs = nlohmann::json::array();
  for (const Leg& leg : r.legs) {
    legs.push_back({{"from", position(leg.from)},
                    {"to", position(leg.to)},
                    {"depart", finite_or_null(leg.depart)},
                    {"arrive", finite_or_null(leg.arrive)},
                    {"profile", leg.profile},
                    {"climb_to", leg.climb_to},
                    {"dive_to", leg.dive_to},
                    {"heading", leg.heading_deg},
                    {"ground_speed", leg.ground_speed},
                    {"length", leg.length}});
    if (frame) {
      legs.back()["depart_utc"] = utc_or_null(*r.geo, leg.depart);
      legs.back()["arrive_utc"] = utc_or_null(*r.geo, leg.arrive);
      legs.back()["from_xy"] = point(leg.from);
      legs.back()["to_xy"] = point(leg.to);
    }
  }
  j["legs"] = std::move(legs);
  j["stats"] = {{"algorithm", r.stats.algorithm},
                {"executor", r.stats.executor},
                {"level", r.stats.level},
                {"workers", r.stats.workers},
                {"grid_nodes", r.stats.grid_nodes},
                {"nodes_dropped", r.stats.nodes_dropped},
                {"nodes_expanded", r.stats.nodes_expanded},
                {"edges_evaluated", r.stats.edges_evaluated},
                {"profile_evaluations", r.stats.profile_evaluations},
                {"integration_steps", r.stats.integration_steps},
                {"dispatch_rounds", r.stats.dispatch_rounds},
                {"lookahead", r.stats.lookahead},
                {"lookahead_mode", r.stats.lookahead_mode},
                {"lookahead_hits", r.stats.lookahead_hits},
                {"deferred_edges", r.stats.deferred_edges},
                {"recosted_edges", r.stats.recosted_edges},
                {"search_seconds", r.stats.search_seconds},
                {"refine_seconds", r.stats.refine_seconds},
                {"refine_evaluations", r.stats.refine_evaluations},
                {"total_seconds", r.stats.total_seconds}};
  if (cpu_seconds >= 0.0) j["stats"]["cpu_seconds"] = cpu_seconds;
  if (!r.infeasible_legs.empty()) j["infeasible_legs"] = r.infeasible_legs;
  if (r.previous) {
    j["previous_travel_time"] = finite_or_null(r.previous->travel_time);
    if (!std::isfinite(r.previous->travel_time)) {
      j["previous_reason"] = r.previous->reason;
      j["previous_reason_message"] = r.previous->reason_message;
    }
  }
  if (r.straight) {
    j["straight_travel_time"] = finite_or_null(r.straight->travel_time);
    if (!std::isfinite(r.straight->travel_time)) {
      j["straight_reason"] = r.straight->reason;
      j["straight_reason_message"] = r.straight->reason_message;
    }
  }
  if (r.status != SearchStatus::ok) {
    j["reason"] = r.reason.empty() ? nlohmann::json() : nlohmann::json(r.reason);
    j["reason_message"] = r.reason_message.empty() ? nlohmann::json() : nlohmann::json(r.reason_message);
  }
  if (r.scenarios) {
    const ScenarioSummary& sc = *r.scenarios;
    j["objective"] = {{"kind", sc.objective}, {"value", finite_or_null(sc.value)}};
    if (sc.label_cap > 0) {
      // An approximation: no grid route is below lower_bound (unrefined, the
      // optimum lies in [lower_bound, value]; a refined route may undercut it).
      j["objective"]["lower_bound"] = finite_or_null(sc.lower_bound);
      j["objective"]["label_cap"] = sc.label_cap;
      j["objective"]["labels_discarded"] = sc.labels_discarded;
    }
    nlohmann::json list = nlohmann::json::array();
    for (const ScenarioTimes& t : sc.scenarios) {
      list.push_back({{"name", t.name},
                      {"weight", t.weight},
                      {"travel_time", finite_or_null(t.travel_time)},
                      {"arrival_time", finite_or_null(t.arrival_time)}});
    }
    j["scenarios"] = std::move(list);
    j["legs_scenario"] = sc.legs_scenario;
    if (!sc.no_route_scenario.empty()) j["no_route_scenario"] = sc.no_route_scenario;
    j["stats"]["labels_created"] = sc.labels_created;
    j["stats"]["labels_expanded"] = sc.labels_expanded;
    j["stats"]["nodes_labelled"] = sc.nodes_labelled;
    j["stats"]["max_labels_per_node"] = sc.max_labels_per_node;
  }
  if (!departures.empty()) {
    nlohmann::json sweep = nlohmann::json::array();
    for (const DepartureCandidate& c : departures) {
      sweep.push_back({{"depart", c.depart}, {"status", to_string(c.status)}, {"travel_time", finite_or_null(c.travel_time)}});
    }
    j["departure_sweep"] = std::move(sweep);
  }
  return j.dump(indent) + "\n";
}

std::string profiles_json(const std::vector<DiveProfile>& profiles, int indent) {
  nlohmann::json j = nlohmann::json::array();
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    j.push_back({{"index", i}, {"climb_to", profiles[i].climb_to}, {"dive_to", profiles[i].dive_to}});
  }
  return j.dump(indent) + "\n";
}

std::string sample_field_json(const CurrentField& field, const Region& region, const FieldSampling& s,
                              const LocalFrame* frame) {
  if (s.nx < 2 || s.ny < 2) throw InputError("field sampling needs at least 2 x 2 points");
  nlohmann::json j;
  std::vector<double> xs(static_cast<std::size_t>(s.nx));
  std::vector<double> ys(static_cast<std::size_t>(s.ny));
  for (int i = 0; i < s.nx; ++i) xs[i] = region.x_min + (region.x_max - region.x_min) * i / (s.nx - 1);
  for (int k = 0; k < s.ny; ++k) ys[k] = region.y_min + (region.y_max - region.y_min) * k / (s.ny - 1);
  j["x"] = xs;
  j["y"] = ys;
  j["times"] = s.times;
  j["band"] = {s.z_top, s.z_bottom};
  j["model"] = field.model_name();
  if (frame) {
    std::vector<double> lons;
    std::vector<double> lats;
    for (double y : ys) {
      for (double x : xs) {
        const GeoPoint g = frame->to_geo({x, y});
        lons.push_back(g.lon);
        lats.push_back(g.lat);
      }
    }
    j["lon"] = std::move(lons);
    j["lat"] = std::move(lats);
    j["frame_origin"] = {frame->origin().lon, frame->origin().lat};
  }
  // Land (and cells without data, as CMEMS and HYCOM mark land) per lattice point.
  nlohmann::json land = nlohmann::json::array();
  for (double y : ys) {
    for (double x : xs) land.push_back(!field.is_water(x, y));
  }
  j["land"] = std::move(land);
  nlohmann::json us = nlohmann::json::array();
  nlohmann::json vs = nlohmann::json::array();
  for (double t : s.times) {
    nlohmann::json u = nlohmann::json::array();
    nlohmann::json v = nlohmann::json::array();
    for (double y : ys) {
      for (double x : xs) {
        const Vec2 c = field.is_water(x, y) ? field.band_mean(x, y, s.z_top, s.z_bottom, t) : Vec2{NAN, NAN};
        u.push_back(finite_or_null(c.x));
        v.push_back(finite_or_null(c.y));
      }
    }
    us.push_back(std::move(u));
    vs.push_back(std::move(v));
  }
  j["u"] = std::move(us);
  j["v"] = std::move(vs);
  return j.dump() + "\n";
}

}  // namespace auvplan
