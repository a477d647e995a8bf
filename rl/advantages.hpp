#pragma once
/// @file Returns and advantages of the training methods, as pure functions of one episode (or one
/// batch of episode returns). Sums are taken in double from the recorded float rewards and values.

#include <cstdint>
#include <vector>

#include <torch/types.h>

#include "rl/rollout.hpp"

namespace gmaponet::rl {

/// One episode as the estimators see it: rewards r_0 … r_{T−1} and values V(s_0) … V(s_T) of its
/// T + 1 observations. `terminal`: s_T ended the episode on the goal or a collision, so it has no
/// value (V(s_T) counts as 0); otherwise (the step limit) the returns bootstrap from V(s_T).
struct Trajectory {
  const float* rewards = nullptr;  ///< T entries
  const float* values = nullptr;   ///< T + 1 entries
  int steps = 0;                   ///< T ≥ 1
  bool terminal = false;
};

/// Generalised advantage estimation (Schulman et al. 2016), the paper's eqs 5–6:
///   δ_t = r_t + γ V(s_{t+1}) − V(s_t)          (eq 5; V(s_T) = 0 when terminal)
///   A_t = δ_t + γ λ A_{t+1},  A_T = 0          (eq 6)
/// T entries.
std::vector<double> gaeAdvantages(const Trajectory& episode, double discount, double lambda);

/// TD(0) targets of the value net, the paper's eq 13: y_t = r_t + γ V(s_{t+1}) (V(s_T) = 0 when
/// terminal). T entries.
std::vector<double> tdTargets(const Trajectory& episode, double discount);

/// λ-returns (PPO's and TRPO's value targets): G^λ_t = A_t + V(s_t), from gaeAdvantages(). T entries.
std::vector<double> lambdaReturns(const Trajectory& episode, const std::vector<double>& advantages);

/// n-step returns (A3C, Mnih et al. 2016): R_t = Σ_{j=t}^{e−1} γ^{j−t} r_j + γ^{e−t} V(s_e) with
/// e = min(t + n, T), the bootstrap dropped when e = T and the episode is terminal. T entries.
std::vector<double> nStepReturns(const Trajectory& episode, double discount, int n);

/// The paper's eq 7 over a whole batch of advantages [N]: (A − mean A) / (std A + C), with the
/// sample standard deviation (0 for a single entry).
torch::Tensor normalizedAdvantages(const torch::Tensor& advantages, double norm_constant);

/// Canonical GRPO's advantage of each rollout (Shao et al. 2024): consecutive groups of
/// `group_size` returns (the last group may be smaller), each return normalised within its group,
/// (R − mean) / (sd + C) with the sample standard deviation (0 for a group of one). One entry per
/// return.
std::vector<double> groupNormalizedReturns(const std::vector<double>& returns, int group_size, double norm_constant);

/// The value targets GAE hands the value net.
enum class ValueTargets {
  TdZero,        ///< tdTargets(): the paper's GRPO (eq 13)
  LambdaReturn,  ///< lambdaReturns(): PPO, TRPO
};

struct BatchAdvantages {
  torch::Tensor advantages;  ///< [T], normalised over the batch (eq 7)
  torch::Tensor targets;     ///< [T]
};

/// GAE over every episode of a batch, from V of its observations `values` [O] (contiguous
/// float), then eq 7 over all its transitions, and the value targets.
BatchAdvantages gaeOverBatch(const std::vector<EpisodeData>& episodes, const Batch& batch, const torch::Tensor& values,
                             double discount, double lambda, double norm_constant, ValueTargets targets);

/// Episode `e` of a batch with the batch's observation values [O].
Trajectory trajectoryOf(const std::vector<EpisodeData>& episodes, const Batch& batch, const float* values,
                        std::size_t e);

}  // namespace gmaponet::rl
