#include "core/export/flight_formats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/json_reader.hpp"

namespace gmaponet::core::io {

namespace {

// Fixed-point text: 1e-10 degrees is 0.01 mm on the ground, far below what a test at 1e-7 needs.
std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
constexpr int kDegreeDecimals = 10;
constexpr int kMetreDecimals = 4;

MissionItem positioned(int command, const TrackPoint& p, const FlightTrack& track) {
  MissionItem it;
  it.frame = kMavFrameGlobalRelativeAlt;
  it.command = command;
  it.lat = p.geo.latitude_deg;
  it.lon = p.geo.longitude_deg;
  it.alt = p.geo.altitude_m - track.home.altitude_m;
  it.has_position = true;
  return it;
}

MissionItem waypoint(const TrackPoint& p, const FlightTrack& track, double hold_s, double radius) {
  MissionItem wp = positioned(kMavCmdNavWaypoint, p, track);
  wp.params[0] = hold_s;
  wp.params[1] = radius;
  return wp;
}

}  // namespace

std::vector<MissionItem> missionItems(const FlightTrack& track, const MissionSettings& settings) {
  settings.validate();
  const double radius = acceptanceRadius(track, settings);
  const MissionActions& actions = track.actions;
  std::vector<MissionItem> items;
  double commanded = -1.0;
  const std::size_t n = track.points.size();
  std::size_t i = 0;
  while (i < n) {
    // Consecutive hover segments (speed 0, same place) become one waypoint with a hold time. A drop
    // point inside such a run starts a waypoint of its own: a wait for a delivery window before it
    // stays a separate hold, so that the parcel is not released before the wait is over.
    const auto isDrop = [&](std::size_t k) {
      return std::binary_search(actions.drops.begin(), actions.drops.end(), k);
    };
    std::size_t j = i;
    double hold_s = 0.0;
    while (j + 1 < n && track.points[j].speed_mps == 0.0 && (j == i || !isDrop(j))) {
      hold_s += track.points[j + 1].t_s - track.points[j].t_s;
      ++j;
    }
    const bool cut_at_drop = j > i && isDrop(j);  // the hold goes on at the drop point j
    const TrackPoint& p = track.points[i];
    const bool drop = isDrop(i);
    if (i == 0 && actions.takeoff) {
      items.push_back(positioned(kMavCmdNavTakeoff, p, track));
      if (hold_s > 0.0) items.push_back(waypoint(p, track, hold_s, radius));
    } else if (drop) {
      items.push_back(waypoint(p, track, 0.0, radius));
      items.push_back(waypoint(p, track, hold_s, radius));
      MissionItem release;
      release.frame = kMavFrameMission;
      release.command = kMavCmdDoGripper;
      release.params[0] = 1.0;
      release.params[1] = kGripperActionRelease;
      items.push_back(release);
    } else {
      items.push_back(waypoint(p, track, hold_s, radius));
    }
    const double leg_speed = track.points[j].speed_mps;
    if (j + 1 < n && !cut_at_drop &&
        (commanded < 0.0 || std::abs(leg_speed - commanded) > settings.speed_change_threshold_mps)) {
      MissionItem speed;
      speed.frame = kMavFrameMission;
      speed.command = kMavCmdDoChangeSpeed;
      speed.params[0] = kMavSpeedTypeGround;
      speed.params[1] = leg_speed;
      speed.params[2] = -1.0;
      items.push_back(speed);
      commanded = leg_speed;
    }
    i = cut_at_drop ? j : j + 1;
  }
  if (actions.land) {
    TrackPoint home_point;
    home_point.geo = track.home;
    MissionItem land = positioned(kMavCmdNavLand, home_point, track);
    land.alt = 0.0;
    items.push_back(land);
  }
  return items;
}

void MissionSettings::validate() const {
  if (!std::isfinite(acceptance_radius_m)) throw std::invalid_argument("mission.acceptance_radius_m must be finite");
  if (!(speed_change_threshold_mps >= 0.0) || !std::isfinite(speed_change_threshold_mps)) {
    throw std::invalid_argument("mission.speed_change_threshold_mps must be >= 0");
  }
}

double acceptanceRadius(const FlightTrack& track, const MissionSettings& settings) {
  if (settings.acceptance_radius_m > 0.0) return settings.acceptance_radius_m;
  double shortest = 20.0;
  for (std::size_t i = 0; i + 1 < track.points.size(); ++i) {
    const double len = (track.points[i + 1].local_m - track.points[i].local_m).norm();
    if (len > 0.0) shortest = std::min(shortest, len);
  }
  return std::min(5.0, 0.25 * shortest);
}

std::string trajectoryCsv(const FlightTrack& track) {
  std::ostringstream os;
  os << "t_s,x_m,y_m,z_m,lat_deg,lon_deg,alt_m,speed_mps\n";
  for (const auto& p : track.points) {
    os << fixed(p.t_s, 6) << ',' << fixed(p.local_m.x(), kMetreDecimals) << ',' << fixed(p.local_m.y(), kMetreDecimals)
       << ',' << fixed(p.local_m.z(), kMetreDecimals) << ',' << fixed(p.geo.latitude_deg, kDegreeDecimals) << ','
       << fixed(p.geo.longitude_deg, kDegreeDecimals) << ',' << fixed(p.geo.altitude_m, kMetreDecimals) << ','
       << fixed(p.speed_mps, 6) << '\n';
  }
  return os.str();
}

std::string missionWaypoints(const FlightTrack& track, const MissionSettings& settings) {
  const std::vector<MissionItem> items = missionItems(track, settings);
  std::ostringstream os;
  os << "QGC WPL 110\n";
  // Row 0: home, absolute altitude, marked current as ground stations write it.
  os << "0\t1\t" << kMavFrameGlobal << '\t' << kMavCmdNavWaypoint << "\t0\t0\t0\t0\t"
     << fixed(track.home.latitude_deg, kDegreeDecimals) << '\t' << fixed(track.home.longitude_deg, kDegreeDecimals)
     << '\t' << fixed(track.home.altitude_m, kMetreDecimals) << "\t1\n";
  for (std::size_t k = 0; k < items.size(); ++k) {
    const MissionItem& it = items[k];
    os << k + 1 << "\t0\t" << it.frame << '\t' << it.command;
    for (double p : it.params) os << '\t' << fixed(p, 6);
    os << '\t' << fixed(it.lat, kDegreeDecimals) << '\t' << fixed(it.lon, kDegreeDecimals) << '\t'
       << fixed(it.alt, kMetreDecimals) << "\t1\n";
  }
  return os.str();
}

nlohmann::json missionPlan(const FlightTrack& track, const MissionSettings& settings) {
  const std::vector<MissionItem> items = missionItems(track, settings);
  nlohmann::json jitems = nlohmann::json::array();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const MissionItem& it = items[k];
    nlohmann::json item = {{"autoContinue", true},
                           {"command", it.command},
                           {"doJumpId", static_cast<int>(k) + 1},
                           {"frame", it.frame},
                           {"type", "SimpleItem"}};
    if (it.has_position) {
      // QGC writes yaw (param 4) as null: "keep the current heading".
      item["params"] = {it.params[0], it.params[1], it.params[2], nullptr, it.lat, it.lon, it.alt};
      item["Altitude"] = it.alt;
      item["AltitudeMode"] = 1;  // relative to home
      item["AMSLAltAboveTerrain"] = nullptr;
    } else {
      item["params"] = {it.params[0], it.params[1], it.params[2], it.params[3], 0, 0, 0};
    }
    jitems.push_back(item);
  }
  return {{"fileType", "Plan"},
          {"version", 1},
          {"groundStation", "gmaponet"},
          {"mission",
           {{"version", 2},
            {"firmwareType", kMavAutopilotPx4},
            {"vehicleType", kMavTypeQuadrotor},
            {"cruiseSpeed", track.cruise_speed_mps},
            {"hoverSpeed", track.cruise_speed_mps},
            {"globalPlanAltitudeMode", 1},
            {"plannedHomePosition", {track.home.latitude_deg, track.home.longitude_deg, track.home.altitude_m}},
            {"items", jitems}}},
          {"geoFence", {{"version", 2}, {"circles", nlohmann::json::array()}, {"polygons", nlohmann::json::array()}}},
          {"rallyPoints", {{"version", 2}, {"points", nlohmann::json::array()}}}};
}

nlohmann::json trajectoryGeoJson(const FlightTrack& track) {
  const auto position = [](const TrackPoint& p) {
    return nlohmann::json::array({p.geo.longitude_deg, p.geo.latitude_deg, p.geo.altitude_m});
  };
  nlohmann::json line = nlohmann::json::array();
  for (const auto& p : track.points) line.push_back(position(p));
  const TrackPoint& first = track.points.front();
  const TrackPoint& last = track.points.back();
  const Trajectory t = track.trajectory();
  return {{"type", "FeatureCollection"},
          {"features",
           {{{"type", "Feature"},
             {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
             {"properties",
              {{"name", track.name},
               {"kind", "trajectory"},
               {"length_m", t.length()},
               {"duration_s", t.duration()},
               {"load_kg", track.load_kg}}}},
            {{"type", "Feature"},
             {"geometry", {{"type", "Point"}, {"coordinates", position(first)}}},
             {"properties", {{"kind", "start"}, {"t_s", first.t_s}}}},
            {{"type", "Feature"},
             {"geometry", {{"type", "Point"}, {"coordinates", position(last)}}},
             {"properties", {{"kind", "goal"}, {"t_s", last.t_s}}}}}}};
}

std::string toString(FlightFormat format) {
  switch (format) {
    case FlightFormat::Csv:
      return "csv";
    case FlightFormat::Json:
      return "json";
    case FlightFormat::Qgc:
      return "qgc";
    case FlightFormat::Plan:
      return "plan";
    case FlightFormat::GeoJson:
      return "geojson";
  }
  return "unknown";
}

std::string fileName(FlightFormat format) {
  switch (format) {
    case FlightFormat::Csv:
      return "trajectory.csv";
    case FlightFormat::Json:
      return "trajectory.json";
    case FlightFormat::Qgc:
      return "mission.waypoints";
    case FlightFormat::Plan:
      return "mission.plan";
    case FlightFormat::GeoJson:
      return "trajectory.geojson";
  }
  return "unknown";
}

std::vector<FlightFormat> parseFlightFormats(const std::string& list, const std::string& option) {
  const std::vector<FlightFormat> all = {FlightFormat::Csv, FlightFormat::Json, FlightFormat::Qgc, FlightFormat::Plan,
                                         FlightFormat::GeoJson};
  std::vector<FlightFormat> out;
  std::stringstream ss(list);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part.empty()) continue;
    if (part == "all") {
      for (FlightFormat f : all)
        if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
      continue;
    }
    const auto it = std::find_if(all.begin(), all.end(), [&](FlightFormat f) { return toString(f) == part; });
    if (it == all.end()) {
      throw InputError("command line", option,
                       "unknown format '" + part + "' (choose from csv, json, qgc, plan, geojson, all)");
    }
    if (std::find(out.begin(), out.end(), *it) == out.end()) out.push_back(*it);
  }
  if (out.empty()) throw InputError("command line", option, "no format given");
  return out;
}

std::vector<std::pair<std::string, std::string>> renderFlightFiles(const FlightTrack& track,
                                                                   const std::vector<FlightFormat>& formats,
                                                                   const MissionSettings& settings) {
  std::vector<std::pair<std::string, std::string>> files;
  for (FlightFormat f : formats) {
    std::string content;
    switch (f) {
      case FlightFormat::Csv:
        content = trajectoryCsv(track);
        break;
      case FlightFormat::Json:
        content = trajectoryJson(track).dump(1) + "\n";
        break;
      case FlightFormat::Qgc:
        content = missionWaypoints(track, settings);
        break;
      case FlightFormat::Plan:
        content = missionPlan(track, settings).dump(4) + "\n";
        break;
      case FlightFormat::GeoJson:
        content = trajectoryGeoJson(track).dump(1) + "\n";
        break;
    }
    files.emplace_back(fileName(f), std::move(content));
  }
  return files;
}

namespace {

// Parses a number of a WPL row; throws naming the line and the column.
double wplNumber(const std::string& field, const std::string& source, std::size_t line, const char* column) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(field, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != field.size() || !std::isfinite(v)) {
    throw InputError(source, "line " + std::to_string(line), std::string(column) + " is not a number: '" + field + "'");
  }
  return v;
}

}  // namespace

MissionFile readMissionWaypoints(const std::string& text, const std::string& source) {
  std::stringstream ss(text);
  std::string row;
  std::size_t line = 0;
  MissionFile file;
  bool have_home = false;
  while (std::getline(ss, row)) {
    ++line;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    if (line == 1) {
      if (row != "QGC WPL 110") throw InputError(source, "line 1", "expected the header 'QGC WPL 110'");
      continue;
    }
    if (row.empty()) continue;
    std::vector<std::string> f;
    std::stringstream rs(row);
    std::string part;
    while (std::getline(rs, part, '\t')) f.push_back(part);
    if (f.size() != 12) {
      throw InputError(source, "line " + std::to_string(line),
                       "expected 12 tab-separated fields, got " + std::to_string(f.size()));
    }
    static const char* kColumns[12] = {"INDEX", "CURRENT_WP", "COORD_FRAME", "COMMAND", "P1",  "P2",
                                       "P3",    "P4",         "LAT",         "LON",     "ALT", "AUTOCONTINUE"};
    double v[12];
    for (int k = 0; k < 12; ++k) v[k] = wplNumber(f[static_cast<std::size_t>(k)], source, line, kColumns[k]);
    const std::size_t expected = have_home ? file.items.size() + 1 : 0;
    if (v[0] != static_cast<double>(expected)) {
      throw InputError(source, "line " + std::to_string(line), "INDEX must be " + std::to_string(expected));
    }
    if (!have_home) {
      file.home = {v[8], v[9], v[10]};
      have_home = true;
      continue;
    }
    MissionItem it;
    it.frame = static_cast<int>(v[2]);
    it.command = static_cast<int>(v[3]);
    for (int k = 0; k < 4; ++k) it.params[k] = v[4 + k];
    it.has_position = it.frame != kMavFrameMission;
    it.lat = v[8];
    it.lon = v[9];
    it.alt = v[10];
    file.items.push_back(it);
  }
  if (line == 0) throw InputError(source, "line 1", "expected the header 'QGC WPL 110'");
  if (!have_home) throw InputError(source, "line 2", "no home row");
  return file;
}

MissionFile readMissionPlan(const nlohmann::json& plan, const std::string& source) {
  const JsonField root(plan, source);
  if (root.at("fileType").string() != "Plan") root.at("fileType").fail("expected \"Plan\"");
  const JsonField mission = root.at("mission");
  const JsonField home = mission.at("plannedHomePosition");
  if (home.size() != 3) home.fail("expected [lat, lon, alt]");
  MissionFile file;
  file.home = {home.at(std::size_t{0}).number(), home.at(1).number(), home.at(2).number()};
  const JsonField items = mission.at("items");
  for (std::size_t k = 0; k < items.size(); ++k) {
    const JsonField f = items.at(k);
    if (f.at("type").string() != "SimpleItem") f.at("type").fail("expected \"SimpleItem\"");
    MissionItem it;
    it.command = f.at("command").integer();
    it.frame = f.at("frame").integer();
    const JsonField params = f.at("params");
    if (params.size() != 7) params.fail("expected 7 parameters");
    for (std::size_t q = 0; q < 4; ++q) it.params[q] = params.at(q).raw().is_null() ? 0.0 : params.at(q).number();
    it.has_position = it.frame != kMavFrameMission;
    it.lat = params.at(4).number();
    it.lon = params.at(5).number();
    it.alt = params.at(6).number();
    file.items.push_back(it);
  }
  return file;
}

}  // namespace gmaponet::core::io
