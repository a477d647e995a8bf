#include "sim/hindsight.hpp"

#include "baselines/astar.hpp"

namespace gmaponet::sim {

HindsightOptimum hindsightOptimum(const Mission& mission, const traffic::Traffic& traffic,
                                  core::Connectivity connectivity, int max_steps) {
  baselines::AStarSettings s;
  s.connectivity = connectivity;
  s.time_aware = true;
  s.max_steps = max_steps;
  baselines::AStar astar(s);
  core::MoverTimeline realised = traffic.timeline(*mission.world);
  core::PlanResult r = astar.plan(*mission.world, {mission.start, mission.goal, 0.0}, realised);
  HindsightOptimum out;
  out.status = r.status;
  if (r.status != core::PlanStatus::Success) return out;
  out.length_m = r.length_m;
  out.steps = static_cast<int>(r.cells.size()) - 1;
  out.cells = std::move(r.cells);
  return out;
}

}  // namespace gmaponet::sim
