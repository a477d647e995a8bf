#pragma once
/// @file The paper's GRPO (Algorithm 1, eqs 5–15): GAE advantages from a value network (eqs 5–6),
/// normalised over the batch (eq 7), clipped ratio (eqs 8–9), eq 11 or Adam steps, rollback
/// θ ← θ − η (θ − θ_old) when KL(π_old ‖ π_new) > δ (eq 12), value net on TD(0) targets
/// (eqs 13–15). The class is in grpo.cpp.

#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;

/// Paper defaults (Sections 3.2.3, 4.1): lr 1e-3 (policy and value), discount 0.95, clip 0.2.
struct GrpoSettings : ClippedPolicySettings {
  double discount = 0.95;      ///< ε of eqs 5 and 13
  double gae_lambda = 0.95;    ///< l of eq 6
  double value_lr = 1e-3;      ///< γ of eq 15 (Adam's step size)
  double kl_threshold = 0.05;  ///< δ of eq 12; 0 disables the rollback
  double rollback = 0.5;       ///< η of eq 12: θ ← θ − η (θ − θ_old)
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
    v("kl_threshold", s.kl_threshold);
    v("rollback", s.rollback);
    v("value_epochs", s.value_epochs);
  }
};

std::unique_ptr<Algorithm> makeGrpo(const GrpoSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
