#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/builtin_scenarios.hpp"
#include "core/procedural.hpp"
#include "core/reachability.hpp"
#include "rl/environment.hpp"
#include "rl/episode_source.hpp"
#include "rl/geodesic.hpp"
#include "rl/observation.hpp"

namespace gmaponet::rl {
namespace {

using core::Cell;
using core::Connectivity;

std::shared_ptr<const core::World> emptyWorld(int nx, int ny, int nz, std::vector<core::MovingObstacle> movers = {}) {
  return std::make_shared<const core::World>(core::VoxelGrid(nx, ny, nz, 1.0), std::vector<double>{}, std::move(movers),
                                             core::GeoOrigin{}, 1.0);
}

int actionFor(const WindowSpec& w, int dx, int dy, int dz) {
  for (int a = 0; a < w.actionCount(); ++a) {
    const auto& m = w.actionMove(a);
    if (m.dx == dx && m.dy == dy && m.dz == dz) return a;
  }
  return -1;
}

TEST(GeodesicField, MatchesOctileDistanceInFreeSpaceAndGoesAroundWalls) {
  core::VoxelGrid g(6, 5, 1, 1.0);
  const GeodesicField free_field(g, {5, 4, 0}, Connectivity::Eight);
  EXPECT_NEAR(free_field.at({0, 0, 0}), 4 * std::sqrt(2.0) + 1, 1e-12);
  EXPECT_EQ(free_field.at({5, 4, 0}), 0.0);
  for (int y = 0; y < 4; ++y) g.setOccupied({2, y, 0});  // a wall with a gap at the top row y = 4
  const GeodesicField walled(g, {5, 0, 0}, Connectivity::Four);
  EXPECT_EQ(walled.at({0, 0, 0}), 4 + 5 + 4);  // up to y = 4, across, down
  EXPECT_TRUE(std::isinf(walled.at({2, 0, 0})));
  EXPECT_TRUE(std::isinf(walled.at({-1, 0, 0})));
}

TEST(WindowSpec, AdjacencyHasSelfLoopsAndActionsPointAtNeighbours) {
  const WindowSpec w(Connectivity::TwentySix, ObservationSettings{}, true);
  EXPECT_EQ(w.nodeCount(), 27);
  EXPECT_EQ(w.actionCount(), 27);  // 26 moves + hover
  const int n = w.nodeCount();
  for (int i = 0; i < n; ++i) EXPECT_EQ(w.adjacency()[static_cast<std::size_t>(i * n + i)], 1);
  const int corner_a = 0;
  const int corner_b = n - 1;  // (-1,-1,-1) and (1,1,1) are two cells apart
  EXPECT_EQ(w.adjacency()[static_cast<std::size_t>(corner_a * n + corner_b)], 0);
  for (int a = 0; a < w.actionCount(); ++a) {
    const auto& o = w.offset(w.actionNodes()[static_cast<std::size_t>(a)]);
    EXPECT_EQ(o[0], w.actionMove(a).dx);
    EXPECT_EQ(o[1], w.actionMove(a).dy);
    EXPECT_EQ(o[2], w.actionMove(a).dz);
  }
  const WindowSpec w4(Connectivity::Four, ObservationSettings{2, 1}, false);
  EXPECT_EQ(w4.nodeCount(), 25);
  EXPECT_EQ(w4.actionCount(), 4);
}

TEST(GridEnv, RewardTermsMatchTheDocumentedFormula) {
  EnvSettings s;
  const WindowSpec w(Connectivity::Eight, s.observation, true);
  GridEnv env(s, w);
  env.reset(makeEpisodeMap(emptyWorld(5, 5, 1), {0, 0, 0}, {4, 4, 0}, Connectivity::Eight));
  const auto& rw = s.reward;
  const double d0 = 4 * std::sqrt(2.0);
  const double d1 = 3 * std::sqrt(2.0);
  StepResult r = env.step(actionFor(w, 1, 1, 0));
  EXPECT_NEAR(r.reward, -rw.step_cost_per_cell * std::sqrt(2.0) + rw.discount * (-0.1 * d1) + 0.1 * d0, 1e-12);
  EXPECT_EQ(r.event, StepEvent::None);
  r = env.step(actionFor(w, 0, 0, 0));  // hover: costs one cell, shaping (γ − 1)Φ
  EXPECT_NEAR(r.reward, -rw.step_cost_per_cell * 1.0 + (rw.discount - 1.0) * (-0.1 * d1), 1e-12);
  for (int k = 0; k < 3; ++k) r = env.step(actionFor(w, 1, 1, 0));
  EXPECT_EQ(r.event, StepEvent::Goal);
  EXPECT_TRUE(r.terminal);
  EXPECT_TRUE(env.done());
  EXPECT_NEAR(env.lengthCells(), d0, 1e-12);
  EXPECT_EQ(env.path().size(), 6u);  // start, four moves, one hover
}

TEST(GridEnv, LoopingNeverPaysUnderTheShaping) {
  // Without step costs, a closed loop's shaping sums to (γ^k − 1)Φ(s) ≥ 0 only through discounting;
  // undiscounted, it is exactly zero.
  EnvSettings s;
  s.reward.step_cost_per_cell = 0.0;
  s.reward.discount = 1.0;
  const WindowSpec w(Connectivity::Four, s.observation, false);
  GridEnv env(s, w);
  env.reset(makeEpisodeMap(emptyWorld(6, 6, 1), {2, 2, 0}, {5, 5, 0}, Connectivity::Four));
  double sum = 0.0;
  for (auto [dx, dy] : {std::pair{1, 0}, {0, 1}, {-1, 0}, {0, -1}}) sum += env.step(actionFor(w, dx, dy, 0)).reward;
  EXPECT_NEAR(sum, 0.0, 1e-12);
  EXPECT_EQ(env.agent(), (Cell{2, 2, 0}));
}

TEST(GridEnv, EndsOnStaticCollisionLeavingTheMapAndTheStepLimit) {
  EnvSettings s;
  s.max_steps = 3;
  const WindowSpec w(Connectivity::Eight, s.observation, true);
  core::VoxelGrid g(4, 4, 1, 1.0);
  g.setOccupied({1, 0, 0});
  auto world = std::make_shared<const core::World>(g, std::vector<double>{}, std::vector<core::MovingObstacle>{},
                                                   core::GeoOrigin{}, 1.0);
  GridEnv env(s, w);
  env.reset(makeEpisodeMap(world, {0, 0, 0}, {3, 3, 0}, Connectivity::Eight));
  StepResult r = env.step(actionFor(w, 1, 0, 0));
  EXPECT_EQ(r.event, StepEvent::StaticCollision);
  EXPECT_NEAR(r.reward, -s.reward.step_cost_per_cell - s.reward.collision_penalty, 1e-12);
  env.reset(makeEpisodeMap(world, {0, 0, 0}, {3, 3, 0}, Connectivity::Eight));
  EXPECT_EQ(env.step(actionFor(w, 1, 1, 0)).event, StepEvent::StaticCollision);  // cuts the blocked corner
  env.reset(makeEpisodeMap(world, {0, 0, 0}, {3, 3, 0}, Connectivity::Eight));
  EXPECT_EQ(env.step(actionFor(w, -1, 0, 0)).event, StepEvent::LeftMap);
  env.reset(makeEpisodeMap(world, {0, 0, 0}, {3, 3, 0}, Connectivity::Eight));
  for (int k = 0; k < 2; ++k) EXPECT_EQ(env.step(actionFor(w, 0, 0, 0)).event, StepEvent::None);
  r = env.step(actionFor(w, 0, 0, 0));
  EXPECT_EQ(r.event, StepEvent::StepLimit);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminal);
  EXPECT_THROW(env.step(0), std::logic_error);
}

TEST(GridEnv, MoverCollisionsFollowTheSpaceTimeRuleOfAStar) {
  // A mover sweeping along y = 2 at one cell per step.
  core::MovingObstacle m;
  m.waypoints_m = {{0.5, 2.5, 0.5}, {7.5, 2.5, 0.5}};
  m.speed_mps = 1.0;
  m.half_extent_m = core::Vec3::Constant(0.45);
  auto world = emptyWorld(8, 5, 1, {m});
  EnvSettings s;
  const WindowSpec w(Connectivity::Eight, s.observation, true);
  GridEnv env(s, w);
  const auto map = makeEpisodeMap(world, {2, 1, 0}, {2, 4, 0}, Connectivity::Eight);
  core::MoverTimeline timeline(*world);
  // Every first action: the environment's verdict equals core::moveCollidesWithMovers.
  for (int a = 0; a < w.actionCount(); ++a) {
    env.reset(map);
    const StepResult r = env.step(a);
    const bool expected = core::moveCollidesWithMovers(timeline, {2, 1, 0}, w.actionMove(a), 0.0);
    EXPECT_EQ(r.event == StepEvent::MoverCollision, expected) << "action " << a;
  }
  env.reset(map);
  env.step(actionFor(w, 0, 0, 0));                       // t = 1: the mover is at x = 1
  const StepResult r = env.step(actionFor(w, 0, 1, 0));  // arrives at (2,2) at t = 2, when the mover is there
  EXPECT_EQ(r.event, StepEvent::MoverCollision);
}

TEST(Observation, FeaturesDescribeTheWindowAndMasksOutsideCells) {
  core::MovingObstacle m;
  m.waypoints_m = {{2.5, 0.5, 0.5}, {2.5, 3.5, 0.5}};
  m.speed_mps = 1.0;
  m.half_extent_m = core::Vec3::Constant(0.45);
  core::VoxelGrid g(4, 4, 1, 1.0);
  g.setOccupied({1, 1, 0});
  auto world = std::make_shared<const core::World>(g, std::vector<double>{}, std::vector<core::MovingObstacle>{m},
                                                   core::GeoOrigin{}, 1.0);
  EnvSettings s;
  const WindowSpec w(Connectivity::Eight, s.observation, true);
  GridEnv env(s, w);
  env.reset(makeEpisodeMap(world, {1, 0, 0}, {3, 3, 0}, Connectivity::Eight));
  const int n = w.nodeCount();
  std::vector<float> nodes(static_cast<std::size_t>(n * kNodeFeatures)), valid(static_cast<std::size_t>(n)),
      global(kGlobalFeatures);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w.actionCount()));
  env.observe({nodes.data(), valid.data(), global.data(), mask.data()});
  auto feat = [&](int dx, int dy, int f) {
    for (int i = 0; i < n; ++i)
      if (w.offset(i)[0] == dx && w.offset(i)[1] == dy) return nodes[static_cast<std::size_t>(i * kNodeFeatures + f)];
    return -1.0f;
  };
  EXPECT_EQ(feat(0, 0, kAgent), 1.0f);
  EXPECT_EQ(feat(0, 1, kBlocked), 1.0f);   // (1,1) is an obstacle
  EXPECT_EQ(feat(0, -1, kOutside), 1.0f);  // y = -1 is outside
  EXPECT_EQ(feat(0, -1, kBlocked), 1.0f);
  EXPECT_EQ(feat(1, 0, kMoverNow), 1.0f);   // the mover starts at (2,0)
  EXPECT_EQ(feat(1, 1, kMoverNext), 1.0f);  // and is at (2,1) at the next step
  EXPECT_EQ(feat(1, 0, kMoverNext), 0.0f);
  EXPECT_EQ(feat(0, 0, kGeodesicDelta), 0.0f);
  EXPECT_LT(feat(1, 1, kGeodesicDelta), 0.0f);  // (2,1) is closer to the goal
  EXPECT_EQ(feat(0, 1, kNoGeodesic), 1.0f);
  for (int i = 0; i < n; ++i) {
    const auto& o = w.offset(i);
    EXPECT_EQ(valid[static_cast<std::size_t>(i)], o[1] == -1 ? 0.0f : 1.0f);
  }
  EXPECT_EQ(mask[static_cast<std::size_t>(actionFor(w, 0, 1, 0))], 0);   // into the obstacle
  EXPECT_EQ(mask[static_cast<std::size_t>(actionFor(w, 1, 1, 0))], 0);   // would cut the obstacle's corner
  EXPECT_EQ(mask[static_cast<std::size_t>(actionFor(w, 0, -1, 0))], 0);  // out of the map
  EXPECT_EQ(mask[static_cast<std::size_t>(actionFor(w, 1, 0, 0))], 1);   // a mover there is not masked
  EXPECT_EQ(mask[static_cast<std::size_t>(actionFor(w, 0, 0, 0))], 1);
  EXPECT_NEAR(global[kGlobalDirX] * global[kGlobalDirX] + global[kGlobalDirY] * global[kGlobalDirY], 1.0, 1e-6);
}

TEST(EpisodeMaps, ProceduralStreamsAreSeededAndDisjoint) {
  EpisodeSource src;
  src.kind = EpisodeSource::Kind::Procedural;
  src.procedural.nx = 10;
  src.procedural.ny = 10;
  src.procedural.nz = 3;
  src.procedural.moving = 2;
  const EpisodeMaps maps(src, EnvSettings{});
  EXPECT_EQ(maps.connectivity(), Connectivity::TwentySix);
  const auto a = maps.scenario(7, MapStream::Training, 0);
  EXPECT_EQ(a, maps.scenario(7, MapStream::Training, 0));
  EXPECT_FALSE(a == maps.scenario(7, MapStream::Training, 1));
  EXPECT_FALSE(a == maps.scenario(7, MapStream::Evaluation, 0));
  EXPECT_NE(mapSeed(7, MapStream::Training, 3), mapSeed(7, MapStream::Evaluation, 3));
  EXPECT_EQ(EpisodeSource::fromJson(src.toJson()).describe(), src.describe());
  EnvSettings four;
  four.connectivity = Connectivity::Four;
  EXPECT_THROW(EpisodeMaps(src, four), std::invalid_argument);
  EpisodeSource fixed;
  fixed.builtin = "paper-2d";
  const EpisodeMaps fm(fixed, EnvSettings{});
  EXPECT_EQ(fm.map(1, MapStream::Training, 0), fm.map(2, MapStream::Evaluation, 9));
  fixed.builtin = "nope";
  EXPECT_THROW(EpisodeMaps(fixed, EnvSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet::rl
