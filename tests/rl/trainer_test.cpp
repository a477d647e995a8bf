#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/builtin_scenarios.hpp"
#include "core/error.hpp"
#include "rl/episode_source.hpp"
#include "rl/metrics.hpp"
#include "rl/policy.hpp"
#include "rl/policy_planner.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/rl_test_util.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::rl {
namespace {

using rltest::builtin;
using rltest::procedural3d;
using rltest::successRate;

// Thresholds measured on paper-2d (7 × 7, 160 episodes): the first 32 episodes succeed 0–6 % of the
// time for seeds 1–3 and both encoders, the last 32 succeed 100 %; NCE 57–74.
void expectLearns(const std::string& algo, std::uint64_t seed) {
  TrainerSettings s = TrainerSettings::preset(algo);
  s.seed = seed;
  Trainer trainer(s, builtin("paper-2d"));
  trainer.train(160);
  const auto& r = trainer.records();
  ASSERT_EQ(r.size(), 160u);
  EXPECT_EQ(r.front().episode, 1);
  EXPECT_EQ(r.back().episode, 160);
  EXPECT_LE(successRate(r, 0, 32), 0.2);
  EXPECT_GE(successRate(r, 128, 32), 0.9);
  EXPECT_TRUE(convergenceEpisode(r).has_value());
  const PolicyRollout greedy = trainer.policy().rollout(trainer.maps().map(seed, MapStream::Evaluation, 0));
  EXPECT_EQ(greedy.end, StepEvent::Goal);
}

TEST(Trainer, PlainGrpoLearnsThePaper2dMap) {
  expectLearns("grpo", 1);
}
TEST(Trainer, GmaponetLearnsThePaper2dMap) {
  expectLearns("gmaponet", 2);
}
TEST(Trainer, PpoBaselineLearnsThePaper2dMap) {
  expectLearns("ppo", 1);
}

// Measured as above for seeds 1–3: first 32 episodes 0–6 %, last 32 100 %, NCE 56–73.
TEST(Trainer, SelfAttentionGrpoLearnsThePaper2dMap) {
  expectLearns("self_grpo", 1);
}
TEST(Trainer, InterAttentionGrpoLearnsThePaper2dMap) {
  expectLearns("inter_grpo", 1);
}
TEST(Trainer, PositionalAttentionGrpoLearnsThePaper2dMap) {
  expectLearns("pos_grpo", 1);
}

TEST(Trainer, GroupGrpoRunsGroupsFromTheSameStart) {
  TrainerSettings s = TrainerSettings::preset("gat_grpo");
  s.method = Method::GroupGrpo;
  s.group_grpo.group_size = 4;
  s.episodes_per_update = 8;
  Trainer trainer(s, procedural3d());
  std::vector<int> steps;
  trainer.train(8, [&](const std::vector<EpisodeRecord>& fresh) {
    for (const auto& r : fresh) steps.push_back(r.steps);
  });
  EXPECT_EQ(trainer.episodes(), 8);
  EXPECT_EQ(steps.size(), 8u);
  for (const auto& r : trainer.records()) {
    EXPECT_EQ(r.value_loss, 0.0);  // no value network
    EXPECT_TRUE(std::isfinite(r.policy_loss));
  }
}

TEST(Trainer, SavedPolicyLoadsWithIdenticalGreedyActions) {
  test::TempDir tmp;
  TrainerSettings s = TrainerSettings::preset("gmaponet");
  Trainer trainer(s, procedural3d());
  trainer.train(16);
  const auto file = tmp.path() / kPolicyFile;
  trainer.save(file);
  const Policy loaded = Policy::load(tmp.path());
  EXPECT_EQ(loaded.config().toJson(), trainer.policy().config().toJson());
  EXPECT_EQ(loaded.parameterCount(), trainer.policy().parameterCount());
  for (std::uint64_t k = 0; k < 6; ++k) {
    const auto map = trainer.maps().map(9, MapStream::Evaluation, k);
    const PolicyRollout a = trainer.policy().rollout(map);
    const PolicyRollout b = loaded.rollout(map);
    EXPECT_EQ(a.cells, b.cells) << "map " << k;
    EXPECT_EQ(a.end, b.end);
    EXPECT_EQ(a.episode_return, b.episode_return);
  }
  EXPECT_THROW(Policy::load(tmp.path() / "missing"), core::InputError);
  const std::string junk = tmp.write("junk.pt", "not a checkpoint");
  EXPECT_THROW(Policy::load(junk), core::InputError);
}

void expectResumeMatchesAnUninterruptedRun(const std::string& algo) {
  test::TempDir tmp;
  TrainerSettings s = TrainerSettings::preset(algo);
  s.episodes_per_update = 8;
  Trainer straight(s, procedural3d());
  straight.train(24);
  {
    Trainer first(s, procedural3d());
    first.train(16);
    first.save(tmp.path() / kPolicyFile);
  }
  Trainer resumed = Trainer::resume(tmp.path() / kPolicyFile);
  EXPECT_EQ(resumed.episodes(), 16);
  resumed.train(24);
  ASSERT_EQ(resumed.records().size(), 24u);
  for (std::size_t i = 0; i < 24; ++i) {
    EXPECT_EQ(resumed.records()[i].episode, static_cast<int>(i) + 1);
    EXPECT_EQ(resumed.records()[i].episode_return, straight.records()[i].episode_return) << "episode " << i + 1;
    EXPECT_EQ(resumed.records()[i].steps, straight.records()[i].steps);
  }
  EXPECT_EQ(resumed.envSteps(), straight.envSteps());
  EXPECT_THROW(Trainer::resume(tmp.path() / "nope.pt"), core::InputError);
}

// New encoder kinds and algorithms leave the shipped checkpoint (trained before they existed) loadable.
TEST(Trainer, TheShippedPolicyStillLoadsAndPlans) {
  const Policy shipped = Policy::load(std::string(GMAPONET_SOURCE_DIR) + "/models/gmaponet-3d");
  EXPECT_EQ(shipped.config().algo, "gmaponet");
  EXPECT_EQ(shipped.config().network.encoder, EncoderKind::GatMha);
  EXPECT_EQ(PolicyConfig::fromJson(shipped.config().toJson()).toJson(), shipped.config().toJson());
  EpisodeSource paper3d = builtin("paper-3d");
  const EpisodeMaps maps(paper3d, shipped.config().env);
  EXPECT_EQ(shipped.rollout(maps.map(1, MapStream::Evaluation, 0)).end, StepEvent::Goal);
}

TEST(Trainer, ResumedRunContinuesTheEpisodeCountAndMatchesAnUninterruptedRun) {
  expectResumeMatchesAnUninterruptedRun("mha_grpo");
}
TEST(Trainer, ResumedTrpoRunMatchesAnUninterruptedRun) {
  expectResumeMatchesAnUninterruptedRun("trpo");
}
TEST(Trainer, ResumedA3cRunMatchesAnUninterruptedRun) {
  expectResumeMatchesAnUninterruptedRun("a3c");
}

TEST(PolicyPlanner, ReturnsATimedWaypointPathOrNoPath) {
  TrainerSettings s = TrainerSettings::preset("grpo");
  Trainer trainer(s, builtin("paper-2d"));
  trainer.train(160);
  PolicyPlanner planner(trainer.policy());
  EXPECT_EQ(planner.name(), "gmaponet");
  const core::Scenario sc = core::builtinScenario("paper-2d");
  const core::PlanResult r = planner.plan(sc.world, {sc.start, sc.goal});
  ASSERT_EQ(r.status, core::PlanStatus::Success) << r.message;
  EXPECT_EQ(r.cells.front(), sc.start);
  EXPECT_EQ(r.cells.back(), sc.goal);
  EXPECT_EQ(r.waypoints_m.size(), r.times_s.size());
  EXPECT_EQ(r.times_s.back(), (r.cells.size() - 1) * sc.world.timeStep());
  EXPECT_NEAR(r.length_m, core::polylineLength(r.waypoints_m), 1e-9);
  const core::PlanResult here = planner.plan(sc.world, {sc.start, sc.start});
  EXPECT_EQ(here.status, core::PlanStatus::Success);
  EXPECT_EQ(here.waypoints_m.size(), 1u);
  // A goal walled off from the start: NoPath, not a crash or an exception.
  core::VoxelGrid g = sc.world.grid();
  for (const core::Cell c : {core::Cell{5, 6, 0}, core::Cell{5, 5, 0}, core::Cell{6, 5, 0}}) g.setOccupied(c);
  const core::World walled(g, {}, {}, {}, sc.world.timeStep());
  EXPECT_EQ(planner.plan(walled, {sc.start, sc.goal}).status, core::PlanStatus::NoPath);
  // A 3D world does not fit a 2D policy.
  const core::World cube(core::VoxelGrid(4, 4, 4, 100.0), {}, {}, {}, 10.0);
  EXPECT_EQ(planner.plan(cube, {{0, 0, 0}, {3, 3, 3}}).status, core::PlanStatus::Failed);
}

}  // namespace
}  // namespace gmaponet::rl
