// Exact segment checks against moving boxes (compared with dense sampling) and the path
// shortening that must keep timed paths valid.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "baselines/ompl_planner.hpp"
#include "baselines/timed_path.hpp"
#include "core/builtin_scenarios.hpp"
#include "core/procedural.hpp"
#include "core/validator.hpp"

namespace gmaponet {
namespace {

using baselines::TimedPathChecker;
using core::Vec3;

core::World moverWorld() {
  core::VoxelGrid g(30, 30, 6, 10.0);
  core::MovingObstacle ping;
  ping.waypoints_m = {{40.0, 40.0, 20.0}, {250.0, 60.0, 30.0}, {200.0, 250.0, 25.0}};
  ping.speed_mps = 9.0;
  ping.half_extent_m = {12.0, 8.0, 10.0};
  ping.phase_s = 3.7;
  core::MovingObstacle loop;
  loop.waypoints_m = {{100.0, 100.0, 30.0}, {200.0, 100.0, 30.0}, {200.0, 200.0, 30.0}, {100.0, 200.0, 30.0}};
  loop.mode = core::MotionMode::Loop;
  loop.speed_mps = 14.0;
  loop.half_extent_m = {15.0, 15.0, 15.0};
  core::MovingObstacle parked;
  parked.waypoints_m = {{150.0, 150.0, 10.0}};
  parked.half_extent_m = {20.0, 5.0, 5.0};
  // Another vehicle's trajectory: diagonal across the map, a hover, and back (at most 12.3 m/s).
  const core::MovingObstacle timed =
      core::MovingObstacle::timed({{20.0, 280.0, 20.0}, {280.0, 20.0, 40.0}, {280.0, 20.0, 40.0}, {20.0, 280.0, 20.0}},
                                  {10.0, 40.0, 60.0, 90.0}, {6.0, 6.0, 6.0});
  return core::World(g, {}, {ping, loop, parked, timed}, core::GeoOrigin{}, 1.0);
}

TEST(TimedPathChecker, MoverHitsAgreeWithDenseSampling) {
  const core::World world = moverWorld();
  const TimedPathChecker checker(world);
  ASSERT_DOUBLE_EQ(checker.speed(), 10.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(0.0, 300.0);
  std::uniform_real_distribution<double> zz(0.0, 60.0);
  std::uniform_real_distribution<double> tt(0.0, 200.0);
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 a(xy(rng), xy(rng), zz(rng));
    const Vec3 b = a + Vec3(xy(rng) - 150.0, xy(rng) - 150.0, zz(rng) - 30.0) * 0.3;
    const double t_a = tt(rng);
    const double duration = (b - a).norm() / checker.speed();
    // Dense samples: the vehicle and the boxes move at most 24 m/s relative to each other.
    constexpr int kSamples = 2000;
    double min_distance = std::numeric_limits<double>::infinity();
    bool sampled_hit = false;
    for (int k = 0; k <= kSamples; ++k) {
      const double s = static_cast<double>(k) / kSamples;
      const double d = world.movingClearance(a + s * (b - a), t_a + s * duration);
      min_distance = std::min(min_distance, d);
      sampled_hit = sampled_hit || d <= 0.0;
    }
    const auto hit = checker.moverHit(a, b, t_a);
    if (sampled_hit) {
      EXPECT_TRUE(hit.has_value()) << "trial " << trial;
    }
    if (hit) {
      ++hits;
      EXPECT_LE(min_distance, 24.0 * duration / kSamples + 1e-6) << "trial " << trial;
      // At the reported time the vehicle touches the reported box.
      ASSERT_GE(hit->t_s, t_a - 1e-12);
      ASSERT_LE(hit->t_s, t_a + duration + 1e-12);
      const double s = duration > 0.0 ? (hit->t_s - t_a) / duration : 0.0;
      EXPECT_LE(world.movers()[hit->mover].distance(a + s * (b - a), hit->t_s), 1e-4);
    }
  }
  EXPECT_GT(hits, 30);  // the trials do exercise collisions
}

TEST(TimedPathChecker, StaticChecksUseTheValidatorsCellWalk) {
  core::VoxelGrid g(10, 10, 1, 1.0);
  g.setOccupied({5, 5, 0});
  const core::World world(g);
  const TimedPathChecker checker(world);
  EXPECT_FALSE(checker.staticFree({0.5, 0.5, 0.5}, {9.5, 9.5, 0.5}));
  EXPECT_TRUE(checker.staticFree({0.5, 0.5, 0.5}, {9.5, 0.5, 0.5}));
  EXPECT_FALSE(checker.staticFree({0.5, 0.5, 0.5}, {10.5, 0.5, 0.5}));  // leaves the grid
  EXPECT_FALSE(checker.checksMovers());
  EXPECT_FALSE(checker.moverHit({0.5, 0.5, 0.5}, {9.5, 9.5, 0.5}, 0.0));
}

// Valid timed paths from the planner (unsimplified) stay valid and never get longer.
TEST(TimedPathShortening, KeepsTimedPathsValidAndNeverLonger) {
  core::ProceduralSettings ps;
  ps.nx = 20;
  ps.ny = 20;
  ps.nz = 6;
  ps.cell_size_m = 10.0;
  ps.density = 0.2;
  ps.moving = 5;
  ps.seed = 21;
  for (const core::Scenario& sc :
       {core::builtinScenario("paper-3d"), core::builtinScenario("paper-flight"), core::generateProcedural(ps)}) {
    const TimedPathChecker checker(sc.world);
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      baselines::OmplSettings s;
      s.seed = seed;
      s.max_iterations = 3000;
      s.stop_ratio = 1.4;  // an early, long path: much to shorten
      s.time_budget_ms = 20000.0;
      s.simplify = false;
      const auto r = baselines::OmplPlanner(s).plan(sc.world, {sc.start, sc.goal});
      ASSERT_TRUE(r) << sc.name;
      ASSERT_TRUE(checker.pathFree(r.waypoints_m, 0.0));
      const double length = core::polylineLength(r.waypoints_m);
      const auto pruned = baselines::pruneWaypoints(checker, r.waypoints_m, 0.0);
      const auto cut = baselines::shortcutPath(checker, pruned, 0.0, 200, seed);
      for (const auto* p : {&pruned, &cut}) {
        EXPECT_TRUE(checker.pathFree(*p, 0.0)) << sc.name;
        EXPECT_TRUE(core::validatePath(sc.world, *p, checker.times(*p, 0.0)).ok()) << sc.name;
        EXPECT_EQ(p->front(), r.waypoints_m.front());
        EXPECT_EQ(p->back(), r.waypoints_m.back());
      }
      EXPECT_LE(core::polylineLength(pruned), length + 1e-9);
      EXPECT_LE(core::polylineLength(cut), core::polylineLength(pruned) + 1e-9);
      EXPECT_EQ(cut, baselines::shortcutPath(checker, pruned, 0.0, 200, seed));  // seeded
    }
  }
}

// A detour that is only needed because of timing: a mover sits on the straight line while the
// vehicle would pass there early, and has left when the detour brings it there later.
TEST(TimedPathShortening, KeepsADetourThatTimingRequires) {
  core::VoxelGrid g(40, 20, 1, 10.0);
  // Centre at (200, 50 + 0.5 t) m, box half 10 m: it covers (x ∈ [190, 210], y = 55 m) for t ≤ 30 s.
  core::MovingObstacle m;
  m.waypoints_m = {{200.0, 50.0, 5.0}, {200.0, 50.0 + 1e4, 5.0}};
  m.speed_mps = 0.5;
  m.half_extent_m = {10.0, 10.0, 10.0};
  const core::World world(g, {}, {m}, core::GeoOrigin{}, 1.0);
  const TimedPathChecker checker(world);
  const Vec3 a(105.0, 55.0, 5.0);
  const Vec3 b(295.0, 55.0, 5.0);
  // Straight at 10 m/s: reaches x = 190 m at t = 8.5 s, inside the box.
  ASSERT_FALSE(checker.pathFree({a, b}, 0.0));
  // Out to y = 185 m and back costs 26 s: the line is reached at 34.5 s, after the box has gone.
  const std::vector<Vec3> detour = {a, {105.0, 185.0, 5.0}, {105.0, 55.0, 5.0}, b};
  ASSERT_TRUE(checker.pathFree(detour, 0.0));
  const auto pruned = baselines::pruneWaypoints(checker, detour, 0.0);
  const auto cut = baselines::shortcutPath(checker, detour, 0.0, 500, 3);
  for (const auto* p : {&pruned, &cut}) {
    EXPECT_TRUE(checker.pathFree(*p, 0.0));
    EXPECT_TRUE(core::validatePath(world, *p, checker.times(*p, 0.0)).ok());
    EXPECT_GT(core::polylineLength(*p), 190.0 + 1.0);                   // not the straight line
    EXPECT_LT(core::polylineLength(*p), core::polylineLength(detour));  // but shorter than the detour
  }
}

}  // namespace
}  // namespace gmaponet
