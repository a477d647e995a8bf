#pragma once
/// @file Where episodes come from: one fixed map (the paper's mode) or a fresh procedural map per
/// episode (generalisation mode), each seeded, with disjoint map streams for training and evaluation.

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/procedural.hpp"
#include "core/scenario.hpp"
#include "rl/environment.hpp"

namespace gmaponet::rl {

/// Map streams: the same seed never gives a training map that is also an evaluation map.
enum class MapStream : std::uint64_t { Training = 0x7472616eULL, Evaluation = 0x6576616cULL };

/// A description of the episodes, small enough to store in a checkpoint.
struct EpisodeSource {
  enum class Kind { Builtin, Procedural };
  Kind kind = Kind::Builtin;
  std::string builtin = "paper-3d";     ///< Kind::Builtin: a core::builtinScenario name
  core::ProceduralSettings procedural;  ///< Kind::Procedural: the map family (its seed is replaced per episode)

  /// "paper-3d" or "procedural 32x32x8 density 0.2 moving 4".
  std::string describe() const;
  nlohmann::json toJson() const;
  /// Throws std::invalid_argument naming the field.
  static EpisodeSource fromJson(const nlohmann::json& j);
};

/// Seed of map `index` of a stream: a SplitMix64 mix of (seed, stream, index).
std::uint64_t mapSeed(std::uint64_t seed, MapStream stream, std::uint64_t index);

/// Produces episode maps. Fixed sources build their map once and hand out the same one.
class EpisodeMaps {
 public:
  /// Throws std::invalid_argument for an unknown built-in or bad procedural settings, and when the
  /// connectivity does not fit the maps (4/8 need 2D, 6/18/26 need 3D).
  EpisodeMaps(EpisodeSource source, const EnvSettings& env);

  /// Map of episode `index` of a stream. Procedural maps are generated from mapSeed(seed, stream,
  /// index); throws std::runtime_error when no solvable map exists for them.
  std::shared_ptr<const EpisodeMap> map(std::uint64_t seed, MapStream stream, std::uint64_t index) const;
  /// The scenario of that episode (for a fixed source, the scenario itself).
  core::Scenario scenario(std::uint64_t seed, MapStream stream, std::uint64_t index) const;

  const EpisodeSource& source() const { return source_; }
  core::Connectivity connectivity() const { return connectivity_; }
  bool fixed() const { return source_.kind == EpisodeSource::Kind::Builtin; }

 private:
  EpisodeSource source_;
  core::Connectivity connectivity_;
  std::shared_ptr<const core::Scenario> fixed_scenario_;
  std::shared_ptr<const EpisodeMap> fixed_map_;
};

}  // namespace gmaponet::rl
