#include "rl/policy_planner.hpp"

#include <chrono>
#include <cmath>
#include <memory>

namespace gmaponet::rl {

core::PlanResult PolicyPlanner::plan(const core::World& world, const core::PlanQuery& query) {
  const auto t0 = std::chrono::steady_clock::now();
  core::PlanResult result;
  auto finish = [&]() -> core::PlanResult {
    result.planning_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return std::move(result);
  };
  std::string why;
  const core::PlanStatus ends = core::checkQueryEnds(world, query, &why);
  if (ends != core::PlanStatus::Success) {
    result.status = ends;
    result.message = why;
    return finish();
  }
  if (query.start == query.goal) {
    result.status = core::PlanStatus::Success;
    result.cells = {query.start};
    result.waypoints_m = {world.grid().center(query.start)};
    result.times_s = {query.start_time_s};
    return finish();
  }
  const core::Connectivity conn = policy_.config().connectivity;
  if (world.grid().is2D() != core::isPlanar(conn)) {
    result.status = core::PlanStatus::Failed;
    result.message = "the policy was trained for " + std::string(core::isPlanar(conn) ? "2D" : "3D") +
                     " maps (connectivity " + core::toString(conn) + ")";
    return finish();
  }
  // The world outlives the query; the map only borrows it.
  const std::shared_ptr<const core::World> borrowed(std::shared_ptr<const core::World>(), &world);
  const auto map = makeEpisodeMap(borrowed, query.start, query.goal, conn, query.start_time_s);
  if (!std::isfinite(map->field.at(query.start))) {
    result.status = core::PlanStatus::NoPath;
    result.message = "goal not reachable from start";
    return finish();
  }
  RolloutOptions options;
  options.shield = shield_;
  const PolicyRollout r = policy_.rollout(map, options);
  int hovers = 0;
  for (std::size_t i = 1; i < r.cells.size(); ++i) hovers += r.cells[i] == r.cells[i - 1] ? 1 : 0;
  result.counters["steps"] = r.steps;
  result.counters["hovers"] = hovers;
  result.counters["decision_ms"] = r.decision_ms;
  result.counters["collision"] = isCollision(r.end) ? 1.0 : 0.0;
  if (shield_) result.counters["shield_overrides"] = r.shield_overrides;
  if (r.end != StepEvent::Goal) {
    result.status = core::PlanStatus::NoPath;
    result.message = "the policy ended on " + toString(r.end) + " after " + std::to_string(r.steps) + " steps";
    return finish();
  }
  result.status = core::PlanStatus::Success;
  const core::VoxelGrid& grid = world.grid();
  for (std::size_t i : core::turnIndices(r.cells)) {
    result.waypoints_m.push_back(grid.center(r.cells[i]));
    result.times_s.push_back(query.start_time_s + static_cast<double>(i) * world.timeStep());
  }
  result.length_m = r.length_cells * grid.cellSize();
  result.cells = r.cells;
  return finish();
}

}  // namespace gmaponet::rl
