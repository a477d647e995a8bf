#pragma once
/// @file The logistics UAV and its flight constraints (paper eqs 33–36).
///
/// Defaults describe a DJI M350-class multirotor like the paper's test vehicle; every field can be
/// overridden from the scenario JSON.

#include <string>

namespace gmaponet::core {

/// Standard gravity, m/s².
inline constexpr double kGravity = 9.80665;

/// Vehicle parameters and flight limits. Altitudes are metres in the local frame (z up); "relative"
/// means above the terrain under the vehicle.
struct UavParams {
  double empty_mass_kg = 7.0;            ///< take-off mass without payload, kg
  double drag_coeff_ns2_m2 = 0.5;        ///< f_d: drag force = f_d · v², N·s²/m² (eq 34)
  double max_thrust_n = 120.0;           ///< F_max: total thrust the rotors can give, N (eq 34)
  double min_speed_mps = 5.0;            ///< v_min (eq 35), m/s
  double max_speed_mps = 14.0;           ///< v_max (eq 35), m/s
  double cruise_speed_mps = 10.0;        ///< nominal speed used to time coarse paths, m/s
  double max_flight_time_s = 1200.0;     ///< T_max (eq 36): 20 min
  double energy_coeff = 0.002;           ///< ρ: weight of load × distance in F (eq 32), s per (kg·m)
  double min_clearance_m = 10.0;         ///< lowest allowed height above terrain, m (eq 33)
  double rel_max_altitude_m = 120.0;     ///< hh_r,max: highest allowed height above terrain, m (eq 33)
  double abs_max_altitude_m = 500.0;     ///< hh_a,max: highest allowed altitude above z = 0, m (eq 33)
  double height_coeff = 0.5;             ///< ς in (0,1): where in the band a corrected waypoint goes (eq 33)
  double safety_radius_m = 2.0;          ///< required distance from any obstacle, m
  double max_turn_angle_deg = 60.0;      ///< largest heading change between consecutive segments, degrees
  double max_accel_mps2 = 3.0;           ///< largest along-track acceleration between segments, m/s²

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;

  friend bool operator==(const UavParams& a, const UavParams& b);
  friend bool operator!=(const UavParams& a, const UavParams& b) { return !(a == b); }
};

/// Allowed altitude band at one place (eq 33), metres above z = 0.
struct AltitudeBand {
  double min_m = 0.0;
  double max_m = 0.0;
  bool empty() const { return min_m > max_m; }
};

/// Eq 33: [terrain + min clearance, min(terrain + relative max, absolute max)].
AltitudeBand altitudeBand(const UavParams& uav, double terrain_m);

/// Eq 33 correction: an altitude inside the band is kept; one outside is moved to
/// band.min + ς · (band.max − band.min), the paper's height coefficient ς scaling the correction.
double correctAltitude(const UavParams& uav, double terrain_m, double altitude_m);

/// Total weight G of the vehicle with `load_kg` of payload, N.
double weight(const UavParams& uav, double load_kg);

/// Eq 34: thrust needed to fly level at speed v with the load: sqrt(G² + (f_d v²)²), N.
double requiredThrust(const UavParams& uav, double load_kg, double speed_mps);

/// Eq 34 solved for v: the highest speed the thrust allows with this load,
/// sqrt(sqrt(F_max² − G²) / f_d); 0 when the load alone exceeds the thrust.
double thrustSpeedLimit(const UavParams& uav, double load_kg);

/// Highest speed satisfying both eq 34 and eq 35, m/s (may be below v_min: then no speed is feasible).
double maxFeasibleSpeed(const UavParams& uav, double load_kg);

/// Speed at which the discrete planners' timing is flown: one grid move per time step, so a move of
/// L ∈ {1, √2, √3} cells takes the same step and is flown at L · cell / step. The grid speed
/// cell / step is min(cruise, v_max / √d) with d = 2 on 2D and 3 on 3D grids, so that even the
/// longest diagonal stays within v_max (eq 35); with the defaults (14 m/s) that is 9.9 m/s in 2D and
/// 8.08 m/s in 3D, above v_min.
double gridSpeed(const UavParams& uav, bool planar);

/// Duration of one discrete move on a grid of `cell_size_m` cells: cell / gridSpeed().
double defaultTimeStep(const UavParams& uav, double cell_size_m, bool planar);

/// Along-track acceleration implied by a speed change from v0 on a segment of length l0 to v1 on the
/// next segment of length l1, taken as uniform over the two half segments: |v1² − v0²| / (l0 + l1).
double transitionAcceleration(double v0_mps, double v1_mps, double l0_m, double l1_m);

}  // namespace gmaponet::core
