#include <gtest/gtest.h>

#include <torch/torch.h>

#include "rl/algorithms/registry.hpp"
#include "rl/networks.hpp"
#include "rl/observation.hpp"

namespace gmaponet::rl {
namespace {

struct Inputs {
  torch::Tensor nodes, valid, global, mask;
};

Inputs randomInputs(const WindowSpec& w, int batch) {
  torch::manual_seed(3);
  Inputs in;
  in.nodes = torch::rand({batch, w.nodeCount(), kNodeFeatures});
  in.valid = torch::ones({batch, w.nodeCount()});
  // Sample 0 sits in a corner of the map: the cells with negative x or y offsets are outside.
  for (int i = 0; i < w.nodeCount(); ++i) {
    if (w.offset(i)[0] < 0 || w.offset(i)[1] < 0) in.valid[0][i] = 0.0;
  }
  in.global = torch::rand({batch, kGlobalFeatures});
  in.mask = torch::ones({batch, w.actionCount()}, torch::kBool);
  in.mask[0][0] = false;
  return in;
}

class EncoderShapes : public ::testing::TestWithParam<EncoderKind> {};

TEST_P(EncoderShapes, MapNodesToEmbeddingsAndActionsToLogits) {
  torch::manual_seed(1);
  for (auto conn : {core::Connectivity::Eight, core::Connectivity::TwentySix}) {
    const WindowSpec w(conn, ObservationSettings{2, 1}, true);
    NetworkSettings s;
    s.encoder = GetParam();
    auto enc = makeEncoder(s, w);
    const Inputs in = randomInputs(w, 5);
    const torch::Tensor z = enc->forward(in.nodes, in.valid);
    EXPECT_EQ(z.sizes(), (std::vector<std::int64_t>{5, w.nodeCount(), 64}));
    EXPECT_TRUE(torch::isfinite(z).all().item<bool>());
    // Outside cells carry nothing.
    EXPECT_EQ((z[0] * (1 - in.valid[0]).unsqueeze(-1)).abs().sum().item<double>(), 0.0);
    PolicyNet policy(s, w);
    const torch::Tensor logits = policy->forward(in.nodes, in.valid, in.global, in.mask);
    EXPECT_EQ(logits.sizes(), (std::vector<std::int64_t>{5, w.actionCount()}));
    EXPECT_EQ(torch::softmax(logits, -1)[0][0].item<double>(), 0.0);  // the masked action
    ValueNet value(s, w);
    EXPECT_EQ(value->forward(in.nodes, in.valid, in.global).sizes(), (std::vector<std::int64_t>{5}));
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, EncoderShapes,
                         ::testing::Values(EncoderKind::Mlp, EncoderKind::Gat, EncoderKind::Mha, EncoderKind::GatMha,
                                           EncoderKind::Self, EncoderKind::Inter, EncoderKind::Pos),
                         [](const auto& info) { return toString(info.param); });

TEST(GatLayer, AttentionSumsToOneOverNeighboursAndIgnoresMaskedCells) {
  torch::manual_seed(2);
  const WindowSpec w(core::Connectivity::Four, ObservationSettings{2, 1}, true);
  GatLayer gat(kNodeFeatures, 4, 16, w);
  const Inputs in = randomInputs(w, 3);
  const torch::Tensor alpha = gat->attention(in.nodes, in.valid);  // [B, M, N, N]
  const int n = w.nodeCount();
  ASSERT_EQ(alpha.sizes(), (std::vector<std::int64_t>{3, 4, n, n}));
  const auto adj =
      torch::from_blob(std::vector<float>(w.adjacency().begin(), w.adjacency().end()).data(), {n, n}, torch::kFloat32)
          .clone();
  for (int b = 0; b < 3; ++b) {
    for (int i = 0; i < n; ++i) {
      const bool row_valid = in.valid[b][i].item<double>() > 0.5;
      const torch::Tensor rows = alpha[b].select(1, i);  // [M, N]
      if (!row_valid) {
        EXPECT_EQ(rows.abs().sum().item<double>(), 0.0);
        continue;
      }
      for (int m = 0; m < 4; ++m) EXPECT_NEAR(rows[m].sum().item<double>(), 1.0, 1e-5);
      for (int j = 0; j < n; ++j) {
        const bool edge = adj[i][j].item<double>() > 0.5;
        const bool col_valid = in.valid[b][j].item<double>() > 0.5;
        if (!edge || !col_valid) {
          EXPECT_EQ(rows.select(1, j).abs().sum().item<double>(), 0.0) << "b " << b << " i " << i << " j " << j;
        } else {
          EXPECT_GT(rows.select(1, j).min().item<double>(), 0.0);
        }
      }
    }
  }
  // Changing a masked cell's features changes nothing for the valid cells.
  Inputs other = in;
  other.nodes = in.nodes.clone();
  for (int i = 0; i < n; ++i) {
    if (in.valid[0][i].item<double>() < 0.5) other.nodes[0][i] = 100.0;
  }
  EXPECT_TRUE(torch::allclose(gat(in.nodes, in.valid)[0], gat(other.nodes, other.valid)[0]));
}

TEST(MhaLayer, AttentionIsAProbabilityOverValidCellsOnly) {
  torch::manual_seed(4);
  const WindowSpec w(core::Connectivity::TwentySix, ObservationSettings{1, 1}, true);
  MhaLayer mha(64, 4);
  const Inputs in = randomInputs(w, 2);
  const torch::Tensor x = torch::rand({2, w.nodeCount(), 64});
  const torch::Tensor att = mha->attention(x, in.valid);
  EXPECT_TRUE(torch::allclose(att.sum(-1), torch::ones({2, 4, w.nodeCount()}), 1e-5, 1e-5));
  const torch::Tensor masked_cols = att[0] * (1 - in.valid[0]).view({1, 1, -1});
  EXPECT_EQ(masked_cols.abs().sum().item<double>(), 0.0);
}

TEST(SelfAttentionLayer, AttentionIsAProbabilityOverValidCellsOnly) {
  torch::manual_seed(5);
  const WindowSpec w(core::Connectivity::Eight, ObservationSettings{2, 1}, true);
  SelfAttentionLayer layer(32);
  const Inputs in = randomInputs(w, 3);
  const torch::Tensor x = torch::rand({3, w.nodeCount(), 32});
  const torch::Tensor att = layer->attention(x, in.valid);  // [B, N, N]
  ASSERT_EQ(att.sizes(), (std::vector<std::int64_t>{3, w.nodeCount(), w.nodeCount()}));
  EXPECT_TRUE(torch::allclose(att.sum(-1), torch::ones({3, w.nodeCount()}), 1e-5, 1e-5));
  EXPECT_EQ((att[0] * (1 - in.valid[0]).view({1, -1})).abs().sum().item<double>(), 0.0);
  for (int j = 0; j < w.nodeCount(); ++j) {
    if (in.valid[0][j].item<double>() > 0.5) {
      EXPECT_GT(att[0].select(1, j).min().item<double>(), 0.0) << "cell " << j;
    }
  }
}

TEST(InterAttentionLayer, TheAgentsAttentionIsAProbabilityOverValidCellsOnly) {
  torch::manual_seed(6);
  const WindowSpec w(core::Connectivity::TwentySix, ObservationSettings{1, 1}, true);
  InterAttentionLayer layer(32, w.centerNode());
  const Inputs in = randomInputs(w, 3);
  const torch::Tensor x = torch::rand({3, w.nodeCount(), 32});
  const torch::Tensor att = layer->attention(x, in.valid);  // [B, N]
  ASSERT_EQ(att.sizes(), (std::vector<std::int64_t>{3, w.nodeCount()}));
  EXPECT_TRUE(torch::allclose(att.sum(-1), torch::ones({3}), 1e-5, 1e-5));
  for (int i = 0; i < w.nodeCount(); ++i) {
    if (in.valid[0][i].item<double>() < 0.5) {
      EXPECT_EQ(att[0][i].item<double>(), 0.0) << "node " << i;
    } else {
      EXPECT_GT(att[0][i].item<double>(), 0.0) << "node " << i;
    }
  }
  // The summary reaches every valid node: changing one valid non-centre cell changes all of them.
  int other = w.centerNode() == 0 ? 1 : 0;
  while (in.valid[1][other].item<double>() < 0.5) ++other;
  torch::Tensor changed = x.clone();
  changed[1][other] = 5.0;
  const torch::Tensor delta = (layer(changed, in.valid) - layer(x, in.valid))[1].abs().sum(-1);  // [N]
  for (int i = 0; i < w.nodeCount(); ++i) EXPECT_GT(delta[i].item<double>(), 0.0) << "node " << i;
}

class OutsideCells : public ::testing::TestWithParam<EncoderKind> {};

TEST_P(OutsideCells, DoNotChangeTheEmbeddingsOfValidCells) {
  // One intra-op thread, as the trainer and the policy run: a threaded BLAS may sum in another order
  // from one call to the next, and that noise (~1e-7) is not what this test is about.
  torch::set_num_threads(1);
  torch::manual_seed(7);
  const WindowSpec w(core::Connectivity::TwentySix, ObservationSettings{1, 1}, true);
  NetworkSettings s;
  s.encoder = GetParam();
  auto enc = makeEncoder(s, w);
  const Inputs in = randomInputs(w, 2);
  torch::Tensor other = in.nodes.clone();
  for (int i = 0; i < w.nodeCount(); ++i) {
    if (in.valid[0][i].item<double>() < 0.5) other[0][i] = 100.0;
  }
  ASSERT_FALSE(torch::equal(other, in.nodes));
  const torch::Tensor base = enc->forward(in.nodes, in.valid);
  const torch::Tensor changed = enc->forward(other, in.valid);
  EXPECT_TRUE(torch::allclose(base, changed, 1e-5, 1e-6))
      << "largest difference " << (base - changed).abs().max().item<double>() << " at embeddings up to "
      << base.abs().max().item<double>();
}

INSTANTIATE_TEST_SUITE_P(AllKinds, OutsideCells,
                         ::testing::Values(EncoderKind::Mlp, EncoderKind::Gat, EncoderKind::Mha, EncoderKind::GatMha,
                                           EncoderKind::Self, EncoderKind::Inter, EncoderKind::Pos),
                         [](const auto& info) { return toString(info.param); });

TEST(EncoderKind, NamesRoundTripAndTheAttentionVariantsAreTrainable) {
  for (EncoderKind k : {EncoderKind::Mlp, EncoderKind::Gat, EncoderKind::Mha, EncoderKind::GatMha, EncoderKind::Self,
                        EncoderKind::Inter, EncoderKind::Pos}) {
    EXPECT_EQ(parseEncoderKind(toString(k)), k);
  }
  EXPECT_THROW(parseEncoderKind("cross"), std::invalid_argument);
  EXPECT_EQ(preset("self_grpo").encoder, EncoderKind::Self);
  EXPECT_EQ(preset("inter_grpo").encoder, EncoderKind::Inter);
  EXPECT_EQ(preset("pos_grpo").encoder, EncoderKind::Pos);
  for (const char* name : {"ppo", "trpo", "a3c", "dqn"}) EXPECT_EQ(preset(name).encoder, EncoderKind::Mlp) << name;
  PolicyConfig c;
  c.algo = "pos_grpo";
  c.network.encoder = EncoderKind::Pos;
  EXPECT_EQ(PolicyConfig::fromJson(c.toJson()).toJson(), c.toJson());
}

}  // namespace
}  // namespace gmaponet::rl
