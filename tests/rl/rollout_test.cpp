// The rollout collector and its action rules (rl/rollout.hpp), and the rollback of the shared
// clipped-ratio update (rl/clipped_update.hpp).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <torch/torch.h>

#include "core/world.hpp"
#include "rl/clipped_update.hpp"
#include "rl/episode_source.hpp"
#include "rl/policy_model.hpp"
#include "rl/policy_step.hpp"
#include "rl/rollout.hpp"
#include "tests/rl/rl_test_util.hpp"

namespace gmaponet::rl {
namespace {

// Four actions; the window and observation are only read by the shield.
struct Row {
  std::array<float, 4> logits{};
  std::array<float, 4> log_probs{};
  std::array<std::uint8_t, 4> mask{1, 1, 1, 1};

  explicit Row(std::array<float, 4> l) : logits(l) {
    double z = 0.0;
    for (float x : l) z += std::exp(static_cast<double>(x));
    for (int k = 0; k < 4; ++k) log_probs[k] = static_cast<float>(l[k] - std::log(z));
  }
  ActionInputs inputs() const {
    ActionInputs in;
    in.logits = logits.data();
    in.log_probs = log_probs.data();
    in.mask = mask.data();
    in.actions = 4;
    return in;
  }
};

TEST(ActionRules, GreedyTakesTheFirstBestAction) {
  std::mt19937_64 rng(1);
  EXPECT_EQ(greedyRule().choose(Row({0.0F, 2.0F, 2.0F, -1.0F}).inputs(), rng).action, 1);
  EXPECT_FALSE(greedyRule().choose(Row({0.0F, 2.0F, 2.0F, -1.0F}).inputs(), rng).overridden);
}

TEST(ActionRules, SamplingFollowsTheSoftmax) {
  const Row row({std::log(0.1F), std::log(0.2F), std::log(0.3F), std::log(0.4F)});
  const ActionRule rule = sampleRule();
  EXPECT_TRUE(rule.reads_log_probs);
  std::mt19937_64 rng(7);
  std::array<int, 4> counts{};
  const int n = 20000;
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(rule.choose(row.inputs(), rng).action)];
  // Binomial standard deviation at most sqrt(0.25 / n) ≈ 0.0035; 5 of them.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(counts[k] / static_cast<double>(n), 0.1 * (k + 1), 0.018) << "action " << k;
  // The same generator state gives the same draws.
  std::mt19937_64 a(3), b(3);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(rule.choose(row.inputs(), a).action, rule.choose(row.inputs(), b).action);
}

TEST(ActionRules, EpsilonGreedyExploresOnlyUnmaskedActions) {
  Row row({0.0F, 5.0F, 1.0F, 2.0F});
  row.mask = {1, 1, 0, 1};
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(epsilonGreedyRule(0.0).choose(row.inputs(), rng).action, 1);
  std::map<int, int> seen;
  for (int i = 0; i < 3000; ++i) ++seen[epsilonGreedyRule(1.0).choose(row.inputs(), rng).action];
  EXPECT_EQ(seen.count(2), 0u) << "a masked action was explored";
  for (int k : {0, 1, 3}) EXPECT_NEAR(seen[k] / 3000.0, 1.0 / 3.0, 0.05) << "action " << k;
}

// The shield on a real environment: a mover sweeping along y = 2 at one cell per step, the agent
// next to its path, so that some first moves collide with it (GridEnv::actionHitsMover) and some
// do not.
TEST(ActionRules, ShieldReplacesAGreedyMoveThatCollidesWithAMover) {
  core::MovingObstacle m;
  m.waypoints_m = {{0.5, 2.5, 0.5}, {7.5, 2.5, 0.5}};
  m.speed_mps = 1.0;
  m.half_extent_m = core::Vec3::Constant(0.45);
  const auto world = std::make_shared<const core::World>(core::VoxelGrid(8, 5, 1, 1.0), std::vector<double>{},
                                                         std::vector<core::MovingObstacle>{m}, core::GeoOrigin{}, 1.0);
  const EnvSettings settings;
  const WindowSpec window(core::Connectivity::Eight, settings.observation, true);
  GridEnv env(settings, window);
  env.reset(makeEpisodeMap(world, {2, 1, 0}, {2, 4, 0}, core::Connectivity::Eight));
  const int a = window.actionCount();
  std::vector<int> colliding, safe;
  for (int k = 0; k < a; ++k) (env.actionHitsMover(k) ? colliding : safe).push_back(k);
  ASSERT_FALSE(colliding.empty());
  ASSERT_FALSE(safe.empty());
  std::vector<float> logits(static_cast<std::size_t>(a));
  for (int k = 0; k < a; ++k) logits[static_cast<std::size_t>(k)] = static_cast<float>(k);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(a), 1);
  ActionInputs in;
  in.logits = logits.data();
  in.mask = mask.data();
  in.window = &window;
  in.env = &env;
  in.actions = a;
  std::mt19937_64 rng(1);
  logits[static_cast<std::size_t>(safe.back())] = 100.0F;
  ActionChoice c = shieldRule().choose(in, rng);
  EXPECT_EQ(c.action, safe.back());  // the greedy move is safe: kept
  EXPECT_FALSE(c.overridden);
  logits[static_cast<std::size_t>(colliding.front())] = 200.0F;
  c = shieldRule().choose(in, rng);
  EXPECT_EQ(c.action, safe.back());  // the greedy move collides: the best one that does not
  EXPECT_TRUE(c.overridden);
  for (int k : safe) mask[static_cast<std::size_t>(k)] = 0;
  c = shieldRule().choose(in, rng);
  EXPECT_EQ(c.action, colliding.front());  // every unmasked move collides: keep the policy's
  EXPECT_FALSE(c.overridden);
  EXPECT_EQ(env.steps(), 0);  // the shield only looks
}

PolicyModel model2d() {
  PolicyConfig c;
  c.algo = "grpo";
  c.network.encoder = EncoderKind::Mlp;
  c.connectivity = core::Connectivity::Eight;
  torch::manual_seed(3);
  return PolicyModel(c);
}

TEST(RolloutCollector, ReenactingRecordedActionsReproducesTheEpisode) {
  PolicyModel model = model2d();
  const EpisodeMaps maps(rltest::builtin("paper-2d"), model.config.env);
  RolloutCollector collector(model, model.config.env);
  std::mt19937_64 rng(4);
  const std::vector<EpisodeData> data =
      collector.collect({maps.map(1, MapStream::Training, 0), maps.map(1, MapStream::Training, 1)}, sampleRule(), rng,
                        Recording::Training);
  ASSERT_EQ(data.size(), 2u);
  for (std::uint64_t i = 0; i < 2; ++i) {
    const EpisodeData& d = data[i];
    ASSERT_GE(d.steps, 1);
    EXPECT_EQ(d.actions.size(), static_cast<std::size_t>(d.steps));
    EXPECT_EQ(d.valid.size(), static_cast<std::size_t>((d.steps + 1) * 9));  // 3 x 3 window
    EXPECT_EQ(d.logp_all.size(), static_cast<std::size_t>(d.steps * 9));     // 8 moves + hover
    EXPECT_EQ(d.cells.size(), static_cast<std::size_t>(d.steps + 1));
    const EpisodeData again = collector.reenact(maps.map(1, MapStream::Training, i), d.actions);
    EXPECT_EQ(again.nodes, d.nodes);
    EXPECT_EQ(again.mask, d.mask);
    EXPECT_EQ(again.rewards, d.rewards);
    EXPECT_EQ(again.end, d.end);
    EXPECT_EQ(again.episode_return, d.episode_return);
  }
  std::vector<std::int64_t> too_few(data[0].actions.begin(), data[0].actions.end() - 1);
  EXPECT_THROW(collector.reenact(maps.map(1, MapStream::Training, 0), too_few), std::invalid_argument);
  std::vector<std::int64_t> too_many = data[0].actions;
  too_many.push_back(0);
  EXPECT_THROW(collector.reenact(maps.map(1, MapStream::Training, 0), too_many), std::invalid_argument);

  const Batch b = makeBatch(data, *model.window);
  EXPECT_EQ(b.transitions, data[0].steps + data[1].steps);
  EXPECT_EQ(b.nodes.size(0), data[0].steps + data[1].steps + 2);
  EXPECT_EQ(b.obs_base, (std::vector<std::int64_t>{0, data[0].steps + 1}));
  EXPECT_EQ(b.step_base, (std::vector<std::int64_t>{0, data[0].steps}));
  // The second episode's first transition reads its own first observation.
  EXPECT_EQ(b.obs_of[data[0].steps].item<std::int64_t>(), data[0].steps + 1);
}

TEST(RolloutCollector, OutcomeRecordingKeepsNoObservations) {
  PolicyModel model = model2d();
  const EpisodeMaps maps(rltest::builtin("paper-2d"), model.config.env);
  RolloutCollector collector(model, model.config.env);
  std::mt19937_64 rng(4);
  const EpisodeData d =
      collector.collect({maps.map(1, MapStream::Evaluation, 0)}, greedyRule(), rng, Recording::Outcome)[0];
  EXPECT_GE(d.steps, 1);
  EXPECT_TRUE(d.nodes.empty());
  EXPECT_TRUE(d.actions.empty());
  EXPECT_EQ(d.cells.size(), static_cast<std::size_t>(d.steps + 1));
  EXPECT_GT(d.decision_ms, 0.0);
}

// Eq 12 with η = 1 returns the parameters to θ_old; without a threshold they move and stay.
TEST(ClippedRatioUpdate, RollbackReturnsTowardsTheOldParameters) {
  for (const bool roll : {true, false}) {
    PolicyModel model = model2d();
    const EpisodeMaps maps(rltest::builtin("paper-2d"), model.config.env);
    RolloutCollector collector(model, model.config.env);
    std::mt19937_64 rng(2);
    std::vector<EpisodeData> data;
    for (int i = 0; i < 4; ++i) {
      data.push_back(
          collector.collect({maps.map(1, MapStream::Training, 0)}, sampleRule(), rng, Recording::Training)[0]);
    }
    const Batch b = makeBatch(data, *model.window);
    std::vector<torch::Tensor> before;
    for (const auto& p : model.net->parameters()) before.push_back(p.detach().clone());
    PolicyOptimizer optimizer(model.net, PolicyStep::Adam, 1e-2, 1e-8);
    ClippedUpdateSettings s;
    s.epochs = 2;
    s.minibatch = 1 << 20;
    s.kl_threshold = roll ? 1e-12 : 0.0;
    s.rollback = 1.0;
    const UpdateStats st = clippedRatioUpdate(model.net, optimizer, b, torch::randn({b.transitions}), s, rng);
    EXPECT_EQ(st.rollback, roll);
    EXPECT_GT(st.kl, 0.0);
    double moved = 0.0;
    const auto after = model.net->parameters();
    for (std::size_t k = 0; k < before.size(); ++k) moved += (after[k] - before[k]).abs().max().item<double>();
    if (roll) {
      EXPECT_LT(moved, 1e-6);
    } else {
      EXPECT_GT(moved, 1e-4);
    }
  }
}

}  // namespace
}  // namespace gmaponet::rl
