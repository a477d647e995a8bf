#include "core/moving_obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gmaponet::core {

void MovingObstacle::validate() const {
  if (waypoints_m.empty()) throw std::invalid_argument("moving obstacle needs at least one waypoint");
  if (!(speed_mps >= 0.0) || !std::isfinite(speed_mps))
    throw std::invalid_argument("moving obstacle speed must be >= 0");
  if (!(half_extent_m.array() > 0.0).all()) throw std::invalid_argument("moving obstacle half extents must be > 0");
  if (!std::isfinite(phase_s)) throw std::invalid_argument("moving obstacle phase must be finite");
  if (mode != MotionMode::Timed) {
    if (!times_s.empty()) throw std::invalid_argument("moving obstacle times are only for the timed mode");
    return;
  }
  if (times_s.size() != waypoints_m.size()) {
    throw std::invalid_argument("timed moving obstacle needs one time per waypoint");
  }
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (!std::isfinite(times_s[i])) throw std::invalid_argument("timed moving obstacle times must be finite");
    if (i == 0) continue;
    const double dt = times_s[i] - times_s[i - 1];
    if (dt < 0.0) throw std::invalid_argument("timed moving obstacle times must not decrease");
    const double len = (waypoints_m[i] - waypoints_m[i - 1]).norm();
    if (len > 0.0 && (dt <= 0.0 || len / dt > speed_mps * (1.0 + 1e-9) + 1e-12)) {
      throw std::invalid_argument("timed moving obstacle moves faster than its speed_mps");
    }
  }
}

MovingObstacle MovingObstacle::timed(std::vector<Vec3> waypoints, std::vector<double> times, const Vec3& half_extent) {
  MovingObstacle m;
  m.mode = MotionMode::Timed;
  m.half_extent_m = half_extent;
  for (std::size_t i = 1; i < waypoints.size() && i < times.size(); ++i) {
    const double len = (waypoints[i] - waypoints[i - 1]).norm();
    const double dt = times[i] - times[i - 1];
    if (len > 0.0 && dt > 0.0) m.speed_mps = std::max(m.speed_mps, len / dt);
  }
  m.waypoints_m = std::move(waypoints);
  m.times_s = std::move(times);
  m.validate();
  return m;
}

double MovingObstacle::cycleLength() const {
  const double open = polylineLength(waypoints_m);
  if (waypoints_m.size() < 2) return 0.0;
  if (mode == MotionMode::Timed) return open;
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

namespace {

// Timed: index i of the piece [times[i], times[i+1]] that holds t (clamped to the first and last).
std::size_t timedPiece(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t after = static_cast<std::size_t>(it - times.begin());
  return std::min(after == 0 ? 0 : after - 1, times.size() - 2);
}

// Arc lengths within one cycle at which a cyclic mover's centre changes direction, from 0 to the
// cycle length, ascending.
std::vector<double> turnArcs(const MovingObstacle& m) {
  const auto& w = m.waypoints_m;
  std::vector<double> cum{0.0};
  for (std::size_t i = 1; i < w.size(); ++i) cum.push_back(cum.back() + (w[i] - w[i - 1]).norm());
  if (m.mode == MotionMode::Loop) {
    cum.push_back(cum.back() + (w.front() - w.back()).norm());
    return cum;
  }
  const double open = cum.back();
  std::vector<double> arcs = cum;
  for (auto it = cum.rbegin() + 1; it != cum.rend(); ++it) arcs.push_back(2.0 * open - *it);
  return arcs;
}

}  // namespace

Vec3 MovingObstacle::positionAt(double t_s) const {
  if (mode == MotionMode::Timed) {
    if (waypoints_m.size() == 1 || t_s <= times_s.front()) return waypoints_m.front();
    if (t_s >= times_s.back()) return waypoints_m.back();
    const std::size_t i = timedPiece(times_s, t_s);
    const double dt = times_s[i + 1] - times_s[i];
    if (dt <= 0.0) return waypoints_m[i + 1];
    return waypoints_m[i] + (waypoints_m[i + 1] - waypoints_m[i]) * ((t_s - times_s[i]) / dt);
  }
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

Vec3 MovingObstacle::velocityAt(double t_s) const {
  if (mode == MotionMode::Timed) {
    if (waypoints_m.size() == 1 || t_s < times_s.front() || t_s >= times_s.back()) return Vec3::Zero();
    const std::size_t i = timedPiece(times_s, t_s);
    const double dt = times_s[i + 1] - times_s[i];
    return dt > 0.0 ? Vec3((waypoints_m[i + 1] - waypoints_m[i]) / dt) : Vec3::Zero();
  }
  const double cycle = cycleLength();
  if (cycle <= 0.0 || speed_mps <= 0.0) return Vec3::Zero();
  double s = std::fmod((t_s + phase_s) * speed_mps, cycle);
  if (s < 0.0) s += cycle;
  const bool forward = mode == MotionMode::Loop || s <= 0.5 * cycle;
  const double arc = forward ? s : cycle - s;
  const std::size_t n = waypoints_m.size();
  const std::size_t segments = mode == MotionMode::Loop ? n : n - 1;
  double along = arc;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3 d = waypoints_m[(i + 1) % n] - waypoints_m[i];
    const double seg = d.norm();
    if (along <= seg) return seg > 0.0 ? Vec3((forward ? 1.0 : -1.0) * speed_mps * d / seg) : Vec3::Zero();
    along -= seg;
  }
  return Vec3::Zero();
}

std::vector<double> MovingObstacle::breakTimes(double t0_s, double t1_s) const {
  std::vector<double> out;
  double last = t0_s;
  if (mode == MotionMode::Timed) {
    for (double t : times_s) {
      if (t > last && t < t1_s) {
        out.push_back(t);
        last = t;
      }
    }
    return out;
  }
  const double cycle = cycleLength();
  if (!(cycle > 0.0 && speed_mps > 0.0 && t1_s > t0_s)) return out;
  const std::vector<double> arcs = turnArcs(*this);
  const double s0 = (t0_s + phase_s) * speed_mps;
  const double s1 = (t1_s + phase_s) * speed_mps;
  for (double k = std::floor(s0 / cycle); k * cycle <= s1; k += 1.0) {
    for (double arc : arcs) {
      const double s = k * cycle + arc;
      if (s > s0 && s < s1) {
        const double t = s / speed_mps - phase_s;
        if (t > last) {
          out.push_back(t);
          last = t;
        }
      }
    }
  }
  return out;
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
  return boxOverlapsCell(positionAt(t_s), half_extent_m, c, cell_size_m);
}

bool boxOverlapsCell(const Vec3& center_m, const Vec3& half_extent_m, const Cell& c, double cell_size_m) {
  const Vec3 cell_center((c.x + 0.5) * cell_size_m, (c.y + 0.5) * cell_size_m, (c.z + 0.5) * cell_size_m);
  const Vec3 d = (cell_center - center_m).cwiseAbs();
  return (d.array() < (half_extent_m.array() + 0.5 * cell_size_m)).all();
}

}  // namespace gmaponet::core
