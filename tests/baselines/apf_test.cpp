// Artificial potential field: never through an obstacle, local minima and their escapes, moving
// obstacles at constant-speed times, determinism, statistics on paper-3d and procedural 3D maps.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "baselines/apf.hpp"
#include "core/builtin_scenarios.hpp"
#include "core/procedural.hpp"
#include "core/raycast.hpp"
#include "core/validator.hpp"
#include "tests/test_util.hpp"

namespace gmaponet {
namespace {

using baselines::ApfEscape;
using baselines::ApfPlanner;
using baselines::ApfSettings;
using core::Cell;
using core::PlanStatus;

// As `gmaponet bench` validates: the planner's times, or constant-speed times at the world's grid
// speed (core::planTimes).
core::ValidationReport benchValidate(const core::World& world, const core::PlanResult& r) {
  return core::validatePath(world, r.waypoints_m, world.hasMovers() ? core::planTimes(r, world) : r.times_s);
}

ApfSettings seeded(std::uint64_t seed) {
  ApfSettings s;
  s.seed = seed;
  s.time_budget_ms = 20000.0;  // runs end by their step limit: reproducible on a loaded machine
  return s;
}

// A cup open towards the start: the goal pulls the vehicle into it (a classic local minimum).
core::World cupWorld() {
  core::VoxelGrid g(30, 30, 1, 10.0);
  for (int y = 8; y <= 22; ++y) g.setOccupied({20, y, 0});  // bottom of the cup, facing the start
  for (int x = 12; x <= 20; ++x) {
    g.setOccupied({x, 8, 0});
    g.setOccupied({x, 22, 0});
  }
  return core::World(g);
}

TEST(ApfPlanner, EscapesTheLocalMinimumOfACup) {
  const core::World world = cupWorld();
  const core::PlanQuery q{{5, 15, 0}, {27, 15, 0}};
  ApfSettings plain = seeded(1);
  plain.escape = ApfEscape::None;
  const auto stuck = ApfPlanner(plain).plan(world, q);
  EXPECT_EQ(stuck.status, PlanStatus::NoPath);
  EXPECT_NE(stuck.message.find("local minimum"), std::string::npos);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto r = ApfPlanner(seeded(seed)).plan(world, q);
    ASSERT_TRUE(r) << "seed " << seed << ": " << r.message;
    EXPECT_GE(r.counters.at("escapes"), 1.0);
    EXPECT_TRUE(core::validatePath(world, r.waypoints_m).ok());
    EXPECT_EQ(r.waypoints_m.front(), world.grid().center(q.start));
    EXPECT_EQ(r.waypoints_m.back(), world.grid().center(q.goal));
  }
}

TEST(ApfPlanner, NeverThroughAOneCellWall) {
  for (const bool hole : {true, false}) {
    core::VoxelGrid g(20, 10, 5, 10.0);
    for (int z = 0; z < 5; ++z)
      for (int y = 0; y < 10; ++y)
        if (!(hole && y == 8 && z == 3)) g.setOccupied({10, y, z});
    const core::World world(g);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const auto r = ApfPlanner(seeded(seed)).plan(world, {{2, 2, 1}, {17, 2, 1}});
      if (!hole) {
        EXPECT_TRUE(r.status == PlanStatus::NoPath || r.status == PlanStatus::Timeout) << toString(r.status);
        EXPECT_TRUE(r.waypoints_m.empty());
        continue;
      }
      ASSERT_TRUE(r) << "seed " << seed << ": " << r.message;
      EXPECT_TRUE(core::validatePath(world, r.waypoints_m).ok());
      for (std::size_t i = 0; i + 1 < r.waypoints_m.size(); ++i) {
        core::forEachCellOnSegment(g, r.waypoints_m[i], r.waypoints_m[i + 1], [&](const Cell& c) {
          EXPECT_FALSE(c.x == 10 && !(c.y == 8 && c.z == 3)) << "crosses the wall at " << c;
          return true;
        });
      }
    }
  }
}

TEST(ApfPlanner, MoversRepelAndAreAvoidedAtConstantSpeedTimes) {
  core::VoxelGrid g(20, 9, 3, 10.0);
  core::MovingObstacle m;  // crosses the straight line y = 45 m at x = 105 m when the vehicle does (t = 8 s)
  m.waypoints_m = {{105.0, 5.0, 15.0}, {105.0, 85.0, 15.0}};
  m.speed_mps = 8.0;
  m.half_extent_m = {6.0, 6.0, 6.0};
  m.phase_s = -3.0;
  const core::World world(g, {}, {m}, core::GeoOrigin{}, 1.0);
  const core::PlanQuery q{{2, 4, 1}, {17, 4, 1}};
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto r = ApfPlanner(seeded(seed)).plan(world, q);
    ASSERT_TRUE(r) << r.message;
    EXPECT_TRUE(benchValidate(world, r).ok()) << benchValidate(world, r).brief();
    const auto expected = core::constantSpeedTimes(r.waypoints_m, 10.0, 0.0);
    ASSERT_EQ(r.times_s.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(r.times_s[i], expected[i], 1e-9);
  }
  // Blind to the mover, the field leads straight through it.
  ApfSettings blind = seeded(1);
  blind.avoid_movers = false;
  const auto r = ApfPlanner(blind).plan(world, q);
  ASSERT_TRUE(r);
  EXPECT_FALSE(benchValidate(world, r).ok());
}

TEST(ApfPlanner, SameSeedSamePath) {
  const core::Scenario p3 = core::builtinScenario("paper-3d");
  const core::World cup = cupWorld();
  ApfPlanner a(seeded(4));
  const auto first = a.plan(p3.world, {p3.start, p3.goal});
  const auto other = ApfPlanner(seeded(5)).plan(p3.world, {p3.start, p3.goal});
  (void)a.plan(cup, {{5, 15, 0}, {27, 15, 0}});
  const auto again = a.plan(p3.world, {p3.start, p3.goal});
  ASSERT_TRUE(first);
  ASSERT_TRUE(other);
  EXPECT_GE(first.counters.at("random_walks"), 1.0);  // randomness was used
  EXPECT_EQ(first.waypoints_m, again.waypoints_m);
  EXPECT_EQ(first.counters, again.counters);
  EXPECT_NE(first.counters.at("raw_length_m"), other.counters.at("raw_length_m"));
}

struct Stats {
  int solved = 0;
  int invalid = 0;
};

Stats runMany(const std::vector<core::Scenario>& scenarios, int runs, const ApfSettings& base) {
  Stats st;
  for (int i = 0; i < runs; ++i) {
    const core::Scenario& sc = scenarios[static_cast<std::size_t>(i) % scenarios.size()];
    ApfSettings s = base;
    s.seed = 100 + static_cast<std::uint64_t>(i);
    const auto r = ApfPlanner(s).plan(sc.world, {sc.start, sc.goal});
    if (!r) continue;
    ++st.solved;
    if (!benchValidate(sc.world, r).ok()) ++st.invalid;
  }
  return st;
}

std::vector<core::Scenario> proceduralMaps(int count) {
  std::vector<core::Scenario> out;
  for (int k = 0; k < count; ++k) {
    core::ProceduralSettings ps;
    ps.nx = 24;
    ps.ny = 24;
    ps.nz = 8;
    ps.cell_size_m = 10.0;
    ps.density = 0.25;
    ps.moving = 4;
    ps.seed = 1 + static_cast<std::uint64_t>(k);
    out.push_back(core::generateProcedural(ps));
  }
  return out;
}

// The rates asserted are the ones measured (runs end by their step limit, so they are exact):
// with random walks then the wavefront, 100 / 100 on paper-3d, on one procedural 3D map and over
// 100 procedural 3D maps; random walks alone 100 / 100 on paper-3d and 90 / 100 over the 100 maps;
// without escapes the field stalls on paper-3d every time and solves 13 of the 100 maps.
TEST(ApfPlanner, SuccessRatesOnPaper3dAndProceduralMaps) {
  const std::vector<core::Scenario> p3{core::builtinScenario("paper-3d")};
  const std::vector<core::Scenario> one = proceduralMaps(1);
  const std::vector<core::Scenario> many = proceduralMaps(100);
  const ApfSettings defaults = seeded(1);
  for (const auto* set : {&p3, &one, &many}) {
    const Stats st = runMany(*set, 100, defaults);
    EXPECT_EQ(st.solved, 100) << set->front().name;
    EXPECT_EQ(st.invalid, 0) << set->front().name;
  }
  ApfSettings walks = defaults;
  walks.escape = ApfEscape::RandomWalk;
  EXPECT_EQ(runMany(p3, 100, walks).solved, 100);
  const Stats walks_many = runMany(many, 100, walks);
  EXPECT_GE(walks_many.solved, 90);
  EXPECT_LT(walks_many.solved, 100);  // the wavefront is what closes the gap
  EXPECT_EQ(walks_many.invalid, 0);
  ApfSettings plain = defaults;
  plain.escape = ApfEscape::None;
  EXPECT_EQ(runMany(p3, 100, plain).solved, 0);
  const Stats plain_many = runMany(many, 100, plain);
  EXPECT_LE(plain_many.solved, 13);
  EXPECT_EQ(plain_many.invalid, 0);
}

TEST(ApfPlanner, StatusesForBadEndsAndTheStepLimit) {
  core::VoxelGrid g(10, 10, 3, 1.0);
  g.setOccupied({5, 5, 1});
  const core::World world(g);
  ApfPlanner planner;
  EXPECT_EQ(planner.plan(world, {{5, 5, 1}, {1, 1, 1}}).status, PlanStatus::InvalidStart);
  EXPECT_EQ(planner.plan(world, {{1, 1, 1}, {5, 5, 1}}).status, PlanStatus::InvalidGoal);
  const auto same = planner.plan(world, {{1, 1, 1}, {1, 1, 1}});
  ASSERT_TRUE(same);
  EXPECT_EQ(same.waypoints_m.size(), 1u);
  ApfSettings tight;
  tight.max_iterations = 3;
  const auto r = ApfPlanner(tight).plan(world, {{0, 0, 0}, {9, 9, 2}});
  EXPECT_EQ(r.status, PlanStatus::Timeout);
  EXPECT_EQ(r.counters.at("iterations"), 3.0);
}

TEST(ApfPlanner, SettingsValidationNamesTheField) {
  const auto message = [](const ApfSettings& s) { return test::validationMessage(s); };
  ApfSettings s;
  EXPECT_EQ(message(s), "");
  s.step_cells = 1.5;
  EXPECT_NE(message(s).find("step_cells"), std::string::npos);
  s = {};
  s.influence_cells = 0.0;
  EXPECT_NE(message(s).find("influence_cells"), std::string::npos);
  s = {};
  s.repulsive_gain = -1.0;
  EXPECT_NE(message(s).find("repulsive_gain"), std::string::npos);
  s = {};
  s.walk_steps = 0;
  EXPECT_NE(message(s).find("walk_steps"), std::string::npos);
  EXPECT_THROW(ApfPlanner{s}, std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet
