#include "core/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace gmaponet::core {

Trajectory Trajectory::constantSpeed(std::vector<Vec3> points, double speed_mps, double load_kg, double start_time_s) {
  Trajectory t;
  t.positions_m = std::move(points);
  t.speeds_mps.assign(t.segmentCount(), speed_mps);
  t.load_kg = load_kg;
  t.times_s.assign(1, start_time_s);
  t.retime();
  return t;
}

void Trajectory::retime() {
  const std::vector<double> old = times_s;
  const double t0 = times_s.empty() ? 0.0 : times_s.front();
  times_s.assign(positions_m.size(), t0);
  for (std::size_t i = 0; i < segmentCount(); ++i) {
    const double hover = old.size() == positions_m.size() ? old[i + 1] - old[i] : 0.0;
    times_s[i + 1] = times_s[i] + (isHover(i) ? hover : segmentLength(i) / speeds_mps[i]);
  }
}

Vec3 Trajectory::positionAt(double t_s) const {
  if (positions_m.empty()) return Vec3::Zero();
  if (positions_m.size() == 1 || t_s <= times_s.front()) return positions_m.front();
  if (t_s >= times_s.back()) return positions_m.back();
  const auto it = std::upper_bound(times_s.begin(), times_s.end(), t_s);
  const auto i = static_cast<std::size_t>(it - times_s.begin()) - 1;
  const double dt = times_s[i + 1] - times_s[i];
  const double a = dt > 0.0 ? (t_s - times_s[i]) / dt : 1.0;
  return positions_m[i] + a * (positions_m[i + 1] - positions_m[i]);
}

void Trajectory::validateShape() const {
  if (speeds_mps.size() != segmentCount()) throw std::invalid_argument("trajectory needs one speed per segment");
  if (times_s.size() != positions_m.size()) throw std::invalid_argument("trajectory needs one time per waypoint");
  for (std::size_t i = 0; i < speeds_mps.size(); ++i) {
    const double v = speeds_mps[i];
    if (v == 0.0) {
      if (segmentLength(i) > 1e-9) throw std::invalid_argument("trajectory hover segment (speed 0) must not move");
    } else if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("trajectory speeds must be > 0 (or 0 for a hover)");
    }
  }
  for (std::size_t i = 1; i < times_s.size(); ++i) {
    if (!(times_s[i] >= times_s[i - 1])) throw std::invalid_argument("trajectory times must not decrease");
  }
}

}  // namespace gmaponet::core
