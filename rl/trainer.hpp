#pragma once
/// @file Training of a G-MAPONet (or ablation, or baseline) policy: one loop that collects batches
/// of episodes (rl/rollout.hpp) and hands them to the chosen method (rl/algorithms/), and the
/// run's checkpoints. No torch types here.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rl/algorithms/a3c.hpp"
#include "rl/algorithms/dqn.hpp"
#include "rl/algorithms/group_grpo.hpp"
#include "rl/algorithms/grpo.hpp"
#include "rl/algorithms/ppo.hpp"
#include "rl/algorithms/registry.hpp"
#include "rl/algorithms/trpo.hpp"
#include "rl/environment.hpp"
#include "rl/episode_source.hpp"
#include "rl/metrics.hpp"
#include "rl/policy.hpp"
#include "rl/policy_config.hpp"

namespace gmaponet::rl {

/// Everything a training run is configured by. The method and the network (its encoder) are
/// independent choices; preset() gives the paper's named combinations. Only the settings of the
/// chosen method are read.
struct TrainerSettings {
  Method method = Method::Grpo;
  NetworkSettings network;  ///< encoder gat_mha by default: with Method::Grpo, the paper's G-MAPONet
  EnvSettings env;          ///< env.reward.discount is set to the method's discount (1 for group GRPO)
  GrpoSettings grpo;
  GroupGrpoSettings group_grpo;
  PpoSettings ppo;
  TrpoSettings trpo;
  A3cSettings a3c;
  DqnSettings dqn;
  int episodes_per_update = 16;  ///< episodes collected (in lockstep) before each update
  std::uint64_t seed = 1;        ///< weights, action sampling, minibatch order and training maps

  /// Defaults with the method and encoder of a preset (rl/algorithms/registry.hpp: gmaponet, grpo,
  /// gat_grpo, ..., dqn). Throws std::invalid_argument listing the names for an unknown one.
  static TrainerSettings preset(const std::string& name);
  /// algorithmName(method, network.encoder): "gmaponet", ..., or e.g. "ppo_gat_mha".
  std::string algorithmName() const;
  /// The discount of the chosen method's returns (1 for group GRPO).
  double discount() const;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The settings as the checkpoint stores them (algo, method, network, env, the method's block,
/// episodes_per_update, seed): two settings train the same run if and only if these are equal (once
/// env.reward.discount is the method's discount, as the trainer sets it).
nlohmann::json toJson(const TrainerSettings& settings);

/// The bytes of one trained tensor (its float32 elements in memory order), for determinism checks.
struct TensorBytes {
  std::string name;   ///< "policy/<parameter>", "value/<parameter>" or "target/<parameter>"
  std::string bytes;  ///< numel · 4 bytes, native byte order
};

/// One training episode as the trainer's collector records it (observations and rewards), for
/// checks that another front end of the environment (the Python module) runs the same episodes.
struct ReplayedEpisode {
  std::vector<float> nodes;        ///< [steps + 1, N, kNodeFeatures]: the observation before each step, then the last
  std::vector<float> valid;        ///< [steps + 1, N]
  std::vector<float> global;       ///< [steps + 1, kGlobalFeatures]
  std::vector<std::uint8_t> mask;  ///< [steps + 1, A]
  std::vector<float> rewards;      ///< one per step, as the updates read them
  int steps = 0;                   ///< steps taken (the length of `actions`)
  StepEvent end = StepEvent::None;  ///< what ended the episode
};

/// Trains a policy. Deterministic: the same settings and seed give the same records and weights,
/// and a run resumed from a checkpoint continues exactly as the uninterrupted run would have.
class Trainer {
 public:
  /// Throws std::invalid_argument for bad settings or a source that does not fit them.
  Trainer(TrainerSettings settings, EpisodeSource source);
  ~Trainer();
  Trainer(Trainer&&) noexcept;
  Trainer& operator=(Trainer&&) noexcept;

  /// Continues a run from a checkpoint written by save() (or by an earlier version of the trainer).
  /// Throws core::InputError naming the file, also for a DQN checkpoint written before DQN runs
  /// could be resumed.
  static Trainer resume(const std::filesystem::path& checkpoint);

  /// Called after every batch with the episodes it recorded.
  using UpdateCallback = std::function<void(const std::vector<EpisodeRecord>& new_records)>;
  /// Asked before every batch; true ends train() there (SIGINT / SIGTERM: a checkpoint then holds
  /// every batch finished, and a resumed run goes on as if nothing had happened).
  using StopPredicate = std::function<bool()>;
  /// Trains until `total_episodes` episodes have been recorded (counting those before a resume).
  /// Batches are always whole (TrainerSettings::episodes_per_update episodes, one update each):
  /// when `total_episodes` ends inside a batch, its first episodes are recorded and its update
  /// waits until a later call (or a resumed run) has collected the same batch again. So train(n) is
  /// exactly the first n episodes of train(n') for n < n' — records byte for byte — and
  /// train(n); train(n') (or train(n), save, resume, train(n')) ends where train(n') does, weights
  /// included. A run of n episodes has made floor(n / episodes_per_update) updates.
  /// `stop` is asked before each batch: once it returns true, train() returns (possibly before
  /// `total_episodes`; every batch collected so far is whole, the last one updated or rewound).
  void train(int total_episodes, const UpdateCallback& after_update = {}, const StopPredicate& stop = {});

  /// Writes the checkpoint atomically: the policy, the method's own state (optimisers, value or
  /// target network, DQN's replay as the actions that rebuild it), the counters, the records and
  /// runOptions(). The same run gives the same bytes (optimiser states are keyed by parameter
  /// index, rl/adam_state.hpp), whether or not it was resumed on the way.
  void save(const std::filesystem::path& file) const;
  /// The bytes save() writes.
  std::string checkpointBytes() const;

  /// Options of the command that runs the trainer and shape the run without changing what it
  /// learns (e.g. the checkpoint interval of pipeline::trainToFolder): kept in the checkpoint
  /// as given and restored by resume(), so that a resumed run keeps them. Empty (null) by default
  /// and for checkpoints written before they were kept.
  void setRunOptions(nlohmann::json options);
  const nlohmann::json& runOptions() const;

  /// The current policy (shares the network: it follows further training).
  Policy policy() const;
  /// DQN: the target network as a greedy policy (shares it). Throws std::logic_error otherwise.
  Policy targetPolicy() const;
  /// DQN: gradient steps taken so far (0 for the other methods).
  std::uint64_t gradientSteps() const;
  /// Every parameter the trainer trains, in registration order: the policy network's, then the value
  /// network's (methods with one: not group GRPO, not DQN), then (DQN) the target network's. Two runs behave the same
  /// only if these agree.
  std::vector<TensorBytes> parameterBytes() const;
  const std::vector<EpisodeRecord>& records() const;
  int episodes() const;
  std::uint64_t envSteps() const;
  /// Wall time spent in train() by this object, seconds. Not in the checkpoint (whose bytes depend
  /// only on the run); a trainer resumed from a checkpoint written before that starts from the time
  /// it recorded. pipeline::trainToFolder sums the time over resumed runs in its folder.
  double wallSeconds() const;
  /// Of the wall time in this process: seconds spent collecting rollouts and in updates.
  double rolloutSeconds() const;
  double updateSeconds() const;
  const TrainerSettings& settings() const;
  const EpisodeSource& source() const;
  /// Training episode `map_index` (the map of its training stream the trainer draws for it) flown with
  /// the given actions instead of the policy's, by the trainer's own collector and environment
  /// settings. Throws std::invalid_argument when the actions do not fit the episode (an action after
  /// its end, an action out of range, or too few to end it).
  ReplayedEpisode replay(std::uint64_t map_index, const std::vector<std::int64_t>& actions) const;
  /// The maps the trainer draws from (for greedy evaluation on the same source).
  const EpisodeMaps& maps() const;

 private:
  struct Impl;
  explicit Trainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gmaponet::rl
