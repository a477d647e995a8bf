#include <gtest/gtest.h>

#include "core/validator.hpp"

namespace gmaponet::core {
namespace {

World wallWorld() {
  VoxelGrid g(10, 10, 4, 10.0);
  for (int y = 0; y < 8; ++y)
    for (int z = 0; z < 4; ++z) g.setOccupied({5, y, z});
  return World(g);
}

TEST(Validator, FindsStaticCollisionAndLeavingTheMap) {
  const World w = wallWorld();
  const auto through = validatePath(w, {{15, 15, 15}, {85, 15, 15}});
  EXPECT_EQ(through.count(ViolationKind::StaticCollision), 1u) << through.brief();
  EXPECT_FALSE(through.ok());
  const auto around = validatePath(w, {{15, 15, 15}, {55, 95, 15}, {85, 15, 15}});
  EXPECT_TRUE(around.ok()) << around.brief();
  const auto outside = validatePath(w, {{15, 15, 15}, {15, 120, 15}});
  EXPECT_GE(outside.count(ViolationKind::OutOfBounds), 1u);
  EXPECT_NE(through.violations[0].what.find("occupied cell (5, 1, 1)"), std::string::npos)
      << through.violations[0].what;
}

TEST(Validator, MovingObstacleAtTheSampledTime) {
  MovingObstacle m;
  m.waypoints_m = {{50, 0, 15}, {50, 100, 15}};
  m.speed_mps = 10.0;
  m.half_extent_m = Vec3::Constant(4.0);
  const World w(VoxelGrid(10, 10, 4, 10.0), {}, {m}, {}, 1.0);
  // Crossing x = 50 at y = 50 at t = 5 s: the mover is at y = 50 then.
  const auto hit = validatePath(w, {{0, 50, 15}, {100, 50, 15}}, {0.0, 10.0});
  EXPECT_EQ(hit.count(ViolationKind::MovingCollision), 1u) << hit.brief();
  // Crossing later, when the mover is elsewhere.
  const auto miss = validatePath(w, {{0, 50, 15}, {100, 50, 15}}, {2.0, 12.0});
  EXPECT_TRUE(miss.ok()) << miss.brief();
  EXPECT_GT(miss.min_moving_clearance_m, 0.0);
}

TEST(Validator, TrajectoryLimits) {
  const World w(VoxelGrid(20, 20, 12, 10.0));
  UavParams u;
  u.safety_radius_m = 0.0;
  Trajectory ok = Trajectory::constantSpeed({{15, 15, 35}, {150, 15, 35}, {150, 150, 45}}, 10.0, 1.0);
  u.max_turn_angle_deg = 100.0;
  EXPECT_TRUE(validateTrajectory(w, ok, u).ok()) << validateTrajectory(w, ok, u).brief();

  Trajectory fast = ok;
  fast.speeds_mps = {16.0, 16.0};
  fast.retime();
  const auto rf = validateTrajectory(w, fast, u);
  EXPECT_EQ(rf.count(ViolationKind::SpeedHigh), 2u);

  Trajectory heavy = ok;
  heavy.load_kg = 4.0;  // thrust limit ≈ 10.3 m/s with the default vehicle
  heavy.speeds_mps = {12.0, 12.0};
  heavy.retime();
  EXPECT_EQ(validateTrajectory(w, heavy, u).count(ViolationKind::Thrust), 2u);

  Trajectory slow = ok;
  slow.speeds_mps = {0.05, 0.05};
  slow.retime();
  const auto rs = validateTrajectory(w, slow, u);
  EXPECT_EQ(rs.count(ViolationKind::FlightTime), 1u);
  EXPECT_EQ(rs.count(ViolationKind::SpeedLow), 2u);

  u.max_turn_angle_deg = 45.0;
  EXPECT_EQ(validateTrajectory(w, ok, u).count(ViolationKind::TurnAngle), 1u);

  Trajectory jump = ok;
  jump.speeds_mps = {5.0, 14.0};
  jump.retime();
  u.max_turn_angle_deg = 180.0;
  u.max_accel_mps2 = 0.1;
  EXPECT_EQ(validateTrajectory(w, jump, u).count(ViolationKind::Acceleration), 1u);

  Trajectory low = Trajectory::constantSpeed({{15, 15, 5}, {150, 15, 5}}, 10.0);
  EXPECT_EQ(validateTrajectory(w, low, u).count(ViolationKind::AltitudeLow), 1u);

  Trajectory lying = ok;
  lying.times_s[2] += 3.0;
  EXPECT_EQ(validateTrajectory(w, lying, u).count(ViolationKind::Timing), 1u);
}

TEST(Validator, SafetyRadiusAgainstStaticObstacles) {
  const World w = wallWorld();
  UavParams u;
  u.safety_radius_m = 3.0;
  u.max_turn_angle_deg = 180.0;
  // Passes 2 m from the wall's end (the wall spans y in [0, 80)).
  const Trajectory t = Trajectory::constantSpeed({{15, 82, 15}, {85, 82, 15}}, 10.0);
  const auto r = validateTrajectory(w, t, u);
  EXPECT_EQ(r.count(ViolationKind::Clearance), 1u) << r.brief();
  EXPECT_NEAR(r.min_static_clearance_m, 2.0, 1e-9);
}

}  // namespace
}  // namespace gmaponet::core
