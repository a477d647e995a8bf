#include "core/uav.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace gmaponet::core {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("uav.") + field + " " + rule);
}

}  // namespace

void UavParams::validate() const {
  require(empty_mass_kg > 0.0 && std::isfinite(empty_mass_kg), "empty_mass_kg", "must be > 0");
  require(drag_coeff_ns2_m2 > 0.0 && std::isfinite(drag_coeff_ns2_m2), "drag_coeff_ns2_m2", "must be > 0");
  require(max_thrust_n > 0.0 && std::isfinite(max_thrust_n), "max_thrust_n", "must be > 0");
  require(min_speed_mps > 0.0, "min_speed_mps", "must be > 0");
  require(max_speed_mps >= min_speed_mps && std::isfinite(max_speed_mps), "max_speed_mps", "must be >= min_speed_mps");
  require(cruise_speed_mps >= min_speed_mps && cruise_speed_mps <= max_speed_mps, "cruise_speed_mps",
          "must lie in [min_speed_mps, max_speed_mps]");
  require(max_flight_time_s > 0.0, "max_flight_time_s", "must be > 0");
  require(energy_coeff >= 0.0 && std::isfinite(energy_coeff), "energy_coeff", "must be >= 0");
  require(min_clearance_m >= 0.0, "min_clearance_m", "must be >= 0");
  require(rel_max_altitude_m > min_clearance_m, "rel_max_altitude_m", "must be > min_clearance_m");
  require(abs_max_altitude_m > 0.0, "abs_max_altitude_m", "must be > 0");
  require(height_coeff > 0.0 && height_coeff < 1.0, "height_coeff", "must lie in (0, 1)");
  require(safety_radius_m >= 0.0, "safety_radius_m", "must be >= 0");
  require(max_turn_angle_deg > 0.0 && max_turn_angle_deg <= 180.0, "max_turn_angle_deg", "must lie in (0, 180]");
  require(max_accel_mps2 > 0.0, "max_accel_mps2", "must be > 0");
}

bool operator==(const UavParams& a, const UavParams& b) {
  const auto fields = [](const UavParams& u) {
    return std::tie(u.empty_mass_kg, u.drag_coeff_ns2_m2, u.max_thrust_n, u.min_speed_mps, u.max_speed_mps,
                    u.cruise_speed_mps, u.max_flight_time_s, u.energy_coeff, u.min_clearance_m, u.rel_max_altitude_m,
                    u.abs_max_altitude_m, u.height_coeff, u.safety_radius_m, u.max_turn_angle_deg, u.max_accel_mps2);
  };
  return fields(a) == fields(b);
}

AltitudeBand altitudeBand(const UavParams& uav, double terrain_m) {
  return {terrain_m + uav.min_clearance_m, std::min(terrain_m + uav.rel_max_altitude_m, uav.abs_max_altitude_m)};
}

double correctAltitude(const UavParams& uav, double terrain_m, double altitude_m) {
  const AltitudeBand band = altitudeBand(uav, terrain_m);
  if (altitude_m >= band.min_m && altitude_m <= band.max_m) return altitude_m;
  return band.min_m + uav.height_coeff * (band.max_m - band.min_m);
}

double weight(const UavParams& uav, double load_kg) { return (uav.empty_mass_kg + load_kg) * kGravity; }

double requiredThrust(const UavParams& uav, double load_kg, double speed_mps) {
  const double g = weight(uav, load_kg);
  const double drag = uav.drag_coeff_ns2_m2 * speed_mps * speed_mps;
  return std::sqrt(g * g + drag * drag);
}

double thrustSpeedLimit(const UavParams& uav, double load_kg) {
  const double g = weight(uav, load_kg);
  const double spare = uav.max_thrust_n * uav.max_thrust_n - g * g;
  if (spare <= 0.0) return 0.0;
  return std::sqrt(std::sqrt(spare) / uav.drag_coeff_ns2_m2);
}

double maxFeasibleSpeed(const UavParams& uav, double load_kg) {
  return std::min(uav.max_speed_mps, thrustSpeedLimit(uav, load_kg));
}

double gridSpeed(const UavParams& uav, bool planar) {
  return std::min(uav.cruise_speed_mps, uav.max_speed_mps / std::sqrt(planar ? 2.0 : 3.0));
}

double defaultTimeStep(const UavParams& uav, double cell_size_m, bool planar) {
  return cell_size_m / gridSpeed(uav, planar);
}

double transitionAcceleration(double v0_mps, double v1_mps, double l0_m, double l1_m) {
  const double span = l0_m + l1_m;
  if (span <= 0.0) return 0.0;
  return std::abs(v1_mps * v1_mps - v0_mps * v0_mps) / span;
}

}  // namespace gmaponet::core
