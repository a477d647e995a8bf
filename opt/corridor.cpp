#include "opt/corridor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "core/raycast.hpp"

namespace gmaponet::opt {

namespace {

using core::Cell;
using core::Vec3;

// Cell planes computed from metres carry rounding noise; a coordinate within this many cells of a
// plane is on it.
constexpr double kPlaneTol = 1e-9;

int floorTol(double x) { return static_cast<int>(std::floor(x + kPlaneTol)); }
int ceilTol(double x) { return static_cast<int>(std::ceil(x - kPlaneTol)); }

std::string fmt(const Vec3& p) {
  std::ostringstream os;
  os.precision(6);
  os << '(' << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

// Inclusive cell index ranges, clamped to the grid.
struct CellRange {
  std::array<int, 3> lo;
  std::array<int, 3> hi;
  bool empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }
};

class BoxGrower {
 public:
  BoxGrower(const core::World& world, const core::UavParams& uav, const CorridorSettings& s)
      : world_(world), grid_(world.grid()), uav_(uav), s_(s), cs_(grid_.cellSize()), extent_(grid_.extent()),
        planar_(grid_.is2D()), dims_(planar_ ? 2 : 3) {}

  // Cells that the open box (lo − r, hi + r) overlaps (z is the single layer on 2D grids).
  CellRange cellsNear(const Box& b) const {
    CellRange r;
    const int n[3] = {grid_.nx(), grid_.ny(), grid_.nz()};
    for (int k = 0; k < 3; ++k) {
      if (k >= dims_) {
        r.lo[k] = 0;
        r.hi[k] = 0;
        continue;
      }
      r.lo[k] = std::max(0, floorTol((b.lo[k] - s_.safety_radius_m) / cs_));
      r.hi[k] = std::min(n[k] - 1, ceilTol((b.hi[k] + s_.safety_radius_m) / cs_) - 1);
    }
    return r;
  }

  // First occupied cell in the range, if any.
  bool firstOccupied(const CellRange& r, Cell* found) const {
    if (r.empty()) return false;
    for (int z = r.lo[2]; z <= r.hi[2]; ++z)
      for (int y = r.lo[1]; y <= r.hi[1]; ++y)
        for (int x = r.lo[0]; x <= r.hi[0]; ++x) {
          if (grid_.occupied({x, y, z})) {
            if (found) *found = {x, y, z};
            return true;
          }
        }
    return false;
  }

  // The eq 33 band over the terrain columns under the box.
  core::AltitudeBand band(const Box& b) const {
    const int x0 = std::max(0, floorTol(b.lo.x() / cs_));
    const int x1 = std::min(grid_.nx() - 1, floorTol(b.hi.x() / cs_));
    const int y0 = std::max(0, floorTol(b.lo.y() / cs_));
    const int y1 = std::min(grid_.ny() - 1, floorTol(b.hi.y() / cs_));
    core::AltitudeBand out{-1e300, 1e300};
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const core::AltitudeBand here = core::altitudeBand(uav_, world_.terrainHeight(x, y));
        out.min_m = std::max(out.min_m, here.min_m);
        out.max_m = std::min(out.max_m, here.max_m);
      }
    return out;
  }

  bool useBand() const { return s_.altitude_band && !planar_; }

  // Heights of the seed that the band keeps; growing sideways must not lose any of them.
  static std::pair<double, double> kept(const core::AltitudeBand& band, double zl, double zh) {
    return {std::max(zl, band.min_m), std::min(zh, band.max_m)};
  }

  // Grows the box by one cell layer on face (axis k, direction dir); false when blocked.
  bool grow(Box& b, int k, int dir, double seed_zl, double seed_zh) const {
    Box next = b;
    if (dir > 0) {
      const int layer = ceilTol((b.hi[k] + s_.safety_radius_m) / cs_);
      next.hi[k] = std::min(extent_[k], (layer + 1) * cs_ - s_.safety_radius_m);
      if (next.hi[k] <= b.hi[k] + 1e-12) return false;
    } else {
      const int layer = floorTol((b.lo[k] - s_.safety_radius_m) / cs_) - 1;
      next.lo[k] = std::max(0.0, layer * cs_ + s_.safety_radius_m);
      if (next.lo[k] >= b.lo[k] - 1e-12) return false;
    }
    const CellRange before = cellsNear(b);
    CellRange slab = cellsNear(next);
    if (dir > 0) {
      slab.lo[k] = before.hi[k] + 1;
    } else {
      slab.hi[k] = before.lo[k] - 1;
    }
    if (firstOccupied(slab, nullptr)) return false;
    if (useBand() && k < 2) {
      const auto a = kept(band(b), seed_zl, seed_zh);
      const auto c = kept(band(next), seed_zl, seed_zh);
      if (c.first > a.first || c.second < a.second) return false;
    }
    b = next;
    return true;
  }

  // Completes the cell layers the margin already overlaps: free, since it touches no new cell.
  void snap(Box& b) const {
    const CellRange r = cellsNear(b);
    for (int k = 0; k < dims_; ++k) {
      b.hi[k] = std::max(b.hi[k], std::min(extent_[k], (r.hi[k] + 1) * cs_ - s_.safety_radius_m));
      b.lo[k] = std::min(b.lo[k], std::max(0.0, r.lo[k] * cs_ + s_.safety_radius_m));
    }
  }

  // Fallback seed when the segment itself comes within the radius of an obstacle (sampling planners
  // cut corners): the cells of its two ends, inset by the radius, when those cells are all free.
  // The ends may then lie outside the box; the solver starts from them moved inside. Consecutive
  // segments still share a box region: both seeds contain the inset of their common end's cell.
  bool cellSeed(const Vec3& a, const Vec3& c, Box* out, Cell* blocked) const {
    if (2.0 * s_.safety_radius_m >= cs_) return false;
    const Cell ca = grid_.cellAt(a);
    const Cell cc = grid_.cellAt(c);
    const int n[3] = {grid_.nx(), grid_.ny(), grid_.nz()};
    const int ia[3] = {ca.x, ca.y, ca.z};
    const int ic[3] = {cc.x, cc.y, cc.z};
    CellRange r;
    Box b{a.cwiseMin(c), a.cwiseMax(c)};
    for (int k = 0; k < 3; ++k) {
      r.lo[k] = std::clamp(std::min(ia[k], ic[k]), 0, n[k] - 1);
      r.hi[k] = std::clamp(std::max(ia[k], ic[k]), 0, n[k] - 1);
      if (k >= dims_) {
        r.lo[k] = r.hi[k] = 0;
        continue;
      }
      b.lo[k] = r.lo[k] * cs_ + s_.safety_radius_m;
      b.hi[k] = (r.hi[k] + 1) * cs_ - s_.safety_radius_m;
    }
    if (firstOccupied(r, blocked)) return false;
    *out = b;
    return true;
  }

  // True when buildCorridor can seed a box for segment a → c.
  bool hasSeed(const Vec3& a, const Vec3& c) const {
    Box b{a.cwiseMin(c), a.cwiseMax(c)};
    Cell blocked;
    return !firstOccupied(cellsNear(b), &blocked) || cellSeed(a, c, &b, &blocked);
  }

  // Box of segment a → b, or an explanation.
  bool build(const Vec3& a, const Vec3& c, Box* out, std::string* why) const {
    Box b{a.cwiseMin(c), a.cwiseMax(c)};
    for (int k = 0; k < dims_; ++k) {
      if (b.lo[k] < -1e-9 || b.hi[k] > extent_[k] + 1e-9) {
        *why = "leaves the map between " + fmt(a) + " and " + fmt(c);
        return false;
      }
    }
    Cell blocked;
    if (firstOccupied(cellsNear(b), &blocked) && !cellSeed(a, c, &b, &blocked)) {
      std::ostringstream os;
      os << "comes closer than the safety radius (" << s_.safety_radius_m << " m) to occupied cell " << blocked
         << " between " << fmt(a) << " and " << fmt(c) << ", so no free box contains it";
      *why = os.str();
      return false;
    }
    const double seed_zl = b.lo.z();
    const double seed_zh = b.hi.z();
    snap(b);
    std::array<int, 6> grown{};
    bool any = true;
    while (any) {
      any = false;
      for (int face = 0; face < 2 * dims_; ++face) {
        if (grown[face] >= s_.growth_cells) continue;
        if (grow(b, face / 2, face % 2 == 0 ? 1 : -1, seed_zl, seed_zh)) {
          ++grown[face];
          any = true;
        } else {
          grown[face] = s_.growth_cells;  // blocked faces stay blocked: the box only gets bigger
        }
      }
    }
    if (useBand()) {
      const core::AltitudeBand band_here = band(b);
      b.lo.z() = std::max(b.lo.z(), band_here.min_m);
      b.hi.z() = std::min(b.hi.z(), band_here.max_m);
      if (b.lo.z() > b.hi.z()) {
        std::ostringstream os;
        os << "has no height inside both the eq 33 band [" << band_here.min_m << ", " << band_here.max_m
           << "] m and its free box between " << fmt(a) << " and " << fmt(c);
        *why = os.str();
        return false;
      }
    }
    *out = b;
    return true;
  }

 private:
  const core::World& world_;
  const core::VoxelGrid& grid_;
  const core::UavParams& uav_;
  const CorridorSettings& s_;
  double cs_;
  Vec3 extent_;
  bool planar_;
  int dims_;
};

}  // namespace

Corridor buildCorridor(const core::World& world, const core::UavParams& uav, const std::vector<core::Vec3>& path_m,
                       const CorridorSettings& settings) {
  Corridor corridor;
  const BoxGrower grower(world, uav, settings);
  corridor.boxes.reserve(path_m.size());
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    Box box;
    std::string why;
    if (!grower.build(path_m[i], path_m[i + 1], &box, &why)) {
      corridor.failed_segment = i;
      corridor.message = "segment " + std::to_string(i) + " " + why;
      return corridor;
    }
    corridor.boxes.push_back(box);
  }
  corridor.ok = true;
  return corridor;
}

std::vector<core::Vec3> refineForCorridor(const core::World& world, const core::UavParams& uav,
                                          const std::vector<core::Vec3>& path_m, const CorridorSettings& settings,
                                          std::vector<double>* times_s) {
  const BoxGrower grower(world, uav, settings);
  const core::VoxelGrid& grid = world.grid();
  const double cs = grid.cellSize();
  const bool timed = times_s && times_s->size() == path_m.size();
  std::vector<core::Vec3> out;
  std::vector<double> out_t;
  for (std::size_t i = 0; i < path_m.size(); ++i) {
    if (i > 0 && !grower.hasSeed(path_m[i - 1], path_m[i])) {
      const Vec3 a = path_m[i - 1];
      const Vec3 d = path_m[i] - a;
      std::vector<double> mids;
      core::forEachCellOnSegment(grid, a, path_m[i], [&](const Cell& c) {
        // Parameter interval of the segment inside cell c (slab method).
        double t0 = 0.0;
        double t1 = 1.0;
        const double lo[3] = {c.x * cs, c.y * cs, c.z * cs};
        for (int k = 0; k < 3; ++k) {
          if (std::abs(d[k]) < 1e-12) continue;
          double ta = (lo[k] - a[k]) / d[k];
          double tb = (lo[k] + cs - a[k]) / d[k];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        mids.push_back(0.5 * (t0 + t1));
        return true;
      });
      // The first and last cells hold the segment's ends already.
      for (std::size_t k = 1; k + 1 < mids.size(); ++k) {
        out.push_back(a + mids[k] * d);
        if (timed) out_t.push_back((*times_s)[i - 1] + mids[k] * ((*times_s)[i] - (*times_s)[i - 1]));
      }
    }
    out.push_back(path_m[i]);
    if (timed) out_t.push_back((*times_s)[i]);
  }
  if (timed) *times_s = out_t;
  return out;
}

std::vector<core::Vec3> resamplePath(const std::vector<core::Vec3>& path_m, double max_length_m,
                                     const std::vector<double>& times_s, std::vector<double>* times_out) {
  const bool timed = !times_s.empty() && times_s.size() == path_m.size();
  std::vector<core::Vec3> pts;
  std::vector<double> ts;
  for (std::size_t i = 0; i < path_m.size(); ++i) {
    if (!pts.empty() && (path_m[i] - pts.back()).norm() <= 1e-9) {
      if (timed) ts.back() = times_s[i];
      continue;
    }
    pts.push_back(path_m[i]);
    if (timed) ts.push_back(times_s[i]);
  }
  std::vector<core::Vec3> out;
  std::vector<double> out_t;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0) {
      out.push_back(pts[0]);
      if (timed) out_t.push_back(ts[0]);
      continue;
    }
    const core::Vec3 a = pts[i - 1];
    const core::Vec3 d = pts[i] - a;
    const int pieces = std::max(1, static_cast<int>(std::ceil(d.norm() / max_length_m - 1e-9)));
    for (int k = 1; k <= pieces; ++k) {
      const double s = static_cast<double>(k) / pieces;
      out.push_back(k == pieces ? pts[i] : core::Vec3(a + s * d));
      if (timed) out_t.push_back(ts[i - 1] + s * (ts[i] - ts[i - 1]));
    }
  }
  if (times_out) *times_out = timed ? out_t : std::vector<double>{};
  return out;
}

}  // namespace gmaponet::opt
