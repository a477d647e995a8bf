#pragma once
/// @file A trained policy: loads a checkpoint and rolls out greedily. No torch types here.

#include <filesystem>
#include <memory>
#include <vector>

#include "core/geometry.hpp"
#include "rl/environment.hpp"
#include "rl/observation.hpp"
#include "rl/policy_config.hpp"

namespace gmaponet::rl {

struct PolicyModel;  // the network (rl/policy_model.hpp, torch inside)

/// One greedy episode of a policy.
struct PolicyRollout {
  StepEvent end = StepEvent::None;  ///< Goal, a collision or StepLimit
  std::vector<core::Cell> cells;    ///< start first, one cell per step (hovering repeats the cell)
  double length_cells = 0.0;        ///< sum of move lengths, cells
  int steps = 0;
  double episode_return = 0.0;  ///< undiscounted sum of rewards
  double task_return = 0.0;     ///< the same without the shaping term (GridEnv::taskReturn)
  double decision_ms = 0.0;     ///< wall time spent in the network, milliseconds (all decisions)
  int shield_overrides = 0;     ///< steps where the shield replaced the policy's move (RolloutOptions)
};

/// How a rollout picks its moves.
struct RolloutOptions {
  /// Safety shield (our addition, off for the learned policy as trained and measured): when the
  /// greedy move would collide with a moving obstacle by the exact space–time rule
  /// (core::moveCollidesWithMovers, the check behind the observation's one-step lookahead), take the
  /// most probable move that does not; when every move collides, keep the policy's. It cannot help
  /// with obstacles it has no move around, and it does not plan: it only vetoes.
  bool shield = false;
};

/// The state one decision is taken in: what GridEnv holds during a rollout, for callers that run
/// their own loop (the closed-loop simulator). The observation is built from `world` as given, so
/// its movers are whatever the caller believes (predictions, say), never anything else.
struct DecisionState {
  const core::World* world = nullptr;    ///< static map and the movers the policy is to see
  const GeodesicField* field = nullptr;  ///< the goal's geodesic field over world's grid (full observation)
  core::Cell agent;
  core::Cell goal;
  int step = 0;               ///< steps since the start of the flight (the step-fraction feature)
  double start_time_s = 0.0;  ///< world time of step 0, so the current time is start + step · timeStep()
};

/// One greedy decision.
struct PolicyDecision {
  int action = 0;                ///< index into the policy's actions
  core::Move move;               ///< the move taken (hovering: the zero move)
  bool shield_override = false;  ///< the shield replaced the policy's move (RolloutOptions)
  double decision_ms = 0.0;      ///< wall time in the network, milliseconds
};

/// A policy for inference. Copies share one network. Greedy: each step takes the most probable
/// unmasked action.
class Policy {
 public:
  /// Loads `dir/policy.pt` (or the file itself when `path` is a file). Throws core::InputError naming
  /// the file when it is missing, unreadable or not a gmaponet policy.
  static Policy load(const std::filesystem::path& path);

  const PolicyConfig& config() const;
  /// Runs one greedy episode on the map with the environment rules the policy was trained under.
  /// Throws std::invalid_argument when the map does not fit the policy (2D vs 3D, connectivity).
  PolicyRollout rollout(std::shared_ptr<const EpisodeMap> map, const RolloutOptions& options = {}) const;
  /// The move a rollout would take in `state` (same observation, network and shield). `movers` must be
  /// a timeline of state.world. Throws std::invalid_argument when the world does not fit the policy.
  PolicyDecision decide(const DecisionState& state, core::MoverTimeline& movers,
                        const RolloutOptions& options = {}) const;
  /// The network's outputs on one observation, as GridEnv::observe writes it for the policy's window
  /// (window()): one logit per action, masked actions at −1e9. Reads the arrays in place.
  std::vector<float> logits(const ObservationView& observation) const;
  /// The greedy action on one observation: the most probable unmasked action (the first on ties),
  /// the choice a rollout without the shield makes in that state.
  int act(const ObservationView& observation) const;
  /// The window the policy observes: the node and action counts of its observations.
  const WindowSpec& window() const;
  /// Number of trainable parameters of the policy network.
  std::int64_t parameterCount() const;

  explicit Policy(std::shared_ptr<PolicyModel> model);

 private:
  std::shared_ptr<PolicyModel> model_;
};

/// Name of the checkpoint file inside a policy folder.
inline constexpr const char* kPolicyFile = "policy.pt";

}  // namespace gmaponet::rl
