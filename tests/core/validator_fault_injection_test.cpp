// Property test of the validator: random valid trajectories, each violation class
// injected at a random place with a size just above the tolerance, must be reported with the right
// class (and at the right segment where the class has one); the untouched trajectories must pass.
//
// The world is 30 x 30 x 16 cells of 10 m over flat terrain 50 m high; trajectories fly 35-50 m above
// it (the eq 33 band is [75, 110] m with the vehicle below) at a constant 9.5 m/s, in 8-16 segments of
// 15-45 m turning by at most ~26 degrees. Each class gets a vehicle whose *other* limits cannot be
// tripped by its injection (e.g. a loose acceleration limit when a speed is raised), and the control
// trajectory is checked under that same vehicle.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <set>
#include <string>

#include "core/validator.hpp"

namespace gmaponet::core {
namespace {

constexpr double kCell = 10.0;
constexpr int kNx = 30, kNy = 30, kNz = 16;
constexpr double kGround = 50.0;
constexpr int kTrialsPerClass = 100;

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uniformInt(Rng& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
// A size just above the tolerance: log-uniform in [lo, hi].
double justAbove(Rng& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

UavParams baseVehicle() {
  UavParams u;
  u.min_clearance_m = 25.0;
  u.rel_max_altitude_m = 60.0;
  u.abs_max_altitude_m = 500.0;
  u.safety_radius_m = 2.0;
  u.cruise_speed_mps = 9.5;
  u.max_accel_mps2 = 100.0;  // the acceleration class lowers it
  return u;
}

World makeWorld(std::vector<double> terrain = {}, std::vector<MovingObstacle> movers = {},
                const std::vector<Cell>& blocked = {}) {
  if (terrain.empty()) terrain.assign(static_cast<std::size_t>(kNx) * kNy, kGround);
  VoxelGrid g(kNx, kNy, kNz, kCell);
  for (const Cell& c : blocked) g.setOccupied(c);
  return World(std::move(g), std::move(terrain), std::move(movers), {}, 1.0);
}

// A random flight inside the map, in the altitude band, turning gently, at 9.5 m/s.
Trajectory randomTrajectory(Rng& rng, double load_kg) {
  while (true) {
    std::vector<Vec3> pts{{uniform(rng, 80, 220), uniform(rng, 80, 220), uniform(rng, 88, 97)}};
    double heading = uniform(rng, -M_PI, M_PI);
    const int n = uniformInt(rng, 8, 16);
    bool inside = true;
    for (int i = 0; i < n && inside; ++i) {
      heading += uniform(rng, -25.0, 25.0) * M_PI / 180.0;
      const double len = uniform(rng, 15.0, 45.0);
      const Vec3& a = pts.back();
      double dz = uniform(rng, -0.08, 0.08) * len;
      if (a.z() + dz < 86.0 || a.z() + dz > 99.0) dz = -dz;
      const Vec3 b = a + Vec3(len * std::cos(heading), len * std::sin(heading), dz);
      inside = b.x() > 40 && b.x() < 260 && b.y() > 40 && b.y() < 260;
      pts.push_back(b);
    }
    if (inside) return Trajectory::constantSpeed(pts, 9.5, load_kg);
  }
}

// The validator's samples (a quarter cell apart along every segment) with their segment and time.
struct Sample {
  Vec3 p;
  double t;
  std::size_t segment;
};
std::vector<Sample> samples(const Trajectory& tr) {
  std::vector<Sample> out;
  for (std::size_t i = 0; i < tr.segmentCount(); ++i) {
    const Vec3& a = tr.positions_m[i];
    const Vec3& b = tr.positions_m[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * kCell))));
    for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      out.push_back({a + s * (b - a), tr.times_s[i] + s * (tr.times_s[i + 1] - tr.times_s[i]), i});
    }
  }
  return out;
}

// Distance from p to an axis-aligned box [lo, hi] (0 inside), computed here, not by the library.
double boxDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}
Vec3 cellLo(const Cell& c) {
  return Vec3(c.x, c.y, c.z) * kCell;
}
Vec3 cellHi(const Cell& c) {
  return Vec3(c.x + 1, c.y + 1, c.z + 1) * kCell;
}

// Closest point of segment [a, b] to a box (the distance is convex along the segment).
double segmentParamClosestToBox(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  double l = 0.0, r = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double m1 = l + (r - l) / 3, m2 = r - (r - l) / 3;
    if (boxDistance(a + m1 * (b - a), lo, hi) < boxDistance(a + m2 * (b - a), lo, hi))
      r = m2;
    else
      l = m1;
  }
  return 0.5 * (l + r);
}

void translate(Trajectory& tr, const Vec3& d) {
  for (auto& p : tr.positions_m) p += d;
}

// Solves f(x) = target for x in [lo, hi] by bisection (f continuous, f(lo) and f(hi) on either side).
double bisect(const std::function<double(double)>& f, double lo, double hi, double target) {
  const bool rising = f(hi) > f(lo);
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (lo + hi);
    ((f(m) < target) == rising ? lo : hi) = m;
  }
  return rising ? hi : lo;  // the side just past the target
}

// One injected fault: the world, vehicle and trajectory that carry it, the class it must be reported
// as, the segment it must be reported at (npos: any), and the classes it implies by construction.
struct Injected {
  World world;
  UavParams uav;
  Trajectory control;  // the untouched trajectory (same world without the fault where the fault is the world)
  World control_world;
  Trajectory faulty;
  ViolationKind kind;
  std::size_t segment = std::string::npos;
  std::set<ViolationKind> implied;
};

using Injector = std::function<bool(Rng&, Injected&)>;

// Picks a cell a few metres off a random sample of the flight, clear of the whole flight.
bool nearbyCell(Rng& rng, const Trajectory& tr, Cell& cell, std::size_t& segment, double& param) {
  const auto ss = samples(tr);
  const Sample& s = ss[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(ss.size()) - 1))];
  const double az = uniform(rng, -M_PI, M_PI), el = uniform(rng, -0.6, 0.6);
  const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Vec3 q = s.p + 8.0 * dir;
  cell = {static_cast<int>(std::floor(q.x() / kCell)), static_cast<int>(std::floor(q.y() / kCell)),
          static_cast<int>(std::floor(q.z() / kCell))};
  for (const auto& o : ss) {
    if (boxDistance(o.p, cellLo(cell), cellHi(cell)) < 3.0) return false;
  }
  segment = s.segment;
  const Vec3& a = tr.positions_m[segment];
  const Vec3& b = tr.positions_m[segment + 1];
  param = segmentParamClosestToBox(a, b, cellLo(cell), cellHi(cell));
  return true;
}

Injected base(Rng& rng, double load_kg, const UavParams& uav) {
  Injected in{makeWorld(),       uav, randomTrajectory(rng, load_kg), makeWorld(), {}, ViolationKind::Timing,
              std::string::npos, {}};
  in.faulty = in.control;
  return in;
}

const std::vector<std::pair<std::string, Injector>>& injectors() {
  static const std::vector<std::pair<std::string, Injector>> all = {
      {"static_collision",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         Cell c;
         std::size_t seg;
         double s;
         if (!nearbyCell(rng, in.control, c, seg, s)) return false;
         // Move the flight towards the cell until segment `seg` enters it by depth ε.
         const Vec3& a = in.control.positions_m[seg];
         const Vec3 p = a + s * (in.control.positions_m[seg + 1] - a);
         const Vec3 q = p.cwiseMax(cellLo(c)).cwiseMin(cellHi(c));
         const double d = (q - p).norm();
         translate(in.faulty, (q - p) / d * (d + justAbove(rng, 1e-4, 1e-2)));
         in.world = makeWorld({}, {}, {c});
         in.control_world = in.world;
         // The control is the flight before the shift: every sample at least 3 m from the cell.
         in.kind = ViolationKind::StaticCollision;
         in.segment = seg;
         in.implied = {ViolationKind::Clearance};  // the samples beside the cell are closer than r
         return true;
       }},
      {"clearance",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         Cell c;
         std::size_t seg;
         double s;
         if (!nearbyCell(rng, in.control, c, seg, s)) return false;
         const Vec3& a = in.control.positions_m[seg];
         const Vec3 p = a + s * (in.control.positions_m[seg + 1] - a);
         const Vec3 q = p.cwiseMax(cellLo(c)).cwiseMin(cellHi(c));
         const Vec3 v = (q - p).normalized();
         // Shift the flight along v until its closest *sample* is r - ε from the cell.
         const auto closest = [&](double t) {
           Trajectory moved = in.control;
           translate(moved, t * v);
           double m = 1e9;
           for (const auto& o : samples(moved)) m = std::min(m, boxDistance(o.p, cellLo(c), cellHi(c)));
           return m;
         };
         const double r = in.uav.safety_radius_m;
         const double target = r - justAbove(rng, 1e-5, 1e-2);
         if (!(closest(0.0) > r + 0.5)) return false;
         const double t = bisect(closest, 0.0, (q - p).norm(), target);
         translate(in.faulty, t * v);
         translate(in.control, (bisect(closest, 0.0, (q - p).norm(), r + 0.5)) * v);
         in.world = makeWorld({}, {}, {c});
         in.control_world = in.world;
         in.kind = ViolationKind::Clearance;
         return true;
       }},
      {"moving_collision",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         const auto ss = samples(in.control);
         const Sample& s = ss[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(ss.size()) - 1))];
         // A 4 m box crossing the flight at speed 3-8 m/s, at the sample's time, a few metres off it.
         const double az = uniform(rng, -M_PI, M_PI);
         const Vec3 u(std::cos(az), std::sin(az), 0.0);
         const Vec3 off = Vec3(-u.y(), u.x(), 0.0) * (uniformInt(rng, 0, 1) ? 1.0 : -1.0);
         const double speed = uniform(rng, 3.0, 8.0);
         const Vec3 half = Vec3::Constant(2.0);
         const auto mover_at = [&](double shift) {
           MovingObstacle m;
           const Vec3 c = s.p + off * (8.0 - shift);
           m.waypoints_m = {c - u * (speed * s.t + 1.0), c + u * 5000.0};  // no turn-around during the flight
           m.speed_mps = speed;
           m.half_extent_m = half;
           m.phase_s = 1.0 / speed;
           return m;
         };
         const auto closest = [&](double shift) {
           const MovingObstacle m = mover_at(shift);
           double d = 1e9;
           for (const auto& o : ss) {
             const Vec3 centre = m.waypoints_m[0] + u * (speed * (o.t + m.phase_s));  // first leg
             d = std::min(d, boxDistance(o.p, centre - half, centre + half));
           }
           return d;
         };
         const double r = in.uav.safety_radius_m;
         if (!(closest(0.0) > r + 0.5)) return false;
         const double shift = bisect(closest, 0.0, 8.0, r - justAbove(rng, 1e-5, 1e-2));
         in.world = makeWorld({}, {mover_at(shift)});
         in.control_world = makeWorld({}, {mover_at(bisect(closest, 0.0, 8.0, r + 0.5))});
         in.kind = ViolationKind::MovingCollision;
         return true;
       }},
      {"altitude_low",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         const auto ss = samples(in.control);
         const Sample& s = ss[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(ss.size()) - 1))];
         const int cx = static_cast<int>(s.p.x() / kCell), cy = static_cast<int>(s.p.y() / kCell);
         double low = 1e9;
         std::size_t seg = 0;
         for (const auto& o : ss) {
           if (static_cast<int>(o.p.x() / kCell) == cx && static_cast<int>(o.p.y() / kCell) == cy && o.p.z() < low) {
             low = o.p.z();
             seg = o.segment;
           }
         }
         // Raise the ground under that column until its lowest sample is ε below the band.
         std::vector<double> terrain(static_cast<std::size_t>(kNx) * kNy, kGround);
         terrain[static_cast<std::size_t>(cy) * kNx + cx] = low - in.uav.min_clearance_m + justAbove(rng, 1e-5, 1e-2);
         in.world = makeWorld(terrain);
         in.kind = ViolationKind::AltitudeLow;
         in.segment = seg;
         return true;
       }},
      {"altitude_high",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         const auto ss = samples(in.control);
         const Sample& s = ss[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(ss.size()) - 1))];
         const int cx = static_cast<int>(s.p.x() / kCell), cy = static_cast<int>(s.p.y() / kCell);
         double high = -1e9;
         std::size_t seg = 0;
         for (const auto& o : ss) {
           if (static_cast<int>(o.p.x() / kCell) == cx && static_cast<int>(o.p.y() / kCell) == cy && o.p.z() > high) {
             high = o.p.z();
             seg = o.segment;
           }
         }
         // Lower the ground under that column until its highest sample is ε above the band.
         std::vector<double> terrain(static_cast<std::size_t>(kNx) * kNy, kGround);
         terrain[static_cast<std::size_t>(cy) * kNx + cx] =
             high - in.uav.rel_max_altitude_m - justAbove(rng, 1e-5, 1e-2);
         in.world = makeWorld(terrain);
         in.kind = ViolationKind::AltitudeHigh;
         in.segment = seg;
         return true;
       }},
      {"speed_low",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         const auto i = static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(in.faulty.segmentCount()) - 1));
         in.faulty.speeds_mps[i] = in.uav.min_speed_mps - justAbove(rng, 1e-5, 1e-2);
         in.faulty.retime();
         in.kind = ViolationKind::SpeedLow;
         in.segment = i;
         return true;
       }},
      {"speed_high",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         const auto i = static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(in.faulty.segmentCount()) - 1));
         in.faulty.speeds_mps[i] = in.uav.max_speed_mps + justAbove(rng, 1e-5, 1e-2);
         in.faulty.retime();
         in.kind = ViolationKind::SpeedHigh;
         in.segment = i;
         return true;
       }},
      {"thrust_payload",
       [](Rng& rng, Injected& in) {
         in = base(rng, 2.0, baseVehicle());  // 2 kg: the thrust allows 12.75 m/s, below v_max
         const auto i = static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(in.faulty.segmentCount()) - 1));
         const double g = weight(in.uav, 2.0);
         const double thrust = in.uav.max_thrust_n * (1.0 + 1e-6) + justAbove(rng, 1e-4, 1e-2);
         in.faulty.speeds_mps[i] = std::sqrt(std::sqrt(thrust * thrust - g * g) / in.uav.drag_coeff_ns2_m2);
         in.faulty.retime();
         in.kind = ViolationKind::Thrust;
         in.segment = i;
         return true;
       }},
      {"flight_time",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         // A hover at a random waypoint that makes the flight ε longer than T_max.
         const auto i = static_cast<std::size_t>(uniformInt(rng, 1, static_cast<int>(in.faulty.segmentCount()) - 1));
         const double hover = in.uav.max_flight_time_s - in.faulty.duration() + justAbove(rng, 1e-5, 1e-2);
         Trajectory& t = in.faulty;
         t.positions_m.insert(t.positions_m.begin() + static_cast<long>(i), t.positions_m[i]);
         t.speeds_mps.insert(t.speeds_mps.begin() + static_cast<long>(i), 0.0);
         t.times_s.insert(t.times_s.begin() + static_cast<long>(i), t.times_s[i]);
         for (std::size_t k = i + 1; k < t.times_s.size(); ++k) t.times_s[k] += hover;
         in.kind = ViolationKind::FlightTime;
         return true;
       }},
      {"turn_angle",
       [](Rng& rng, Injected& in) {
         in = base(rng, 0.0, baseVehicle());
         // Rotate the flight after waypoint i about the vertical through it until the turn there is
         // ε above the limit (lengths, speeds and times are unchanged).
         const auto i = static_cast<std::size_t>(uniformInt(rng, 1, static_cast<int>(in.faulty.segmentCount()) - 1));
         const Trajectory& c = in.control;
         const double sign = uniformInt(rng, 0, 1) ? 1.0 : -1.0;
         const auto rotated = [&](double theta) {
           Trajectory t = c;
           const Vec3 o = c.positions_m[i];
           for (std::size_t k = i + 1; k < t.positions_m.size(); ++k) {
             const Vec3 d = c.positions_m[k] - o;
             const double ct = std::cos(sign * theta), st = std::sin(sign * theta);
             t.positions_m[k] = o + Vec3(ct * d.x() - st * d.y(), st * d.x() + ct * d.y(), d.z());
           }
           return t;
         };
         const auto turn = [&](double theta) {
           const Trajectory t = rotated(theta);
           const Vec3 u = (t.positions_m[i] - t.positions_m[i - 1]).normalized();
           const Vec3 w = (t.positions_m[i + 1] - t.positions_m[i]).normalized();
           return std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180.0 / M_PI;
         };
         const double target = in.uav.max_turn_angle_deg + 1e-6 + justAbove(rng, 1e-5, 1e-2);
         if (!(turn(M_PI) > target)) return false;
         in.faulty = rotated(bisect(turn, 0.0, M_PI, target));
         for (const auto& p : in.faulty.positions_m) {
           if (p.x() < 15 || p.y() < 15 || p.x() > 285 || p.y() > 285) return false;  // left the map
         }
         in.kind = ViolationKind::TurnAngle;
         in.segment = i;
         return true;
       }},
      {"acceleration",
       [](Rng& rng, Injected& in) {
         UavParams u = baseVehicle();
         u.max_accel_mps2 = 1.0;
         in = base(rng, 0.0, u);
         // Change the speed of segment j so that its harder transition needs ε more than the limit.
         Trajectory& t = in.faulty;
         const int n = static_cast<int>(t.segmentCount());
         const auto j = static_cast<std::size_t>(uniformInt(rng, 0, n - 1));
         const double before = j > 0 ? t.segmentLength(j - 1) + t.segmentLength(j) : 1e18;
         const double after = static_cast<int>(j) + 1 < n ? t.segmentLength(j) + t.segmentLength(j + 1) : 1e18;
         const double span = std::min(before, after);
         const double dv2 = (u.max_accel_mps2 + 1e-6 + justAbove(rng, 1e-5, 1e-2)) * span;
         const double v = t.speeds_mps[j];
         const bool up = v * v + dv2 <= 13.9 * 13.9;
         if (!up && v * v - dv2 < 5.1 * 5.1) return false;
         t.speeds_mps[j] = std::sqrt(v * v + (up ? dv2 : -dv2));
         t.retime();
         in.kind = ViolationKind::Acceleration;
         in.segment = before <= after ? j : j + 1;  // reported at the waypoint between the two segments
         return true;
       }},
  };
  return all;
}

TEST(ValidatorFaultInjection, EveryClassIsDetectedAndControlsPass) {
  Rng rng(20251215);
  int total = 0;
  for (const auto& [name, inject] : injectors()) {
    int detected = 0, placed = 0, trials = 0;
    while (trials < kTrialsPerClass) {
      Injected in{makeWorld(), baseVehicle(), {}, makeWorld(), {}, ViolationKind::Timing, std::string::npos, {}};
      if (!inject(rng, in)) continue;
      ++trials;
      const ValidationReport control = validateTrajectory(in.control_world, in.control, in.uav);
      ASSERT_TRUE(control.ok()) << name << " trial " << trials << ": the untouched flight reports " << control.brief();
      const ValidationReport r = validateTrajectory(in.world, in.faulty, in.uav);
      if (r.count(in.kind) > 0) ++detected;
      bool at_segment = in.segment == std::string::npos;
      for (const auto& v : r.violations) {
        if (v.kind == in.kind && v.segment == in.segment) at_segment = true;
        EXPECT_TRUE(v.kind == in.kind || in.implied.count(v.kind) > 0)
            << name << " trial " << trials << ": also reported " << toString(v.kind) << " (" << v.what << ")";
      }
      if (at_segment) ++placed;
      EXPECT_TRUE(at_segment) << name << " trial " << trials << ": not reported at segment " << in.segment << ": "
                              << r.brief();
    }
    EXPECT_EQ(detected, kTrialsPerClass) << name;
    total += detected;
    std::printf("fault injection: %-17s detected %d / %d, at the injected segment %d / %d\n", name.c_str(), detected,
                kTrialsPerClass, placed, kTrialsPerClass);
  }
  std::printf("fault injection: %d / %zu detected in all\n", total, injectors().size() * kTrialsPerClass);
}

}  // namespace
}  // namespace gmaponet::core
