#include "core/export/flight_track.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/json_reader.hpp"

namespace gmaponet::core::io {

namespace {

constexpr const char* kFormat = "gmaponet-trajectory";
constexpr int kVersion = 1;
constexpr double kDegreeTolerance = 1e-7;
constexpr double kAltitudeTolerance_m = 1e-3;

}  // namespace

Trajectory FlightTrack::trajectory() const {
  Trajectory t;
  t.load_kg = load_kg;
  for (const auto& p : points) {
    t.positions_m.push_back(p.local_m);
    t.times_s.push_back(p.t_s);
  }
  for (std::size_t i = 0; i + 1 < points.size(); ++i) t.speeds_mps.push_back(points[i].speed_mps);
  return t;
}

FlightTrack makeFlightTrack(const Trajectory& trajectory, const World& world, const UavParams& uav,
                            const std::string& name) {
  trajectory.validateShape();
  if (trajectory.positions_m.size() < 2) throw std::invalid_argument("a flight export needs at least two waypoints");
  const GeoFrame frame(world.origin());
  FlightTrack track;
  track.name = name;
  track.origin = world.origin();
  track.load_kg = trajectory.load_kg;
  track.cruise_speed_mps = uav.cruise_speed_mps;
  track.altitude_from_eq33 = world.grid().is2D();
  const std::size_t n = trajectory.positions_m.size();
  for (std::size_t i = 0; i < n; ++i) {
    TrackPoint p;
    p.t_s = trajectory.times_s[i];
    p.local_m = trajectory.positions_m[i];
    if (track.altitude_from_eq33) {
      // A 2D map says nothing about height: every altitude is outside the band, so eq 33 corrects it.
      p.local_m.z() = correctAltitude(uav, world.terrainAt(p.local_m), -std::numeric_limits<double>::infinity());
    }
    p.geo = frame.toGeo(p.local_m);
    p.speed_mps = trajectory.speeds_mps[std::min(i, n - 2)];
    track.points.push_back(p);
  }
  const Vec3& first = track.points.front().local_m;
  track.home_m = Vec3(first.x(), first.y(), world.terrainAt(first));
  track.home = frame.toGeo(track.home_m);
  return track;
}

nlohmann::json trajectoryJson(const FlightTrack& track) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : track.points) {
    points.push_back({{"t_s", p.t_s},
                      {"x_m", p.local_m.x()},
                      {"y_m", p.local_m.y()},
                      {"z_m", p.local_m.z()},
                      {"lat_deg", p.geo.latitude_deg},
                      {"lon_deg", p.geo.longitude_deg},
                      {"alt_m", p.geo.altitude_m},
                      {"speed_mps", p.speed_mps}});
  }
  const Trajectory t = track.trajectory();
  nlohmann::json j = {{"format", kFormat},
                      {"version", kVersion},
                      {"name", track.name},
                      {"origin",
                       {{"latitude_deg", track.origin.latitude_deg},
                        {"longitude_deg", track.origin.longitude_deg},
                        {"altitude_m", track.origin.altitude_m}}},
                      {"home",
                       {{"x_m", track.home_m.x()},
                        {"y_m", track.home_m.y()},
                        {"z_m", track.home_m.z()},
                        {"lat_deg", track.home.latitude_deg},
                        {"lon_deg", track.home.longitude_deg},
                        {"alt_m", track.home.altitude_m}}},
                      {"load_kg", track.load_kg},
                      {"cruise_speed_mps", track.cruise_speed_mps},
                      {"altitude_from_eq33", track.altitude_from_eq33},
                      {"length_m", t.length()},
                      {"duration_s", t.duration()},
                      {"points", points}};
  if (track.actions.any()) {
    j["actions"] = {{"takeoff", track.actions.takeoff}, {"land", track.actions.land}, {"drops", track.actions.drops}};
  }
  return j;
}

namespace {

// Reads {x_m, y_m, z_m, lat_deg, lon_deg, alt_m}, checking that both halves describe the same place.
void readPlace(const JsonField& f, const GeoFrame& frame, Vec3& local, GeoPoint& geo) {
  local = Vec3(f.at("x_m").numberIn(-kMaxCoordinate_m, kMaxCoordinate_m),
               f.at("y_m").numberIn(-kMaxCoordinate_m, kMaxCoordinate_m),
               f.at("z_m").numberIn(-kMaxCoordinate_m, kMaxCoordinate_m));
  geo = {f.at("lat_deg").number(), f.at("lon_deg").number(), f.at("alt_m").number()};
  const GeoPoint expected = frame.toGeo(local);
  if (std::abs(expected.latitude_deg - geo.latitude_deg) > kDegreeTolerance) {
    f.at("lat_deg").fail("disagrees with x_m, y_m, z_m and the origin (expected " +
                         std::to_string(expected.latitude_deg) + ")");
  }
  if (std::abs(expected.longitude_deg - geo.longitude_deg) > kDegreeTolerance) {
    f.at("lon_deg").fail("disagrees with x_m, y_m, z_m and the origin (expected " +
                         std::to_string(expected.longitude_deg) + ")");
  }
  if (std::abs(expected.altitude_m - geo.altitude_m) > kAltitudeTolerance_m) {
    f.at("alt_m").fail("disagrees with x_m, y_m, z_m and the origin (expected " + std::to_string(expected.altitude_m) +
                       ")");
  }
}

}  // namespace

FlightTrack readTrajectoryJson(const nlohmann::json& json, const std::string& source) {
  const JsonField root(json, source);
  if (!json.is_object()) root.fail("expected a trajectory object");
  if (root.at("format").string() != kFormat) root.at("format").fail(std::string("expected \"") + kFormat + "\"");
  if (root.at("version").integer() != kVersion) root.at("version").fail("unsupported version (expected 1)");
  FlightTrack track;
  track.name = root.stringOr("name", "");
  const JsonField origin = root.at("origin");
  track.origin.latitude_deg = origin.at("latitude_deg").number();
  track.origin.longitude_deg = origin.at("longitude_deg").number();
  track.origin.altitude_m = origin.at("altitude_m").numberIn(-kMaxCoordinate_m, kMaxCoordinate_m);
  if (std::abs(track.origin.latitude_deg) > 90.0) origin.at("latitude_deg").fail("must lie in [-90, 90]");
  if (std::abs(track.origin.longitude_deg) > 180.0) origin.at("longitude_deg").fail("must lie in [-180, 180]");
  const GeoFrame frame(track.origin);
  readPlace(root.at("home"), frame, track.home_m, track.home);
  track.load_kg = root.at("load_kg").numberIn(0.0, kMaxLoad_kg);
  track.cruise_speed_mps = root.at("cruise_speed_mps").positive();
  if (track.cruise_speed_mps > kMaxSpeed_mps) root.at("cruise_speed_mps").fail("above the speed range");
  track.altitude_from_eq33 = root.has("altitude_from_eq33") && root.at("altitude_from_eq33").boolean();
  const JsonField points = root.at("points");
  if (points.size() < 2) points.fail("needs at least two points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const JsonField f = points.at(i);
    TrackPoint p;
    p.t_s = f.at("t_s").numberIn(-kMaxTime_s, kMaxTime_s);
    if (i > 0 && p.t_s < track.points.back().t_s) f.at("t_s").fail("times must not decrease");
    readPlace(f, frame, p.local_m, p.geo);
    p.speed_mps = f.at("speed_mps").numberIn(0.0, kMaxSpeed_mps);
    track.points.push_back(p);
  }
  try {
    track.trajectory().validateShape();
  } catch (const std::invalid_argument& e) {
    points.fail(e.what());
  }
  if (root.has("actions")) {
    const JsonField actions = root.at("actions");
    actions.allowOnly({"takeoff", "land", "drops"});
    track.actions.takeoff = actions.has("takeoff") && actions.at("takeoff").boolean();
    track.actions.land = actions.has("land") && actions.at("land").boolean();
    if (actions.has("drops")) {
      const JsonField drops = actions.at("drops");
      for (std::size_t k = 0; k < drops.size(); ++k) {
        const int i = drops.at(k).integer();
        if (i < 0 || static_cast<std::size_t>(i) >= track.points.size()) drops.at(k).fail("is not a point index");
        if (!track.actions.drops.empty() && static_cast<std::size_t>(i) <= track.actions.drops.back()) {
          drops.at(k).fail("drops must be ascending");
        }
        track.actions.drops.push_back(static_cast<std::size_t>(i));
      }
    }
  }
  return track;
}

FlightTrack loadTrajectoryJson(const std::string& path) {
  return readTrajectoryJson(readJsonFile(path), path);
}

}  // namespace gmaponet::core::io
