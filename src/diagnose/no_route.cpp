#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "auvplan/diagnose.hpp"
#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/times.hpp"
#include "field/netcdf_field.hpp"

namespace auvplan {
namespace {

std::string fmt(double v, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << v;
  return out.str();
}

// "lon 13.2012 lat 67.1034" (geodetic) or "x 3.2 y -1.5".
std::string place(const Mission& m, Vec2 p) {
  if (m.geodetic) {
    const GeoPoint g = LocalFrame(m.geodetic->origin.lon, m.geodetic->origin.lat).to_geo(p);
    return "lon " + fmt(g.lon, 4) + " lat " + fmt(g.lat, 4);
  }
  std::ostringstream out;
  out << "x " << p.x << " y " << p.y;
  return out.str();
}

// "2016-02-04T12:00Z (t = 172800 s)" with a UTC origin, else "t = 12.5".
std::string when(const Mission& m, double t) {
  const MissionClock clock = mission_clock(m);
  std::ostringstream out;
  if (clock.epoch_of_zero) {
    out << format_mission_time(t, clock) << " (t = " << t << " s)";
  } else {
    out << "t = " << t;
  }
  return out.str();
}

bool inside_region(const Mission& m, Vec2 p) {
  if (!m.region.contains(p)) return false;
  if (!m.geodetic) return true;
  return m.geodetic->contains(LocalFrame(m.geodetic->origin.lon, m.geodetic->origin.lat).to_geo(p));
}

// How far one profile gets along a -> b from t0 and why it stops there.
struct ProfileWalk {
  double reached = -1.0;  // arc length (length units); -1: the band does not fit the edge
  NoRouteReason reason = NoRouteReason::none;
  Vec2 where;
  double t = 0.0;         // time there
  double across = 0.0;    // |current across the track| there
  double along = 0.0;     // current along the track there
  double speed = 0.0;     // the profile's speed through water
};

ProfileWalk walk(const Planner& planner, Vec2 a, Vec2 b, double t0, std::size_t profile,
                 const std::optional<std::pair<double, double>>& range) {
  const EdgeTraverser& traverser = planner.traverser();
  const CurrentField& field = planner.field();
  const Mission& m = planner.mission();
  ProfileWalk w;
  const std::optional<DiveProfile> band = traverser.band_on_edge(a, b, profile);
  if (!band) {
    w.reason = NoRouteReason::land;
    return w;
  }
  // The profile's own speed (<vehicle profile_speeds> or <band_speed>), else the vehicle's.
  const double own = traverser.profiles()[profile].speed;
  const double V = own > 0.0 ? own : traverser.settings().vehicle_speed;
  w.speed = V;
  const double length = norm(b - a);
  const Vec2 e = (1.0 / length) * (b - a);
  constexpr int steps = 200;
  const double ds = length / steps;
  double t = t0;
  for (int k = 0; k <= steps; ++k) {
    const double s = ds * k;
    const Vec2 p = a + (s / length) * (b - a);
    w.reached = s;
    w.where = p;
    w.t = t;
    const Vec2 c = field.band_mean(p.x, p.y, band->climb_to, band->dive_to, t);
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) {
      if (!inside_region(m, p)) w.reason = NoRouteReason::outside_region;
      else if (!field.is_water(p.x, p.y)) w.reason = NoRouteReason::land;
      else if (range && t > range->second) w.reason = NoRouteReason::forecast_ends;
      else w.reason = NoRouteReason::outside_data;
      return w;
    }
    const double along = dot(c, e);
    const double across = cross(e, c);
    w.across = std::abs(across);
    w.along = along;
    const double radicand = V * V - across * across;
    if (radicand < 0.0 || along + std::sqrt(radicand) <= 0.0) {
      w.reason = NoRouteReason::current_too_strong;
      return w;
    }
    const double g = along + std::sqrt(radicand);
    t += ds / g;
  }
  // The coarse walk gets through where the integration did not: the pace is at
  // the limit somewhere on the edge.
  w.reason = NoRouteReason::current_too_strong;
  return w;
}

std::string reason_text(const Planner& planner, const ProfileWalk& w, const std::optional<std::pair<double, double>>& range) {
  const Mission& m = planner.mission();
  const double V = w.speed > 0.0 ? w.speed : planner.traverser().settings().vehicle_speed;
  switch (w.reason) {
    case NoRouteReason::land:
      if (w.reached < 0.0) return "land, or water too shallow for every dive profile and the bottom margin, on the way";
      return "land or cells without data at " + place(m, w.where);
    case NoRouteReason::forecast_ends:
      return "the forecast ends at " + when(m, range ? range->second : w.t) + ", before the vehicle gets past " +
             place(m, w.where);
    case NoRouteReason::outside_region:
      return "the way leaves the mission region at " + place(m, w.where);
    case NoRouteReason::outside_data:
      return "the current has no data at " + place(m, w.where) + " at " + when(m, w.t);
    case NoRouteReason::current_too_strong: {
      std::ostringstream out;
      out.precision(4);
      const char* unit = mission_clock(m).seconds_per_unit ? " m/s" : "";
      if (w.across >= V) {
        out << "the current across the track (" << w.across << unit << ") is at least the vehicle's speed (" << V
            << unit << "): crab limit at " << place(m, w.where);
      } else {
        out << "the current against the track (" << -w.along << unit << ") stalls the vehicle (speed " << V << unit
            << ") at " << place(m, w.where);
      }
      out << " at " << when(m, w.t);
      return out.str();
    }
    default:
      return "";
  }
}

// The walk of the profile that gets furthest (ties: the lower index).
ProfileWalk furthest_walk(const Planner& planner, Vec2 a, Vec2 b, double t,
                          const std::optional<std::pair<double, double>>& range) {
  ProfileWalk best;
  for (std::size_t p = 0; p < planner.traverser().profile_count(); ++p) {
    const ProfileWalk w = walk(planner, a, b, t, p, range);
    if (p == 0 || w.reached > best.reached) best = w;
  }
  return best;
}

double speed_bound(const Planner& planner) {
  return fastest_speed(planner.mission().vehicle) + planner.field().speed_bound(planner.mission().region);
}

NoRouteDiagnosis forecast_ends(const Planner& planner, double earliest, double end, const std::string& detail) {
  const Mission& m = planner.mission();
  NoRouteDiagnosis d;
  d.reason = NoRouteReason::forecast_ends;
  d.earliest_arrival = earliest;
  d.forecast_end = end;
  d.message = "the forecast ends at " + when(m, end) + "; the earliest possible arrival is " + when(m, earliest) +
              " (distance / (vehicle speed + strongest current))" + detail;
  return d;
}

// Costs edges as the planner's serial executor does, without cut-offs, and
// keeps the infeasible ones for the diagnosis.
class RecordingCosts final : public EdgeCostBatch {
 public:
  struct Failed {
    NodeId from, to;
    double depart;
  };
  RecordingCosts(const Planner& planner, const Grid& grid) : planner_(planner), grid_(grid) {}
  void evaluate(std::span<const EdgeTask> tasks, std::span<EdgeCost> costs) override {
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const EdgeTask& task = tasks[i];
      const BestProfile best =
          planner_.traverser().best(grid_.position(task.from), grid_.position(task.to), task.depart, counters_);
      costs[i] = best.feasible() ? EdgeCost{task.depart + best.travel_time, best.profile} : EdgeCost{};
      if (!best.feasible()) failed.push_back({task.from, task.to, task.depart});
    }
  }
  std::vector<Failed> failed;

 private:
  const Planner& planner_;
  const Grid& grid_;
  TraverseCounters counters_;
};

// Breadth-first over the grid's edges that some profile can fly as far as
// land and bottom go (time and current aside).
bool reachable_through_water(const Planner& planner, const Grid& grid) {
  const EdgeTraverser& traverser = planner.traverser();
  std::vector<char> seen(grid.node_count(), 0);
  std::vector<NodeId> queue{grid.start()};
  std::vector<NodeId> heads(grid.max_out_degree());
  seen[grid.start()] = 1;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const NodeId u = queue[k];
    if (u == grid.goal()) return true;
    const std::size_t n = grid.out_edges(u, heads);
    for (std::size_t i = 0; i < n; ++i) {
      const NodeId v = heads[i];
      if (seen[v]) continue;
      const Vec2 a = grid.position(u);
      const Vec2 b = grid.position(v);
      bool flyable = false;
      if (!traverser.environment(a, b).crosses_land) {
        for (std::size_t p = 0; p < traverser.profile_count() && !flyable; ++p) {
          flyable = traverser.band_on_edge(a, b, p).has_value();
        }
      }
      if (flyable) {
        seen[v] = 1;
        queue.push_back(v);
      }
    }
  }
  return false;
}

}  // namespace

const char* to_string(NoRouteReason reason) noexcept {
  switch (reason) {
    case NoRouteReason::none: return "";
    case NoRouteReason::forecast_ends: return "forecast_ends";
    case NoRouteReason::land: return "land";
    case NoRouteReason::current_too_strong: return "current_too_strong";
    case NoRouteReason::outside_region: return "outside_region";
    case NoRouteReason::outside_data: return "outside_data";
    case NoRouteReason::unreachable_goal: return "unreachable_goal";
  }
  return "";
}

std::optional<std::pair<double, double>> forecast_time_range(const Planner& planner) {
  const auto* netcdf = dynamic_cast<const field::NetcdfField*>(&planner.field());
  if (netcdf == nullptr || netcdf->info().steady || netcdf->info().record_epochs.empty()) return std::nullopt;
  const MissionClock clock = mission_clock(planner.mission());
  const double zero = clock.epoch_of_zero.value_or(0.0);
  const double unit = clock.seconds_per_unit.value_or(1.0);
  const auto& epochs = netcdf->info().record_epochs;
  return std::pair{(epochs.front() - zero) / unit, (epochs.back() - zero) / unit};
}

void check_in_forecast(const Planner& planner, double t, const std::string& what) {
  const auto range = forecast_time_range(planner);
  if (!range || (t >= range->first && t <= range->second)) return;
  const Mission& m = planner.mission();
  throw InputError(what + ": " + when(m, t) + " is outside the forecast, which covers " + when(m, range->first) +
                   " .. " + when(m, range->second));
}

NoRouteDiagnosis diagnose_leg(const Planner& planner, Vec2 a, Vec2 b, double t, double remaining) {
  const auto range = forecast_time_range(planner);
  NoRouteDiagnosis d;
  const double earliest = t + remaining / speed_bound(planner);
  if (range && earliest > range->second) return forecast_ends(planner, earliest, range->second, "");
  const ProfileWalk w = furthest_walk(planner, a, b, t, range);
  d.reason = w.reason;
  d.message = reason_text(planner, w, range);
  if (w.reached >= 0.0) d.where = w.where;
  if (w.reason == NoRouteReason::forecast_ends) {
    return forecast_ends(planner, earliest, range->second, "; this leg reaches " + place(planner.mission(), w.where) +
                                                               " when the forecast ends");
  }
  return d;
}

NoRouteDiagnosis diagnose_no_route(const Planner& planner, const Grid& grid, double depart) {
  const Mission& m = planner.mission();
  const auto range = forecast_time_range(planner);
  const Vec2 start = grid.position(grid.start());
  const Vec2 goal = grid.position(grid.goal());
  const double earliest = depart + norm(goal - start) / speed_bound(planner);
  if (range && earliest > range->second) return forecast_ends(planner, earliest, range->second, "");

  // The goal needs an edge into it through water.
  std::vector<NodeId> heads(grid.max_out_degree());
  bool goal_in_water = false;
  bool goal_has_edges = false;
  for (NodeId u = 0; u < grid.node_count() && !goal_in_water; ++u) {
    if (grid.is_blocked(u)) continue;
    const std::size_t n = grid.out_edges(u, heads);
    for (std::size_t i = 0; i < n && !goal_in_water; ++i) {
      if (heads[i] != grid.goal()) continue;
      goal_has_edges = true;
      for (std::size_t p = 0; p < planner.traverser().profile_count(); ++p) {
        if (planner.traverser().band_on_edge(grid.position(u), goal, p)) goal_in_water = true;
      }
    }
  }
  const std::string grid_text = " (grid spacing " + fmt(m.grid.spacing, m.geodetic ? 0 : 3) + ", " +
                                std::to_string(m.grid.sectors) + " sectors)";
  if (!goal_in_water) {
    NoRouteDiagnosis d;
    d.reason = NoRouteReason::unreachable_goal;
    d.where = goal;
    d.message = std::string(goal_has_edges ? "every grid edge into the goal crosses land or water too shallow for the dive profiles"
                                           : "no grid vertex near the goal is in water") +
                grid_text + ": move the goal or use a finer grid";
    return d;
  }

  // Land first: is the goal reachable at all through water, whatever the time?
  if (!reachable_through_water(planner, grid)) {
    NoRouteDiagnosis d;
    d.reason = NoRouteReason::land;
    d.message = "no path through water joins the start and the goal on this grid (land, cells without data or "
                "water too shallow for the dive profiles in between)" + grid_text;
    return d;
  }

  RecordingCosts costs(planner, grid);
  const SearchOutcome outcome = time_dependent_search(grid, grid.start(), grid.goal(), depart, costs);
  if (outcome.status == SearchStatus::ok || costs.failed.empty()) return {};
  // The failed edges whose heads are nearest the goal say what stops the vehicle.
  std::vector<RecordingCosts::Failed> failed = costs.failed;
  std::stable_sort(failed.begin(), failed.end(), [&](const auto& x, const auto& y) {
    return norm(goal - grid.position(x.to)) < norm(goal - grid.position(y.to));
  });
  failed.resize(std::min<std::size_t>(failed.size(), 24));
  std::map<NoRouteReason, int> votes;
  std::vector<ProfileWalk> walks;
  for (const auto& f : failed) {
    walks.push_back(furthest_walk(planner, grid.position(f.from), grid.position(f.to), f.depart, range));
    ++votes[walks.back().reason];
  }
  NoRouteReason top = walks.front().reason;
  for (const auto& [reason, count] : votes) {
    if (count > votes[top]) top = reason;
  }
  const ProfileWalk& w = *std::find_if(walks.begin(), walks.end(), [&](const ProfileWalk& x) { return x.reason == top; });
  NoRouteDiagnosis d;
  d.reason = top;
  if (w.reached >= 0.0) d.where = w.where;
  if (top == NoRouteReason::forecast_ends) {
    return forecast_ends(planner, earliest, range->second, "; the search ran out of forecast time near " + place(m, w.where));
  }
  d.message = reason_text(planner, w, range);
  if (top == NoRouteReason::land) d.message = "land lies between the start and the goal" + grid_text + ": nearest stop, " + d.message;
  return d;
}

StraightLineTime fly_straight_line(const Planner& planner, std::optional<Vec2> start, double depart) {
  return fly_comparison_route(planner, straight_line(planner.mission(), start), depart, "the straight line");
}

StraightLineTime fly_comparison_route(const Planner& planner, std::span<const Vec2> waypoints, double depart,
                                      const std::string& source) {
  StraightLineTime line;
  EvaluateOptions options;
  options.depart_time = depart;
  options.source = source;
  try {
    const PlanResult flown = planner.evaluate(waypoints, options);
    line.travel_time = flown.status == SearchStatus::ok ? flown.travel_time : infeasible_time;
    line.reason = flown.reason;
    line.reason_message = flown.reason_message;
  } catch (const InputError& e) {
    // evaluate refuses waypoints out of the region or not in the water.
    const std::string what = e.what();
    line.travel_time = infeasible_time;
    line.reason = what.find("outside the mission region") != std::string::npos ? "outside_region" : "land";
    line.reason_message = what;
  }
  return line;
}

void apply_diagnosis(PlanResult& result, const NoRouteDiagnosis& diagnosis) {
  result.reason = to_string(diagnosis.reason);
  result.reason_message = diagnosis.message;
}

}  // namespace auvplan
