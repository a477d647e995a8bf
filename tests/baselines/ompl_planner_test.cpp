// OMPL RRT*, Informed RRT* and BIT*: no tunnelling, moving obstacles at constant-speed times,
// determinism, statistics on paper-3d and a procedural 3D map, settings and statuses.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "baselines/ompl_planner.hpp"
#include "core/builtin_scenarios.hpp"
#include "core/io/movingai.hpp"
#include "core/procedural.hpp"
#include "core/raycast.hpp"
#include "core/validator.hpp"
#include "tests/test_util.hpp"

namespace gmaponet {
namespace {

using baselines::OmplAlgorithm;
using baselines::OmplPlanner;
using baselines::OmplSettings;
using core::Cell;
using core::PlanStatus;

const OmplAlgorithm kAll[] = {OmplAlgorithm::RRTstar, OmplAlgorithm::InformedRRTstar, OmplAlgorithm::BITstar};

// Budgets that end every search by iterations (or the stop ratio) long before the wall-time cap,
// so that every run here is reproducible on a loaded machine too.
OmplSettings testSettings(OmplAlgorithm algorithm, std::uint64_t seed, std::uint64_t iterations = 2000) {
  OmplSettings s;
  s.algorithm = algorithm;
  s.seed = seed;
  s.max_iterations = algorithm == OmplAlgorithm::BITstar ? 2 * iterations : iterations;
  s.time_budget_ms = 20000.0;
  s.stop_ratio = 1.15;
  return s;
}

// Validation the way `gmaponet bench` does it: the planner's times, or constant-speed times at the
// world's grid speed (core::planTimes).
core::ValidationReport benchValidate(const core::World& world, const core::PlanResult& r) {
  return core::validatePath(world, r.waypoints_m, world.hasMovers() ? core::planTimes(r, world) : r.times_s);
}

// 20 × 10 × 5 cells of 10 m with a one-cell-thick wall at x = 10. With `hole`, cell (10, 8, 3) of
// the wall is open, far from the straight line between start (2, 2, 1) and goal (17, 2, 1).
core::World wallWorld(bool hole) {
  core::VoxelGrid g(20, 10, 5, 10.0);
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 10; ++y)
      if (!(hole && y == 8 && z == 3)) g.setOccupied({10, y, z});
  return core::World(g);
}

bool crossesWallOutsideHole(const core::World& world, const std::vector<core::Vec3>& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    bool bad = false;
    core::forEachCellOnSegment(world.grid(), path[i], path[i + 1], [&](const Cell& c) {
      if (c.x == 10 && !(c.y == 8 && c.z == 3)) bad = true;
      return !bad;
    });
    if (bad) return true;
  }
  return false;
}

TEST(OmplPlanner, NeverTunnelsThroughAOneCellWall) {
  const core::World open_wall = wallWorld(true);
  const core::World closed_wall = wallWorld(false);
  for (const OmplAlgorithm a : kAll) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      OmplSettings s = testSettings(a, seed, 8000);  // the hole is a narrow passage
      s.range_m = 200.0;  // long motions: a resolution-based checker would step over the wall
      s.stop_ratio = 0.0;
      s.cost_threshold_m = 1000.0;  // stop at the first path
      OmplPlanner planner(s);
      const auto r = planner.plan(open_wall, {{2, 2, 1}, {17, 2, 1}});
      ASSERT_TRUE(r) << toString(a) << " seed " << seed << ": " << r.message;
      EXPECT_FALSE(crossesWallOutsideHole(open_wall, r.waypoints_m)) << toString(a);
      EXPECT_TRUE(core::validatePath(open_wall, r.waypoints_m).ok()) << toString(a);
      // Through the hole: the path is longer than the straight line by the detour.
      EXPECT_GT(r.length_m, 150.0 + 40.0);
      EXPECT_NEAR(core::polylineLength(r.waypoints_m), r.length_m, 1e-9);
    }
    OmplSettings s = testSettings(a, 1, 400);
    s.range_m = 200.0;
    const auto closed = OmplPlanner(s).plan(closed_wall, {{2, 2, 1}, {17, 2, 1}});
    EXPECT_EQ(closed.status, PlanStatus::Timeout) << toString(a);
    EXPECT_TRUE(closed.waypoints_m.empty());
  }
}

TEST(OmplPlanner, PlansIn2DWithZAtTheLayerCentre) {
  core::VoxelGrid g(30, 30, 1, 5.0);
  for (int y = 0; y < 25; ++y) g.setOccupied({15, y, 0});
  const core::World world(g);
  for (const OmplAlgorithm a : kAll) {
    const auto r = OmplPlanner(testSettings(a, 3)).plan(world, {{2, 2, 0}, {28, 2, 0}});
    ASSERT_TRUE(r) << toString(a) << ": " << r.message;
    for (const auto& p : r.waypoints_m) EXPECT_DOUBLE_EQ(p.z(), 2.5);
    EXPECT_TRUE(core::validatePath(world, r.waypoints_m).ok());
    EXPECT_EQ(r.waypoints_m.front(), g.center({2, 2, 0}));
    EXPECT_EQ(r.waypoints_m.back(), g.center({28, 2, 0}));
  }
}

// A mover patrols across the straight line so that flying it at constant speed collides; the
// planner must return a path that the benchmark's constant-speed check accepts.
TEST(OmplPlanner, AvoidsMoversAtConstantSpeedTimes) {
  core::VoxelGrid g(20, 9, 3, 10.0);
  core::MovingObstacle m;
  m.waypoints_m = {{105.0, 5.0, 15.0}, {105.0, 85.0, 15.0}};
  m.speed_mps = 8.0;
  m.half_extent_m = {6.0, 6.0, 6.0};
  // The straight line from (2,4,1) to (17,4,1), y = 45 m, is flown at 10 m/s (one 10 m cell per
  // 1 s step) and passes x = 105 m at t = 8 s; the mover (cycle 20 s) crosses y = 45 m at
  // t + phase = 5 s, i.e. at t = 8 s.
  m.phase_s = -3.0;
  const core::World world(g, {}, {m}, core::GeoOrigin{}, 1.0);
  const core::Vec3 a = g.center({2, 4, 1});
  const core::Vec3 b = g.center({17, 4, 1});
  ASSERT_FALSE(core::validatePath(world, {a, b}, core::constantSpeedTimes({a, b}, 10.0, 0.0)).ok());
  for (const OmplAlgorithm alg : kAll) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      OmplSettings s = testSettings(alg, seed);
      const auto r = OmplPlanner(s).plan(world, {{2, 4, 1}, {17, 4, 1}});
      ASSERT_TRUE(r) << toString(alg) << ": " << r.message;
      const auto report = benchValidate(world, r);
      EXPECT_TRUE(report.ok()) << toString(alg) << " seed " << seed << ": " << report.brief();
      // The times returned are the constant-speed times the benchmark would compute.
      const auto expected = core::constantSpeedTimes(r.waypoints_m, 10.0, 0.0);
      ASSERT_EQ(r.times_s.size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(r.times_s[i], expected[i], 1e-9);
      // Ignoring the mover gives the straight line, which the benchmark rejects.
      s.avoid_movers = false;
      const auto blind = OmplPlanner(s).plan(world, {{2, 4, 1}, {17, 4, 1}});
      ASSERT_TRUE(blind);
      EXPECT_TRUE(blind.times_s.empty());
      EXPECT_FALSE(benchValidate(world, blind).ok()) << toString(alg);
    }
  }
}

// Same seed, same path — also with other queries in between (OMPL's seed sequence is global).
TEST(OmplPlanner, SameSeedSamePathForEveryAlgorithm) {
  const core::Scenario flight = core::builtinScenario("paper-flight");
  const core::Scenario p3 = core::builtinScenario("paper-3d");
  for (const OmplAlgorithm a : kAll) {
    for (const core::Scenario* sc : {&flight, &p3}) {
      OmplSettings s = testSettings(a, 11, 600);
      s.stop_ratio = 0.0;  // run the whole iteration budget
      OmplPlanner planner(s);
      const auto first = planner.plan(sc->world, {sc->start, sc->goal});
      s.seed = 12;
      const auto other = OmplPlanner(s).plan(sc->world, {sc->start, sc->goal});
      const auto again = planner.plan(sc->world, {sc->start, sc->goal});
      ASSERT_TRUE(first) << toString(a) << " on " << sc->name << ": " << first.message;
      ASSERT_TRUE(other);
      EXPECT_EQ(first.waypoints_m, again.waypoints_m) << toString(a) << " on " << sc->name;
      EXPECT_EQ(first.counters.at("iterations"), again.counters.at("iterations"));
      EXPECT_EQ(first.counters.at("tree_size"), again.counters.at("tree_size"));
      EXPECT_NE(first.waypoints_m, other.waypoints_m) << toString(a) << " on " << sc->name;
    }
  }
}

struct Stats {
  int runs = 0;
  int solved = 0;
  int invalid = 0;
};

Stats runMany(const core::Scenario& sc, OmplAlgorithm a, int runs, std::uint64_t iterations) {
  Stats st;
  for (int i = 0; i < runs; ++i) {
    OmplPlanner planner(testSettings(a, 1000 + static_cast<std::uint64_t>(i), iterations));
    const auto r = planner.plan(sc.world, {sc.start, sc.goal});
    ++st.runs;
    if (!r) continue;
    ++st.solved;
    if (!benchValidate(sc.world, r).ok()) ++st.invalid;
    EXPECT_GT(r.counters.at("iterations"), 0.0);
    EXPECT_GT(r.counters.at("tree_size"), 1.0);
  }
  return st;
}

core::Scenario procedural3d() {
  core::ProceduralSettings ps;
  ps.nx = 24;
  ps.ny = 24;
  ps.nz = 8;
  ps.cell_size_m = 10.0;
  ps.density = 0.25;
  ps.moving = 4;
  ps.seed = 4;
  return core::generateProcedural(ps);
}

// 100 seeded runs each (deterministic budgets: the rates below are exact, not flaky).
TEST(OmplPlanner, RrtStarSolvesPaper3dAndAProceduralMapAtLeast97Percent) {
  for (const core::Scenario& sc : {core::builtinScenario("paper-3d"), procedural3d()}) {
    const Stats st = runMany(sc, OmplAlgorithm::RRTstar, 100, 2000);
    EXPECT_GE(st.solved, 97) << sc.name;
    EXPECT_EQ(st.invalid, 0) << sc.name;
  }
}

TEST(OmplPlanner, InformedRrtStarAndBitStarSolvePaper3dAndAProceduralMap) {
  for (const core::Scenario& sc : {core::builtinScenario("paper-3d"), procedural3d()}) {
    for (const OmplAlgorithm a : {OmplAlgorithm::InformedRRTstar, OmplAlgorithm::BITstar}) {
      const Stats st = runMany(sc, a, 100, 2000);
      EXPECT_GE(st.solved, 97) << toString(a) << " on " << sc.name;
      EXPECT_EQ(st.invalid, 0) << toString(a) << " on " << sc.name;
    }
  }
}

// Large Moving AI maps: a seeded sample of each map's problems, the default settings (sampling region
// around the query, tree from the more enclosed end) with a deterministic budget of iterations, so
// the counts are exact on any machine. Thresholds: the counts measured (RRT*, 3000 iterations:
// Simple 29/30, A1 30/30); with the whole map sampled and the tree rooted at the start, Simple's
// queries into its 3x3-cell tube fail (bench_ompl, docs/results/planners.md).
TEST(OmplPlanner, RrtStarSolvesLargeMovingAiMapSamples) {
  struct Case {
    const char* map;
    const char* scen;
    int min_solved;
  };
  for (const Case& c : {Case{"movingai/3d/Simple.3dmap", "movingai/3d/Simple.3dmap.3dscen", 29},
                        Case{"movingai/3d/A1.3dmap", "movingai/3d/A1.3dmap.3dscen", 30}}) {
    const core::World world(core::io::readMovingAiAnyMap(test::dataPath(c.map)));
    auto problems = core::io::readMovingAiAnyScen(test::dataPath(c.scen));
    std::mt19937_64 rng(20251216);
    std::shuffle(problems.begin(), problems.end(), rng);
    problems.resize(30);
    int solved = 0;
    for (std::size_t i = 0; i < problems.size(); ++i) {
      OmplSettings s;
      s.seed = 100 + i;
      s.max_iterations = 3000;
      s.time_budget_ms = 30000.0;
      const auto r = OmplPlanner(s).plan(world, {problems[i].start, problems[i].goal});
      if (!r) continue;
      ++solved;
      EXPECT_TRUE(core::validatePath(world, r.waypoints_m).ok()) << c.map << " problem " << i;
      // Within the continuous planners' usual margin of the grid optimum (ratios below 1 are normal).
      EXPECT_LT(r.length_m, 1.3 * problems[i].optimal_length * world.cellSize()) << c.map << " problem " << i;
    }
    EXPECT_GE(solved, c.min_solved) << c.map;
  }
}

TEST(OmplPlanner, StopsAtTheCostThreshold) {
  const core::Scenario sc = core::builtinScenario("paper-flight");
  for (const OmplAlgorithm a : kAll) {
    OmplSettings s = testSettings(a, 5, 20000);
    s.stop_ratio = 0.0;
    s.simplify = false;
    s.cost_threshold_m = 1300.0;  // the straight line is 1258.6 m
    const auto r = OmplPlanner(s).plan(sc.world, {sc.start, sc.goal});
    ASSERT_TRUE(r) << toString(a);
    EXPECT_LE(r.length_m, 1300.0);
    EXPECT_LT(r.counters.at("iterations"), 20000.0) << toString(a) << " did not stop early";
  }
}

TEST(OmplPlanner, SimplifyingShortensAndKeepsPathsValid) {
  const core::Scenario sc = core::builtinScenario("paper-flight");
  OmplSettings s = testSettings(OmplAlgorithm::RRTstar, 9, 800);
  s.stop_ratio = 0.0;
  s.simplify = false;
  const auto raw = OmplPlanner(s).plan(sc.world, {sc.start, sc.goal});
  s.simplify = true;
  const auto simple = OmplPlanner(s).plan(sc.world, {sc.start, sc.goal});
  ASSERT_TRUE(raw);
  ASSERT_TRUE(simple);
  EXPECT_LT(simple.length_m, raw.length_m);
  // The result is the shortest simplified path among the planner's solutions; its own raw length
  // is reported.
  EXPECT_GE(simple.counters.at("raw_length_m"), simple.length_m);
  EXPECT_GE(simple.counters.at("raw_length_m"), raw.length_m - 1e-9);
  EXPECT_TRUE(benchValidate(sc.world, simple).ok());
  EXPECT_LE(simple.waypoints_m.size(), raw.waypoints_m.size());
}

// The progress is the anytime curve of the path that would be returned: it starts at the first
// solution, gets strictly shorter, ends at the returned path, and never after the time used.
TEST(OmplPlanner, ProgressIsTheReturnedPathsAnytimeCurve) {
  for (const core::Scenario& sc : {core::builtinScenario("paper-3d"), core::builtinScenario("paper-flight")}) {
    for (const OmplAlgorithm a : kAll) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        OmplSettings s = testSettings(a, seed, 1500);
        s.stop_ratio = 0.0;  // the whole budget: several improvements
        const auto r = OmplPlanner(s).plan(sc.world, {sc.start, sc.goal});
        ASSERT_TRUE(r) << toString(a) << " on " << sc.name << ": " << r.message;
        ASSERT_FALSE(r.progress.empty()) << toString(a);
        EXPECT_GT(r.progress.front().time_ms, 0.0);
        EXPECT_LE(r.progress.back().time_ms, r.planning_ms);
        EXPECT_DOUBLE_EQ(r.progress.back().length_m, r.length_m);
        for (std::size_t i = 1; i < r.progress.size(); ++i) {
          EXPECT_GE(r.progress[i].time_ms, r.progress[i - 1].time_ms);
          EXPECT_LT(r.progress[i].length_m, r.progress[i - 1].length_m);
        }
      }
    }
  }
  // No path, no progress.
  OmplSettings s = testSettings(OmplAlgorithm::RRTstar, 1, 300);
  const auto closed = OmplPlanner(s).plan(wallWorld(false), {{2, 2, 1}, {17, 2, 1}});
  EXPECT_FALSE(closed);
  EXPECT_TRUE(closed.progress.empty());
}

// The query region is the bounding box of the informed set of region_ratio × the straight-line
// distance; a stage that finds no path grows it in place until it covers the map. The hole of the
// wall world lies 60 m off a 150 m query: outside the first region (ratio 1.05), inside a later one.
TEST(OmplPlanner, QueryRegionGrowsUntilThePathFitsAndOnlyThen) {
  const core::World world = wallWorld(true);
  for (const OmplAlgorithm a : kAll) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      OmplSettings s = testSettings(a, seed, 20000);
      s.region_ratio = 1.05;
      s.region_margin_cells = 0.0;
      s.region_stage_iterations = 300;
      const auto r = OmplPlanner(s).plan(world, {{2, 2, 1}, {17, 2, 1}});
      ASSERT_TRUE(r) << toString(a) << " seed " << seed << ": " << r.message;
      EXPECT_FALSE(crossesWallOutsideHole(world, r.waypoints_m));
      EXPECT_GT(r.counters.at("region_stages"), 1.0) << toString(a);
      EXPECT_TRUE(core::validatePath(world, r.waypoints_m).ok());
    }
  }
  // An open map: the first region suffices, a small part of the map.
  const core::World open(core::VoxelGrid(60, 60, 20, 10.0));
  for (const OmplAlgorithm a : kAll) {
    const auto r = OmplPlanner(testSettings(a, 1)).plan(open, {{20, 20, 5}, {30, 25, 8}});
    ASSERT_TRUE(r) << toString(a);
    EXPECT_EQ(r.counters.at("region_stages"), 1.0) << toString(a);
    EXPECT_LT(r.counters.at("region_fraction"), 0.1) << toString(a);
    // The map region is the whole map.
    OmplSettings s = testSettings(a, 1);
    s.sampling_region = baselines::OmplSamplingRegion::Map;
    const auto m = OmplPlanner(s).plan(open, {{20, 20, 5}, {30, 25, 8}});
    ASSERT_TRUE(m);
    EXPECT_EQ(m.counters.at("region_fraction"), 1.0);
  }
}

// OMPL's PathSimplifier, when asked for, keeps paths valid (around movers too: a simplified path that
// meets one is dropped), and the result is never longer than the planner's own path.
TEST(OmplPlanner, OmplPathSimplifierKeepsPathsValid) {
  const core::Scenario flight = core::builtinScenario("paper-flight");
  const core::Scenario p3 = core::builtinScenario("paper-3d");
  for (const core::Scenario* sc : {&flight, &p3}) {
    for (const OmplAlgorithm a : kAll) {
      OmplSettings s = testSettings(a, 4, 800);
      s.ompl_simplifier = true;
      const auto r = OmplPlanner(s).plan(sc->world, {sc->start, sc->goal});
      ASSERT_TRUE(r) << toString(a) << " on " << sc->name << ": " << r.message;
      EXPECT_TRUE(benchValidate(sc->world, r).ok()) << toString(a) << " on " << sc->name;
      EXPECT_LE(r.length_m, r.counters.at("raw_length_m") + 1e-9);
    }
  }
}

TEST(OmplPlanner, StatusesForBadEnds) {
  core::VoxelGrid g(10, 10, 3, 1.0);
  g.setOccupied({5, 5, 1});
  const core::World world(g);
  OmplPlanner planner(testSettings(OmplAlgorithm::RRTstar, 1, 100));
  EXPECT_EQ(planner.plan(world, {{5, 5, 1}, {1, 1, 1}}).status, PlanStatus::InvalidStart);
  EXPECT_EQ(planner.plan(world, {{1, 1, 1}, {5, 5, 1}}).status, PlanStatus::InvalidGoal);
  EXPECT_EQ(planner.plan(world, {{1, 1, 1}, {1, 1, 9}}).status, PlanStatus::InvalidGoal);
  const auto same = planner.plan(world, {{1, 1, 1}, {1, 1, 1}});
  ASSERT_TRUE(same);
  EXPECT_EQ(same.waypoints_m.size(), 1u);
  EXPECT_DOUBLE_EQ(same.length_m, 0.0);
}

TEST(OmplPlanner, SettingsValidationNamesTheField) {
  const auto message = [](const OmplSettings& s) { return test::validationMessage(s); };
  OmplSettings s;
  EXPECT_EQ(message(s), "");
  s.time_budget_ms = 0.0;
  EXPECT_NE(message(s).find("time_budget_ms"), std::string::npos);
  s = {};
  s.goal_bias = 1.0;
  EXPECT_NE(message(s).find("goal_bias"), std::string::npos);
  s = {};
  s.stop_ratio = 0.5;
  EXPECT_NE(message(s).find("stop_ratio"), std::string::npos);
  s = {};
  s.range_m = -1.0;
  EXPECT_NE(message(s).find("range_m"), std::string::npos);
  s = {};
  s.region_ratio = 1.0;
  EXPECT_NE(message(s).find("region_ratio"), std::string::npos);
  s = {};
  s.region_growth = 0.5;
  EXPECT_NE(message(s).find("region_growth"), std::string::npos);
  s = {};
  s.region_stage_iterations = 0;
  EXPECT_NE(message(s).find("region_stage_iterations"), std::string::npos);
  s = {};
  s.range_ratio = -0.1;
  EXPECT_NE(message(s).find("range_ratio"), std::string::npos);
  s = {};
  s.cost_threshold_m = -3.0;
  EXPECT_NE(message(s).find("cost_threshold_m"), std::string::npos);
  EXPECT_THROW(OmplPlanner{s}, std::invalid_argument);
}

TEST(OmplPlanner, OmplMessagesGoToTheLogCallbackNotTheConsole) {
  const core::Scenario sc = core::builtinScenario("paper-3d");
  std::vector<std::string> lines;
  OmplSettings s = testSettings(OmplAlgorithm::BITstar, 2, 300);
  s.log = [&](const std::string& line) { lines.push_back(line); };
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const auto r = OmplPlanner(s).plan(sc.world, {sc.start, sc.goal});
  const auto r2 = OmplPlanner(testSettings(OmplAlgorithm::RRTstar, 2, 300)).plan(sc.world, {sc.start, sc.goal});
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_FALSE(lines.empty());
  EXPECT_TRUE(r);
  EXPECT_TRUE(r2);
}

}  // namespace
}  // namespace gmaponet
