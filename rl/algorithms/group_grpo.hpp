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

struct GroupGrpoSettings : ClippedPolicySettings {
  double kl_threshold = 0.05;  ///< δ of the eq 12 rollback; 0 disables it
  double rollback = 0.5;       ///< η of eq 12
  int group_size = 8;          ///< rollouts per start; the trainer's episodes per update must be >= it
  double kl_coef = 0.04;       ///< β of the k3 KL penalty

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    visitClippedPolicy(s, v);
    v("kl_threshold", s.kl_threshold);
    v("rollback", s.rollback);
    v("group_size", s.group_size);
    v("kl_coef", s.kl_coef);
  }
};

std::unique_ptr<Algorithm> makeGroupGrpo(const GroupGrpoSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
