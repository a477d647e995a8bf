#pragma once
/// @file A training run recorded in a folder: checkpoints while it runs, then the episode log, the
/// policy's config and the DESIGN.md summary metrics. Shared by `gmaponet train` and
/// `gmaponet experiment`, so both write the same files.

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "rl/trainer.hpp"

namespace gmaponet::pipeline {

/// How a run in a folder is recorded. Kept in the checkpoint (rl::Trainer::runOptions), so a
/// resumed run goes on with them unless the command gives new ones.
struct TrainRunSettings {
  int checkpoint_every = 10;         ///< updates between checkpoints
  double checkpoint_seconds = 30.0;  ///< also a checkpoint after the first update this long (wall
                                     ///< time) after the previous checkpoint or the start; 0: none
  int eval_episodes = 20;            ///< greedy episodes on unseen maps for PPTC / FRV / OASR

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  nlohmann::json toJson() const;
  /// The fields `j` holds over the defaults (null: the defaults). Throws std::invalid_argument.
  static TrainRunSettings fromJson(const nlohmann::json& j);
};

/// The files of a training folder besides rl::kPolicyFile.
inline constexpr const char* kEpisodesFile = "episodes.csv";
inline constexpr const char* kConfigFile = "config.json";
inline constexpr const char* kSummaryFile = "summary.json";
/// Wall time of the runs that wrote the folder so far (not in the checkpoint, whose bytes depend on
/// the run only): {"wall_s": seconds, "runs": processes}.
inline constexpr const char* kTimingFile = "timing.json";

/// Trains `trainer` until it holds `total_episodes` episodes, recording into `dir`: a checkpoint
/// (rl::kPolicyFile, episodes.csv, config.json, timing.json) every checkpoint_every updates, after
/// the first update checkpoint_seconds after the previous one, and at the end, where summary.json
/// joins them. Each checkpoint replaces the folder's files in one step (core::OutputSet::
/// commitReplacing), so a kill at any moment leaves one consistent checkpoint (or nothing) and never
/// a summary.json of an earlier run beside a newer checkpoint. `settings` is stored in the
/// checkpoint. Returns the summary: nce, ar, pptc, frv, oasr (DESIGN.md), episodes, env_steps, wall_s
/// (summed over the runs recorded in timing.json) and the run's settings. `after_update` runs after
/// every batch (progress display).
///
/// core::stopRequested() (SIGINT / SIGTERM) is asked before every batch: then the batch at hand is
/// finished, a final checkpoint written (no greedy evaluation, no summary.json) and the returned
/// summary holds "incomplete": {"stopped_by", "episodes_done", "episodes"} and the training metrics.
nlohmann::json trainToFolder(rl::Trainer& trainer, int total_episodes, const std::filesystem::path& dir,
                             const TrainRunSettings& settings, const std::function<void()>& after_update = {});

/// Greedy episodes of the trainer's current policy on its evaluation maps: PPTC and FRV from the
/// first, OASR (no collision) and the success rate over all (one episode on a fixed map, since a
/// greedy policy on one map has one outcome).
nlohmann::json greedySummary(const rl::Trainer& trainer, int episodes);

}  // namespace gmaponet::pipeline
