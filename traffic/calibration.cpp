#include "traffic/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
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

const PredictionSet& Calibration::set(ForecastClass c, bool junction, int k) const {
  static const PredictionSet kNone;
  const auto& v = sets[static_cast<int>(c)][junction ? 1 : 0];
  if (k <= 0 || k >= static_cast<int>(v.size())) return kNone;
  return v[static_cast<std::size_t>(k)];
}

bool junctionAhead(const core::MovingObstacle& nominal, int k, double time_step_s) {
  const double horizon = 2.0 * k * time_step_s;
  return !nominal.breakTimes(0.0, horizon * (1.0 + 1e-9) + 1e-9).empty();
}

void splitError(const Vec3& error, const Vec3& u, double& along, double& cross) {
  along = error.dot(u);
  cross = (error - along * u).cwiseAbs().maxCoeff();
}

void collectErrors(const core::World& world, const Traffic& traffic, double conformance_tolerance_cells, int steps,
                   PredictionErrors& out) {
  out.intent.resize(static_cast<std::size_t>(steps));
  out.cv.resize(static_cast<std::size_t>(steps));
  const double dt = traffic.time_step_s;
  const double cs = world.cellSize();
  const auto push = [&](ForecastClass c, const Vec3& e) { out.offsets[static_cast<int>(c)].push_back(e); };
  for (std::size_t i = 0; i < traffic.movers.size(); ++i) {
    const MoverTrack& track = traffic.movers[i];
    ConformanceMonitor monitor;
    if (track.cooperative) monitor = ConformanceMonitor(world.movers()[i], conformance_tolerance_cells * cs, dt, cs);
    for (int k = 0; k + std::min(steps, kOffsetSteps) <= track.lastStep(); ++k) {
      const Vec3& now = track.at(k);
      const Vec3 velocity = (now - track.at(k - 1)) / dt;
      const bool conforming = track.cooperative && monitor.update(k, now, velocity);
      const auto along = [&](int j) { return monitor.intent()->positionAt(monitor.progressS() + j * dt); };
      if (k + steps <= track.lastStep()) {
        for (int j = 1; j <= steps; ++j) {
          const Vec3& real = track.at(k + j);
          out.cv[static_cast<std::size_t>(j - 1)].push_back((real - (now + velocity * (j * dt))).cwiseAbs().maxCoeff());
          if (conforming) out.intent[static_cast<std::size_t>(j - 1)].push_back((real - along(j)).cwiseAbs().maxCoeff());
        }
      }
      // Directional sets: the error of each forecast split along its nominal step.
      if (k + steps <= track.lastStep()) {
        const auto record = [&](ForecastClass c, bool junction, int j, const Vec3& predicted, const Vec3& before) {
          const Vec3 e = track.at(k + j) - predicted;
          const Vec3 step = predicted - before;
          const auto ci = static_cast<int>(c);
          const int ji = junction ? 1 : 0;
          auto& dir = out.directed[ci][ji];
          auto& und = out.undirected[ci][ji];
          if (dir.size() < static_cast<std::size_t>(steps)) dir.resize(static_cast<std::size_t>(steps));
          if (und.size() < static_cast<std::size_t>(steps)) und.resize(static_cast<std::size_t>(steps));
          const double len = step.norm();
          if (len > 1e-9 * cs) {
            double along = 0.0;
            double cross = 0.0;
            splitError(e, step / len, along, cross);
            dir[static_cast<std::size_t>(j - 1)].push_back(along);
            dir[static_cast<std::size_t>(j - 1)].push_back(cross);
          } else {
            und[static_cast<std::size_t>(j - 1)].push_back(e.cwiseAbs().maxCoeff());
          }
        };
        std::optional<core::MovingObstacle> intent;
        if (conforming) intent = intentFrom(*monitor.intent(), monitor.progressS());
        for (int j = 1; j <= steps; ++j) {
          const Vec3 cv = now + velocity * (j * dt);
          const Vec3 cv_before = now + velocity * ((j - 1) * dt);
          record(ForecastClass::ConstantVelocity, false, j, cv, cv_before);
          record(ForecastClass::Unmeasured, false, j, now, now);
          if (conforming) {
            record(ForecastClass::Intent, junctionAhead(*intent, j, dt), j, intent->positionAt(j * dt),
                   intent->positionAt((j - 1) * dt));
          } else if (track.cooperative) {
            record(ForecastClass::NonConforming, false, j, cv, cv_before);
          }
        }
      }
      if (k + kOffsetSteps > track.lastStep()) continue;
      for (int j = 1; j <= kOffsetSteps; ++j) {
        const Vec3 cv = track.at(k + j) - (now + velocity * (j * dt));
        push(ForecastClass::ConstantVelocity, cv);
        push(ForecastClass::Unmeasured, track.at(k + j) - now);
        if (conforming) {
          push(ForecastClass::Intent, track.at(k + j) - along(j));
        } else if (track.cooperative) {
          push(ForecastClass::NonConforming, cv);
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
  // The directional sets, per class and junction flag, falling back to coarser pools where few.
  const double d = settings.delta;
  const auto minSamples = static_cast<std::size_t>(std::ceil(4.0 / d));
  for (int cls = 0; cls < kForecastClasses; ++cls) {
    for (int ji = 0; ji < 2; ++ji) {
      auto& out = c.sets[cls][ji];
      out.assign(static_cast<std::size_t>(g) + 1, PredictionSet{});
      for (int k = 1; k <= g; ++k) {
        const auto j = static_cast<std::size_t>(k - 1);
        const auto pool = [&](auto member, int cl, int jf) -> std::vector<double> {
          std::vector<double> v;
          const auto add = [&](int a, int b) {
            const auto& src = (errors.*member)[a][b];
            if (j < src.size()) v.insert(v.end(), src[j].begin(), src[j].end());
          };
          if (jf >= 0) {
            add(cl, jf);
          } else {
            add(cl, 0);
            add(cl, 1);
          }
          return v;
        };
        // The finest pool with enough errors: this class and flag, this class, every CV forecast.
        const auto finest = [&](auto member, std::size_t per_sample) {
          for (const auto& [cl, jf] : {std::pair{cls, ji}, std::pair{cls, -1},
                                      std::pair{static_cast<int>(ForecastClass::ConstantVelocity), -1}}) {
            std::vector<double> v = pool(member, cl, jf);
            if (v.size() / per_sample >= minSamples) return v;
          }
          return pool(member, static_cast<int>(ForecastClass::ConstantVelocity), -1);
        };
        PredictionSet& set = out[static_cast<std::size_t>(k)];
        const std::vector<double> dir = finest(&PredictionErrors::directed, 2);
        std::vector<double> along;
        std::vector<double> against;
        std::vector<double> cross;
        for (std::size_t i = 0; i + 1 < dir.size(); i += 2) {
          along.push_back(dir[i]);
          against.push_back(-dir[i]);
          cross.push_back(dir[i + 1]);
        }
        set.along_hi_m = conformalQuantile(along, d / 4.0);
        set.along_lo_m = -conformalQuantile(against, d / 4.0);
        set.cross_m = conformalQuantile(cross, d / 2.0);
        set.directed_samples = along.size();
        const std::vector<double> und = finest(&PredictionErrors::undirected, 1);
        set.iso_m = conformalQuantile(und, d);
        set.undirected_samples = und.size();
      }
    }
  }
  // The signed errors, evenly subsampled to at most kMaxOffsetSamples per class.
  for (int cls = 0; cls < kForecastClasses; ++cls) {
    const std::vector<Vec3>& all = errors.offsets[cls];
    const std::size_t n = all.size() / kOffsetSteps;
    const std::size_t keep = std::min(n, kMaxOffsetSamples);
    c.offsets[cls].reserve(keep * kOffsetSteps);
    for (std::size_t s = 0; s < keep; ++s) {
      const std::size_t j = s * n / keep;
      for (int k = 0; k < kOffsetSteps; ++k) {
        const Vec3& e = all[j * kOffsetSteps + static_cast<std::size_t>(k)];
        c.offsets[cls].push_back(e);
        c.max_offset_m[cls][k] = std::max(c.max_offset_m[cls][k], e.cwiseAbs().maxCoeff());
      }
    }
  }
  c.intent_samples = errors.intent.empty() ? 0 : errors.intent[0].size();
  c.cv_samples = errors.cv.empty() ? 0 : errors.cv[0].size();
  return c;
}

}  // namespace gmaponet::traffic
