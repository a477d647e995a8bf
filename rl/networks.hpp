#pragma once
/// @file The encoders (MLP, GAT, MHA, GAT+MHA and the paper's Self, Inter, Pos attention variants),
/// the policy head and the value network. Internal to rl/: torch types do not leave this folder.

#include <memory>

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/types.h>

#include "rl/observation.hpp"
#include "rl/policy_config.hpp"

namespace gmaponet::rl {

/// Every encoder: window nodes [B, N, F] and their validity [B, N] (1 inside the map) to node
/// embeddings [B, N, D], zero at invalid nodes. Invalid (outside) nodes take part in no attention.
class EncoderImpl : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid) = 0;
  int outputDim() const { return out_dim_; }

 protected:
  int out_dim_ = 0;
};

/// One graph-attention layer over the window graph (eqs 16–23). Per head m: H_m = H_0 W_m (eq 17),
/// e_ij = LeakyReLU(a_mᵀ [H_m[i]; H_m[j]]) (eqs 18–19), α_ij = softmax over j ∈ N(i) (eq 20), where
/// N(i) is the grid adjacency with a self-loop and excludes invalid cells, h_i = Σ_j α_ij H_m[j]
/// (eq 21), and the heads' ELU(h_i) are concatenated (eqs 22–23). A linear residual of the input is
/// added to the concatenation (our addition, as in common GAT implementations): attention over a
/// cell's neighbours otherwise blurs the cell's own features, which the policy head reads.
class GatLayerImpl : public torch::nn::Module {
 public:
  GatLayerImpl(int in_dim, int heads, int head_dim, const WindowSpec& window);
  /// [B, N, in] -> [B, N, heads · head_dim]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);
  /// The attention weights α [B, heads, N (i), N (j)]; rows of invalid nodes are zero.
  torch::Tensor attention(const torch::Tensor& x, const torch::Tensor& valid);

 private:
  torch::Tensor scores(const torch::Tensor& wh, const torch::Tensor& valid);
  int heads_;
  int head_dim_;
  torch::nn::Linear w_{nullptr};
  torch::nn::Linear residual_{nullptr};
  torch::Tensor a_src_;
  torch::Tensor a_dst_;
  torch::Tensor adjacency_;  ///< [N, N] float, 1 on grid edges and self-loops
};
TORCH_MODULE(GatLayer);

/// Multi-head scaled dot-product attention over all valid window cells (eqs 26–30): Q, K, V = X W_Q,
/// X W_K, X W_V (eq 27), softmax(Q Kᵀ / sqrt(d_model / h)) V per head (eq 28), heads concatenated
/// (eq 29) and projected by W_O (eq 30). Added to the input (a residual connection, our addition, so
/// that a cell's own features survive the global mixing).
class MhaLayerImpl : public torch::nn::Module {
 public:
  MhaLayerImpl(int d_model, int heads);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);
  /// The attention weights [B, heads, N, N].
  torch::Tensor attention(const torch::Tensor& x, const torch::Tensor& valid);

 private:
  int d_model_;
  int heads_;
  torch::nn::Linear qkv_{nullptr};
  torch::nn::Linear out_{nullptr};
};
TORCH_MODULE(MhaLayer);

/// Single-head scaled dot-product self-attention over the valid window cells, the "Self" variant
/// of the paper's Experiments 1–2. The paper names Self, Inter and Pos without defining them; this
/// is our reading: q, k, v = x W_q, x W_k, x W_v, out = x + softmax(q kᵀ / sqrt(d) + mask) v W_o,
/// with invalid cells masked out as keys and zeroed as outputs. No positional information beyond
/// the node features (which carry each cell's offset from the agent). Also the core of "Pos".
class SelfAttentionLayerImpl : public torch::nn::Module {
 public:
  explicit SelfAttentionLayerImpl(int d_model);
  /// [B, N, d] -> [B, N, d]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);
  /// The attention weights [B, N (query), N (key)]; columns of invalid cells are zero.
  torch::Tensor attention(const torch::Tensor& x, const torch::Tensor& valid);

 private:
  int d_model_;
  torch::nn::Linear qkv_{nullptr};
  torch::nn::Linear out_{nullptr};
};
TORCH_MODULE(SelfAttentionLayer);

/// Inter-node (cross) attention, our reading of the paper's "Inter" variant: the agent's (centre)
/// node is the only query, every valid window cell a key and value; the single-head result
/// softmax(q_c kᵀ / sqrt(d) + mask) v W_o is a summary of the window, added to every valid node's
/// embedding, so that the policy head (which reads the centre and the target nodes) sees it.
class InterAttentionLayerImpl : public torch::nn::Module {
 public:
  InterAttentionLayerImpl(int d_model, int query_node);
  /// [B, N, d] -> [B, N, d]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);
  /// The centre node's attention weights over the cells [B, N]; zero at invalid cells.
  torch::Tensor attention(const torch::Tensor& x, const torch::Tensor& valid);

 private:
  torch::Tensor weights(const torch::Tensor& x, const torch::Tensor& valid);
  int d_model_;
  int query_node_;
  torch::nn::Linear q_{nullptr};
  torch::nn::Linear kv_{nullptr};
  torch::nn::Linear out_{nullptr};
};
TORCH_MODULE(InterAttentionLayer);

/// Builds the encoder of a kind.
std::shared_ptr<EncoderImpl> makeEncoder(const NetworkSettings& settings, const WindowSpec& window);

/// Encoder + policy head. The logit of action a is read from the centre node, the node the action
/// moves to (its embedding and raw features) and the global features, with weights shared by all
/// actions, so that what is learnt about one direction holds for every direction. Masked actions
/// get a logit of −1e9.
class PolicyNetImpl : public torch::nn::Module {
 public:
  PolicyNetImpl(const NetworkSettings& settings, const WindowSpec& window);
  /// nodes [B, N, F], valid [B, N], global [B, G], mask [B, A] (bool) -> logits [B, A]
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid, const torch::Tensor& global,
                        const torch::Tensor& mask);
  EncoderImpl& encoder() { return *encoder_; }

 private:
  std::shared_ptr<EncoderImpl> encoder_;
  torch::nn::Linear target_{nullptr};
  torch::nn::Linear target_raw_{nullptr};
  torch::nn::Linear center_{nullptr};
  torch::nn::Linear global_{nullptr};
  torch::nn::Linear out_{nullptr};
  torch::Tensor action_nodes_;
  int center_node_;
};
TORCH_MODULE(PolicyNet);

/// The value network V_φ (eqs 13–15): a node-wise MLP, mean-pooled over valid cells, with the centre
/// node and the global features, to one value. Separate from the policy, as in Algorithm 1.
class ValueNetImpl : public torch::nn::Module {
 public:
  ValueNetImpl(const NetworkSettings& settings, const WindowSpec& window);
  /// -> [B]
  torch::Tensor forward(const torch::Tensor& nodes, const torch::Tensor& valid, const torch::Tensor& global);

 private:
  torch::nn::Linear l1_{nullptr};
  torch::nn::Linear l2_{nullptr};
  torch::nn::Linear h1_{nullptr};
  torch::nn::Linear h2_{nullptr};
  int center_node_;
};
TORCH_MODULE(ValueNet);

}  // namespace gmaponet::rl
