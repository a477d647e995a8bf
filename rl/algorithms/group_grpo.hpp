#pragma once
/// @file Canonical GRPO (Shao et al. 2024, DeepSeekMath): a group of rollouts from the same start,
/// each step's advantage the group-normalised return of its rollout, no value network, and a k3
/// KL penalty towards the rollout policy; the paper's clipped ratio, eq 11 or Adam steps and
/// eq 12 rollback as in grpo.hpp. Returns are undiscounted (γ = 1). The class is in group_grpo.cpp.

#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;

struct GroupGrpoSettings {
  double clip = 0.2;  ///< ratio clip
  PolicyStep policy_step = PolicyStep::Adam;
  double policy_lr = 1e-3;
  double norm_constant = 1e-8;  ///< C of the group normalisation and of eq 11
  double kl_threshold = 0.05;   ///< δ of the eq 12 rollback; 0 disables it
  double rollback = 0.5;        ///< η of eq 12
  int policy_epochs = 4;
  int minibatch = 256;
  double entropy_coef = 0.01;
  int group_size = 8;     ///< rollouts per start; the trainer's episodes per update must be >= it
  double kl_coef = 0.04;  ///< β of the k3 KL penalty

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    v("clip", s.clip);
    v("policy_step", s.policy_step);
    v("policy_lr", s.policy_lr);
    v("norm_constant", s.norm_constant);
    v("kl_threshold", s.kl_threshold);
    v("rollback", s.rollback);
    v("policy_epochs", s.policy_epochs);
    v("minibatch", s.minibatch);
    v("entropy_coef", s.entropy_coef);
    v("group_size", s.group_size);
    v("kl_coef", s.kl_coef);
  }
};

std::unique_ptr<Algorithm> makeGroupGrpo(const GroupGrpoSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
