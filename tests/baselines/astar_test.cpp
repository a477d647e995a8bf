// A* on small hand-made worlds: connectivities, statuses, budgets and the space–time variant.

#include <gtest/gtest.h>

#include <cmath>

#include "baselines/astar.hpp"
#include "core/reachability.hpp"
#include "core/validator.hpp"

namespace gmaponet {
namespace {

using core::Cell;
using core::Connectivity;
using core::PlanStatus;

core::World openGrid(int nx, int ny, int nz, double cell = 1.0) { return core::World(core::VoxelGrid(nx, ny, nz, cell)); }

TEST(AStar, StraightAndDiagonalLengthsInOpenSpace) {
  const auto world = openGrid(10, 10, 1, 2.0);
  baselines::AStar astar;
  const auto r = astar.plan(world, {{0, 0, 0}, {9, 4, 0}});
  ASSERT_TRUE(r);
  EXPECT_NEAR(r.length_m, 2.0 * (4 * std::sqrt(2.0) + 5), 1e-12);
  // Straight runs are compressed to their ends, so the waypoints span the same length.
  EXPECT_EQ(r.cells.size(), 10u);
  EXPECT_LT(r.waypoints_m.size(), r.cells.size());
  EXPECT_NEAR(core::polylineLength(r.waypoints_m), r.length_m, 1e-9);
}

TEST(AStar, FourConnectedIsManhattan) {
  const auto world = openGrid(10, 10, 1);
  baselines::AStarSettings s;
  s.connectivity = Connectivity::Four;
  baselines::AStar astar(s);
  const auto r = astar.plan(world, {{1, 2, 0}, {8, 7, 0}});
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r.length_m, 12.0);
}

TEST(AStar, EighteenAndSixConnectedIn3D) {
  const auto world = openGrid(8, 8, 8);
  baselines::AStarSettings s;
  s.connectivity = Connectivity::Eighteen;
  const auto r18 = baselines::AStar(s).plan(world, {{0, 0, 0}, {3, 3, 3}});
  ASSERT_TRUE(r18);
  // (3,3,3) needs L1 = 9 units; at most 4 two-axis moves: 4·√2 + 1.
  EXPECT_NEAR(r18.length_m, 4 * std::sqrt(2.0) + 1.0, 1e-12);
  s.connectivity = Connectivity::Six;
  const auto r6 = baselines::AStar(s).plan(world, {{0, 0, 0}, {3, 3, 3}});
  EXPECT_DOUBLE_EQ(r6.length_m, 9.0);
  const auto r26 = baselines::AStar().plan(world, {{0, 0, 0}, {3, 3, 3}});
  EXPECT_NEAR(r26.length_m, 3 * std::sqrt(3.0), 1e-12);
}

TEST(AStar, NoCornerCutting) {
  core::VoxelGrid g(3, 3, 1, 1.0);
  g.setOccupied({1, 0, 0});
  const core::World world(g);
  const auto r = baselines::AStar().plan(world, {{0, 0, 0}, {2, 1, 0}});
  ASSERT_TRUE(r);
  // With corner cutting the path would be (0,0)→(1,1)→(2,1), 1 + √2; the diagonal's bounding box holds
  // the blocked (1,0), so the optimum is (0,0)→(0,1)→(1,1)→(2,1), length 3.
  EXPECT_NEAR(r.length_m, 3.0, 1e-12);
  for (const auto& c : r.cells) EXPECT_FALSE(g.occupied(c));
  EXPECT_TRUE(core::validatePath(world, r.waypoints_m).ok());
}

TEST(AStar, StatusesForBadEndsAndNoPath) {
  core::VoxelGrid g(5, 5, 1, 1.0);
  for (int y = 0; y < 5; ++y) g.setOccupied({2, y, 0});
  const core::World world(g);
  baselines::AStar astar;
  EXPECT_EQ(astar.plan(world, {{0, 0, 0}, {4, 4, 0}}).status, PlanStatus::NoPath);
  EXPECT_EQ(astar.plan(world, {{2, 0, 0}, {4, 4, 0}}).status, PlanStatus::InvalidStart);
  EXPECT_EQ(astar.plan(world, {{0, 0, 0}, {2, 2, 0}}).status, PlanStatus::InvalidGoal);
  EXPECT_EQ(astar.plan(world, {{-1, 0, 0}, {4, 4, 0}}).status, PlanStatus::InvalidStart);
  EXPECT_EQ(astar.plan(world, {{0, 0, 0}, {9, 4, 0}}).status, PlanStatus::InvalidGoal);
}

TEST(AStar, WrongConnectivityForTheGridFails) {
  baselines::AStarSettings s;
  s.connectivity = Connectivity::TwentySix;
  const auto r = baselines::AStar(s).plan(openGrid(4, 4, 1), {{0, 0, 0}, {3, 3, 0}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
}

TEST(AStar, ExpansionBudgetGivesTimeout) {
  baselines::AStarSettings s;
  s.max_expansions = 1024;
  core::VoxelGrid g(200, 200, 1, 1.0);
  for (int y = 0; y < 199; ++y) g.setOccupied({100, y, 0});
  const auto r = baselines::AStar(s).plan(core::World(g), {{0, 0, 0}, {199, 0, 0}});
  EXPECT_EQ(r.status, PlanStatus::Timeout);
}

TEST(AStar, SettingsValidation) {
  baselines::AStarSettings s;
  s.wait_cost_cells = -1.0;
  EXPECT_THROW(baselines::AStar{s}, std::invalid_argument);
}

// A corridor one cell wide with a mover sweeping across it: the static path collides, the space–time
// path waits and stays collision-free at every sampled time.
TEST(AStarSpaceTime, WaitsForAMoverInACorridor) {
  core::VoxelGrid g(7, 3, 1, 10.0);
  for (int x = 0; x < 7; ++x) {
    if (x != 3) {
      g.setOccupied({x, 0, 0});
      g.setOccupied({x, 2, 0});
    }
  }
  core::MovingObstacle m;  // moves up and down through the corridor column x = 3
  m.waypoints_m = {g.center({3, 0, 0}), g.center({3, 2, 0})};
  m.speed_mps = 10.0;  // one cell per step
  m.half_extent_m = core::Vec3::Constant(4.5);
  m.phase_s = 10.0;    // at t = 0 it is in the corridor row (y = 1)
  const core::World world(g, {}, {m}, {}, 1.0 * 10.0 / 10.0);
  const core::PlanQuery q{{0, 1, 0}, {6, 1, 0}};
  baselines::AStarSettings static_settings;
  static_settings.time_aware = false;
  const auto naive = baselines::AStar(static_settings).plan(world, q);
  ASSERT_TRUE(naive);
  const auto timed = baselines::AStar().plan(world, q);
  ASSERT_TRUE(timed) << timed.message;
  EXPECT_DOUBLE_EQ(timed.length_m, naive.length_m);  // waiting costs no length
  ASSERT_EQ(timed.times_s.size(), timed.waypoints_m.size());
  const auto report = core::validatePath(world, timed.waypoints_m, timed.times_s);
  EXPECT_EQ(report.count(core::ViolationKind::MovingCollision), 0u) << report.brief();
  EXPECT_GT(timed.counters.at("steps"), 6.0);
}

TEST(AStarSpaceTime, AgreesWithBreadthFirstReachability) {
  core::VoxelGrid g(6, 1, 1, 10.0);
  core::MovingObstacle m;  // parked on the only corridor forever
  m.waypoints_m = {g.center({3, 0, 0})};
  m.half_extent_m = core::Vec3::Constant(4.5);
  const core::World world(g, {}, {m}, {}, 1.0);
  const core::PlanQuery q{{0, 0, 0}, {5, 0, 0}};
  baselines::AStarSettings s;
  s.max_steps = 30;
  EXPECT_EQ(baselines::AStar(s).plan(world, q).status, PlanStatus::NoPath);
  EXPECT_FALSE(core::reachableInTime(world, q.start, q.goal, Connectivity::Eight, 30));
}

}  // namespace
}  // namespace gmaponet
