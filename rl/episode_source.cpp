#include "rl/episode_source.hpp"

#include "traffic/calibration.hpp"

#include <sstream>
#include <stdexcept>

#include "core/builtin_scenarios.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::rl {

void ClosedLoopSource::validate() const {
  if (!(deviation >= 0.0 && deviation <= 1.0)) throw std::invalid_argument("closed_loop.deviation must lie in [0, 1]");
  if (!(noncooperative_share >= 0.0 && noncooperative_share <= 1.0)) {
    throw std::invalid_argument("closed_loop.noncooperative_share must lie in [0, 1]");
  }
  traffic::SensingSettings sensing;
  sensing.radius_cells = sensing_radius_cells;
  try {
    sensing.validate();
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("closed_loop.sensing_radius_cells must be >= 2");
  }
}

std::string EpisodeSource::describe() const {
  std::ostringstream s;
  if (kind == Kind::Builtin) {
    s << builtin;
  } else {
    s << "procedural " << procedural.nx << "x" << procedural.ny << "x" << procedural.nz << " density "
      << procedural.density << " moving " << procedural.moving;
  }
  if (closed_loop.enabled) {
    s << ", closed loop deviation " << closed_loop.deviation << " noncooperative " << closed_loop.noncooperative_share
      << " sensing " << closed_loop.sensing_radius_cells;
    if (closed_loop.prediction != traffic::PredictionModel::ConstantVelocity) {
      s << " prediction " << traffic::toString(closed_loop.prediction);
    }
  }
  return s.str();
}

nlohmann::json EpisodeSource::toJson() const {
  nlohmann::json j;
  if (kind == Kind::Builtin) {
    j = {{"kind", "builtin"}, {"name", builtin}};
  } else {
    j = {{"kind", "procedural"},
         {"size", {procedural.nx, procedural.ny, procedural.nz}},
         {"cell_size_m", procedural.cell_size_m},
         {"density", procedural.density},
         {"moving", procedural.moving},
         {"mover_min_cells_per_step", procedural.mover_min_cells_per_step},
         {"mover_max_cells_per_step", procedural.mover_max_cells_per_step},
         {"min_start_goal_fraction", procedural.min_start_goal_fraction}};
  }
  // Written only when on, so that open-loop sources keep the form every earlier checkpoint has.
  if (closed_loop.enabled) {
    j["closed_loop"] = {{"deviation", closed_loop.deviation},
                        {"noncooperative_share", closed_loop.noncooperative_share},
                        {"sensing_radius_cells", closed_loop.sensing_radius_cells}};
    // Written only when it is not the default, so that checkpoints of cv training stay as they were.
    if (closed_loop.prediction != traffic::PredictionModel::ConstantVelocity) {
      j["closed_loop"]["prediction"] = traffic::toString(closed_loop.prediction);
    }
  }
  return j;
}

EpisodeSource EpisodeSource::fromJson(const nlohmann::json& j) {
  EpisodeSource s;
  try {
    const std::string kind = j.at("kind").get<std::string>();
    if (kind == "builtin") {
      s.kind = Kind::Builtin;
      s.builtin = j.at("name").get<std::string>();
    } else if (kind == "procedural") {
      s.kind = Kind::Procedural;
      const auto& size = j.at("size");
      s.procedural.nx = size.at(0).get<int>();
      s.procedural.ny = size.at(1).get<int>();
      s.procedural.nz = size.at(2).get<int>();
      s.procedural.cell_size_m = j.at("cell_size_m").get<double>();
      s.procedural.density = j.at("density").get<double>();
      s.procedural.moving = j.at("moving").get<int>();
      s.procedural.mover_min_cells_per_step = j.at("mover_min_cells_per_step").get<double>();
      s.procedural.mover_max_cells_per_step = j.at("mover_max_cells_per_step").get<double>();
      s.procedural.min_start_goal_fraction = j.at("min_start_goal_fraction").get<double>();
      s.procedural.validate();
    } else {
      throw std::invalid_argument("source.kind must be builtin or procedural, got '" + kind + "'");
    }
    if (j.contains("closed_loop")) {
      const auto& c = j.at("closed_loop");
      s.closed_loop.enabled = true;
      s.closed_loop.deviation = c.at("deviation").get<double>();
      s.closed_loop.noncooperative_share = c.at("noncooperative_share").get<double>();
      s.closed_loop.sensing_radius_cells = c.at("sensing_radius_cells").get<double>();
      if (c.contains("prediction")) {
        s.closed_loop.prediction = traffic::parsePredictionModel(c.at("prediction").get<std::string>());
      }
      s.closed_loop.validate();
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("source: ") + e.what());
  }
  return s;
}

std::uint64_t mapSeed(std::uint64_t seed, MapStream stream, std::uint64_t index) {
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  return mix(mix(mix(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
}

std::uint64_t trafficSeed(std::uint64_t seed, MapStream stream, std::uint64_t index) {
  constexpr std::uint64_t kTraffic = 0x74726166666963ULL;  // "traffic"
  return mapSeed(seed ^ kTraffic, stream, index);
}

EpisodeMaps::EpisodeMaps(EpisodeSource source, const EnvSettings& env) : source_(std::move(source)), env_(env) {
  if (source_.closed_loop.enabled) source_.closed_loop.validate();
  bool planar = false;
  if (source_.kind == EpisodeSource::Kind::Builtin) {
    fixed_scenario_ = std::make_shared<const core::Scenario>(core::builtinScenario(source_.builtin));
    planar = fixed_scenario_->world.grid().is2D();
    connectivity_ = env.connectivityFor(fixed_scenario_->world.grid());
  } else {
    source_.procedural.validate();
    planar = source_.procedural.nz == 1;
    connectivity_ = env.connectivity.value_or(planar ? core::Connectivity::Eight : core::Connectivity::TwentySix);
  }
  if (core::isPlanar(connectivity_) != planar) {
    throw std::invalid_argument("connectivity " + core::toString(connectivity_) + " does not fit the " +
                                (planar ? "2D" : "3D") + " maps of " + source_.describe());
  }
  if (fixed_scenario_) {
    auto world = std::shared_ptr<const core::World>(fixed_scenario_, &fixed_scenario_->world);
    fixed_map_ = makeEpisodeMap(world, fixed_scenario_->start, fixed_scenario_->goal, connectivity_);
  }
}

core::Scenario EpisodeMaps::scenario(std::uint64_t seed, MapStream stream, std::uint64_t index) const {
  if (fixed_scenario_) return *fixed_scenario_;
  core::ProceduralSettings p = source_.procedural;
  p.seed = mapSeed(seed, stream, index);
  return core::generateProcedural(p);
}

std::shared_ptr<const EpisodeMap> EpisodeMaps::map(std::uint64_t seed, MapStream stream, std::uint64_t index) const {
  std::shared_ptr<const EpisodeMap> m = fixed_map_;
  if (!m) {
    auto sc = std::make_shared<const core::Scenario>(scenario(seed, stream, index));
    auto world = std::shared_ptr<const core::World>(sc, &sc->world);
    m = makeEpisodeMap(world, sc->start, sc->goal, connectivity_);
  }
  return source_.closed_loop.enabled ? withTraffic(std::move(m), trafficSeed(seed, stream, index)) : m;
}

std::shared_ptr<const EpisodeMap> EpisodeMaps::withTraffic(std::shared_ptr<const EpisodeMap> map,
                                                           std::uint64_t seed) const {
  const ClosedLoopSource& c = source_.closed_loop;
  auto loop = std::make_shared<ClosedLoopEpisode>();
  loop->sensing.map = traffic::MapKnowledge::Known;
  loop->sensing.radius_cells = c.sensing_radius_cells;
  loop->traffic =
      traffic::simulateTraffic(*map->world, traffic::DeviationSettings::fromLevel(c.deviation, c.noncooperative_share),
                               env_.maxStepsFor(map->world->grid()), seed);
  auto out = std::make_shared<EpisodeMap>(*map);  // shares the world; copies the field
  loop->prediction.model = c.prediction;
  if (c.prediction == traffic::PredictionModel::Safe) {
    loop->calibration = std::make_shared<const traffic::Calibration>(traffic::calibrate(
        *map->world, traffic::DeviationSettings::fromLevel(c.deviation, c.noncooperative_share), loop->prediction,
        loop->sensing.conformance_tolerance_cells, env_.maxStepsFor(map->world->grid()), seed));
  }
  out->closed_loop = std::move(loop);
  return out;
}

}  // namespace gmaponet::rl
