#pragma once
/// @file Internal to the OMPL planner (baselines/ompl_*.cpp): one search from scratch — the state
/// space over the sampling region, the planner built by name (RRT*, Informed RRT*, BIT*) with its
/// settings, the staged solve that grows the region, and every reported solution checked against
/// the movers and simplified. OmplPlanner::plan (ompl_planner.cpp) runs attempts and replans.

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "baselines/ompl_grid_view.hpp"
#include "baselines/ompl_planner.hpp"
#include "baselines/timed_path.hpp"

namespace gmaponet::baselines::detail {

using Clock = std::chrono::steady_clock;

struct Attempt {
  bool solved = false;                    // a path that meets no mover (or the static world's path)
  std::vector<core::Vec3> path;           // the best such path, simplified when settings ask for it
  std::optional<MoverConflict> conflict;  // no such path: where the planner's last one met a mover
  std::uint64_t iterations = 0;
  double tree_size = 0.0;
  double raw_cost_m = 0.0;       // length of `path` before simplification
  int region_stages = 0;         // sampling-region stages run
  double region_fraction = 1.0;  // volume of the last region / the map's
};

struct AttemptLimits {
  std::uint32_t seed = 1;
  bool from_goal = false;  // the tree is rooted at the goal (OMPL's start state is the query's goal)
  Clock::time_point deadline;
  std::uint64_t iteration_cap = 0;  // 0: none
  double threshold_m = std::numeric_limits<double>::infinity();
};

// Where an attempt reports each improvement of the path that would be returned.
struct ProgressLog {
  Clock::time_point t_begin;
  std::vector<core::ProgressSample>* samples = nullptr;

  void record(double length_m) const {
    if (!samples->empty() && !(length_m < samples->back().length_m)) return;
    samples->push_back({std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count(), length_m});
  }
};

// One search from scratch. With the query region, it starts in the region of `*region_ratio` and
// grows it in place (the planner keeps its tree) each time a stage ends without a path;
// `*region_ratio` is left at the last region's ratio.
Attempt runAttempt(const GridView& view, const TimedPathChecker& checker, const core::Vec3& start,
                   const core::Vec3& goal, double t0, const OmplSettings& s, const AttemptLimits& limits,
                   const ProgressLog& progress, double* region_ratio, std::uint64_t* motion_checks);

}  // namespace gmaponet::baselines::detail
