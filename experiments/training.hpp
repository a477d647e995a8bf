#pragma once
/// @file A training run recorded in a folder: checkpoints while it runs, then the episode log, the
/// policy's config and the DESIGN.md summary metrics. Shared by `gmaponet train` and
/// `gmaponet experiment`, so both write the same files.

#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "rl/trainer.hpp"

namespace gmaponet::experiments {

struct TrainRunSettings {
  int checkpoint_every = 10;  ///< updates between checkpoints (policy.pt and episodes.csv)
  int eval_episodes = 20;     ///< greedy episodes on unseen maps for PPTC / FRV / OASR
};

/// Trains `trainer` until it holds `total_episodes` episodes and writes, atomically, into `dir`:
/// rl::kPolicyFile (every checkpoint_every updates and at the end), episodes.csv, config.json and
/// summary.json. Returns the summary: nce, ar, pptc, frv, oasr (DESIGN.md), episodes, env_steps,
/// wall_s and the run's settings. `after_update` runs after every update (progress display).
nlohmann::json trainToFolder(rl::Trainer& trainer, int total_episodes, const std::filesystem::path& dir,
                             const TrainRunSettings& settings, const std::function<void()>& after_update = {});

/// Greedy episodes of the trainer's current policy on its evaluation maps: PPTC and FRV from the
/// first, OASR (no collision) and the success rate over all (one episode on a fixed map, since a
/// greedy policy on one map has one outcome).
nlohmann::json greedySummary(const rl::Trainer& trainer, int episodes);

}  // namespace gmaponet::experiments
