#pragma once
/// @file A trajectory prepared for export: local and WGS84 coordinates, times, speeds and the home
/// point, and its own JSON form (trajectory.json), which the `export` command reads back.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/export/geo_frame.hpp"
#include "core/trajectory.hpp"
#include "core/uav.hpp"
#include "core/world.hpp"

namespace gmaponet::core::io {

/// One exported waypoint.
struct TrackPoint {
  double t_s = 0.0;             ///< arrival time, seconds since the plan started
  Vec3 local_m = Vec3::Zero();  ///< local ENU frame, metres
  GeoPoint geo;                 ///< WGS84 of local_m
  /// Speed of the segment that starts here, m/s (the last point repeats the last segment's); 0 when
  /// the vehicle hovers here until the next point's time (the next point is the same place).
  double speed_mps = 0.0;
};

/// Mission actions besides following the points: what a delivery sortie adds to a flight (the legs
/// of `plan` have none).
struct MissionActions {
  /// Take off from home to the first point (NAV_TAKEOFF there instead of a waypoint).
  bool takeoff = false;
  /// Land at home's horizontal position after the last point (NAV_LAND).
  bool land = false;
  /// Points where a parcel is released (the arrival point of a drop, ascending indices).
  std::vector<std::size_t> drops;

  bool any() const { return takeoff || land || !drops.empty(); }
  friend bool operator==(const MissionActions& a, const MissionActions& b) {
    return a.takeoff == b.takeoff && a.land == b.land && a.drops == b.drops;
  }
};

/// What every flight export is written from.
struct FlightTrack {
  std::string name;                ///< scenario name (informational)
  GeoOrigin origin;                ///< geo origin of the local frame
  Vec3 home_m = Vec3::Zero();      ///< launch point: the ground under the first waypoint, local metres
  GeoPoint home;                   ///< WGS84 of home_m (row 0 of a mission; frame-3 altitudes are above it)
  double load_kg = 0.0;            ///< payload carried, kg
  double cruise_speed_mps = 10.0;  ///< the vehicle's nominal speed (QGC cruiseSpeed / hoverSpeed)
  /// True when the world is 2D: it has no altitude, so every point flies at the eq 33 corrected
  /// altitude band.min + ς · (band.max − band.min) over the terrain under it.
  bool altitude_from_eq33 = false;
  std::vector<TrackPoint> points;
  MissionActions actions;  ///< take-off, landing and drops (none for a plain leg)

  /// The flight as a core::Trajectory (local positions, segment speeds, times, load).
  Trajectory trajectory() const;
};

/// Builds the export form of a trajectory flown in `world` (its geo origin and terrain) by `uav`.
/// Throws std::invalid_argument when the trajectory has fewer than two points or an inconsistent shape.
FlightTrack makeFlightTrack(const Trajectory& trajectory, const World& world, const UavParams& uav,
                            const std::string& name = {});

/// trajectory.json: {"format": "gmaponet-trajectory", "version": 1, "name", "origin", "home", "load_kg",
/// "cruise_speed_mps", "altitude_from_eq33", "length_m", "duration_s",
/// "points": [{"t_s", "x_m", "y_m", "z_m", "lat_deg", "lon_deg", "alt_m", "speed_mps"}, …]}, and
/// "actions": {"takeoff", "land", "drops": [point indices]} when the track has any.
nlohmann::json trajectoryJson(const FlightTrack& track);

/// Parses trajectory.json. Throws core::InputError naming `source` and the field for a missing or
/// malformed field, fewer than two points, decreasing times, a negative speed, a hover (speed 0) that
/// moves, WGS84 coordinates that disagree with the local ones and the origin (by more than 1e-7
/// degrees or 1 mm), or drops that are not ascending indices of points.
FlightTrack readTrajectoryJson(const nlohmann::json& json, const std::string& source);

/// Reads and parses a trajectory.json file (InputError naming the file on any problem).
FlightTrack loadTrajectoryJson(const std::string& path);

}  // namespace gmaponet::core::io
