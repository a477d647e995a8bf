#pragma once
/// @file A one-line progress display on a terminal; silent when stderr is not a terminal.

#include <chrono>
#include <cstddef>
#include <string>

#include "rl/trainer.hpp"

namespace gmaponet::cli {

class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Redraws at most ten times a second; `note` is appended (e.g. a running success rate).
  void update(std::size_t done, std::size_t total, const std::string& note = {});

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

/// Redraws a training run's line: episodes done of `total_episodes` and the success rate of the
/// last 100 episodes.
void showTraining(Progress& progress, const rl::Trainer& trainer, int total_episodes);

}  // namespace gmaponet::cli
