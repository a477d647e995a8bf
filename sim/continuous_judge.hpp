#pragma once
/// @file A closed-loop flight judged in continuous time (core/continuous_collision.hpp) beside the
/// grid's judgement (sim/flight.hpp), and why the two differ when they do.
///
/// The flown trajectory of a grid flight is piecewise linear: the UAV is at the centre of cells[k]
/// at t = k · timeStep() and flies straight between (a hover is a piece that stays put). Its box is
/// its cell (half a cell on every axis, open): the box the grid's rule gives it at the step instants,
/// so that the two judgements differ only in the instants they look at and in the grid's extra
/// cells. A flight that ended on a mover collision is flown to the end of the move that collided (a
/// flight that ended on a static collision or off the map, to the cell before). The movers' boxes
/// follow their realised tracks (traffic/traffic.hpp), linear within a step. The judgement is exact
/// over [0, end of the flown trajectory].
///
/// Where the two disagree (JudgementDifference), the cause is named (DifferenceCause):
/// - grid only (the grid's rule called a mover collision, the boxes never overlapped): the rule
///   found a mover in a bounding-box cell of a diagonal move at arrival, a cell the UAV's box does
///   not enter (BoundingBoxCell);
/// - continuous only (the boxes overlapped, the grid called no mover collision), or continuous
///   earlier (both, but the boxes overlapped in a step before the one the grid called): the overlap
///   began and ended between two step instants. The rule forbids a swap (the mover in the UAV's
///   target at the start of the step and in its source at the end), not one half of it: the UAV
///   entered a cell the mover was leaving within the step (EnteredAsItLeft: the mover covered the
///   target at the start of the step), or left a cell the mover was entering (LeftAsItEntered: it
///   covered the source at the end); otherwise the mover crossed the move mid-step, in neither of
///   its cells at either instant (CrossedMidStep). Or the overlap held at t = 0, before the first
///   move (AtStart: the grid judges a cell on arrival, and the start is never arrived at).
/// Target and Swap name the grid's other clauses; they imply an overlap (at arrival; half-way
/// through the step), so a grid-only difference with those causes would be a rounding at touching
/// boxes.

#include <string>
#include <vector>

#include "core/continuous_collision.hpp"
#include "core/grid_moves.hpp"
#include "core/objective.hpp"
#include "core/trajectory.hpp"
#include "core/uav.hpp"
#include "core/world.hpp"
#include "sim/flight.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::sim {

/// How the continuous judgement relates to the grid's.
enum class JudgementDifference {
  None,               ///< both found a mover collision in the same step, or neither found one
  GridOnly,           ///< the grid called a mover collision, the boxes never overlapped
  ContinuousOnly,     ///< the boxes overlapped, the grid called no mover collision
  ContinuousEarlier,  ///< both, the overlap in an earlier step than the grid's collision
};

/// What makes them differ (None when they agree).
enum class DifferenceCause {
  None,
  BoundingBoxCell,  ///< the grid's rule: a mover in a bounding-box cell of the move at arrival
  Target,           ///< the grid's rule: a mover in the cell reached at arrival
  Swap,             ///< the grid's rule: the mover and the UAV swapped cells
  EnteredAsItLeft,  ///< between the step instants: the UAV entered the cell the mover was leaving
  LeftAsItEntered,  ///< between the step instants: the UAV left the cell the mover was entering
  CrossedMidStep,   ///< between the step instants, the mover in neither cell of the move at either instant
  AtStart,          ///< an overlap at t = 0, before the first move
};

/// "none", "grid_only", "continuous_only", "continuous_earlier".
std::string toString(JudgementDifference d);
/// "", "bounding_box_cell", "target", "swap", "entered_as_it_left", "left_as_it_entered",
/// "crossed_mid_step", "at_start".
std::string toString(DifferenceCause c);

/// One flight judged in continuous time.
struct ContinuousJudgement {
  core::ContinuousContact contact;  ///< the flown trajectory against every mover's realised track
  int contact_step = -1;            ///< contact: the step whose move the first contact falls in (−1: none)
  /// True for the three causes of an overlap between the step instants.
  static bool betweenSteps(DifferenceCause c) {
    return c == DifferenceCause::EnteredAsItLeft || c == DifferenceCause::LeftAsItEntered ||
           c == DifferenceCause::CrossedMidStep;
  }
  /// Contact: how far the UAV and the mover of the first contact moved in the contact step, cells
  /// (the UAV: 0 hovering, 1, √2 or √3), and whether that mover broadcasts.
  double contact_uav_move_cells = 0.0;
  double contact_mover_move_cells = 0.0;
  bool contact_cooperative = true;
  bool grid_collision = false;      ///< the grid's rule ended the flight on a mover
  JudgementDifference difference = JudgementDifference::None;
  DifferenceCause cause = DifferenceCause::None;
  /// Over the completed moves (the span of FlightResult::length_m and timeS()): length and
  /// duration of the flown trajectory (equal to the grid's figures: the grid flight is this
  /// trajectory), and eq 32 on it with the mission's load.
  double flown_length_m = 0.0;
  double flown_time_s = 0.0;
  core::ObjectiveTerms flown_objective;
};

/// The flown trajectory of the cells, one move per step from t = 0 (hovers as speed-0 segments).
core::Trajectory flownTrajectory(const std::vector<core::Cell>& cells, const core::VoxelGrid& grid,
                                 double time_step_s, double load_kg);

/// The UAV's box along the cells (the centres at the step instants, half a cell on every axis).
core::BoxTrack flownBoxTrack(const std::vector<core::Cell>& cells, const core::VoxelGrid& grid, double time_step_s);

/// The movers' boxes along their realised tracks (samples at t = k · time step, k = −1 …).
std::vector<core::BoxTrack> moverBoxTracks(const traffic::Traffic& traffic);

/// Judges `flight` (flown on `world` with `connectivity` against `traffic`) in continuous time and
/// sets the difference from its grid judgement. `uav` and `load_kg` give eq 32.
ContinuousJudgement judgeContinuous(const FlightResult& flight, const traffic::Traffic& traffic,
                                    const core::World& world, core::Connectivity connectivity,
                                    const core::UavParams& uav, double load_kg);

}  // namespace gmaponet::sim
