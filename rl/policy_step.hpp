#pragma once
/// @file How the policy parameters move after a loss: the paper's normalised gradient step (eq 11)
/// or Adam, optionally with a gradient-norm clip. Internal to rl/ (torch types).

#include <memory>

#include <torch/optim/adam.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "rl/algorithms/common_settings.hpp"
#include "rl/networks.hpp"

namespace gmaponet::rl {

/// One policy optimiser over a network's parameters.
class PolicyOptimizer {
 public:
  /// `norm_constant` is eq 11's C (unused by Adam); `max_grad_norm` > 0 clips the gradient's norm
  /// before each Adam step (0: no clip; the normalised step has unit gradient norm anyway).
  PolicyOptimizer(PolicyNet net, PolicyStep kind, double lr, double norm_constant, double max_grad_norm = 0.0);

  /// Back-propagates `loss` (to be minimised, i.e. −J) and moves the parameters once.
  void step(const torch::Tensor& loss);

  /// Adam's moments under kPolicyOptimKey (the normalised step has no state).
  void save(torch::serialize::OutputArchive& archive) const;
  /// Throws std::runtime_error when an Adam state is missing.
  void load(torch::serialize::InputArchive& archive);

 private:
  PolicyNet net_;
  PolicyStep kind_;
  double lr_;
  double norm_constant_;
  double max_grad_norm_;
  std::unique_ptr<torch::optim::Adam> adam_;
};

}  // namespace gmaponet::rl
