#pragma once
/// @file The architecture of a policy and the algorithm names of the paper, without torch types.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/grid_moves.hpp"
#include "rl/environment.hpp"

namespace gmaponet::rl {

/// Node encoder in front of the policy head. Every kind maps window nodes [B, N, F] to embeddings
/// [B, N, D]; the paper's other attention variants (Self, Inter, Pos) fit the same interface.
enum class EncoderKind {
  Mlp,     ///< node-wise MLP, no attention: the plain GRPO of the ablation
  Gat,     ///< graph attention over the window graph (eqs 16–23)
  Mha,     ///< multi-head scaled dot-product attention over the window cells (eqs 26–30)
  GatMha,  ///< G-MAPONet: GAT for local perception, then MHA for global reasoning
};

std::string toString(EncoderKind kind);
/// Parses "mlp", "gat", "mha", "gat_mha"; throws std::invalid_argument otherwise.
EncoderKind parseEncoderKind(const std::string& text);

/// The paper's algorithms (Section 4): GRPO with one encoder each, and the PPO baseline.
struct AlgoInfo {
  std::string name;  ///< "gmaponet", "grpo", "gat_grpo", "mha_grpo", "ppo"
  EncoderKind encoder;
  /// PPO (Schulman et al. 2017) instead of GRPO: the same GAE and clipped ratio, but no KL rollback
  /// and the value net regressed on λ-returns instead of TD(0) targets.
  bool ppo = false;
};
const std::vector<AlgoInfo>& algorithms();
/// Throws std::invalid_argument listing the names for an unknown one.
const AlgoInfo& algorithm(const std::string& name);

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
  std::string algo = "gmaponet";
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
