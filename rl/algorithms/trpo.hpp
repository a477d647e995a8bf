#pragma once
/// @file TRPO (Schulman et al. 2015, "Trust Region Policy Optimization"). The step maximises the
/// surrogate mean(π_θ(a|s) / π_old(a|s) · Â) subject to mean KL(π_old ‖ π_θ) ≤ δ: direction
/// x = F⁻¹ g by conjugate gradient on Fisher-vector products (the KL's Hessian-vector products,
/// by double backpropagation), scaled to sqrt(2δ / xᵀFx), then shrunk until the KL bound holds and
/// the surrogate improves. Advantages are normalised GAE from the value net, which is regressed on
/// λ-returns with Adam. The class is in trpo.cpp.

#include <memory>

#include "rl/algorithms/common_settings.hpp"

namespace gmaponet::rl {

class Algorithm;
struct AlgorithmContext;

struct TrpoSettings {
  double discount = 0.95;
  double gae_lambda = 0.95;
  double norm_constant = 1e-8;  ///< C of the advantage normalisation
  double value_lr = 1e-3;
  int value_epochs = 4;
  int minibatch = 256;           ///< transitions per value step
  double max_kl = 0.01;          ///< δ
  int cg_iterations = 10;        ///< conjugate-gradient iterations
  double damping = 0.1;          ///< F + damping · I, for a well-conditioned system
  int backtracks = 10;           ///< line-search steps before the update is abandoned
  double backtrack_ratio = 0.5;  ///< step fraction multiplier per line-search step

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Every field once, as v("name", s.name) (JSON: settingsToJson, settingsFromJson).
  template <class Self, class Visit>
  static void visit(Self& s, Visit&& v) {
    v("discount", s.discount);
    v("gae_lambda", s.gae_lambda);
    v("norm_constant", s.norm_constant);
    v("value_lr", s.value_lr);
    v("value_epochs", s.value_epochs);
    v("minibatch", s.minibatch);
    v("max_kl", s.max_kl);
    v("cg_iterations", s.cg_iterations);
    v("damping", s.damping);
    v("backtracks", s.backtracks);
    v("backtrack_ratio", s.backtrack_ratio);
  }
};

std::unique_ptr<Algorithm> makeTrpo(const TrpoSettings& settings, const AlgorithmContext& context);

}  // namespace gmaponet::rl
