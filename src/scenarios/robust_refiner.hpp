// Refinement of a robust route (docs/design.md, "Robust routes over
// scenarios"): the waypoint sweeps of src/refine/ with one committed profile
// per leg, flown in every scenario, judged by the objective over them; and,
// between levels, the profiles chosen again for the new waypoints (the robust
// search on the route alone). Only improving steps are kept, so the result is
// never worse than the graph's robust route.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "auvplan/mission.hpp"
#include "auvplan/refine.hpp"
#include "auvplan/traverse.hpp"

namespace auvplan {

/// A route over K scenarios: times[i * K + k] is the arrival at points[i] in
/// scenario k (time units), profiles[i] the profile of leg i in all of them.
struct RobustRoute {
  std::vector<Vec2> points;
  std::vector<int> profiles;
  std::vector<double> times;
};

/// The best profiles for fixed waypoints (the robust search on the route
/// alone), or nothing when no one profile per leg serves every scenario.
using ProfileChooser = std::function<std::optional<RobustRoute>(const std::vector<Vec2>& points)>;

struct RobustRefineStats {
  std::uint64_t flights = 0;  // (leg, scenario) pairs flown on one profile
  int sweeps = 0;
  int levels = 0;
};

/// Refines `start` (a feasible robust route). `settings.max_evaluations`
/// counts (leg, scenario) flights here, each on one profile.
[[nodiscard]] RobustRoute refine_robust_route(const RobustRoute& start, std::span<const EdgeTraverser* const> traversers,
                                              ScenarioObjective objective, std::span<const double> weights,
                                              const WaypointCheck& admissible, const RefineSettings& settings,
                                              const ProfileChooser& choose_profiles, RobustRefineStats* stats);

}  // namespace auvplan
