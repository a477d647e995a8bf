#include "rl/networks.hpp"

#include <cmath>
#include <stdexcept>

#include <torch/nn/functional/activation.h>
#include <torch/nn/init.h>

namespace gmaponet::rl {

namespace {

constexpr double kMasked = -1e9;  // finite, so that masked entries give exact zeros and no NaN

torch::Tensor eluOf(const torch::Tensor& x) {
  return torch::elu(x);
}

}  // namespace

GatLayerImpl::GatLayerImpl(int in_dim, int heads, int head_dim, const WindowSpec& window)
    : heads_(heads), head_dim_(head_dim) {
  w_ = register_module("w", torch::nn::Linear(torch::nn::LinearOptions(in_dim, heads * head_dim).bias(false)));
  residual_ =
      register_module("residual", torch::nn::Linear(torch::nn::LinearOptions(in_dim, heads * head_dim).bias(false)));
  const double bound = std::sqrt(6.0 / (head_dim + 1.0));
  a_src_ = register_parameter("a_src", torch::empty({heads, head_dim}).uniform_(-bound, bound));
  a_dst_ = register_parameter("a_dst", torch::empty({heads, head_dim}).uniform_(-bound, bound));
  const int n = window.nodeCount();
  std::vector<float> adj(window.adjacency().begin(), window.adjacency().end());
  adjacency_ = register_buffer("adjacency", torch::from_blob(adj.data(), {n, n}, torch::kFloat32).clone());
}

torch::Tensor GatLayerImpl::scores(const torch::Tensor& wh, const torch::Tensor& valid) {
  // wh [B, N, M, dh]; the score splits as a_srcᵀ H[i] + a_dstᵀ H[j] (eq 18 with a = [a_src; a_dst]).
  const torch::Tensor s_src = (wh * a_src_).sum(-1).transpose(1, 2);  // [B, M, N]
  const torch::Tensor s_dst = (wh * a_dst_).sum(-1).transpose(1, 2);
  const torch::Tensor e = torch::leaky_relu(s_src.unsqueeze(-1) + s_dst.unsqueeze(-2), 0.2);  // [B, M, N, N]
  // Edge j of node i exists when (i, j) is a grid edge or self-loop and cell j is inside the map.
  const torch::Tensor allowed = adjacency_.unsqueeze(0) * valid.unsqueeze(1);  // [B, N, N]
  return e + ((1.0 - allowed) * kMasked).unsqueeze(1);
}

torch::Tensor GatLayerImpl::attention(const torch::Tensor& x, const torch::Tensor& valid) {
  const auto b = x.size(0);
  const auto n = x.size(1);
  const torch::Tensor wh = w_(x).view({b, n, heads_, head_dim_});
  return torch::softmax(scores(wh, valid), -1) * valid.unsqueeze(1).unsqueeze(-1);
}

torch::Tensor GatLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
  const auto b = x.size(0);
  const auto n = x.size(1);
  const torch::Tensor wh = w_(x).view({b, n, heads_, head_dim_});
  const torch::Tensor alpha = torch::softmax(scores(wh, valid), -1);                     // [B, M, N, N]
  const torch::Tensor h = torch::matmul(alpha, wh.transpose(1, 2));                      // [B, M, N, dh]  (eq 21)
  const torch::Tensor z = eluOf(h).transpose(1, 2).reshape({b, n, heads_ * head_dim_});  // eq 22
  return (z + residual_(x)) * valid.unsqueeze(-1);
}

MhaLayerImpl::MhaLayerImpl(int d_model, int heads) : d_model_(d_model), heads_(heads) {
  qkv_ = register_module("qkv", torch::nn::Linear(d_model, 3 * d_model));
  out_ = register_module("out", torch::nn::Linear(d_model, d_model));
}

torch::Tensor MhaLayerImpl::attention(const torch::Tensor& x, const torch::Tensor& valid) {
  const auto b = x.size(0);
  const auto n = x.size(1);
  const int dk = d_model_ / heads_;
  const torch::Tensor qkv = qkv_(x).view({b, n, 3, heads_, dk}).permute({2, 0, 3, 1, 4});  // [3, B, h, N, dk]
  const torch::Tensor scores = torch::matmul(qkv[0], qkv[1].transpose(-1, -2)) / std::sqrt(static_cast<double>(dk));
  const torch::Tensor key_mask = ((1.0 - valid) * kMasked).unsqueeze(1).unsqueeze(1);  // [B, 1, 1, N]
  return torch::softmax(scores + key_mask, -1);
}

torch::Tensor MhaLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
  const auto b = x.size(0);
  const auto n = x.size(1);
  const int dk = d_model_ / heads_;
  const torch::Tensor qkv = qkv_(x).view({b, n, 3, heads_, dk}).permute({2, 0, 3, 1, 4});
  const torch::Tensor scores = torch::matmul(qkv[0], qkv[1].transpose(-1, -2)) / std::sqrt(static_cast<double>(dk));
  const torch::Tensor key_mask = ((1.0 - valid) * kMasked).unsqueeze(1).unsqueeze(1);
  const torch::Tensor context = torch::matmul(torch::softmax(scores + key_mask, -1), qkv[2]);  // [B, h, N, dk]
  const torch::Tensor z = out_(context.transpose(1, 2).reshape({b, n, d_model_}));
  return (x + z) * valid.unsqueeze(-1);
}

SelfAttentionLayerImpl::SelfAttentionLayerImpl(int d_model) : d_model_(d_model) {
  qkv_ = register_module("qkv", torch::nn::Linear(d_model, 3 * d_model));
  out_ = register_module("out", torch::nn::Linear(d_model, d_model));
}

torch::Tensor SelfAttentionLayerImpl::attention(const torch::Tensor& x, const torch::Tensor& valid) {
  const std::vector<torch::Tensor> qkv = qkv_(x).chunk(3, -1);
  const torch::Tensor scores =
      torch::matmul(qkv[0], qkv[1].transpose(-1, -2)) / std::sqrt(static_cast<double>(d_model_));  // [B, N, N]
  const torch::Tensor key_mask = ((1.0 - valid) * kMasked).unsqueeze(1);                           // [B, 1, N]
  return torch::softmax(scores + key_mask, -1);
}

torch::Tensor SelfAttentionLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
  const std::vector<torch::Tensor> qkv = qkv_(x).chunk(3, -1);
  const torch::Tensor scores =
      torch::matmul(qkv[0], qkv[1].transpose(-1, -2)) / std::sqrt(static_cast<double>(d_model_));
  const torch::Tensor key_mask = ((1.0 - valid) * kMasked).unsqueeze(1);
  const torch::Tensor context = torch::matmul(torch::softmax(scores + key_mask, -1), qkv[2]);  // [B, N, d]
  return (x + out_(context)) * valid.unsqueeze(-1);
}

InterAttentionLayerImpl::InterAttentionLayerImpl(int d_model, int query_node)
    : d_model_(d_model), query_node_(query_node) {
  q_ = register_module("q", torch::nn::Linear(d_model, d_model));
  kv_ = register_module("kv", torch::nn::Linear(d_model, 2 * d_model));
  out_ = register_module("out", torch::nn::Linear(d_model, d_model));
}

torch::Tensor InterAttentionLayerImpl::weights(const torch::Tensor& x, const torch::Tensor& valid) {
  const torch::Tensor q = q_(x.select(1, query_node_));  // [B, d]
  const torch::Tensor k = kv_(x).chunk(2, -1)[0];        // [B, N, d]
  const torch::Tensor scores = torch::matmul(k, q.unsqueeze(-1)).squeeze(-1) / std::sqrt(static_cast<double>(d_model_));
  return torch::softmax(scores + (1.0 - valid) * kMasked, -1);  // [B, N]
}

torch::Tensor InterAttentionLayerImpl::attention(const torch::Tensor& x, const torch::Tensor& valid) {
  return weights(x, valid);
}

torch::Tensor InterAttentionLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
  const torch::Tensor v = kv_(x).chunk(2, -1)[1];                                        // [B, N, d]
  const torch::Tensor summary = out_(torch::matmul(weights(x, valid).unsqueeze(1), v));  // [B, 1, d]
  return (x + summary) * valid.unsqueeze(-1);
}

namespace {

class MlpEncoderImpl : public EncoderImpl {
 public:
  explicit MlpEncoderImpl(const NetworkSettings& s) {
    out_dim_ = s.embedding;
    l1_ = register_module("l1", torch::nn::Linear(kNodeFeatures, s.embedding));
    l2_ = register_module("l2", torch::nn::Linear(s.embedding, s.embedding));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override {
    return eluOf(l2_(eluOf(l1_(nodes)))) * valid.unsqueeze(-1);
  }

 private:
  torch::nn::Linear l1_{nullptr};
  torch::nn::Linear l2_{nullptr};
};

class GatEncoderImpl : public EncoderImpl {
 public:
  GatEncoderImpl(const NetworkSettings& s, const WindowSpec& w) {
    out_dim_ = s.embedding;
    gat_ = register_module("gat", GatLayer(kNodeFeatures, s.heads, s.embedding / s.heads, w));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override { return gat_(nodes, valid); }

 private:
  GatLayer gat_{nullptr};
};

class MhaEncoderImpl : public EncoderImpl {
 public:
  explicit MhaEncoderImpl(const NetworkSettings& s) {
    out_dim_ = s.embedding;
    embed_ = register_module("embed", torch::nn::Linear(kNodeFeatures, s.embedding));
    mha_ = register_module("mha", MhaLayer(s.embedding, s.heads));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override {
    return mha_(eluOf(embed_(nodes)) * valid.unsqueeze(-1), valid);
  }

 private:
  torch::nn::Linear embed_{nullptr};
  MhaLayer mha_{nullptr};
};

class GatMhaEncoderImpl : public EncoderImpl {
 public:
  GatMhaEncoderImpl(const NetworkSettings& s, const WindowSpec& w) {
    out_dim_ = s.embedding;
    gat_ = register_module("gat", GatLayer(kNodeFeatures, s.heads, s.embedding / s.heads, w));
    mha_ = register_module("mha", MhaLayer(s.embedding, s.heads));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override {
    return mha_(gat_(nodes, valid), valid);
  }

 private:
  GatLayer gat_{nullptr};
  MhaLayer mha_{nullptr};
};

// The cells' features through a linear embedding and ELU, zero at invalid cells: the input of the
// single-head attention variants.
class NodeEmbedding {
 public:
  NodeEmbedding() = default;
  NodeEmbedding(torch::nn::Module& owner, int embedding)
      : embed_(owner.register_module("embed", torch::nn::Linear(kNodeFeatures, embedding))) {}
  torch::Tensor operator()(const torch::Tensor& nodes, const torch::Tensor& valid) {
    return eluOf(embed_->forward(nodes)) * valid.unsqueeze(-1);
  }

 private:
  torch::nn::Linear embed_{nullptr};
};

class SelfEncoderImpl : public EncoderImpl {
 public:
  explicit SelfEncoderImpl(const NetworkSettings& s) {
    out_dim_ = s.embedding;
    embed_ = NodeEmbedding(*this, s.embedding);
    attention_ = register_module("attention", SelfAttentionLayer(s.embedding));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override {
    return attention_(embed_(nodes, valid), valid);
  }

 private:
  NodeEmbedding embed_;
  SelfAttentionLayer attention_{nullptr};
};

class InterEncoderImpl : public EncoderImpl {
 public:
  InterEncoderImpl(const NetworkSettings& s, const WindowSpec& w) {
    out_dim_ = s.embedding;
    embed_ = NodeEmbedding(*this, s.embedding);
    attention_ = register_module("attention", InterAttentionLayer(s.embedding, w.centerNode()));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override {
    return attention_(embed_(nodes, valid), valid);
  }

 private:
  NodeEmbedding embed_;
  InterAttentionLayer attention_{nullptr};
};

// Self-attention after adding a learned vector per window slot (the slot, not the map position:
// the window is egocentric, so slot i is always the same offset from the agent).
class PosEncoderImpl : public EncoderImpl {
 public:
  PosEncoderImpl(const NetworkSettings& s, const WindowSpec& w) {
    out_dim_ = s.embedding;
    embed_ = NodeEmbedding(*this, s.embedding);
    position_ = register_parameter("position", torch::randn({w.nodeCount(), s.embedding}) * 0.1);
    attention_ = register_module("attention", SelfAttentionLayer(s.embedding));
  }
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) override {
    return attention_((embed_(nodes, valid) + position_) * valid.unsqueeze(-1), valid);
  }

 private:
  NodeEmbedding embed_;
  torch::Tensor position_;
  SelfAttentionLayer attention_{nullptr};
};

}  // namespace

std::shared_ptr<EncoderImpl> makeEncoder(const NetworkSettings& settings, const WindowSpec& window) {
  settings.validate();
  switch (settings.encoder) {
    case EncoderKind::Mlp:
      return std::make_shared<MlpEncoderImpl>(settings);
    case EncoderKind::Gat:
      return std::make_shared<GatEncoderImpl>(settings, window);
    case EncoderKind::Mha:
      return std::make_shared<MhaEncoderImpl>(settings);
    case EncoderKind::GatMha:
      return std::make_shared<GatMhaEncoderImpl>(settings, window);
    case EncoderKind::Self:
      return std::make_shared<SelfEncoderImpl>(settings);
    case EncoderKind::Inter:
      return std::make_shared<InterEncoderImpl>(settings, window);
    case EncoderKind::Pos:
      return std::make_shared<PosEncoderImpl>(settings, window);
  }
  throw std::invalid_argument("unknown encoder kind");
}

PolicyNetImpl::PolicyNetImpl(const NetworkSettings& s, const WindowSpec& window) : center_node_(window.centerNode()) {
  encoder_ = register_module("encoder", makeEncoder(s, window));
  const int d = encoder_->outputDim();
  // The first head layer acts on [centre; target; raw target features; global]; it is split into
  // one linear map per part so that the target part runs once per node instead of once per action.
  target_ = register_module("target", torch::nn::Linear(d, s.head_hidden));
  target_raw_ = register_module("target_raw",
                                torch::nn::Linear(torch::nn::LinearOptions(kNodeFeatures, s.head_hidden).bias(false)));
  center_ = register_module("center", torch::nn::Linear(torch::nn::LinearOptions(d, s.head_hidden).bias(false)));
  global_ = register_module("global_features",
                            torch::nn::Linear(torch::nn::LinearOptions(kGlobalFeatures, s.head_hidden).bias(false)));
  out_ = register_module("out", torch::nn::Linear(s.head_hidden, 1));
  {
    // A near-uniform initial policy: small output weights.
    torch::NoGradGuard no_grad;
    out_->weight.mul_(0.01);
    out_->bias.zero_();
  }
  std::vector<std::int64_t> nodes(window.actionNodes().begin(), window.actionNodes().end());
  action_nodes_ = register_buffer(
      "action_nodes", torch::from_blob(nodes.data(), {static_cast<std::int64_t>(nodes.size())}, torch::kInt64).clone());
}

torch::Tensor PolicyNetImpl::forward(const torch::Tensor& nodes, const torch::Tensor& valid,
                                     const torch::Tensor& global, const torch::Tensor& mask) {
  const torch::Tensor z = encoder_->forward(nodes, valid);                                       // [B, N, D]
  const torch::Tensor per_node = target_(z) + target_raw_(nodes);                                // [B, N, H]
  const torch::Tensor shared = center_(z.select(1, center_node_)) + global_(global);             // [B, H]
  const torch::Tensor h = eluOf(per_node.index_select(1, action_nodes_) + shared.unsqueeze(1));  // [B, A, H]
  return out_(h).squeeze(-1).masked_fill(mask.logical_not(), kMasked);
}

ValueNetImpl::ValueNetImpl(const NetworkSettings& s, const WindowSpec& window) : center_node_(window.centerNode()) {
  l1_ = register_module("l1", torch::nn::Linear(kNodeFeatures, s.embedding));
  l2_ = register_module("l2", torch::nn::Linear(s.embedding, s.embedding));
  h1_ = register_module("h1", torch::nn::Linear(2 * s.embedding + kGlobalFeatures, s.head_hidden));
  h2_ = register_module("h2", torch::nn::Linear(s.head_hidden, 1));
}

torch::Tensor ValueNetImpl::forward(const torch::Tensor& nodes, const torch::Tensor& valid,
                                    const torch::Tensor& global) {
  const torch::Tensor z = eluOf(l2_(eluOf(l1_(nodes)))) * valid.unsqueeze(-1);  // [B, N, D]
  const torch::Tensor pooled = z.sum(1) / valid.sum(1, true).clamp_min(1.0);
  const torch::Tensor h = eluOf(h1_(torch::cat({pooled, z.select(1, center_node_), global}, -1)));
  return h2_(h).squeeze(-1);
}

}  // namespace gmaponet::rl
