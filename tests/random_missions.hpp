// Random small test missions (analytic fields), shared by the tests that
// compare planners on them. The order of the draws is part of the contract:
// tests/data/regression_reference.txt holds routes of these missions.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "auvplan/mission.hpp"

namespace auvplan::testing {

// The region, grid (1-4 sectors, 6 to `max_cells` cells across the longer
// side), start, goal, start time and vehicle speed.
inline void draw_mission_frame(Mission& m, std::mt19937_64& rng, double max_cells) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double x0 = uniform(-3.0, 1.0);
  const double y0 = uniform(-4.0, -0.5);
  m.region = {x0, x0 + uniform(2.0, 8.0), y0, y0 + uniform(2.0, 6.0)};
  m.grid.sectors = 1 + static_cast<int>(rng() % 4);
  const double width = m.region.x_max - m.region.x_min;
  const double height = m.region.y_max - m.region.y_min;
  m.grid.spacing = std::max(width, height) / uniform(6.0, max_cells);
  const auto random_point = [&] {
    Vec2 p{uniform(m.region.x_min, m.region.x_max), uniform(m.region.y_min, m.region.y_max)};
    if (unit(rng) < 0.4) {
      // Snap onto a vertex.
      const double h = m.grid.spacing;
      p = {m.region.x_min + std::floor((p.x - m.region.x_min) / h) * h,
           m.region.y_min + std::floor((p.y - m.region.y_min) / h) * h};
    }
    return p;
  };
  do {
    m.start = random_point();
    m.goal = random_point();
  } while (norm(m.goal - m.start) < 0.3 * std::max(width, height));
  m.start_time = uniform(0.0, 10.0);
  m.vehicle.speed = uniform(0.4, 1.5);
}

// The current (meandering jet, uniform with a tide, or linear shear) and the
// dive profiles (one band, the paper's 20, or a small table).
inline void draw_current_and_profiles(Mission& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double kind = unit(rng);
  if (kind < 0.6) {
    m.current.model = "meandering_jet";
    m.current.parameters = {{"B0", uniform(0.3, 1.5)}, {"epsilon", uniform(0.0, 0.5)},
                            {"omega", uniform(0.1, 1.0)}, {"theta", uniform(0.0, 2.0 * std::numbers::pi)},
                            {"k", uniform(0.3, 1.2)},      {"c", uniform(0.0, 0.3)},
                            {"W0", uniform(0.0, 0.8)},     {"d", uniform(1.0, 3.0)}};
  } else if (kind < 0.8) {
    m.current.model = "uniform";
    m.current.parameters = {{"u", uniform(-0.5, 0.5)}, {"v", uniform(-0.5, 0.5)},
                            {"amplitude_u", uniform(0.0, 0.5)}, {"omega", uniform(0.0, 1.0)}};
  } else {
    m.current.model = "linear_shear";
    m.current.parameters = {{"shear", uniform(-0.4, 0.4)}};
  }
  const double profiles = unit(rng);
  if (profiles < 0.3) {
    m.dive_profiles.reset();  // one band over the field's depths
  } else if (profiles < 0.6) {
    m.dive_profiles = DiveProfileConfig{};  // the paper's 20 profiles
  } else {
    DiveProfileConfig c;
    c.n_climb_to_levels = 1 + static_cast<int>(rng() % 3);
    c.n_dive_to_levels = 1 + static_cast<int>(rng() % 3);
    m.dive_profiles = c;
  }
}

}  // namespace auvplan::testing
