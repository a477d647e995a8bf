#include "traffic/risk.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/reachability.hpp"
#include "traffic/calibration.hpp"

namespace gmaponet::traffic {

namespace {

constexpr int kSide = 5;  // the neighbourhood: centre ± 2 cells per axis
constexpr int kTimes = kOffsetSteps + 1;

}  // namespace

LocalRisk::Mask LocalRisk::bit(const core::Cell& c) const {
  const int x = c.x - centre_.x + 2;
  const int y = c.y - centre_.y + 2;
  const int z = c.z - centre_.z + 2;
  if (x < 0 || x >= kSide || y < 0 || y >= kSide || z < 0 || z >= kSide) return 0;
  return Mask{1} << (x + kSide * y + kSide * kSide * z);
}

LocalRisk::LocalRisk(const Prediction& prediction, const core::Cell& centre)
    : prediction_(&prediction), centre_(centre) {
  if (!prediction.hasRiskModel()) return;
  const Calibration& cal = *prediction.calibration();
  const core::World& world = prediction.world();
  const double dt = world.timeStep();
  const double cs = world.cellSize();
  const core::Vec3 here = world.grid().center(centre);
  const int origin[3] = {centre.x - 2, centre.y - 2, centre.z - 2};
  // The cells a box covers (core::boxOverlapsCell: the open cubes it overlaps), as a mask.
  const auto coverMask = [&](const core::Vec3& c, const core::Vec3& h) {
    int lo[3];
    int hi[3];
    for (int a = 0; a < 3; ++a) {
      // Cell x is covered iff x lies in the open interval ((c − h)/cs − 1, (c + h)/cs).
      lo[a] = static_cast<int>(std::floor((c[a] - h[a]) / cs - 1.0)) + 1 - origin[a];
      hi[a] = static_cast<int>(std::ceil((c[a] + h[a]) / cs)) - 1 - origin[a];
      if (lo[a] < 0) lo[a] = 0;
      if (hi[a] > kSide - 1) hi[a] = kSide - 1;
      if (lo[a] > hi[a]) return Mask{0};
    }
    const Mask row = ((Mask{1} << (hi[0] - lo[0] + 1)) - 1) << lo[0];
    Mask out = 0;
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) out |= row << (kSide * y + kSide * kSide * z);
    }
    return out;
  };
  const auto& forecasts = prediction.forecasts();
  for (std::size_t i = 0; i < forecasts.size(); ++i) {
    const MoverForecast& f = forecasts[i];
    const std::size_t n = cal.offsetSamples(f.kind);
    if (n == 0) continue;
    const core::MovingObstacle& nominal = world.movers()[i];
    core::Vec3 at[kTimes];
    bool close = false;
    for (int t = 0; t < kTimes; ++t) {
      at[t] = nominal.positionAt(t * dt);
      const double spread = t == 0 ? 0.0 : cal.max_offset_m[static_cast<int>(f.kind)][t - 1];
      // The neighbourhood reaches 2.5 cells from the centre's centre in every axis.
      if ((at[t] - here).cwiseAbs().maxCoeff() < spread + f.half_extent_m.maxCoeff() + 2.5 * cs) close = true;
    }
    if (!close) continue;
    Near near;
    near.samples = n;
    near.cover.resize(static_cast<std::size_t>(kTimes) * n);
    for (std::size_t j = 0; j < n; ++j) {
      near.cover[j] = coverMask(at[0], f.half_extent_m);
      for (int t = 1; t < kTimes; ++t) {
        near.cover[static_cast<std::size_t>(t) * n + j] = coverMask(at[t] + cal.offset(f.kind, j, t), f.half_extent_m);
      }
    }
    near_.push_back(std::move(near));
  }
}

double LocalRisk::moveRisk(const core::Cell& from, const core::Move& m, int step, double cap) const {
  if (step < 1 || step > kOffsetSteps) throw std::invalid_argument("LocalRisk: step must be 1 or 2");
  if (std::abs(from.x - centre_.x) > 1 || std::abs(from.y - centre_.y) > 1 || std::abs(from.z - centre_.z) > 1) {
    throw std::invalid_argument("LocalRisk: the move must start within one cell of the centre");
  }
  if (!prediction_->hasRiskModel()) {
    const double t0 = (step - 1) * prediction_->world().timeStep();
    return core::moveCollidesWithMovers(prediction_->sharedOccupancy(false), from, m, t0) ? 1.0 : 0.0;
  }
  const core::Cell to{from.x + m.dx, from.y + m.dy, from.z + m.dz};
  Mask arrival = bit(to);
  for (const auto& o : m.box_offsets) arrival |= bit({from.x + o[0], from.y + o[1], from.z + o[2]});
  const Mask at_from = bit(from);
  const Mask at_to = bit(to);
  const bool moving = to != from;
  double clear = 1.0;  // probability that no mover meets the move
  for (const Near& near : near_) {
    const std::size_t n = near.samples;
    const Mask* before = near.cover.data() + static_cast<std::size_t>(step - 1) * n;
    const Mask* after = near.cover.data() + static_cast<std::size_t>(step) * n;
    std::size_t hits = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const bool hit = (after[j] & arrival) != 0 || (moving && (after[j] & at_from) != 0 && (before[j] & at_to) != 0);
      hits += hit ? 1 : 0;
      // The hits so far bound the risk from below: stop once it reaches the cap.
      if ((j & 63) == 63 && 1.0 - clear * (1.0 - static_cast<double>(hits) / static_cast<double>(n)) >= cap) {
        return 1.0 - clear * (1.0 - static_cast<double>(hits) / static_cast<double>(n));
      }
    }
    clear *= 1.0 - static_cast<double>(hits) / static_cast<double>(n);
    if (1.0 - clear >= cap) return 1.0 - clear;  // every further mover only adds risk
  }
  return 1.0 - clear;
}

}  // namespace gmaponet::traffic
