#pragma once
/// @file Command-line options shared by the commands that build planners.

#include <string>

#include <CLI/CLI.hpp>

#include "core/voxel_grid.hpp"
#include "pipeline/planner_factory.hpp"

namespace gmaponet::cli {

/// Raw option values; resolve() checks them.
struct PlannerCliOptions {
  std::string connectivity;  ///< "", "4", "8", "6", "18", "26"
  double time_budget_ms = 1000.0;
  std::uint64_t seed = 1;
  bool ignore_movers = false;
  std::string policy_dir;
  std::string observation;

  void addOptions(CLI::App& app);
  /// Throws core::InputError naming the option.
  pipeline::PlannerOptions resolve() const;
  /// Throws core::InputError when --connectivity does not fit the grid (4/8 need 2D, 6/18/26 need 3D).
  void checkFits(const core::VoxelGrid& grid, const std::string& map) const;
};

}  // namespace gmaponet::cli
