/// @file OmplPlanner: a query end to end — the checks of its ends, the stop threshold and budgets,
/// the tree root, then attempts (ompl_attempt.cpp) and, while the best path meets a mover, replans
/// with the mover's surroundings blocked (ompl_grid_view.cpp); the returned path is re-checked
/// exactly. The settings' names and checks are in ompl_settings.cpp, OMPL's process-wide state in
/// ompl_process.cpp.

#include "baselines/ompl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <unordered_set>
#include <utility>
#include <vector>

#include "baselines/ompl_attempt.hpp"
#include "baselines/ompl_grid_view.hpp"
#include "baselines/ompl_process.hpp"
#include "baselines/timed_path.hpp"

namespace gmaponet::baselines {

using core::PlanResult;
using core::PlanStatus;
using core::Vec3;
using detail::Attempt;
using detail::AttemptLimits;
using detail::blockAround;
using detail::Clock;
using detail::faceConnected;
using detail::GridView;
using detail::LogSinkScope;
using detail::omplMutex;
using detail::omplSeed;
using detail::openness;
using detail::ProgressLog;
using detail::routeOmplOutput;
using detail::runAttempt;

OmplPlanner::OmplPlanner(OmplSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  routeOmplOutput();
}

PlanResult OmplPlanner::plan(const core::World& world, const core::PlanQuery& query) {
  const auto t_begin = Clock::now();
  PlanResult result;
  const auto finish = [&]() -> PlanResult {
    result.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
    return result;
  };
  std::string why;
  if (const PlanStatus ends = core::checkQueryEnds(world, query, &why); ends != PlanStatus::Success) {
    result.status = ends;
    result.message = why;
    return finish();
  }
  const core::VoxelGrid& grid = world.grid();
  const Vec3 start = grid.center(query.start);
  const Vec3 goal = grid.center(query.goal);
  const double t0 = query.start_time_s;
  const TimedPathChecker checker(world, settings_.avoid_movers);
  if (query.start == query.goal) {
    result.status = PlanStatus::Success;
    result.waypoints_m = {start};
    if (checker.checksMovers()) result.times_s = {t0};
    return finish();
  }
  double threshold = std::numeric_limits<double>::infinity();
  if (settings_.cost_threshold_m) threshold = *settings_.cost_threshold_m;
  if (settings_.stop_ratio > 0.0) threshold = std::min(threshold, settings_.stop_ratio * (goal - start).norm());
  const auto deadline = t_begin + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double, std::milli>(settings_.time_budget_ms));
  const double window = settings_.replan_window_s > 0.0 ? settings_.replan_window_s : 0.25 * world.timeStep();

  std::lock_guard<std::mutex> lock(omplMutex());
  const LogSinkScope sink(&settings_.log);
  std::unordered_set<std::size_t> blocked;
  const GridView view{&grid, &blocked, grid.is2D() ? 2U : 3U, start.z()};
  std::uint64_t iterations = 0;
  std::uint64_t motion_checks = 0;
  int replans = 0;
  double region_ratio = settings_.region_ratio;
  bool from_goal = settings_.tree_root == OmplTreeRoot::Goal;
  if (settings_.tree_root == OmplTreeRoot::MoreEnclosedEnd) {
    const double cells = (goal - start).norm() / grid.cellSize();
    const int half = static_cast<int>(std::clamp(std::round(0.25 * cells), 2.0, 8.0));
    from_goal = openness(grid, query.goal, half) < openness(grid, query.start, half);
  }
  const ProgressLog progress{t_begin, &result.progress};
  Attempt attempt;
  for (int k = 0;; ++k) {
    const bool can_replan = checker.checksMovers() && k < settings_.max_replans;
    const bool out_of_iterations = settings_.max_iterations > 0 && iterations >= settings_.max_iterations;
    if (Clock::now() >= deadline || out_of_iterations) {
      result.status = PlanStatus::Timeout;
      result.message = "budget exhausted after " + std::to_string(replans) + " replans around moving obstacles";
      break;
    }
    AttemptLimits limits;
    limits.seed = omplSeed(settings_.seed, k);
    limits.from_goal = from_goal;
    limits.deadline = deadline;
    limits.iteration_cap = settings_.max_iterations > 0 ? settings_.max_iterations - iterations : 0;
    limits.threshold_m = threshold;
    try {
      attempt = runAttempt(view, checker, start, goal, t0, settings_, limits, progress, &region_ratio, &motion_checks);
    } catch (const std::exception& e) {
      result.status = PlanStatus::Failed;
      result.message = std::string("OMPL: ") + e.what();
      break;
    }
    iterations += attempt.iterations;
    if (attempt.solved) {
      result.status = PlanStatus::Success;
      break;
    }
    if (!attempt.conflict) {
      result.status = PlanStatus::Timeout;
      result.message = "no path within the budget (" + std::to_string(iterations) + " iterations" +
                       (replans > 0 ? ", " + std::to_string(replans) + " replans around moving obstacles" : "") + ")";
      break;
    }
    if (!can_replan) {
      result.status = PlanStatus::Timeout;
      result.message = "every path found met a moving obstacle (" + std::to_string(replans) + " replans)";
      break;
    }
    ++replans;
    // Block the conflict's surroundings; if that cuts the goal off, block only the instant of the
    // conflict, and if even that does, replan with a new seed and nothing more blocked.
    const core::MovingObstacle& mover = world.movers()[attempt.conflict->mover];
    for (const double w : {window, 0.0}) {
      std::unordered_set<std::size_t> more = blocked;
      blockAround(world, mover, attempt.conflict->t_s, w, query.start, query.goal, more);
      if (faceConnected(grid, more, query.start, query.goal)) {
        blocked.swap(more);
        break;
      }
    }
  }
  result.counters["iterations"] = static_cast<double>(iterations);
  result.counters["tree_size"] = attempt.tree_size;
  result.counters["motion_checks"] = static_cast<double>(motion_checks);
  result.counters["replans"] = static_cast<double>(replans);
  result.counters["from_goal"] = from_goal ? 1.0 : 0.0;
  result.counters["region_stages"] = static_cast<double>(attempt.region_stages);
  result.counters["region_fraction"] = attempt.region_fraction;
  if (result.status != PlanStatus::Success) return finish();

  result.counters["raw_length_m"] = attempt.raw_cost_m;
  std::vector<Vec3> path = std::move(attempt.path);
  if (!checker.pathFree(path, t0)) {
    // Cannot happen unless a check here disagrees with another; refuse rather than return it.
    result.status = PlanStatus::Failed;
    result.message = "internal: the final path failed its exact re-check";
    return finish();
  }
  result.length_m = core::polylineLength(path);
  if (checker.checksMovers()) result.times_s = checker.times(path, t0);
  result.waypoints_m = std::move(path);
  return finish();
}

}  // namespace gmaponet::baselines
