// The planner over <scenarios>: one Planner per scenario, the robust search on
// the first scenario's grid, and results with every scenario's times.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>

#include "auvplan/bounds.hpp"
#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/scenarios.hpp"
#include "scenarios/robust_refiner.hpp"

namespace auvplan {
namespace {

// Labels per node when evaluate chooses a route's profiles.
constexpr std::size_t evaluate_label_cap = 64;
// The incumbent's profiles chosen along its waypoints: a few labels per
// waypoint suffice for a bound (an approximation is still a route).
constexpr std::size_t incumbent_label_cap = 4;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A route as a graph: node i links to node i + 1 only.
class ChainGraph final : public SearchGraph {
 public:
  explicit ChainGraph(std::size_t nodes) : nodes_(nodes) {}
  std::size_t node_count() const override { return nodes_; }
  std::size_t max_out_degree() const override { return 1; }
  std::size_t out_edges(NodeId u, std::span<NodeId> heads) const override {
    if (u + 1 >= nodes_) return 0;
    heads[0] = u + 1;
    return 1;
  }

 private:
  std::size_t nodes_;
};

// The same vertices at the same places: then a route on one grid is a route
// on the other, and a scenario's own optimum bounds every route of the first.
bool same_vertices(const Grid& a, const Grid& b) {
  if (a.node_count() != b.node_count() || a.start() != b.start() || a.goal() != b.goal()) return false;
  for (NodeId v = 0; v < a.node_count(); ++v) {
    if (!(a.position(v) == b.position(v)) || a.is_blocked(v) != b.is_blocked(v)) return false;
  }
  return true;
}

}  // namespace

std::size_t scenario_lookahead(const ExecutorConfig& config) noexcept {
  if (config.lookahead > 0) return static_cast<std::size_t>(config.lookahead);
  return config.kind == ExecutorKind::serial ? 1 : default_scenario_lookahead;
}

Mission scenario_mission(const Mission& mission, std::size_t k) {
  if (!mission.scenarios || k >= mission.scenarios->scenarios.size()) {
    throw Error(ErrorCode::internal, "scenario_mission: no such scenario");
  }
  Mission single = mission;
  single.current = mission.scenarios->scenarios[k].current;
  single.scenarios.reset();
  return single;
}

ScenarioPlanner::ScenarioPlanner(Mission mission) : mission_(std::move(mission)) {
  if (!mission_.scenarios) throw InputError(mission_.source + ": the mission has no <scenarios>");
  const std::vector<Scenario>& scenarios = mission_.scenarios->scenarios;
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    // The robust search works on the graph: its incumbent and its per-scenario
    // checks are graph routes too (a refined one could undercut every graph route).
    Mission single = scenario_mission(mission_, k);
    single.search.refine = false;
    planners_.push_back(std::make_unique<Planner>(std::move(single)));
    weights_.push_back(scenarios[k].weight);
    const std::vector<DiveProfile>& mine = planners_.back()->profiles();
    const std::vector<DiveProfile>& first = planners_.front()->profiles();
    bool same = mine.size() == first.size();
    for (std::size_t p = 0; same && p < mine.size(); ++p) {
      same = mine[p].climb_to == first[p].climb_to && mine[p].dive_to == first[p].dive_to;
    }
    if (!same) {
      throw InputError(scenarios[k].current.source +
                       ": its depth range gives another dive-profile table than the first scenario's; "
                       "give the mission a <dive_profiles> element");
    }
    same_grids_ = same_grids_ && same_vertices(planners_.back()->grid(), planners_.front()->grid());
  }
}

ScenarioPlanner::~ScenarioPlanner() = default;

double ScenarioPlanner::memory_margin() const noexcept {
  double margin = 0.0;
  for (const auto& p : planners_) margin = std::max(margin, fifo_margin(p->traverser().settings()));
  return margin;
}

std::vector<const EdgeTraverser*> ScenarioPlanner::traversers() const {
  std::vector<const EdgeTraverser*> out;
  for (const auto& p : planners_) out.push_back(&p->traverser());
  return out;
}

PlanResult ScenarioPlanner::finish(const std::vector<Vec2>& positions, const std::vector<int>& profiles,
                                   const std::vector<double>& times, double depart) const {
  const std::size_t K = planners_.size();
  const std::vector<Scenario>& scenarios = mission_.scenarios->scenarios;
  PlanResult result;
  result.mission_name = mission_.name;
  if (mission_.geodetic) result.geo = GeoReference{mission_.geodetic->origin, mission_.geodetic->start_epoch};
  result.depart_time = depart;
  result.profiles = planners_.front()->profiles();
  ScenarioSummary summary;
  summary.objective = to_string(mission_.scenarios->objective);
  std::vector<double> arrivals(K);
  const std::size_t last = positions.size() - 1;
  std::size_t latest = 0;
  for (std::size_t k = 0; k < K; ++k) {
    arrivals[k] = times[last * K + k];
    summary.scenarios.push_back({scenarios[k].name, scenarios[k].weight, arrivals[k] - depart, arrivals[k]});
    if (arrivals[k] > arrivals[latest]) latest = k;
  }
  summary.value = objective_value(mission_.scenarios->objective, weights_, arrivals);
  summary.legs_scenario = scenarios[latest].name;
  const EdgeTraverser& traverser = *traversers()[latest];
  for (std::size_t i = 0; i + 1 < positions.size(); ++i) {
    const double t0 = times[i * K + latest];
    const double t1 = times[(i + 1) * K + latest];
    result.legs.push_back(make_leg(traverser, positions[i], positions[i + 1], t0, t1, profiles[i]));
    result.distance += result.legs.back().length;
    if (std::isfinite(t0) && !std::isfinite(t1) && result.infeasible_legs.empty()) result.infeasible_legs.push_back(i);
  }
  result.arrival_time = arrivals[latest];
  result.travel_time = arrivals[latest] - depart;
  result.status = std::isfinite(summary.value) ? SearchStatus::ok : SearchStatus::no_route;
  result.scenarios = std::move(summary);
  return result;
}

PlanResult ScenarioPlanner::plan(const ScenarioRequest& request) const {
  const auto t_total = std::chrono::steady_clock::now();
  const std::size_t K = planners_.size();
  const std::shared_ptr<const Grid> own_grid = request.start ? grid_from(*request.start) : nullptr;
  const Grid& grid = own_grid ? *own_grid : planners_.front()->grid();
  const Vec2 start = grid.position(grid.start());
  const double depart = request.depart_time.value_or(mission_.start_time);

  RobustSearchOptions options;
  options.memory_margin = memory_margin();
  options.objective = mission_.scenarios->objective;
  options.weights = weights_;
  options.profiles = profiles().size();
  options.max_labels_per_node = request.max_labels_per_node;
  options.progress = request.progress;
  std::unique_ptr<ScenarioExecutor> own_executor;
  ScenarioExecutor* executor = request.executor;
  if (executor == nullptr) {
    own_executor = make_scenario_executor(traversers(), ExecutorConfig{});
    executor = own_executor.get();
  }
  const TraverseCounters before = executor->counters();
  options.lookahead = scenario_lookahead(executor->config());
  // The single-scenario plans (incumbent, no-route check) on the same kind
  // of executor: bit-identical to serial, and not a serial phase.
  const auto plan_single = [&](std::size_t k, const PlanRequest& single_request) {
    PlanRequest r = single_request;
    std::unique_ptr<EdgeCostExecutor> single_executor;
    if (executor->config().kind == ExecutorKind::threads) {
      single_executor = make_local_executor(traverser(k), executor->config());
      r.executor = single_executor.get();
    }
    return planners_[k]->plan(r);
  };

  if (mission_.search.algorithm == SearchAlgorithm::astar) {
    // As the plain search: the graph bound of bounds.hpp, per scenario (each
    // on its own, so spread over the workers).
    options.lower_bounds.resize(grid.node_count() * K);
    const std::size_t slots = grid.node_count() * grid.max_out_degree();
    // Each edge's own bound only skips flights, so a grid too large for the
    // table (over 256 MiB: e.g. a million nodes, 3 sectors, K = 10) goes without.
    constexpr std::size_t edge_bound_budget = std::size_t{256} << 20;  // bytes
    const bool edge_bounds = slots * K <= edge_bound_budget / sizeof(double);
    if (edge_bounds) options.edge_lower_bounds.resize(slots * K);
    const double reach = grid.config().spacing * grid.config().sectors;
    const std::vector<DepthRange> bands = profile_bands(profiles());
    executor->for_each(K, [&](std::size_t k) {
      const SpeedTiles tiles(planners_[k]->field(), mission_.region, reach, 96, bands);
      const std::vector<double> bound = graph_lower_bounds(grid, tiles, fastest_speed(mission_.vehicle));
      for (NodeId v = 0; v < grid.node_count(); ++v) options.lower_bounds[static_cast<std::size_t>(v) * K + k] = bound[v];
      if (!edge_bounds) return;
      const std::vector<double> edge = edge_lower_bounds(grid, tiles, fastest_speed(mission_.vehicle));
      for (std::size_t i = 0; i < slots; ++i) options.edge_lower_bounds[i * K + k] = edge[i];
    });
  }

  std::vector<Vec2> positions(grid.node_count());
  for (NodeId v = 0; v < grid.node_count(); ++v) positions[v] = grid.position(v);
  executor->begin_search(positions);

  // Each scenario's own optimum on the graph, where the incumbent planned it.
  std::vector<double> own_arrival;
  if (request.incumbent && K > 1) {
    // The scenarios' own optima in turn, until one can be flown in all. In
    // parallel, as many at once as there are workers (each plan serial), the
    // first in order that serves taken: the incumbent of the serial order.
    const bool parallel = executor->config().kind == ExecutorKind::threads;
    const std::size_t width = parallel ? static_cast<std::size_t>(std::max(1, executor->config().workers)) : 1;
    std::vector<double> value(K, infeasible_time);
    std::vector<char> cannot(K, 0);  // no own optimum: then no robust route exists either
    own_arrival.assign(K, -infeasible_time);
    bool stop = false;
    for (std::size_t first = 0; first < K && !stop; first += width) {
      const std::size_t count = std::min(width, K - first);
      executor->for_each(count, [&](std::size_t i) {
        const std::size_t j = first + i;
        PlanRequest single;
        single.depart_time = depart;
        single.progress = width == 1 ? request.progress : nullptr;  // not told from several threads
        single.start = start;
        single.explain = false;
        const PlanResult own = planners_[j]->plan(single);
        if (own.status != SearchStatus::ok) {
          cannot[j] = 1;
          return;
        }
        own_arrival[j] = own.arrival_time;
        // Flown with its own profiles in every scenario; where that serves,
        // its waypoints with profiles chosen for all scenarios at once (a
        // graph route too) may serve better: the lower bound prunes more.
        const std::vector<Vec2> route = route_positions(own);
        std::vector<int> legs;
        for (const Leg& leg : own.legs) legs.push_back(leg.profile);
        std::vector<double> arrivals;
        for (std::size_t k = 0; k < K; ++k) arrivals.push_back(simulate_route(traverser(k), route, legs, depart).back());
        value[j] = objective_value(options.objective, weights_, arrivals);
        if (!(value[j] < infeasible_time)) return;
        const RobustSearchOutcome chosen = route_profiles(route, depart, nullptr, incumbent_label_cap);
        if (chosen.status == SearchStatus::ok) {
          value[j] = std::min(value[j], objective_value(options.objective, weights_,
                                                        {chosen.times.data() + chosen.times.size() - K, K}));
        }
      });
      for (std::size_t j = first; j < first + count && !stop; ++j) {
        if (cannot[j]) {
          stop = true;
        } else if (value[j] < infeasible_time) {
          options.incumbent = value[j];
          stop = true;
        }
        // The bound below takes the own optima that the serial order plans,
        // not those a wider chunk planned beyond it: the same on any executor.
        if (stop) std::fill(own_arrival.begin() + static_cast<std::ptrdiff_t>(j + 1), own_arrival.end(), -infeasible_time);
      }
    }
  }

  const std::vector<double> departs(K, depart);
  const auto t_search = std::chrono::steady_clock::now();
  const RobustSearchOutcome found = robust_search(grid, grid.start(), grid.goal(), departs, *executor, options);
  executor->end_search();
  const double search_seconds = seconds_since(t_search);

  std::optional<RobustRoute> route;
  if (found.status == SearchStatus::ok) {
    route = RobustRoute{{}, std::vector<int>(found.profiles.begin() + 1, found.profiles.end()), found.times};
    for (const NodeId v : found.nodes) route->points.push_back(grid.position(v));
  }
  PlanStats refine_stats;
  if (request.refine.value_or(mission_.search.refine)) {
    // The extra starting routes (as Planner::refine takes them): the best of
    // them and the graph route is refined, so the result is no worse than any.
    const auto objective_of = [&](const RobustRoute& r) {
      return objective_value(mission_.scenarios->objective, weights_,
                             {r.times.data() + r.times.size() - K, K});
    };
    for (const std::vector<Vec2>& points : request.routes) {
      if (points.size() < 2 || !(points.front() == start) || !(points.back() == mission_.goal)) continue;
      const bool usable = std::all_of(points.begin(), points.end(), [this](Vec2 p) {
        return std::all_of(planners_.begin(), planners_.end(), [p](const auto& pl) { return pl->admissible(p); });
      });
      if (!usable) continue;
      RobustSearchOutcome chosen = route_profiles(points, depart, nullptr, evaluate_label_cap);
      if (chosen.status != SearchStatus::ok) continue;
      RobustRoute other{points, std::vector<int>(chosen.profiles.begin() + 1, chosen.profiles.end()),
                        std::move(chosen.times)};
      if (!route || objective_of(other) < objective_of(*route)) route = std::move(other);
    }
    if (route) route = refine(*route, depart, refine_stats);
  }
  PlanResult result;
  if (route) {
    result = finish(route->points, route->profiles, route->times, depart);
    result.stats.refine_seconds = refine_stats.refine_seconds;
    result.stats.refine_evaluations = refine_stats.refine_evaluations;
    result.graph_travel_time = infeasible_time;
    if (found.status == SearchStatus::ok) {
      // The graph route's travel time, as finish() counts it: the latest scenario's.
      double latest = -infeasible_time;
      for (std::size_t k = 0; k < K; ++k) latest = std::max(latest, found.times[found.times.size() - K + k]);
      result.graph_travel_time = latest - depart;
    }
  } else {
    result.mission_name = mission_.name;
    if (mission_.geodetic) result.geo = GeoReference{mission_.geodetic->origin, mission_.geodetic->start_epoch};
    result.depart_time = depart;
    result.profiles = profiles();
    result.arrival_time = result.travel_time = infeasible_time;
    ScenarioSummary summary;
    summary.objective = to_string(mission_.scenarios->objective);
    for (const Scenario& s : mission_.scenarios->scenarios) summary.scenarios.push_back({s.name, s.weight});
    // Name the first scenario in which not even its own optimum exists.
    for (std::size_t k = 0; k < K && summary.no_route_scenario.empty(); ++k) {
      PlanRequest single;
      single.depart_time = depart;
      single.progress = request.progress;
      single.start = start;
      single.explain = false;
      if (plan_single(k, single).status != SearchStatus::ok) {
        summary.no_route_scenario = mission_.scenarios->scenarios[k].name;
      }
    }
    result.scenarios = std::move(summary);
  }
  ScenarioSummary& summary = *result.scenarios;
  summary.lower_bound = found.lower_bound;
  if (found.status == SearchStatus::ok && found.lower_bound < found.objective) {
    // A graph route flown in scenario k arrives no earlier than k's own
    // optimum on that graph (the plain search is exact over routes and any
    // profile per leg), and no earlier than depart + h_k(start) in any case:
    // a bound the capped search's own (the least discarded key) may be far below.
    std::vector<double> earliest(K, depart);
    for (std::size_t k = 0; k < K; ++k) {
      if (!options.lower_bounds.empty()) earliest[k] += options.lower_bounds[grid.start() * K + k];
      if (same_grids_ && !own_grid && k < own_arrival.size()) earliest[k] = std::max(earliest[k], own_arrival[k]);
    }
    summary.lower_bound = std::min(found.objective, std::max(found.lower_bound,
                                                             objective_value(options.objective, weights_, earliest)));
  }
  summary.label_cap = request.max_labels_per_node;
  summary.labels_discarded = found.stats.labels_discarded;
  summary.labels_created = found.stats.labels_created;
  summary.labels_expanded = found.stats.labels_expanded;
  summary.nodes_labelled = found.stats.nodes_labelled;
  summary.max_labels_per_node = found.stats.max_labels_per_node;
  const TraverseCounters after = executor->counters();
  result.stats.nodes_expanded = found.stats.labels_expanded;
  result.stats.edges_evaluated = found.stats.evaluations;
  result.stats.dispatch_rounds = found.stats.batches;
  result.stats.profile_evaluations = after.profile_evaluations - before.profile_evaluations;
  result.stats.integration_steps = after.integration_steps - before.integration_steps;
  result.stats.grid_nodes = grid.node_count();
  result.stats.nodes_dropped = grid.blocked_vertices();
  result.stats.algorithm = std::string(to_string(mission_.search.algorithm)) + "-pareto";
  result.stats.executor = to_string(executor->config().kind);
  result.stats.workers = executor->config().kind == ExecutorKind::serial ? 1 : executor->config().workers;
  result.stats.lookahead = static_cast<int>(options.lookahead);
  result.stats.search_seconds = search_seconds;
  result.stats.total_seconds = seconds_since(t_total);
  return result;
}

std::shared_ptr<const Grid> ScenarioPlanner::grid_from(Vec2 start) const {
  if (start == mission_.start) return nullptr;
  for (std::size_t k = 0; k < planners_.size(); ++k) {
    if (!planners_[k]->field().is_water(start.x, start.y)) {
      throw InputError("replanning start: on land or outside the current data of scenario '" +
                       mission_.scenarios->scenarios[k].name + "'");
    }
  }
  // As Planner builds its grid: vertices on land, without data or (geodetic)
  // outside the lon/lat region are dropped, in the first scenario's field.
  const Planner& first = *planners_.front();
  std::function<bool(Vec2)> navigable;
  if (mission_.geodetic || first.field().land_sampling_step() > 0.0) {
    std::optional<LocalFrame> frame;
    if (mission_.geodetic) frame.emplace(mission_.geodetic->origin.lon, mission_.geodetic->origin.lat);
    navigable = [this, frame, &first](Vec2 p) {
      if (frame && !mission_.geodetic->contains(frame->to_geo(p))) return false;
      return first.field().is_water(p.x, p.y);
    };
  }
  return std::make_shared<Grid>(mission_.region, mission_.grid, start, mission_.goal, navigable);
}

RobustSearchOutcome ScenarioPlanner::route_profiles(const std::vector<Vec2>& positions, double depart,
                                                    TraverseCounters* counters, std::size_t max_labels) const {
  const ChainGraph chain(positions.size());
  const std::unique_ptr<ScenarioExecutor> executor = make_scenario_executor(traversers(), ExecutorConfig{});
  executor->begin_search(positions);
  RobustSearchOptions search;
  search.memory_margin = memory_margin();
  search.objective = mission_.scenarios->objective;
  search.weights = weights_;
  search.profiles = profiles().size();
  search.max_labels_per_node = max_labels;
  const std::vector<double> departs(planners_.size(), depart);
  RobustSearchOutcome found =
      robust_search(chain, 0, static_cast<NodeId>(positions.size() - 1), departs, *executor, search);
  if (counters) *counters = executor->counters();
  return found;
}

RobustRoute ScenarioPlanner::refine(const RobustRoute& graph, double depart, PlanStats& stats) const {
  const auto t_refine = std::chrono::steady_clock::now();
  const std::size_t K = planners_.size();
  const WaypointCheck admissible = [this](Vec2 p) {
    return std::all_of(planners_.begin(), planners_.end(), [p](const auto& planner) { return planner->admissible(p); });
  };
  const ProfileChooser choose = [&](const std::vector<Vec2>& points) -> std::optional<RobustRoute> {
    // Pareto sets along a long chain grow without bound: capped, the choice
    // is approximate, and kept only where it gains.
    RobustSearchOutcome found = route_profiles(points, depart, nullptr, 8);
    if (found.status != SearchStatus::ok) return std::nullopt;
    return RobustRoute{points, std::vector<int>(found.profiles.begin() + 1, found.profiles.end()),
                       std::move(found.times)};
  };
  // As the single-scenario refinement (Planner::refine): legs down to a
  // quarter of the grid spacing or a 64th of the distance; the budget in
  // one-profile flights, 40000 in each scenario.
  RefineSettings settings;
  const Vec2 start = graph.points.front();
  settings.leg_length = std::max(0.25 * mission_.grid.spacing, norm(mission_.goal - start) / 64.0);
  settings.max_evaluations = 40000 * K;
  const std::vector<const EdgeTraverser*> all = traversers();
  // Half the finest land sampling of the scenarios' fields (Planner::refine).
  for (const EdgeTraverser* t : all) {
    const double step = t->field().land_sampling_step() / 2.0;
    if (step > 0.0 && (settings.land_step == 0.0 || step < settings.land_step)) settings.land_step = step;
  }
  RobustRefineStats refine_stats;
  RobustRoute refined = refine_robust_route(graph, all, mission_.scenarios->objective, weights_, admissible, settings,
                                            choose, &refine_stats);
  stats.refine_evaluations = refine_stats.flights;
  stats.refine_seconds = seconds_since(t_refine);
  return refined;
}

PlanResult ScenarioPlanner::evaluate(std::span<const Vec2> waypoints, std::span<const int> profiles,
                                     const EvaluateOptions& options) const {
  const auto t_total = std::chrono::steady_clock::now();
  const std::size_t K = planners_.size();
  if (options.fixed_profile) {
    throw InputError("evaluate --profile: not available for missions with <scenarios> (the route's own or the "
                     "robust profiles are flown)");
  }
  // Each scenario's own evaluation checks the waypoints (region, water) with
  // the usual messages, and says whether the route can be flown there at all.
  std::vector<PlanResult> own;
  for (std::size_t k = 0; k < K; ++k) own.push_back(planners_[k]->evaluate(waypoints, options));
  const double depart = options.depart_time.value_or(mission_.start_time);
  const std::string source = options.source.empty() ? std::string("route") : options.source;
  const std::size_t P = planners_.front()->profiles().size();
  const std::vector<Vec2> positions(waypoints.begin(), waypoints.end());

  std::vector<int> legs(profiles.begin(), profiles.end());
  std::vector<double> times(positions.size() * K, infeasible_time);
  double lower_bound = infeasible_time;  // of the objective, when the profiles are chosen
  std::uint64_t evaluations = 0;
  TraverseCounters counters;
  if (!legs.empty()) {
    if (legs.size() + 1 != positions.size()) {
      throw InputError(source + ": " + std::to_string(legs.size()) + " leg profiles for " +
                       std::to_string(positions.size() - 1) + " legs");
    }
    for (std::size_t i = 0; i < legs.size(); ++i) {
      if (legs[i] < 0 || static_cast<std::size_t>(legs[i]) >= P) {
        throw InputError(source + ": leg " + std::to_string(i + 1) + " has profile " + std::to_string(legs[i]) +
                         ", not one of the mission's " + std::to_string(P) + " profiles");
      }
    }
    for (std::size_t k = 0; k < K; ++k) {
      const std::vector<double> t = simulate_route(traverser(k), positions, legs, depart);
      for (std::size_t i = 0; i < t.size(); ++i) times[i * K + k] = t[i];
    }
    evaluations = legs.size() * K;
  } else {
    // Pareto sets along a long route grow without bound (a refined route has
    // a hundred legs): capped, the choice may miss the best profiles, and the
    // result's lower_bound says by how much at most.
    const RobustSearchOutcome found = route_profiles(positions, depart, &counters, evaluate_label_cap);
    evaluations = found.stats.evaluations;
    lower_bound = found.lower_bound;
    if (found.status == SearchStatus::ok) {
      legs.assign(found.profiles.begin() + 1, found.profiles.end());
      times = found.times;
    } else {
      // No one profile per leg serves every scenario: report the first
      // scenario that cannot fly the route, with its own best profiles.
      std::size_t worst = 0;
      for (std::size_t k = 0; k < K; ++k) {
        if (own[k].status != SearchStatus::ok) {
          worst = k;
          break;
        }
      }
      const bool cannot_fly = own[worst].status != SearchStatus::ok;
      PlanResult result = std::move(own[worst]);
      ScenarioSummary summary;
      summary.objective = to_string(mission_.scenarios->objective);
      for (std::size_t k = 0; k < K; ++k) {
        const Scenario& s = mission_.scenarios->scenarios[k];
        summary.scenarios.push_back({s.name, s.weight});
      }
      summary.legs_scenario = mission_.scenarios->scenarios[worst].name;
      if (cannot_fly) summary.no_route_scenario = summary.legs_scenario;
      result.status = SearchStatus::no_route;
      result.arrival_time = result.travel_time = infeasible_time;
      result.scenarios = std::move(summary);
      result.stats.total_seconds = seconds_since(t_total);
      return result;
    }
  }
  PlanResult result = finish(positions, legs, times, depart);
  if (result.status != SearchStatus::ok) result.scenarios->no_route_scenario = result.scenarios->legs_scenario;
  result.scenarios->lower_bound = std::min(result.scenarios->value, lower_bound);
  result.stats.algorithm = "evaluate";
  result.stats.edges_evaluated = evaluations;
  result.stats.profile_evaluations = counters.profile_evaluations;
  result.stats.integration_steps = counters.integration_steps;
  result.stats.total_seconds = seconds_since(t_total);
  return result;
}

}  // namespace auvplan
