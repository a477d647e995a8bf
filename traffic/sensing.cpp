#include "traffic/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gmaponet::traffic {

using core::Vec3;

std::string toString(MapKnowledge knowledge) {
  return knowledge == MapKnowledge::Known ? "known" : "discovered";
}

MapKnowledge parseMapKnowledge(const std::string& text) {
  if (text == "known") return MapKnowledge::Known;
  if (text == "discovered") return MapKnowledge::Discovered;
  throw std::invalid_argument("map knowledge must be 'known' or 'discovered', got '" + text + "'");
}

void SensingSettings::validate() const {
  if (!(radius_cells >= 2.0) || !std::isfinite(radius_cells)) {
    throw std::invalid_argument("sensing.radius_cells must be >= 2 (every cell a move can reach is then seen)");
  }
  if (!(conformance_tolerance_cells > 0.0) || !std::isfinite(conformance_tolerance_cells)) {
    throw std::invalid_argument("sensing.conformance_tolerance_cells must be > 0");
  }
}

Sensor::Sensor(const core::World& truth, const Traffic& traffic, const SensingSettings& settings)
    : truth_(&truth),
      traffic_(&traffic),
      settings_(settings),
      last_seen_(traffic.movers.size(), -2),
      first_seen_(traffic.movers.size(), -1) {
  settings_.validate();
  if (truth.movers().size() != traffic.movers.size()) throw std::invalid_argument("traffic has a track per mover");
  monitors_.resize(traffic.movers.size());
  for (std::size_t i = 0; i < traffic.movers.size(); ++i) {
    if (traffic.movers[i].cooperative) {
      monitors_[i] = ConformanceMonitor(truth.movers()[i], settings_.conformance_tolerance_cells * truth.cellSize(),
                                        traffic.time_step_s, truth.cellSize());
    }
  }
  const core::VoxelGrid& g = truth.grid();
  if (settings_.map == MapKnowledge::Known) {
    known_ = g;
  } else {
    known_ = core::VoxelGrid(g.nx(), g.ny(), g.nz(), g.cellSize());
    revealed_.assign(g.cellCount(), 0);
  }
}

namespace {

double boxDistance(const Vec3& p, const Vec3& center, const Vec3& half) {
  return ((p - center).cwiseAbs() - half).cwiseMax(0.0).norm();
}

}  // namespace

bool Sensor::sense(int step, const Vec3& uav_m) {
  const core::VoxelGrid& truth = truth_->grid();
  const double cs = truth.cellSize();
  const double radius_m = settings_.radius_cells * cs;
  bool changed = false;
  if (settings_.map == MapKnowledge::Discovered) {
    const core::Cell c0 = truth.cellAt(uav_m);
    const int r = static_cast<int>(std::ceil(settings_.radius_cells));
    for (int z = std::max(0, c0.z - r); z <= std::min(truth.nz() - 1, c0.z + r); ++z)
      for (int y = std::max(0, c0.y - r); y <= std::min(truth.ny() - 1, c0.y + r); ++y)
        for (int x = std::max(0, c0.x - r); x <= std::min(truth.nx() - 1, c0.x + r); ++x) {
          const core::Cell c{x, y, z};
          const std::size_t i = truth.index(c);
          if (revealed_[i] || (truth.center(c) - uav_m).norm() > radius_m) continue;
          revealed_[i] = 1;
          if (truth.occupied(c)) {
            known_.setOccupied(c);
            changed = true;
          }
        }
  }
  movers_.clear();
  const double dt = traffic_->time_step_s;
  for (std::size_t i = 0; i < traffic_->movers.size(); ++i) {
    const MoverTrack& track = traffic_->movers[i];
    const Vec3& now = track.at(step);
    const Vec3& before = track.at(step - 1);
    bool known = track.cooperative;
    Vec3 velocity = (now - before) / dt;
    bool has_velocity = true;
    if (!track.cooperative) {
      known = boxDistance(uav_m, now, track.half_extent_m) <= radius_m;
      if (known && last_seen_[i] != step - 1) {
        velocity = Vec3::Zero();
        has_velocity = false;
      }
      if (known) last_seen_[i] = step;
    }
    if (!known) continue;
    if (first_seen_[i] < 0) first_seen_[i] = step;
    MoverEstimate e{i, now, velocity, track.half_extent_m, track.cooperative};
    e.first_seen_step = first_seen_[i];
    e.has_velocity = has_velocity;
    if (track.cooperative) {
      ConformanceMonitor& m = monitors_[i];
      e.intent = m.intent();
      e.conforming = m.update(step, now, velocity);
      e.intent_progress_s = m.progressS();
    }
    movers_.push_back(e);
  }
  return changed;
}

}  // namespace gmaponet::traffic
