#pragma once
/// @file PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms"): GRPO's GAE
/// advantages and clipped ratio, but no KL rollback and the value net regressed on λ-returns
/// instead of TD(0) targets. The class is in ppo.cpp.

#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;

struct PpoSettings {
  double discount = 0.95;
  double gae_lambda = 0.95;
  double clip = 0.2;
  PolicyStep policy_step = PolicyStep::Adam;
  double policy_lr = 1e-3;
  double value_lr = 1e-3;
  double norm_constant = 1e-8;  ///< C of the advantage normalisation and of eq 11
  int policy_epochs = 4;
  int value_epochs = 4;
  int minibatch = 256;
  double entropy_coef = 0.01;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    v("discount", s.discount);
    v("gae_lambda", s.gae_lambda);
    v("clip", s.clip);
    v("policy_step", s.policy_step);
    v("policy_lr", s.policy_lr);
    v("value_lr", s.value_lr);
    v("norm_constant", s.norm_constant);
    v("policy_epochs", s.policy_epochs);
    v("value_epochs", s.value_epochs);
    v("minibatch", s.minibatch);
    v("entropy_coef", s.entropy_coef);
  }
};

std::unique_ptr<Algorithm> makePpo(const PpoSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
