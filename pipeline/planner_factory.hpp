#pragma once
/// @file Planners by name: the one registry of every planner the product runs, open loop (a
/// core::Planner for plan, bench and solve) and closed loop (a sim::Pilot for fly). One table says
/// which names exist, what each is and in which loop it runs; the CLI's lists and errors come from it.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "baselines/ompl_planner.hpp"
#include "core/grid_moves.hpp"
#include "core/planner.hpp"
#include "rl/policy_config.hpp"
#include "sim/pilots.hpp"

namespace gmaponet::pipeline {

/// Options common to all planners, as the CLI and the benchmark runner expose them.
struct PlannerOptions {
  std::optional<core::Connectivity> connectivity;  ///< grid planners; empty: 8 in 2D, 26 in 3D
  double time_budget_ms = 1000.0;                  ///< sampling planners and searches: wall-time budget
  std::uint64_t seed = 1;                          ///< randomised planners
  bool time_aware = true;                          ///< respect moving obstacles where the planner can
  std::string policy_dir;                          ///< learned planners: checkpoint folder (empty: the shipped one)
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

/// One planner of the registry. `plan` builds it for the open loop (plan, bench, solve), `fly` for
/// the closed loop (fly); a planner that runs in one loop only has the other empty.
struct PlannerEntry {
  std::string name;
  std::string summary;  ///< one line: what it is
  std::function<std::unique_ptr<core::Planner>(const PlannerOptions&)> plan;
  std::function<std::unique_ptr<sim::Pilot>(const sim::PilotOptions&)> fly;
};

/// Every planner, in display order: exact search, sampling, potential field, learned.
const std::vector<PlannerEntry>& plannerRegistry();

/// Names accepted by makePlanner() (the open loop), in display order.
std::vector<std::string> plannerNames();
/// Names accepted by makePilot() (the closed loop), in display order.
std::vector<std::string> pilotNames();

/// Builds a planner for the open loop. Throws core::InputError("command line", "--planner", …) for
/// an unknown name (or one that only flies in the closed loop) and for options the planner cannot use.
std::unique_ptr<core::Planner> makePlanner(const std::string& name, const PlannerOptions& options);

/// Builds a pilot for the closed loop. Throws core::InputError("command line", "--planners", …) for
/// an unknown name (or one that only plans in the open loop) and invalid options, and the pilot's
/// own errors (a learned pilot without a policy).
std::unique_ptr<sim::Pilot> makePilot(const std::string& name, const sim::PilotOptions& options);

}  // namespace gmaponet::pipeline
