#include <gtest/gtest.h>

#include <cmath>

#include "core/objective.hpp"
#include "core/uav.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core {
namespace {

TEST(Uav, DefaultsAreValidAndValidationNamesTheField) {
  UavParams u;
  EXPECT_NO_THROW(u.validate());
  u.max_speed_mps = 3.0;
  EXPECT_NE(test::validationMessage(u).find("max_speed_mps"), std::string::npos);
}

// Eq 34: thrust² = G² + (f_d v²)²; the speed limit solves it for v and shrinks as the load grows.
TEST(Uav, ThrustBoundOnSpeed) {
  const UavParams u;
  for (double load : {0.0, 1.0, 2.5, 4.0}) {
    const double v = thrustSpeedLimit(u, load);
    EXPECT_NEAR(requiredThrust(u, load, v), u.max_thrust_n, 1e-9);
  }
  EXPECT_GT(thrustSpeedLimit(u, 0.0), thrustSpeedLimit(u, 2.0));
  EXPECT_EQ(thrustSpeedLimit(u, 100.0), 0.0);
  EXPECT_DOUBLE_EQ(maxFeasibleSpeed(u, 0.0), std::min(u.max_speed_mps, thrustSpeedLimit(u, 0.0)));
}

TEST(Uav, AltitudeBandAndCorrection) {
  UavParams u;
  u.min_clearance_m = 10;
  u.rel_max_altitude_m = 120;
  u.abs_max_altitude_m = 150;
  const AltitudeBand flat = altitudeBand(u, 0.0);
  EXPECT_DOUBLE_EQ(flat.min_m, 10.0);
  EXPECT_DOUBLE_EQ(flat.max_m, 120.0);
  const AltitudeBand hill = altitudeBand(u, 50.0);
  EXPECT_DOUBLE_EQ(hill.min_m, 60.0);
  EXPECT_DOUBLE_EQ(hill.max_m, 150.0);  // the absolute ceiling binds
  EXPECT_DOUBLE_EQ(correctAltitude(u, 0.0, 50.0), 50.0);
  EXPECT_DOUBLE_EQ(correctAltitude(u, 0.0, 200.0), 10.0 + u.height_coeff * 110.0);
  EXPECT_DOUBLE_EQ(correctAltitude(u, 0.0, 2.0), 10.0 + u.height_coeff * 110.0);
}

// Eq 32 on a known trajectory: 300 m at 10 m/s + 400 m at 5 m/s, 2 kg load.
TEST(Objective, TimeAndEnergyTerms) {
  UavParams u;
  u.energy_coeff = 0.01;
  Trajectory t;
  t.positions_m = {{0, 0, 0}, {300, 0, 0}, {300, 400, 0}};
  t.speeds_mps = {10, 5};
  t.load_kg = 2.0;
  t.retime();
  const ObjectiveTerms f = evaluateObjective(t, u);
  EXPECT_DOUBLE_EQ(f.time_s, 30.0 + 80.0);
  EXPECT_DOUBLE_EQ(f.energy, 0.01 * 2.0 * 700.0);
  EXPECT_DOUBLE_EQ(f.total(), 124.0);
  EXPECT_DOUBLE_EQ(t.duration(), 110.0);
  // A tour: the return leg with no load adds time only.
  Trajectory back = Trajectory::constantSpeed({{300, 400, 0}, {0, 0, 0}}, 10.0, 0.0);
  const ObjectiveTerms tour = evaluateObjective(std::vector<Trajectory>{t, back}, u);
  EXPECT_DOUBLE_EQ(tour.time_s, 110.0 + 50.0);
  EXPECT_DOUBLE_EQ(tour.energy, 14.0);
}

TEST(Trajectory, PositionAtAndShape) {
  Trajectory t = Trajectory::constantSpeed({{0, 0, 0}, {10, 0, 0}, {10, 10, 0}}, 5.0);
  EXPECT_DOUBLE_EQ(t.duration(), 4.0);
  EXPECT_TRUE(t.positionAt(1.0).isApprox(Vec3(5, 0, 0)));
  EXPECT_TRUE(t.positionAt(3.0).isApprox(Vec3(10, 5, 0)));
  EXPECT_TRUE(t.positionAt(99.0).isApprox(Vec3(10, 10, 0)));
  t.speeds_mps.pop_back();
  EXPECT_THROW(t.validateShape(), std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet::core

#include "core/planner.hpp"
#include "core/validator.hpp"

namespace gmaponet::core {
namespace {

TEST(Uav, GridSpeedKeepsEveryDiagonalWithinTheSpeedBounds) {
  const UavParams u;
  EXPECT_NEAR(gridSpeed(u, true), 14.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(gridSpeed(u, false), 14.0 / std::sqrt(3.0), 1e-12);
  for (bool planar : {true, false}) {
    const double v = gridSpeed(u, planar);
    EXPECT_GE(v, u.min_speed_mps);
    EXPECT_LE(v * std::sqrt(planar ? 2.0 : 3.0), u.max_speed_mps + 1e-12);
  }
  EXPECT_DOUBLE_EQ(defaultTimeStep(u, 100.0, false), 100.0 / gridSpeed(u, false));
}

// A timed plan with a wait becomes a trajectory with a hover: the hover adds time to eq 32, no
// distance, and no speed violation.
TEST(Trajectory, HoverFromAPlannerWait) {
  const World w(VoxelGrid(10, 1, 1, 10.0), {}, {}, {}, 1.25);
  PlanResult r;
  r.status = PlanStatus::Success;
  r.waypoints_m = {{5, 5, 5}, {25, 5, 5}, {25, 5, 5}, {55, 5, 5}};
  r.times_s = {0.0, 2.5, 7.5, 11.25};
  const Trajectory t = flyAsPlanned(r, w, 1.0);
  ASSERT_EQ(t.speeds_mps.size(), 3u);
  EXPECT_DOUBLE_EQ(t.speeds_mps[0], 8.0);
  EXPECT_TRUE(t.isHover(1));
  EXPECT_DOUBLE_EQ(t.speeds_mps[2], 8.0);
  EXPECT_NO_THROW(t.validateShape());
  UavParams u;
  u.energy_coeff = 0.01;
  const ObjectiveTerms f = evaluateObjective(t, u);
  EXPECT_DOUBLE_EQ(f.time_s, 11.25);
  EXPECT_DOUBLE_EQ(f.energy, 0.01 * 1.0 * 50.0);
  u.safety_radius_m = 0.0;
  u.max_accel_mps2 = 100.0;
  const auto report = validateTrajectory(w, t, u);
  EXPECT_EQ(report.count(ViolationKind::SpeedLow), 0u) << report.brief();
  EXPECT_EQ(report.count(ViolationKind::Timing), 0u) << report.brief();
  Trajectory copy = t;
  copy.retime();
  EXPECT_EQ(copy.times_s, t.times_s);
  // Untimed plans are timed at the grid speed.
  r.times_s.clear();
  const auto times = planTimes(r, w, 3.0);
  EXPECT_DOUBLE_EQ(times.back(), 3.0 + 50.0 / 8.0);
}

}  // namespace
}  // namespace gmaponet::core
