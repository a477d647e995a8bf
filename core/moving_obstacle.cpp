#include "core/moving_obstacle.hpp"

#include <cmath>
#include <stdexcept>

namespace gmaponet::core {

void MovingObstacle::validate() const {
  if (waypoints_m.empty()) throw std::invalid_argument("moving obstacle needs at least one waypoint");
  if (!(speed_mps >= 0.0) || !std::isfinite(speed_mps)) throw std::invalid_argument("moving obstacle speed must be >= 0");
  if (!(half_extent_m.array() > 0.0).all()) throw std::invalid_argument("moving obstacle half extents must be > 0");
  if (!std::isfinite(phase_s)) throw std::invalid_argument("moving obstacle phase must be finite");
}

double MovingObstacle::cycleLength() const {
  const double open = polylineLength(waypoints_m);
  if (waypoints_m.size() < 2) return 0.0;
  if (mode == MotionMode::PingPong) return 2.0 * open;
  return open + (waypoints_m.back() - waypoints_m.front()).norm();
}

namespace {

// Point at arc length s along the polyline; with `closed`, the segment back to the first point is
// part of the path.
Vec3 pointAlong(const std::vector<Vec3>& pts, double s, bool closed) {
  const std::size_t n = pts.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3& a = pts[i];
    const Vec3& b = pts[(i + 1) % n];
    const double seg = (b - a).norm();
    if (s <= seg) return seg > 0.0 ? Vec3(a + (b - a) * (s / seg)) : a;
    s -= seg;
  }
  return closed ? pts.front() : pts.back();
}

}  // namespace

Vec3 MovingObstacle::positionAt(double t_s) const {
  const double cycle = cycleLength();
  if (cycle <= 0.0 || speed_mps <= 0.0) return waypoints_m.front();
  double s = std::fmod((t_s + phase_s) * speed_mps, cycle);
  if (s < 0.0) s += cycle;
  if (mode == MotionMode::PingPong) {
    const double half = 0.5 * cycle;
    return pointAlong(waypoints_m, s <= half ? s : cycle - s, false);
  }
  return pointAlong(waypoints_m, s, true);
}

bool MovingObstacle::contains(const Vec3& p, double t_s, double inflate_m) const {
  const Vec3 d = (p - positionAt(t_s)).cwiseAbs();
  return (d.array() < (half_extent_m.array() + inflate_m)).all();
}

double MovingObstacle::distance(const Vec3& p, double t_s) const {
  const Vec3 d = ((p - positionAt(t_s)).cwiseAbs() - half_extent_m).cwiseMax(0.0);
  return d.norm();
}

bool MovingObstacle::overlapsCell(const Cell& c, double cell_size_m, double t_s) const {
  const Vec3 center((c.x + 0.5) * cell_size_m, (c.y + 0.5) * cell_size_m, (c.z + 0.5) * cell_size_m);
  const Vec3 d = (center - positionAt(t_s)).cwiseAbs();
  return (d.array() < (half_extent_m.array() + 0.5 * cell_size_m)).all();
}

}  // namespace gmaponet::core
