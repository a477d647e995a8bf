#pragma once
/// @file Flight exports that ground-control software and GIS tools load: CSV, trajectory JSON,
/// QGC WPL 110 (mission.waypoints), QGroundControl .plan and GeoJSON.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/export/flight_track.hpp"

namespace gmaponet::core::io {

/// MAVLink command and frame numbers used in the mission files.
inline constexpr int kMavCmdNavWaypoint = 16;         ///< MAV_CMD_NAV_WAYPOINT
inline constexpr int kMavCmdDoChangeSpeed = 178;      ///< MAV_CMD_DO_CHANGE_SPEED
inline constexpr int kMavFrameGlobal = 0;             ///< MAV_FRAME_GLOBAL (altitude above the datum)
inline constexpr int kMavFrameMission = 2;            ///< MAV_FRAME_MISSION (item without coordinates)
inline constexpr int kMavFrameGlobalRelativeAlt = 3;  ///< MAV_FRAME_GLOBAL_RELATIVE_ALT (altitude above home)
inline constexpr int kMavSpeedTypeGround = 1;         ///< DO_CHANGE_SPEED param 1: ground speed
inline constexpr int kMavAutopilotPx4 = 12;           ///< MAV_AUTOPILOT_PX4 (QGC firmwareType)
inline constexpr int kMavTypeQuadrotor = 2;           ///< MAV_TYPE_QUADROTOR (QGC vehicleType)

/// Options of the mission writers.
struct MissionSettings {
  /// Acceptance radius of every waypoint (NAV_WAYPOINT param 2), metres; ≤ 0: a quarter of the
  /// shortest segment, at most 5 m, so that consecutive waypoints' spheres never overlap.
  double acceptance_radius_m = 0.0;
  /// A DO_CHANGE_SPEED item is written where the planned speed differs from the last commanded one
  /// by more than this, m/s (and always once before the first leg).
  double speed_change_threshold_mps = 0.05;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The acceptance radius the writers use for this track, metres.
double acceptanceRadius(const FlightTrack& track, const MissionSettings& settings);

/// trajectory.csv: "t_s,x_m,y_m,z_m,lat_deg,lon_deg,alt_m,speed_mps", one row per waypoint.
std::string trajectoryCsv(const FlightTrack& track);

/// mission.waypoints (QGC WPL 110): header "QGC WPL 110", then tab-separated rows
/// INDEX CURRENT_WP COORD_FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE. Row 0 is home (frame 0,
/// absolute altitude); every waypoint is NAV_WAYPOINT (16) in frame 3 (altitude above home) with the
/// acceptance radius in P2 and, where the plan hovers, the hover time in P1 (hold, seconds; the
/// repeated point is not written twice); DO_CHANGE_SPEED (178, frame 2, P1 = 1 ground speed, P2 = m/s, P3 = −1
/// throttle unchanged) follows the waypoint where the planned speed changes, so it holds for the leg
/// that starts there.
std::string missionWaypoints(const FlightTrack& track, const MissionSettings& settings = {});

/// mission.plan (QGroundControl): fileType "Plan", version 1, groundStation, mission {version 2,
/// firmwareType, vehicleType, cruiseSpeed, hoverSpeed, globalPlanAltitudeMode, plannedHomePosition,
/// items of SimpleItem in the same order as mission.waypoints}, empty geoFence and rallyPoints.
nlohmann::json missionPlan(const FlightTrack& track, const MissionSettings& settings = {});

/// trajectory.geojson: a FeatureCollection with the LineString of [lon, lat, alt] and Point features
/// "start" and "goal" (RFC 7946 order: longitude first).
nlohmann::json trajectoryGeoJson(const FlightTrack& track);

/// The export formats the CLI offers.
enum class FlightFormat { Csv, Json, Qgc, Plan, GeoJson };

/// "csv", "json", "qgc", "plan", "geojson".
std::string toString(FlightFormat format);
/// File name of a format: trajectory.csv, trajectory.json, mission.waypoints, mission.plan, trajectory.geojson.
std::string fileName(FlightFormat format);
/// Parses a comma-separated list such as "csv,json,qgc" (duplicates dropped, order kept); "all" means
/// every format. Throws core::InputError("command line", `option`, …) naming an unknown entry.
std::vector<FlightFormat> parseFlightFormats(const std::string& list, const std::string& option);

/// Renders the files of the given formats: (file name, content) pairs in the order asked.
std::vector<std::pair<std::string, std::string>> renderFlightFiles(const FlightTrack& track,
                                                                   const std::vector<FlightFormat>& formats,
                                                                   const MissionSettings& settings = {});

}  // namespace gmaponet::core::io
