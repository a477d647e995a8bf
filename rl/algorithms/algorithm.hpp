#pragma once
/// @file The interface every training method implements (Stable-Baselines3's shape: one shared
/// collect -> update loop in rl::Trainer, one class per method that overrides only what differs).
/// Internal to rl/ (torch types).

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "rl/clipped_update.hpp"
#include "rl/rollout.hpp"

namespace gmaponet::rl {

struct PolicyModel;
struct TensorBytes;

/// What a method trains with, owned by the trainer.
struct AlgorithmContext {
  std::shared_ptr<PolicyModel> model;  ///< the policy network it trains
  std::mt19937_64* rng = nullptr;      ///< the trainer's generator: minibatch order, replay draws
  /// Re-runs training episode `map_index` with recorded actions (RolloutCollector::reenact).
  std::function<EpisodeData(std::uint64_t map_index, const std::vector<std::int64_t>& actions)> reenact;
};

/// One training method. The trainer collects a batch of episodes with the method's action rule on
/// the maps it asks for, hands them to update(), and checkpoints the method's own state with
/// save() (the policy network and the trainer's state are saved by the trainer).
class Algorithm {
 public:
  virtual ~Algorithm() = default;

  /// The discount γ of the returns it optimises; the environment's shaping uses the same γ, or the
  /// potentials would not telescope in the return.
  virtual double discount() const = 0;
  /// Episode i of a batch runs on the map of batch slot mapSlot(i) (i itself, except for methods
  /// that run groups from one start).
  virtual int mapSlot(int i) const { return i; }
  /// How actions are picked in a batch whose first episode is number `episodes_done` (0-based).
  virtual ActionRule actionRule(int episodes_done) const;
  /// Learns from a batch of episodes (recorded with Recording::Training).
  virtual UpdateStats update(std::vector<EpisodeData>& episodes) = 0;

  /// Writes its own checkpoint entries (optimisers, value or target network, replay, counters).
  virtual void save(torch::serialize::OutputArchive& archive) const = 0;
  /// Reads them back; throws std::runtime_error naming what is missing.
  virtual void load(torch::serialize::InputArchive& archive) = 0;
  /// Appends the bytes of the networks it trains besides the policy (value, target).
  virtual void appendParameterBytes(std::vector<TensorBytes>& out) const;
};

/// The bytes of a module's parameters, named prefix + parameter name (Trainer::parameterBytes).
void appendModuleBytes(const std::string& prefix, const torch::nn::Module& module, std::vector<TensorBytes>& out);

}  // namespace gmaponet::rl
