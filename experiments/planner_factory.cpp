#include "experiments/planner_factory.hpp"

#include <functional>
#include <utility>

#include "baselines/apf.hpp"
#include "baselines/astar.hpp"
#include "baselines/ompl_planner.hpp"
#include "core/error.hpp"
#include "rl/policy_planner.hpp"

namespace gmaponet::experiments {

namespace {

using Factory = std::function<std::unique_ptr<core::Planner>(const PlannerOptions&)>;

// The OMPL planners ignore `connectivity` (they are not grid planners); the time budget is their
// wall-time limit and the seed reseeds OMPL per query.
Factory omplFactory(baselines::OmplAlgorithm algorithm) {
  return [algorithm](const PlannerOptions& o) {
    baselines::OmplSettings s = o.ompl;
    s.algorithm = algorithm;
    s.time_budget_ms = o.time_budget_ms;
    s.seed = o.seed;
    s.avoid_movers = o.time_aware;
    return std::make_unique<baselines::OmplPlanner>(s);
  };
}

std::unique_ptr<core::Planner> policyPlanner(const PlannerOptions& o, bool shield);

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> table = {
      {"astar",
       [](const PlannerOptions& o) {
         baselines::AStarSettings s;
         s.connectivity = o.connectivity;
         s.time_aware = o.time_aware;
         return std::make_unique<baselines::AStar>(s);
       }},
      {"rrtstar", omplFactory(baselines::OmplAlgorithm::RRTstar)},
      {"informed_rrtstar", omplFactory(baselines::OmplAlgorithm::InformedRRTstar)},
      {"bitstar", omplFactory(baselines::OmplAlgorithm::BITstar)},
      {"apf",
       [](const PlannerOptions& o) {
         baselines::ApfSettings s;  // connectivity: the moves of its wavefront escape
         s.connectivity = o.connectivity;
         s.time_budget_ms = o.time_budget_ms;
         s.seed = o.seed;
         s.avoid_movers = o.time_aware;
         return std::make_unique<baselines::ApfPlanner>(s);
       }},
      {"gmaponet", [](const PlannerOptions& o) { return policyPlanner(o, false); }},
      {"gmaponet_shield", [](const PlannerOptions& o) { return policyPlanner(o, true); }},
  };
  return table;
}

// The trained policy; connectivity and movers come from how it was trained.
std::unique_ptr<core::Planner> policyPlanner(const PlannerOptions& o, bool shield) {
  if (o.policy_dir.empty()) {
    throw core::InputError("command line", "--policy",
                           "the gmaponet planner needs a policy folder (e.g. models/gmaponet-3d)");
  }
  rl::Policy policy = rl::Policy::load(o.policy_dir);
  checkPolicyObservation(policy.config(), o.observation, o.policy_dir);
  if (o.connectivity && *o.connectivity != policy.config().connectivity) {
    throw core::InputError("command line", "--connectivity",
                           "the policy was trained with connectivity " + core::toString(policy.config().connectivity));
  }
  return std::make_unique<rl::PolicyPlanner>(std::move(policy), shield);
}

}  // namespace

void checkPolicyObservation(const rl::PolicyConfig& config, const std::string& mode, const std::string& policy_path) {
  if (mode.empty()) return;
  rl::ObservationMode requested;
  try {
    requested = rl::parseObservationMode(mode);
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--observation", e.what());
  }
  const rl::ObservationMode trained = config.env.observation.mode;
  if (requested != trained) {
    throw core::InputError("command line", "--observation",
                           "the policy " + policy_path + " was trained with the '" + rl::toString(trained) +
                               "' observation, not '" + mode + "' (a policy only runs on what it was trained to see)");
  }
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<core::Planner> makePlanner(const std::string& name, const PlannerOptions& options) {
  for (const auto& [known, factory] : registry()) {
    if (known == name) return factory(options);
  }
  std::string list;
  for (const auto& n : plannerNames()) list += (list.empty() ? "" : ", ") + n;
  throw core::InputError("command line", "--planner", "unknown planner '" + name + "' (choose from " + list + ")");
}

}  // namespace gmaponet::experiments
