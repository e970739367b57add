// The A* bounds of bounds.hpp: tile speed bounds never below the field's speed,
// the jet's regional speed bound never below its speed in the region, and the
// graph bound admissible and consistent against the traverser's real edge
// costs on random missions (bound(u) <= travel time of u -> v + bound(v)).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "auvplan/bounds.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"
#include "field/analytic_fields.hpp"
#include "test_support.hpp"

namespace {

using auvplan::Region;
using auvplan::Vec2;
using auvplan::field::MeanderingJetField;
using auvplan::field::MeanderingJetParameters;

// The largest speed sampled in the box at random depths and times.
double sampled_max(const auvplan::CurrentField& f, const Region& box, std::mt19937_64& rng, int samples) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double m = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double x = box.x_min + (box.x_max - box.x_min) * unit(rng);
    const double y = box.y_min + (box.y_max - box.y_min) * unit(rng);
    const double z = f.depth_range().bottom * unit(rng) * unit(rng);
    const double t = 40.0 * unit(rng);
    m = std::max(m, auvplan::norm(f.velocity(x, y, z, t)));
  }
  return m;
}

TEST(Bounds, JetSpeedBoundHoldsInEveryBandOfY) {
  std::mt19937_64 rng(auvplan::testing::test_seed());
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed()));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    MeanderingJetParameters p;
    p.B0 = 0.3 + 1.2 * unit(rng);
    p.epsilon = 0.5 * unit(rng);
    p.k = 0.3 + unit(rng);
    p.W0 = 0.8 * unit(rng);
    const MeanderingJetField f(p);
    const double y0 = -6.0 + 12.0 * unit(rng);
    const Region box{-5.0, 5.0, y0, y0 + 0.2 + 2.0 * unit(rng)};
    const double bound = f.speed_bound(box);
    EXPECT_GE(bound, sampled_max(f, box, rng, 4000)) << "y " << box.y_min << " .. " << box.y_max;
    // Never above the bound of the whole plane, and well below it far from the jet.
    EXPECT_LE(bound, f.speed_bound(Region{-5.0, 5.0, -1e3, 1e3}));
  }
  const MeanderingJetField paper{MeanderingJetParameters{}};
  EXPECT_LT(paper.speed_bound(Region{0.0, 10.0, 4.0, 5.0}), 0.5 * paper.speed_bound(Region{0.0, 10.0, -4.0, 4.0}));
}

TEST(Bounds, TilesBoundTheSpeedInAnyBox) {
  std::mt19937_64 rng(auvplan::testing::test_seed() + 1);
  const MeanderingJetField f{MeanderingJetParameters{}};
  const Region region{0.0, 10.0, -4.0, 4.0};
  const auvplan::SpeedTiles tiles(f, region, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double x = 10.0 * unit(rng);
    const double y = -4.0 + 8.0 * unit(rng);
    const Region box{x, std::min(10.0, x + 1.5 * unit(rng)), y, std::min(4.0, y + 1.5 * unit(rng))};
    EXPECT_GE(tiles.bound(box.x_min, box.x_max, box.y_min, box.y_max), sampled_max(f, box, rng, 200));
  }
}

// The graph bound against real edge costs: every edge of the grid at a few
// departures, on random jet, uniform and netcdf missions.
void expect_admissible_and_consistent(const auvplan::Mission& m) {
  const auvplan::Planner planner(m);
  const auvplan::Grid& grid = planner.grid();
  const double reach = grid.config().spacing * grid.config().sectors;
  const auvplan::SpeedTiles tiles(planner.field(), m.region, reach);
  const std::vector<double> bound = auvplan::graph_lower_bounds(grid, tiles, m.vehicle.speed);
  ASSERT_EQ(bound.size(), grid.node_count());
  EXPECT_EQ(bound[grid.goal()], 0.0);
  const double fastest = m.vehicle.speed + planner.field().speed_bound(m.region);
  const Vec2 goal = grid.position(grid.goal());
  std::vector<auvplan::NodeId> heads(grid.max_out_degree());
  auvplan::TraverseCounters counters;
  std::size_t checked = 0;
  for (auvplan::NodeId u = 0; u < grid.node_count(); ++u) {
    // At least the straight-line bound the planner used before.
    EXPECT_GE(bound[u], (1.0 - 1e-8) * auvplan::norm(goal - grid.position(u)) / fastest) << "node " << u;
    const std::size_t degree = grid.out_edges(u, heads);
    for (std::size_t k = 0; k < degree; ++k) {
      const auvplan::NodeId v = heads[k];
      for (const double t : {m.start_time, m.start_time + 1000.0 * (u % 7)}) {
        const auto best = planner.traverser().best(grid.position(u), grid.position(v), t, counters);
        if (!best.feasible()) continue;
        ++checked;
        EXPECT_LE(bound[u], best.travel_time + bound[v]) << "edge " << u << " -> " << v;
      }
    }
  }
  EXPECT_GT(checked, 0u);
}

TEST(Bounds, GraphBoundIsAdmissibleAndConsistentOnThePaperMission) {
  auvplan::Mission m = auvplan::read_mission(auvplan::testing::source_path("examples/paper-meandering-jet.xml"));
  m.grid.spacing = 0.8;
  expect_admissible_and_consistent(m);
}

TEST(Bounds, GraphBoundIsAdmissibleAndConsistentOnTheRomsForecast) {
  auvplan::Mission m = auvplan::read_mission(auvplan::testing::source_path("examples/lofoten-roms.xml"));
  m.grid.spacing = 4000.0;
  expect_admissible_and_consistent(m);
}

TEST(Bounds, GraphBoundIsAdmissibleAndConsistentOnRandomAnalyticMissions) {
  std::mt19937_64 rng(auvplan::testing::test_seed() + 2);
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed() + 2));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auvplan::Mission m;
    m.name = "random";
    m.region = {0.0, 3.0 + 4.0 * unit(rng), -2.0 - 3.0 * unit(rng), 2.0 + 3.0 * unit(rng)};
    m.grid.sectors = 1 + static_cast<int>(rng() % 4);
    m.grid.spacing = 0.5 + 0.5 * unit(rng);
    m.start = {m.region.x_min + 0.3 * unit(rng), m.region.y_min + 0.5 * unit(rng)};
    m.goal = {m.region.x_max - 0.3 * unit(rng), m.region.y_max - 0.5 * unit(rng)};
    m.start_time = 10.0 * unit(rng);
    m.vehicle.speed = 0.3 + unit(rng);
    m.dive_profiles = auvplan::DiveProfileConfig{};
    if (trial % 3 == 2) {
      // A uniform current: an edge along it flies exactly at V + |c|, the bound's own speed.
      m.current.model = "uniform";
      m.current.parameters = {{"u", 0.3 * unit(rng)}, {"v", 0.0}};
    } else {
      m.current.model = "meandering_jet";
      m.current.parameters = {{"B0", 0.5 + unit(rng)}, {"W0", unit(rng)}, {"k", 0.3 + unit(rng)}};
    }
    expect_admissible_and_consistent(m);
  }
}

}  // namespace
