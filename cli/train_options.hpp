#pragma once
/// @file The options of `gmaponet train` that shape a run, as raw values, and the trainer settings
/// they give: the one reading of them, shared by the command and the Python environment
/// (python/, whose keywords are these options).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/rl_env_options.hpp"
#include "rl/trainer.hpp"

namespace gmaponet::cli {

/// Raw option values of `gmaponet train`; applyOptions() checks them.
struct TrainOptions {
  RlEnvOptions env;
  std::string algo = "gmaponet";
  std::string method;   // empty: the preset's
  std::string encoder;  // empty: the preset's
  int episodes = 500;
  std::uint64_t seed = 1;
  std::string out_dir;
  bool resume = false;
  std::string grpo = "paper";
  bool grpo_given = false;
  std::string policy_step = "adam";
  double lr = 1e-3;
  double value_lr = 1e-3;
  double discount = 0.95;
  int episodes_per_update = 16;
  int group_size = 8;
  std::string connectivity;
  int window = 1;
  int window_z = 1;
  std::string observation = "full";
  int max_steps = 0;
  bool no_hover = false;
  int checkpoint_every = 10;
  double checkpoint_seconds = 30.0;
  int eval_episodes = 20;
};

/// Adds the options of `gmaponet train` that shape a run or its recording, reading into `o`:
/// --env and the other environment options (RlEnvOptions::addOptions), the method's, the
/// observation's and the recording's (--episodes, --checkpoint-*, --eval-episodes). Not --out and
/// --resume, the command's own. `o` must outlive the parse.
void addTrainOptions(CLI::App& cmd, TrainOptions& o);

/// The command's checks of the recording options (--episodes, --checkpoint-every,
/// --checkpoint-seconds, --eval-episodes). Throws core::InputError naming the option.
void checkRecordingOptions(const TrainOptions& o);

/// What a fresh run of `gmaponet train` trains on and with.
struct TrainRun {
  rl::EpisodeSource source;      ///< the episodes (--env and the environment options)
  rl::TrainerSettings settings;  ///< the trainer settings (the preset of --algo with every option applied)
};

/// The run that `gmaponet train ARGS` would start, ARGS being "--name=value" (or "--flag")
/// arguments, parsed and checked as the command does (the Python module's keywords come this way).
/// Throws core::InputError (source "command line") naming the option: for an unknown option or a
/// value that does not convert, with the parser's message; otherwise with the command's.
TrainRun trainRunFrom(const std::vector<std::string>& args);

/// Whether the command line set an option (by its long name). A fresh run treats every option as
/// set (its default included); a resumed run only those the command line gives.
using Given = std::function<bool(const std::string& name)>;

/// The options set (see Given) applied onto `s`: a preset's settings for a fresh run, a
/// checkpoint's for a resumed one. Throws core::InputError naming the option.
rl::TrainerSettings applyOptions(const TrainOptions& o, const Given& given, rl::TrainerSettings s);

/// The settings of a fresh run: every option (given or default) onto the preset of --algo. Throws
/// core::InputError naming the option.
rl::TrainerSettings settingsFrom(const TrainOptions& o);

}  // namespace gmaponet::cli
