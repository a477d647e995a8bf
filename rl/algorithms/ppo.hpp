#pragma once
/// @file PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms"): GRPO's GAE
/// advantages and clipped ratio, but no KL rollback and the value net regressed on λ-returns
/// instead of TD(0) targets. The class is in ppo.cpp.

#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;

struct PpoSettings : ClippedPolicySettings {
  double discount = 0.95;
  double gae_lambda = 0.95;
  double value_lr = 1e-3;
  int value_epochs = 4;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    visitClippedPolicy(s, v);
    v("discount", s.discount);
    v("gae_lambda", s.gae_lambda);
    v("value_lr", s.value_lr);
    v("value_epochs", s.value_epochs);
  }
};

std::unique_ptr<Algorithm> makePpo(const PpoSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
