#include "core/planner.hpp"

#include <sstream>

namespace gmaponet::core {

std::string toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
    case PlanStatus::Failed: return "failed";
  }
  return "failed";
}

namespace {

std::string describeEnd(const World& world, const Cell& c, double t) {
  const bool outside = !world.grid().inBounds(c);
  if (!outside && world.staticFree(c) && !world.movingOccupied(c, t)) return {};  // no text for a good end
  std::ostringstream os;
  os << "cell " << c;
  if (outside) {
    os << " is outside the " << world.grid().nx() << "x" << world.grid().ny() << "x" << world.grid().nz() << " map";
  } else if (!world.staticFree(c)) {
    os << " is inside an obstacle";
  } else if (world.movingOccupied(c, t)) {
    os << " is covered by a moving obstacle at t = " << t << " s";
  } else {
    return {};
  }
  return os.str();
}

}  // namespace

PlanStatus checkQueryEnds(const World& world, const PlanQuery& query, std::string* message) {
  if (auto why = describeEnd(world, query.start, query.start_time_s); !why.empty()) {
    if (message) *message = "start " + why;
    return PlanStatus::InvalidStart;
  }
  // The goal is checked statically: a mover may well leave it before the vehicle arrives.
  if (!world.grid().inBounds(query.goal) || !world.staticFree(query.goal)) {
    if (message) *message = "goal " + describeEnd(world, query.goal, -1.0);
    return PlanStatus::InvalidGoal;
  }
  return PlanStatus::Success;
}

std::vector<Vec3> cellCenters(const VoxelGrid& grid, const std::vector<Cell>& cells) {
  std::vector<Vec3> out;
  out.reserve(cells.size());
  for (const auto& c : cells) out.push_back(grid.center(c));
  return out;
}

std::vector<double> constantSpeedTimes(const std::vector<Vec3>& waypoints, double speed_mps, double t0_s) {
  std::vector<double> t;
  t.reserve(waypoints.size());
  double now = t0_s;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (i > 0) now += (waypoints[i] - waypoints[i - 1]).norm() / speed_mps;
    t.push_back(now);
  }
  return t;
}

std::vector<double> planTimes(const PlanResult& result, const World& world, double start_time_s) {
  if (!result.times_s.empty()) return result.times_s;
  return constantSpeedTimes(result.waypoints_m, world.cellSize() / world.timeStep(), start_time_s);
}

Trajectory flyAsPlanned(const PlanResult& result, const World& world, double load_kg, double start_time_s) {
  Trajectory t;
  t.positions_m = result.waypoints_m;
  t.times_s = planTimes(result, world, start_time_s);
  t.load_kg = load_kg;
  for (std::size_t i = 0; i + 1 < t.positions_m.size(); ++i) {
    const double len = t.segmentLength(i);
    const double dt = t.times_s[i + 1] - t.times_s[i];
    t.speeds_mps.push_back(len > 1e-12 && dt > 0.0 ? len / dt : 0.0);
  }
  return t;
}

std::vector<std::size_t> turnIndices(const std::vector<Cell>& cells) {
  std::vector<std::size_t> keep;
  if (cells.empty()) return keep;
  keep.push_back(0);
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
    const Cell a{cells[i].x - cells[i - 1].x, cells[i].y - cells[i - 1].y, cells[i].z - cells[i - 1].z};
    const Cell b{cells[i + 1].x - cells[i].x, cells[i + 1].y - cells[i].y, cells[i + 1].z - cells[i].z};
    if (a != b) keep.push_back(i);
  }
  if (cells.size() > 1) keep.push_back(cells.size() - 1);
  return keep;
}

}  // namespace gmaponet::core
