/// @file NlpBuilder (opt/trajectory_nlp_detail.hpp): the families of terms of the trajectory NLP —
/// eq 32's objective and the smoothness terms, the eq 36 flight-time row, the arrival-time links,
/// the turn and acceleration rows, the moving-obstacle clearance rows and the length caps — each
/// term wired into the Jacobian and Hessian structure as it is added.

#include <algorithm>

#include "opt/trajectory_nlp_detail.hpp"

namespace gmaponet::opt {

using core::Vec3;
using detail::BlockIndex;
using detail::kInf;
using detail::TermBlock;
using detail::TermSlots;

NlpBuilder::NlpBuilder(TrajectoryNlp& nlp) : nlp_(nlp) {
  jac_index_.reserve(static_cast<std::size_t>(nlp.variableCount()) * 8);
  hess_index_.reserve(static_cast<std::size_t>(nlp.variableCount()) * 16);
}

int NlpBuilder::newRow(double lo, double hi) {
  nlp_.g_lo_.push_back(lo);
  nlp_.g_hi_.push_back(hi);
  nlp_.terms_->row_first.emplace_back(-1, -1);
  return static_cast<int>(nlp_.g_lo_.size()) - 1;
}

TermVariables NlpBuilder::segmentPoints(int i) const {
  TermVariables v;
  v.points = 2;
  v.point = {i, i + 1, 0, 0};
  return v;
}

terms::SegmentTime NlpBuilder::segmentTime(int i, double weight, double eps2) const {
  terms::SegmentTime t;
  t.vars = segmentPoints(i);
  t.vars.scalars = 1;
  t.vars.scalar[0] = nlp_.layout_.speedIndex(i);
  t.weight = weight;
  t.eps2 = eps2;
  t.segment = i;
  return t;
}

template <class Term>
void NlpBuilder::addObjective(const Term& t) {
  auto& block = std::get<TermBlock<Term>>(nlp_.terms_->objective);
  block.slots.push_back(wire<Term>(t.vars, -1));
  block.terms.push_back(t);
}

template <class Term>
void NlpBuilder::addRow(int row, const Term& t) {
  auto& block = std::get<TermBlock<Term>>(nlp_.terms_->rows);
  auto& first = nlp_.terms_->row_first[static_cast<std::size_t>(row)];
  if (first.first < 0) {
    first = {BlockIndex<TermBlock<Term>, decltype(TrajectoryNlp::Terms::rows)>::value,
             static_cast<int>(block.terms.size())};
  }
  block.slots.push_back(wire<Term>(t.vars, row));
  block.terms.push_back(t);
}

template <class Term>
TermSlots NlpBuilder::wire(const TermVariables& v, int row) {
  const VariableLayout& L = nlp_.layout_;
  TermSlots s;
  s.row = row;
  const int nloc = v.localCount();
  for (int j = 0; j < v.points; ++j)
    for (int k = 0; k < 3; ++k) {
      s.gidx[static_cast<std::size_t>(3 * j + k)] = L.positionIndex(v.point[static_cast<std::size_t>(j)], k);
    }
  for (int j = 0; j < v.scalars; ++j)
    s.gidx[static_cast<std::size_t>(3 * v.points + j)] = v.scalar[static_cast<std::size_t>(j)];
  s.jac_pos.fill(-1);
  const long long stride = nlp_.variableCount() + 1;
  if (row >= 0) {
    for (int a = 0; a < nloc; ++a) {
      const int g = s.gidx[static_cast<std::size_t>(a)];
      if (g < 0) continue;
      const long long key = static_cast<long long>(row) * stride + g;
      auto it = jac_index_.find(key);
      if (it == jac_index_.end()) {
        it = jac_index_.emplace(key, static_cast<int>(nlp_.jac_rows_.size())).first;
        nlp_.jac_rows_.push_back(row);
        nlp_.jac_cols_.push_back(g);
      }
      s.jac_pos[static_cast<std::size_t>(a)] = it->second;
    }
  }
  s.hess_pos.clear();
  for (int a = 0; a < nloc; ++a) {
    for (int b = 0; b <= a; ++b) {
      const int ga = s.gidx[static_cast<std::size_t>(a)];
      const int gb = s.gidx[static_cast<std::size_t>(b)];
      if (ga < 0 || gb < 0 || !Term::hessianEntry(v.points, a, b)) continue;
      const long long key = static_cast<long long>(std::max(ga, gb)) * stride + std::min(ga, gb);
      auto it = hess_index_.find(key);
      if (it == hess_index_.end()) {
        it = hess_index_.emplace(key, static_cast<int>(nlp_.hess_rows_.size())).first;
        nlp_.hess_rows_.push_back(std::max(ga, gb));
        nlp_.hess_cols_.push_back(std::min(ga, gb));
      }
      s.hess_pos.emplace_back(a * nloc + b, it->second);
    }
  }
  return s;
}

// ---- the families, in the order buildTrajectoryNlp adds them ----

void NlpBuilder::addEq32(double energy_per_m, double eps2) {
  const int n = nlp_.layout_.segments();
  for (int i = 0; i < n; ++i) addObjective(segmentTime(i, 1.0, eps2));
  if (energy_per_m <= 0.0) return;
  for (int i = 0; i < n; ++i) {
    terms::Energy e;
    e.vars = segmentPoints(i);
    e.per_metre = energy_per_m;
    e.eps2 = eps2;
    addObjective(e);
  }
}

void NlpBuilder::addSmoothness(double weight, const std::array<double, 4>& stencil, int points) {
  if (weight <= 0.0) return;
  const int n = nlp_.layout_.segments();
  for (int i = 1; i + points - 2 <= n; ++i) {
    terms::Smoothness t;
    t.vars.points = points;
    for (int j = 0; j < points; ++j) t.vars.point[static_cast<std::size_t>(j)] = i - 1 + j;
    t.stencil = stencil;
    t.weight = weight;
    addObjective(t);
  }
}

void NlpBuilder::addFlightTimeRow(double t_max, double eps2) {
  const int row = newRow(-kInf, t_max);
  for (int i = 0; i < nlp_.layout_.segments(); ++i) addRow(row, segmentTime(i, 1.0, eps2));
}

void NlpBuilder::addTimeLinks(double eps2) {
  const VariableLayout& L = nlp_.layout_;
  const auto& timed = L.timedPoints();
  for (std::size_t k = 0; k < timed.size(); ++k) {
    const int q = timed[k];
    const int p = k == 0 ? 0 : timed[k - 1];
    terms::TimeLink t;
    t.vars.scalars = 2;
    t.vars.scalar = {L.timeIndex(p), L.timeIndex(q), 0};
    t.point = q;
    const int row = newRow(0.0, 0.0);
    addRow(row, t);
    for (int j = p; j < q; ++j) addRow(row, segmentTime(j, -1.0, eps2));
  }
}

void NlpBuilder::addTurnRows(double cos_max, double h, double eps2) {
  for (int i = 1; i < nlp_.layout_.segments(); ++i) {
    terms::Turn t;
    t.vars.points = 3;
    t.vars.point = {i - 1, i, i + 1, 0};
    t.cos_max = cos_max;
    t.h = h;
    t.eps2 = eps2;
    t.waypoint = i;
    addRow(newRow(0.0, kInf), t);
  }
}

void NlpBuilder::addAccelRows(double a_max, double eps2) {
  const VariableLayout& L = nlp_.layout_;
  for (int i = 0; i + 1 < L.segments(); ++i) {
    terms::Accel t;
    t.vars.points = 3;
    t.vars.point = {i, i + 1, i + 2, 0};
    t.vars.scalars = 2;
    t.vars.scalar = {L.speedIndex(i), L.speedIndex(i + 1), 0};
    t.eps2 = eps2;
    t.waypoint = i + 1;
    addRow(newRow(-a_max, a_max), t);
  }
}

void NlpBuilder::addMoverRows(int mover, int segment, int pieces, const Vec3& axes, bool close_end) {
  const VariableLayout& L = nlp_.layout_;
  for (int j = 0; j <= pieces; ++j) {
    if (j == pieces && !close_end) continue;  // the next segment's first sample is this point
    if (j == 0 && segment == 0) continue;     // the start at t_0 is fixed: nothing to constrain
    terms::MoverClearance t;
    t.vars = segmentPoints(segment);
    t.vars.scalars = 2;
    t.vars.scalar = {L.timeIndex(segment), L.timeIndex(segment + 1), 0};
    t.mover = &nlp_.movers_[static_cast<std::size_t>(mover)];
    t.mover_index = mover;
    t.s = static_cast<double>(j) / pieces;
    t.axes = axes;
    t.segment = segment;
    addRow(newRow(0.0, kInf), t);
    ++nlp_.mover_rows_;
  }
}

void NlpBuilder::addLengthCap(int segment, double cap2, double h) {
  terms::LengthCap t;
  t.vars = segmentPoints(segment);
  t.cap2 = cap2;
  t.h = h;
  t.segment = segment;
  addRow(newRow(-kInf, 0.0), t);
}

}  // namespace gmaponet::opt
