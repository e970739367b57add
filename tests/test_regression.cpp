// Pins the planner's answers: the shipped missions and 40 random small missions
// must give the legs and travel times recorded in tests/data/regression_reference.txt
// (same legs, same profiles, times within 1e-6 relative). The reference was
// written by this program from the code before the search was made faster:
//   AUVPLAN_REGRESSION_WRITE=tests/data/regression_reference.txt build/ci/bin/test_regression
// Speed-ups must keep it passing; a deliberate change of answers rewrites it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "auvplan/mission.hpp"
#include "auvplan/planner.hpp"
#include "random_missions.hpp"
#include "test_support.hpp"

namespace {

using auvplan::Mission;
using auvplan::PlanRequest;
using auvplan::PlanResult;
using auvplan::Planner;
using auvplan::Vec2;

constexpr std::uint64_t reference_seed = 20261213u;  // the seed the reference was written with
constexpr double relative_tolerance = 1e-6;

struct Case {
  std::string name;
  Mission mission;
  bool refine = false;
};

Mission shipped(const std::string& file) {
  return auvplan::read_mission(auvplan::testing::source_path("examples/" + file));
}

// A small random mission: analytic field, 1-4 sectors, 6-20 cells across,
// Dijkstra or A*, one to 20 profiles.
Mission random_mission(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Mission m;
  m.name = "random";
  m.source = "<random>";
  auvplan::testing::draw_mission_frame(m, rng, 20.0);
  m.search.algorithm = unit(rng) < 0.5 ? auvplan::SearchAlgorithm::astar : auvplan::SearchAlgorithm::dijkstra;
  auvplan::testing::draw_current_and_profiles(m, rng);
  return m;
}

std::vector<Case> shipped_cases() {
  std::vector<Case> cases;
  for (const char* file : {"paper-meandering-jet.xml", "lofoten-roms.xml", "arctic-zlevels.xml"}) {
    for (const bool refine : {false, true}) {
      cases.push_back({std::string(file) + (refine ? " refine" : " graph"), shipped(file), refine});
    }
  }
  Mission dijkstra = shipped("paper-meandering-jet.xml");
  dijkstra.search.algorithm = auvplan::SearchAlgorithm::dijkstra;
  cases.push_back({"paper-meandering-jet.xml dijkstra", dijkstra, false});
  Mission fine = shipped("paper-meandering-jet.xml");
  fine.grid.sectors = 4;
  fine.grid.spacing = 0.25;
  cases.push_back({"paper-meandering-jet.xml 4 sectors 0.25", fine, false});
  return cases;
}

std::vector<Case> random_cases(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Case> cases;
  for (int trial = 0; trial < 40; ++trial) {
    // Every fourth one refined as well (the refinement starts from the graph route).
    Mission m = random_mission(rng);
    cases.push_back({"random " + std::to_string(trial) + " graph", m, false});
    if (trial % 4 == 0) cases.push_back({"random " + std::to_string(trial) + " refine", m, true});
  }
  return cases;
}

// One line per case, then one per leg; numbers with 17 digits.
std::string describe(const Case& c, const PlanResult& r) {
  std::ostringstream s;
  char buf[256];
  s << "case " << c.name << "\n";
  std::snprintf(buf, sizeof buf, "result %s %.17g %zu\n", auvplan::to_string(r.status), r.travel_time, r.legs.size());
  s << buf;
  for (const auto& leg : r.legs) {
    std::snprintf(buf, sizeof buf, "leg %.17g %.17g %.17g %.17g %.17g %.17g %d\n", leg.from.x, leg.from.y, leg.to.x,
                  leg.to.y, leg.depart, leg.arrive, leg.profile);
    s << buf;
  }
  return s.str();
}

PlanResult plan(const Case& c) {
  const Planner planner(c.mission);
  PlanRequest request;
  request.refine = c.refine;
  request.explain = false;
  return planner.plan(request);
}

struct RefLeg {
  double fx, fy, tx, ty, depart, arrive;
  int profile;
};
struct RefCase {
  std::string status;
  double travel = 0.0;
  std::vector<RefLeg> legs;
};

// Reads the reference: case name -> result.
std::vector<std::pair<std::string, RefCase>> read_reference(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<std::pair<std::string, RefCase>> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "case") {
      out.push_back({line.substr(5), {}});
    } else if (tag == "result") {
      std::size_t n = 0;
      s >> out.back().second.status >> out.back().second.travel >> n;
    } else if (tag == "leg") {
      RefLeg l{};
      s >> l.fx >> l.fy >> l.tx >> l.ty >> l.depart >> l.arrive >> l.profile;
      out.back().second.legs.push_back(l);
    }
  }
  return out;
}

const std::string reference_path = auvplan::testing::source_path("tests/data/regression_reference.txt");

void compare(const Case& c, const RefCase& ref, const PlanResult& r) {
  SCOPED_TRACE(c.name);
  ASSERT_EQ(ref.status, auvplan::to_string(r.status));
  ASSERT_EQ(ref.legs.size(), r.legs.size());
  if (ref.status != "ok") return;
  const double time_tol = relative_tolerance * std::abs(ref.travel);
  EXPECT_NEAR(r.travel_time, ref.travel, time_tol);
  // Positions: the grid's, or refined ones, within 1e-6 of the mission's size.
  const double size = std::max(c.mission.region.x_max - c.mission.region.x_min,
                               c.mission.region.y_max - c.mission.region.y_min);
  const double pos_tol = relative_tolerance * size;
  for (std::size_t i = 0; i < ref.legs.size(); ++i) {
    SCOPED_TRACE("leg " + std::to_string(i));
    const auto& a = ref.legs[i];
    const auto& b = r.legs[i];
    EXPECT_EQ(a.profile, b.profile);
    EXPECT_NEAR(a.fx, b.from.x, pos_tol);
    EXPECT_NEAR(a.fy, b.from.y, pos_tol);
    EXPECT_NEAR(a.tx, b.to.x, pos_tol);
    EXPECT_NEAR(a.ty, b.to.y, pos_tol);
    EXPECT_NEAR(a.depart, b.depart, time_tol);
    EXPECT_NEAR(a.arrive, b.arrive, time_tol);
  }
}

void check_against_reference(const std::vector<Case>& cases) {
  const auto reference = read_reference(reference_path);
  for (const Case& c : cases) {
    const RefCase* ref = nullptr;
    for (const auto& [name, rc] : reference) {
      if (name == c.name) ref = &rc;
    }
    ASSERT_NE(ref, nullptr) << "no reference for " << c.name;
    compare(c, *ref, plan(c));
  }
}

// AUVPLAN_REGRESSION_WRITE=FILE: write the reference instead of checking it.
TEST(Regression, WriteReferenceWhenAsked) {
  const char* out = std::getenv("AUVPLAN_REGRESSION_WRITE");
  if (!out) GTEST_SKIP() << "AUVPLAN_REGRESSION_WRITE not set: nothing to write";
  std::ofstream file(out);
  ASSERT_TRUE(file) << out;
  file << "# auvplan regression reference: legs (from x y, to x y, depart, arrive, profile) per case\n";
  for (const Case& c : shipped_cases()) file << describe(c, plan(c));
  for (const Case& c : random_cases(reference_seed)) file << describe(c, plan(c));
}

TEST(Regression, ShippedMissionsGiveTheRecordedRoutes) {
  if (std::getenv("AUVPLAN_REGRESSION_WRITE")) GTEST_SKIP();
  check_against_reference(shipped_cases());
}

TEST(Regression, RandomMissionsGiveTheRecordedRoutes) {
  if (std::getenv("AUVPLAN_REGRESSION_WRITE")) GTEST_SKIP();
  const std::uint64_t seed = auvplan::testing::test_seed();
  // The reference holds the routes of one seed; another seed has none to compare with.
  if (seed != reference_seed) GTEST_SKIP() << "AUVPLAN_TEST_SEED " << seed << ": the reference was written with seed "
                                           << reference_seed;
  check_against_reference(random_cases(seed));
}

// Deferred edges (search.hpp, provisional_margin) change the work, never the
// answer: with and without them every case gives the same legs and times to
// the bit, and the same expansions. The paper's mission does defer edges.
TEST(Regression, DeferredEdgesGiveTheSameRoutesBitForBit) {
  if (std::getenv("AUVPLAN_REGRESSION_WRITE")) GTEST_SKIP();
  std::vector<Case> cases = shipped_cases();
  for (Case& c : random_cases(auvplan::testing::test_seed())) cases.push_back(std::move(c));
  std::uint64_t deferred = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Planner planner(c.mission);
    PlanRequest request;
    request.refine = c.refine;
    request.explain = false;
    const PlanResult with = planner.plan(request);
    request.provisional_margin = 0.0;
    const PlanResult without = planner.plan(request);
    EXPECT_EQ(describe(c, with), describe(c, without));  // %.17g: to the bit
    EXPECT_EQ(with.stats.nodes_expanded, without.stats.nodes_expanded);
    EXPECT_EQ(without.stats.deferred_edges, 0u);
    EXPECT_LE(with.stats.recosted_edges, with.stats.deferred_edges);
    if (c.name == "paper-meandering-jet.xml graph") {
      EXPECT_GT(with.stats.deferred_edges, 0u);
      EXPECT_LT(with.stats.integration_steps, without.stats.integration_steps);
    }
    deferred += with.stats.deferred_edges;
  }
  EXPECT_GT(deferred, 0u);
}

}  // namespace
