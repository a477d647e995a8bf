#pragma once
/// @file What the actor-critic methods (GRPO, PPO, A3C) share: a value network beside the policy,
/// one optimiser for the policy, both saved in the checkpoint in one place, and the clipped-ratio
/// update followed by the value fit that GRPO and PPO end with. TRPO keeps its own value network
/// (its policy step is a line search, not an optimiser); group GRPO and DQN have no value network.
/// Internal to rl/ (torch types).

#include "rl/algorithms/algorithm.hpp"
#include "rl/algorithms/common_settings.hpp"
#include "rl/policy_step.hpp"
#include "rl/value_function.hpp"

namespace gmaponet::rl {

struct BatchAdvantages;

/// The clipped update's settings from the fields GRPO, group GRPO and PPO share; the methods with
/// the eq 12 rollback or the k3 penalty add those themselves.
inline ClippedUpdateSettings clippedUpdateSettingsOf(const ClippedPolicySettings& s) {
  ClippedUpdateSettings u;
  u.clip = s.clip;
  u.epochs = s.policy_epochs;
  u.minibatch = s.minibatch;
  u.entropy_coef = s.entropy_coef;
  return u;
}

class ActorCritic : public Algorithm {
 public:
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;
  void appendParameterBytes(std::vector<TensorBytes>& out) const override;

 protected:
  /// The value network is built first (its initial weights draw from torch's generator), then
  /// the policy optimiser; checkpoints hold them in that order.
  ActorCritic(AlgorithmContext ctx, PolicyStep policy_step, double policy_lr, double value_lr, double norm_constant);

  /// Eqs 8–12 on the policy with `advantages.advantages`, then the value network regressed on
  /// `advantages.targets` (eqs 14–15); value_loss is the fit's MSE.
  UpdateStats clippedUpdateThenFit(const Batch& batch, const BatchAdvantages& advantages,
                                   const ClippedUpdateSettings& update, int value_epochs, int minibatch);

  AlgorithmContext ctx_;
  ValueFunction value_;
  PolicyOptimizer step_;
};

}  // namespace gmaponet::rl
