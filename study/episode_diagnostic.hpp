#pragma once
/// @file What a fixed-map training episode asks of a policy, measured without training: the optimum
/// (exact, over space and time), exact A*'s completion, the local minima of the reward shaping,
/// and whether the observation aliases states that need different actions. The evidence behind the
/// study's account of paper-3d under the paper observation (docs/results/study.md).

#include <string>
#include <vector>

#include "rl/environment.hpp"
#include "rl/episode_source.hpp"

namespace gmaponet::study {

/// The shaping's local minima: free cells (other than the goal) from which no statically legal move
/// lowers the shaping distance d (Φ = −k·d, so every move lowers Φ or keeps it).
struct ShapingMinima {
  int cells = 0;                         ///< free cells with a finite geodesic distance to the goal
  int strict = 0;                        ///< every legal move increases d: a strict local minimum (a trap for descent)
  int non_strict = 0;                    ///< no legal move decreases d (strict ones included)
  std::vector<core::Cell> strict_cells;  ///< the strict minima
};

/// Observation aliasing on the time-expanded episode: states (cell, step) the agent can reach from the
/// start without a collision and from which the goal is still reachable within the step limit,
/// grouped by the exact bytes of their observation (features, node mask and action mask).
struct Aliasing {
  int states = 0;          ///< reachable states with a finite cost-to-go
  int observations = 0;    ///< distinct observations among them
  int aliased_groups = 0;  ///< observations shared by two states whose optimal action sets are disjoint
  int aliased_states = 0;  ///< states in those groups
  /// States of the optimal episode (from the start at step 0, ties broken by action index) whose
  /// observation is shared with a reachable state that needs a disjoint set of optimal actions.
  int optimal_path_states = 0;
  int optimal_path_aliased = 0;
};

/// One greedy descent of the shaping distance: at every step the statically legal move (hovering
/// included) to the cell of least d — with the oracle, among the moves that do not collide with a
/// mover at arrival (it sees the movers' next step); blind, ignoring the movers. How far the shaping
/// alone leads, and whether following it runs into a mover.
struct ShapingDescent {
  rl::StepEvent end = rl::StepEvent::None;
  int steps = 0;
  core::Cell final_cell;
  double final_distance = 0.0;  ///< d at the last cell, cells
  /// A mover collision: in the observation of the state before it (the paper's), a mover is in the
  /// window at all / on the cell the move arrives at (its "mover now" flag).
  bool mover_in_window = false;
  bool mover_on_target = false;
};

/// Uniformly random legal actions (the action mask's), the untrained policy's behaviour.
struct RandomRollouts {
  int episodes = 0;
  int goal = 0;
  int collisions = 0;  ///< with a mover (static moves are masked)
  int step_limit = 0;
};

/// The numbers of one fixed-map episode under one environment setting.
struct EpisodeDiagnostic {
  std::string source;       ///< rl::EpisodeSource::describe()
  std::string observation;  ///< full | paper
  int window_xy = 0;        ///< observation window radius along x and y, cells
  int window_z = 0;         ///< and along z
  core::Cell start;
  core::Cell goal;
  int max_steps = 0;            ///< the step limit
  int movers = 0;               ///< moving obstacles of the map
  int free_cells = 0;           ///< statically free cells
  double geodesic_cells = 0.0;  ///< static shortest path from the start, cells (movers ignored)
  /// The optimum over space and time (exact dynamic programming over (cell, step), the environment's
  /// moves, hovering, step costs and collision rule): its number of steps, flown length in cells,
  /// hovers, and task return; steps −1 when no collision-free episode reaches the goal.
  int optimal_steps = -1;
  double optimal_length_cells = 0.0;
  int optimal_hovers = 0;
  double optimal_task_return = 0.0;
  /// Exact time-aware A* (baselines::AStar, the environment's connectivity) on the training episode
  /// and on the evaluation episodes (pipeline::evaluationMap, seed 1): solved counts and the
  /// training episode's length.
  bool astar_training_solved = false;
  double astar_training_length_cells = 0.0;
  int astar_eval_solved = 0;
  int eval_episodes = 0;
  ShapingMinima straight_line;            ///< minima of the straight-line distance (the paper mode's shaping)
  ShapingMinima geodesic;                 ///< minima of the geodesic distance (the full mode's shaping)
  ShapingDescent straight_descent;        ///< with the mover oracle
  ShapingDescent geodesic_descent;        ///< with the mover oracle
  ShapingDescent straight_descent_blind;  ///< ignoring the movers
  ShapingDescent geodesic_descent_blind;  ///< ignoring the movers
  RandomRollouts random;                  ///< 2000 episodes, a fixed seed
  /// Steps of the optimal episode that increase the straight-line distance (the shaping charges them).
  int optimal_steps_against_straight_line = 0;
  Aliasing aliasing;  ///< under `observation`
};

/// Measures the training episode (map 0 of the training stream, seed 1) of a fixed source under
/// `env` (its observation mode decides the aliasing). Throws std::invalid_argument for a
/// procedural source (whose episodes differ).
EpisodeDiagnostic diagnoseEpisode(const rl::EpisodeSource& source, const rl::EnvSettings& env, int eval_episodes = 20);

/// A Markdown table of diagnostics side by side (one column each).
std::string diagnosticMarkdown(const std::vector<EpisodeDiagnostic>& d);

}  // namespace gmaponet::study
