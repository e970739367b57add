// The A* bounds of bounds.hpp: tile speed bounds never below the field's speed,
// the jet's regional speed bound never below its speed in the region, the
// fields' signed component ranges and the tiles' bound along a direction never
// below the sampled band means, the graph bound admissible and consistent
// against the traverser's real edge costs on random missions (bound(u) <=
// travel time of u -> v + bound(v)), and A* with it finding Dijkstra's route.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/bounds.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/parallel.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/search.hpp"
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

// Band means of every band sampled in the box at random times: each inside the
// field's component ranges, and c.e never above the tiles' bound along e.
void expect_ranges_hold(const auvplan::CurrentField& f, const Region& region, std::mt19937_64& rng,
                        const std::vector<auvplan::DepthRange>& bands, int boxes, int samples, double t0 = 0.0,
                        double span = 40.0) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auvplan::SpeedTiles tiles(f, region, 0.05 * (region.x_max - region.x_min), 96, bands);
  std::size_t checked = 0;
  for (int b = 0; b < boxes; ++b) {
    const double w = region.x_max - region.x_min;
    const double h = region.y_max - region.y_min;
    const double x = region.x_min + w * unit(rng);
    const double y = region.y_min + h * unit(rng);
    const Region box{x, std::min(region.x_max, x + 0.2 * w * unit(rng)), y,
                     std::min(region.y_max, y + 0.2 * h * unit(rng))};
    const auvplan::ComponentRanges r = f.component_ranges(box, bands);
    const double angle = 2.0 * std::numbers::pi * unit(rng);
    const Vec2 e{std::cos(angle), std::sin(angle)};
    const double along = tiles.along_bound(box.x_min, box.x_max, box.y_min, box.y_max, e);
    EXPECT_LE(along, tiles.bound(box.x_min, box.x_max, box.y_min, box.y_max));
    for (int i = 0; i < samples; ++i) {
      const double px = box.x_min + (box.x_max - box.x_min) * unit(rng);
      const double py = box.y_min + (box.y_max - box.y_min) * unit(rng);
      const double t = t0 + span * unit(rng);
      const auvplan::DepthRange& band = bands[rng() % bands.size()];
      const Vec2 c = f.band_mean(px, py, band.top, band.bottom, t);
      if (!std::isfinite(c.x) || !std::isfinite(c.y)) continue;  // land
      ++checked;
      EXPECT_GE(c.x, r.u_min) << "at " << px << ", " << py << ", t " << t;
      EXPECT_LE(c.x, r.u_max) << "at " << px << ", " << py << ", t " << t;
      EXPECT_GE(c.y, r.v_min) << "at " << px << ", " << py << ", t " << t;
      EXPECT_LE(c.y, r.v_max) << "at " << px << ", " << py << ", t " << t;
      EXPECT_LE(auvplan::dot(c, e), along) << "at " << px << ", " << py << ", t " << t;
    }
  }
  EXPECT_GT(checked, 0u);
}

std::vector<auvplan::DepthRange> default_bands() {
  return auvplan::profile_bands(auvplan::make_dive_profiles(auvplan::DiveProfileConfig{}));
}

TEST(Bounds, ComponentRangesHoldForTheProfilesBands) {
  std::mt19937_64 rng(auvplan::testing::test_seed() + 3);
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed() + 3));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<auvplan::DepthRange> bands = default_bands();
  const std::vector<auvplan::DepthRange> surface{{0.0, 0.0}};  // weight 1: the full wind
  for (int trial = 0; trial < 12; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    MeanderingJetParameters p;
    p.B0 = 0.3 + 1.2 * unit(rng);
    p.epsilon = 0.5 * unit(rng);
    p.k = 0.3 + unit(rng);
    p.W0 = (trial % 2 == 0 ? 1.0 : -1.0) * 0.8 * unit(rng);
    p.omega = 0.2 + 0.4 * unit(rng);
    const MeanderingJetField f(p);
    const Region region{0.0, 10.0, -4.0, 4.0};
    expect_ranges_hold(f, region, rng, bands, 40, 100);
    expect_ranges_hold(f, region, rng, surface, 10, 100);
    auvplan::field::UniformParameters up;
    up.u = unit(rng) - 0.5;
    up.v = unit(rng) - 0.5;
    up.amplitude_u = 0.5 * unit(rng);
    up.omega = unit(rng);
    expect_ranges_hold(auvplan::field::UniformField(up), region, rng, bands, 10, 50);
    auvplan::field::LinearShearParameters sp;
    sp.shear = 2.0 * unit(rng) - 1.0;
    expect_ranges_hold(auvplan::field::LinearShearField(sp), region, rng, bands, 20, 50);
  }
  // The jet flows east: against it only the shallowest band's wind is left.
  const MeanderingJetField paper{MeanderingJetParameters{}};
  const auvplan::ComponentRanges r = paper.component_ranges(Region{0.0, 10.0, -1.0, 1.0}, bands);
  EXPECT_LE(r.u_min, 0.0);
  EXPECT_GT(r.u_min, -0.1);
  EXPECT_LT(r.u_max, 1.1);  // sech^2 <= 1, plus the band's wind (weight 0.15 at most)
}

TEST(Bounds, NetcdfComponentRangesHold) {
  auvplan::Mission m = auvplan::read_mission(auvplan::testing::source_path("examples/lofoten-roms.xml"));
  const auvplan::Planner planner(m);
  std::mt19937_64 rng(auvplan::testing::test_seed() + 4);
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed() + 4));
  // Times over two days from the start: within the forecast's records and past them.
  expect_ranges_hold(planner.field(), m.region, rng, auvplan::profile_bands(planner.profiles()), 40, 50,
                     m.start_time, 2.0 * 86400.0);
  // The lattice's ranges, not the default +-speed_bound: tighter somewhere.
  const Region& r = m.region;
  const Region box{r.x_min + 0.4 * (r.x_max - r.x_min), r.x_min + 0.5 * (r.x_max - r.x_min),
                   r.y_min + 0.4 * (r.y_max - r.y_min), r.y_min + 0.5 * (r.y_max - r.y_min)};
  const auvplan::ComponentRanges c = planner.field().component_ranges(box, {});
  const double s = planner.field().speed_bound(box);
  EXPECT_LT(c.u_max - c.u_min + c.v_max - c.v_min, 4.0 * s);
}

// The graph bound against real edge costs: every edge of the grid at a few
// departures, on random jet, uniform, shear and netcdf missions, with the
// profiles' bands as the planner uses them.
// A random trial's current: uniform on every fourth trial from the third
// (parameters from `uniform_parameters`), linear shear on every fourth from
// the fourth, the meandering jet otherwise.
template <class UniformParameters>
void draw_trial_current(auvplan::Mission& m, int trial, std::mt19937_64& rng, UniformParameters&& uniform_parameters) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (trial % 4 == 2) {
    m.current.model = "uniform";
    m.current.parameters = uniform_parameters();
  } else if (trial % 4 == 3) {
    m.current.model = "linear_shear";
    m.current.parameters = {{"shear", 0.2 * unit(rng) - 0.1}};
  } else {
    m.current.model = "meandering_jet";
    m.current.parameters = {{"B0", 0.5 + unit(rng)}, {"W0", unit(rng)}, {"k", 0.3 + unit(rng)}};
  }
}

void expect_admissible_and_consistent(const auvplan::Mission& m) {
  const auvplan::Planner planner(m);
  const auvplan::Grid& grid = planner.grid();
  const double reach = grid.config().spacing * grid.config().sectors;
  const std::vector<auvplan::DepthRange> bands = auvplan::profile_bands(planner.profiles());
  const auvplan::SpeedTiles tiles(planner.field(), m.region, reach, 96, bands);
  for (const auvplan::EdgeBound kind : {auvplan::EdgeBound::speed, auvplan::EdgeBound::along}) {
    SCOPED_TRACE(kind == auvplan::EdgeBound::speed ? "speed bound" : "bound along the edge");
    const std::vector<double> bound = auvplan::graph_lower_bounds(grid, tiles, m.vehicle.speed, kind);
    const std::vector<double> edge = auvplan::edge_lower_bounds(grid, tiles, m.vehicle.speed, kind);
    ASSERT_EQ(edge.size(), grid.node_count() * grid.max_out_degree());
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
          // The edge's own weight bounds its travel time, and the bound's drop is at most it.
          const double w = edge[static_cast<std::size_t>(u) * grid.max_out_degree() + k];
          EXPECT_LE(w, best.travel_time) << "edge " << u << " -> " << v;
          if (std::isfinite(bound[v])) {
            EXPECT_LE(bound[u] - bound[v], w * (1.0 + 1e-12) + 1e-12) << "edge " << u << " -> " << v;
          }
        }
      }
    }
    EXPECT_GT(checked, 0u);
  }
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
  for (int trial = 0; trial < 12; ++trial) {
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
    // A uniform current: an edge along it flies exactly at V + |c|, the bound's own speed.
    draw_trial_current(m, trial, rng, [&]() -> std::vector<std::pair<std::string, double>> {
      return {{"u", 0.3 * unit(rng)}, {"v", 0.0}};
    });
    expect_admissible_and_consistent(m);
  }
}

// A consistent admissible bound cannot change A*'s optimum: with the bound
// along the edges the plain search finds the route, profiles and arrival
// times of the speed bound and of Dijkstra (no bound) bit for bit, on random
// jet, uniform (also against the current) and shear missions, westward too.
TEST(Bounds, AStarWithTheBoundAlongEdgesFindsTheSameRoute) {
  std::mt19937_64 rng(auvplan::testing::test_seed() + 5);
  SCOPED_TRACE("seed " + std::to_string(auvplan::testing::test_seed() + 5));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t fewer = 0;
  for (int trial = 0; trial < 16; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auvplan::Mission m;
    m.name = "random";
    m.region = {0.0, 4.0 + 4.0 * unit(rng), -2.0 - 2.0 * unit(rng), 2.0 + 2.0 * unit(rng)};
    m.grid.sectors = 1 + static_cast<int>(rng() % 3);
    m.grid.spacing = 0.6 + 0.4 * unit(rng);
    m.start = {m.region.x_min + 0.3 * unit(rng), m.region.y_min + 2.0 * unit(rng)};
    m.goal = {m.region.x_max - 0.3 * unit(rng), m.region.y_max - 2.0 * unit(rng)};
    if (trial % 2 == 1) std::swap(m.start, m.goal);  // westward: against the jet
    m.start_time = 10.0 * unit(rng);
    m.vehicle.speed = 0.4 + 0.6 * unit(rng);
    m.dive_profiles = auvplan::DiveProfileConfig{};
    draw_trial_current(m, trial, rng, [&]() -> std::vector<std::pair<std::string, double>> {
      return {{"u", 0.6 * unit(rng) - 0.3}, {"v", 0.2 * unit(rng) - 0.1}};
    });
    const auvplan::Planner planner(m);
    const auvplan::Grid& grid = planner.grid();
    const double reach = grid.config().spacing * grid.config().sectors;
    const std::vector<auvplan::DepthRange> bands = auvplan::profile_bands(planner.profiles());
    const auvplan::SpeedTiles tiles(planner.field(), m.region, reach, 96, bands);
    const std::vector<double> speed =
        auvplan::graph_lower_bounds(grid, tiles, m.vehicle.speed, auvplan::EdgeBound::speed);
    const std::vector<double> along =
        auvplan::graph_lower_bounds(grid, tiles, m.vehicle.speed, auvplan::EdgeBound::along);
    const auto search = [&](const std::vector<double>& bound) {
      const auto executor = auvplan::make_local_executor(planner.traverser(), auvplan::ExecutorConfig{});
      executor->begin_search(grid);
      auvplan::SearchOutcome out =
          auvplan::time_dependent_search(grid, grid.start(), grid.goal(), m.start_time, *executor, bound);
      executor->end_search();
      return out;
    };
    const auvplan::SearchOutcome d = search({});
    const auvplan::SearchOutcome s = search(speed);
    const auvplan::SearchOutcome a = search(along);
    ASSERT_EQ(a.status, d.status);
    ASSERT_EQ(s.status, d.status);
    EXPECT_EQ(a.nodes, d.nodes);
    EXPECT_EQ(a.times, d.times);
    EXPECT_EQ(a.profiles, d.profiles);
    EXPECT_EQ(s.nodes, d.nodes);
    EXPECT_EQ(s.times, d.times);
    EXPECT_LE(a.stats.nodes_expanded, s.stats.nodes_expanded);
    if (a.stats.nodes_expanded < s.stats.nodes_expanded) ++fewer;
  }
  EXPECT_GT(fewer, 0u);  // the tighter bound does save work somewhere
}

// Against the jet the directional bound is far tighter than distance / (V +
// speed bound): on the paper mission flown west, the start's bound.
TEST(Bounds, DirectionalBoundIsTighterAgainstTheJet) {
  auvplan::Mission m = auvplan::read_mission(auvplan::testing::source_path("examples/paper-meandering-jet.xml"));
  m.grid.spacing = 0.8;
  std::swap(m.start, m.goal);
  const auvplan::Planner planner(m);
  const auvplan::Grid& grid = planner.grid();
  const double reach = grid.config().spacing * grid.config().sectors;
  const std::vector<double> speed_only = auvplan::graph_lower_bounds(
      grid, auvplan::SpeedTiles(planner.field(), m.region, reach), m.vehicle.speed);
  const std::vector<double> along = auvplan::graph_lower_bounds(
      grid, auvplan::SpeedTiles(planner.field(), m.region, reach, 96, auvplan::profile_bands(planner.profiles())),
      m.vehicle.speed);
  for (auvplan::NodeId v = 0; v < grid.node_count(); ++v) EXPECT_GE(along[v], speed_only[v] * (1.0 - 1e-12));
  // 9.68 against 7.47 (the jet's v may help either way, so zig-zags keep some of it).
  EXPECT_GT(along[grid.start()], 1.25 * speed_only[grid.start()]);
}

}  // namespace
