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
inline constexpr int kMavCmdNavLand = 21;             ///< MAV_CMD_NAV_LAND
inline constexpr int kMavCmdNavTakeoff = 22;          ///< MAV_CMD_NAV_TAKEOFF
inline constexpr int kMavCmdDoChangeSpeed = 178;      ///< MAV_CMD_DO_CHANGE_SPEED
inline constexpr int kMavCmdDoGripper = 211;          ///< MAV_CMD_DO_GRIPPER (param 1 gripper, param 2 action)
inline constexpr int kGripperActionRelease = 0;       ///< GRIPPER_ACTION_RELEASE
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

/// One mission item, in the order both mission formats share (home is not an item).
struct MissionItem {
  int frame = 0;
  int command = 0;
  double params[4] = {0.0, 0.0, 0.0, 0.0};  ///< param 1–4 (the .plan writes param 4 of positioned items as null)
  double lat = 0.0;                         ///< degrees (positioned items)
  double lon = 0.0;
  double alt = 0.0;  ///< metres above home (frame 3)
  bool has_position = false;
};

/// The items of the mission of `track` (the content of mission.waypoints after its home row):
///   - NAV_WAYPOINT (16, frame 3) at every point, P1 the hold time where the track hovers there
///     (consecutive hover points are one waypoint), P2 the acceptance radius;
///   - DO_CHANGE_SPEED (178, frame 2, P1 = 1 ground speed, P2 m/s, P3 −1 throttle unchanged) after the
///     waypoint where the planned speed changes, so that it holds for the leg that starts there;
///   - with actions.takeoff, NAV_TAKEOFF (22) at the first point instead of its waypoint (a hold there
///     follows as a waypoint); with actions.land, NAV_LAND (21) at home's latitude and longitude,
///     altitude 0, after the last point;
///   - at each drop point, the arrival waypoint (hold 0), then the point again with the hold time of
///     the track there, then DO_GRIPPER (211, frame 2, P1 = 1 gripper, P2 = 0 release). The repeated
///     waypoint makes the release happen at the drop point under both mission engines: ArduPilot
///     starts the DO items that follow a NAV item when that NAV item starts (so the gripper opens as
///     the hold at the drop point begins), PX4 runs them when the mission reaches them (as the hold
///     ends, before leaving). A DO_GRIPPER right after the arrival waypoint would open the gripper
///     on ArduPilot as the vehicle starts towards the drop point.
std::vector<MissionItem> missionItems(const FlightTrack& track, const MissionSettings& settings = {});

/// A mission read back from a file: home and the items.
struct MissionFile {
  GeoPoint home;
  std::vector<MissionItem> items;
};

/// Parses mission.waypoints (QGC WPL 110). Throws core::InputError naming `source` and the line for
/// a missing header, a row without 12 tab-separated fields, a non-number, or an index out of order.
MissionFile readMissionWaypoints(const std::string& text, const std::string& source);

/// Parses mission.plan (QGroundControl). Throws core::InputError naming `source` and the field.
MissionFile readMissionPlan(const nlohmann::json& plan, const std::string& source);

/// trajectory.csv: "t_s,x_m,y_m,z_m,lat_deg,lon_deg,alt_m,speed_mps", one row per waypoint.
std::string trajectoryCsv(const FlightTrack& track);

/// mission.waypoints (QGC WPL 110): header "QGC WPL 110", then tab-separated rows
/// INDEX CURRENT_WP COORD_FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE. Row 0 is home (frame 0,
/// absolute altitude); the rows after it are missionItems().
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
