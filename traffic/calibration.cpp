#include "traffic/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "traffic/intent.hpp"
#include "traffic/seeds.hpp"

namespace gmaponet::traffic {

using core::Vec3;

double Calibration::radius(bool intent, int k) const {
  const std::vector<double>& r = intent ? intent_m : cv_m;
  if (k <= 0 || k >= static_cast<int>(r.size())) return 0.0;
  return r[static_cast<std::size_t>(k)];
}

double conformalQuantile(std::vector<double> values, double delta) {
  if (values.empty()) return 0.0;
  const double n = static_cast<double>(values.size());
  const auto rank = static_cast<std::size_t>(std::ceil((n + 1.0) * (1.0 - delta)));
  const std::size_t i = std::min(values.size(), std::max<std::size_t>(rank, 1)) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values.end());
  return values[i];
}

void collectErrors(const core::World& world, const Traffic& traffic, double conformance_tolerance_cells, int steps,
                   PredictionErrors& out) {
  out.intent.resize(static_cast<std::size_t>(steps));
  out.cv.resize(static_cast<std::size_t>(steps));
  const double dt = traffic.time_step_s;
  const double cs = world.cellSize();
  for (std::size_t i = 0; i < traffic.movers.size(); ++i) {
    const MoverTrack& track = traffic.movers[i];
    ConformanceMonitor monitor;
    if (track.cooperative) monitor = ConformanceMonitor(world.movers()[i], conformance_tolerance_cells * cs, dt, cs);
    for (int k = 0; k + steps <= track.lastStep(); ++k) {
      const Vec3& now = track.at(k);
      const Vec3 velocity = (now - track.at(k - 1)) / dt;
      const bool conforming = track.cooperative && monitor.update(k, now, velocity);
      for (int j = 1; j <= steps; ++j) {
        const Vec3& real = track.at(k + j);
        out.cv[static_cast<std::size_t>(j - 1)].push_back((real - (now + velocity * (j * dt))).cwiseAbs().maxCoeff());
        if (conforming) {
          const Vec3 along = monitor.intent()->positionAt(monitor.progressS() + j * dt);
          out.intent[static_cast<std::size_t>(j - 1)].push_back((real - along).cwiseAbs().maxCoeff());
        }
      }
    }
  }
}

Calibration calibrate(const core::World& world, const DeviationSettings& deviation, const PredictionSettings& settings,
                      double conformance_tolerance_cells, int flight_steps, std::uint64_t seed, int rollouts) {
  settings.validate();
  if (rollouts < 1) throw std::invalid_argument("calibration.rollouts must be >= 1");
  if (flight_steps < 0) throw std::invalid_argument("calibration.flight_steps must be >= 0");
  const int g = settings.guard_steps;
  PredictionErrors errors;
  for (int r = 0; r < rollouts; ++r) {
    // Seeds of their own: stream 0xca1b plus the rollout, never an episode's traffic seed.
    const Traffic t =
        simulateTraffic(world, deviation, flight_steps + g, mixSeed(seed, 0xca1b0000ULL + static_cast<std::uint64_t>(r)));
    collectErrors(world, t, conformance_tolerance_cells, g, errors);
  }
  Calibration c;
  c.delta = settings.delta;
  c.intent_m.assign(static_cast<std::size_t>(g) + 1, 0.0);
  c.cv_m.assign(static_cast<std::size_t>(g) + 1, 0.0);
  for (int k = 1; k <= g; ++k) {
    const auto j = static_cast<std::size_t>(k - 1);
    c.intent_m[static_cast<std::size_t>(k)] = conformalQuantile(errors.intent[j], settings.delta);
    c.cv_m[static_cast<std::size_t>(k)] = conformalQuantile(errors.cv[j], settings.delta);
    // A radius never shrinks with the horizon.
    c.intent_m[static_cast<std::size_t>(k)] = std::max(c.intent_m[static_cast<std::size_t>(k)], c.intent_m[j]);
    c.cv_m[static_cast<std::size_t>(k)] = std::max(c.cv_m[static_cast<std::size_t>(k)], c.cv_m[j]);
  }
  c.intent_samples = errors.intent.empty() ? 0 : errors.intent[0].size();
  c.cv_samples = errors.cv.empty() ? 0 : errors.cv[0].size();
  return c;
}

}  // namespace gmaponet::traffic
