#pragma once
/// @file The training methods, and the paper's algorithm names as presets of a method and an
/// encoder (which are otherwise independent choices). No torch types.

#include <memory>
#include <string>
#include <vector>

#include "rl/policy_config.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;
struct TrainerSettings;

/// How a policy is trained (one class each in rl/algorithms/).
enum class Method {
  Grpo,       ///< the paper's GRPO, Algorithm 1 (grpo.hpp)
  GroupGrpo,  ///< canonical GRPO (Shao et al. 2024): group-normalised returns, k3 KL (group_grpo.hpp)
  Ppo,        ///< PPO (Schulman et al. 2017) (ppo.hpp)
  Trpo,       ///< TRPO (Schulman et al. 2015) (trpo.hpp)
  A3c,        ///< A3C's loss (Mnih et al. 2016), synchronous updates (a3c.hpp)
  Dqn,        ///< DQN (Mnih et al. 2015) (dqn.hpp)
};

/// "grpo", "group_grpo", "ppo", "trpo", "a3c", "dqn".
std::string toString(Method method);
/// Throws std::invalid_argument listing the names for an unknown one.
Method parseMethod(const std::string& text);

/// A named algorithm of the paper (Section 4): GRPO with one encoder each (Experiments 1–3) and
/// the RL baselines of Experiment 4, which use the MLP encoder so that they see the same
/// observation as the plain GRPO.
struct Preset {
  std::string name;  ///< "gmaponet", "grpo", "gat_grpo", "mha_grpo", "self_grpo", ..., "dqn"
  Method method = Method::Grpo;
  EncoderKind encoder = EncoderKind::Mlp;
};
/// gmaponet, grpo, gat_grpo, mha_grpo, self_grpo, inter_grpo, pos_grpo, ppo, trpo, a3c, dqn.
const std::vector<Preset>& presets();
/// Throws std::invalid_argument listing the names for an unknown one.
const Preset& preset(const std::string& name);

/// The name of a method and encoder: the preset's when one has them (group GRPO takes the name of
/// the GRPO preset with its encoder, as `--algo gmaponet --grpo group` always has), otherwise
/// "<method>_<encoder>", e.g. "ppo_gat_mha".
std::string algorithmName(Method method, EncoderKind encoder);

/// The method of `settings` as a trainable object over `context`.
std::unique_ptr<Algorithm> makeAlgorithm(const TrainerSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
