// The invariants every planned route must satisfy, checked by the scenario
// tests on each route they plan: it starts at the start and ends at the goal,
// legs are contiguous and their times increase, profiles and lengths are
// consistent, re-simulating it reproduces every arrival bit for bit, and each
// leg's profile is the best for its edge at its departure time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "auvplan/auvplan.hpp"

namespace auvplan::testing {

inline bool near_point(Vec2 a, Vec2 b, double tolerance) {
  return std::abs(a.x - b.x) <= tolerance && std::abs(a.y - b.y) <= tolerance;
}

inline void check_route_invariants(const Planner& planner, const PlanResult& r, Vec2 start, double depart) {
  const Mission& m = planner.mission();
  ASSERT_EQ(r.status, SearchStatus::ok);
  ASSERT_FALSE(r.legs.empty());
  EXPECT_EQ(r.depart_time, depart);
  EXPECT_EQ(r.mission_name, m.name);
  ASSERT_EQ(r.profiles.size(), planner.profiles().size());
  for (std::size_t i = 0; i < r.profiles.size(); ++i) {
    EXPECT_EQ(r.profiles[i].climb_to, planner.profiles()[i].climb_to);
    EXPECT_EQ(r.profiles[i].dive_to, planner.profiles()[i].dive_to);
  }
  // A start or goal on a vertex is snapped to it (within 1e-9 spacing).
  const double snap = 1e-9 * m.grid.spacing + 1e-15 * (std::abs(start.x) + std::abs(start.y) + 1.0);
  const double snap_goal = 1e-9 * m.grid.spacing + 1e-15 * (std::abs(m.goal.x) + std::abs(m.goal.y) + 1.0);
  EXPECT_TRUE(near_point(r.legs.front().from, start, snap))
      << "first leg starts at (" << r.legs.front().from.x << ", " << r.legs.front().from.y << ")";
  EXPECT_TRUE(near_point(r.legs.back().to, m.goal, snap_goal))
      << "last leg ends at (" << r.legs.back().to.x << ", " << r.legs.back().to.y << ")";
  EXPECT_EQ(r.legs.front().depart, depart);

  double distance = 0.0;
  std::vector<Vec2> positions{r.legs.front().from};
  std::vector<int> profiles;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& leg = r.legs[i];
    SCOPED_TRACE("leg " + std::to_string(i));
    if (i + 1 < r.legs.size()) {
      EXPECT_EQ(leg.to, r.legs[i + 1].from);
      EXPECT_EQ(leg.arrive, r.legs[i + 1].depart);
    }
    EXPECT_TRUE(std::isfinite(leg.arrive));
    EXPECT_GT(leg.arrive, leg.depart);
    EXPECT_FALSE(leg.from == leg.to);
    ASSERT_GE(leg.profile, 0);
    ASSERT_LT(static_cast<std::size_t>(leg.profile), r.profiles.size());
    EXPECT_EQ(leg.climb_to, r.profiles[static_cast<std::size_t>(leg.profile)].climb_to);
    EXPECT_EQ(leg.dive_to, r.profiles[static_cast<std::size_t>(leg.profile)].dive_to);
    EXPECT_EQ(leg.length, norm(leg.to - leg.from));
    EXPECT_EQ(leg.ground_speed, leg.length / (leg.arrive - leg.depart));
    EXPECT_GE(leg.heading_deg, 0.0);
    EXPECT_LT(leg.heading_deg, 360.0);
    EXPECT_TRUE(m.region.contains(leg.to));
    distance += leg.length;
    positions.push_back(leg.to);
    profiles.push_back(leg.profile);
  }
  EXPECT_EQ(r.distance, distance);
  EXPECT_EQ(r.arrival_time, r.legs.back().arrive);
  EXPECT_EQ(r.travel_time, r.arrival_time - r.depart_time);

  // Re-simulating with the same profiles reproduces every arrival bit for bit.
  const std::vector<double> times = simulate_route(planner.traverser(), positions, profiles, depart);
  ASSERT_EQ(times.size(), r.legs.size() + 1);
  EXPECT_EQ(times.front(), depart);
  for (std::size_t i = 0; i < r.legs.size(); ++i) EXPECT_EQ(times[i + 1], r.legs[i].arrive) << "leg " << i;

  EXPECT_GT(r.stats.integration_steps, 0u);

  // Each leg's profile is the best one for that edge at that departure time.
  TraverseCounters counters;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const Leg& leg = r.legs[i];
    const BestProfile best = planner.traverser().best(leg.from, leg.to, leg.depart, counters);
    EXPECT_EQ(best.profile, leg.profile) << "leg " << i;
    EXPECT_EQ(leg.depart + best.travel_time, leg.arrive) << "leg " << i;
  }
}

inline void check_route_invariants(const Planner& planner, const PlanResult& r) {
  check_route_invariants(planner, r, planner.mission().start, planner.mission().start_time);
}

// The kernel integrates several profiles of an edge in lockstep: each time
// and step count must be that of integrating the profile alone, bit for bit,
// with no cut-off and with one between the fastest and slowest profile.
struct LockstepCounts {
  int finite = 0;  // feasible profiles without a cut-off
  int cut = 0;     // of those, the ones the cut-off stopped
};
inline LockstepCounts expect_lockstep_equals_alone(const EdgeTraverser& tr, Vec2 a, Vec2 b, double t0) {
  LockstepCounts counts;
  const std::size_t n = tr.profile_count();
  const auto run = [&](std::size_t first, std::size_t count, double cutoff, double* out) {
    TraverseCounters c;
    tr.travel_times(a, b, t0, first, {out, count}, c, cutoff);
    return c.integration_steps;
  };
  std::vector<double> all(n);
  const std::uint64_t together = run(0, n, infeasible_time, all.data());
  double lo = infeasible_time;
  double hi = 0.0;
  for (double t : all) {
    if (std::isfinite(t)) lo = std::min(lo, t), hi = std::max(hi, t);
  }
  const double cutoff = lo < hi ? t0 + 0.5 * (lo + hi) : infeasible_time;
  std::vector<double> all_cut(n);
  const std::uint64_t together_cut = run(0, n, cutoff, all_cut.data());
  std::uint64_t alone_steps = 0;
  std::uint64_t alone_cut_steps = 0;
  for (std::size_t p = 0; p < n; ++p) {
    double alone = 0.0;
    double alone_cut = 0.0;
    alone_steps += run(p, 1, infeasible_time, &alone);
    alone_cut_steps += run(p, 1, cutoff, &alone_cut);
    EXPECT_EQ(all[p], alone) << "profile " << p;
    EXPECT_EQ(all_cut[p], alone_cut) << "profile " << p << " under the cut-off";
    counts.finite += std::isfinite(all[p]) ? 1 : 0;
    counts.cut += std::isfinite(all[p]) && !std::isfinite(all_cut[p]) ? 1 : 0;
  }
  EXPECT_EQ(together, alone_steps);
  EXPECT_EQ(together_cut, alone_cut_steps);
  return counts;
}

}  // namespace auvplan::testing
