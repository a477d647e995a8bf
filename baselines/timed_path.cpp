#include "baselines/timed_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/raycast.hpp"

namespace gmaponet::baselines {

using core::MovingObstacle;
using core::Vec3;

namespace {

struct Box {
  Vec3 lo;
  Vec3 hi;
};

// Everything the mover's box can ever cover (its polyline's box grown by the half extents).
Box sweptBox(const MovingObstacle& m, double margin) {
  Box b{m.waypoints_m.front(), m.waypoints_m.front()};
  for (const auto& p : m.waypoints_m) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  b.lo -= m.half_extent_m + Vec3::Constant(margin);
  b.hi += m.half_extent_m + Vec3::Constant(margin);
  return b;
}

// Smallest λ ∈ [0, 1] at which the offset r0 + λ·d lies in the closed box [−h, h]³, if any.
std::optional<double> linearOffsetEntersBox(const Vec3& r0, const Vec3& d, const Vec3& h) {
  double lo = 0.0;
  double hi = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (std::abs(r0[k]) > h[k]) return std::nullopt;
      continue;
    }
    double a = (-h[k] - r0[k]) / d[k];
    double b = (h[k] - r0[k]) / d[k];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    if (lo > hi) return std::nullopt;
  }
  return lo;
}

}  // namespace

TimedPathChecker::TimedPathChecker(const core::World& world, bool avoid_movers)
    : world_(&world),
      speed_mps_(world.cellSize() / world.timeStep()),
      check_movers_(avoid_movers && world.hasMovers()),
      margin_m_(1e-6 * world.cellSize()) {}

bool TimedPathChecker::staticFree(const Vec3& a, const Vec3& b) const {
  const core::VoxelGrid& grid = world_->grid();
  return core::forEachCellOnSegment(grid, a, b, [&](const core::Cell& c) { return !grid.occupied(c); });
}

std::optional<MoverHit> TimedPathChecker::moverHit(const Vec3& a, const Vec3& b, double t_a) const {
  if (!check_movers_) return std::nullopt;
  const double length = (b - a).norm();
  const double duration = length / speed_mps_;
  const double t_b = t_a + duration;
  const Vec3 seg_lo = a.cwiseMin(b);
  const Vec3 seg_hi = a.cwiseMax(b);
  const auto& movers = world_->movers();
  std::vector<double> breaks;
  std::optional<MoverHit> first;
  for (std::size_t mi = 0; mi < movers.size(); ++mi) {
    const MovingObstacle& m = movers[mi];
    const Box swept = sweptBox(m, margin_m_);
    if ((seg_hi.array() < swept.lo.array()).any() || (seg_lo.array() > swept.hi.array()).any()) continue;
    const Vec3 h = m.half_extent_m + Vec3::Constant(margin_m_);
    auto vehicle = [&](double t) -> Vec3 { return duration > 0.0 ? Vec3(a + (b - a) * ((t - t_a) / duration)) : a; };
    breaks.assign({t_a});
    if (duration > 0.0) {
      const std::vector<double> turns = m.breakTimes(t_a, t_b);
      breaks.insert(breaks.end(), turns.begin(), turns.end());
    }
    if (t_b > breaks.back() || breaks.size() == 1) breaks.push_back(t_b);
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
      const double ta = breaks[i];
      const double tb = breaks[i + 1];
      const Vec3 r0 = vehicle(ta) - m.positionAt(ta);
      const Vec3 r1 = vehicle(tb) - m.positionAt(tb);
      if (const auto lambda = linearOffsetEntersBox(r0, r1 - r0, h)) {
        const double t = ta + *lambda * (tb - ta);
        if (!first || t < first->t_s) first = MoverHit{mi, t};
        break;
      }
    }
  }
  return first;
}

bool TimedPathChecker::segmentFree(const Vec3& a, const Vec3& b, double t_a) const {
  return staticFree(a, b) && !moverHit(a, b, t_a);
}

std::vector<double> TimedPathChecker::times(const std::vector<Vec3>& path, double t0_s) const {
  std::vector<double> t;
  t.reserve(path.size());
  double now = t0_s;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) now += (path[i] - path[i - 1]).norm() / speed_mps_;
    t.push_back(now);
  }
  return t;
}

std::optional<MoverConflict> TimedPathChecker::firstMoverConflict(const std::vector<Vec3>& path, double t_from_s,
                                                                  std::size_t from) const {
  if (!check_movers_) return std::nullopt;
  double t = t_from_s;
  for (std::size_t i = from; i + 1 < path.size(); ++i) {
    if (const auto hit = moverHit(path[i], path[i + 1], t)) return MoverConflict{i, hit->mover, hit->t_s};
    t += (path[i + 1] - path[i]).norm() / speed_mps_;
  }
  return std::nullopt;
}

bool TimedPathChecker::pathFree(const std::vector<Vec3>& path, double t0_s) const {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!staticFree(path[i], path[i + 1])) return false;
  }
  return !firstMoverConflict(path, t0_s);
}

std::vector<Vec3> pruneWaypoints(const TimedPathChecker& checker, const std::vector<Vec3>& path, double t0_s) {
  if (path.size() <= 2) return path;
  const double v = checker.speed();
  std::vector<Vec3> out{path.front()};
  std::size_t i = 0;
  double t_i = t0_s;
  std::vector<Vec3> rest;
  while (i + 1 < path.size()) {
    // Galloping search for a far jump: double it until it fails, then bisect (long traces, such as
    // the APF's, would make a linear scan quadratic). Every jump taken has passed the checks.
    const auto jumpFree = [&](std::size_t k) {
      return checker.staticFree(path[i], path[k]) && !checker.moverHit(path[i], path[k], t_i);
    };
    const std::size_t last = path.size() - 1;
    std::size_t best = i + 1;  // the path's own next waypoint: reachable as the path stands
    std::size_t fail = last + 1;
    for (std::size_t jump = 2; best < last; jump *= 2) {
      const std::size_t k = std::min(i + jump, last);
      if (!jumpFree(k)) {
        fail = k;
        break;
      }
      best = k;
    }
    while (fail - best > 1) {
      const std::size_t mid = best + (fail - best) / 2;
      if (jumpFree(mid)) {
        best = mid;
      } else {
        fail = mid;
      }
    }
    // The waypoints after `best` are now reached earlier; with movers that needs a re-check, and
    // when it fails a nearer jump is tried (best = i + 1 changes nothing, so the loop ends).
    while (best > i + 1 && checker.checksMovers()) {
      rest.assign(path.begin() + static_cast<std::ptrdiff_t>(best), path.end());
      if (!checker.firstMoverConflict(rest, t_i + (path[best] - path[i]).norm() / v)) break;
      // Nearer jumps were not all checked by the search: step back to the next one that passes.
      do {
        --best;
      } while (best > i + 1 && !jumpFree(best));
    }
    t_i += (path[best] - path[i]).norm() / v;
    out.push_back(path[best]);
    i = best;
  }
  return out;
}

std::vector<Vec3> shortcutPath(const TimedPathChecker& checker, const std::vector<Vec3>& path, double t0_s,
                               int attempts, std::uint64_t seed) {
  std::vector<Vec3> p = path;
  if (p.size() < 3 || attempts <= 0) return p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double v = checker.speed();
  const double tiny = 1e-9 * checker.world().cellSize();
  std::vector<double> cum;
  std::vector<Vec3> candidate;
  for (int attempt = 0; attempt < attempts && p.size() >= 3; ++attempt) {
    cum.assign({0.0});
    for (std::size_t i = 1; i < p.size(); ++i) cum.push_back(cum.back() + (p[i] - p[i - 1]).norm());
    double sa = unit(rng) * cum.back();
    double sb = unit(rng) * cum.back();
    if (sa > sb) std::swap(sa, sb);
    const auto segmentOf = [&](double s) {
      const auto it = std::upper_bound(cum.begin(), cum.end(), s);
      return std::min<std::size_t>(static_cast<std::size_t>(it - cum.begin()), p.size() - 1) - 1;
    };
    const std::size_t ia = segmentOf(sa);
    const std::size_t ib = segmentOf(sb);
    if (ia == ib) continue;
    const auto pointAt = [&](std::size_t seg, double s) -> Vec3 {
      const double len = cum[seg + 1] - cum[seg];
      return len > 0.0 ? Vec3(p[seg] + (p[seg + 1] - p[seg]) * ((s - cum[seg]) / len)) : p[seg];
    };
    const Vec3 pa = pointAt(ia, sa);
    const Vec3 pb = pointAt(ib, sb);
    const double direct = (pb - pa).norm();
    if (direct >= (sb - sa) - tiny) continue;
    const double t_pa = t0_s + sa / v;
    if (!checker.staticFree(pa, pb) || checker.moverHit(pa, pb, t_pa)) continue;
    candidate.assign(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(ia) + 1);
    if ((pa - candidate.back()).norm() > tiny) candidate.push_back(pa);
    // The pieces kept of segments ia and ib lie on free segments, but are checked again: a piece
    // starting on a cell face may be assigned to a cell the whole segment only touches.
    if (candidate.size() >= 2 && !checker.staticFree(candidate[candidate.size() - 2], candidate.back())) continue;
    const std::size_t from = candidate.size() - 1;
    if ((p[ib + 1] - pb).norm() > tiny) {
      candidate.push_back(pb);
      if (!checker.staticFree(pb, p[ib + 1])) continue;
    }
    candidate.insert(candidate.end(), p.begin() + static_cast<std::ptrdiff_t>(ib) + 1, p.end());
    if (checker.checksMovers() && checker.firstMoverConflict(candidate, t_pa, from)) continue;
    p.swap(candidate);
  }
  return p;
}

}  // namespace gmaponet::baselines
