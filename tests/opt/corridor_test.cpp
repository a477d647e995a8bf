// Free boxes around coarse paths, resampling, the moving-obstacle model and settings checks.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "opt/corridor.hpp"
#include "opt/mover_motion.hpp"
#include "opt/smoother.hpp"
#include "tests/opt/opt_test_worlds.hpp"
#include "tests/test_util.hpp"

namespace gmaponet {
namespace {

using core::Vec3;

TEST(Corridor, BoxesContainTheirSegmentAndKeepTheSafetyRadius) {
  const core::Scenario s = test::mixedWorld(false);
  const auto pts = opt::resamplePath(test::mixedCoarsePath(), 10.0);
  opt::CorridorSettings cs;
  cs.safety_radius_m = s.uav.safety_radius_m;
  cs.growth_cells = 2;
  const opt::Corridor c = opt::buildCorridor(s.world, s.uav, pts, cs);
  ASSERT_TRUE(c.ok) << c.message;
  ASSERT_EQ(c.boxes.size(), pts.size() - 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < c.boxes.size(); ++i) {
    const opt::Box& b = c.boxes[i];
    EXPECT_TRUE(b.contains(pts[i], 1e-9)) << i;
    EXPECT_TRUE(b.contains(pts[i + 1], 1e-9)) << i;
    // Every point of the box, corners included, is at least the radius from every obstacle.
    for (int k = 0; k < 40; ++k) {
      const Vec3 p = b.lo + (b.hi - b.lo).cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
      EXPECT_GE(s.world.staticClearance(p, 50.0), cs.safety_radius_m - 1e-9) << "box " << i << " at " << p.transpose();
    }
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p((corner & 1) ? b.hi.x() : b.lo.x(), (corner & 2) ? b.hi.y() : b.lo.y(),
                   (corner & 4) ? b.hi.z() : b.lo.z());
      EXPECT_GE(s.world.staticClearance(p, 50.0), cs.safety_radius_m - 1e-9);
      // Eq 33 over the (sloped) terrain under the corner.
      const core::AltitudeBand band = core::altitudeBand(s.uav, s.world.terrainAt(p));
      EXPECT_GE(p.z(), band.min_m - 1e-9);
      EXPECT_LE(p.z(), band.max_m + 1e-9);
    }
  }
  // Boxes grew beyond their segment (a segment's own bounding box is flat).
  EXPECT_GT((c.boxes[3].hi - c.boxes[3].lo).minCoeff(), 5.0);
}

TEST(Corridor, GrowthStopsAtTheConfiguredNumberOfCells) {
  const core::Scenario s = test::straightCorridor(30);
  const auto& g = s.world.grid();
  const std::vector<Vec3> pts = {g.center({10, 2, 2}), g.center({11, 2, 2})};
  for (int growth : {0, 1, 2}) {
    opt::CorridorSettings cs;
    cs.safety_radius_m = 2.0;
    cs.growth_cells = growth;
    const opt::Corridor c = opt::buildCorridor(s.world, s.uav, pts, cs);
    ASSERT_TRUE(c.ok);
    // Along x the seed covers cells 10–11; each layer adds a cell on both sides.
    EXPECT_NEAR(c.boxes[0].lo.x(), (10 - growth) * 10.0 + 2.0, 1e-9) << growth;
    EXPECT_NEAR(c.boxes[0].hi.x(), (12 + growth) * 10.0 - 2.0, 1e-9) << growth;
  }
}

TEST(Corridor, ASegmentNearAnObstacleHasNoBox) {
  core::VoxelGrid grid(10, 5, 3, 10.0);
  grid.setOccupied({5, 3, 1});
  const core::World world(std::move(grid));
  core::UavParams uav;
  uav.min_clearance_m = 0.0;
  opt::CorridorSettings cs;
  cs.safety_radius_m = 6.0;  // the segment passes 5 m from the block
  const opt::Corridor c = opt::buildCorridor(world, uav, {{45.0, 25.0, 15.0}, {65.0, 25.0, 15.0}}, cs);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.failed_segment, 0u);
  EXPECT_NE(c.message.find("(5,3,1)"), std::string::npos) << c.message;
  cs.safety_radius_m = 4.0;
  EXPECT_TRUE(opt::buildCorridor(world, uav, {{45.0, 25.0, 15.0}, {65.0, 25.0, 15.0}}, cs).ok);
}

// A sampling planner's shortcut past the corner of block (5,4,1): 1.1 m from its edge at (50, 40).
struct CornerCut {
  core::World world;
  core::UavParams uav;
  std::vector<Vec3> path = {{45.0, 41.0, 15.0}, {52.0, 38.0, 15.0}};
  CornerCut() {
    core::VoxelGrid grid(10, 10, 3, 10.0);
    grid.setOccupied({5, 4, 1});
    world = core::World(std::move(grid));
  }
};

TEST(Corridor, CornerCuttingSegmentsAreSplitAtCellCrossings) {
  const CornerCut cut;
  opt::CorridorSettings cs;
  cs.safety_radius_m = 2.0;
  EXPECT_FALSE(opt::buildCorridor(cut.world, cut.uav, cut.path, cs).ok);
  std::vector<double> times = {0.0, 1.0};
  const auto refined = opt::refineForCorridor(cut.world, cut.uav, cut.path, cs, &times);
  ASSERT_EQ(refined.size(), 3u);  // one point inside cell (4,3,1), between the two end cells
  EXPECT_EQ(cut.world.grid().cellAt(refined[1]), (core::Cell{4, 3, 1}));
  ASSERT_EQ(times.size(), 3u);
  EXPECT_GT(times[1], 0.0);
  EXPECT_LT(times[1], 1.0);
  const opt::Corridor c = opt::buildCorridor(cut.world, cut.uav, refined, cs);
  ASSERT_TRUE(c.ok) << c.message;
  // A path that keeps its clearance is left alone.
  const std::vector<Vec3> clear = {{25.0, 25.0, 15.0}, {35.0, 25.0, 15.0}};
  EXPECT_EQ(opt::refineForCorridor(cut.world, cut.uav, clear, cs, nullptr), clear);
}

TEST(Corridor, TheSmootherRepairsACornerCutToTheSafetyRadius) {
  const CornerCut cut;
  ASSERT_LT(cut.world.staticClearance({50.0, 38.86, 15.0}, 10.0), 2.0);
  const opt::SmoothResult r = opt::makeSmoother("ipopt")->smooth(cut.world, cut.uav, {cut.path, {}, 0.0, 0.0});
  ASSERT_TRUE(r.usable()) << r.brief() << " " << r.message;
  EXPECT_GE(r.validation.min_static_clearance_m, cut.uav.safety_radius_m - 1e-9);
}

TEST(Resample, NoSegmentLongerThanTheLimitEndsKeptTimesInterpolated) {
  const std::vector<Vec3> path = {{0, 0, 0}, {25, 0, 0}, {25, 0, 0}, {25, 10, 0}};
  std::vector<double> times;
  const auto pts = opt::resamplePath(path, 10.0, {0.0, 5.0, 7.0, 9.0}, &times);
  ASSERT_EQ(pts.size(), 5u);  // 25 m in 3 pieces, 10 m in 1, the repeated point dropped
  EXPECT_EQ(pts.front(), path.front());
  EXPECT_EQ(pts.back(), path.back());
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) EXPECT_LE((pts[i + 1] - pts[i]).norm(), 10.0 + 1e-9);
  ASSERT_EQ(times.size(), pts.size());
  // The 2 s wait at (25, 0, 0) is absorbed by the leg into it: that point keeps the later time.
  EXPECT_NEAR(times[1], 7.0 / 3.0, 1e-12);
  EXPECT_NEAR(times[3], 7.0, 1e-12);
  EXPECT_NEAR(times[4], 9.0, 1e-12);
}

TEST(MoverMotion, PositionMatchesTheCoreModelAndVelocityItsDerivative) {
  core::MovingObstacle ping;
  ping.waypoints_m = {{0, 0, 0}, {30, 0, 0}, {30, 40, 10}};
  ping.speed_mps = 3.0;
  ping.phase_s = 2.5;
  core::MovingObstacle loop = ping;
  loop.mode = core::MotionMode::Loop;
  core::MovingObstacle parked = ping;
  parked.speed_mps = 0.0;
  for (const auto* m : {&ping, &loop, &parked}) {
    for (double t = -20.0; t < 80.0; t += 0.37) {
      const opt::MoverState st = opt::moverState(*m, t);
      EXPECT_LT((st.position_m - m->positionAt(t)).norm(), 1e-9) << t;
      const double h = 1e-5;
      const Vec3 fd = (m->positionAt(t + h) - m->positionAt(t - h)) / (2.0 * h);
      // Away from the polyline's vertices the central difference is the velocity.
      if ((fd - st.velocity_mps).norm() > 1e-4) {
        const Vec3 fwd = (m->positionAt(t + h) - m->positionAt(t)) / h;
        const Vec3 bwd = (m->positionAt(t) - m->positionAt(t - h)) / h;
        EXPECT_TRUE((fwd - st.velocity_mps).norm() < 1e-4 || (bwd - st.velocity_mps).norm() < 1e-4) << t;
      }
      EXPECT_NEAR(st.velocity_mps.norm(), m->speed_mps, 1e-9);
    }
  }
}

TEST(SmootherSettings, ValidateNamesTheField) {
  opt::SmootherSettings s;
  EXPECT_NO_THROW(s.validate());
  s.smoothness_weight_s = -1.0;
  EXPECT_NE(test::validationMessage(s).find("smoothness_weight_s"), std::string::npos);
  s = {};
  s.max_segment_cells = 0.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = {};
  s.max_mover_rounds = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  EXPECT_THROW(opt::makeSmoother("cplex"), std::invalid_argument);
  EXPECT_EQ(opt::makeSmoother("ipopt")->name(), "ipopt");
  EXPECT_EQ(opt::makeSmoother("nlopt")->name(), "nlopt");
}

}  // namespace
}  // namespace gmaponet
