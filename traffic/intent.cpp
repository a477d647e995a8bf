#include "traffic/intent.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gmaponet::traffic {

using core::Vec3;

ConformanceMonitor::ConformanceMonitor(const core::MovingObstacle& intent, double tolerance_m, double time_step_s,
                                       double cell_size_m)
    : intent_(&intent), tolerance_m_(tolerance_m), dt_(time_step_s), cell_m_(cell_size_m) {
  if (!(tolerance_m > 0.0)) throw std::invalid_argument("conformance tolerance must be > 0");
  if (!(time_step_s > 0.0)) throw std::invalid_argument("conformance time step must be > 0");
}

bool ConformanceMonitor::update(int step, const Vec3& position_m, const Vec3& velocity_mps) {
  const core::MovingObstacle& r = *intent_;
  const double scheduled = step * dt_;
  const auto offset = [&](double tau) { return (r.positionAt(tau) - position_m).norm(); };
  // 1. On schedule.
  double best_tau = scheduled;
  double best = offset(scheduled);
  // 2. From the previous progress at rates 0 … 2 × the announced speed.
  if (best > 1e-9 * cell_m_ && started_) {
    constexpr int kRates = 40;
    for (int i = 0; i <= kRates; ++i) {
      const double tau = progress_s_ + dt_ * 2.0 * i / kRates;
      const double d = offset(tau);
      if (d < best) {
        best = d;
        best_tau = tau;
      }
    }
  }
  // 3. Anywhere on the route, when neither matched.
  if (best > tolerance_m_ && r.waypoints_m.size() >= 2 && r.speed_mps > 0.0) {
    double t0 = 0.0;
    double span = 0.0;
    if (r.mode == core::MotionMode::Timed) {
      t0 = r.times_s.front();
      span = r.times_s.back() - t0;
    } else {
      span = r.cycleLength() / r.speed_mps;
    }
    const double dtau = 0.1 * cell_m_ / r.speed_mps;
    const int samples = std::max(1, static_cast<int>(std::ceil(span / dtau)));
    double best_score = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= samples; ++i) {
      const double tau = t0 + span * i / samples;
      const double d = offset(tau);
      const double score = d + 0.5 * (velocity_mps - r.velocityAt(tau)).norm() * dt_;
      if (score < best_score) {
        best_score = score;
        best = d;
        best_tau = tau;
      }
    }
  }
  offset_m_ = best;
  conforming_ = best <= tolerance_m_;
  if (conforming_ || !started_) progress_s_ = best_tau;
  if (!conforming_ && started_) progress_s_ += dt_;  // on hold: the intent's clock runs on
  started_ = true;
  return conforming_;
}

core::MovingObstacle intentFrom(const core::MovingObstacle& intent, double progress_s) {
  core::MovingObstacle out = intent;
  if (out.mode == core::MotionMode::Timed) {
    for (double& t : out.times_s) t -= progress_s;
  } else {
    out.phase_s += progress_s;
  }
  return out;
}

}  // namespace gmaponet::traffic
