#include "opt/mover_motion.hpp"

#include <cmath>

namespace gmaponet::opt {

namespace {

// Mirrors core's pointAlong and returns the unit direction of the segment it lands on.
core::Vec3 alongWithDirection(const std::vector<core::Vec3>& pts, double s, bool closed, core::Vec3* unit) {
  const std::size_t n = pts.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const core::Vec3& a = pts[i];
    const core::Vec3& b = pts[(i + 1) % n];
    const double seg = (b - a).norm();
    if (s <= seg) {
      *unit = seg > 0.0 ? core::Vec3((b - a) / seg) : core::Vec3::Zero();
      return seg > 0.0 ? core::Vec3(a + (b - a) * (s / seg)) : a;
    }
    s -= seg;
  }
  *unit = core::Vec3::Zero();
  return closed ? pts.front() : pts.back();
}

}  // namespace

MoverState moverState(const core::MovingObstacle& mover, double t_s) {
  MoverState st;
  if (mover.mode == core::MotionMode::Timed) {
    st.position_m = mover.positionAt(t_s);
    st.velocity_mps = mover.velocityAt(t_s);
    return st;
  }
  const double cycle = mover.cycleLength();
  if (cycle <= 0.0 || mover.speed_mps <= 0.0) {
    st.position_m = mover.waypoints_m.front();
    return st;
  }
  double s = std::fmod((t_s + mover.phase_s) * mover.speed_mps, cycle);
  if (s < 0.0) s += cycle;
  core::Vec3 unit;
  if (mover.mode == core::MotionMode::PingPong) {
    const double half = 0.5 * cycle;
    const bool forward = s <= half;
    st.position_m = alongWithDirection(mover.waypoints_m, forward ? s : cycle - s, false, &unit);
    st.velocity_mps = (forward ? 1.0 : -1.0) * mover.speed_mps * unit;
  } else {
    st.position_m = alongWithDirection(mover.waypoints_m, s, true, &unit);
    st.velocity_mps = mover.speed_mps * unit;
  }
  return st;
}

}  // namespace gmaponet::opt
