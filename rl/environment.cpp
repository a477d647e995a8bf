#include "rl/environment.hpp"

#include <cmath>
#include <stdexcept>

#include "traffic/prediction.hpp"

namespace gmaponet::rl {

void RewardSettings::validate() const {
  auto fail = [](const std::string& field, const std::string& rule) {
    throw std::invalid_argument("reward." + field + " " + rule);
  };
  if (!std::isfinite(goal_reward)) fail("goal_reward", "must be finite");
  if (!(collision_penalty >= 0.0) || !std::isfinite(collision_penalty)) fail("collision_penalty", "must be >= 0");
  if (!(step_cost_per_cell >= 0.0) || !std::isfinite(step_cost_per_cell)) fail("step_cost_per_cell", "must be >= 0");
  if (!(hover_cost_cells >= 0.0) || !std::isfinite(hover_cost_cells)) fail("hover_cost_cells", "must be >= 0");
  if (!(shaping_per_cell >= 0.0) || !std::isfinite(shaping_per_cell)) fail("shaping_per_cell", "must be >= 0");
  if (!(discount > 0.0 && discount <= 1.0)) fail("discount", "must lie in (0, 1]");
}

void EnvSettings::validate() const {
  if (max_steps < 0) throw std::invalid_argument("env.max_steps must be >= 0");
  reward.validate();
  observation.validate();
}

core::Connectivity EnvSettings::connectivityFor(const core::VoxelGrid& grid) const {
  return connectivity.value_or(core::defaultConnectivity(grid));
}

int EnvSettings::maxStepsFor(const core::VoxelGrid& grid) const {
  return max_steps > 0 ? max_steps : 4 * (grid.nx() + grid.ny() + grid.nz());
}

std::shared_ptr<const EpisodeMap> makeEpisodeMap(std::shared_ptr<const core::World> world, const core::Cell& start,
                                                 const core::Cell& goal, core::Connectivity connectivity,
                                                 double start_time_s) {
  auto map = std::make_shared<EpisodeMap>();
  map->field = GeodesicField(world->grid(), goal, connectivity);
  map->world = std::move(world);
  map->start = start;
  map->goal = goal;
  map->start_time_s = start_time_s;
  map->connectivity = connectivity;
  return map;
}

std::string toString(StepEvent event) {
  switch (event) {
    case StepEvent::None:
      return "none";
    case StepEvent::Goal:
      return "goal";
    case StepEvent::StaticCollision:
      return "static_collision";
    case StepEvent::LeftMap:
      return "left_map";
    case StepEvent::MoverCollision:
      return "mover_collision";
    case StepEvent::StepLimit:
      return "step_limit";
  }
  return "?";
}

GridEnv::GridEnv(const EnvSettings& settings, const WindowSpec& window) : settings_(settings), window_(&window) {
  settings_.validate();
}

void GridEnv::reset(std::shared_ptr<const EpisodeMap> map) {
  if (map->connectivity != window_->connectivity() ||
      map->world->grid().is2D() != core::isPlanar(window_->connectivity())) {
    throw std::invalid_argument("episode map does not fit the policy's connectivity " +
                                core::toString(window_->connectivity()));
  }
  if (map->closed_loop) {
    const ClosedLoopEpisode& loop = *map->closed_loop;
    if (map->start_time_s != 0.0) throw std::invalid_argument("closed-loop episodes start at time 0");
    if (loop.sensing.map != traffic::MapKnowledge::Known) {
      throw std::invalid_argument("closed-loop episodes need a known static map");
    }
    if (loop.traffic.movers.size() != map->world->movers().size()) {
      throw std::invalid_argument("closed-loop traffic must hold a track per mover of the world");
    }
    for (const traffic::MoverTrack& t : loop.traffic.movers) {
      if (t.lastStep() < settings_.maxStepsFor(map->world->grid())) {
        throw std::invalid_argument("closed-loop traffic tracks end before the step limit");
      }
    }
    if (!map_ || map_->closed_loop != map->closed_loop) {
      movers_ = std::make_unique<core::MoverTimeline>(loop.traffic.timeline(*map->world));
    }
    sensor_ = std::make_unique<traffic::Sensor>(*map->world, loop.traffic, loop.sensing);
  } else {
    if (!map_ || map_->world != map->world || map_->closed_loop) {
      movers_ = std::make_unique<core::MoverTimeline>(*map->world);
    }
    sensor_.reset();
  }
  sensed_step_ = -1;
  predicted_movers_.reset();
  prediction_.reset();
  predicted_ = nullptr;
  map_ = std::move(map);
  agent_ = map_->start;
  steps_ = 0;
  max_steps_ = settings_.maxStepsFor(map_->world->grid());
  done_ = false;
  length_cells_ = 0.0;
  return_ = 0.0;
  task_return_ = 0.0;
  last_event_ = StepEvent::None;
  path_.assign(1, agent_);
}

double GridEnv::potential(const core::Cell& c) const {
  if (settings_.observation.mode == ObservationMode::Paper) {
    const core::Cell& g = map_->goal;
    const double dx = c.x - g.x;
    const double dy = c.y - g.y;
    const double dz = c.z - g.z;
    return -settings_.reward.shaping_per_cell * std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  const double d = map_->field.at(c);
  return std::isfinite(d) ? -settings_.reward.shaping_per_cell * d : 0.0;
}

StepResult GridEnv::step(int action) {
  if (done_) throw std::logic_error("GridEnv::step after the end of the episode");
  if (action < 0 || action >= window_->actionCount()) throw std::invalid_argument("GridEnv::step: bad action index");
  const core::Move& m = window_->actionMove(action);
  const core::World& world = *map_->world;
  const core::VoxelGrid& grid = world.grid();
  const RewardSettings& rw = settings_.reward;
  const bool hovering = m.dx == 0 && m.dy == 0 && m.dz == 0;
  const double t0 = map_->start_time_s + steps_ * world.timeStep();
  const core::Cell to{agent_.x + m.dx, agent_.y + m.dy, agent_.z + m.dz};

  StepResult r;
  r.reward = -rw.step_cost_per_cell * (hovering ? rw.hover_cost_cells : m.length_cells);
  double task = r.reward;
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  if (!grid.inBounds(to)) {
    r.event = StepEvent::LeftMap;
  } else if (!core::moveLegal(agent_, m, blocked)) {
    r.event = StepEvent::StaticCollision;
  } else if (core::moveCollidesWithMovers(*movers_, agent_, m, t0)) {
    r.event = StepEvent::MoverCollision;
  }
  ++steps_;
  if (isCollision(r.event)) {
    r.reward -= rw.collision_penalty;
    task -= rw.collision_penalty;
    r.terminal = true;
  } else {
    r.reward += rw.discount * potential(to) - potential(agent_);
    agent_ = to;
    length_cells_ += m.length_cells;
    path_.push_back(agent_);
    if (agent_ == map_->goal) {
      r.reward += rw.goal_reward;
      task += rw.goal_reward;
      r.event = StepEvent::Goal;
      r.terminal = true;
    } else if (steps_ >= max_steps_) {
      r.event = StepEvent::StepLimit;
      r.truncated = true;
    }
  }
  done_ = r.terminal || r.truncated;
  last_event_ = r.event;
  return_ += r.reward;
  task_return_ += task;
  return r;
}

void GridEnv::predictNow() {
  if (sensed_step_ == steps_) return;
  const core::World& world = *map_->world;
  const core::VoxelGrid& grid = world.grid();
  // The sensor is read once per step, in order, with the agent where it was at that step (after a
  // collision the agent stayed put, and path_ holds no cell for the step after it).
  for (int k = sensed_step_ + 1; k <= steps_; ++k) {
    const core::Cell& at = static_cast<std::size_t>(k) < path_.size() ? path_[static_cast<std::size_t>(k)] : agent_;
    sensor_->sense(k, grid.center(at));
  }
  sensed_step_ = steps_;
  const ClosedLoopEpisode& loop = *map_->closed_loop;
  prediction_ = traffic::predict(sensor_->knownGrid(), sensor_->movers(), loop.prediction, loop.calibration.get(),
                                 world.timeStep(), max_steps_, traffic::reachSpeedMps(world, loop.prediction),
                                 world.origin());
  predicted_ = &prediction_->world();
  predicted_movers_ = std::make_unique<core::MoverTimeline>(prediction_->occupancy());
}

void GridEnv::observe(const ObservationView& out) {
  if (closedLoop()) {
    // The predicted world's clock starts now: step steps_ of an episode that started at −steps_ · dt.
    predictNow();
    const double start = -steps_ * predicted_->timeStep();
    if (settings_.observation.mode == ObservationMode::Paper) {
      buildPaperObservation(*window_, *predicted_, *predicted_movers_, agent_, map_->goal, steps_, start,
                            settings_.observation.sensor_range_cells, settings_.mask_static, out);
    } else {
      buildObservation(*window_, *predicted_, map_->field, *predicted_movers_, agent_, map_->goal, steps_, start,
                       max_steps_, settings_.mask_static, out);
    }
    return;
  }
  if (settings_.observation.mode == ObservationMode::Paper) {
    buildPaperObservation(*window_, *map_->world, *movers_, agent_, map_->goal, steps_, map_->start_time_s,
                          settings_.observation.sensor_range_cells, settings_.mask_static, out);
    return;
  }
  buildObservation(*window_, *map_->world, map_->field, *movers_, agent_, map_->goal, steps_, map_->start_time_s,
                   max_steps_, settings_.mask_static, out);
}

bool GridEnv::actionHitsMover(int action) {
  if (action < 0 || action >= window_->actionCount()) throw std::invalid_argument("GridEnv: bad action index");
  const core::Move& m = window_->actionMove(action);
  const auto blocked = [&](const core::Cell& c) { return map_->world->grid().occupied(c); };
  if (closedLoop()) {
    predictNow();
    return predicted_->hasMovers() && core::moveLegal(agent_, m, blocked) &&
           core::moveCollidesWithMovers(*predicted_movers_, agent_, m, 0.0);
  }
  const core::World& world = *map_->world;
  if (!world.hasMovers()) return false;
  return core::moveLegal(agent_, m, blocked) &&
         core::moveCollidesWithMovers(*movers_, agent_, m, map_->start_time_s + steps_ * world.timeStep());
}

}  // namespace gmaponet::rl
