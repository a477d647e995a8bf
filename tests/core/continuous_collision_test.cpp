// Boxes against moving boxes in continuous time (core/continuous_collision.hpp): closed forms, a
// crossing that the grid's check at the step instants misses, and properties against dense sampling.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/continuous_collision.hpp"
#include "core/grid_moves.hpp"
#include "core/reachability.hpp"
#include "core/world.hpp"

namespace gmaponet::core {
namespace {

BoxTrack track(std::vector<double> times, std::vector<Vec3> centres, double half = 0.45) {
  BoxTrack t;
  t.times_s = std::move(times);
  t.centres_m = std::move(centres);
  t.half_extent_m = Vec3::Constant(half);
  return t;
}

bool overlapAt(const BoxTrack& a, const BoxTrack& b, double t) {
  const Vec3 d = b.positionAt(t) - a.positionAt(t);
  const Vec3 h = a.half_extent_m + b.half_extent_m;
  return std::abs(d.x()) < h.x() && std::abs(d.y()) < h.y() && std::abs(d.z()) < h.z();
}

TEST(ContinuousCollision, HeadOnApproachHasItsClosedFormContactTime) {
  // Unit boxes (half 0.5 + 0.5 = 1) closing at 2 m/s from 5 m apart along x: contact when the gap
  // 5 − 2t reaches 1, t = 2, and the boxes overlap until they are 1 m apart on the far side, t = 3.
  const PieceContact c = linearPieceContact({0, 0, 0}, {5, 0, 0}, {5, 0, 0}, {0, 0, 0}, Vec3::Constant(1.0), 0.0, 5.0);
  EXPECT_TRUE(c.overlap);
  EXPECT_NEAR(c.first_s, 2.0, 1e-12);
  EXPECT_NEAR(c.last_s, 3.0, 1e-12);
  EXPECT_EQ(c.min_gap_m, 0.0);
  // Offset by 2 m along y they pass with a gap of 1 m (2 − 1), closest at t = 2.5.
  const PieceContact d = linearPieceContact({0, 0, 0}, {5, 0, 0}, {5, 2, 0}, {0, 2, 0}, Vec3::Constant(1.0), 0.0, 5.0);
  EXPECT_FALSE(d.overlap);
  EXPECT_NEAR(d.min_gap_m, 1.0, 1e-12);
  EXPECT_GE(d.t_min_s, 2.0 - 1e-12);  // the gap is 1 m for every t in [2, 3]
  EXPECT_LE(d.t_min_s, 3.0 + 1e-12);
}

TEST(ContinuousCollision, TouchingIsNotOverlapping) {
  // Faces meeting exactly (half extents summing to H = 1, offset 1) for the whole piece: a gap of 0, no overlap (open boxes).
  const PieceContact c = linearPieceContact({0, 0, 0}, {3, 0, 0}, {0, 1, 0}, {3, 1, 0}, Vec3::Constant(1.0), 0.0, 1.0);
  EXPECT_FALSE(c.overlap);
  EXPECT_EQ(c.min_gap_m, 0.0);
  // Corner to corner diagonally: the gap is the length of the corner offset.
  const PieceContact d = linearPieceContact({0, 0, 0}, {0, 0, 0}, {2, 2, 0}, {2, 2, 0}, Vec3::Constant(1.0), 0.0, 1.0);
  EXPECT_FALSE(d.overlap);
  EXPECT_NEAR(d.min_gap_m, std::sqrt(2.0), 1e-12);
  // One instant (t1 = t0): the offset then.
  const PieceContact e = linearPieceContact({0, 0, 0}, {9, 9, 9}, {0.5, 0, 0}, {7, 7, 7}, Vec3::Constant(1.0), 4.0, 4.0);
  EXPECT_TRUE(e.overlap);
  EXPECT_EQ(e.first_s, 4.0);
}

// The grid's rule (core::moveCollidesWithMovers) looks at the step instants only. A mover flying
// four cells per step across the UAV's one-cell move is clear of every cell the rule reads at
// both ends of the step, yet passes through the UAV half-way.
TEST(ContinuousCollision, FindsACrossingThatTheCheckAtTheStepInstantsMisses) {
  World world(VoxelGrid(6, 6, 1, 1.0), {}, {}, {}, 1.0);
  // The UAV (its box: its cell) flies cell (1, 2) → (2, 2); the mover crosses x = 2 along y.
  const BoxTrack uav = track({0.0, 1.0}, {{1.5, 2.5, 0.5}, {2.5, 2.5, 0.5}}, 0.5);
  const BoxTrack mover = track({0.0, 1.0}, {{2.0, 4.5, 0.5}, {2.0, 1.5 - 1.0, 0.5}});
  const MoverBoxesAt boxes = [&](double t, std::vector<MoverBox>& out) {
    out.push_back({mover.positionAt(t), mover.half_extent_m});
  };
  MoverTimeline timeline(world, boxes, true);
  const Move* right = nullptr;
  for (const Move& m : movesFor(Connectivity::Four)) {
    if (m.dx == 1 && m.dy == 0) right = &m;
  }
  ASSERT_NE(right, nullptr);
  EXPECT_FALSE(moveCollidesWithMovers(timeline, {1, 2, 0}, *right, 0.0));
  EXPECT_FALSE(overlapAt(uav, mover, 0.0));
  EXPECT_FALSE(overlapAt(uav, mover, 1.0));

  const ContinuousContact c = judgeLinear(uav, {mover}, 0.0, 1.0);
  ASSERT_TRUE(c.collided);
  EXPECT_EQ(c.first_mover, 0u);
  EXPECT_EQ(c.min_separation_m, 0.0);
  // y: the mover's centre 4.5 − 4t meets the UAV's 2.5 within 0.95 for t in (0.2625, 0.7375);
  // x: 2 − (1.5 + t) within 0.95 for t < 1.45. Contact from t = 0.2625.
  EXPECT_NEAR(c.first_contact_s, (4.5 - 2.5 - 0.95) / 4.0, 1e-12);
  EXPECT_TRUE(overlapAt(uav, mover, 0.5));
}

TEST(ContinuousCollision, JudgesPiecewiseTracksAtTheUnionOfTheirBreakpoints) {
  // The UAV hovers, then moves; the mover's samples fall between the UAV's. The mover turns at
  // t = 1.5 and comes back: contact only after its turn.
  const BoxTrack uav = track({0.0, 1.0, 2.0, 3.0}, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 0.5);
  const BoxTrack mover = track({0.0, 1.5, 3.0}, {{4, 2, 0}, {4, 4, 0}, {2, 0, 0}});
  const ContinuousContact c = judgeLinear(uav, {mover}, 0.0, 3.0);
  ASSERT_TRUE(c.collided);
  EXPECT_GT(c.first_contact_s, 1.5);
  EXPECT_TRUE(overlapAt(uav, mover, c.first_contact_s + 1e-6));
  EXPECT_FALSE(overlapAt(uav, mover, c.first_contact_s - 1e-6));
  // Over [0, 1.5] alone they stay apart; the smallest gap there is at t = 0 (the mover climbs away).
  const ContinuousContact early = judgeLinear(uav, {mover}, 0.0, 1.5);
  EXPECT_FALSE(early.collided);
  EXPECT_NEAR(early.min_separation_m, std::hypot(4.0 - 0.95, 2.0 - 0.95), 1e-12);
  EXPECT_NEAR(early.min_separation_t_s, 0.0, 1e-12);
  // No movers: nothing met, an infinite separation.
  const ContinuousContact none = judgeLinear(uav, {}, 0.0, 3.0);
  EXPECT_FALSE(none.collided);
  EXPECT_TRUE(std::isinf(none.min_separation_m));
}

Vec3 randomVec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// Every piece: the exact answer agrees with 4001 samples. A sampled overlap is an exact overlap
// no later than the exact first contact allows; an exact overlap holds strictly inside
// (first, last); the exact smallest gap is at most every sampled gap and within the Lipschitz bound
// (relative speed · half the sample spacing) of the smallest.
TEST(ContinuousCollision, AgreesWithDenseSamplingOnRandomPieces) {
  std::mt19937_64 rng(20261225);
  constexpr int kSamples = 4000;
  int overlapping = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 a0 = randomVec(rng, 3.0);
    const Vec3 a1 = randomVec(rng, 3.0);
    const Vec3 b0 = randomVec(rng, 3.0);
    const Vec3 b1 = randomVec(rng, 3.0);
    const Vec3 h = (randomVec(rng, 0.5).cwiseAbs().array() + 0.2).matrix();
    const PieceContact c = linearPieceContact(a0, a1, b0, b1, h, 1.0, 2.0);
    const Vec3 rel = (b1 - b0) - (a1 - a0);
    double sampled_min = std::numeric_limits<double>::infinity();
    double first_sampled = std::numeric_limits<double>::infinity();
    for (int j = 0; j <= kSamples; ++j) {
      const double s = static_cast<double>(j) / kSamples;
      const Vec3 d = (b0 - a0) + rel * s;
      sampled_min = std::min(sampled_min, boxGap(d, h));
      const bool in = std::abs(d.x()) < h.x() && std::abs(d.y()) < h.y() && std::abs(d.z()) < h.z();
      if (in && !std::isfinite(first_sampled)) first_sampled = 1.0 + s;
    }
    EXPECT_LE(c.min_gap_m, sampled_min + 1e-12) << trial;
    EXPECT_GE(c.min_gap_m, sampled_min - rel.norm() * 0.5 / kSamples - 1e-12) << trial;
    if (std::isfinite(first_sampled)) {
      ASSERT_TRUE(c.overlap) << trial;
      EXPECT_LE(c.first_s, first_sampled + 1e-12) << trial;
      EXPECT_GE(c.first_s, first_sampled - 1.0 / kSamples - 1e-12) << trial;
    }
    if (c.overlap) {
      ++overlapping;
      EXPECT_EQ(c.min_gap_m, 0.0);
      const double mid = 0.5 * (c.first_s + c.last_s) - 1.0;
      const Vec3 d = (b0 - a0) + rel * mid;
      EXPECT_TRUE(std::abs(d.x()) < h.x() && std::abs(d.y()) < h.y() && std::abs(d.z()) < h.z()) << trial;
      EXPECT_GE(c.first_s, 1.0);
      EXPECT_LE(c.last_s, 2.0);
    }
  }
  // The draws cover both outcomes.
  EXPECT_GT(overlapping, 100);
  EXPECT_LT(overlapping, 2900);
}

// A curved flight (a circle) judged on samples: the exact judgement of a fine polyline through it
// and the sampled one agree within the stated bound, and `uncertain` is set exactly when the
// smallest sampled gap is within it.
TEST(ContinuousCollision, SampledJudgementHoldsItsBound) {
  const auto circle = [](double t) { return Vec3(3.0 * std::cos(t), 3.0 * std::sin(t), 0.0); };
  const double speed = 3.0;  // radius × angular rate
  const BoxTrack mover = track({0.0, 6.0}, {{-6, 1.2, 0}, {6, 1.2, 0}});
  BoxTrack fine;
  fine.half_extent_m = Vec3::Constant(0.5);
  for (int j = 0; j <= 60000; ++j) {
    fine.times_s.push_back(j * 1e-4);
    fine.centres_m.push_back(circle(j * 1e-4));
  }
  const ContinuousContact reference = judgeLinear(fine, {mover}, 0.0, 6.0);
  for (double step : {0.5, 0.1, 0.01}) {
    const ContinuousContact s = judgeSampled(circle, Vec3::Constant(0.5), speed, {mover}, 0.0, 6.0, step);
    EXPECT_NEAR(s.separation_bound_m, (speed + 2.0) * step / 2.0, 1e-9);
    EXPECT_GE(s.min_separation_m, reference.min_separation_m - 1e-8);
    EXPECT_LE(s.min_separation_m, reference.min_separation_m + s.separation_bound_m + 1e-3);
    EXPECT_EQ(s.uncertain, !s.collided && s.min_separation_m <= s.separation_bound_m);
    if (s.collided) {
      EXPECT_GE(s.first_contact_s, reference.first_contact_s - 1e-3);
    }
  }
  EXPECT_TRUE(reference.collided);  // near t = 2.35 the circle crosses y = 1.2 beside the mover
  const ContinuousContact fineSampled = judgeSampled(circle, Vec3::Constant(0.5), speed, {mover}, 0.0, 6.0, 0.01);
  EXPECT_TRUE(fineSampled.collided);
  EXPECT_NEAR(fineSampled.first_contact_s, reference.first_contact_s, 0.011);
}

TEST(ContinuousCollision, RejectsInvalidTracksAndSpans) {
  BoxTrack empty;
  EXPECT_THROW(empty.validate(), std::invalid_argument);
  BoxTrack sizes = track({0.0, 1.0}, {{0, 0, 0}});
  EXPECT_THROW(sizes.validate(), std::invalid_argument);
  BoxTrack backwards = track({1.0, 0.0}, {{0, 0, 0}, {1, 0, 0}});
  EXPECT_THROW(judgeLinear(backwards, {}, 0.0, 1.0), std::invalid_argument);
  BoxTrack flat = track({0.0}, {{0, 0, 0}}, 0.0);
  EXPECT_THROW(flat.validate(), std::invalid_argument);
  const BoxTrack ok = track({0.0}, {{0, 0, 0}});
  EXPECT_THROW(judgeLinear(ok, {}, 1.0, 0.0), std::invalid_argument);
  const auto still = [](double) { return Vec3(0, 0, 0); };
  EXPECT_THROW(judgeSampled(still, Vec3::Constant(0.5), 1.0, {}, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(judgeSampled(still, Vec3::Constant(0.5), -1.0, {}, 0.0, 1.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet::core
