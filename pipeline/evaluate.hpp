#pragma once
/// @file Evaluation of a trained policy on seeded episodes: success, collisions and SPL against
/// exact A*. Lives here, not in rl/, because the reference optimum comes from baselines/.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rl/episode_source.hpp"
#include "rl/policy.hpp"

namespace gmaponet::pipeline {

/// One evaluation episode.
struct EvalEpisode {
  std::uint64_t index = 0;    ///< episode index in the evaluation map stream
  double start_time_s = 0.0;  ///< world time of its first step (evaluationMap)
  std::string end;            ///< rl::StepEvent name: goal, mover_collision, step_limit, …
  bool success = false;
  bool collision = false;
  int steps = 0;
  double length_m = 0.0;          ///< the policy's path length (hovering adds none)
  double optimal_length_m = 0.0;  ///< exact A*'s path length (0 when A* found none)
  bool reference_found = false;
  double spl_term = 0.0;        ///< S · L_opt / max(L, L_opt)
  double episode_return = 0.0;  ///< undiscounted return under the policy's reward
  double task_return = 0.0;     ///< the same without the shaping term (rl::GridEnv::taskReturn)
  double decision_ms = 0.0;     ///< network time of the whole episode
  int shield_overrides = 0;     ///< moves the safety shield replaced (0 without it)
};

/// Aggregate over the episodes.
struct EvalSummary {
  int episodes = 0;
  double success_rate = 0.0;
  double collision_rate = 0.0;
  double spl = 0.0;  ///< Anderson et al. 2018, mean over all episodes
  double mean_steps = 0.0;
  int reference_missing = 0;      ///< episodes where A* found no path (they count as SPL 0)
  double mean_decision_ms = 0.0;  ///< per decision, milliseconds
  bool shield = false;            ///< evaluated with the safety shield
  int shield_overrides = 0;       ///< moves the shield replaced, all episodes
  std::vector<EvalEpisode> rows;
};

using EvalProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Evaluation episode k of a source: procedural sources give map k of the evaluation stream
/// (rl::mapSeed(seed, Evaluation, k), never a training map), starting at t = 0; a fixed map gives the
/// map itself starting k time steps later, so that its moving obstacles meet the vehicle at other
/// phases of their motion (episode 0 is the training episode's timing; without movers every
/// episode is the same).
std::shared_ptr<const rl::EpisodeMap> evaluationMap(const rl::EpisodeMaps& maps, std::uint64_t seed, std::uint64_t k);

/// Runs the greedy policy on evaluation episodes 0 … count − 1 of `source` (evaluationMap) and compares each path with
/// exact A* (baselines::AStar, default settings: time-aware with moving obstacles, hovering priced as one cell, the
/// policy's connectivity). SPL uses geometric lengths. `rollout` chooses the policy as trained (default) or with the
/// safety shield (rl::RolloutOptions).
EvalSummary evaluatePolicy(const rl::Policy& policy, const rl::EpisodeSource& source, int count, std::uint64_t seed,
                           const EvalProgress& progress = {}, const rl::RolloutOptions& rollout = {});

/// {"success_rate", "collision_rate", "spl", "mean_steps", "episodes", …}
nlohmann::json evalJson(const EvalSummary& summary);
/// One CSV line per episode.
std::string evalCsv(const EvalSummary& summary);

}  // namespace gmaponet::pipeline
