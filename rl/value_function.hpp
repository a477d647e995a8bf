#pragma once
/// @file The value function V_φ of the actor-critic methods (the paper's eqs 13–15): its network,
/// its Adam optimiser, its regression onto per-transition targets and its checkpoint entries.
/// Internal to rl/ (torch types).

#include <memory>
#include <random>

#include <torch/optim/adam.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "rl/networks.hpp"
#include "rl/rollout.hpp"

namespace gmaponet::rl {

class ValueFunction {
 public:
  /// A freshly initialised value network (torch's global generator decides the weights) and Adam
  /// with learning rate `lr` (γ of eq 15).
  ValueFunction(const NetworkSettings& network, const WindowSpec& window, double lr);

  /// V(s) of every observation of the batch [O], without gradients.
  torch::Tensor values(const Batch& batch);

  /// Regresses V onto `targets` [T] (one per transition): `epochs` passes of shuffled minibatches
  /// of `minibatch` transitions (order from `rng`), mean squared error (eq 14), one Adam step each
  /// (eq 15). Returns the mean minibatch loss.
  double fit(const Batch& batch, const torch::Tensor& targets, int epochs, int minibatch, std::mt19937_64& rng);

  /// The network under kValueKey and Adam's moments under kValueOptimKey.
  void save(torch::serialize::OutputArchive& archive) const;
  /// Throws std::runtime_error when an entry is missing.
  void load(torch::serialize::InputArchive& archive);

  const torch::nn::Module& module() const { return *net_; }

 private:
  ValueNet net_;
  std::unique_ptr<torch::optim::Adam> adam_;
};

}  // namespace gmaponet::rl
