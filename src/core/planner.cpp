#include "auvplan/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include <mutex>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "auvplan/diagnose.hpp"
#include "auvplan/error.hpp"
#include "auvplan/times.hpp"
#include "auvplan/refine.hpp"
#include "field/netcdf_field.hpp"
#include "auvplan/bounds.hpp"
#include "parallel/tsan_annotations.hpp"

namespace auvplan {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<double> lower_bounds(const Grid& grid, const CurrentField& field, const Region& region,
                                 double vehicle_speed) {
  // Ground speed never exceeds V + |c|: the backward search of bounds.hpp over
  // edges weighted with the largest current each can meet (tiles about one
  // edge reach wide) is admissible and consistent.
  const double reach = grid.config().spacing * grid.config().sectors;
  const SpeedTiles tiles(field, region, reach);
  // The speed bound, not the tighter bound along the edge: both give the same
  // graph route, but the refinement's budget follows the nodes expanded, so
  // fewer expansions would change the refined route (paper mission: 7.87643
  // instead of 7.87356).
  return graph_lower_bounds(grid, tiles, vehicle_speed, EdgeBound::speed);
}


// The mission's field: an analytic model, or a forecast loaded for the
// mission's region and times (in its frame for geodetic missions).
std::shared_ptr<const CurrentField> make_mission_field(const Mission& m) {
  if (m.current.model != "netcdf") return make_field(m.current);
  field::NetcdfFieldConfig config;
  config.files = m.current.files;
  for (const auto& [role, name] : m.current.variables) config.variables[role] = name;
  config.time_origins = m.current.file_time_origins;
  std::optional<LocalFrame> frame;
  if (m.geodetic) frame.emplace(m.geodetic->origin.lon, m.geodetic->origin.lat);
  config.frame = frame ? &*frame : nullptr;
  config.region = m.region;
  config.time_origin_epoch = m.geodetic ? m.geodetic->start_epoch : m.time_origin_epoch;
  config.time_begin_epoch = config.time_origin_epoch + m.start_time;
  // The travel time is not known before planning: load up to 60 days ahead
  // (clamped to the forecast's end).
  config.time_end_epoch = config.time_begin_epoch + 60.0 * 86400.0;
  config.source = m.current.source;
  config.record = m.current.record;
  return field::load_netcdf_field(config);
}

double band_change_cost(const Mission& m) { return m.guidance ? m.guidance->band_change_cost : 0.0; }

void check_in_water(const Mission& m, const CurrentField& field, Vec2 p, const char* element) {
  if (field.is_water(p.x, p.y)) return;
  std::ostringstream msg;
  msg << m.source << ": <" << element;
  if (m.geodetic) {
    const GeoPoint g = std::string(element) == "start" ? m.geodetic->start : m.geodetic->goal;
    msg.precision(10);
    msg << " lon=\"" << g.lon << "\" lat=\"" << g.lat << "\"";
  } else {
    msg << " x=\"" << p.x << "\" y=\"" << p.y << "\"";
  }
  msg << ">: on land or outside the current data";
  if (!m.current.files.empty()) msg << " of " << m.current.files.front();
  throw InputError(msg.str());
}

}  // namespace

Leg make_leg(const EdgeTraverser& traverser, Vec2 from, Vec2 to, double depart, double arrive, int profile) {
  Leg leg;
  leg.from = from;
  leg.to = to;
  leg.depart = depart;
  leg.arrive = arrive;
  leg.profile = profile;
  leg.length = norm(to - from);
  if (profile < 0) return leg;
  const auto index = static_cast<std::size_t>(profile);
  const DiveProfile band = traverser.band_on_edge(from, to, index).value_or(traverser.profiles()[index]);
  leg.climb_to = band.climb_to;
  leg.dive_to = band.dive_to;
  leg.ground_speed = std::isfinite(arrive) ? leg.length / (arrive - depart) : 0.0;
  if (std::isfinite(depart)) leg.heading_deg = traverser.kinematics(from, to, from, depart, index).heading_deg;
  return leg;
}

// <guidance band_change_cost>: the bands of the route's legs chosen again with
// each change charged (the search and the sweeps do not see the cost; this
// choice is exact for the route's waypoints). Nothing changes when it is 0.
static void charge_band_changes(const EdgeTraverser& traverser, double cost, PlanResult& result) {
  if (!(cost > 0.0) || result.legs.empty() || !std::isfinite(result.arrival_time)) return;
  const std::vector<Vec2> points = route_positions(result);
  TraverseCounters counters;
  const BandChoice choice = choose_bands(traverser, points, result.depart_time, cost, counters);
  result.stats.profile_evaluations += counters.profile_evaluations;
  result.stats.integration_steps += counters.integration_steps;
  result.band_change_cost = cost;
  // With FIFO legs the programme is never later than the legs as they are
  // (they are one of its choices, charged); where rounding says otherwise the
  // legs stay and their changes are charged as they are.
  if (!std::isfinite(choice.arrival())) return;
  result.legs.clear();
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    result.legs.push_back(make_leg(traverser, points[i], points[i + 1], choice.depart[i], choice.arrive[i],
                                   choice.profiles[i]));
  }
  result.band_changes = choice.changes;
  result.arrival_time = choice.arrival();
  result.travel_time = result.arrival_time - result.depart_time;
}

std::vector<DiveProfile> mission_profiles(const Mission& mission, const CurrentField& field) {
  std::vector<DiveProfile> profiles;
  if (mission.dive_profiles) {
    profiles = make_dive_profiles(*mission.dive_profiles);
  } else {
    const DepthRange depths = field.depth_range();
    profiles = {DiveProfile{depths.top, depths.bottom}};
  }
  // The reader checked that there is one speed per profile.
  const std::vector<double>& speeds = mission.vehicle.profile_speeds;
  for (std::size_t p = 0; p < profiles.size() && p < speeds.size(); ++p) profiles[p].speed = speeds[p];
  return profiles;
}

double fastest_speed(const VehicleConfig& vehicle) noexcept {
  double v = vehicle.speed;
  for (const double s : vehicle.profile_speeds) v = std::max(v, s);
  return v;
}

Planner::Planner(Mission mission) : mission_(std::move(mission)) {
  field_ = make_mission_field(mission_);
  check_in_water(mission_, *field_, mission_.start, "start");
  check_in_water(mission_, *field_, mission_.goal, "goal");
  TraverseSettings settings;
  settings.vehicle_speed = mission_.vehicle.speed;
  settings.max_step = mission_.integration.max_step > 0.0 ? mission_.integration.max_step : mission_.grid.spacing;
  settings.tolerance = mission_.integration.tolerance > 0.0 ? mission_.integration.tolerance
                       : mission_.current.model == "netcdf" ? IntegrationConfig::forecast_tolerance
                                                            : IntegrationConfig::analytic_tolerance;
  settings.bottom_margin = mission_.vehicle.bottom_margin;
  settings.min_band = mission_.dive_profiles ? mission_.dive_profiles->z_min_range : 0.0;
  traverser_ = std::make_shared<EdgeTraverser>(field_, mission_profiles(mission_, *field_), settings);
  grid_ = make_grid(mission_.start);
}

std::shared_ptr<const Grid> Planner::make_grid(Vec2 start) const {
  // Vertices on land, without data, or (geodetic) outside the lon/lat region are dropped.
  std::function<bool(Vec2)> navigable;
  if (mission_.geodetic || field_->land_sampling_step() > 0.0) {
    std::optional<LocalFrame> frame;
    if (mission_.geodetic) frame.emplace(mission_.geodetic->origin.lon, mission_.geodetic->origin.lat);
    navigable = [this, frame](Vec2 p) {
      if (frame && !mission_.geodetic->contains(frame->to_geo(p))) return false;
      return field_->is_water(p.x, p.y);
    };
  }
  return std::make_shared<Grid>(mission_.region, mission_.grid, start, mission_.goal, navigable);
}

PlanResult Planner::plan(const PlanRequest& request) const {
  const auto t_total = std::chrono::steady_clock::now();
  std::shared_ptr<const Grid> grid = grid_;
  if (request.start && !(*request.start == mission_.start)) {
    if (!field_->is_water(request.start->x, request.start->y)) {
      throw InputError("replanning start: on land or outside the current data");
    }
    grid = make_grid(*request.start);
  }
  const double depart = request.depart_time.value_or(mission_.start_time);

  std::vector<double> bounds;
  if (mission_.search.algorithm == SearchAlgorithm::astar) {
    bounds = lower_bounds(*grid, *field_, mission_.region, fastest_speed(mission_.vehicle));
  }

  std::unique_ptr<EdgeCostExecutor> own_executor;
  EdgeCostExecutor* executor = request.executor;
  if (executor == nullptr) {
    own_executor = make_local_executor(*traverser_, ExecutorConfig{});
    executor = own_executor.get();
  }
  const TraverseCounters counters_before = executor->counters();
  const std::uint64_t rounds_before = executor->dispatch_rounds();

  const int lookahead = effective_lookahead(executor->config());
  const LookaheadMode lookahead_mode = effective_lookahead_mode(executor->config());
  executor->begin_search(*grid);
  const auto t_search = std::chrono::steady_clock::now();
  const SearchOutcome found =
      time_dependent_search(*grid, grid->start(), grid->goal(), depart, *executor, bounds, request.progress,
                            static_cast<std::size_t>(lookahead), lookahead_mode, request.provisional_margin);
  const double search_seconds = seconds_since(t_search);
  executor->end_search();

  PlanResult result;
  result.mission_name = mission_.name;
  if (mission_.geodetic) result.geo = GeoReference{mission_.geodetic->origin, mission_.geodetic->start_epoch};
  result.status = found.status;
  result.depart_time = depart;
  result.profiles = traverser_->profiles();
  result.stats.nodes_expanded = found.stats.nodes_expanded;
  result.stats.edges_evaluated = found.stats.edges_evaluated;
  result.stats.dispatch_rounds = executor->dispatch_rounds() - rounds_before;
  result.stats.lookahead = lookahead;
  result.stats.lookahead_mode = to_string(lookahead_mode);
  result.stats.lookahead_hits = found.stats.speculative_hits;
  result.stats.deferred_edges = found.stats.deferred_edges;
  result.stats.recosted_edges = found.stats.recosted_edges;
  result.stats.executor = to_string(executor->config().kind);
  result.stats.level = to_string(executor->config().level);
  result.stats.workers = executor->config().kind == ExecutorKind::serial ? 1 : executor->config().workers;
  result.stats.grid_nodes = grid->node_count();
  result.stats.nodes_dropped = grid->blocked_vertices();
  result.stats.algorithm = to_string(mission_.search.algorithm);
  const TraverseCounters counters_after = executor->counters();
  result.stats.profile_evaluations = counters_after.profile_evaluations - counters_before.profile_evaluations;
  result.stats.integration_steps = counters_after.integration_steps - counters_before.integration_steps;
  result.stats.search_seconds = search_seconds;

  // The graph route as a route plan (profiles[i] is the leg out of points[i]).
  RoutePlan graph_route;
  if (found.status == SearchStatus::ok) {
    for (const NodeId v : found.nodes) graph_route.points.push_back(grid->position(v));
    graph_route.times = found.times;
    graph_route.profiles.assign(found.profiles.begin() + 1, found.profiles.end());
  }
  const RoutePlan route =
      request.refine.value_or(mission_.search.refine)
          ? refine(std::move(graph_route), request.routes, *grid, found.stats.nodes_expanded, depart, *executor,
                   result.stats, request.progress)
          : std::move(graph_route);
  result.graph_travel_time = found.status == SearchStatus::ok ? found.times.back() - depart : infeasible_time;
  if (route.feasible()) {
    result.status = SearchStatus::ok;
    for (std::size_t i = 0; i + 1 < route.points.size(); ++i) {
      result.legs.push_back(make_leg(*traverser_, route.points[i], route.points[i + 1], route.times[i],
                                     route.times[i + 1], route.profiles[i]));
      result.distance += result.legs.back().length;
    }
    result.arrival_time = route.times.back();
    result.travel_time = result.arrival_time - depart;
    charge_band_changes(*traverser_, band_change_cost(mission_), result);
  } else {
    result.arrival_time = infeasible_time;
    result.travel_time = infeasible_time;
    if (request.explain) apply_diagnosis(result, diagnose_no_route(*this, *grid, depart));
  }
  result.stats.total_seconds = seconds_since(t_total);
  return result;
}

bool Planner::admissible(Vec2 p) const {
  if (!mission_.region.contains(p)) return false;
  if (mission_.geodetic &&
      !mission_.geodetic->contains(LocalFrame(mission_.geodetic->origin.lon, mission_.geodetic->origin.lat).to_geo(p))) {
    return false;
  }
  return field_->is_water(p.x, p.y);
}

RoutePlan Planner::refine(RoutePlan graph_route, std::span<const std::vector<Vec2>> routes, const Grid& grid,
                          std::uint64_t nodes_expanded, double depart, EdgeCostExecutor& executor,
                          PlanStats& stats, SearchProgress* progress) const {
  const Vec2 start = grid.position(grid.start());
  const auto t_refine = std::chrono::steady_clock::now();
  const WaypointCheck check = [this](Vec2 p) { return admissible(p); };
  std::vector<RoutePlan> starts;
  starts.push_back(std::move(graph_route));
  // The straight line, where its waypoints may be used.
  const std::vector<Vec2> line = straight_line(mission_, start);
  std::uint64_t line_evaluations = 0;
  if (std::all_of(line.begin(), line.end(), check)) {
    starts.push_back(fly_route(line, depart, executor));
    line_evaluations = line.size() - 1;
  }
  for (const std::vector<Vec2>& route : routes) {
    if (route.size() < 2 || !(route.front() == start) || !(route.back() == mission_.goal)) continue;
    if (!std::all_of(route.begin(), route.end(), check)) continue;
    starts.push_back(fly_route(route, depart, executor));
    line_evaluations += route.size() - 1;
  }
  RefineSettings settings;
  // Legs down to a quarter of the grid spacing, or a 64th of the distance
  // where that is longer; at most 3/4 of the edges the plain search would
  // cost for the nodes it expanded (the same on every executor: a refinement
  // edge costs about as much time as a search edge, so the refined plan
  // takes well under twice the unrefined one's time), or 40000 (edge,
  // profile) pairs where that is more (docs/design.md).
  settings.leg_length = std::max(0.25 * mission_.grid.spacing, norm(mission_.goal - start) / 64.0);
  settings.max_evaluations =
      std::max<std::uint64_t>(40000 / traverser_->profile_count(), 3 * nodes_expanded * grid.max_out_degree() / 4);
  // New legs are checked for land twice as finely as the traverser samples it.
  settings.land_step = traverser_->field().land_sampling_step() / 2.0;
  RefineStats refine_stats;
  RoutePlan refined = refine_route(starts, check, settings, executor, &refine_stats, progress);
  stats.refine_evaluations = refine_stats.evaluations + line_evaluations;
  stats.refine_seconds = seconds_since(t_refine);
  return refined;
}

std::vector<Vec2> straight_line(const Mission& mission, std::optional<Vec2> start) {
  const Vec2 from = start.value_or(mission.start);
  const double length = norm(mission.goal - from);
  const auto legs = static_cast<int>(std::max(1.0, std::ceil(length / mission.grid.spacing - 1e-9)));
  std::vector<Vec2> points;
  for (int i = 0; i <= legs; ++i) {
    const double f = static_cast<double>(i) / legs;
    points.push_back(i == legs ? mission.goal : from + f * (mission.goal - from));
  }
  return points;
}

std::vector<double> simulate_route(const EdgeTraverser& traverser, std::span<const Vec2> positions,
                                   std::span<const int> profiles, double depart) {
  if (positions.empty() || profiles.size() + 1 != positions.size()) {
    throw Error(ErrorCode::internal, "simulate_route: one profile per leg is needed");
  }
  std::vector<double> times{depart};
  TraverseCounters counters;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const double t = times.back();
    const double dt = std::isfinite(t) ? traverser.travel_time(positions[i], positions[i + 1], t,
                                                               static_cast<std::size_t>(profiles[i]), counters)
                                       : infeasible_time;
    times.push_back(t + dt);
  }
  return times;
}

std::vector<Vec2> route_positions(const PlanResult& result) {
  std::vector<Vec2> points;
  if (result.legs.empty()) return points;
  points.push_back(result.legs.front().from);
  for (const Leg& leg : result.legs) points.push_back(leg.to);
  return points;
}

PlanResult Planner::evaluate(std::span<const Vec2> waypoints, const EvaluateOptions& options) const {
  const auto t_total = std::chrono::steady_clock::now();
  const std::string source = options.source.empty() ? std::string("route") : options.source;
  const auto where = [&](std::size_t i) {
    std::string text = source + ": ";
    if (i < options.source_lines.size() && options.source_lines[i] > 0) {
      text += "line " + std::to_string(options.source_lines[i]) + ": ";
    }
    return text + "waypoint " + std::to_string(i + 1);
  };
  if (waypoints.size() < 2) throw InputError(source + ": a route needs at least two waypoints");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Vec2 p = waypoints[i];
    const bool inside = mission_.region.contains(p) &&
                        (!mission_.geodetic || mission_.geodetic->contains(LocalFrame(mission_.geodetic->origin.lon,
                                                                                      mission_.geodetic->origin.lat)
                                                                               .to_geo(p)));
    if (!inside) throw InputError(where(i) + " is outside the mission region");
    if (!field_->is_water(p.x, p.y)) throw InputError(where(i) + " is on land or outside the current data");
  }
  // A fixed band gets a traverser of its own (it need not be in the table).
  std::optional<EdgeTraverser> fixed;
  if (options.fixed_profile) fixed.emplace(field_, std::vector<DiveProfile>{*options.fixed_profile}, traverser_->settings());
  const EdgeTraverser& traverser = fixed ? *fixed : *traverser_;

  PlanResult result;
  result.mission_name = mission_.name;
  if (mission_.geodetic) result.geo = GeoReference{mission_.geodetic->origin, mission_.geodetic->start_epoch};
  result.depart_time = options.depart_time.value_or(mission_.start_time);
  result.profiles = traverser.profiles();
  result.stats.algorithm = "evaluate";
  TraverseCounters counters;
  double t = result.depart_time;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Vec2 a = waypoints[i];
    const Vec2 b = waypoints[i + 1];
    if (a == b) throw InputError(where(i + 1) + " coincides with the one before it");
    BestProfile best;
    if (std::isfinite(t)) best = traverser.best(a, b, t, counters);
    if (std::isfinite(t) && !best.feasible() && result.infeasible_legs.empty()) result.infeasible_legs.push_back(i);
    const double arrive = best.feasible() ? t + best.travel_time : infeasible_time;
    result.legs.push_back(make_leg(traverser, a, b, t, arrive, best.profile));
    result.distance += result.legs.back().length;
    t = arrive;
  }
  result.status = result.infeasible_legs.empty() ? SearchStatus::ok : SearchStatus::no_route;
  if (!result.infeasible_legs.empty()) {
    const std::size_t i = result.infeasible_legs.front();
    double remaining = 0.0;
    for (std::size_t k = i; k + 1 < waypoints.size(); ++k) remaining += norm(waypoints[k + 1] - waypoints[k]);
    apply_diagnosis(result, diagnose_leg(*this, waypoints[i], waypoints[i + 1], result.legs[i].depart, remaining));
  }
  result.arrival_time = t;
  result.travel_time = t - result.depart_time;
  if (!fixed && result.status == SearchStatus::ok) charge_band_changes(traverser, band_change_cost(mission_), result);
  result.stats.edges_evaluated = waypoints.size() - 1;
  result.stats.profile_evaluations = counters.profile_evaluations;
  result.stats.integration_steps = counters.integration_steps;
  result.stats.total_seconds = seconds_since(t_total);
  return result;
}

DepartureWindow parse_departure_window(const std::string& text) {
  return parse_departure_window(text, MissionClock{});
}

std::vector<double> departure_times(const DepartureWindow& w) {
  std::vector<double> out;
  // Multiplying (not accumulating) keeps the times exact multiples of the step.
  const auto n = static_cast<long>(std::floor((w.last - w.first) / w.step * (1.0 + 1e-12)));
  for (long i = 0; i <= n; ++i) out.push_back(w.first + static_cast<double>(i) * w.step);
  return out;
}

int best_departure(std::span<const DepartureCandidate> candidates) noexcept {
  int best = -1;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].status != SearchStatus::ok) continue;
    if (best < 0 || candidates[i].travel_time < candidates[static_cast<std::size_t>(best)].travel_time) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<DepartureCandidate> sweep_departures_threads(const Planner& planner, const PlanRequest& base,
                                                         std::span<const double> departures, int workers,
                                                         PlanResult& best) {
  std::vector<PlanResult> results(departures.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  tbb::task_arena arena(std::max(1, workers));
  AUVPLAN_TSAN_BEGIN_ROUND();
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, departures.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          AUVPLAN_TSAN_BEGIN_TASK();
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            PlanRequest request = base;
            request.depart_time = departures[i];
            request.executor = nullptr;  // each search serial: the sweep is the parallel level
            request.progress = nullptr;
            request.explain = false;  // the caller explains a sweep without any route
            results[i] = planner.plan(request);
            if (base.progress) {
              const std::lock_guard<std::mutex> lock(progress_mutex);
              base.progress->on_departures(++done, departures.size());
            }
          }
          AUVPLAN_TSAN_END_TASK();
        },
        tbb::simple_partitioner());
  });
  AUVPLAN_TSAN_END_ROUND();
  std::vector<DepartureCandidate> candidates;
  for (const PlanResult& r : results) candidates.push_back({r.depart_time, r.status, r.travel_time});
  const int index = best_departure(candidates);
  if (index >= 0) best = std::move(results[static_cast<std::size_t>(index)]);
  return candidates;
}

}  // namespace auvplan
