// The pairwise separation check (core::checkSeparation): exact distances between flights that share
// time, compared with closed forms and with dense sampling.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/separation.hpp"

namespace gmaponet::core {
namespace {

Trajectory line(const Vec3& a, const Vec3& b, double t0, double t1) {
  Trajectory t;
  t.positions_m = {a, b};
  t.times_s = {t0, t1};
  t.speeds_mps = {(b - a).norm() / (t1 - t0)};
  return t;
}

TEST(Separation, TwoFlightsCrossingAtTheSameTime) {
  // Along x and along y through the origin, both there at t = 5 s.
  const auto r =
      checkSeparation({line({-50, 0, 30}, {50, 0, 30}, 0, 10), line({0, -50, 30}, {0, 50, 30}, 0, 10)}, 10.0);
  EXPECT_EQ(r.pairs_checked, 1u);
  EXPECT_NEAR(r.min_separation_m, 0.0, 1e-9);
  EXPECT_NEAR(r.min_t_s, 5.0, 1e-9);
  ASSERT_EQ(r.conflicts.size(), 1u);
  const SeparationConflict& c = r.conflicts[0];
  // |(10t − 50, 50 − 10t)| = √2 |10t − 50| < 10  ⇔  |t − 5| < 1/√2.
  EXPECT_NEAR(c.t_start_s, 5.0 - 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(c.t_end_s, 5.0 + 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(c.min_distance_m, 0.0, 1e-9);
  EXPECT_TRUE(c.where_m.isApprox(Vec3(0, 0, 30)));
  EXPECT_FALSE(r.ok());
  // The same paths 6 s apart never meet.
  const auto later =
      checkSeparation({line({-50, 0, 30}, {50, 0, 30}, 0, 10), line({0, -50, 30}, {0, 50, 30}, 6, 16)}, 10.0);
  EXPECT_TRUE(later.ok());
  EXPECT_GT(later.min_separation_m, 10.0);
}

TEST(Separation, ParallelFlightsDistanceTouchingIsNotAConflict) {
  const auto r = checkSeparation({line({0, 0, 0}, {100, 0, 0}, 0, 10), line({0, 10, 0}, {100, 10, 0}, 2, 12)}, 10.0);
  // Over the shared [2, 10] s the second is 20 m behind and 10 m aside.
  EXPECT_NEAR(r.min_separation_m, std::sqrt(500.0), 1e-9);
  const auto side = checkSeparation({line({0, 0, 0}, {100, 0, 0}, 0, 10), line({0, 10, 0}, {100, 10, 0}, 0, 10)}, 10.0);
  EXPECT_NEAR(side.min_separation_m, 10.0, 1e-12);
  EXPECT_TRUE(side.ok());  // exactly at the separation
}

TEST(Separation, PairsOfOneVehicleAndDisjointTimesAreSkipped) {
  const Trajectory a = line({0, 0, 0}, {100, 0, 0}, 0, 10);
  const Trajectory b = line({100, 0, 0}, {0, 0, 0}, 0, 10);  // head-on
  EXPECT_FALSE(checkSeparation({a, b}, 5.0).ok());
  const auto same = checkSeparation({a, b}, 5.0, {7, 7});
  EXPECT_TRUE(same.ok());
  EXPECT_EQ(same.pairs_checked, 0u);
  EXPECT_TRUE(std::isinf(same.min_separation_m));
  EXPECT_TRUE(checkSeparation({a, line({0, 0, 0}, {1, 0, 0}, 20, 21)}, 5.0).ok());
  EXPECT_THROW(checkSeparation({a, b}, 5.0, {1}), std::invalid_argument);
}

TEST(Separation, HoversAndTheInstantTwoFlightsShare) {
  Trajectory hover;
  hover.positions_m = {{0, 0, 0}, {0, 0, 0}};
  hover.times_s = {0.0, 10.0};
  hover.speeds_mps = {0.0};
  const auto r = checkSeparation({hover, line({3, 0, 0}, {3, 50, 0}, 4, 9)}, 5.0);
  ASSERT_EQ(r.conflicts.size(), 1u);
  EXPECT_NEAR(r.conflicts[0].t_start_s, 4.0, 1e-9);
  EXPECT_NEAR(r.conflicts[0].t_end_s, 4.4, 1e-9);  // |(3, 10(t−4))| < 5 ⇔ t − 4 < 0.4
  EXPECT_NEAR(r.min_separation_m, 3.0, 1e-12);
  // Flights that share only one instant are checked at it.
  const auto touch = checkSeparation({line({0, 0, 0}, {10, 0, 0}, 0, 5), line({12, 0, 0}, {50, 0, 0}, 5, 9)}, 5.0);
  EXPECT_NEAR(touch.min_separation_m, 2.0, 1e-12);
  EXPECT_EQ(touch.conflicts.size(), 1u);
}

// Random polylines: the exact minimum is never above the sampled one and within what the motion
// between samples allows, and the conflict intervals agree with the samples.
TEST(Separation, AgreesWithDenseSampling) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(0.0, 200.0);
  std::uniform_real_distribution<double> dt(1.0, 8.0);
  const auto randomFlight = [&](double t0) {
    Trajectory t;
    double now = t0;
    for (int k = 0; k < 6; ++k) {
      t.positions_m.push_back({pos(rng), pos(rng), 0.1 * pos(rng)});
      t.times_s.push_back(now);
      now += dt(rng);
    }
    for (std::size_t i = 0; i + 1 < t.positions_m.size(); ++i) {
      t.speeds_mps.push_back(t.segmentLength(i) / (t.times_s[i + 1] - t.times_s[i]));
    }
    return t;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Trajectory a = randomFlight(0.0);
    const Trajectory b = randomFlight(dt(rng));
    const double sep = 40.0;
    const auto r = checkSeparation({a, b}, sep);
    const double lo = std::max(a.times_s.front(), b.times_s.front());
    const double hi = std::min(a.times_s.back(), b.times_s.back());
    double sampled = std::numeric_limits<double>::infinity();
    constexpr int kSamples = 20000;
    for (int k = 0; k <= kSamples; ++k) {
      const double t = lo + (hi - lo) * k / kSamples;
      const double d = (a.positionAt(t) - b.positionAt(t)).norm();
      sampled = std::min(sampled, d);
      bool inside = false;
      for (const auto& c : r.conflicts) inside = inside || (t >= c.t_start_s - 1e-9 && t <= c.t_end_s + 1e-9);
      if (d < sep - 1e-6) {
        EXPECT_TRUE(inside) << "trial " << trial << " t " << t;
      }
      if (d > sep + 1e-6) {
        EXPECT_FALSE(inside) << "trial " << trial << " t " << t;
      }
    }
    EXPECT_LE(r.min_separation_m, sampled + 1e-9) << trial;
    EXPECT_GE(r.min_separation_m, sampled - 600.0 * (hi - lo) / kSamples) << trial;  // relative speed < 600 m/s
  }
}

}  // namespace
}  // namespace gmaponet::core
