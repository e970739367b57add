// The planner: builds the field, the dive profiles, the grid and the traverser of
// a mission once (immutable, shareable), and plans routes with them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "auvplan/mission.hpp"
#include "auvplan/parallel.hpp"
#include "auvplan/refine.hpp"
#include "auvplan/search.hpp"
#include "auvplan/traverse.hpp"

namespace auvplan {

struct Leg {
  Vec2 from;                  // length units
  Vec2 to;                    // length units
  double depart = 0.0;        // time units
  double arrive = 0.0;        // time units
  int profile = -1;           // index into PlanResult::profiles
  double climb_to = 0.0;      // m
  double dive_to = 0.0;       // m
  double heading_deg = 0.0;   // heading through water at departure, degrees clockwise from north
  double ground_speed = 0.0;  // mean speed over ground, length / (arrive - depart)
  double length = 0.0;        // length units
};

struct PlanStats {
  std::uint64_t nodes_expanded = 0;
  std::uint64_t edges_evaluated = 0;
  std::uint64_t profile_evaluations = 0;
  std::uint64_t integration_steps = 0;
  std::uint64_t dispatch_rounds = 0;  // batches of work handed out
  int lookahead = 1;                  // expansions costed per batch (parallel.hpp)
  std::string lookahead_mode = "batch";  // "batch" | "window" (search.hpp)
  std::uint64_t lookahead_hits = 0;   // expansions whose costs came from an earlier batch
  std::uint64_t deferred_edges = 0;   // edges past a provisional cut-off, put back in the queue (search.hpp)
  std::uint64_t recosted_edges = 0;   // deferred edges costed again
  std::uint64_t grid_nodes = 0;
  std::uint64_t nodes_dropped = 0;  // grid vertices on land, outside the data or outside the lon/lat region
  std::string algorithm;
  std::string executor = "serial";
  std::string level = "expansion";
  int workers = 1;
  double search_seconds = 0.0;  // wall time of the search alone (s)
  double refine_seconds = 0.0;  // wall time of the refinement (s); 0 when it is off
  std::uint64_t refine_evaluations = 0;  // edges costed by the refinement (each with every profile)
  double total_seconds = 0.0;   // wall time of the whole plan call, set-up included (s)
};

/// Where a geodetic result lives on the Earth: its frame and its time origin.
struct GeoReference {
  GeoPoint origin;           // centre of the LocalFrame (degrees)
  double start_epoch = 0.0;  // time 0 of the result, seconds since 1970-01-01T00:00:00Z
  [[nodiscard]] LocalFrame frame() const { return LocalFrame(origin.lon, origin.lat); }
};

/// A route flown by Planner::evaluate beside a planned one (the straight line
/// from start to goal; when replanning, the rest of the route being flown), so
/// a user sees when the planned route is not the better one.
struct StraightLineTime {
  double travel_time = 0.0;    // time units; infinity when the line cannot be flown
  std::string reason;          // infeasible: a code of diagnose.hpp
  std::string reason_message;
};

/// One scenario's times of a route planned or flown over several scenarios.
struct ScenarioTimes {
  std::string name;
  double weight = 1.0;                   // normalised (dimensionless)
  double travel_time = infeasible_time;  // time units; infinite when the route cannot be flown there
  double arrival_time = infeasible_time; // time units
};

/// What a route over <scenarios> adds to a result (include/auvplan/scenarios.hpp).
struct ScenarioSummary {
  std::string objective;               // "worst" | "expected"
  double value = infeasible_time;      // the objective of the arrivals (an arrival time, time units)
  std::vector<ScenarioTimes> scenarios;
  std::string legs_scenario;           // whose times the legs show: the one that arrives last
  std::string no_route_scenario;       // no route: a scenario without a route of its own (empty: each
                                       // has one, but none serves them all)
  /// No route over the scenarios has an objective below this (time units):
  /// `value` when the search is exact; lower with a label cap (the gap it may leave).
  double lower_bound = infeasible_time;
  std::uint64_t label_cap = 0;         // labels kept per node; 0: exact search
  std::uint64_t labels_discarded = 0;  // labels the cap dropped
  std::uint64_t labels_created = 0;    // search statistics (zero for evaluations)
  std::uint64_t labels_expanded = 0;
  std::uint64_t nodes_labelled = 0;
  std::uint64_t max_labels_per_node = 0;
};

struct PlanResult {
  SearchStatus status = SearchStatus::no_route;
  std::optional<GeoReference> geo;  // set for geodetic missions: positions are frame metres, times seconds
  std::string mission_name;
  double depart_time = 0.0;    // time units
  double arrival_time = 0.0;   // time units; infinity when there is no route
  double travel_time = 0.0;    // arrival_time - depart_time
  /// The graph search's travel time (time units), before refinement;
  /// infinity when the graph has no route. Equal to travel_time when unrefined.
  double graph_travel_time = 0.0;
  double distance = 0.0;       // sum of leg lengths (length units)
  std::vector<Leg> legs;
  std::vector<DiveProfile> profiles;
  /// <guidance band_change_cost> (time units; 0: none): the legs' bands were
  /// chosen with each change charged this (choose_bands, refine.hpp), and a
  /// leg after a change departs this much after the arrival before it.
  double band_change_cost = 0.0;
  std::size_t band_changes = 0;  // changes charged (0 when band_change_cost is 0)
  PlanStats stats;
  /// Evaluations only: the first leg that cannot be flown (its arrive and those
  /// after it are infinite); empty when every leg is feasible.
  std::vector<std::size_t> infeasible_legs;
  /// Why there is no route (status no_route): a code of diagnose.hpp
  /// ("forecast_ends", "land", ...) and a message; empty when there is a route.
  std::string reason;
  std::string reason_message;
  std::optional<StraightLineTime> straight;  // set by fly_straight_line (diagnose.hpp) when asked for
  /// Replanning with the route being flown: the rest of it from the new start
  /// (rest_of_route, refine.hpp), flown by fly_comparison_route when asked for.
  std::optional<StraightLineTime> previous;
  /// Missions with <scenarios>: the objective and every scenario's times.
  std::optional<ScenarioSummary> scenarios;
};

/// The points a route passes: the first leg's start, then every leg's end
/// (frame coordinates); empty when there is no route.
[[nodiscard]] std::vector<Vec2> route_positions(const PlanResult& result);

/// How Planner::evaluate flies a given route.
struct EvaluateOptions {
  std::optional<DiveProfile> fixed_profile;  // fly every leg on this band (m); default: the best profile per leg
  std::optional<double> depart_time;         // overrides the mission's start time (time units)
  std::string source;                        // the route's file, for messages
  std::vector<std::size_t> source_lines;     // line of each waypoint in it (1-based), when known
};

/// What plan() uses unless told otherwise (see PlanRequest).
inline constexpr double default_provisional_margin = 0.05;

/// Optional knobs of one planning call.
struct PlanRequest {
  std::optional<double> depart_time;  // overrides the mission's start time (time units)
  std::optional<Vec2> start;          // overrides the mission's start position (length units)
  EdgeCostExecutor* executor = nullptr;  // null: a serial executor of the planner's own
  SearchProgress* progress = nullptr;    // told how far the search has got
  bool explain = true;                   // no route: find the reason (diagnose.hpp; a second search)
  std::optional<bool> refine;            // overrides the mission's <search refine>
  /// The search's provisional cut-off: the slack of its guess at the goal's
  /// arrival (dimensionless; 0: no deferred edges), time_dependent_search in
  /// search.hpp. The route and times do not depend on it, only the work.
  double provisional_margin = default_provisional_margin;
  /// More starting routes for the refinement (frame coordinates, each from the
  /// plan's start to the goal; others are ignored): e.g. the rest of the route
  /// being flown when replanning, so the new route is never slower than it.
  std::vector<std::vector<Vec2>> routes;
};

class Planner {
 public:
  /// Builds everything the mission needs. Throws InputError on invalid missions.
  explicit Planner(Mission mission);

  [[nodiscard]] PlanResult plan(const PlanRequest& request = {}) const;

  /// Re-simulates a route through `waypoints` (frame coordinates) under the
  /// mission's field, with the same result format as plan(): status ok when
  /// every leg is feasible, no_route with infeasible_legs otherwise. Throws
  /// InputError when a waypoint is outside the region or not in the water.
  [[nodiscard]] PlanResult evaluate(std::span<const Vec2> waypoints, const EvaluateOptions& options = {}) const;

  [[nodiscard]] const Mission& mission() const noexcept { return mission_; }
  [[nodiscard]] const CurrentField& field() const noexcept { return *field_; }
  [[nodiscard]] std::shared_ptr<const CurrentField> shared_field() const noexcept { return field_; }
  [[nodiscard]] const EdgeTraverser& traverser() const noexcept { return *traverser_; }
  [[nodiscard]] const Grid& grid() const noexcept { return *grid_; }
  [[nodiscard]] const std::vector<DiveProfile>& profiles() const noexcept { return traverser_->profiles(); }
  /// Whether a free waypoint (frame coordinates) may be used: as a grid vertex
  /// may (region, lon/lat region, water).
  [[nodiscard]] bool admissible(Vec2 p) const;

 private:
  [[nodiscard]] std::shared_ptr<const Grid> make_grid(Vec2 start) const;
  [[nodiscard]] RoutePlan refine(RoutePlan graph_route, std::span<const std::vector<Vec2>> routes, const Grid& grid,
                                 std::uint64_t nodes_expanded, double depart, EdgeCostExecutor& executor,
                                 PlanStats& stats, SearchProgress* progress) const;

  Mission mission_;
  std::shared_ptr<const CurrentField> field_;
  std::shared_ptr<const EdgeTraverser> traverser_;
  std::shared_ptr<const Grid> grid_;
};

/// A departure-time sweep: departures first, first + step, ... <= last (time units).
struct DepartureWindow {
  double first = 0.0;
  double last = 0.0;
  double step = 1.0;  // > 0
};
/// Parses "T0:T1:DT" in plain mission time units (times.hpp has the full syntax). Throws InputError.
[[nodiscard]] DepartureWindow parse_departure_window(const std::string& text);
/// The departure times of a window (at most 100000).
[[nodiscard]] std::vector<double> departure_times(const DepartureWindow& window);

struct DepartureCandidate {
  double depart = 0.0;                    // time units
  SearchStatus status = SearchStatus::no_route;
  double travel_time = infeasible_time;   // time units
};

/// Index of the best candidate: least travel time, ties to the earliest
/// departure; -1 when none has a route.
[[nodiscard]] int best_departure(std::span<const DepartureCandidate> candidates) noexcept;

/// The missions level on shared memory: one serial search per departure, on
/// `workers` threads. Returns the candidates and, in `best`, the best plan.
/// `base` supplies everything but the departure time (e.g. a replanning start);
/// its `progress`, when set, is told of each finished departure (on_departures).
[[nodiscard]] std::vector<DepartureCandidate> sweep_departures_threads(const Planner& planner, const PlanRequest& base,
                                                                       std::span<const double> departures,
                                                                       int workers, PlanResult& best);

/// The profiles a mission uses: Table I from its <dive_profiles>, or one band
/// spanning the field's depth range when it has none.
[[nodiscard]] std::vector<DiveProfile> mission_profiles(const Mission& mission, const CurrentField& field);

/// A leg as results report it: the band actually flown (the dive-to depth may
/// be clipped by the bottom), the heading through water at departure and the
/// mean ground speed (0, and no heading, where the times are infinite).
[[nodiscard]] Leg make_leg(const EdgeTraverser& traverser, Vec2 from, Vec2 to, double depart, double arrive,
                           int profile);

/// The straight line from the mission's start (or `start`) to its goal, cut
/// into legs no longer than the grid spacing so each leg can take its own best
/// profile: the waypoints `auvplan evaluate --straight` flies with evaluate().
[[nodiscard]] std::vector<Vec2> straight_line(const Mission& mission, std::optional<Vec2> start = std::nullopt);

/// Re-simulates a route with fixed profiles, one per leg (profiles[i] is used from
/// positions[i] to positions[i+1]): the arrival time at each position when leaving
/// positions[0] at `depart`. Times after an infeasible leg are infinite.
[[nodiscard]] std::vector<double> simulate_route(const EdgeTraverser& traverser, std::span<const Vec2> positions,
                                                 std::span<const int> profiles, double depart);

}  // namespace auvplan
