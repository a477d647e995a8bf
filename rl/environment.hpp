#pragma once
/// @file The training environment: the core world in 2D or 3D, moving obstacles advancing one
/// step per move, discrete moves, and the documented reward.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/grid_moves.hpp"
#include "core/reachability.hpp"
#include "core/world.hpp"
#include "rl/geodesic.hpp"
#include "rl/observation.hpp"
#include "traffic/calibration.hpp"
#include "traffic/prediction.hpp"
#include "traffic/sensing.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::rl {

/// Reward of one step (all terms dimensionless):
///   r = − step_cost_per_cell · c                       c = move length in cells, hover_cost_cells when hovering
///       + discount · Φ(s′) − Φ(s)                     potential-based shaping, Φ(s) = − shaping_per_cell · d(s)
///       + goal_reward                                  on arriving at the goal (the episode ends)
///   r = − step_cost_per_cell · c − collision_penalty   on a collision (the episode ends, no shaping term)
/// d(s) is the static geodesic distance to the goal in cells (GeodesicField) under the full
/// observation, and the straight-line (Euclidean) distance in cells under the paper observation,
/// which uses nothing computed by a search over the map (ObservationMode). Shaping of this form
/// (Ng, Harada & Russell 1999) telescopes along any trajectory, so a loop returns to the same Φ and
/// can never pay: it changes how fast the policy learns, not which policy is best. Step costs price
/// length the way exact A* does (a hover costs one cell of time), so the best return is the A* path.
/// The task reward is r without the shaping term: −step costs, −collision_penalty, +goal_reward. It
/// is what the paper study scores (FRV, and AR where recorded): the undiscounted sum of the shaping
/// term does not telescope when discount < 1 (it adds (1 − γ)·|Φ| per step), so it would reward
/// loitering far from the goal, and it differs between observation modes.
struct RewardSettings {
  double goal_reward = 1.0;
  double collision_penalty = 1.0;
  double step_cost_per_cell = 0.01;
  double hover_cost_cells = 1.0;  ///< cost of hovering one step, in cells (exact A*'s wait cost)
  double shaping_per_cell = 0.1;  ///< slope of Φ per cell of geodesic distance (0 turns shaping off)
  double discount = 0.95;         ///< γ of the shaping term; the trainer sets it to its own discount

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// How the environment behaves.
struct EnvSettings {
  std::optional<core::Connectivity> connectivity;  ///< empty: 8 on 2D maps, 26 on 3D maps
  bool hover = true;                               ///< offer hovering in place as an action (exact A* may wait too)
  int max_steps = 0;                               ///< step limit of an episode; 0: 4 · (nx + ny + nz)
  bool mask_static = true;  ///< mask moves into static obstacles / out of the map (not moving obstacles)
  RewardSettings reward;
  ObservationSettings observation;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// The connectivity used on a grid (the set one, or the grid's default).
  core::Connectivity connectivityFor(const core::VoxelGrid& grid) const;
  /// The step limit used on a grid.
  int maxStepsFor(const core::VoxelGrid& grid) const;
};

/// The closed loop of an episode (rl::ClosedLoopSource): what the movers really do, and how the agent
/// senses them. The world's movers are then only their announcements (the traffic deviates from
/// them); GridEnv reads them nowhere.
struct ClosedLoopEpisode {
  traffic::Traffic traffic;          ///< the realised tracks, sampled at least to the step limit
  traffic::SensingSettings sensing;  ///< map Known only (the geodesic field is computed once per map)
  /// How the observation predicts the movers (traffic/prediction.hpp); `cv` unless set.
  traffic::PredictionSettings prediction{traffic::PredictionModel::ConstantVelocity};
  std::shared_ptr<const traffic::Calibration> calibration;  ///< the radii of `safe` (null: none)
};

/// One map of an episode: world, start, goal and the goal's geodesic field, shared by the
/// environments that run on it.
struct EpisodeMap {
  std::shared_ptr<const core::World> world;
  core::Cell start;
  core::Cell goal;
  double start_time_s = 0.0;  ///< world time of step 0
  core::Connectivity connectivity = core::Connectivity::TwentySix;
  GeodesicField field;
  /// Null: the movers are the world's own and the observation reads them exactly (open loop).
  std::shared_ptr<const ClosedLoopEpisode> closed_loop;
};

/// Builds the map of an episode (computes the geodesic field).
std::shared_ptr<const EpisodeMap> makeEpisodeMap(std::shared_ptr<const core::World> world, const core::Cell& start,
                                                 const core::Cell& goal, core::Connectivity connectivity,
                                                 double start_time_s = 0.0);

/// What ended a step.
enum class StepEvent {
  None,             ///< the episode goes on
  Goal,             ///< arrived at the goal
  StaticCollision,  ///< moved into a static obstacle or across a blocked bounding-box cell
  LeftMap,          ///< moved out of the map
  MoverCollision,   ///< hit a moving obstacle (core::moveCollidesWithMovers)
  StepLimit,        ///< the step limit was reached (the episode is truncated, not failed by a collision)
};

std::string toString(StepEvent event);
inline bool isCollision(StepEvent e) {
  return e == StepEvent::StaticCollision || e == StepEvent::LeftMap || e == StepEvent::MoverCollision;
}

/// Result of one step.
struct StepResult {
  double reward = 0.0;
  StepEvent event = StepEvent::None;
  bool terminal = false;   ///< goal or collision: the value of the next state is zero
  bool truncated = false;  ///< the step limit ended the episode: the next state still has a value
};

/// One agent on one map. Step k happens at t = start_time + k · timeStep(); every move is checked
/// with the same rule as the time-aware A* (core::moveCollidesWithMovers), so a path the
/// environment accepts is one exact A* could have returned.
///
/// Closed loop (EpisodeMap::closed_loop set): moves are judged against the realised tracks, and the
/// observation at step k is built exactly as sim::PolicyPilot builds it in `gmaponet fly`: the
/// sensor's readings of steps 0…k (traffic::Sensor, with the agent where it was at each step), turned
/// into traffic::predictedWorld (constant velocity, its clock starting at step k, horizon the step
/// limit), and the observation of that world at its time 0. The shield's check
/// (actionHitsMover) then asks the same predicted world, as the simulator's shielded policy does.
/// Nothing after step k is read: the tracks are sampled by the sensor at steps k and k − 1 only.
class GridEnv {
 public:
  /// `window` fixes the connectivity and the action set; maps must fit it (2D vs 3D).
  GridEnv(const EnvSettings& settings, const WindowSpec& window);

  /// Starts an episode on a map. Throws std::invalid_argument when the map does not fit the window.
  void reset(std::shared_ptr<const EpisodeMap> map);
  /// Applies one action (an index into the window's actions). Throws std::logic_error after the end.
  StepResult step(int action);
  /// Writes the observation of the current state, in the settings' observation mode.
  void observe(const ObservationView& out);
  /// True when the action is a statically legal move that collides with a moving obstacle now
  /// (core::moveCollidesWithMovers): the exact check of the safety shield, in either mode. Closed
  /// loop: with the predicted movers (what the UAV knows), not the realised ones.
  bool actionHitsMover(int action);
  /// True when the episode runs in the closed loop (EpisodeMap::closed_loop).
  bool closedLoop() const { return map_ && map_->closed_loop != nullptr; }

  bool done() const { return done_; }
  int steps() const { return steps_; }
  const core::Cell& agent() const { return agent_; }
  const EpisodeMap& map() const { return *map_; }
  int maxSteps() const { return max_steps_; }
  /// Cells visited, start first, one per step (hovering repeats the cell).
  const std::vector<core::Cell>& path() const { return path_; }
  /// Sum of move lengths so far, cells (hovering adds none).
  double lengthCells() const { return length_cells_; }
  double episodeReturn() const { return return_; }
  /// The undiscounted sum of task rewards so far (the reward without the shaping term).
  double taskReturn() const { return task_return_; }
  StepEvent lastEvent() const { return last_event_; }

 private:
  double potential(const core::Cell& c) const;
  /// Closed loop: senses every step up to the current one and predicts the world the agent sees now.
  void predictNow();

  EnvSettings settings_;
  const WindowSpec* window_;
  std::shared_ptr<const EpisodeMap> map_;
  std::unique_ptr<core::MoverTimeline> movers_;  ///< the truth: the world's movers, or the realised tracks
  // Closed loop only: the sensor, the last step it sensed, and the world predicted at that step.
  std::unique_ptr<traffic::Sensor> sensor_;
  int sensed_step_ = -1;
  std::unique_ptr<traffic::Prediction> prediction_;
  const core::World* predicted_ = nullptr;  ///< prediction_'s nominal world
  std::unique_ptr<core::MoverTimeline> predicted_movers_;
  core::Cell agent_;
  int steps_ = 0;
  int max_steps_ = 0;
  bool done_ = true;
  double length_cells_ = 0.0;
  double return_ = 0.0;
  double task_return_ = 0.0;
  StepEvent last_event_ = StepEvent::None;
  std::vector<core::Cell> path_;
};

}  // namespace gmaponet::rl
