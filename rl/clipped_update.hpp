#pragma once
/// @file The clipped-ratio policy update shared by GRPO (both variants) and PPO: the paper's
/// eqs 8–9 (ratio, clipped surrogate), eq 11 or Adam steps, eq 12 (KL rollback), and the k3 KL
/// penalty of canonical GRPO. Internal to rl/ (torch types).

#include <random>

#include <torch/types.h>

#include "rl/networks.hpp"
#include "rl/policy_step.hpp"
#include "rl/rollout.hpp"

namespace gmaponet::rl {

/// Loss statistics of one update, as written to episodes.csv (each algorithm documents what it
/// puts in them).
struct UpdateStats {
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double kl = 0.0;
  bool rollback = false;
};

struct ClippedUpdateSettings {
  double clip = 0.2;          ///< ε of eqs 8–9: the ratio is clipped to [1 − ε, 1 + ε]
  int epochs = 4;             ///< passes over the batch
  int minibatch = 256;        ///< transitions per step
  double kl_threshold = 0.0;  ///< δ of eq 12; 0: no rollback
  double rollback = 0.5;      ///< η of eq 12: θ ← θ − η (θ − θ_old)
  double entropy_coef = 0.0;  ///< entropy bonus
  double k3_coef = 0.0;       ///< β of the k3 KL penalty towards the rollout policy; 0: none
};

/// Mean over rows of KL(π_old ‖ π_new) from log-probability rows [M, A].
torch::Tensor meanKl(const torch::Tensor& old_log_probs, const torch::Tensor& new_log_probs);

/// k3 estimator (Schulman 2020, "Approximating KL divergence") of KL(π_θ ‖ π_ref) per sample from
/// log r_θ = log π_θ(a|s) − log π_ref(a|s): 1/r − log(1/r) − 1 = exp(−log r) + log r − 1 ≥ 0.
torch::Tensor k3Estimate(const torch::Tensor& log_ratio);

/// Epochs of shuffled minibatches (order from `rng`) maximising the clipped surrogate
/// min(r Â, clip(r, 1 − ε, 1 + ε) Â) with r = π_θ(a|s) / π_old(a|s) (eqs 8–9), minus β·k3 and plus
/// the entropy bonus, one optimiser step each. After every step the KL(π_old ‖ π_θ) is measured
/// on the next minibatch's forward pass (fresh states, no extra pass) and after the last step on
/// that step's own minibatch; above δ the parameters roll back, θ ← θ − η (θ − θ_old), and the
/// update ends (eq 12). Returns the mean minibatch loss, the last KL measured and the rollback.
UpdateStats clippedRatioUpdate(PolicyNet& net, PolicyOptimizer& optimizer, const Batch& batch,
                               const torch::Tensor& advantages, const ClippedUpdateSettings& settings,
                               std::mt19937_64& rng);

}  // namespace gmaponet::rl
