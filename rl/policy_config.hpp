#pragma once
/// @file The architecture of a policy and what it was trained under, without torch types.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/grid_moves.hpp"
#include "rl/environment.hpp"

namespace gmaponet::rl {

/// Node encoder in front of the policy head. Every kind maps window nodes [B, N, F] to embeddings
/// [B, N, D]. The paper compares Self, Inter, Pos, Gat, Mha and Gat_Mha (Experiments 1–2) but
/// defines only the last three; Self, Inter and Pos are our reading (rl/networks.hpp).
enum class EncoderKind {
  Mlp,     ///< node-wise MLP, no attention: the plain GRPO of the ablation
  Gat,     ///< graph attention over the window graph (eqs 16–23)
  Mha,     ///< multi-head scaled dot-product attention over the window cells (eqs 26–30)
  GatMha,  ///< G-MAPONet: GAT for local perception, then MHA for global reasoning
  Self,    ///< single-head self-attention over the window cells
  Inter,   ///< the agent's node attending to all cells, the summary added to every node
  Pos,     ///< single-head self-attention after a learned embedding of each window slot
};

std::string toString(EncoderKind kind);
/// Parses "mlp", "gat", "mha", "gat_mha", "self", "inter", "pos"; throws std::invalid_argument
/// otherwise.
EncoderKind parseEncoderKind(const std::string& text);

/// Network sizes (paper defaults: embedding 64, 4 heads, Sections 3.2.3 and 4.1).
struct NetworkSettings {
  EncoderKind encoder = EncoderKind::GatMha;
  int embedding = 64;    ///< d_model of MHA and the width of every node embedding
  int heads = 4;         ///< GAT heads (M_gat) and MHA heads (h); embedding must divide by it
  int head_hidden = 64;  ///< hidden width of the policy and value heads

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Everything needed to rebuild a policy for inference: the network, the observation and the
/// environment rules it was trained under.
struct PolicyConfig {
  std::string algo = "gmaponet";  ///< the algorithm's name (rl/algorithms/registry.hpp), a label
  NetworkSettings network;
  EnvSettings env;
  core::Connectivity connectivity = core::Connectivity::TwentySix;

  nlohmann::json toJson() const;
  /// Throws std::invalid_argument naming the field.
  static PolicyConfig fromJson(const nlohmann::json& j);
};

nlohmann::json toJson(const EnvSettings& env);
EnvSettings envSettingsFromJson(const nlohmann::json& j);

}  // namespace gmaponet::rl
