#pragma once
/// @file Rollouts: one collector that runs a policy network on episodes in lockstep, the rules that
/// pick its actions (sample, ε-greedy, greedy, shield), what it records of each episode, and those
/// records as one batch of tensors for the updates. Internal to rl/ (torch types).

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include <torch/types.h>

#include "core/geometry.hpp"
#include "rl/environment.hpp"
#include "rl/observation.hpp"

namespace gmaponet::rl {

struct PolicyModel;

/// One episode as the collector ran it. The observation arrays hold steps + 1 observations (the
/// last one bootstraps a truncated episode) and the per-step arrays `steps` entries; both are
/// empty unless the rollout recorded them (Recording::Training).
struct EpisodeData {
  std::uint64_t map_index = 0;     ///< index of its map in the trainer's training stream (set by the trainer)
  std::vector<float> nodes;        ///< [steps + 1, N, kNodeFeatures]
  std::vector<float> valid;        ///< [steps + 1, N]
  std::vector<float> global;       ///< [steps + 1, kGlobalFeatures]
  std::vector<std::uint8_t> mask;  ///< [steps + 1, A]
  std::vector<std::int64_t> actions;
  std::vector<float> logp;      ///< log π_old(a_t | s_t)
  std::vector<float> logp_all;  ///< log π_old(· | s_t), A per step
  std::vector<float> rewards;
  int steps = 0;
  bool terminal = false;  ///< ended on the goal or a collision (not the step limit)
  StepEvent end = StepEvent::None;
  double episode_return = 0.0;
  double task_return = 0.0;       ///< episode_return without the shaping term (GridEnv::taskReturn)
  std::vector<core::Cell> cells;  ///< start first, one cell per step
  double length_cells = 0.0;
  double decision_ms = 0.0;  ///< network and action-rule time of the steps this episode took part in
  int overrides = 0;         ///< steps where the rule replaced the network's choice (the shield)
};

/// What an action rule sees of one state.
struct ActionInputs {
  const float* logits = nullptr;     ///< network outputs, A entries; masked actions at −1e9 (DQN: Q-values)
  const float* log_probs = nullptr;  ///< log-softmax of the logits (null unless the rule reads them)
  const std::uint8_t* mask = nullptr;
  ObservationView observation;  ///< the state's observation, as the network saw it
  const WindowSpec* window = nullptr;
  GridEnv* env = nullptr;  ///< the episode's environment, in the state observed
  int actions = 0;
};

struct ActionChoice {
  int action = -1;
  bool overridden = false;  ///< the rule replaced the policy's own choice (counted in EpisodeData::overrides)
};

/// How actions are picked from the network's outputs. `choose` draws from `rng` only if the rule is
/// random; `reads_log_probs` asks the collector for log-softmax rows.
struct ActionRule {
  std::function<ActionChoice(const ActionInputs&, std::mt19937_64& rng)> choose;
  bool reads_log_probs = false;
};

/// Samples from π(· | s) = softmax of the logits (one uniform draw per decision).
ActionRule sampleRule();
/// With probability ε a uniformly drawn unmasked action, else the best unmasked one (argmax of the
/// log-softmax row, which orders actions as the Q-values do): DQN's exploration.
ActionRule epsilonGreedyRule(double epsilon);
/// The most probable unmasked action (the first one on ties).
ActionRule greedyRule();
/// Greedy, with a safety shield: when the greedy move collides with a moving obstacle by the exact
/// space–time rule (GridEnv::actionHitsMover, in either observation mode), the most probable
/// unmasked move that does not; when every move collides, the greedy one.
ActionRule shieldRule();

/// The choices the greedy rules make on one state's network outputs, for callers that run their own
/// loop (rl::Policy::decide, the closed-loop simulator): the most probable action (the first one on
/// ties; masked actions are at −1e9), and the shield's choice, where `hits_mover(a)` is the caller's
/// space–time collision check of action a.
int greedyChoice(const float* logits, int actions);
ActionChoice shieldedChoice(const float* logits, const std::uint8_t* mask, int actions,
                            const std::function<bool(int)>& hits_mover);

/// What a rollout keeps of an episode.
enum class Recording {
  Training,  ///< everything the updates need: observations, actions, log-probabilities, rewards
  Outcome,   ///< the outcome only: end, steps, return, path, decision time
};

/// Runs a policy network on episodes: each step, the observations of every unfinished episode go
/// through the network as one batch and the rule picks each one's action, in episode order.
class RolloutCollector {
 public:
  /// `model` must outlive the collector. `env` are the rules of the episodes.
  RolloutCollector(PolicyModel& model, EnvSettings env);

  /// One episode per map, in lockstep, without gradients.
  std::vector<EpisodeData> collect(const std::vector<std::shared_ptr<const EpisodeMap>>& maps, const ActionRule& rule,
                                   std::mt19937_64& rng, Recording recording) const;

  /// Replays recorded actions on a map without the network and records the episode as collect()
  /// with Recording::Training would have (log-probabilities empty). Throws std::invalid_argument
  /// when the actions do not fit the episode (an action after its end, or too few to end it).
  EpisodeData reenact(std::shared_ptr<const EpisodeMap> map, const std::vector<std::int64_t>& actions) const;

 private:
  PolicyModel* model_;
  EnvSettings env_;
};

/// Network inputs of a set of observations.
struct NetInputs {
  torch::Tensor nodes;   ///< [B, N, F]
  torch::Tensor valid;   ///< [B, N]
  torch::Tensor global;  ///< [B, G]
  torch::Tensor mask;    ///< [B, A] bool
};

/// Episodes concatenated into tensors: O observations, T transitions.
struct Batch {
  torch::Tensor nodes;                  ///< [O, N, F]
  torch::Tensor valid;                  ///< [O, N]
  torch::Tensor global;                 ///< [O, G]
  torch::Tensor mask;                   ///< [O, A] bool
  torch::Tensor obs_of;                 ///< [T] observation index of transition t
  torch::Tensor actions;                ///< [T]
  torch::Tensor old_logp;               ///< [T]
  torch::Tensor old_logp_all;           ///< [T, A]
  std::vector<std::int64_t> obs_base;   ///< first observation of each episode
  std::vector<std::int64_t> step_base;  ///< first transition of each episode
  std::int64_t transitions = 0;

  /// The inputs of transitions `t_idx` [M] (int64).
  NetInputs inputsOf(const torch::Tensor& t_idx) const;
  /// The inputs of every transition, in order.
  NetInputs allTransitions() const;
};

/// Builds the batch of recorded episodes.
Batch makeBatch(const std::vector<EpisodeData>& episodes, const WindowSpec& window);

/// 0 … count − 1 shuffled by `rng` (the minibatch order of an epoch).
std::vector<std::int64_t> shuffledIndices(std::int64_t count, std::mt19937_64& rng);
/// order[start, start + len) as an int64 index tensor.
torch::Tensor indexTensor(const std::vector<std::int64_t>& order, std::int64_t start, std::int64_t len);

/// A copy of float values as a 1-D tensor.
torch::Tensor floatTensor(std::vector<float>& values);

}  // namespace gmaponet::rl
