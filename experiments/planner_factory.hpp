#pragma once
/// @file Planners by name: the one place that knows every Planner implementation.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "baselines/ompl_planner.hpp"
#include "core/grid_moves.hpp"
#include "core/planner.hpp"
#include "rl/policy_config.hpp"

namespace gmaponet::experiments {

/// Options common to all planners, as the CLI and the benchmark runner expose them.
struct PlannerOptions {
  std::optional<core::Connectivity> connectivity;  ///< grid planners; empty: 8 in 2D, 26 in 3D
  double time_budget_ms = 1000.0;                  ///< sampling planners and searches: wall-time budget
  std::uint64_t seed = 1;                          ///< randomised planners
  bool time_aware = true;                          ///< respect moving obstacles where the planner can
  std::string policy_dir;                          ///< learned planners: checkpoint folder
  /// Learned planners: the observation mode (full | paper) the policy must have been trained with;
  /// empty accepts the policy's own. The policy always runs with its own mode.
  std::string observation;
  /// OMPL planners: every other setting (algorithm, time budget, seed and avoid_movers are set from
  /// the planner's name and the fields above).
  baselines::OmplSettings ompl;
};

/// Throws core::InputError("command line", "--observation", …) when `mode` is not empty and is not
/// the observation mode the policy at `policy_path` was trained with (or is no mode at all).
void checkPolicyObservation(const rl::PolicyConfig& config, const std::string& mode, const std::string& policy_path);

/// Names accepted by makePlanner(), in display order.
std::vector<std::string> plannerNames();

/// Builds a planner. Throws core::InputError("command line", "--planner", …) for an unknown name and
/// for options the planner cannot use.
std::unique_ptr<core::Planner> makePlanner(const std::string& name, const PlannerOptions& options);

}  // namespace gmaponet::experiments
