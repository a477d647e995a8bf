#include "core/separation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gmaponet::core {

std::string SeparationReport::brief() const {
  if (ok()) return "ok";
  std::ostringstream os;
  os.precision(4);
  os << conflicts.size() << " conflict" << (conflicts.size() == 1 ? "" : "s") << ", min separation " << min_separation_m
     << " m at t = " << min_t_s << " s";
  return os.str();
}

namespace {

void checkShape(const Trajectory& f, std::size_t index) {
  if (f.positions_m.empty() || f.positions_m.size() != f.times_s.size()) {
    throw std::invalid_argument("separation: flight " + std::to_string(index) + " needs one time per point");
  }
  for (std::size_t i = 1; i < f.times_s.size(); ++i) {
    if (!(f.times_s[i] >= f.times_s[i - 1])) {
      throw std::invalid_argument("separation: flight " + std::to_string(index) + " has decreasing times");
    }
  }
}

// One pair over its common time span [lo, hi].
void checkPair(const Trajectory& fa, const Trajectory& fb, std::size_t a, std::size_t b, double lo, double hi,
               double separation, SeparationReport& report) {
  std::vector<double> times{lo, hi};
  for (const Trajectory* f : {&fa, &fb}) {
    for (double t : f->times_s) {
      if (t > lo && t < hi) times.push_back(t);
    }
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  const double sep2 = separation * separation;
  bool open = false;  // the last conflict of this pair is still running at the current time
  const auto note = [&](double dist, double t, const Vec3& pa, const Vec3& pb) {
    if (dist < report.min_separation_m) {
      report.min_separation_m = dist;
      report.min_a = a;
      report.min_b = b;
      report.min_t_s = t;
    }
    if (open && dist < report.conflicts.back().min_distance_m) {
      SeparationConflict& c = report.conflicts.back();
      c.min_distance_m = dist;
      c.t_min_s = t;
      c.where_m = 0.5 * (pa + pb);
    }
  };
  const auto enter = [&](double t_from, double t_to) {
    if (open && t_from <= report.conflicts.back().t_end_s + 1e-9) {
      report.conflicts.back().t_end_s = t_to;
      return;
    }
    SeparationConflict c;
    c.a = a;
    c.b = b;
    c.t_start_s = t_from;
    c.t_end_s = t_to;
    c.min_distance_m = std::numeric_limits<double>::infinity();
    report.conflicts.push_back(c);
    open = true;
  };
  if (times.size() == 1) {  // the two flights share one instant
    const Vec3 pa = fa.positionAt(lo);
    const Vec3 pb = fb.positionAt(lo);
    const double dist = (pa - pb).norm();
    if (dist * dist < sep2) enter(lo, lo);
    note(dist, lo, pa, pb);
    return;
  }
  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    const double t0 = times[k];
    const double t1 = times[k + 1];
    // Inside (t0, t1) both move linearly; evaluate the ends from inside, so that a zero-duration
    // jump at a breakpoint belongs to the piece it starts.
    const double eps = 1e-12 * std::max(1.0, std::abs(t1));
    const Vec3 a0 = fa.positionAt(std::min(t0 + eps, t1)), b0 = fb.positionAt(std::min(t0 + eps, t1));
    const Vec3 a1 = fa.positionAt(t1), b1 = fb.positionAt(t1);
    const Vec3 r0 = a0 - b0;
    const Vec3 d = (a1 - b1) - r0;
    const double dd = d.squaredNorm();
    const double bq = r0.dot(d);
    const double cq = r0.squaredNorm() - sep2;
    // The part of the piece that is closer than the separation: dd s² + 2 bq s + cq < 0.
    double s_lo = 1.0, s_hi = 0.0;
    if (dd <= 0.0) {
      if (cq < 0.0) s_lo = 0.0, s_hi = 1.0;
    } else {
      const double disc = bq * bq - dd * cq;
      if (disc > 0.0) {
        const double root = std::sqrt(disc);
        s_lo = std::max(0.0, (-bq - root) / dd);
        s_hi = std::min(1.0, (-bq + root) / dd);
      }
    }
    if (s_lo < s_hi) {
      enter(t0 + s_lo * (t1 - t0), t0 + s_hi * (t1 - t0));
    } else {
      open = false;
    }
    const double s = dd > 0.0 ? std::clamp(-bq / dd, 0.0, 1.0) : 0.0;
    const double t = t0 + s * (t1 - t0);
    note((r0 + s * d).norm(), t, a0 + s * (a1 - a0), b0 + s * (b1 - b0));
    if (s_lo < s_hi && s_hi < 1.0) open = false;  // the conflict ended inside this piece
  }
}

}  // namespace

SeparationReport checkSeparation(const std::vector<Trajectory>& flights, double separation_m,
                                 const std::vector<int>& vehicle) {
  if (!vehicle.empty() && vehicle.size() != flights.size()) {
    throw std::invalid_argument("separation: one vehicle per flight");
  }
  for (std::size_t i = 0; i < flights.size(); ++i) checkShape(flights[i], i);
  SeparationReport report;
  for (std::size_t a = 0; a < flights.size(); ++a) {
    for (std::size_t b = a + 1; b < flights.size(); ++b) {
      if (!vehicle.empty() && vehicle[a] == vehicle[b]) continue;
      const double lo = std::max(flights[a].times_s.front(), flights[b].times_s.front());
      const double hi = std::min(flights[a].times_s.back(), flights[b].times_s.back());
      if (lo > hi) continue;
      ++report.pairs_checked;
      checkPair(flights[a], flights[b], a, b, lo, hi, separation_m, report);
    }
  }
  std::sort(report.conflicts.begin(), report.conflicts.end(),
            [](const SeparationConflict& x, const SeparationConflict& y) { return x.t_start_s < y.t_start_s; });
  return report;
}

}  // namespace gmaponet::core
