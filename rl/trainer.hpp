#pragma once
/// @file GRPO training of a G-MAPONet (or ablation) policy: rollouts, updates, checkpoints.
/// No torch types here.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rl/environment.hpp"
#include "rl/episode_source.hpp"
#include "rl/metrics.hpp"
#include "rl/policy.hpp"
#include "rl/policy_config.hpp"

namespace gmaponet::rl {

/// Which GRPO.
enum class GrpoVariant {
  /// The paper's Algorithm 1 (eqs 5–15): GAE advantages from a value network, normalised over the
  /// batch, PPO-style clipped ratio, normalised gradient step, KL rollback, value net on TD targets.
  Paper,
  /// Canonical GRPO (Shao et al. 2024, DeepSeekMath): a group of rollouts from the same start, each
  /// step's advantage the group-normalised return of its rollout, no value network, and a k3 KL
  /// penalty towards the rollout policy.
  Group,
};

/// How the policy parameters move.
enum class PolicyStep {
  Normalized,  ///< θ ← θ + lr · ∇J / sqrt(∇Jᵀ∇J + C), the paper's eq 11
  Adam,        ///< Adam (Kingma & Ba 2015) with learning rate lr on −J
};

std::string toString(GrpoVariant v);
GrpoVariant parseGrpoVariant(const std::string& text);
std::string toString(PolicyStep s);
PolicyStep parsePolicyStep(const std::string& text);

/// GRPO settings. Paper defaults (Sections 3.2.3, 4.1): lr 1e-3 (policy and value), discount 0.95,
/// clip 0.2.
struct GrpoSettings {
  GrpoVariant variant = GrpoVariant::Paper;
  double discount = 0.95;    ///< ε of eqs 5 and 13
  double gae_lambda = 0.95;  ///< l of eq 6
  double clip = 0.2;         ///< ratio clip of eqs 8–9
  PolicyStep policy_step = PolicyStep::Adam;
  double policy_lr = 1e-3;      ///< γ of eq 11 (or Adam's step size)
  double value_lr = 1e-3;       ///< γ of eq 15 (Adam's step size)
  double norm_constant = 1e-8;  ///< C of eqs 7 and 11
  double kl_threshold = 0.05;   ///< δ of eq 12; 0 disables the rollback
  double rollback = 0.5;        ///< η of eq 12: θ ← θ − η (θ − θ_old)
  int policy_epochs = 4;        ///< passes over a batch per update
  int value_epochs = 4;
  int minibatch = 256;         ///< transitions per gradient step
  double entropy_coef = 0.01;  ///< entropy bonus (exploration; 0 turns it off)
  int group_size = 8;          ///< Group: rollouts per start
  double kl_coef = 0.04;       ///< Group: β of the k3 KL penalty

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Everything a training run is configured by.
struct TrainerSettings {
  std::string algo = "gmaponet";  ///< gmaponet | grpo | gat_grpo | mha_grpo (fixes the encoder)
  NetworkSettings network;        ///< its encoder is set from algo
  EnvSettings env;                ///< env.reward.discount is set to grpo.discount (1 for group GRPO)
  GrpoSettings grpo;
  int episodes_per_update = 16;  ///< episodes collected (in lockstep) before each update
  std::uint64_t seed = 1;        ///< weights, action sampling, minibatch order and training maps

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Loss statistics of one update.
struct UpdateStats {
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double kl = 0.0;
  bool rollback = false;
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

  /// Continues a run from a checkpoint written by save(). Throws core::InputError naming the file.
  static Trainer resume(const std::filesystem::path& checkpoint);

  /// Called after every update with the episodes it trained on.
  using UpdateCallback = std::function<void(const std::vector<EpisodeRecord>& new_records)>;
  /// Trains until `total_episodes` episodes have been run (counting those before a resume).
  void train(int total_episodes, const UpdateCallback& after_update = {});

  /// Writes the checkpoint (policy, value net, optimiser states, counters, records) atomically.
  void save(const std::filesystem::path& file) const;

  /// The current policy (shares the network: it follows further training).
  Policy policy() const;
  const std::vector<EpisodeRecord>& records() const;
  int episodes() const;
  std::uint64_t envSteps() const;
  /// Wall time spent in train(), seconds, summed over resumed runs.
  double wallSeconds() const;
  /// Of the wall time in this process: seconds spent collecting rollouts and in updates.
  double rolloutSeconds() const;
  double updateSeconds() const;
  const TrainerSettings& settings() const;
  const EpisodeSource& source() const;
  /// The maps the trainer draws from (for greedy evaluation on the same source).
  const EpisodeMaps& maps() const;

 private:
  struct Impl;
  explicit Trainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gmaponet::rl
