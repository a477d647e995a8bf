#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

// Another vehicle's trajectory as an obstacle: 10 m in 2 s, a 3 s hover, 10 m up in 1 s.
MovingObstacle timedSample() {
  return MovingObstacle::timed({{0, 0, 0}, {10, 0, 0}, {10, 0, 0}, {10, 0, 10}}, {1.0, 3.0, 6.0, 7.0},
                               Vec3::Constant(1.0));
}

TEST(MovingObstacle, TimedFollowsItsTimetableAndHoldsItsEnds) {
  const MovingObstacle m = timedSample();
  EXPECT_EQ(m.mode, MotionMode::Timed);
  EXPECT_DOUBLE_EQ(m.speed_mps, 10.0);  // the fastest piece
  EXPECT_DOUBLE_EQ(m.cycleLength(), 20.0);
  EXPECT_TRUE(m.positionAt(-5.0).isApprox(Vec3(0, 0, 0)));  // before: the first point
  EXPECT_TRUE(m.positionAt(2.0).isApprox(Vec3(5, 0, 0)));
  EXPECT_TRUE(m.positionAt(4.5).isApprox(Vec3(10, 0, 0)));  // hovering
  EXPECT_TRUE(m.positionAt(6.5).isApprox(Vec3(10, 0, 5)));
  EXPECT_TRUE(m.positionAt(100.0).isApprox(Vec3(10, 0, 10)));  // after: the last point
  EXPECT_TRUE(m.velocityAt(0.0).isZero());
  EXPECT_TRUE(m.velocityAt(1.0).isApprox(Vec3(5, 0, 0)));  // one-sided: the piece that starts here
  EXPECT_TRUE(m.velocityAt(3.0).isZero());
  EXPECT_TRUE(m.velocityAt(6.2).isApprox(Vec3(0, 0, 10)));
  EXPECT_TRUE(m.velocityAt(7.0).isZero());
  EXPECT_EQ(m.breakTimes(0.0, 6.5), (std::vector<double>{1.0, 3.0, 6.0}));
  EXPECT_EQ(m.breakTimes(3.0, 7.0), (std::vector<double>{6.0}));  // open interval
  // Velocity agrees with the finite difference of the position inside every piece.
  for (double t : {1.5, 2.9, 4.0, 6.7}) {
    const Vec3 fd = (m.positionAt(t + 1e-6) - m.positionAt(t - 1e-6)) / 2e-6;
    EXPECT_TRUE(fd.isApprox(m.velocityAt(t), 1e-6) || (fd.isZero(1e-6) && m.velocityAt(t).isZero())) << t;
  }
  // The world sees it where the timetable puts it.
  const World w(VoxelGrid(3, 1, 2, 10.0), {}, {m}, {}, 1.0);
  EXPECT_TRUE(w.movingOccupied({0, 0, 0}, 1.5));
  EXPECT_TRUE(w.movingOccupied({1, 0, 0}, 4.0));
  EXPECT_FALSE(w.movingOccupied({2, 0, 0}, 4.0));
  EXPECT_TRUE(w.movingOccupied({1, 0, 0}, 6.5));   // climbing at (10, 0, 5): the box is z in [4, 6]
  EXPECT_FALSE(w.movingOccupied({1, 0, 1}, 6.5));  // not yet up to z = 10
  EXPECT_TRUE(w.movingOccupied({1, 0, 1}, 50.0));
}

TEST(MovingObstacle, CyclicVelocityAndBreaksMatchThePositions) {
  MovingObstacle m;
  m.waypoints_m = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  m.speed_mps = 2.0;
  for (MotionMode mode : {MotionMode::PingPong, MotionMode::Loop}) {
    m.mode = mode;
    for (double t = 0.3; t < 40.0; t += 1.7) {
      const Vec3 fd = (m.positionAt(t + 1e-6) - m.positionAt(t - 1e-6)) / 2e-6;
      EXPECT_TRUE(fd.isApprox(m.velocityAt(t), 1e-5)) << t;
    }
  }
  m.mode = MotionMode::PingPong;  // turns at 5 s (corner), 10 s (end), 15 s (corner), 20 s (start), 25 s
  EXPECT_EQ(m.breakTimes(4.0, 21.0), (std::vector<double>{5.0, 10.0, 15.0, 20.0}));
}

TEST(MovingObstacle, TimedValidation) {
  EXPECT_THROW(MovingObstacle::timed({{0, 0, 0}, {1, 0, 0}}, {0.0}, Vec3::Ones()), std::invalid_argument);
  EXPECT_THROW(MovingObstacle::timed({{0, 0, 0}, {1, 0, 0}}, {1.0, 0.5}, Vec3::Ones()), std::invalid_argument);
  EXPECT_THROW(MovingObstacle::timed({{0, 0, 0}, {1, 0, 0}}, {1.0, 1.0}, Vec3::Ones()), std::invalid_argument);
  MovingObstacle m = timedSample();
  m.speed_mps = 5.0;  // slower than its timetable
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = timedSample();
  m.mode = MotionMode::Loop;  // times only belong to the timed mode
  EXPECT_THROW(m.validate(), std::invalid_argument);
  EXPECT_NO_THROW(MovingObstacle::timed({{3, 3, 3}}, {2.0}, Vec3::Ones()));  // parked
}

}  // namespace
}  // namespace gmaponet::core
