#pragma once
/// @file Operational intents and their conformance monitor.
///
/// A cooperative mover shares, besides its position and velocity, its operational intent: the
/// announced route and timing (its core::MovingObstacle, the way a U-space / ASTM F3548 operational
/// intent announces a 4D volume). Silent movers never have one.
///
/// The monitor follows where on its intent a mover is. Its progress τ is the time parameter of the
/// intent (position ≈ intent.positionAt(τ)); it starts on the schedule (τ = k · timeStep) and is
/// re-synchronised every step, so a mover that runs early or late along its announced route (speed
/// noise, a stop) still conforms: the monitor judges the route, and the intent's timing only as the
/// first guess. A mover conforms when its position lies within the tolerance of the intent's position
/// at the matched progress; one that left its route (a detour) is non-conforming until it is back on
/// the route within the tolerance.
///
/// Matching, each step: the scheduled progress first (exact on the schedule), then progress rates 0 …
/// 2 × the announced speed from the previous progress, then, when neither is within the tolerance, a
/// scan of the whole route (every tenth of a cell of arc) scored by distance plus the difference of
/// the observed and announced velocities (which tells the two passes of a ping-pong route apart).

#include <vector>

#include "core/geometry.hpp"
#include "core/moving_obstacle.hpp"

namespace gmaponet::traffic {

/// Where a cooperative mover is on its operational intent.
class ConformanceMonitor {
 public:
  ConformanceMonitor() = default;
  /// `intent` must outlive the monitor. Tolerance in metres (> 0), time step in seconds (> 0).
  ConformanceMonitor(const core::MovingObstacle& intent, double tolerance_m, double time_step_s, double cell_size_m);

  /// The reading of step k: position and velocity now. Returns whether the mover conforms.
  bool update(int step, const core::Vec3& position_m, const core::Vec3& velocity_mps);
  bool conforming() const { return conforming_; }
  /// Matched progress on the intent, seconds (meaningful while conforming).
  double progressS() const { return progress_s_; }
  /// Distance from the mover to its intent at the matched progress at the last update, metres.
  double offsetM() const { return offset_m_; }
  const core::MovingObstacle* intent() const { return intent_; }

 private:
  const core::MovingObstacle* intent_ = nullptr;
  double tolerance_m_ = 0.0;
  double dt_ = 1.0;
  double cell_m_ = 1.0;
  double progress_s_ = 0.0;
  double offset_m_ = 0.0;
  bool conforming_ = true;
  bool started_ = false;
};

/// The intent's motion from progress τ on, as a mover whose clock starts now: positionAt(t) of the
/// result is intent.positionAt(τ + t) (a copy with its phase, or for a timetable its times, shifted).
core::MovingObstacle intentFrom(const core::MovingObstacle& intent, double progress_s);

}  // namespace gmaponet::traffic
