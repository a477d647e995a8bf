#include "traffic/prediction.hpp"

#include <algorithm>

namespace gmaponet::traffic {

core::World predictedWorld(const core::VoxelGrid& known, const std::vector<MoverEstimate>& movers, double time_step_s,
                           int horizon_steps, const core::GeoOrigin& origin) {
  std::vector<core::MovingObstacle> predicted;
  predicted.reserve(movers.size());
  const double horizon_s = std::max(1, horizon_steps) * time_step_s;
  for (const MoverEstimate& m : movers) {
    core::MovingObstacle p;
    p.half_extent_m = m.half_extent_m;
    const double speed = m.velocity_mps.norm();
    if (speed > 0.0) {
      p.waypoints_m = {m.position_m, m.position_m + m.velocity_mps * horizon_s};
      p.speed_mps = speed;
    } else {
      p.waypoints_m = {m.position_m};
    }
    predicted.push_back(std::move(p));
  }
  return core::World(known, {}, std::move(predicted), origin, time_step_s);
}

}  // namespace gmaponet::traffic
