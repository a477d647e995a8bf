#pragma once
/// @file What the UAV knows at each step of a flight: the static map (known, or discovered within a
/// sensing radius) and the movers' broadcast or sensed states. Only the present and the past are
/// read: the state at step k comes from the tracks at steps k and k − 1.
///
/// - Cooperative movers broadcast (Remote ID / ADS-B) their position at step k and their velocity,
///   the displacement of the last step: (p_k − p_{k−1}) / timeStep. Everywhere, every step.
/// - Non-cooperative movers broadcast nothing: they are seen only while their box is within the
///   sensing radius of the UAV; the velocity is the last step's displacement when the mover was also
///   seen at step k − 1, else zero (a first sighting gives no velocity).
/// - Static map, Discovered: cells are unknown until their centre comes within the sensing radius of
///   the UAV; unknown cells are taken as free (the optimistic assumption of exploration planners).
///   The map's bounds are known. Known: the true map from the start.
/// - Operational intents (traffic/intent.hpp): every cooperative mover also shares its announced
///   route and timing; a conformance monitor per cooperative mover says whether it keeps to it (within
///   `conformance_tolerance_cells`) and where on it it is.

#include <cstddef>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/voxel_grid.hpp"
#include "core/world.hpp"
#include "traffic/intent.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::traffic {

/// How much of the static map the UAV has.
enum class MapKnowledge {
  Known,       ///< the whole map from the start
  Discovered,  ///< only what came within the sensing radius; the rest is taken as free
};

/// "known", "discovered".
std::string toString(MapKnowledge knowledge);
/// Parses "known" / "discovered"; throws std::invalid_argument otherwise.
MapKnowledge parseMapKnowledge(const std::string& text);

/// Sensors of the UAV.
struct SensingSettings {
  MapKnowledge map = MapKnowledge::Known;
  /// Sensing radius in cells (static map discovery, non-cooperative movers), ≥ 2 so that every
  /// cell a move can reach is always seen before the move.
  double radius_cells = 3.0;
  /// A cooperative mover farther than this from its operational intent is non-conforming, cells (> 0).
  double conformance_tolerance_cells = 0.5;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// What the UAV knows of one mover at one step.
struct MoverEstimate {
  std::size_t mover = 0;    ///< index into World::movers()
  core::Vec3 position_m;    ///< box centre now
  core::Vec3 velocity_mps;  ///< broadcast or estimated velocity
  core::Vec3 half_extent_m;
  bool cooperative = true;
  /// Cooperative movers: the operational intent (the announced motion); silent movers: none.
  const core::MovingObstacle* intent = nullptr;
  bool conforming = false;        ///< keeps to its intent (traffic::ConformanceMonitor); false without one
  double intent_progress_s = 0.0;  ///< where on its intent it is (conforming movers)
  int first_seen_step = 0;        ///< the first step the UAV knew of it (cooperative: 0)
  /// Whether a velocity was measured (a silent mover first seen has none: velocity_mps is then zero).
  bool has_velocity = true;
};

/// The UAV's sensors over one flight. sense() is called once per step, in order.
class Sensor {
 public:
  /// The references must outlive the sensor. Throws std::invalid_argument on invalid settings.
  Sensor(const core::World& truth, const Traffic& traffic, const SensingSettings& settings);

  /// Takes the readings of step k with the UAV at `uav_m`; returns true when the known static map
  /// changed (a newly seen obstacle).
  bool sense(int step, const core::Vec3& uav_m);
  /// The static map as known now.
  const core::VoxelGrid& knownGrid() const { return known_; }
  /// The movers known now (cooperative ones always, non-cooperative ones when seen).
  const std::vector<MoverEstimate>& movers() const { return movers_; }
  /// The first step mover i was known (−1: never yet).
  int firstSeen(std::size_t mover) const { return first_seen_[mover]; }

 private:
  const core::World* truth_;
  const Traffic* traffic_;
  SensingSettings settings_;
  core::VoxelGrid known_;
  std::vector<std::uint8_t> revealed_;
  std::vector<int> last_seen_;   ///< per mover, the last step it was seen (−2: never)
  std::vector<int> first_seen_;  ///< per mover, the first step it was seen (−1: never)
  std::vector<ConformanceMonitor> monitors_;  ///< per mover (cooperative ones used)
  std::vector<MoverEstimate> movers_;
};

}  // namespace gmaponet::traffic
