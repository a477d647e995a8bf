#pragma once
/// @file Where episodes come from: one fixed map (the paper's mode) or a fresh procedural map per
/// episode (generalisation mode), each seeded, with disjoint map streams for training and evaluation.

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "traffic/prediction.hpp"

#include "core/procedural.hpp"
#include "core/scenario.hpp"
#include "rl/environment.hpp"

namespace gmaponet::rl {

/// Map streams: the same seed never gives a training map that is also an evaluation map.
enum class MapStream : std::uint64_t { Training = 0x7472616eULL, Evaluation = 0x6576616cULL };

/// Closed-loop episodes: the movers fly sim's stochastic traffic instead of their
/// announced motion, and the policy sees them only as the closed-loop simulator's planners do (the
/// broadcast or sensed positions and last-step velocities, extrapolated at constant velocity; never
/// their future). Rewards and collisions are judged against the realised tracks. The static map is
/// known (traffic::MapKnowledge::Known). Off: the world's movers, whose whole future the observation reads
/// (the open-loop training of the shipped policy).
struct ClosedLoopSource {
  bool enabled = false;
  double deviation = 1.0;             ///< traffic::DeviationSettings::fromLevel, [0, 1] (gmaponet fly --deviation)
  double noncooperative_share = 0.2;  ///< share of movers that broadcast nothing, [0, 1] (fly --noncooperative)
  double sensing_radius_cells = 3.0;  ///< where silent movers become visible, >= 2 (fly --sensing-radius-cells)
  /// How the policy's observation predicts the movers (fly --prediction): `cv` by default, the model
  /// the shipped policy was trained with; `safe` calibrates its radii per episode.
  traffic::PredictionModel prediction = traffic::PredictionModel::ConstantVelocity;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// A description of the episodes, small enough to store in a checkpoint.
struct EpisodeSource {
  enum class Kind { Builtin, Procedural };
  Kind kind = Kind::Builtin;
  std::string builtin = "paper-3d";     ///< Kind::Builtin: a core::builtinScenario name
  core::ProceduralSettings procedural;  ///< Kind::Procedural: the map family (its seed is replaced per episode)
  ClosedLoopSource closed_loop;         ///< either kind: fresh seeded traffic per episode (maps with movers)

  /// "paper-3d" or "procedural 32x32x8 density 0.2 moving 4", followed by
  /// ", closed loop deviation 1 noncooperative 0.2 sensing 3" for closed-loop episodes.
  std::string describe() const;
  nlohmann::json toJson() const;
  /// Throws std::invalid_argument naming the field.
  static EpisodeSource fromJson(const nlohmann::json& j);
};

/// Seed of map `index` of a stream: a SplitMix64 mix of (seed, stream, index).
std::uint64_t mapSeed(std::uint64_t seed, MapStream stream, std::uint64_t index);
/// Seed of the closed-loop traffic of episode `index` of a stream (independent of its map seed).
std::uint64_t trafficSeed(std::uint64_t seed, MapStream stream, std::uint64_t index);

/// Produces episode maps. Fixed sources build their map once and hand out the same one.
class EpisodeMaps {
 public:
  /// Throws std::invalid_argument for an unknown built-in or bad procedural settings, and when the
  /// connectivity does not fit the maps (4/8 need 2D, 6/18/26 need 3D).
  EpisodeMaps(EpisodeSource source, const EnvSettings& env);

  /// Map of episode `index` of a stream. Procedural maps are generated from mapSeed(seed, stream,
  /// index); throws std::runtime_error when no solvable map exists for them. Closed-loop sources
  /// attach the episode's traffic, simulated from trafficSeed(seed, stream, index) over the step
  /// limit (a fixed map then gets fresh traffic per episode).
  std::shared_ptr<const EpisodeMap> map(std::uint64_t seed, MapStream stream, std::uint64_t index) const;
  /// The scenario of that episode (for a fixed source, the scenario itself).
  core::Scenario scenario(std::uint64_t seed, MapStream stream, std::uint64_t index) const;

  const EpisodeSource& source() const { return source_; }
  core::Connectivity connectivity() const { return connectivity_; }
  bool fixed() const { return source_.kind == EpisodeSource::Kind::Builtin; }

 private:
  std::shared_ptr<const EpisodeMap> withTraffic(std::shared_ptr<const EpisodeMap> map, std::uint64_t seed) const;

  EpisodeSource source_;
  EnvSettings env_;
  core::Connectivity connectivity_;
  std::shared_ptr<const core::Scenario> fixed_scenario_;
  std::shared_ptr<const EpisodeMap> fixed_map_;
};

}  // namespace gmaponet::rl
