#include "experiments/planner_factory.hpp"

#include <functional>
#include <utility>

#include "baselines/astar.hpp"
#include "core/error.hpp"

namespace gmaponet::experiments {

namespace {

using Factory = std::function<std::unique_ptr<core::Planner>(const PlannerOptions&)>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> table = {
      {"astar",
       [](const PlannerOptions& o) {
         baselines::AStarSettings s;
         s.connectivity = o.connectivity;
         s.time_aware = o.time_aware;
         return std::make_unique<baselines::AStar>(s);
       }},
  };
  return table;
}

}  // namespace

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
