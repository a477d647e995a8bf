#include "rl/observation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace gmaponet::rl {

void ObservationSettings::validate() const {
  if (radius_xy < 1 || radius_xy > 4) throw std::invalid_argument("observation.radius_xy must lie in [1, 4]");
  if (radius_z < 1 || radius_z > 4) throw std::invalid_argument("observation.radius_z must lie in [1, 4]");
}

namespace {

// Chebyshev / L1 neighbourhood test matching the connectivity's move set.
bool adjacent(core::Connectivity connectivity, const std::array<int, 3>& a, const std::array<int, 3>& b) {
  const int dx = std::abs(a[0] - b[0]);
  const int dy = std::abs(a[1] - b[1]);
  const int dz = std::abs(a[2] - b[2]);
  if (dx > 1 || dy > 1 || dz > 1) return false;
  const int axes = dx + dy + dz;
  switch (connectivity) {
    case core::Connectivity::Four:
    case core::Connectivity::Six:
      return axes <= 1;
    case core::Connectivity::Eighteen:
      return axes <= 2;
    case core::Connectivity::Eight:
    case core::Connectivity::TwentySix:
      return true;
  }
  return false;
}

const double kLog65 = std::log(65.0);

// The unit vector from `from` to `goal` (zero at the goal) into out[0..2] and log(1 + distance) /
// log(65) into out[3]: the layout of both kGoalDirX… kGoalDistance and kGlobalDirX… kGlobalDistance.
void writeGoalDirection(const core::Cell& from, const core::Cell& goal, float* out) {
  const double gx = goal.x - from.x;
  const double gy = goal.y - from.y;
  const double gz = goal.z - from.z;
  const double dist = std::sqrt(gx * gx + gy * gy + gz * gz);
  if (dist > 0.0) {
    out[0] = static_cast<float>(gx / dist);
    out[1] = static_cast<float>(gy / dist);
    out[2] = static_cast<float>(gz / dist);
  }
  out[3] = static_cast<float>(std::log1p(dist) / kLog65);
}

static_assert(kGoalDirY == kGoalDirX + 1 && kGoalDirZ == kGoalDirX + 2 && kGoalDistance == kGoalDirX + 3);
static_assert(kGlobalDirY == kGlobalDirX + 1 && kGlobalDirZ == kGlobalDirX + 2 && kGlobalDistance == kGlobalDirX + 3);

}  // namespace

WindowSpec::WindowSpec(core::Connectivity connectivity, const ObservationSettings& settings, bool hover)
    : connectivity_(connectivity),
      hover_(hover),
      radius_xy_(settings.radius_xy),
      radius_z_(core::isPlanar(connectivity) ? 0 : settings.radius_z) {
  settings.validate();
  for (int dz = -radius_z_; dz <= radius_z_; ++dz)
    for (int dy = -radius_xy_; dy <= radius_xy_; ++dy)
      for (int dx = -radius_xy_; dx <= radius_xy_; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) center_ = static_cast<int>(offsets_.size());
        offsets_.push_back({dx, dy, dz});
      }
  const std::size_t n = offsets_.size();
  adjacency_.assign(n * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      adjacency_[i * n + j] = adjacent(connectivity, offsets_[i], offsets_[j]) ? 1 : 0;
  const auto nodeOf = [&](int dx, int dy, int dz) {
    return ((dz + radius_z_) * (2 * radius_xy_ + 1) + (dy + radius_xy_)) * (2 * radius_xy_ + 1) + (dx + radius_xy_);
  };
  for (const core::Move& m : core::movesFor(connectivity)) {
    actions_.push_back(m);
    action_nodes_.push_back(nodeOf(m.dx, m.dy, m.dz));
  }
  if (hover_) {
    core::Move wait;
    wait.length_cells = 0.0;
    actions_.push_back(wait);
    action_nodes_.push_back(center_);
  }
}

void buildObservation(const WindowSpec& window, const core::World& world, const GeodesicField& field,
                      core::MoverTimeline& movers, const core::Cell& agent, const core::Cell& goal, int step,
                      double start_time_s, int max_steps, bool mask_static, const ObservationView& out) {
  const core::VoxelGrid& grid = world.grid();
  const double t_now = start_time_s + step * world.timeStep();
  const double t_next = t_now + world.timeStep();
  const double t_next2 = t_next + world.timeStep();
  const double d_agent = field.at(agent);
  const int n = window.nodeCount();
  const float inv_rxy = 1.0f / static_cast<float>(window.radiusXy());
  const float inv_rz = window.radiusZ() > 0 ? 1.0f / static_cast<float>(window.radiusZ()) : 0.0f;
  for (int i = 0; i < n; ++i) {
    const auto& o = window.offset(i);
    const core::Cell c{agent.x + o[0], agent.y + o[1], agent.z + o[2]};
    float* f = out.nodes + static_cast<std::ptrdiff_t>(i) * kNodeFeatures;
    std::fill(f, f + kNodeFeatures, 0.0f);
    const bool inside = grid.inBounds(c);
    out.node_valid[i] = inside ? 1.0f : 0.0f;
    f[kBlocked] = grid.occupied(c) ? 1.0f : 0.0f;
    f[kOutside] = inside ? 0.0f : 1.0f;
    if (inside && world.hasMovers()) {
      f[kMoverNow] = movers.occupied(c, t_now) ? 1.0f : 0.0f;
      f[kMoverNext] = movers.occupied(c, t_next) ? 1.0f : 0.0f;
      f[kMoverNext2] = movers.occupied(c, t_next2) ? 1.0f : 0.0f;
    }
    f[kAgent] = i == window.centerNode() ? 1.0f : 0.0f;
    f[kGoal] = c == goal ? 1.0f : 0.0f;
    f[kOffsetX] = static_cast<float>(o[0]) * inv_rxy;
    f[kOffsetY] = static_cast<float>(o[1]) * inv_rxy;
    f[kOffsetZ] = static_cast<float>(o[2]) * inv_rz;
    writeGoalDirection(c, goal, f + kGoalDirX);
    const double d = field.at(c);
    if (std::isfinite(d) && std::isfinite(d_agent)) {
      f[kGeodesicDelta] = static_cast<float>(std::clamp((d - d_agent) / 2.0, -2.0, 2.0));
      const bool self = i == window.centerNode();
      const double excess = self ? 1.0 : d + core::gridHeuristic(window.connectivity(), agent, c) - d_agent;
      f[kGeodesicExcess] = static_cast<float>(std::clamp(excess, -1.0, 1.0));
      f[kOnShortestPath] = !self && std::abs(excess) < 1e-9 ? 1.0f : 0.0f;
    } else {
      f[kNoGeodesic] = 1.0f;
    }
  }
  float* g = out.global;
  std::fill(g, g + kGlobalFeatures, 0.0f);
  const double d = std::isfinite(d_agent) ? d_agent : 1000.0;
  g[kGeodesicNear] = static_cast<float>(std::exp(-d / 20.0));
  g[kGeodesicLog] = static_cast<float>(std::log1p(d) / kLog65);
  g[kStepFraction] = max_steps > 0 ? static_cast<float>(step) / static_cast<float>(max_steps) : 0.0f;
  writeGoalDirection(agent, goal, g + kGlobalDirX);
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  for (int a = 0; a < window.actionCount(); ++a) {
    const core::Move& m = window.actionMove(a);
    const bool legal = core::moveLegal(agent, m, blocked);
    out.action_mask[a] = !mask_static || legal ? 1 : 0;
    if (legal && world.hasMovers() && core::moveCollidesWithMovers(movers, agent, m, t_now)) {
      out.nodes[static_cast<std::ptrdiff_t>(window.actionNodes()[static_cast<std::size_t>(a)]) * kNodeFeatures +
                kMoveCollides] = 1.0f;
    }
  }
}

}  // namespace gmaponet::rl
