#pragma once
/// @file DQN (Mnih et al. 2015, "Human-level control through deep reinforcement learning"). The
/// Q-network is the policy network (its per-action outputs, masked actions at −1e9, are Q(s, ·)),
/// so the greedy policy is argmax Q over unmasked actions. Experience replay, a target network
/// copied every target_sync gradient steps, ε-greedy exploration with linear decay, Huber loss
/// (δ = 1), Adam. With double_dqn the target is r + γ Q_target(s′, argmax_a Q(s′, a)) (van Hasselt
/// et al. 2016), else r + γ max_a Q_target(s′, a). The class is in dqn.cpp.

#include <cstdint>
#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;
struct PolicyModel;

struct DqnSettings {
  double discount = 0.95;
  double policy_lr = 1e-3;           ///< Adam's step size on the Q-network
  int replay_capacity = 20000;       ///< transitions kept
  int batch = 64;                    ///< transitions per gradient step
  int warmup = 500;                  ///< transitions stored before the first gradient step
  int steps_per_update = 4;          ///< environment steps per gradient step
  int target_sync = 250;             ///< gradient steps between copies into the target network
  double epsilon_start = 1.0;        ///< ε at episode 0
  double epsilon_end = 0.05;         ///< ε after the decay
  int epsilon_decay_episodes = 500;  ///< episodes of linear decay
  double max_grad_norm = 10.0;       ///< gradient-norm clip of each step
  bool double_dqn = true;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    v("discount", s.discount);
    v("policy_lr", s.policy_lr);
    v("replay_capacity", s.replay_capacity);
    v("batch", s.batch);
    v("warmup", s.warmup);
    v("steps_per_update", s.steps_per_update);
    v("target_sync", s.target_sync);
    v("epsilon_start", s.epsilon_start);
    v("epsilon_end", s.epsilon_end);
    v("epsilon_decay_episodes", s.epsilon_decay_episodes);
    v("max_grad_norm", s.max_grad_norm);
    v("double_dqn", s.double_dqn);
  }
};

std::unique_ptr<Algorithm> makeDqn(const DqnSettings& settings, const AlgorithmContext& context);

/// The target network of a DQN algorithm (null for any other).
std::shared_ptr<PolicyModel> dqnTarget(const Algorithm& algorithm);
/// Gradient steps a DQN algorithm has taken (0 for any other).
std::uint64_t dqnGradientSteps(const Algorithm& algorithm);

}  // namespace gmaponet::rl
