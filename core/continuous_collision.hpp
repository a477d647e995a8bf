#pragma once
/// @file Collisions and separation in continuous time: a vehicle's box against moving boxes over the
/// whole time axis, not only at sampled instants.
///
/// Two axis-aligned boxes (open: touching is not overlapping) whose centres move at constant
/// velocity over a time piece have a relative offset d(t) that is linear in t. Per axis the boxes
/// overlap while |d_i(t)| < H_i (H = the sum of the half extents): one open interval of t (the slab
/// test), so the boxes overlap on the intersection of the three intervals, and its start is the first
/// contact. The gap between them, ‖max(|d(t)| − H, 0)‖, squared, is a quadratic in t between the at
/// most six instants where some |d_i| crosses H_i, so its minimum over the piece is found exactly
/// (among those instants, the pieces' ends and each quadratic's vertex). Piecewise-linear tracks are
/// cut at the union of their breakpoints and judged piece by piece: exact, with no sampling.
///
/// A vehicle whose motion is not piecewise linear (a smoothed polynomial trajectory, any position
/// function with a speed bound) is judged on samples every h seconds (judgeSampled): the gap is
/// 1-Lipschitz in the offset, which moves at most V = (vehicle speed bound + fastest mover speed)
/// per second, so the true gap lies within V·h/2 of the gap at the nearest sample. An overlap seen
/// at a sample is certain; when no sample overlaps and the smallest sampled gap exceeds V·h/2, no
/// contact happened; in between the result says `uncertain`.

#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include "core/geometry.hpp"

namespace gmaponet::core {

/// An axis-aligned box whose centre moves piecewise linearly: at centres_m[i] at times_s[i],
/// straight and at constant velocity in between, held before the first and after the last sample.
struct BoxTrack {
  std::vector<double> times_s;  ///< sample times, seconds, non-decreasing (≥ 1 sample)
  std::vector<Vec3> centres_m;  ///< the box centre at each sample time, metres (one per time)
  Vec3 half_extent_m = Vec3::Constant(0.5);  ///< half size along x, y, z, metres (> 0)

  /// Centre at time t (linear between samples, held outside them).
  Vec3 positionAt(double t_s) const;
  /// Largest speed of the centre between two samples, m/s.
  double maxSpeed() const;
  /// Throws std::invalid_argument naming the field: no sample, sizes that disagree, times that are
  /// not finite or decrease, non-finite centres, or half extents that are not > 0.
  void validate() const;
};

/// What one linear piece, [t0, t1], holds for a pair of boxes.
struct PieceContact {
  bool overlap = false;      ///< the open boxes overlap at some instant of the piece
  double first_s = 0.0;      ///< overlap: the earliest such instant (the infimum of the open set)
  double last_s = 0.0;       ///< overlap: the latest (the supremum; the boxes overlap strictly between)
  double min_gap_m = 0.0;    ///< smallest gap between the boxes over the piece (0 while overlapping or touching)
  double t_min_s = 0.0;      ///< an instant of that smallest gap
};

/// Gap between two boxes whose centres are `offset_m` apart (b − a) with half extents summing to
/// `half_sum_m`: the Euclidean distance between them, 0 when they touch or overlap.
double boxGap(const Vec3& offset_m, const Vec3& half_sum_m);

/// Box a moves linearly from a0 (at t0) to a1 (at t1), box b from b0 to b1; `half_sum_m` is the sum
/// of their half extents. Exact (see the file comment). t1 ≥ t0; t1 = t0 is one instant.
PieceContact linearPieceContact(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1,
                                const Vec3& half_sum_m, double t0_s, double t1_s);

/// What a vehicle met over a span of time.
struct ContinuousContact {
  bool collided = false;  ///< its box overlapped a mover's box at some instant
  /// The earliest instant of overlap (judgeSampled: the first sample that overlapped; the true first
  /// contact is no later); ∞ when none.
  double first_contact_s = std::numeric_limits<double>::infinity();
  std::size_t first_mover = 0;  ///< collided: the mover of the first contact
  /// Smallest gap between the vehicle's box and any mover's box over the span, metres (0 on
  /// contact or touching; ∞ without movers).
  double min_separation_m = std::numeric_limits<double>::infinity();
  double min_separation_t_s = 0.0;     ///< when
  std::size_t min_separation_mover = 0;  ///< with which mover
  /// judgeSampled: the bound V·h/2 on the error of every sampled gap, metres (0 when exact).
  double separation_bound_m = 0.0;
  /// judgeSampled: no sample overlapped, but the smallest sampled gap is within the bound, so a
  /// contact between samples cannot be ruled out.
  bool uncertain = false;
};

/// Exact judgement of a piecewise-linear vehicle track against piecewise-linear mover tracks over
/// [t_begin, t_end]. Throws std::invalid_argument for an invalid track or t_end < t_begin.
ContinuousContact judgeLinear(const BoxTrack& vehicle, const std::vector<BoxTrack>& movers, double t_begin_s,
                              double t_end_s);

/// Sampled judgement of any vehicle motion: `centre_at(t)` is the vehicle's box centre, moving at
/// most `speed_bound_mps`; it is sampled at t_begin, t_end and every step of at most `max_step_s`
/// between (the movers at the same instants, exactly). See the file comment for the bound. Throws
/// std::invalid_argument for an invalid track, a non-positive step, a negative speed bound or
/// t_end < t_begin.
ContinuousContact judgeSampled(const std::function<Vec3(double)>& centre_at, const Vec3& half_extent_m,
                               double speed_bound_mps, const std::vector<BoxTrack>& movers, double t_begin_s,
                               double t_end_s, double max_step_s);

}  // namespace gmaponet::core
