// Stochastic traffic, sensing and the prediction model of the closed-loop simulator.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim/sim_test_util.hpp"
#include "traffic/prediction.hpp"
#include "traffic/sensing.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::traffic {
namespace {

using core::Vec3;

TEST(Traffic, DeviationZeroIsTheAnnouncedMotionExactly) {
  const core::Scenario sc = test::proceduralScenario(16, 16, 4, 10, 3);
  const Traffic t = simulateTraffic(sc.world, DeviationSettings::fromLevel(0.0), 60, 5);
  ASSERT_EQ(t.movers.size(), sc.world.movers().size());
  const double dt = sc.world.timeStep();
  for (std::size_t i = 0; i < t.movers.size(); ++i) {
    for (int k = -1; k <= 60; ++k) {
      EXPECT_EQ(t.movers[i].at(k), sc.world.movers()[i].positionAt(k * dt)) << "mover " << i << " step " << k;
    }
  }
}

TEST(Traffic, SameSeedSameTrafficAnotherSeedOther) {
  const core::Scenario sc = test::proceduralScenario(16, 16, 4, 10, 3);
  const DeviationSettings d = DeviationSettings::fromLevel(1.0, 0.3);
  const Traffic a = simulateTraffic(sc.world, d, 80, 11);
  const Traffic b = simulateTraffic(sc.world, d, 80, 11);
  const Traffic c = simulateTraffic(sc.world, d, 80, 12);
  std::size_t silent = 0;
  bool differs = false;
  for (std::size_t i = 0; i < a.movers.size(); ++i) {
    EXPECT_EQ(a.movers[i].positions_m, b.movers[i].positions_m);
    EXPECT_EQ(a.movers[i].cooperative, b.movers[i].cooperative);
    silent += a.movers[i].cooperative ? 0 : 1;
    differs = differs || a.movers[i].positions_m != c.movers[i].positions_m;
  }
  EXPECT_EQ(silent, 3u);  // round(0.3 · 10)
  EXPECT_TRUE(differs);
}

// At level 1 the movers stop, change speed and leave their routes, and never enter a static obstacle.
TEST(Traffic, MoversStopTurnAndKeepToFreeCells) {
  int stops = 0;
  int off_route = 0;
  int speed_changes = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const core::Scenario sc = test::proceduralScenario(16, 16, 4, 12, seed);
    const Traffic t = simulateTraffic(sc.world, DeviationSettings::fromLevel(1.0), 120, seed);
    const double cs = sc.world.cellSize();
    for (std::size_t i = 0; i < t.movers.size(); ++i) {
      const auto& route = sc.world.movers()[i];
      const Vec3 a = route.waypoints_m.front();
      const Vec3 b = route.waypoints_m.back();
      const double nominal = route.speed_mps * sc.world.timeStep();
      for (int k = 0; k <= 120; ++k) {
        const Vec3& p = t.movers[i].at(k);
        EXPECT_FALSE(sc.world.grid().occupied(sc.world.grid().cellAt(p))) << "mover " << i << " step " << k;
        // Distance from the (straight, two-point) announced route.
        const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        off_route += (p - (a + (b - a) * s)).norm() > 0.2 * cs ? 1 : 0;
        if (k == 0) continue;
        const double moved = (p - t.movers[i].at(k - 1)).norm();
        stops += moved == 0.0 ? 1 : 0;
        speed_changes += moved > 0.0 && std::abs(moved - nominal) > 0.05 * nominal ? 1 : 0;
      }
    }
  }
  EXPECT_GT(stops, 20);
  EXPECT_GT(off_route, 20);
  EXPECT_GT(speed_changes, 100);
}

TEST(Sensing, BroadcastsPastVelocityAndSeesSilentMoversOnlyNearby) {
  core::MovingObstacle parked;
  parked.waypoints_m = {Vec3(155, 15, 5)};
  core::World world(core::VoxelGrid(20, 4, 1, 10.0), {}, {parked, parked}, {}, 1.0);
  Traffic t = test::parkedTraffic(world, 10, Vec3(155, 15, 5));
  for (int k = -1; k <= 10; ++k) {
    t.movers[0].positions_m[static_cast<std::size_t>(k + 1)] = Vec3(100 + 10.0 * k, 15, 5);
    t.movers[1].positions_m[static_cast<std::size_t>(k + 1)] = Vec3(180 - 5.0 * k, 25, 5);
  }
  t.movers[1].cooperative = false;
  SensingSettings s;
  s.radius_cells = 3.0;
  Sensor sensor(world, t, s);
  sensor.sense(2, Vec3(5, 15, 5));  // far from the silent mover (at x = 170)
  ASSERT_EQ(sensor.movers().size(), 1u);
  EXPECT_EQ(sensor.movers()[0].position_m, Vec3(120, 15, 5));
  EXPECT_EQ(sensor.movers()[0].velocity_mps, Vec3(10, 0, 0));  // the displacement of step 1 → 2
  sensor.sense(3, Vec3(145, 15, 5));  // the silent mover (x = 165, box to 164.55) is within 30 m
  ASSERT_EQ(sensor.movers().size(), 2u);
  EXPECT_FALSE(sensor.movers()[1].cooperative);
  EXPECT_EQ(sensor.movers()[1].velocity_mps, Vec3::Zero());  // first sighting: no velocity
  sensor.sense(4, Vec3(145, 15, 5));
  EXPECT_EQ(sensor.movers()[1].velocity_mps, Vec3(-5, 0, 0));
}

TEST(Sensing, DiscoveredMapRevealsOnlyCellsWithinTheRadius) {
  core::VoxelGrid g(12, 12, 1, 1.0);
  g.setOccupied({3, 0, 0});
  g.setOccupied({9, 9, 0});
  core::World world(g);
  const Traffic t = simulateTraffic(world, {}, 5, 1);
  SensingSettings s;
  s.map = MapKnowledge::Discovered;
  s.radius_cells = 3.0;
  Sensor sensor(world, t, s);
  EXPECT_TRUE(sensor.sense(0, g.center({0, 0, 0})));
  EXPECT_TRUE(sensor.knownGrid().occupied({3, 0, 0}));
  EXPECT_FALSE(sensor.knownGrid().occupied({9, 9, 0}));  // unknown: taken as free
  EXPECT_TRUE(sensor.knownGrid().occupied({-1, 0, 0}));  // the bounds are known
  EXPECT_FALSE(sensor.sense(1, g.center({1, 0, 0})));    // nothing new
  EXPECT_TRUE(sensor.sense(2, g.center({8, 8, 0})));
  EXPECT_TRUE(sensor.knownGrid().occupied({9, 9, 0}));
}

TEST(Prediction, ConstantVelocityFromTheCurrentState) {
  const core::VoxelGrid g(10, 10, 3, 10.0);
  const std::vector<MoverEstimate> movers = {{0, Vec3(15, 15, 15), Vec3(4, -2, 1), Vec3::Constant(4.5), true},
                                             {1, Vec3(55, 55, 15), Vec3::Zero(), Vec3::Constant(4.5), false}};
  const core::World w = predictedWorld(g, movers, 2.0, 20);
  ASSERT_EQ(w.movers().size(), 2u);
  for (double t : {0.0, 2.0, 7.0, 40.0}) {
    EXPECT_LT((w.movers()[0].positionAt(t) - (Vec3(15, 15, 15) + Vec3(4, -2, 1) * t)).norm(), 1e-9) << t;
    EXPECT_EQ(w.movers()[1].positionAt(t), Vec3(55, 55, 15));
  }
  EXPECT_EQ(w.grid(), g);
}

}  // namespace
}  // namespace gmaponet::traffic
