// The Slocum guidance simulation (include/auvplan/guidance.hpp, docs/guidance.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "auvplan/error.hpp"
#include "auvplan/guidance.hpp"

namespace auvplan {
namespace {

// Absolute guard on steps, beyond the time limit: a flight never runs away.
constexpr std::size_t max_steps = 20'000'000;
// Bisection steps locating a waypoint crossing inside one integration step.
constexpr int crossing_iterations = 40;
// A GPS fix counts a waypoint reached within the radius plus this fraction of
// it (a fix's error): a glider that dead-reckons onto the circle with an exact
// estimate is not sent back for the last centimetres.
constexpr double fix_allowance = 0.1;

struct State {
  Vec2 p;  // true position
  Vec2 q;  // dead-reckoned position
};

bool same_band(const DiveProfile& a, const DiveProfile& b) { return a.climb_to == b.climb_to && a.dive_to == b.dive_to; }

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// Velocity through the water: towards `target` from the dead-reckoned q,
// crabbing against the estimate when that is possible; straight at the target
// when it is not (or without correction).
Vec2 water_velocity(Vec2 q, Vec2 target, Vec2 estimate, double speed, bool correct) {
  const Vec2 d = target - q;
  const double n = norm(d);
  if (!(n > 0.0)) return {0.0, 0.0};
  const Vec2 e = (1.0 / n) * d;
  if (correct) {
    const double c_par = dot(estimate, e);
    const double c_perp = cross(e, estimate);
    const double radicand = speed * speed - c_perp * c_perp;
    if (radicand >= 0.0) {
      const double g = c_par + std::sqrt(radicand);
      if (g > 0.0) return (g * e) - estimate;
    }
  }
  return speed * e;
}

struct Dive {
  const CurrentField& field;
  Vec2 target;
  DiveProfile band;
  Vec2 estimate;
  double speed;
  bool correct;

  // One classical RK4 step of (p, q); the heading follows q continuously.
  // Returns false where the current has no value.
  bool step(const State& s, double t, double h, State& out) const {
    const auto rates = [&](const State& x, double tt, Vec2& dp, Vec2& dq) {
      const Vec2 w = water_velocity(x.q, target, estimate, speed, correct);
      const Vec2 c = field.band_mean(x.p.x, x.p.y, band.climb_to, band.dive_to, tt);
      dp = w + c;
      dq = w + estimate;
      return finite(c);
    };
    Vec2 p1, q1, p2, q2, p3, q3, p4, q4;
    bool ok = rates(s, t, p1, q1);
    ok = ok && rates({s.p + (0.5 * h) * p1, s.q + (0.5 * h) * q1}, t + 0.5 * h, p2, q2);
    ok = ok && rates({s.p + (0.5 * h) * p2, s.q + (0.5 * h) * q2}, t + 0.5 * h, p3, q3);
    ok = ok && rates({s.p + h * p3, s.q + h * q3}, t + h, p4, q4);
    out.p = s.p + (h / 6.0) * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
    out.q = s.q + (h / 6.0) * (q1 + 2.0 * q2 + 2.0 * q3 + q4);
    return ok;
  }
};

class Flight {
 public:
  Flight(const CurrentField& field, const GuidanceConfig& config, const GuidedRoute& route, double depart,
         const GuidanceLimits& limits)
      : field_(field), config_(config), route_(route), limits_(limits) {
    result_.model = config.model;
    result_.depart = depart;
    result_.arrivals.resize(route.waypoints.size() - 1);
    t_ = depart;
    state_ = {route.waypoints.front(), route.waypoints.front()};
    segment_start_ = depart;
    const double top = std::max(0.0, field.depth_range().top);
    surface_band_ = {top, top};
    for (std::size_t i = 1; i < route.bands.size(); ++i) {
      if (!same_band(route.bands[i], route.bands[i - 1])) ++result_.band_changes;
    }
    if (config.initial_estimate_forecast) {
      const DiveProfile& b = route.bands.front();
      estimate_ = field.band_mean(state_.p.x, state_.p.y, b.climb_to, b.dive_to, depart);
      if (!finite(estimate_)) estimate_ = {0.0, 0.0};
    }
  }

  GuidedFlight run() {
    while (!done_) {
      if (!dive()) break;
    }
    return std::move(result_);
  }

 private:
  [[nodiscard]] double speed_of(std::size_t leg) const {
    return route_.speeds.empty() || !(route_.speeds[leg] > 0.0) ? limits_.vehicle_speed : route_.speeds[leg];
  }
  [[nodiscard]] std::size_t last() const { return route_.waypoints.size() - 1; }

  bool fail(const char* reason, const std::string& message) {
    result_.reason = reason;
    result_.reason_message = message;
    result_.surfacings.push_back({t_, state_.p, state_.q, t_, state_.p, estimate_, "stopped", active_});
    done_ = true;
    return false;
  }

  // Whether the true position is admissible; fails the flight otherwise.
  bool check_position(Vec2 p) {
    if (limits_.region && !limits_.region->contains(p)) return fail("outside_region", "the glider left the region");
    if (!field_.is_water(p.x, p.y)) return fail("land", "the glider ran onto land (or out of the data)");
    return true;
  }

  bool check_time() {
    if (t_ >= limits_.time_limit) {
      return fail("time_limit", "the glider had not reached the goal when the forecast (time limit) ended");
    }
    if (++result_.steps > max_steps) return fail("time_limit", "the flight took more steps than allowed");
    return true;
  }

  // One underwater segment, ended by the surface interval, a waypoint or a band change.
  bool dive() {
    segment_start_ = t_;
    state_.q = state_.p;  // a fresh GPS fix
    const double interval_end = t_ + config_.surface_interval;
    const bool correct = config_.current_correction;
    for (;;) {
      const std::size_t leg = active_ - 1;
      const double speed = speed_of(leg);
      const Dive d{field_, route_.waypoints[active_], route_.bands[leg], estimate_, speed, correct};
      // Steps short against the surface interval and the waypoint radius, so a
      // crossing of the radius is not stepped over.
      const double pace = speed + norm(estimate_) + 1e-300;
      const double h_max = std::min(config_.surface_interval / 64.0, 0.25 * config_.waypoint_radius / pace);
      const double h = std::min({h_max, interval_end - t_, limits_.time_limit - t_});
      if (!check_time()) return false;
      State next;
      if (!d.step(state_, t_, h, next)) return fail("outside_data", "the current has no value on the glider's way");
      const double radius = config_.waypoint_radius;
      const Vec2 target = route_.waypoints[active_];
      if (norm(next.q - target) <= radius) {
        // Where inside this step the dead reckoning crossed the radius.
        double lo = 0.0, hi = h;
        State at = next;
        for (int i = 0; i < crossing_iterations; ++i) {
          const double mid = 0.5 * (lo + hi);
          State s;
          (void)d.step(state_, t_, mid, s);
          if (norm(s.q - target) <= radius) {
            hi = mid;
            at = s;
          } else {
            lo = mid;
          }
        }
        state_ = at;
        t_ += hi;
        if (!check_position(state_.p)) return false;
        if (active_ == last()) return surface("goal");
        result_.arrivals[leg] = {t_, norm(state_.p - target), false};
        ++active_;
        if (!same_band(route_.bands[active_ - 1], route_.bands[leg])) return surface("band_change");
        if (config_.surface_at_waypoints) return surface("waypoint");
        continue;
      }
      state_ = next;
      t_ += h;
      if (!check_position(state_.p)) return false;
      if (t_ >= interval_end) return surface("interval");
    }
  }

  // At the surface: the GPS fix, the new current estimate, the drift.
  bool surface(const char* why) {
    GuidedSurfacing s;
    s.time = t_;
    s.position = state_.p;
    s.dead_reckoned = state_.q;
    s.reason = why;
    const double dived = t_ - segment_start_;
    // Dead reckoning included the old estimate: the fix's error is what it missed.
    if (dived > 0.0) estimate_ = estimate_ + (1.0 / dived) * (state_.p - state_.q);
    s.current_estimate = estimate_;
    // The fix: every waypoint now within the radius counts as reached.
    while (active_ <= last() &&
           norm(state_.p - route_.waypoints[active_]) <= (1.0 + fix_allowance) * config_.waypoint_radius) {
      result_.arrivals[active_ - 1] = {t_, norm(state_.p - route_.waypoints[active_]), true};
      ++active_;
    }
    if (active_ > last()) {
      s.reason = "goal";
      s.active_waypoint = last();
      s.dive_time = t_;
      s.dive_position = state_.p;
      result_.surfacings.push_back(s);
      result_.reached = true;
      result_.arrival = t_;
      result_.travel_time = t_ - result_.depart;
      done_ = true;
      return false;
    }
    if (s.reason == std::string("goal")) s.reason = "goal_missed";
    s.active_waypoint = active_;
    // Drift with the surface current.
    const Dive drift{field_, state_.p, surface_band_, {0.0, 0.0}, 0.0, false};
    const double end = t_ + config_.surface_time;
    const double h_max = std::max(config_.surface_time / 8.0, 1e-300);
    while (t_ < end) {
      if (!check_time()) return false;
      const double h = std::min({h_max, end - t_, limits_.time_limit - t_});
      State next;
      if (!drift.step(state_, t_, h, next)) return fail("outside_data", "the surface current has no value");
      state_ = next;
      t_ = h == end - t_ ? end : t_ + h;
      if (!check_position(state_.p)) return false;
    }
    result_.time_at_surface += config_.surface_time;
    s.dive_time = t_;
    s.dive_position = state_.p;
    result_.surfacings.push_back(s);
    return true;
  }

  const CurrentField& field_;
  const GuidanceConfig& config_;
  const GuidedRoute& route_;
  const GuidanceLimits& limits_;
  GuidedFlight result_;
  State state_;
  double t_ = 0.0;
  double segment_start_ = 0.0;
  Vec2 estimate_{0.0, 0.0};
  DiveProfile surface_band_;
  std::size_t active_ = 1;
  bool done_ = false;
};

void check_inputs(const GuidanceConfig& c, const GuidedRoute& route, const GuidanceLimits& limits) {
  const auto bad = [](const std::string& what) { throw InputError("guidance: " + what); };
  if (route.waypoints.size() < 2) bad("the route needs at least 2 waypoints (its start and one more)");
  if (route.bands.size() != route.waypoints.size() - 1) bad("one band per leg is needed");
  if (!route.speeds.empty() && route.speeds.size() != route.bands.size()) bad("one speed per leg is needed");
  for (const double v : route.speeds) {
    if (!(v >= 0.0) || !std::isfinite(v)) bad("leg speeds must be >= 0 (0: the vehicle's speed)");
  }
  if (!(limits.vehicle_speed > 0.0) || !std::isfinite(limits.vehicle_speed)) {
    bad("the vehicle speed must be > 0");
  }
  if (!(c.surface_interval > 0.0) || !std::isfinite(c.surface_interval)) bad("surface_interval must be > 0");
  if (!(c.surface_time >= 0.0) || !std::isfinite(c.surface_time)) bad("surface_time must be >= 0");
  if (!(c.waypoint_radius > 0.0) || !std::isfinite(c.waypoint_radius)) bad("waypoint_radius must be > 0");
  if (std::isnan(limits.time_limit)) bad("the time limit is not a number");
}

}  // namespace

const char* to_string(GuidanceModel model) noexcept {
  switch (model) {
    case GuidanceModel::ideal: return "ideal";
    case GuidanceModel::slocum: return "slocum";
  }
  return "";
}

GuidedFlight fly_guided(const CurrentField& field, const GuidanceConfig& config, const GuidedRoute& route,
                        double depart, const GuidanceLimits& limits) {
  const auto start = std::chrono::steady_clock::now();
  check_inputs(config, route, limits);
  Flight flight(field, config, route, depart, limits);
  GuidedFlight f = flight.run();
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

}  // namespace auvplan
