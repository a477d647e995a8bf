// Every flight export parsed back and checked field by field against the track it was written from.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/export/flight_formats.hpp"
#include "core/export/flight_track.hpp"

namespace gmaponet {
namespace {

using core::Vec3;
using namespace core::io;

constexpr double kDegTol = 1e-7;
constexpr double kMetreTol = 1e-3;

// A 3D world with sloping terrain, so that home (the ground under the start) is not at z = 0.
core::World slopedWorld() {
  core::VoxelGrid grid(20, 20, 12, 10.0);
  std::vector<double> terrain(400);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) terrain[static_cast<std::size_t>(y * 20 + x)] = 0.5 * x + 0.25 * y;
  return core::World(std::move(grid), terrain, {}, core::GeoOrigin{47.3977, 8.5456, 488.0}, 1.0);
}

// Four legs with three different speeds and a hover of 2.5 s at the third point.
core::Trajectory sampleTrajectory() {
  core::Trajectory t;
  t.positions_m = {{15, 15, 40}, {25, 15, 42}, {35, 25, 45}, {35, 25, 45}, {45, 35, 50}, {55, 35, 50}};
  t.speeds_mps = {8.0, 8.0, 0.0, 11.5, 12.25};
  t.load_kg = 1.5;
  t.times_s = {3.0};
  for (std::size_t i = 0; i < t.speeds_mps.size(); ++i) {
    const double len = t.segmentLength(i);
    t.times_s.push_back(t.times_s.back() + (t.speeds_mps[i] == 0.0 ? 2.5 : len / t.speeds_mps[i]));
  }
  return t;
}

core::UavParams uav() {
  return core::UavParams{};
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) out.push_back(part);
  return out;
}

std::vector<std::string> lines(const std::string& s) {
  return split(s, '\n');
}

FlightTrack sampleTrack() {
  return makeFlightTrack(sampleTrajectory(), slopedWorld(), uav(), "sample");
}

TEST(FlightTrack, CarriesLocalAndGeoCoordinatesAndHome) {
  const core::World world = slopedWorld();
  const core::Trajectory traj = sampleTrajectory();
  const FlightTrack track = makeFlightTrack(traj, world, uav(), "sample");
  const GeoFrame frame(world.origin());
  ASSERT_EQ(track.points.size(), traj.positions_m.size());
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    EXPECT_EQ(p.local_m, traj.positions_m[i]);
    EXPECT_DOUBLE_EQ(p.t_s, traj.times_s[i]);
    const GeoPoint g = frame.toGeo(p.local_m);
    EXPECT_NEAR(p.geo.latitude_deg, g.latitude_deg, 1e-12);
    EXPECT_NEAR(p.geo.longitude_deg, g.longitude_deg, 1e-12);
    EXPECT_DOUBLE_EQ(p.speed_mps, traj.speeds_mps[std::min(i, traj.speeds_mps.size() - 1)]);
  }
  EXPECT_FALSE(track.altitude_from_eq33);
  EXPECT_DOUBLE_EQ(track.home_m.z(), world.terrainAt(traj.positions_m.front()));  // 0.5·1 + 0.25·1
  EXPECT_DOUBLE_EQ(track.home_m.z(), 0.75);
  EXPECT_DOUBLE_EQ(track.load_kg, 1.5);
  const core::Trajectory back = track.trajectory();
  EXPECT_EQ(back.positions_m, traj.positions_m);
  EXPECT_EQ(back.speeds_mps, traj.speeds_mps);
  EXPECT_EQ(back.times_s, traj.times_s);
}

TEST(FlightTrack, TwoDimensionalPathsFlyAtTheEq33CorrectedAltitude) {
  core::VoxelGrid grid(7, 7, 1, 100.0);
  const core::World world(std::move(grid));
  const core::Trajectory traj = core::Trajectory::constantSpeed({{50, 50, 50}, {150, 150, 50}, {250, 150, 50}}, 10.0);
  const core::UavParams u = uav();
  const FlightTrack track = makeFlightTrack(traj, world, u);
  EXPECT_TRUE(track.altitude_from_eq33);
  const core::AltitudeBand band = core::altitudeBand(u, 0.0);
  for (const auto& p : track.points) {
    EXPECT_DOUBLE_EQ(p.local_m.z(), band.min_m + u.height_coeff * (band.max_m - band.min_m));  // 65 m
  }
  EXPECT_DOUBLE_EQ(track.points[0].local_m.z(), 65.0);
}

TEST(FlightExports, CsvRowsMatchTheTrack) {
  const FlightTrack track = sampleTrack();
  const auto rows = lines(trajectoryCsv(track));
  ASSERT_EQ(rows.size(), track.points.size() + 1);
  EXPECT_EQ(rows[0], "t_s,x_m,y_m,z_m,lat_deg,lon_deg,alt_m,speed_mps");
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const auto f = split(rows[i + 1], ',');
    ASSERT_EQ(f.size(), 8u) << rows[i + 1];
    const TrackPoint& p = track.points[i];
    EXPECT_NEAR(std::stod(f[0]), p.t_s, 1e-6);
    EXPECT_NEAR(std::stod(f[1]), p.local_m.x(), kMetreTol);
    EXPECT_NEAR(std::stod(f[2]), p.local_m.y(), kMetreTol);
    EXPECT_NEAR(std::stod(f[3]), p.local_m.z(), kMetreTol);
    EXPECT_NEAR(std::stod(f[4]), p.geo.latitude_deg, kDegTol);
    EXPECT_NEAR(std::stod(f[5]), p.geo.longitude_deg, kDegTol);
    EXPECT_NEAR(std::stod(f[6]), p.geo.altitude_m, kMetreTol);
    EXPECT_NEAR(std::stod(f[7]), p.speed_mps, 1e-6);
  }
}

TEST(FlightExports, TrajectoryJsonRoundTrips) {
  const FlightTrack track = sampleTrack();
  const std::string text = trajectoryJson(track).dump(1);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["format"], "gmaponet-trajectory");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["points"].size(), track.points.size());
  for (const char* key : {"t_s", "x_m", "y_m", "z_m", "lat_deg", "lon_deg", "alt_m", "speed_mps"}) {
    EXPECT_TRUE(j["points"][0].contains(key)) << key;
  }
  const FlightTrack back = readTrajectoryJson(j, "t.json");
  EXPECT_EQ(back.name, "sample");
  EXPECT_EQ(back.origin, track.origin);
  EXPECT_DOUBLE_EQ(back.load_kg, track.load_kg);
  EXPECT_DOUBLE_EQ(back.cruise_speed_mps, track.cruise_speed_mps);
  EXPECT_EQ(back.home_m, track.home_m);
  EXPECT_NEAR(back.home.latitude_deg, track.home.latitude_deg, 1e-12);
  ASSERT_EQ(back.points.size(), track.points.size());
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    EXPECT_EQ(back.points[i].local_m, track.points[i].local_m);
    EXPECT_DOUBLE_EQ(back.points[i].t_s, track.points[i].t_s);
    EXPECT_DOUBLE_EQ(back.points[i].speed_mps, track.points[i].speed_mps);
    EXPECT_DOUBLE_EQ(back.points[i].geo.latitude_deg, track.points[i].geo.latitude_deg);
    EXPECT_DOUBLE_EQ(back.points[i].geo.longitude_deg, track.points[i].geo.longitude_deg);
    EXPECT_DOUBLE_EQ(back.points[i].geo.altitude_m, track.points[i].geo.altitude_m);
  }
}

// One parsed QGC WPL row.
struct WplRow {
  int index, current, frame, command;
  double p[4];
  double lat, lon, alt;
  int autocontinue;
};

std::vector<WplRow> parseWpl(const std::string& text) {
  const auto rows = lines(text);
  EXPECT_EQ(rows.at(0), "QGC WPL 110");
  std::vector<WplRow> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto f = split(rows[i], '\t');
    EXPECT_EQ(f.size(), 12u) << rows[i];
    if (f.size() != 12u) continue;
    WplRow r{};
    r.index = std::stoi(f[0]);
    r.current = std::stoi(f[1]);
    r.frame = std::stoi(f[2]);
    r.command = std::stoi(f[3]);
    for (int k = 0; k < 4; ++k) r.p[k] = std::stod(f[4 + k]);
    r.lat = std::stod(f[8]);
    r.lon = std::stod(f[9]);
    r.alt = std::stod(f[10]);
    r.autocontinue = std::stoi(f[11]);
    out.push_back(r);
  }
  return out;
}

// What a mission says: the waypoints flown, with the speed commanded on the leg that leaves each
// one and its hold time.
struct Leg {
  double lat, lon, rel_alt, radius, hold_s, speed;
};

TEST(FlightExports, QgcWplHasHomeWaypointsAndSpeedChanges) {
  const FlightTrack track = sampleTrack();
  const std::vector<WplRow> rows = parseWpl(missionWaypoints(track));
  ASSERT_FALSE(rows.empty());
  const WplRow& home = rows[0];
  EXPECT_EQ(home.index, 0);
  EXPECT_EQ(home.current, 1);
  EXPECT_EQ(home.frame, 0);
  EXPECT_EQ(home.command, 16);
  EXPECT_NEAR(home.lat, track.home.latitude_deg, kDegTol);
  EXPECT_NEAR(home.lon, track.home.longitude_deg, kDegTol);
  EXPECT_NEAR(home.alt, track.home.altitude_m, kMetreTol);
  EXPECT_EQ(home.autocontinue, 1);

  std::vector<Leg> legs;
  int speed_rows = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const WplRow& r = rows[i];
    EXPECT_EQ(r.index, static_cast<int>(i));
    EXPECT_EQ(r.current, 0);
    EXPECT_EQ(r.autocontinue, 1);
    if (r.command == 16) {
      EXPECT_EQ(r.frame, 3);
      legs.push_back({r.lat, r.lon, r.alt, r.p[1], r.p[0], legs.empty() ? 0.0 : legs.back().speed});
    } else {
      ASSERT_EQ(r.command, 178) << "row " << i;
      ASSERT_FALSE(legs.empty()) << "a speed change before the first waypoint";
      EXPECT_EQ(r.frame, 2);
      EXPECT_EQ(r.p[0], 1.0);   // ground speed
      EXPECT_EQ(r.p[2], -1.0);  // throttle unchanged
      legs.back().speed = r.p[1];
      ++speed_rows;
    }
  }
  // The hover at the third point is one waypoint with a 2.5 s hold, not two.
  ASSERT_EQ(legs.size(), track.points.size() - 1);
  EXPECT_EQ(speed_rows, 3);  // 8, then 11.5 after the hover, then 12.25
  const double radius = acceptanceRadius(track, {});
  EXPECT_GT(radius, 0.0);
  std::size_t k = 0;
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    if (i > 0 && track.points[i - 1].speed_mps == 0.0) continue;  // the repeated hover point
    const TrackPoint& p = track.points[i];
    const Leg& leg = legs[k++];
    EXPECT_NEAR(leg.lat, p.geo.latitude_deg, kDegTol) << i;
    EXPECT_NEAR(leg.lon, p.geo.longitude_deg, kDegTol) << i;
    EXPECT_NEAR(leg.rel_alt, p.geo.altitude_m - track.home.altitude_m, kMetreTol) << i;
    EXPECT_NEAR(leg.radius, radius, 1e-6);
    const bool hovers = p.speed_mps == 0.0;
    EXPECT_NEAR(leg.hold_s, hovers ? 2.5 : 0.0, 1e-6) << i;
    if (i + 1 < track.points.size()) {
      const double planned = hovers ? track.points[i + 1].speed_mps : p.speed_mps;
      EXPECT_NEAR(leg.speed, planned, 1e-6) << i;
    }
  }
}

TEST(FlightExports, SpeedRowsOnlyWhereTheSpeedChangesBeyondTheThreshold) {
  core::Trajectory t = core::Trajectory::constantSpeed({{15, 15, 40}, {25, 15, 40}, {35, 15, 40}, {45, 15, 40}}, 9.0);
  t.speeds_mps = {9.0, 9.01, 12.0};
  t.retime();
  const FlightTrack track = makeFlightTrack(t, slopedWorld(), uav());
  const auto rows = parseWpl(missionWaypoints(track, MissionSettings{0.0, 0.05}));
  std::vector<double> commanded;
  for (const auto& r : rows) {
    if (r.command == 178) commanded.push_back(r.p[1]);
  }
  ASSERT_EQ(commanded.size(), 2u);
  EXPECT_DOUBLE_EQ(commanded[0], 9.0);
  EXPECT_DOUBLE_EQ(commanded[1], 12.0);
  const auto all = parseWpl(missionWaypoints(track, MissionSettings{3.0, 0.0}));
  int n = 0;
  for (const auto& r : all) {
    if (r.command == 178) ++n;
    if (r.command == 16 && r.index > 0) {
      EXPECT_DOUBLE_EQ(r.p[1], 3.0);
    }
  }
  EXPECT_EQ(n, 3);
}

TEST(FlightExports, QgcPlanMatchesTheWaypointFile) {
  const FlightTrack track = sampleTrack();
  const nlohmann::json plan = nlohmann::json::parse(missionPlan(track).dump(4));
  EXPECT_EQ(plan["fileType"], "Plan");
  EXPECT_EQ(plan["version"], 1);
  EXPECT_TRUE(plan["groundStation"].is_string());
  EXPECT_EQ(plan["geoFence"]["circles"], nlohmann::json::array());
  EXPECT_EQ(plan["geoFence"]["polygons"], nlohmann::json::array());
  EXPECT_EQ(plan["geoFence"]["version"], 2);
  EXPECT_EQ(plan["rallyPoints"]["points"], nlohmann::json::array());
  EXPECT_EQ(plan["rallyPoints"]["version"], 2);
  const nlohmann::json& m = plan["mission"];
  EXPECT_EQ(m["version"], 2);
  EXPECT_EQ(m["firmwareType"], 12);
  EXPECT_EQ(m["vehicleType"], 2);
  EXPECT_DOUBLE_EQ(m["cruiseSpeed"].get<double>(), track.cruise_speed_mps);
  EXPECT_DOUBLE_EQ(m["hoverSpeed"].get<double>(), track.cruise_speed_mps);
  ASSERT_EQ(m["plannedHomePosition"].size(), 3u);
  EXPECT_NEAR(m["plannedHomePosition"][0].get<double>(), track.home.latitude_deg, kDegTol);
  EXPECT_NEAR(m["plannedHomePosition"][1].get<double>(), track.home.longitude_deg, kDegTol);
  EXPECT_NEAR(m["plannedHomePosition"][2].get<double>(), track.home.altitude_m, kMetreTol);

  const std::vector<WplRow> rows = parseWpl(missionWaypoints(track));
  const nlohmann::json& items = m["items"];
  ASSERT_EQ(items.size(), rows.size() - 1);
  for (std::size_t k = 0; k < items.size(); ++k) {
    const nlohmann::json& it = items[k];
    const WplRow& r = rows[k + 1];
    EXPECT_EQ(it["type"], "SimpleItem");
    EXPECT_EQ(it["autoContinue"], true);
    EXPECT_EQ(it["doJumpId"], static_cast<int>(k) + 1);
    EXPECT_EQ(it["command"], r.command);
    EXPECT_EQ(it["frame"], r.frame);
    ASSERT_EQ(it["params"].size(), 7u);
    for (int q = 0; q < 3; ++q) EXPECT_NEAR(it["params"][q].get<double>(), r.p[q], 1e-6) << k;
    if (r.command == 16) {
      EXPECT_TRUE(it["params"][3].is_null());  // yaw unchanged
      EXPECT_NEAR(it["params"][4].get<double>(), r.lat, kDegTol);
      EXPECT_NEAR(it["params"][5].get<double>(), r.lon, kDegTol);
      EXPECT_NEAR(it["params"][6].get<double>(), r.alt, kMetreTol);
      EXPECT_NEAR(it["Altitude"].get<double>(), r.alt, kMetreTol);
      EXPECT_EQ(it["AltitudeMode"], 1);
    }
  }
}

TEST(FlightExports, GeoJsonLineAndEndPoints) {
  const FlightTrack track = sampleTrack();
  const nlohmann::json g = nlohmann::json::parse(trajectoryGeoJson(track).dump());
  EXPECT_EQ(g["type"], "FeatureCollection");
  ASSERT_EQ(g["features"].size(), 3u);
  const nlohmann::json& line = g["features"][0];
  EXPECT_EQ(line["type"], "Feature");
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  const nlohmann::json& coords = line["geometry"]["coordinates"];
  ASSERT_EQ(coords.size(), track.points.size());
  for (std::size_t i = 0; i < coords.size(); ++i) {
    ASSERT_EQ(coords[i].size(), 3u);
    EXPECT_NEAR(coords[i][0].get<double>(), track.points[i].geo.longitude_deg, kDegTol);
    EXPECT_NEAR(coords[i][1].get<double>(), track.points[i].geo.latitude_deg, kDegTol);
    EXPECT_NEAR(coords[i][2].get<double>(), track.points[i].geo.altitude_m, kMetreTol);
  }
  const nlohmann::json& start = g["features"][1];
  const nlohmann::json& goal = g["features"][2];
  EXPECT_EQ(start["geometry"]["type"], "Point");
  EXPECT_EQ(start["properties"]["kind"], "start");
  EXPECT_EQ(goal["properties"]["kind"], "goal");
  EXPECT_NEAR(start["geometry"]["coordinates"][0].get<double>(), track.points.front().geo.longitude_deg, kDegTol);
  EXPECT_NEAR(start["geometry"]["coordinates"][1].get<double>(), track.points.front().geo.latitude_deg, kDegTol);
  EXPECT_NEAR(goal["geometry"]["coordinates"][0].get<double>(), track.points.back().geo.longitude_deg, kDegTol);
  EXPECT_NEAR(goal["geometry"]["coordinates"][1].get<double>(), track.points.back().geo.latitude_deg, kDegTol);
}

// Expects readTrajectoryJson to throw an InputError whose field is `field`.
void expectBadField(const nlohmann::json& j, const std::string& field) {
  try {
    readTrajectoryJson(j, "bad.json");
    ADD_FAILURE() << "accepted; expected an error at " << field;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.source(), "bad.json");
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(FlightExports, BadTrajectoryJsonNamesTheField) {
  const nlohmann::json good = trajectoryJson(sampleTrack());
  nlohmann::json j = good;
  j["points"][2].erase("speed_mps");
  expectBadField(j, "points[2].speed_mps");
  j = good;
  j["points"][1]["lat_deg"] = j["points"][1]["lat_deg"].get<double>() + 1e-5;
  expectBadField(j, "points[1].lat_deg");
  j = good;
  j["points"][3]["t_s"] = 0.0;
  expectBadField(j, "points[3].t_s");
  j = good;
  j["points"][0]["speed_mps"] = -1.0;
  expectBadField(j, "points[0].speed_mps");
  j = good;
  j["format"] = "something-else";
  expectBadField(j, "format");
  j = good;
  j["origin"].erase("latitude_deg");
  expectBadField(j, "origin.latitude_deg");
  j = good;
  j["points"] = nlohmann::json::array({good["points"][0]});
  expectBadField(j, "points");
  j = good;
  j["points"][1]["x_m"] = "ten";
  expectBadField(j, "points[1].x_m");
}

TEST(FlightExports, FormatListsParse) {
  EXPECT_EQ(parseFlightFormats("csv,json", "--export"),
            (std::vector<FlightFormat>{FlightFormat::Csv, FlightFormat::Json}));
  EXPECT_EQ(parseFlightFormats("all", "--export").size(), 5u);
  EXPECT_EQ(parseFlightFormats("qgc,qgc,plan", "--export").size(), 2u);
  try {
    parseFlightFormats("csv,kml", "--export");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--export");
    EXPECT_NE(std::string(e.what()).find("kml"), std::string::npos);
  }
  EXPECT_THROW(parseFlightFormats("", "--export"), core::InputError);
  const auto files = renderFlightFiles(sampleTrack(), parseFlightFormats("all", "--export"));
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[0].first, "trajectory.csv");
  EXPECT_EQ(files[1].first, "trajectory.json");
  EXPECT_EQ(files[2].first, "mission.waypoints");
  EXPECT_EQ(files[3].first, "mission.plan");
  EXPECT_EQ(files[4].first, "trajectory.geojson");
  for (const auto& [name, content] : files) EXPECT_FALSE(content.empty()) << name;
}

// A delivery sortie: take-off at the first point, a drop at point 2 (held 2.5 s: points 2 and 3),
// landing after the last point.
FlightTrack sortieTrack() {
  FlightTrack track = sampleTrack();
  track.actions.takeoff = true;
  track.actions.land = true;
  track.actions.drops = {2};
  return track;
}

TEST(FlightExports, SortieMissionTakesOffReleasesAtTheDropPointAndLands) {
  const FlightTrack track = sortieTrack();
  const std::vector<MissionItem> items = missionItems(track);
  ASSERT_GE(items.size(), 6u);
  EXPECT_EQ(items.front().command, kMavCmdNavTakeoff);
  EXPECT_NEAR(items.front().lat, track.points[0].geo.latitude_deg, 1e-12);
  EXPECT_NEAR(items.front().alt, track.points[0].geo.altitude_m - track.home.altitude_m, 1e-9);
  EXPECT_EQ(items.back().command, kMavCmdNavLand);
  EXPECT_NEAR(items.back().lat, track.home.latitude_deg, 1e-12);
  EXPECT_NEAR(items.back().lon, track.home.longitude_deg, 1e-12);
  EXPECT_EQ(items.back().alt, 0.0);
  // The drop: arrival waypoint (hold 0), the same point with the 2.5 s hold, then the release.
  std::size_t grip = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (items[k].command == kMavCmdDoGripper) grip = k;
  }
  ASSERT_GE(grip, 2u);
  EXPECT_EQ(
      std::count_if(items.begin(), items.end(), [](const MissionItem& i) { return i.command == kMavCmdDoGripper; }), 1);
  const MissionItem& arrive = items[grip - 2];
  const MissionItem& hold = items[grip - 1];
  EXPECT_EQ(arrive.command, kMavCmdNavWaypoint);
  EXPECT_EQ(hold.command, kMavCmdNavWaypoint);
  EXPECT_EQ(arrive.params[0], 0.0);
  EXPECT_NEAR(hold.params[0], 2.5, 1e-9);
  EXPECT_EQ(arrive.lat, hold.lat);
  EXPECT_NEAR(hold.lat, track.points[2].geo.latitude_deg, 1e-12);
  EXPECT_EQ(items[grip].frame, kMavFrameMission);
  EXPECT_EQ(items[grip].params[0], 1.0);  // gripper 1
  EXPECT_EQ(items[grip].params[1], static_cast<double>(kGripperActionRelease));
  // A plain track (plan's legs) keeps its mission exactly.
  const std::vector<MissionItem> plain = missionItems(sampleTrack());
  EXPECT_EQ(plain.front().command, kMavCmdNavWaypoint);
  EXPECT_EQ(std::count_if(plain.begin(), plain.end(),
                          [](const MissionItem& i) {
                            return i.command != kMavCmdNavWaypoint && i.command != kMavCmdDoChangeSpeed;
                          }),
            0);
}

// A UAV early for a delivery window hovers before the drop: the wait stays a hold of its own before
// the drop waypoint (merged into the drop's hold, ArduPilot would release as the wait starts), and no
// speed change to 0 m/s is commanded between the two holds.
TEST(FlightExports, AWaitBeforeADropStaysAHoldOfItsOwn) {
  core::Trajectory t = sampleTrajectory();
  const core::Vec3 p = t.positions_m[2];
  t.positions_m.insert(t.positions_m.begin() + 3, p);  // points 2, 3, 4 at the drop point
  t.speeds_mps.insert(t.speeds_mps.begin() + 2, 0.0);  // segments 2 (wait) and 3 (drop hold)
  t.times_s = {3.0};
  const double holds[] = {40.0, 2.5};
  for (std::size_t i = 0, h = 0; i < t.speeds_mps.size(); ++i) {
    t.times_s.push_back(t.times_s.back() +
                        (t.speeds_mps[i] == 0.0 ? holds[h++] : t.segmentLength(i) / t.speeds_mps[i]));
  }
  FlightTrack track = makeFlightTrack(t, slopedWorld(), uav(), "wait");
  track.actions.takeoff = true;
  track.actions.land = true;
  track.actions.drops = {3};  // the drop happens when the wait is over
  const std::vector<MissionItem> items = missionItems(track);
  std::size_t grip = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (items[k].command == kMavCmdDoGripper) grip = k;
    if (items[k].command == kMavCmdDoChangeSpeed) {
      EXPECT_GT(items[k].params[1], 0.0) << "item " << k;
    }
  }
  ASSERT_GE(grip, 3u);
  const MissionItem& wait = items[grip - 3];
  const MissionItem& arrive = items[grip - 2];
  const MissionItem& hold = items[grip - 1];
  for (const MissionItem* m : {&wait, &arrive, &hold}) {
    EXPECT_EQ(m->command, kMavCmdNavWaypoint);
    EXPECT_NEAR(m->lat, track.points[3].geo.latitude_deg, 1e-12);
  }
  EXPECT_NEAR(wait.params[0], 40.0, 1e-9);
  EXPECT_EQ(arrive.params[0], 0.0);
  EXPECT_NEAR(hold.params[0], 2.5, 1e-9);
  // After the release the UAV is commanded to its next leg's speed.
  ASSERT_LT(grip + 1, items.size());
  EXPECT_EQ(items[grip + 1].command, kMavCmdDoChangeSpeed);
  EXPECT_NEAR(items[grip + 1].params[1], 11.5, 1e-9);
}

void expectSameItems(const std::vector<MissionItem>& got, const std::vector<MissionItem>& want, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(got[k].command, want[k].command) << what << " item " << k;
    EXPECT_EQ(got[k].frame, want[k].frame) << what << " item " << k;
    for (int q = 0; q < 3; ++q) EXPECT_NEAR(got[k].params[q], want[k].params[q], 1e-6) << what << " item " << k;
    EXPECT_NEAR(got[k].lat, want[k].lat, kDegTol) << what << " item " << k;
    EXPECT_NEAR(got[k].lon, want[k].lon, kDegTol) << what << " item " << k;
    EXPECT_NEAR(got[k].alt, want[k].alt, kMetreTol) << what << " item " << k;
  }
}

TEST(FlightExports, MissionReadersParseBothFormatsBack) {
  for (const FlightTrack& track : {sampleTrack(), sortieTrack()}) {
    const std::vector<MissionItem> want = missionItems(track);
    const MissionFile wpl = readMissionWaypoints(missionWaypoints(track), "m.waypoints");
    expectSameItems(wpl.items, want, "waypoints");
    EXPECT_NEAR(wpl.home.latitude_deg, track.home.latitude_deg, kDegTol);
    EXPECT_NEAR(wpl.home.altitude_m, track.home.altitude_m, kMetreTol);
    const MissionFile plan = readMissionPlan(nlohmann::json::parse(missionPlan(track).dump(4)), "m.plan");
    expectSameItems(plan.items, want, "plan");
    EXPECT_NEAR(plan.home.longitude_deg, track.home.longitude_deg, kDegTol);
  }
  // The actions survive trajectory.json.
  const FlightTrack back = readTrajectoryJson(trajectoryJson(sortieTrack()), "t.json");
  EXPECT_TRUE(back.actions == sortieTrack().actions);
  EXPECT_FALSE(trajectoryJson(sampleTrack()).contains("actions"));  // plan's files are unchanged
}

TEST(FlightExports, BadMissionFilesNameTheLineOrField) {
  const std::string good = missionWaypoints(sortieTrack());
  const auto expectLine = [](const std::string& text, const std::string& field) {
    try {
      (void)readMissionWaypoints(text, "bad.waypoints");
      ADD_FAILURE() << "accepted; expected " << field;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.source(), "bad.waypoints");
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expectLine("QGC WPL 100\n", "line 1");
  std::string text = good;
  text.replace(text.find("\n1\t0\t") + 1, 1, "7");  // index out of order
  expectLine(text, "line 3");
  text = good;
  const std::size_t third = text.find('\t', text.find("\n2\t") + 1);
  text.replace(third + 1, 1, "x");
  expectLine(text, "line 4");
  expectLine("QGC WPL 110\n0\t1\t0\t16\n", "line 2");
  nlohmann::json plan = missionPlan(sortieTrack());
  plan["mission"]["items"][1]["params"] = nlohmann::json::array({1, 2});
  try {
    (void)readMissionPlan(plan, "bad.plan");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "mission.items[1].params") << e.what();
  }
  nlohmann::json j = trajectoryJson(sortieTrack());
  j["actions"]["drops"] = nlohmann::json::array({3, 2});
  try {
    (void)readTrajectoryJson(j, "t.json");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "actions.drops[1]") << e.what();
  }
}

}  // namespace
}  // namespace gmaponet
