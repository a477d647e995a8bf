#include "sim/continuous_judge.hpp"

#include <algorithm>
#include <cmath>

#include "sim/pilots.hpp"

namespace gmaponet::sim {

using core::Cell;
using core::Vec3;

std::string toString(JudgementDifference d) {
  switch (d) {
    case JudgementDifference::None:
      return "none";
    case JudgementDifference::GridOnly:
      return "grid_only";
    case JudgementDifference::ContinuousOnly:
      return "continuous_only";
    case JudgementDifference::ContinuousEarlier:
      return "continuous_earlier";
  }
  return "?";
}

std::string toString(DifferenceCause c) {
  switch (c) {
    case DifferenceCause::None:
      return "";
    case DifferenceCause::BoundingBoxCell:
      return "bounding_box_cell";
    case DifferenceCause::Target:
      return "target";
    case DifferenceCause::Swap:
      return "swap";
    case DifferenceCause::EnteredAsItLeft:
      return "entered_as_it_left";
    case DifferenceCause::LeftAsItEntered:
      return "left_as_it_entered";
    case DifferenceCause::CrossedMidStep:
      return "crossed_mid_step";
    case DifferenceCause::AtStart:
      return "at_start";
  }
  return "?";
}

core::Trajectory flownTrajectory(const std::vector<Cell>& cells, const core::VoxelGrid& grid, double time_step_s,
                                 double load_kg) {
  core::Trajectory t;
  t.load_kg = load_kg;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    t.positions_m.push_back(grid.center(cells[k]));
    t.times_s.push_back(static_cast<double>(k) * time_step_s);
    if (k > 0) t.speeds_mps.push_back((t.positions_m[k] - t.positions_m[k - 1]).norm() / time_step_s);
  }
  return t;
}

core::BoxTrack flownBoxTrack(const std::vector<Cell>& cells, const core::VoxelGrid& grid, double time_step_s) {
  core::BoxTrack b;
  b.half_extent_m = Vec3::Constant(grid.cellSize() / 2.0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    b.times_s.push_back(static_cast<double>(k) * time_step_s);
    b.centres_m.push_back(grid.center(cells[k]));
  }
  return b;
}

std::vector<core::BoxTrack> moverBoxTracks(const traffic::Traffic& traffic) {
  std::vector<core::BoxTrack> out;
  out.reserve(traffic.movers.size());
  for (const traffic::MoverTrack& m : traffic.movers) {
    core::BoxTrack b;
    b.half_extent_m = m.half_extent_m;
    b.centres_m = m.positions_m;
    for (std::size_t k = 0; k < m.positions_m.size(); ++k)
      b.times_s.push_back((static_cast<double>(k) - 1.0) * traffic.time_step_s);  // sample k is step k − 1
    out.push_back(std::move(b));
  }
  return out;
}

namespace {

// The clause of core::moveCollidesWithMovers that called the move from → to (at t0) a collision.
DifferenceCause gridClause(const traffic::Traffic& traffic, const core::World& world, const Cell& from,
                           const Cell& to, core::Connectivity connectivity, double t0_s) {
  const double cs = world.cellSize();
  const double t1 = t0_s + world.timeStep();
  const core::Move* move = moveBetween(from, to, connectivity);
  bool box_cell = false;
  bool swap = false;
  for (std::size_t i = 0; i < traffic.movers.size(); ++i) {
    const Vec3 at1 = traffic.positionAt(i, t1);
    const Vec3& h = traffic.movers[i].half_extent_m;
    if (core::boxOverlapsCell(at1, h, to, cs)) return DifferenceCause::Target;
    if (move != nullptr) {
      for (const auto& o : move->box_offsets)
        box_cell = box_cell || core::boxOverlapsCell(at1, h, {from.x + o[0], from.y + o[1], from.z + o[2]}, cs);
    }
    swap = swap || core::boxOverlapsCell(traffic.positionAt(i, t0_s), h, to, cs);
  }
  if (box_cell) return DifferenceCause::BoundingBoxCell;
  return swap ? DifferenceCause::Swap : DifferenceCause::None;
}

}  // namespace

ContinuousJudgement judgeContinuous(const FlightResult& flight, const traffic::Traffic& traffic,
                                    const core::World& world, core::Connectivity connectivity,
                                    const core::UavParams& uav, double load_kg) {
  const core::VoxelGrid& grid = world.grid();
  const double dt = world.timeStep();
  ContinuousJudgement j;
  j.grid_collision = flight.end == FlightEnd::MoverCollision;
  std::vector<Cell> flown = flight.cells;
  if (j.grid_collision && !flight.records.empty()) flown.push_back(flight.records.back().decided);
  const core::BoxTrack uav_box = flownBoxTrack(flown, grid, dt);
  const std::vector<core::BoxTrack> movers = moverBoxTracks(traffic);
  j.contact = core::judgeLinear(uav_box, movers, 0.0, static_cast<double>(flown.size() - 1) * dt);

  const core::Trajectory completed = flownTrajectory(flight.cells, grid, dt, load_kg);
  j.flown_length_m = completed.length();
  j.flown_time_s = completed.duration();
  j.flown_objective = core::evaluateObjective(completed, uav);

  if (j.contact.collided) {
    const int last_step = std::max(0, static_cast<int>(flown.size()) - 2);
    j.contact_step = std::min(last_step, static_cast<int>(std::floor(j.contact.first_contact_s / dt + 1e-9)));
    const auto k = static_cast<std::size_t>(j.contact_step);
    const double cs = grid.cellSize();
    if (k + 1 < flown.size()) j.contact_uav_move_cells = (grid.center(flown[k + 1]) - grid.center(flown[k])).norm() / cs;
    const traffic::MoverTrack& hit = traffic.movers[j.contact.first_mover];
    j.contact_mover_move_cells = (hit.at(j.contact_step + 1) - hit.at(j.contact_step)).norm() / cs;
    j.contact_cooperative = hit.cooperative;
    // An overlap found by the grid's rule holds at an arrival instant; one it missed did not (but
    // at t = 0, which the rule never reads).
    const bool earlier = j.grid_collision && j.contact_step < flight.end_step;
    if (!j.grid_collision || earlier) {
      j.difference = j.grid_collision ? JudgementDifference::ContinuousEarlier : JudgementDifference::ContinuousOnly;
      const Vec3 offset = movers[j.contact.first_mover].positionAt(0.0) - uav_box.positionAt(0.0);
      const Vec3 half_sum = uav_box.half_extent_m + movers[j.contact.first_mover].half_extent_m;
      const bool at_start = (offset.cwiseAbs() - half_sum).maxCoeff() < 0.0;
      const Cell& from = flown[k];
      const Cell& to = k + 1 < flown.size() ? flown[k + 1] : from;
      const double t0 = static_cast<double>(j.contact_step) * dt;
      const Vec3& h = hit.half_extent_m;
      if (at_start) {
        j.cause = DifferenceCause::AtStart;
      } else if (to != from && core::boxOverlapsCell(traffic.positionAt(j.contact.first_mover, t0), h, to, cs)) {
        j.cause = DifferenceCause::EnteredAsItLeft;
      } else if (to != from && core::boxOverlapsCell(traffic.positionAt(j.contact.first_mover, t0 + dt), h, from, cs)) {
        j.cause = DifferenceCause::LeftAsItEntered;
      } else {
        j.cause = DifferenceCause::CrossedMidStep;
      }
    }
  } else if (j.grid_collision) {
    j.difference = JudgementDifference::GridOnly;
    j.cause = gridClause(traffic, world, flight.cells.back(), flown.back(), connectivity,
                         static_cast<double>(flight.end_step) * dt);
  }
  return j;
}

}  // namespace gmaponet::sim
