#include "core/io/scenario_json.hpp"

#include <cmath>

#include "core/output_files.hpp"
#include "core/resource_limits.hpp"

namespace gmaponet::core::io {

using nlohmann::json;

namespace {

json vecJson(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json cellJson(const Cell& c) {
  return json::array({c.x, c.y, c.z});
}

Vec3 vecFrom(const JsonField& f) {
  if (f.size() != 3) f.fail("expected [x, y, z], got " + std::to_string(f.size()) + " values");
  return {f.at(0).numberIn(-kMaxCoordinate_m, kMaxCoordinate_m), f.at(1).numberIn(-kMaxCoordinate_m, kMaxCoordinate_m),
          f.at(2).numberIn(-kMaxCoordinate_m, kMaxCoordinate_m)};
}

Cell cellFrom(const JsonField& f, bool allow_2d) {
  const auto v = f.integers();
  if (v.size() == 3) return {v[0], v[1], v[2]};
  if (allow_2d && v.size() == 2) return {v[0], v[1], 0};
  f.fail(allow_2d ? "expected a cell [x, y] or [x, y, z]" : "expected a cell [x, y, z]");
}

// The (x, y, z) fields of UavParams in one table so that reading and writing cannot drift apart.
struct UavField {
  const char* name;
  double UavParams::*member;
};
constexpr UavField kUavFields[] = {
    {"empty_mass_kg", &UavParams::empty_mass_kg},
    {"drag_coeff_ns2_m2", &UavParams::drag_coeff_ns2_m2},
    {"max_thrust_n", &UavParams::max_thrust_n},
    {"min_speed_mps", &UavParams::min_speed_mps},
    {"max_speed_mps", &UavParams::max_speed_mps},
    {"cruise_speed_mps", &UavParams::cruise_speed_mps},
    {"max_flight_time_s", &UavParams::max_flight_time_s},
    {"energy_coeff", &UavParams::energy_coeff},
    {"min_clearance_m", &UavParams::min_clearance_m},
    {"rel_max_altitude_m", &UavParams::rel_max_altitude_m},
    {"abs_max_altitude_m", &UavParams::abs_max_altitude_m},
    {"height_coeff", &UavParams::height_coeff},
    {"safety_radius_m", &UavParams::safety_radius_m},
    {"max_turn_angle_deg", &UavParams::max_turn_angle_deg},
    {"max_accel_mps2", &UavParams::max_accel_mps2},
};

std::string modeName(MotionMode m) {
  switch (m) {
    case MotionMode::PingPong:
      return "ping_pong";
    case MotionMode::Loop:
      return "loop";
    case MotionMode::Timed:
      return "timed";
  }
  return "ping_pong";
}

bool belowTerrain(const World& w, const Cell& c) {
  return c.z * w.cellSize() < w.terrainHeight(c.x, c.y);
}

}  // namespace

json toJson(const UavParams& uav) {
  json j = json::object();
  for (const auto& f : kUavFields) j[f.name] = uav.*(f.member);
  return j;
}

UavParams uavFromJson(const JsonField& field) {
  UavParams uav;
  std::vector<std::string> names;
  for (const auto& f : kUavFields) {
    names.emplace_back(f.name);
    if (field.has(f.name)) uav.*(f.member) = field.at(f.name).number();
  }
  field.allowOnly(names);
  try {
    uav.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();  // "uav.<field> <rule>"
    const auto space = what.find(' ');
    throw InputError(field.source(), what.substr(0, space), what.substr(space + 1));
  }
  return uav;
}

json toJson(const Scenario& s) {
  const World& w = s.world;
  const VoxelGrid& g = w.grid();
  json world;
  world["size"] = json::array({g.nx(), g.ny(), g.nz()});
  world["cell_size_m"] = g.cellSize();
  world["origin"] = {{"latitude_deg", w.origin().latitude_deg},
                     {"longitude_deg", w.origin().longitude_deg},
                     {"altitude_m", w.origin().altitude_m}};
  world["time_step_s"] = w.timeStep();
  if (w.terrain().empty()) {
    world["terrain_m"] = 0.0;
  } else {
    json rows = json::array();
    for (int y = 0; y < g.ny(); ++y) {
      json row = json::array();
      for (int x = 0; x < g.nx(); ++x) row.push_back(w.terrainHeight(x, y));
      rows.push_back(row);
    }
    world["terrain_m"] = rows;
  }
  json cells = json::array();
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    if (!g.occupiedIndex(i)) continue;
    const Cell c = g.cellOf(i);
    if (!belowTerrain(w, c)) cells.push_back(cellJson(c));
  }
  world["obstacles"] = cells;
  json movers = json::array();
  for (const auto& m : w.movers()) {
    json path = json::array();
    for (const auto& p : m.waypoints_m) path.push_back(vecJson(p));
    movers.push_back({{"waypoints_m", path},
                      {"speed_mps", m.speed_mps},
                      {"mode", modeName(m.mode)},
                      {"half_extent_m", vecJson(m.half_extent_m)},
                      {"phase_s", m.phase_s}});
    if (m.mode == MotionMode::Timed) movers.back()["times_s"] = m.times_s;
  }
  world["moving_obstacles"] = movers;

  json j;
  j["format"] = kScenarioFormat;
  j["version"] = kScenarioVersion;
  j["name"] = s.name;
  j["world"] = world;
  j["start"] = cellJson(s.start);
  j["goal"] = cellJson(s.goal);
  j["uav"] = toJson(s.uav);
  j["load_kg"] = s.load_kg;
  return j;
}

Scenario scenarioFromJson(const json& json_value, const std::string& source, const std::string& path) {
  const JsonField root(json_value, source, path);
  root.allowOnly({"format", "version", "name", "world", "start", "goal", "uav", "load_kg"});
  if (root.has("format") && root.at("format").string() != kScenarioFormat) {
    root.at("format").fail(std::string("expected \"") + kScenarioFormat + "\"");
  }
  const int version = root.at("version").integer();
  if (version != kScenarioVersion) root.at("version").fail("unsupported version " + std::to_string(version));

  Scenario s;
  s.name = root.stringOr("name", "");
  const JsonField wf = root.at("world");
  wf.allowOnly(
      {"size", "cell_size_m", "origin", "time_step_s", "terrain_m", "obstacles", "obstacle_boxes", "moving_obstacles"});
  const JsonField size = wf.at("size");
  const auto dims = size.integers();
  if (dims.size() != 2 && dims.size() != 3) size.fail("expected [nx, ny] or [nx, ny, nz]");
  for (std::size_t k = 0; k < dims.size(); ++k) {
    if (dims[k] <= 0) size.at(k).fail("must be > 0");
  }
  const int nz = dims.size() == 3 ? dims[2] : 1;
  const double cell = wf.at("cell_size_m").positive();
  if (cell > kMaxCellSize_m) wf.at("cell_size_m").fail("must be at most " + std::to_string(kMaxCellSize_m) + " m");
  checkGridLimits(dims[0], dims[1], nz, source, size.path(), wf.has("terrain_m"));
  VoxelGrid grid(dims[0], dims[1], nz, cell);

  auto check_cell = [&](const JsonField& f, const Cell& c) {
    if (!grid.inBounds(c)) f.fail("cell outside the grid");
  };
  if (wf.has("obstacles")) {
    const JsonField obs = wf.at("obstacles");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const Cell c = cellFrom(obs.at(i), true);
      check_cell(obs.at(i), c);
      grid.setOccupied(c);
    }
  }
  if (wf.has("obstacle_boxes")) {
    const JsonField boxes = wf.at("obstacle_boxes");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const JsonField b = boxes.at(i);
      b.allowOnly({"min", "max"});
      const Cell lo = cellFrom(b.at("min"), true);
      const Cell hi = cellFrom(b.at("max"), true);
      check_cell(b.at("min"), lo);
      check_cell(b.at("max"), hi);
      if (hi.x < lo.x || hi.y < lo.y || hi.z < lo.z) b.fail("max must be >= min on every axis");
      for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
          for (int x = lo.x; x <= hi.x; ++x) grid.setOccupied({x, y, z});
    }
  }

  std::vector<double> terrain;
  if (wf.has("terrain_m")) {
    const JsonField tf = wf.at("terrain_m");
    if (tf.raw().is_number()) {
      const double h = tf.numberIn(-kMaxCoordinate_m, kMaxCoordinate_m);
      if (h != 0.0) terrain.assign(static_cast<std::size_t>(dims[0]) * dims[1], h);
    } else {
      if (tf.size() != static_cast<std::size_t>(dims[1])) tf.fail("expected " + std::to_string(dims[1]) + " rows");
      for (int y = 0; y < dims[1]; ++y) {
        const JsonField row = tf.at(static_cast<std::size_t>(y));
        if (row.size() != static_cast<std::size_t>(dims[0]))
          row.fail("expected " + std::to_string(dims[0]) + " heights");
        for (std::size_t x = 0; x < row.size(); ++x) {
          terrain.push_back(row.at(x).numberIn(-kMaxCoordinate_m, kMaxCoordinate_m));
        }
      }
    }
  }

  std::vector<MovingObstacle> movers;
  if (wf.has("moving_obstacles")) {
    const JsonField mf = wf.at("moving_obstacles");
    for (std::size_t i = 0; i < mf.size(); ++i) {
      const JsonField o = mf.at(i);
      o.allowOnly({"waypoints_m", "speed_mps", "mode", "half_extent_m", "phase_s", "times_s"});
      MovingObstacle m;
      const JsonField path = o.at("waypoints_m");
      if (path.size() == 0) path.fail("needs at least one waypoint");
      for (std::size_t k = 0; k < path.size(); ++k) m.waypoints_m.push_back(vecFrom(path.at(k)));
      m.speed_mps = o.at("speed_mps").numberIn(0.0, kMaxSpeed_mps);
      const std::string mode = o.stringOr("mode", "ping_pong");
      if (mode == "ping_pong") {
        m.mode = MotionMode::PingPong;
      } else if (mode == "loop") {
        m.mode = MotionMode::Loop;
      } else if (mode == "timed") {
        m.mode = MotionMode::Timed;
        const JsonField tf = o.at("times_s");
        if (tf.size() != m.waypoints_m.size()) tf.fail("needs one time per waypoint");
        for (std::size_t k = 0; k < tf.size(); ++k) {
          m.times_s.push_back(tf.at(k).number());
          if (k > 0 && m.times_s[k] < m.times_s[k - 1]) tf.at(k).fail("times must not decrease");
        }
      } else {
        o.at("mode").fail("expected \"ping_pong\", \"loop\" or \"timed\", got \"" + mode + "\"");
      }
      if (m.mode != MotionMode::Timed && o.has("times_s")) o.at("times_s").fail("only for \"mode\": \"timed\"");
      if (o.has("half_extent_m")) {
        m.half_extent_m = vecFrom(o.at("half_extent_m"));
        if (!(m.half_extent_m.array() > 0.0).all()) o.at("half_extent_m").fail("every half extent must be > 0");
      } else {
        m.half_extent_m = Vec3::Constant(0.45 * cell);
      }
      m.phase_s = o.has("phase_s") ? o.at("phase_s").numberIn(-kMaxTime_s, kMaxTime_s) : 0.0;
      movers.push_back(std::move(m));
    }
  }

  GeoOrigin origin;
  if (wf.has("origin")) {
    const JsonField of = wf.at("origin");
    of.allowOnly({"latitude_deg", "longitude_deg", "altitude_m"});
    origin.latitude_deg = of.at("latitude_deg").number();
    origin.longitude_deg = of.at("longitude_deg").number();
    origin.altitude_m = of.has("altitude_m") ? of.at("altitude_m").numberIn(-kMaxCoordinate_m, kMaxCoordinate_m) : 0.0;
    if (std::abs(origin.latitude_deg) > 90.0) of.at("latitude_deg").fail("must lie in [-90, 90]");
    if (std::abs(origin.longitude_deg) > 180.0) of.at("longitude_deg").fail("must lie in [-180, 180]");
  }

  s.uav = root.has("uav") ? uavFromJson(root.at("uav")) : UavParams{};
  const double step = wf.has("time_step_s") ? wf.at("time_step_s").positive() : defaultTimeStep(s.uav, cell, nz == 1);
  if (step > kMaxTime_s) wf.at("time_step_s").fail("must be at most " + std::to_string(kMaxTime_s) + " s");
  try {
    s.world = World(std::move(grid), std::move(terrain), std::move(movers), origin, step);
  } catch (const std::invalid_argument& e) {
    wf.fail(e.what());
  }

  s.start = cellFrom(root.at("start"), true);
  s.goal = cellFrom(root.at("goal"), true);
  auto check_end = [&](const char* key, const Cell& c) {
    const JsonField f = root.at(key);
    if (!s.world.grid().inBounds(c)) f.fail("outside the map");
    if (!s.world.staticFree(c)) f.fail("inside an obstacle");
  };
  check_end("start", s.start);
  check_end("goal", s.goal);
  s.load_kg = root.has("load_kg") ? root.at("load_kg").numberIn(0.0, kMaxLoad_kg) : 0.0;
  return s;
}

Scenario loadScenario(const std::string& path) {
  return scenarioFromJson(readJsonFile(path), path);
}

void saveScenario(const Scenario& scenario, const std::string& path) {
  writeFileAtomic(path, toJson(scenario).dump(1) + "\n");
}

}  // namespace gmaponet::core::io
