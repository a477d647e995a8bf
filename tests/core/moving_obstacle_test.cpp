#include <gtest/gtest.h>

#include "core/moving_obstacle.hpp"
#include "core/world.hpp"

namespace gmaponet::core {
namespace {

TEST(MovingObstacle, PingPongAndLoopPositions) {
  MovingObstacle m;
  m.waypoints_m = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  m.speed_mps = 2.0;
  EXPECT_DOUBLE_EQ(m.cycleLength(), 40.0);
  EXPECT_TRUE(m.positionAt(0).isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(m.positionAt(2.5).isApprox(Vec3(5, 0, 0)));
  EXPECT_TRUE(m.positionAt(7.5).isApprox(Vec3(10, 5, 0)));
  EXPECT_TRUE(m.positionAt(12.5).isApprox(Vec3(10, 5, 0)));  // on the way back
  EXPECT_TRUE(m.positionAt(20.0).isApprox(Vec3(0, 0, 0)));
  m.mode = MotionMode::Loop;
  EXPECT_NEAR(m.cycleLength(), 20.0 + std::sqrt(200.0), 1e-12);
  EXPECT_TRUE(m.positionAt(10.0 + std::sqrt(200.0) / 4.0).isApprox(Vec3(5, 5, 0)));
  m.phase_s = 5.0;
  EXPECT_TRUE(m.positionAt(0.0).isApprox(Vec3(10, 0, 0)));
}

TEST(MovingObstacle, CellOverlapAndDistance) {
  MovingObstacle m;
  m.waypoints_m = {{15, 5, 5}};
  m.half_extent_m = Vec3::Constant(4.5);
  EXPECT_TRUE(m.overlapsCell({1, 0, 0}, 10.0, 0.0));
  EXPECT_FALSE(m.overlapsCell({0, 0, 0}, 10.0, 0.0));
  EXPECT_FALSE(m.overlapsCell({2, 0, 0}, 10.0, 0.0));
  EXPECT_DOUBLE_EQ(m.distance({0, 5, 5}, 0.0), 10.5);
  EXPECT_DOUBLE_EQ(m.distance({15, 5, 5}, 0.0), 0.0);
  const World w(VoxelGrid(4, 1, 1, 10.0), {}, {m}, {}, 1.0);
  EXPECT_TRUE(w.movingOccupied({1, 0, 0}, 3.0));
  EXPECT_FALSE(w.freeAt({1, 0, 0}, 3.0));
  EXPECT_TRUE(w.freeAt({2, 0, 0}, 3.0));
}

TEST(MovingObstacle, ValidationRejectsNonsense) {
  MovingObstacle m;
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m.waypoints_m = {{0, 0, 0}};
  m.speed_mps = -1;
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m.speed_mps = 1;
  m.half_extent_m = {1, 0, 1};
  EXPECT_THROW(m.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet::core
