#include "core/validator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/raycast.hpp"

namespace gmaponet::core {

std::string toString(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::OutOfBounds: return "out_of_bounds";
    case ViolationKind::StaticCollision: return "static_collision";
    case ViolationKind::MovingCollision: return "moving_collision";
    case ViolationKind::Clearance: return "clearance";
    case ViolationKind::AltitudeLow: return "altitude_low";
    case ViolationKind::AltitudeHigh: return "altitude_high";
    case ViolationKind::SpeedLow: return "speed_low";
    case ViolationKind::SpeedHigh: return "speed_high";
    case ViolationKind::Thrust: return "thrust";
    case ViolationKind::FlightTime: return "flight_time";
    case ViolationKind::TurnAngle: return "turn_angle";
    case ViolationKind::Acceleration: return "acceleration";
    case ViolationKind::Timing: return "timing";
  }
  return "unknown";
}

std::size_t ValidationReport::count(ViolationKind kind) const {
  return static_cast<std::size_t>(
      std::count_if(violations.begin(), violations.end(), [&](const Violation& v) { return v.kind == kind; }));
}

std::string ValidationReport::brief() const {
  if (ok()) return "ok";
  std::map<std::string, int> counts;
  for (const auto& v : violations) ++counts[toString(v.kind)];
  std::ostringstream os;
  bool first = true;
  for (const auto& [name, n] : counts) {
    os << (first ? "" : ", ") << n << " " << name;
    first = false;
  }
  return os.str();
}

namespace {

std::string fmtPoint(const Vec3& p) {
  std::ostringstream os;
  os.precision(6);
  os << '(' << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

// Adds violations, merging consecutive samples of the same kind on the same segment into one entry
// that keeps the first place and the worst value.
class Collector {
 public:
  explicit Collector(ValidationReport& report) : report_(report) {}

  void add(ViolationKind kind, std::size_t segment, double t, const Vec3& where, double value, double limit,
           bool higher_is_worse, const std::string& what) {
    for (auto it = report_.violations.rbegin(); it != report_.violations.rend() && it->segment == segment; ++it) {
      if (it->kind == kind) {
        if (higher_is_worse ? value > it->value : value < it->value) it->value = value;
        return;
      }
    }
    report_.violations.push_back({kind, segment, t, where, value, limit, what});
  }

 private:
  ValidationReport& report_;
};

struct GeometryPass {
  const World& world;
  const ValidatorSettings& settings;
  const UavParams* uav;  // altitude checks only when given
  ValidationReport& report;

  void run(const std::vector<Vec3>& pts, const std::vector<double>& times) {
    Collector out(report);
    const VoxelGrid& grid = world.grid();
    const double cs = grid.cellSize();
    const double spacing = settings.sample_spacing_m > 0.0 ? settings.sample_spacing_m : 0.25 * cs;
    const double cap = settings.clearance_cap_m > 0.0 ? settings.clearance_cap_m
                                                      : std::max(2.0 * cs, 2.0 * settings.safety_radius_m);
    const double tol = settings.tolerance;
    const bool timed = times.size() == pts.size() && !times.empty();
    const bool altitude = uav != nullptr && settings.check_altitude && !grid.is2D();
    const Vec3 extent = grid.extent();
    report.min_static_clearance_m = cap;
    report.min_moving_clearance_m = std::numeric_limits<double>::infinity();

    auto check_sample = [&](std::size_t seg, const Vec3& p, double t) {
      ++report.samples;
      if ((p.array() < -tol).any() || (p.array() > extent.array() + tol).any()) {
        out.add(ViolationKind::OutOfBounds, seg, t, p, 0.0, 0.0, true, "leaves the map at " + fmtPoint(p));
        return;
      }
      const double clear = world.staticClearance(p, cap);
      report.min_static_clearance_m = std::min(report.min_static_clearance_m, clear);
      if (settings.safety_radius_m > 0.0 && clear + tol < settings.safety_radius_m && clear > 0.0) {
        out.add(ViolationKind::Clearance, seg, t, p, clear, settings.safety_radius_m, false,
                "static clearance below the safety radius at " + fmtPoint(p));
      }
      if (timed && world.hasMovers()) {
        const double mc = world.movingClearance(p, t);
        report.min_moving_clearance_m = std::min(report.min_moving_clearance_m, mc);
        if (mc <= settings.safety_radius_m - tol || mc <= 0.0) {
          out.add(ViolationKind::MovingCollision, seg, t, p, mc, settings.safety_radius_m, false,
                  "inside a moving obstacle at t = " + std::to_string(t) + " s, " + fmtPoint(p));
        }
      }
      if (altitude) {
        const AltitudeBand band = altitudeBand(*uav, world.terrainAt(p));
        if (p.z() < band.min_m - tol) {
          out.add(ViolationKind::AltitudeLow, seg, t, p, p.z(), band.min_m, false,
                  "below the altitude band (eq 33) at " + fmtPoint(p));
        } else if (p.z() > band.max_m + tol) {
          out.add(ViolationKind::AltitudeHigh, seg, t, p, p.z(), band.max_m, true,
                  "above the altitude band (eq 33) at " + fmtPoint(p));
        }
      }
    };

    if (pts.size() == 1) check_sample(0, pts[0], timed ? times[0] : 0.0);
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec3& a = pts[i];
      const Vec3& b = pts[i + 1];
      forEachCellOnSegment(grid, a, b, [&](const Cell& c) {
        if (grid.inBounds(c) && grid.occupied(c)) {
          out.add(ViolationKind::StaticCollision, i, timed ? times[i] : 0.0, grid.center(c), 0.0, 0.0, true,
                  "segment " + std::to_string(i) + " passes through occupied cell (" + std::to_string(c.x) + ", " +
                      std::to_string(c.y) + ", " + std::to_string(c.z) + ")");
        }
        return true;
      });
      const double len = (b - a).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
      for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        const double t = timed ? times[i] + s * (times[i + 1] - times[i]) : 0.0;
        check_sample(i, a + s * (b - a), t);
      }
    }
  }
};

}  // namespace

ValidationReport validatePath(const World& world, const std::vector<Vec3>& waypoints_m,
                              const std::vector<double>& times_s, const ValidatorSettings& settings) {
  ValidationReport report;
  if (!times_s.empty() && times_s.size() != waypoints_m.size()) {
    report.violations.push_back({ViolationKind::Timing, 0, 0.0, Vec3::Zero(), static_cast<double>(times_s.size()),
                                 static_cast<double>(waypoints_m.size()), "path times and waypoints differ in number"});
    return report;
  }
  GeometryPass{world, settings, nullptr, report}.run(waypoints_m, times_s);
  return report;
}

ValidationReport validateTrajectory(const World& world, const Trajectory& trajectory, const UavParams& uav,
                                    ValidatorSettings settings) {
  ValidationReport report;
  try {
    trajectory.validateShape();
  } catch (const std::exception& e) {
    report.violations.push_back({ViolationKind::Timing, 0, 0.0, Vec3::Zero(), 0.0, 0.0, e.what()});
    return report;
  }
  settings.safety_radius_m = uav.safety_radius_m;
  GeometryPass{world, settings, &uav, report}.run(trajectory.positions_m, trajectory.times_s);

  Collector out(report);
  const double tol = settings.tolerance;
  const double thrust_v = thrustSpeedLimit(uav, trajectory.load_kg);
  const auto& p = trajectory.positions_m;
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i) {
    const double v = trajectory.speeds_mps[i];
    const double len = trajectory.segmentLength(i);
    const double t = trajectory.times_s[i];
    if (trajectory.isHover(i)) {  // hovering needs thrust G (eq 34 at v = 0); speed limits do not apply
      if (weight(uav, trajectory.load_kg) > uav.max_thrust_n * (1.0 + tol)) {
        out.add(ViolationKind::Thrust, i, t, p[i], weight(uav, trajectory.load_kg), uav.max_thrust_n, true,
                "the load is too heavy to hover (eq 34)");
      }
    } else if (v < uav.min_speed_mps - tol) {
      out.add(ViolationKind::SpeedLow, i, t, p[i], v, uav.min_speed_mps, false, "segment speed below v_min (eq 35)");
    }
    if (v > uav.max_speed_mps + tol) {
      out.add(ViolationKind::SpeedHigh, i, t, p[i], v, uav.max_speed_mps, true, "segment speed above v_max (eq 35)");
    }
    const double thrust = requiredThrust(uav, trajectory.load_kg, v);
    if (!trajectory.isHover(i) && thrust > uav.max_thrust_n * (1.0 + tol)) {
      out.add(ViolationKind::Thrust, i, t, p[i], thrust, uav.max_thrust_n, true,
              "load and speed need more thrust than F_max (eq 34); speed limit " + std::to_string(thrust_v) + " m/s");
    }
    const double dt = trajectory.times_s[i + 1] - trajectory.times_s[i];
    if (!trajectory.isHover(i) && std::abs(dt - len / v) > tol * std::max(1.0, dt)) {
      out.add(ViolationKind::Timing, i, t, p[i], dt, len / v, true, "segment duration disagrees with length / speed");
    }
    if (i + 1 < trajectory.segmentCount()) {
      const double len_next = trajectory.segmentLength(i + 1);
      const double accel = transitionAcceleration(v, trajectory.speeds_mps[i + 1], len, len_next);
      if (accel > uav.max_accel_mps2 + tol) {
        out.add(ViolationKind::Acceleration, i + 1, trajectory.times_s[i + 1], p[i + 1], accel, uav.max_accel_mps2,
                true, "speed change between segments exceeds the acceleration limit");
      }
      if (len > 0.0 && len_next > 0.0) {
        const Vec3 u = (p[i + 1] - p[i]) / len;
        const Vec3 w = (p[i + 2] - p[i + 1]) / len_next;
        const double angle = std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180.0 / M_PI;
        if (angle > uav.max_turn_angle_deg + 1e-6) {
          out.add(ViolationKind::TurnAngle, i + 1, trajectory.times_s[i + 1], p[i + 1], angle, uav.max_turn_angle_deg,
                  true, "heading change at a waypoint exceeds the turn limit");
        }
      }
    }
  }
  const double duration = trajectory.duration();
  if (duration > uav.max_flight_time_s + tol) {
    out.add(ViolationKind::FlightTime, trajectory.segmentCount(), trajectory.times_s.back(), p.back(), duration,
            uav.max_flight_time_s, true, "flight time exceeds T_max (eq 36)");
  }
  return report;
}

}  // namespace gmaponet::core
