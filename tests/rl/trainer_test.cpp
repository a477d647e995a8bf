#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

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

// Prefix consistency: train(n) records the first n episodes of train(n') byte for byte, also when n
// ends inside a batch, and continuing it — in the same trainer, or through a checkpoint written
// inside a batch — ends where the uninterrupted run does, weights included.
void expectShorterRunsArePrefixes(TrainerSettings s) {
  test::TempDir tmp;
  s.episodes_per_update = 8;
  Trainer straight(s, procedural3d());
  straight.train(28);
  const std::string all = episodesCsv(straight.records());
  Trainer part(s, procedural3d());
  part.train(13);  // one update, episodes 9–13 of the second batch recorded
  ASSERT_EQ(part.records().size(), 13u);
  const std::string first13 = episodesCsv(part.records());
  EXPECT_EQ(all.substr(0, first13.size()), first13);
  part.train(21);
  part.save(tmp.path() / kPolicyFile);
  Trainer resumed = Trainer::resume(tmp.path() / kPolicyFile);
  EXPECT_EQ(resumed.episodes(), 21);
  resumed.train(28);
  EXPECT_EQ(episodesCsv(resumed.records()), all);
  EXPECT_EQ(resumed.envSteps(), straight.envSteps());
  const std::vector<TensorBytes> a = resumed.parameterBytes();
  const std::vector<TensorBytes> b = straight.parameterBytes();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(a[k].bytes == b[k].bytes) << a[k].name;
  // The checkpoint too: the same bytes whether the run was resumed on the way or not.
  EXPECT_TRUE(resumed.checkpointBytes() == straight.checkpointBytes()) << "policy.pt bytes differ after a resume";
}

TEST(Trainer, ShorterRunsArePrefixesOfLongerOnes) {
  expectShorterRunsArePrefixes(TrainerSettings::preset("gmaponet"));
}
TEST(Trainer, ShorterGroupGrpoRunsArePrefixesOfLongerOnes) {
  TrainerSettings s = TrainerSettings::preset("grpo");
  s.method = Method::GroupGrpo;
  s.group_grpo.group_size = 4;
  expectShorterRunsArePrefixes(s);
}
TEST(Trainer, ShorterDqnRunsArePrefixesOfLongerOnes) {
  TrainerSettings s = TrainerSettings::preset("dqn");
  s.dqn.warmup = 50;
  s.dqn.epsilon_decay_episodes = 16;
  expectShorterRunsArePrefixes(s);
}

// The loss columns of an episode are those of the update before it was collected (0 before the
// first), and every record carries the task return (the return without the shaping term).
TEST(Trainer, RecordsCarryThePrecedingUpdateAndTheTaskReturn) {
  TrainerSettings s = TrainerSettings::preset("grpo");
  s.episodes_per_update = 4;
  Trainer trainer(s, procedural3d());
  trainer.train(12);
  const auto& r = trainer.records();
  for (int e = 0; e < 4; ++e) {
    EXPECT_EQ(r[e].policy_loss, 0.0);
    EXPECT_EQ(r[e].value_loss, 0.0);
  }
  for (int batch = 1; batch < 3; ++batch) {
    EXPECT_NE(r[4 * batch].value_loss, 0.0) << "batch " << batch;
    for (int e = 4 * batch + 1; e < 4 * batch + 4; ++e) {
      EXPECT_EQ(r[e].policy_loss, r[4 * batch].policy_loss);
      EXPECT_EQ(r[e].value_loss, r[4 * batch].value_loss);
    }
  }
  EXPECT_NE(r[4].value_loss, r[8].value_loss);
  bool differs = false;
  for (const EpisodeRecord& rec : r) {
    EXPECT_TRUE(std::isfinite(rec.task_return));
    differs = differs || rec.task_return != rec.episode_return;
  }
  EXPECT_TRUE(differs) << "the shaping term never changed a return";
  EXPECT_EQ(episodesCsv(recordsFromJson(toJson(r))), episodesCsv(r));
  // Records of a checkpoint written before the task return was kept: an empty last field.
  const std::vector<EpisodeRecord> old =
      recordsFromJson(nlohmann::json::parse("[[1, 0.5, true, false, 3, 0.25, 0.125, 0.0, false]]"));
  ASSERT_EQ(old.size(), 1u);
  EXPECT_TRUE(std::isnan(old[0].task_return));
  EXPECT_EQ(episodesCsv(old),
            "episode,return,success,collision,steps,policy_loss,value_loss,kl,rollback,task_return\n"
            "1,0.5,1,0,3,0.25,0.125,0,0,\n");
  EXPECT_EQ(episodesCsv(recordsFromJson(toJson(old))), episodesCsv(old));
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

// policy.pt is byte-reproducible for a seed: Adam's moments are keyed by parameter index (LibTorch's
// own Adam::save keys them by TensorImpl address, which differed between runs and reordered the
// records), and the checkpoint holds no wall time.
TEST(Trainer, TwoRunsOfOneSeedWriteTheSameCheckpointBytes) {
  for (const char* algo : {"gmaponet", "ppo"}) {
    TrainerSettings s = TrainerSettings::preset(algo);
    s.episodes_per_update = 8;
    s.seed = 4;
    Trainer a(s, procedural3d());
    a.train(16);
    // While `a` lives, b's tensors are at other addresses (what the old Adam state was keyed by).
    Trainer b(s, procedural3d());
    b.train(16);
    const std::string bytes = a.checkpointBytes();
    EXPECT_TRUE(bytes == b.checkpointBytes()) << algo;
    s.seed = 5;
    Trainer c(s, procedural3d());
    c.train(16);
    EXPECT_FALSE(bytes == c.checkpointBytes()) << algo << ": another seed, the same bytes";
  }
}

// A stop predicate ends train() between batches; the run then continues as if never stopped.
TEST(Trainer, AStopBetweenBatchesLeavesARunThatContinuesExactly) {
  TrainerSettings s = TrainerSettings::preset("grpo");
  s.episodes_per_update = 4;
  Trainer straight(s, procedural3d());
  straight.train(20);
  Trainer stopped(s, procedural3d());
  int batches = 0;
  stopped.train(
      20, [&](const std::vector<EpisodeRecord>&) { ++batches; }, [&] { return batches == 2; });
  EXPECT_EQ(stopped.episodes(), 8);
  stopped.train(20);
  EXPECT_EQ(episodesCsv(stopped.records()), episodesCsv(straight.records()));
  EXPECT_TRUE(stopped.checkpointBytes() == straight.checkpointBytes());
}

// Run options (the command's own) are kept in the checkpoint verbatim.
TEST(Trainer, RunOptionsTravelWithTheCheckpoint) {
  test::TempDir tmp;
  Trainer trainer(TrainerSettings::preset("grpo"), procedural3d());
  EXPECT_TRUE(trainer.runOptions().is_null());
  trainer.setRunOptions({{"checkpoint_every", 3}});
  trainer.train(4);
  trainer.save(tmp.path() / kPolicyFile);
  EXPECT_EQ(Trainer::resume(tmp.path() / kPolicyFile).runOptions(), nlohmann::json({{"checkpoint_every", 3}}));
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
