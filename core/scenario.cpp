#include "core/scenario.hpp"

namespace gmaponet::core {

bool operator==(const Scenario& a, const Scenario& b) {
  return a.name == b.name && a.world == b.world && a.start == b.start && a.goal == b.goal && a.uav == b.uav &&
         a.load_kg == b.load_kg;
}

void blockOutsideAltitudeBand(VoxelGrid& grid, const std::vector<double>& terrain_m, const UavParams& uav) {
  for (int y = 0; y < grid.ny(); ++y) {
    for (int x = 0; x < grid.nx(); ++x) {
      const double ground = terrain_m.empty() ? 0.0 : terrain_m[static_cast<std::size_t>(y) * grid.nx() + x];
      const AltitudeBand band = altitudeBand(uav, ground);
      for (int z = 0; z < grid.nz(); ++z) {
        const double altitude = grid.center({x, y, z}).z();
        if (altitude < band.min_m || altitude > band.max_m) grid.setOccupied({x, y, z});
      }
    }
  }
}

}  // namespace gmaponet::core
