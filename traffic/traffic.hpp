#pragma once
/// @file Stochastic traffic: how the moving obstacles really move during a closed-loop flight.
///
/// Every mover of a world announces its motion (its core::MovingObstacle: a polyline flown at
/// constant speed, ping-pong or loop). What it really does deviates from the announcement in three
/// seeded ways, each scaled by DeviationSettings:
/// - speed noise: its progress rate is v · f_k with f_k = clamp(1 + e_k, 0.1, 2), e an AR(1) process
///   (correlation 0.8 per step, stationary standard deviation `speed_noise`);
/// - random stops: at each step, with probability `stop_probability`, it hovers for 1 to
///   `max_stop_steps` steps (uniform);
/// - random turns at junctions: whenever it passes a vertex of its route (the ends of a ping-pong
///   run included), with probability `turn_probability` it turns off the route along a random axis
///   direction perpendicular to the one it arrived in, flies 1 to `max_detour_cells` cells (uniform,
///   shortened to the statically free cells in that direction; no turn when there are none), then
///   flies straight to the route's next vertex (back through the junction when that straight line
///   crosses a static obstacle) and carries on along the route from there.
/// With every probability and the noise at 0 the realised motion is the announced one exactly:
/// position at step k = MovingObstacle::positionAt(k · timeStep()).
///
/// A share of the movers is non-cooperative (it broadcasts nothing; traffic/sensing.hpp); which ones is
/// drawn from the same seed. Each mover draws from its own generator (seed, mover index), so the
/// motion of one mover does not depend on how many draws another made.
///
/// Traffic is generated for the whole flight before it starts: movers do not react to the UAV, so
/// their realised trajectories are a property of the episode, identical for every planner flown on
/// it, and the hindsight optimum (sim/hindsight.hpp) is computed on exactly what was flown against.

#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "core/reachability.hpp"
#include "core/world.hpp"

namespace gmaponet::traffic {

/// How far movers deviate from what they announce. All zero: they keep to their announced motion.
struct DeviationSettings {
  double speed_noise = 0.0;           ///< stationary standard deviation of the speed factor, [0, 1]
  double stop_probability = 0.0;      ///< per step, of starting a stop, [0, 1]
  int max_stop_steps = 5;             ///< a stop lasts 1..max steps (≥ 1)
  double turn_probability = 0.0;      ///< per junction passed, of turning off the route, [0, 1]
  int max_detour_cells = 3;           ///< length of the leg after a turn, 1..max cells (≥ 1)
  double noncooperative_share = 0.0;  ///< fraction of movers that broadcast nothing, [0, 1]

  /// The one-number deviation level of `gmaponet fly --deviation x`, x in [0, 1]: speed noise 0.3 x,
  /// stops with probability 0.05 x per step (1–5 steps), turns with probability 0.5 x per junction
  /// (legs of 1–3 cells). Level 0 is the announced motion. The non-cooperative share is separate.
  static DeviationSettings fromLevel(double level, double noncooperative_share = 0.0);
  /// True when the realised motion can differ from the announced one.
  bool deviates() const { return speed_noise > 0.0 || stop_probability > 0.0 || turn_probability > 0.0; }
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Where one mover really was: its box centre at every step k = −1 … last (step −1 is one step
/// before the flight starts, so that a velocity is defined at step 0).
struct MoverTrack {
  std::vector<core::Vec3> positions_m;  ///< positions_m[k + 1] is the centre at step k
  core::Vec3 half_extent_m = core::Vec3::Constant(0.45);
  bool cooperative = true;  ///< broadcasts its state (false: seen only within the sensing radius)

  /// Centre at step k (held before −1 and after the last step).
  const core::Vec3& at(int step) const;
  /// Last step with a sample.
  int lastStep() const { return static_cast<int>(positions_m.size()) - 2; }
};

/// The realised trajectories of every mover of one episode.
struct Traffic {
  std::vector<MoverTrack> movers;  ///< in the order of World::movers()
  double time_step_s = 1.0;        ///< duration of a step (the world's)

  /// Centre of mover i at time t: the samples at the steps, linear in between (a step is flown at
  /// constant velocity), held outside the sampled steps.
  core::Vec3 positionAt(std::size_t mover, double t_s) const;
  /// Boxes of every mover at time t (the form core::MoverTimeline reads).
  void boxesAt(double t_s, std::vector<core::MoverBox>& out) const;
  /// A timeline of these tracks over `world`'s grid and time step (the reference must outlive it).
  core::MoverTimeline timeline(const core::World& world) const;
};

/// Realised traffic of the world's movers for steps −1 … `steps`, from one seed. Same world,
/// settings, steps and seed: the same traffic. Turns go only through the world's statically free
/// cells. Throws std::invalid_argument on invalid settings or a negative number of steps.
Traffic simulateTraffic(const core::World& world, const DeviationSettings& deviation, int steps, std::uint64_t seed);

}  // namespace gmaponet::traffic
