#include "cli/planner_options.hpp"

#include "cli/seed_options.hpp"
#include "core/error.hpp"

namespace gmaponet::cli {

void PlannerCliOptions::addOptions(CLI::App& app) {
  app.add_option("--connectivity", connectivity, "Grid moves: 4 or 8 (2D), 6, 18 or 26 (3D); default 8 / 26");
  app.add_option("--time-budget-ms", time_budget_ms, "Time budget of sampling planners, ms")->capture_default_str();
  addSeedOption(app, seed, "Seed of randomised planners");
  app.add_flag("--ignore-movers", ignore_movers, "Plan as if moving obstacles did not exist");
  app.add_option("--policy", policy_dir, "Learned planners: folder of the trained policy (default: the shipped one)");
  app.add_option("--observation", observation,
                 "Learned planners: full or paper; exit 2 unless the policy was trained with it (default: its own)");
}

pipeline::PlannerOptions PlannerCliOptions::resolve() const {
  pipeline::PlannerOptions o;
  if (!connectivity.empty()) {
    try {
      o.connectivity = core::parseConnectivity(connectivity);
    } catch (const std::invalid_argument& e) {
      throw core::InputError("command line", "--connectivity", e.what());
    }
  }
  if (!(time_budget_ms > 0.0)) throw core::InputError("command line", "--time-budget-ms", "must be > 0");
  o.time_budget_ms = time_budget_ms;
  o.seed = seed;
  o.time_aware = !ignore_movers;
  o.policy_dir = policy_dir;
  o.observation = observation;
  return o;
}

void PlannerCliOptions::checkFits(const core::VoxelGrid& grid, const std::string& map) const {
  if (connectivity.empty()) return;
  const core::Connectivity c = core::parseConnectivity(connectivity);
  if (core::isPlanar(c) != grid.is2D()) {
    throw core::InputError("command line", "--connectivity",
                           connectivity + " does not fit the " + (grid.is2D() ? "2D" : "3D") + " map " + map);
  }
}

}  // namespace gmaponet::cli
