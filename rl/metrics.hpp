#pragma once
/// @file Training records and the paper's training metrics (DESIGN.md definitions). No torch.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gmaponet::rl {

/// One training episode, as written to episodes.csv.
struct EpisodeRecord {
  int episode = 0;              ///< 1-based, continues across --resume
  double episode_return = 0.0;  ///< undiscounted sum of rewards (with the shaping term)
  /// Undiscounted sum of task rewards (GridEnv::taskReturn: without the shaping term); NaN for
  /// records of checkpoints written before it was recorded (an empty field in episodes.csv).
  double task_return = 0.0;
  bool success = false;    ///< reached the goal
  bool collision = false;  ///< ended on a collision (static, moving or leaving the map)
  int steps = 0;
  /// The loss columns are those of the latest update before the episode was collected (the update
  /// that made the policy it ran), all 0 before the first update: an episode's record never
  /// depends on episodes after it, so the records of a shorter run are a prefix of a longer one's.
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double kl = 0.0;        ///< KL(π_old ‖ π_new) of that update
  bool rollback = false;  ///< that update was rolled back (eq 12)
};

/// Header line plus one line per record; columns episode, return, success, collision, steps,
/// policy_loss, value_loss, kl, rollback, task_return.
std::string episodesCsv(const std::vector<EpisodeRecord>& records);
nlohmann::json toJson(const std::vector<EpisodeRecord>& records);
/// Throws std::invalid_argument on a malformed array.
std::vector<EpisodeRecord> recordsFromJson(const nlohmann::json& j);

/// NCE: the first episode e (1-based) such that the rolling success rate over the `window`
/// episodes ending at e, and at every later episode, is ≥ `threshold`; empty ("NE") when never.
std::optional<int> convergenceEpisode(const std::vector<EpisodeRecord>& records, int window = 10,
                                      double threshold = 0.9);
/// AR: mean episode return over training (0 without records).
double averageReturn(const std::vector<EpisodeRecord>& records);
/// Success rate over the last `count` records.
double recentSuccessRate(const std::vector<EpisodeRecord>& records, std::size_t count);

}  // namespace gmaponet::rl
