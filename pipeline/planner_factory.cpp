#include "pipeline/planner_factory.hpp"

#include <functional>
#include <stdexcept>
#include <utility>

#include "baselines/apf.hpp"
#include "baselines/astar.hpp"
#include "baselines/jps.hpp"
#include "baselines/ompl_planner.hpp"
#include "core/data_root.hpp"
#include "core/error.hpp"
#include "rl/policy_planner.hpp"

namespace gmaponet::pipeline {

namespace {

using Factory = std::function<std::unique_ptr<core::Planner>(const PlannerOptions&)>;
using PilotFactory = std::function<std::unique_ptr<sim::Pilot>(const sim::PilotOptions&)>;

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

// The trained policy; connectivity and movers come from how it was trained.
std::unique_ptr<core::Planner> policyPlanner(const PlannerOptions& o, bool shield) {
  // No --policy: the shipped one (core/data_root.hpp).
  const std::string dir = o.policy_dir.empty() ? core::defaultPolicyDir().string() : o.policy_dir;
  rl::Policy policy = rl::Policy::load(dir);
  checkPolicyObservation(policy.config(), o.observation, dir);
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

const std::vector<PlannerEntry>& plannerRegistry() {
  static const std::vector<PlannerEntry> table = {
      {"astar",
       "exact A* on the grid (space-time with the movers): the reference optimum",
       [](const PlannerOptions& o) {
         baselines::AStarSettings s;
         s.connectivity = o.connectivity;
         s.time_aware = o.time_aware;
         return std::make_unique<baselines::AStar>(s);
       },
       {}},
      {"jps",
       "jump point search (static, 2D 8-connected): A*'s lengths, fewer nodes",
       [](const PlannerOptions& o) {
         baselines::JpsSettings s;
         s.connectivity = o.connectivity;
         s.ignore_movers = !o.time_aware;
         try {
           s.validate();
         } catch (const std::invalid_argument& e) {
           throw core::InputError("command line", "--connectivity", e.what());
         }
         return std::make_unique<baselines::Jps>(s);
       },
       {}},
      {"astar_replan",
       "exact space-time A* from the current cell against the predictions, replanned",
       {},
       sim::makeAStarReplanPilot},
      {"astar_static",
       "A* on the known static map with a one-step safety check against the predictions",
       {},
       sim::makeStaticAStarPilot},
      {"sipp",
       "windowed safe-interval path planning against the predictions, exact static distance beyond the window",
       {},
       sim::makeSippPilot},
      {"rrtstar", "OMPL RRT* (asymptotically optimal sampling)", omplFactory(baselines::OmplAlgorithm::RRTstar),
       sim::makeRrtStarPilot},
      {"informed_rrtstar", "OMPL Informed RRT*", omplFactory(baselines::OmplAlgorithm::InformedRRTstar), {}},
      {"bitstar", "OMPL BIT* (batch informed trees)", omplFactory(baselines::OmplAlgorithm::BITstar), {}},
      {"apf", "artificial potential field with wavefront escape",
       [](const PlannerOptions& o) {
         baselines::ApfSettings s;  // connectivity: the moves of its wavefront escape
         s.connectivity = o.connectivity;
         s.time_budget_ms = o.time_budget_ms;
         s.seed = o.seed;
         s.avoid_movers = o.time_aware;
         return std::make_unique<baselines::ApfPlanner>(s);
       },
       sim::makeApfPilot},
      {"gmaponet", "the learned policy (G-MAPONet): one move per step from its observation",
       [](const PlannerOptions& o) { return policyPlanner(o, false); },
       [](const sim::PilotOptions& o) { return sim::makePolicyPilot(o, false); }},
      {"gmaponet_shield", "the learned policy with a shield that vetoes moves predicted to collide",
       [](const PlannerOptions& o) { return policyPlanner(o, true); },
       [](const sim::PilotOptions& o) { return sim::makePolicyPilot(o, true); }},
  };
  return table;
}

namespace {

template <typename Has>
std::vector<std::string> namesWhere(Has has) {
  std::vector<std::string> names;
  for (const auto& e : plannerRegistry())
    if (has(e)) names.push_back(e.name);
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

const PlannerEntry* findEntry(const std::string& name) {
  for (const auto& e : plannerRegistry())
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace

std::vector<std::string> plannerNames() {
  return namesWhere([](const PlannerEntry& e) { return static_cast<bool>(e.plan); });
}

std::vector<std::string> pilotNames() {
  return namesWhere([](const PlannerEntry& e) { return static_cast<bool>(e.fly); });
}

std::unique_ptr<core::Planner> makePlanner(const std::string& name, const PlannerOptions& options) {
  const PlannerEntry* entry = findEntry(name);
  if (entry && entry->plan) return entry->plan(options);
  const std::string why =
      entry ? "planner '" + name + "' runs only in the closed loop (gmaponet fly)" : "unknown planner '" + name + "'";
  throw core::InputError("command line", "--planner", why + " (choose from " + joined(plannerNames()) + ")");
}

std::unique_ptr<sim::Pilot> makePilot(const std::string& name, const sim::PilotOptions& options) {
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--planners", e.what());
  }
  const PlannerEntry* entry = findEntry(name);
  if (entry && entry->fly) return entry->fly(options);
  const std::string why = entry ? "planner '" + name + "' runs only in the open loop (plan, bench, solve)"
                                : "unknown planner '" + name + "'";
  throw core::InputError("command line", "--planners", why + " (choose from " + joined(pilotNames()) + ")");
}

}  // namespace gmaponet::pipeline
