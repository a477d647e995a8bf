#pragma once
/// @file The `--env` options shared by `train` and `eval`: a built-in paper scenario or procedural maps.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rl/episode_source.hpp"

namespace gmaponet::cli {

/// Raw option values; resolve() checks them.
struct RlEnvOptions {
  std::string env;               ///< paper-2d | paper-3d | paper-flight-coarse | procedural
  std::string size = "16x16x4";  ///< procedural: WxH or WxHxD
  double density = 0.2;
  int moving = 0;
  bool closed_loop = false;  ///< rl::ClosedLoopSource: the movers of `gmaponet fly`, seen as its planners see them
  double deviation = 1.0;
  double noncooperative = 0.2;
  double sensing_radius_cells = 3.0;
  std::string prediction = "cv";  ///< cv | intent | safe (traffic/prediction.hpp)
  /// The closed-loop options other than --closed-loop, to reject them without it.
  std::vector<CLI::Option*> closed_loop_options;

  /// Adds --env, --size, --density, --moving, and --closed-loop with --deviation, --noncooperative
  /// --sensing-radius-cells and --prediction. `env_required` false makes --env optional.
  void addOptions(CLI::App& app, bool env_required);
  bool given() const { return !env.empty(); }
  /// Throws core::InputError naming the option.
  rl::EpisodeSource resolve() const;
};

}  // namespace gmaponet::cli
