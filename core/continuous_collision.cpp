#include "core/continuous_collision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gmaponet::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// True when the open boxes whose centres are `offset` apart overlap.
bool overlaps(const Vec3& offset, const Vec3& half_sum) {
  return std::abs(offset.x()) < half_sum.x() && std::abs(offset.y()) < half_sum.y() &&
         std::abs(offset.z()) < half_sum.z();
}

// Folds one piece's (or one sample's) finding for `mover` into `out`.
void record(ContinuousContact& out, std::size_t mover, bool overlap, double first_s, double gap_m, double t_gap_s) {
  if (overlap && (!out.collided || first_s < out.first_contact_s)) {
    out.collided = true;
    out.first_contact_s = first_s;
    out.first_mover = mover;
  }
  if (gap_m < out.min_separation_m) {
    out.min_separation_m = gap_m;
    out.min_separation_t_s = t_gap_s;
    out.min_separation_mover = mover;
  }
}

void checkSpan(double t_begin_s, double t_end_s) {
  if (!std::isfinite(t_begin_s) || !std::isfinite(t_end_s) || t_end_s < t_begin_s) {
    throw std::invalid_argument("continuous judgement: the span must be finite with t_end >= t_begin");
  }
}

}  // namespace

Vec3 BoxTrack::positionAt(double t_s) const {
  if (t_s <= times_s.front()) return centres_m.front();
  if (t_s >= times_s.back()) return centres_m.back();
  const auto it = std::upper_bound(times_s.begin(), times_s.end(), t_s);
  const auto i = static_cast<std::size_t>(it - times_s.begin()) - 1;  // times_s[i] <= t < times_s[i + 1]
  const double s = (t_s - times_s[i]) / (times_s[i + 1] - times_s[i]);
  return centres_m[i] + (centres_m[i + 1] - centres_m[i]) * s;
}

double BoxTrack::maxSpeed() const {
  double v = 0.0;
  for (std::size_t i = 0; i + 1 < times_s.size(); ++i) {
    const double dt = times_s[i + 1] - times_s[i];
    if (dt > 0.0) v = std::max(v, (centres_m[i + 1] - centres_m[i]).norm() / dt);
  }
  return v;
}

void BoxTrack::validate() const {
  if (times_s.empty()) throw std::invalid_argument("box_track.times_s must hold at least one sample");
  if (centres_m.size() != times_s.size())
    throw std::invalid_argument("box_track.centres_m must hold one centre per time");
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (!std::isfinite(times_s[i]) || (i > 0 && times_s[i] < times_s[i - 1]))
      throw std::invalid_argument("box_track.times_s must be finite and non-decreasing");
    if (!centres_m[i].allFinite()) throw std::invalid_argument("box_track.centres_m must be finite");
  }
  if (!(half_extent_m.minCoeff() > 0.0) || !half_extent_m.allFinite())
    throw std::invalid_argument("box_track.half_extent_m must be > 0 on every axis");
}

double boxGap(const Vec3& offset_m, const Vec3& half_sum_m) {
  return (offset_m.cwiseAbs() - half_sum_m).cwiseMax(0.0).norm();
}

PieceContact linearPieceContact(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1,
                                const Vec3& half_sum_m, double t0_s, double t1_s) {
  const double span = t1_s - t0_s;
  // The offset b − a over the piece: d(s) = p + s q, s = (t − t0) / span in [0, 1].
  const Vec3 p = b0 - a0;
  const Vec3 q = span > 0.0 ? Vec3((b1 - b0) - (a1 - a0)) : Vec3(Vec3::Zero());
  const auto at = [&](double s) { return t0_s + s * span; };
  PieceContact out;
  // Slab test: on axis i the boxes overlap for s in the open interval where |p_i + s q_i| < H_i.
  double lo = -kInf;
  double hi = kInf;
  std::vector<double> cuts{0.0, 1.0};  // where the squared gap changes its quadratic
  for (int i = 0; i < 3; ++i) {
    const double h = half_sum_m[i];
    if (q[i] == 0.0) {
      if (!(std::abs(p[i]) < h)) hi = -kInf;  // never overlapping on this axis
      continue;
    }
    double s1 = (-h - p[i]) / q[i];
    double s2 = (h - p[i]) / q[i];
    if (s1 > s2) std::swap(s1, s2);
    lo = std::max(lo, s1);
    hi = std::min(hi, s2);
    for (double s : {s1, s2}) {
      if (s > 0.0 && s < 1.0) cuts.push_back(s);
    }
  }
  // The open interval (lo, hi) meets [0, 1] (the single point 0 when the piece is one instant).
  const double last = span > 0.0 ? 1.0 : 0.0;
  if (lo < hi && lo < last && hi > 0.0) {
    out.overlap = true;
    out.first_s = at(std::max(lo, 0.0));
    out.last_s = at(std::min(hi, last));
    out.min_gap_m = 0.0;
    out.t_min_s = out.first_s;
    return out;
  }
  // No overlap: the squared gap Σ max(|d_i| − H_i, 0)² is one quadratic between consecutive cuts;
  // its minimum is at a cut or at the vertex of the quadratic of a stretch.
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> candidates = cuts;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double sa = cuts[k];
    const double sb = cuts[k + 1];
    const double mid = 0.5 * (sa + sb);
    double a = 0.0;
    double b = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double d = p[i] + mid * q[i];
      if (d > half_sum_m[i]) {
        const double c = p[i] - half_sum_m[i];
        a += q[i] * q[i];
        b += 2.0 * c * q[i];
      } else if (d < -half_sum_m[i]) {
        const double c = p[i] + half_sum_m[i];
        a += q[i] * q[i];
        b += 2.0 * c * q[i];
      }
    }
    if (a > 0.0) candidates.push_back(std::clamp(-b / (2.0 * a), sa, sb));
  }
  out.min_gap_m = kInf;
  for (double s : candidates) {
    if (s > last) continue;
    const double g = boxGap(p + q * s, half_sum_m);
    if (g < out.min_gap_m) {
      out.min_gap_m = g;
      out.t_min_s = at(s);
    }
  }
  return out;
}

ContinuousContact judgeLinear(const BoxTrack& vehicle, const std::vector<BoxTrack>& movers, double t_begin_s,
                              double t_end_s) {
  vehicle.validate();
  checkSpan(t_begin_s, t_end_s);
  ContinuousContact out;
  std::vector<double> cuts;
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const BoxTrack& mover = movers[m];
    mover.validate();
    const Vec3 half_sum = vehicle.half_extent_m + mover.half_extent_m;
    // Both centres are linear between consecutive instants of the union of their samples.
    cuts.assign({t_begin_s, t_end_s});
    for (const auto* times : {&vehicle.times_s, &mover.times_s}) {
      for (double t : *times) {
        if (t > t_begin_s && t < t_end_s) cuts.push_back(t);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    if (cuts.size() == 1) cuts.push_back(cuts.front());  // one instant
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double t0 = cuts[k];
      const double t1 = cuts[k + 1];
      const PieceContact c = linearPieceContact(vehicle.positionAt(t0), vehicle.positionAt(t1), mover.positionAt(t0),
                                                mover.positionAt(t1), half_sum, t0, t1);
      record(out, m, c.overlap, c.first_s, c.min_gap_m, c.t_min_s);
      if (c.overlap) break;  // the first contact with this mover is found; the gap is 0
    }
  }
  return out;
}

ContinuousContact judgeSampled(const std::function<Vec3(double)>& centre_at, const Vec3& half_extent_m,
                               double speed_bound_mps, const std::vector<BoxTrack>& movers, double t_begin_s,
                               double t_end_s, double max_step_s) {
  checkSpan(t_begin_s, t_end_s);
  if (!(max_step_s > 0.0) || !std::isfinite(max_step_s))
    throw std::invalid_argument("continuous judgement: max_step_s must be > 0");
  if (!(speed_bound_mps >= 0.0) || !std::isfinite(speed_bound_mps))
    throw std::invalid_argument("continuous judgement: speed_bound_mps must be >= 0");
  if (!(half_extent_m.minCoeff() > 0.0)) throw std::invalid_argument("continuous judgement: half_extent_m must be > 0");
  double fastest = 0.0;
  for (const BoxTrack& m : movers) {
    m.validate();
    fastest = std::max(fastest, m.maxSpeed());
  }
  const double span = t_end_s - t_begin_s;
  const auto steps = static_cast<std::size_t>(std::max(1.0, std::ceil(span / max_step_s)));
  const double h = span / static_cast<double>(steps);
  ContinuousContact out;
  out.separation_bound_m = (speed_bound_mps + fastest) * h / 2.0;
  for (std::size_t j = 0; j <= steps; ++j) {
    const double t = j == steps ? t_end_s : t_begin_s + static_cast<double>(j) * h;
    const Vec3 c = centre_at(t);
    for (std::size_t m = 0; m < movers.size(); ++m) {
      const Vec3 offset = movers[m].positionAt(t) - c;
      const Vec3 half_sum = half_extent_m + movers[m].half_extent_m;
      record(out, m, overlaps(offset, half_sum), t, boxGap(offset, half_sum), t);
    }
  }
  out.uncertain = !out.collided && out.min_separation_m <= out.separation_bound_m;
  return out;
}

}  // namespace gmaponet::core
