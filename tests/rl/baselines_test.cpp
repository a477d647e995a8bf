// The RL baselines of the paper's Experiment 4 (TRPO, A3C, DQN): learning on paper-2d, TRPO's KL
// bound, DQN's replay and target network, and their checkpoints as policies.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "rl/episode_source.hpp"
#include "rl/metrics.hpp"
#include "rl/policy.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/rl_test_util.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::rl {
namespace {

using rltest::builtin;
using rltest::procedural3d;
using rltest::successRate;

struct LearningBar {
  int episodes;      ///< trained
  double early_max;  ///< success over the first 32 episodes at most
  double late_min;   ///< success over the last 32 episodes at least
};

void expectLearns(const TrainerSettings& s, const LearningBar& bar) {
  Trainer trainer(s, builtin("paper-2d"));
  trainer.train(bar.episodes);
  const auto& r = trainer.records();
  ASSERT_EQ(r.size(), static_cast<std::size_t>(bar.episodes));
  const std::size_t n = r.size();
  EXPECT_LE(successRate(r, 0, 32), bar.early_max);
  EXPECT_GE(successRate(r, n - 32, 32), bar.late_min);
  for (const auto& e : r) {
    EXPECT_TRUE(std::isfinite(e.policy_loss));
    EXPECT_TRUE(std::isfinite(e.value_loss));
  }
  const PolicyRollout greedy = trainer.policy().rollout(trainer.maps().map(s.seed, MapStream::Evaluation, 0));
  EXPECT_EQ(greedy.end, StepEvent::Goal);
}

TrainerSettings settingsFor(const std::string& algo, std::uint64_t seed) {
  TrainerSettings s = TrainerSettings::preset(algo);
  s.seed = seed;
  return s;
}

// Thresholds measured on paper-2d (7 × 7, 160 episodes, seeds 1–3): the first 32 episodes succeed
// 0–3 % (TRPO, A3C) and 3–9 % (DQN) of the time, episodes 129–160 100 % for all three; NCE 65–88
// (TRPO), 53–57 (A3C), 185–201 (DQN, whose ε-greedy exploration still fails now and then).
TEST(Baselines, TrpoLearnsThePaper2dMap) {
  expectLearns(settingsFor("trpo", 1), {160, 0.2, 0.9});
}

TEST(Baselines, A3cLearnsThePaper2dMap) {
  expectLearns(settingsFor("a3c", 1), {160, 0.2, 0.9});
}

TEST(Baselines, DqnLearnsThePaper2dMap) {
  TrainerSettings s = settingsFor("dqn", 1);
  s.dqn.epsilon_decay_episodes = 100;
  s.dqn.warmup = 200;
  expectLearns(s, {160, 0.2, 0.9});
}

TEST(Baselines, TrpoStepsRespectTheirKlBound) {
  TrainerSettings s = settingsFor("trpo", 2);
  s.trpo.max_kl = 0.005;
  Trainer trainer(s, builtin("paper-2d"));
  trainer.train(64);
  int accepted = 0;
  for (const auto& r : trainer.records()) {
    EXPECT_LE(r.kl, s.trpo.max_kl) << "episode " << r.episode;
    EXPECT_GE(r.kl, 0.0);
    // A record carries the update before its batch: the first batch ran the initial policy.
    if (r.episode <= s.episodes_per_update) {
      EXPECT_EQ(r.kl, 0.0) << "episode " << r.episode;
      continue;
    }
    if (!r.rollback) {
      ++accepted;
      EXPECT_GT(r.kl, 0.0) << "an accepted step moves the policy";
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(ReplayBuffer, KeepsTheNewestTransitionsAndSamplesReproducibly) {
  ReplayBuffer replay(3, 2, 2);
  EXPECT_THROW(ReplayBuffer(0, 2, 2), std::invalid_argument);
  const std::uint8_t mask[2] = {1, 0};
  for (int k = 0; k < 5; ++k) {
    const float obs[2] = {static_cast<float>(k), -1.0F};
    const float next[2] = {static_cast<float>(k + 1), -1.0F};
    replay.push(obs, mask, k % 2, 0.5F * k, next, mask, k == 4);
    EXPECT_EQ(replay.size(), std::min(k + 1, 3));
  }
  EXPECT_EQ(replay.pushed(), 5u);
  // Transitions 0 and 1 were overwritten by 3 and 4 (ring order: 3, 4, 2).
  std::vector<float> firsts;
  for (int slot = 0; slot < replay.size(); ++slot) {
    firsts.push_back(replay.observation(slot)[0]);
    EXPECT_EQ(replay.nextObservation(slot)[0], replay.observation(slot)[0] + 1.0F);
    EXPECT_EQ(replay.reward(slot), 0.5F * replay.observation(slot)[0]);
    EXPECT_EQ(replay.done(slot), replay.observation(slot)[0] == 4.0F);
    EXPECT_EQ(replay.mask(slot)[1], 0);
  }
  EXPECT_EQ(firsts, (std::vector<float>{3.0F, 4.0F, 2.0F}));
  std::mt19937_64 a(9), b(9);
  const std::vector<int> sa = replay.sample(50, a);
  EXPECT_EQ(sa, replay.sample(50, b));
  for (int slot : sa) EXPECT_TRUE(slot >= 0 && slot < 3);

  // The last 3 of the 5 transitions pushed again after continueAfter(2) rebuild the same ring.
  ReplayBuffer rebuilt(3, 2, 2);
  rebuilt.continueAfter(2);
  for (int k = 2; k < 5; ++k) {
    const float obs[2] = {static_cast<float>(k), -1.0F};
    const float next[2] = {static_cast<float>(k + 1), -1.0F};
    rebuilt.push(obs, mask, k % 2, 0.5F * k, next, mask, k == 4);
  }
  EXPECT_EQ(rebuilt.pushed(), 5u);
  EXPECT_EQ(rebuilt.size(), 3);
  for (int slot = 0; slot < 3; ++slot) EXPECT_EQ(rebuilt.observation(slot)[0], replay.observation(slot)[0]);
  EXPECT_EQ(rebuilt.fingerprint(), replay.fingerprint());
  EXPECT_THROW(rebuilt.continueAfter(0), std::logic_error);
  // One reward differs: so does the fingerprint.
  ReplayBuffer other(3, 2, 2);
  other.continueAfter(2);
  for (int k = 2; k < 5; ++k) {
    const float obs[2] = {static_cast<float>(k), -1.0F};
    const float next[2] = {static_cast<float>(k + 1), -1.0F};
    other.push(obs, mask, k % 2, k == 3 ? 9.0F : 0.5F * k, next, mask, k == 4);
  }
  EXPECT_NE(other.fingerprint(), replay.fingerprint());
}

void expectSameGreedyRollouts(const Policy& x, const Policy& y, const Trainer& t, bool same) {
  bool all_same = true;
  for (std::uint64_t k = 0; k < 8; ++k) {
    const auto map = t.maps().map(5, MapStream::Evaluation, k);
    all_same = all_same && x.rollout(map).cells == y.rollout(map).cells;
  }
  EXPECT_EQ(all_same, same);
}

TEST(Baselines, DqnTargetNetworkChangesOnlyAtItsSyncs) {
  TrainerSettings s = settingsFor("dqn", 4);
  s.dqn.warmup = 100;
  s.dqn.target_sync = 1000000;  // never within this run
  Trainer untrained(s, procedural3d());
  Trainer never(s, procedural3d());
  never.train(48);
  ASSERT_GT(never.gradientSteps(), 0u);
  // The target network still holds the initial weights, the online network has moved.
  expectSameGreedyRollouts(never.targetPolicy(), untrained.policy(), never, true);
  expectSameGreedyRollouts(never.policy(), untrained.policy(), never, false);
  s.dqn.target_sync = 1;  // copied after every gradient step
  Trainer always(s, procedural3d());
  always.train(48);
  expectSameGreedyRollouts(always.targetPolicy(), always.policy(), always, true);
  EXPECT_THROW((void)Trainer(settingsFor("ppo", 1), procedural3d()).targetPolicy(), std::logic_error);
}

TEST(Baselines, DqnTrainingIsDeterministic) {
  TrainerSettings s = settingsFor("dqn", 3);
  s.dqn.warmup = 100;
  Trainer a(s, procedural3d());
  Trainer b(s, procedural3d());
  a.train(48);
  b.train(48);
  ASSERT_GT(a.gradientSteps(), 0u);
  EXPECT_EQ(a.gradientSteps(), b.gradientSteps());
  for (std::size_t i = 0; i < 48; ++i) {
    EXPECT_EQ(a.records()[i].episode_return, b.records()[i].episode_return) << "episode " << i + 1;
    EXPECT_EQ(a.records()[i].steps, b.records()[i].steps);
    EXPECT_EQ(a.records()[i].policy_loss, b.records()[i].policy_loss);
  }
}

// The checkpoint holds the target network, Adam and the replay as the actions that rebuild it. A
// replay of 300 transitions wraps several times within the run, so the rebuild must place the
// surviving transitions of partly overwritten episodes in their ring slots.
TEST(Baselines, DqnCheckpointLoadsAsAGreedyPolicyAndResumesExactly) {
  test::TempDir tmp;
  TrainerSettings s = settingsFor("dqn", 1);
  s.dqn.warmup = 100;
  s.dqn.replay_capacity = 300;
  s.dqn.target_sync = 7;
  s.episodes_per_update = 8;
  Trainer straight(s, procedural3d());
  straight.train(48);
  ASSERT_GT(straight.envSteps(), 3u * 300u) << "the replay should wrap";
  {
    Trainer first(s, procedural3d());
    first.train(24);
    first.save(tmp.path() / kPolicyFile);
    const Policy loaded = Policy::load(tmp.path());
    EXPECT_EQ(loaded.config().algo, "dqn");
    expectSameGreedyRollouts(loaded, first.policy(), first, true);
  }
  Trainer resumed = Trainer::resume(tmp.path() / kPolicyFile);
  resumed.train(48);
  ASSERT_EQ(resumed.records().size(), 48u);
  EXPECT_EQ(episodesCsv(resumed.records()), episodesCsv(straight.records()));
  EXPECT_EQ(resumed.gradientSteps(), straight.gradientSteps());
  const std::vector<TensorBytes> a = resumed.parameterBytes();
  const std::vector<TensorBytes> b = straight.parameterBytes();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(a[k].bytes == b[k].bytes) << a[k].name;
}

// Each method checks its own settings, naming the field. Combinations of one method with another's
// variant (TRPO or DQN with the normalized step, A3C with the group variant) cannot be expressed in the
// per-method settings; the command line rejects them (TrainCli.BadInputExitsWithCode2AndWritesNothing).
TEST(Baselines, SettingsAreValidatedByName) {
  TrainerSettings s = settingsFor("trpo", 1);
  s.trpo.max_kl = 0.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = settingsFor("a3c", 1);
  s.a3c.policy_step = PolicyStep::Normalized;
  EXPECT_NO_THROW(s.validate());  // the eq 11 step applies to A3C's actor loss as to GRPO's
  s = settingsFor("dqn", 1);
  s.dqn.warmup = s.dqn.replay_capacity + 1;
  try {
    s.validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dqn.warmup"), std::string::npos);
  }
  // Only the chosen method's settings are read, and checked.
  s = settingsFor("ppo", 1);
  s.trpo.max_kl = 0.0;
  EXPECT_NO_THROW(s.validate());
  s.ppo.clip = 1.5;
  EXPECT_NE(test::validationMessage(s).find("ppo.clip"), std::string::npos) << test::validationMessage(s);
  s = settingsFor("gmaponet", 1);
  s.method = Method::GroupGrpo;
  s.group_grpo.group_size = s.episodes_per_update + 1;
  EXPECT_NE(test::validationMessage(s).find("group_size"), std::string::npos) << test::validationMessage(s);
}

}  // namespace
}  // namespace gmaponet::rl
