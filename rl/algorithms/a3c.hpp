#pragma once
/// @file A3C (Mnih et al. 2016, "Asynchronous Methods for Deep Reinforcement Learning"): its loss,
/// −log π(a|s) (R⁽ⁿ⁾ − V(s)) − β H(π(·|s)) with n-step returns R⁽ⁿ⁾ bootstrapped from the value
/// net, but synchronous (A2C-style) updates: the lockstep episodes of an update are cut into
/// shuffled minibatches, one policy step each and one pass, so training stays deterministic. The
/// class is in a3c.cpp.

#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;

struct A3cSettings {
  double discount = 0.95;
  PolicyStep policy_step = PolicyStep::Adam;
  double policy_lr = 1e-3;
  double norm_constant = 1e-8;  ///< C of eq 11
  double value_lr = 1e-3;
  double entropy_coef = 0.01;  ///< β
  int n_steps = 5;             ///< n of the n-step returns (A3C's t_max)
  int minibatch = 64;          ///< transitions per gradient step (policy and value)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    v("discount", s.discount);
    v("policy_step", s.policy_step);
    v("policy_lr", s.policy_lr);
    v("norm_constant", s.norm_constant);
    v("value_lr", s.value_lr);
    v("entropy_coef", s.entropy_coef);
    v("n_steps", s.n_steps);
    v("minibatch", s.minibatch);
  }
};

std::unique_ptr<Algorithm> makeA3c(const A3cSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
