#include "opt/trajectory_nlp.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "core/objective.hpp"
#include "opt/mover_motion.hpp"
#include "opt/terms/accel.hpp"
#include "opt/terms/energy.hpp"
#include "opt/terms/length_cap.hpp"
#include "opt/terms/mover_clearance.hpp"
#include "opt/terms/segment_time.hpp"
#include "opt/terms/smoothness.hpp"
#include "opt/terms/time_link.hpp"
#include "opt/terms/turn.hpp"
#include "opt/warm_start.hpp"

namespace gmaponet::opt {

using core::Vec3;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(const Vec3& p) {
  std::ostringstream os;
  os.precision(6);
  os << '(' << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

// Where one term's local derivatives go in the global vectors (filled when the term is added).
struct TermSlots {
  int row = -1;                               // constraint row, −1 for objective terms
  std::array<int, kMaxTermLocals> gidx{};     // global variable per local (−1: fixed)
  std::array<int, kMaxTermLocals> jac_pos{};  // Jacobian nonzero per local (−1: none)
  // Hessian nonzeros the term touches: (a · nloc + b, nonzero) for its structural pairs a ≥ b, in
  // the order a, then b (so that the sums are formed in the same order as a full nloc × nloc scan).
  std::vector<std::pair<int, int>> hess_pos;
};

// The terms of one family and their slots.
template <class Term>
struct TermBlock {
  std::vector<Term> terms;
  std::vector<TermSlots> slots;
};

// Position of a block type in a tuple of blocks.
template <class T, class Tuple>
struct BlockIndex;
template <class T, class... Rest>
struct BlockIndex<T, std::tuple<T, Rest...>> : std::integral_constant<int, 0> {};
template <class T, class U, class... Rest>
struct BlockIndex<T, std::tuple<U, Rest...>>
    : std::integral_constant<int, 1 + BlockIndex<T, std::tuple<Rest...>>::value> {};

template <class Tuple, class F>
void forEachBlock(Tuple& blocks, F&& f) {
  std::apply([&](auto&... b) { (f(b), ...); }, blocks);
}

}  // namespace

// The objective is Σ of the objective blocks, row r of g is Σ of the row blocks' terms with row r.
struct TrajectoryNlp::Terms {
  std::tuple<TermBlock<terms::SegmentTime>, TermBlock<terms::Energy>, TermBlock<terms::Smoothness>> objective;
  std::tuple<TermBlock<terms::SegmentTime>, TermBlock<terms::TimeLink>, TermBlock<terms::Turn>, TermBlock<terms::Accel>,
             TermBlock<terms::MoverClearance>, TermBlock<terms::LengthCap>>
      rows;
  std::vector<std::pair<int, int>> row_first;  // per row: (block in `rows`, term) of its first term, for messages
};

TrajectoryNlp::TrajectoryNlp() : terms_(std::make_unique<Terms>()) {}
TrajectoryNlp::~TrajectoryNlp() = default;
TrajectoryNlp::TrajectoryNlp(TrajectoryNlp&&) noexcept = default;
TrajectoryNlp& TrajectoryNlp::operator=(TrajectoryNlp&&) noexcept = default;

namespace {

// Values of a term's local variables at x.
struct Gather {
  const VariableLayout& layout;
  const Vec3& first;
  const Vec3& last;
  double fixed_z;
  double t0;

  TermInput operator()(const TermVariables& v, const double* x) const {
    TermInput in;
    for (int j = 0; j < v.points; ++j) {
      const int idx = v.point[static_cast<std::size_t>(j)];
      Vec3 q;
      if (idx == 0) {
        q = first;
      } else if (idx == layout.segments()) {
        q = last;
      } else {
        q = Vec3(0.0, 0.0, fixed_z);
        for (int k = 0; k < layout.dims(); ++k) q[k] = x[layout.positionIndex(idx, k)];
      }
      in.p[static_cast<std::size_t>(j)] = q;
    }
    for (int j = 0; j < v.scalars; ++j) {
      const int g = v.scalar[static_cast<std::size_t>(j)];
      in.s[static_cast<std::size_t>(j)] = g >= 0 ? x[g] : t0;
    }
    return in;
  }
};

template <class Term>
double blockValue(const TermBlock<Term>& b, const Gather& gather, const double* x) {
  double f = 0.0;
  for (const Term& t : b.terms) f += t.evaluate(gather(t.vars, x), nullptr, nullptr);
  return f;
}

template <class Term>
void blockRowValues(const TermBlock<Term>& b, const Gather& gather, const double* x, double* g) {
  for (std::size_t k = 0; k < b.terms.size(); ++k) {
    g[b.slots[k].row] += b.terms[k].evaluate(gather(b.terms[k].vars, x), nullptr, nullptr);
  }
}

template <class Term>
void blockGradient(const TermBlock<Term>& b, const Gather& gather, const double* x, double* grad) {
  std::array<double, kMaxTermLocals> g{};
  for (std::size_t k = 0; k < b.terms.size(); ++k) {
    const Term& t = b.terms[k];
    const int nloc = t.vars.localCount();
    std::fill(g.begin(), g.begin() + nloc, 0.0);
    t.evaluate(gather(t.vars, x), g.data(), nullptr);
    for (int a = 0; a < nloc; ++a) {
      const int gi = b.slots[k].gidx[static_cast<std::size_t>(a)];
      if (gi >= 0) grad[gi] += g[static_cast<std::size_t>(a)];
    }
  }
}

template <class Term>
void blockJacobian(const TermBlock<Term>& b, const Gather& gather, const double* x, double* values) {
  std::array<double, kMaxTermLocals> g{};
  for (std::size_t k = 0; k < b.terms.size(); ++k) {
    const Term& t = b.terms[k];
    const int nloc = t.vars.localCount();
    std::fill(g.begin(), g.begin() + nloc, 0.0);
    t.evaluate(gather(t.vars, x), g.data(), nullptr);
    for (int a = 0; a < nloc; ++a) {
      const int pos = b.slots[k].jac_pos[static_cast<std::size_t>(a)];
      if (pos >= 0) values[pos] += g[static_cast<std::size_t>(a)];
    }
  }
}

// factor(slots) is obj_factor for the objective, lambda[row] for rows.
template <class Term, class Factor>
void blockHessian(const TermBlock<Term>& b, const Gather& gather, const double* x, const Factor& factor,
                  double* values) {
  std::array<double, kMaxTermLocals * kMaxTermLocals> h{};
  for (std::size_t k = 0; k < b.terms.size(); ++k) {
    const double f = factor(b.slots[k]);
    if (f == 0.0) continue;
    const Term& t = b.terms[k];
    const int nloc = t.vars.localCount();
    std::fill(h.begin(), h.begin() + nloc * nloc, 0.0);
    t.evaluate(gather(t.vars, x), nullptr, h.data());
    for (const auto& [local, pos] : b.slots[k].hess_pos) values[pos] += f * h[static_cast<std::size_t>(local)];
  }
}

}  // namespace

double TrajectoryNlp::objective(const double* x) const {
  const Gather gather{layout_, first_, last_, fixed_z_, t0_};
  double f = 0.0;
  forEachBlock(terms_->objective, [&](const auto& b) { f += blockValue(b, gather, x); });
  return f;
}

void TrajectoryNlp::objectiveGradient(const double* x, double* grad) const {
  std::fill(grad, grad + variableCount(), 0.0);
  const Gather gather{layout_, first_, last_, fixed_z_, t0_};
  forEachBlock(terms_->objective, [&](const auto& b) { blockGradient(b, gather, x, grad); });
}

void TrajectoryNlp::constraintValues(const double* x, double* g) const {
  std::fill(g, g + constraintCount(), 0.0);
  const Gather gather{layout_, first_, last_, fixed_z_, t0_};
  forEachBlock(terms_->rows, [&](const auto& b) { blockRowValues(b, gather, x, g); });
}

void TrajectoryNlp::jacobianValues(const double* x, double* values) const {
  std::fill(values, values + jacobianNonzeros(), 0.0);
  const Gather gather{layout_, first_, last_, fixed_z_, t0_};
  forEachBlock(terms_->rows, [&](const auto& b) { blockJacobian(b, gather, x, values); });
}

void TrajectoryNlp::hessianValues(const double* x, double obj_factor, const double* lambda, double* values) const {
  std::fill(values, values + hessianNonzeros(), 0.0);
  const Gather gather{layout_, first_, last_, fixed_z_, t0_};
  const auto objective = [&](const TermSlots&) { return obj_factor; };
  const auto row = [&](const TermSlots& s) { return lambda[s.row]; };
  forEachBlock(terms_->objective, [&](const auto& b) { blockHessian(b, gather, x, objective, values); });
  forEachBlock(terms_->rows, [&](const auto& b) { blockHessian(b, gather, x, row, values); });
}

double TrajectoryNlp::smoothness(const double* x) const {
  const Gather gather{layout_, first_, last_, fixed_z_, t0_};
  return blockValue(std::get<TermBlock<terms::Smoothness>>(terms_->objective), gather, x);
}

double TrajectoryNlp::maxViolation(const double* x, std::string* where) const {
  double worst = 0.0;
  for (int i = 0; i < variableCount(); ++i) {
    const double v = std::max(x_lo_[static_cast<std::size_t>(i)] - x[i], x[i] - x_hi_[static_cast<std::size_t>(i)]);
    if (v > worst) {
      worst = v;
      if (where) *where = "bound of variable " + std::to_string(i);
    }
  }
  std::vector<double> g(static_cast<std::size_t>(constraintCount()));
  constraintValues(x, g.data());
  for (std::size_t r = 0; r < g.size(); ++r) {
    const double v = std::max(g_lo_[r] - g[r], g[r] - g_hi_[r]);
    if (v > worst) {
      worst = v;
      if (where) *where = describeRow(static_cast<int>(r));
    }
  }
  return worst;
}

core::Trajectory TrajectoryNlp::trajectory(const double* x) const {
  const int segments = layout_.segments();
  core::Trajectory t;
  t.load_kg = load_kg_;
  t.positions_m.reserve(static_cast<std::size_t>(segments) + 1);
  t.positions_m.push_back(first_);
  for (int i = 1; i < segments; ++i) {
    Vec3 q(0.0, 0.0, fixed_z_);
    for (int k = 0; k < layout_.dims(); ++k) q[k] = x[layout_.positionIndex(i, k)];
    t.positions_m.push_back(q);
  }
  t.positions_m.push_back(last_);
  for (int i = 0; i < segments; ++i) t.speeds_mps.push_back(x[layout_.speedIndex(i)]);
  t.times_s = {t0_};
  t.retime();
  return t;
}

std::string TrajectoryNlp::describeRow(int row) const {
  if (row < 0 || row >= constraintCount()) return "row " + std::to_string(row);
  const auto [block, term] = terms_->row_first[static_cast<std::size_t>(row)];
  std::ostringstream os;
  int index = 0;
  forEachBlock(terms_->rows, [&](const auto& b) {
    if (index++ == block) b.terms[static_cast<std::size_t>(term)].describe(os);
  });
  return os.str();
}

ProblemSize TrajectoryNlp::size() const {
  ProblemSize s;
  s.waypoints = static_cast<std::size_t>(layout_.segments()) + 1;
  s.variables = static_cast<std::size_t>(variableCount());
  s.constraints = static_cast<std::size_t>(constraintCount());
  s.jacobian_nonzeros = jacobianNonzeros();
  s.hessian_nonzeros = hessianNonzeros();
  s.mover_constraints = mover_rows_;
  return s;
}

// Adds terms family by family and wires each into the sparsity structure as it is added, so that
// the nonzero order is the order of the add… calls (friend of TrajectoryNlp).
class NlpBuilder {
 public:
  explicit NlpBuilder(TrajectoryNlp& nlp) : nlp_(nlp) {
    jac_index_.reserve(static_cast<std::size_t>(nlp.variableCount()) * 8);
    hess_index_.reserve(static_cast<std::size_t>(nlp.variableCount()) * 16);
  }

  /// A new constraint row lo ≤ g ≤ hi.
  int newRow(double lo, double hi) {
    nlp_.g_lo_.push_back(lo);
    nlp_.g_hi_.push_back(hi);
    nlp_.terms_->row_first.emplace_back(-1, -1);
    return static_cast<int>(nlp_.g_lo_.size()) - 1;
  }

  /// Eq 32's time term Σ l_i / v_i and, with a load, its energy term ρ · load · Σ l_i.
  void addEq32(double energy_per_m, double eps2) {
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

  /// w |Σ_j c_j p_{i−1+j}|² for every window of the stencil's length that fits the path.
  void addSmoothness(double weight, const std::array<double, 4>& stencil, int points) {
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

  /// Eq 36: Σ l_i / v_i ≤ T_max.
  void addFlightTimeRow(double t_max, double eps2) {
    const int row = newRow(-kInf, t_max);
    for (int i = 0; i < nlp_.layout_.segments(); ++i) addRow(row, segmentTime(i, 1.0, eps2));
  }

  /// t_q − t_p − Σ_{p ≤ j < q} l_j / v_j = 0 between consecutive timed points p < q (p = 0: t_0).
  void addTimeLinks(double eps2) {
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

  /// Turn rows at every interior waypoint.
  void addTurnRows(double cos_max, double h, double eps2) {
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

  /// Acceleration rows between consecutive segments.
  void addAccelRows(double a_max, double eps2) {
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

  /// Clearance rows of `mover` at pieces + 1 samples of `segment` (the last only where the next
  /// segment has no rows for it, the first not at the fixed start).
  void addMoverRows(int mover, int segment, int pieces, const Vec3& axes, bool close_end) {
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

  /// |d_i|² ≤ l_cap² on a segment with clearance rows.
  void addLengthCap(int segment, double cap2, double h) {
    terms::LengthCap t;
    t.vars = segmentPoints(segment);
    t.cap2 = cap2;
    t.h = h;
    t.segment = segment;
    addRow(newRow(-kInf, 0.0), t);
  }

 private:
  TermVariables segmentPoints(int i) const {
    TermVariables v;
    v.points = 2;
    v.point = {i, i + 1, 0, 0};
    return v;
  }

  terms::SegmentTime segmentTime(int i, double weight, double eps2) const {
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
  void addObjective(const Term& t) {
    auto& block = std::get<TermBlock<Term>>(nlp_.terms_->objective);
    block.slots.push_back(wire<Term>(t.vars, -1));
    block.terms.push_back(t);
  }

  template <class Term>
  void addRow(int row, const Term& t) {
    auto& block = std::get<TermBlock<Term>>(nlp_.terms_->rows);
    auto& first = nlp_.terms_->row_first[static_cast<std::size_t>(row)];
    if (first.first < 0) {
      first = {BlockIndex<TermBlock<Term>, decltype(TrajectoryNlp::Terms::rows)>::value,
               static_cast<int>(block.terms.size())};
    }
    block.slots.push_back(wire<Term>(t.vars, row));
    block.terms.push_back(t);
  }

  // Global indices of the locals, and the Jacobian / Hessian nonzeros they touch (new ones appended).
  template <class Term>
  TermSlots wire(const TermVariables& v, int row) {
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

  TrajectoryNlp& nlp_;
  std::unordered_map<long long, int> jac_index_;
  std::unordered_map<long long, int> hess_index_;
};

namespace {

// Gap between two axis-aligned boxes (0 when they overlap), metres.
double boxGap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  const Vec3 d = (blo - ahi).cwiseMax(alo - bhi).cwiseMax(0.0);
  return d.norm();
}

// The legs of a mover's path (closed for loops); a parked mover is one point.
std::vector<std::pair<Vec3, Vec3>> moverLegs(const core::MovingObstacle& m) {
  std::vector<std::pair<Vec3, Vec3>> legs;
  const auto& w = m.waypoints_m;
  if (w.size() == 1 || m.speed_mps <= 0.0) {
    legs.emplace_back(w.front(), w.front());
    return legs;
  }
  for (std::size_t i = 0; i + 1 < w.size(); ++i) legs.emplace_back(w[i], w[i + 1]);
  if (m.mode == core::MotionMode::Loop) legs.emplace_back(w.back(), w.front());
  return legs;
}

// Box around everywhere the obstacle's centre goes during [ta, tb].
Box moverSweptBox(const core::MovingObstacle& m, const std::vector<std::pair<Vec3, Vec3>>& legs, double ta, double tb) {
  Box all{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
  for (const auto& [p0, p1] : legs) {
    all.lo = all.lo.cwiseMin(p0.cwiseMin(p1));
    all.hi = all.hi.cwiseMax(p0.cwiseMax(p1));
  }
  const double cycle_s = m.speed_mps > 0.0 ? m.cycleLength() / m.speed_mps : 0.0;
  if (cycle_s <= 0.0 || tb - ta >= cycle_s) return all;
  // Positions every dt, each standing for the stretch of dt · speed around it.
  const int n = std::clamp(static_cast<int>(std::ceil((tb - ta) / 0.5)), 1, 400);
  const double dt = (tb - ta) / n;
  Box b{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
  for (int k = 0; k <= n; ++k) {
    const Vec3 c = m.positionAt(ta + k * dt);
    b.lo = b.lo.cwiseMin(c);
    b.hi = b.hi.cwiseMax(c);
  }
  const Vec3 grow = Vec3::Constant(0.5 * dt * m.speed_mps);
  return {b.lo - grow, b.hi + grow};
}

// Mover samples of one segment: how many pieces and the half axes of the excluded box.
struct MoverPlan {
  int pieces = 0;  // 0: the obstacle never comes near this segment
  Vec3 axes = Vec3::Ones();
};

}  // namespace

NlpBuild buildTrajectoryNlp(const core::World& world, const core::UavParams& uav, const SmoothQuery& query,
                            const SmootherSettings& settings, const NlpRound& round) {
  settings.validate();
  uav.validate();
  NlpBuild out;
  const auto fail = [&](SmoothStatus status, const std::string& message) {
    out.status = status;
    out.message = message;
    return std::move(out);
  };
  if (!(query.load_kg >= 0.0) || !std::isfinite(query.load_kg)) {
    return fail(SmoothStatus::InvalidInput, "load_kg must be a finite number >= 0");
  }
  if (!std::isfinite(query.start_time_s)) return fail(SmoothStatus::InvalidInput, "start_time_s must be finite");
  if (!query.coarse_times_s.empty() && query.coarse_times_s.size() != query.coarse_path_m.size()) {
    return fail(SmoothStatus::InvalidInput, "coarse_times_s must be empty or hold one time per coarse point");
  }
  for (const Vec3& p : query.coarse_path_m) {
    if (!p.allFinite()) return fail(SmoothStatus::InvalidInput, "the coarse path has a non-finite point");
  }
  for (double t : query.coarse_times_s) {
    if (!std::isfinite(t)) return fail(SmoothStatus::InvalidInput, "the coarse path has a non-finite time");
  }

  // Eqs 34 and 35 as bounds on every segment speed.
  const double v_top = core::maxFeasibleSpeed(uav, query.load_kg);
  if (v_top < uav.min_speed_mps) {
    std::ostringstream os;
    os << "no speed satisfies eqs 34 and 35 with a load of " << query.load_kg << " kg: the thrust allows at most "
       << core::thrustSpeedLimit(uav, query.load_kg) << " m/s, v_min is " << uav.min_speed_mps << " m/s";
    return fail(SmoothStatus::Infeasible, os.str());
  }
  const double margin = settings.limit_margin;
  const double v_lo = uav.min_speed_mps * (1.0 + margin);
  const double v_hi = std::max(v_lo, v_top * (1.0 - margin));

  const double cs = world.cellSize();
  std::vector<double> warm_times;
  CorridorSettings cset;
  cset.safety_radius_m = uav.safety_radius_m;
  cset.growth_cells = settings.corridor_growth_cells;
  cset.altitude_band = true;
  const std::vector<Vec3> pts = refineForCorridor(
      world, uav, resamplePath(query.coarse_path_m, settings.max_segment_cells * cs, query.coarse_times_s, &warm_times),
      cset, &warm_times);
  if (pts.size() < 2) return fail(SmoothStatus::InvalidInput, "the coarse path needs at least two distinct points");
  const int n_seg = static_cast<int>(pts.size()) - 1;
  const bool planar = world.grid().is2D();
  const auto seg_len = [&](int i) {
    return (pts[static_cast<std::size_t>(i + 1)] - pts[static_cast<std::size_t>(i)]).norm();
  };

  const Corridor corridor = buildCorridor(world, uav, pts, cset);
  if (!corridor.ok) return fail(SmoothStatus::NoCorridor, corridor.message);
  if (!corridor.boxes.front().contains(pts.front(), 1e-9)) {
    return fail(SmoothStatus::NoCorridor, "the start " + fmt(pts.front()) +
                                              " lies outside its free box (closer than the safety radius to an "
                                              "obstacle, or outside the eq 33 altitude band)");
  }
  if (!corridor.boxes.back().contains(pts.back(), 1e-9)) {
    return fail(SmoothStatus::NoCorridor, "the goal " + fmt(pts.back()) +
                                              " lies outside its free box (closer than the safety radius to an "
                                              "obstacle, or outside the eq 33 altitude band)");
  }

  // Warm start: the planner's timing (shifted to start at start_time_s) or cruise speed.
  const double t_max = uav.max_flight_time_s * (1.0 - margin);
  std::vector<double> times(pts.size());
  std::vector<double> speeds(static_cast<std::size_t>(n_seg));
  const double cruise = std::clamp(uav.cruise_speed_mps, v_lo, v_hi);
  times[0] = query.start_time_s;
  for (int i = 0; i < n_seg; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (!warm_times.empty()) {
      const double dt = warm_times[u + 1] - warm_times[u];
      speeds[u] = dt > 0.0 ? std::clamp(seg_len(i) / dt, v_lo, v_hi) : v_hi;
      times[u + 1] = query.start_time_s + warm_times[u + 1] - warm_times.front();
    } else {
      speeds[u] = cruise;
      times[u + 1] = times[u] + seg_len(i) / cruise;
    }
  }
  out.initial.positions_m = pts;
  out.initial.speeds_mps = speeds;
  out.initial.load_kg = query.load_kg;
  out.initial.times_s = {query.start_time_s};
  out.initial.retime();
  // A later round starts from the previous result (same waypoints, so the same corridor).
  std::vector<Vec3> warm_points = pts;
  if (round.warm && round.warm->positions_m.size() == pts.size()) {
    warm_points = round.warm->positions_m;
    speeds = round.warm->speeds_mps;
    times = round.warm->times_s;
  }

  // Which segments each moving obstacle can reach: only those get rows (and then times are variables).
  const double pad_target = settings.mover_pad_m > 0.0 ? settings.mover_pad_m : std::max(uav.safety_radius_m, 0.1 * cs);
  const double shape = std::pow(3.0, 0.25);  // ‖u‖₄ = 3^¼ reaches out to 3^¼ a_k along an axis
  const std::vector<core::MovingObstacle>& movers = world.movers();
  std::vector<std::vector<MoverPlan>> mover_plans(movers.size(),
                                                  std::vector<MoverPlan>(static_cast<std::size_t>(n_seg)));
  out.mover_rows.assign(movers.size(), std::vector<char>(static_cast<std::size_t>(n_seg), 0));
  bool timed = false;
  const double f = settings.mover_window_fraction;
  const double slack = settings.mover_window_slack_s;
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const auto legs = moverLegs(movers[m]);
    const double rel = 1.0 + movers[m].speed_mps / v_lo;  // relative motion per metre flown, at worst
    for (int i = 0; i < n_seg; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double cap = 1.5 * seg_len(i);
      const int pieces = std::clamp(static_cast<int>(std::ceil(cap * rel / (2.0 * pad_target))), 1, 64);
      const double pad = cap * rel / (2.0 * pieces);
      const Vec3 a = movers[m].half_extent_m + Vec3::Constant(uav.safety_radius_m + pad);
      const Vec3 reach = shape * a;
      const Box& box = corridor.boxes[u];
      const bool forced = m < round.forced.size() && u < round.forced[m].size() && round.forced[m][u];
      bool near = forced;
      if (!near && settings.mover_rows_upfront) {
        const double ta = query.start_time_s + (1.0 - f) * (times[u] - query.start_time_s) - slack;
        const double tb = query.start_time_s + (1.0 + f) * (times[u + 1] - query.start_time_s) + slack;
        const Box swept = moverSweptBox(movers[m], legs, ta, tb);
        near = boxGap(box.lo, box.hi, swept.lo - reach, swept.hi + reach) <= 0.0;
      }
      if (!near) continue;
      mover_plans[m][u] = {pieces, a};
      out.mover_rows[m][u] = 1;
      timed = true;
    }
  }

  auto nlp = std::unique_ptr<TrajectoryNlp>(new TrajectoryNlp());
  TrajectoryNlp& P = *nlp;
  P.first_ = pts.front();
  P.last_ = pts.back();
  P.fixed_z_ = pts.front().z();
  P.t0_ = query.start_time_s;
  P.load_kg_ = query.load_kg;
  P.movers_ = movers;
  const double eps2 = (1e-6 * cs) * (1e-6 * cs);
  double total = 0.0;
  for (int i = 0; i < n_seg; ++i) total += seg_len(i);
  const double h = total / n_seg;  // scaling length of the turn and length-cap rows

  // Arrival times are variables only at the ends of segments with moving-obstacle rows.
  std::vector<char> timed_point(pts.size(), 0);
  for (int i = 0; i < n_seg; ++i) {
    for (std::size_t m = 0; m < movers.size(); ++m) {
      if (mover_plans[m][static_cast<std::size_t>(i)].pieces == 0) continue;
      timed_point[static_cast<std::size_t>(i)] = 1;
      timed_point[static_cast<std::size_t>(i + 1)] = 1;
    }
  }
  P.layout_ = VariableLayout(planar ? 2 : 3, n_seg, timed_point);
  const VariableLayout& L = P.layout_;

  // Variables and their bounds.
  const int n_var = L.variableCount();
  P.x_lo_.assign(static_cast<std::size_t>(n_var), -kInf);
  P.x_hi_.assign(static_cast<std::size_t>(n_var), kInf);
  P.x0_.assign(static_cast<std::size_t>(n_var), 0.0);
  for (int i = 1; i < n_seg; ++i) {
    const Box box =
        corridor.boxes[static_cast<std::size_t>(i - 1)].intersect(corridor.boxes[static_cast<std::size_t>(i)]);
    for (int k = 0; k < L.dims(); ++k) {
      const auto idx = static_cast<std::size_t>(L.positionIndex(i, k));
      P.x_lo_[idx] = box.lo[k];
      P.x_hi_[idx] = std::max(box.lo[k], box.hi[k]);
      P.x0_[idx] = warm_points[static_cast<std::size_t>(i)][k];
    }
  }
  for (int i = 0; i < n_seg; ++i) {
    const auto idx = static_cast<std::size_t>(L.speedIndex(i));
    P.x_lo_[idx] = v_lo;
    P.x_hi_[idx] = v_hi;
    // Without moving obstacles nothing rewards flying slower than the bounds allow, so the solver
    // starts from the fastest feasible speed (fewer iterations); with them the planner's timing
    // matters and is kept.
    P.x0_[idx] = timed || round.warm ? speeds[static_cast<std::size_t>(i)] : v_hi;
  }
  for (int q : L.timedPoints()) {
    const auto idx = static_cast<std::size_t>(L.timeIndex(q));
    P.x_lo_[idx] = query.start_time_s;
    P.x_hi_[idx] = query.start_time_s + t_max;
    // Consistent with the warm speeds: the arrival-time rows hold at the start.
    double t = query.start_time_s;
    for (int j = 0; j < q; ++j) t += seg_len(j) / P.x0_[static_cast<std::size_t>(L.speedIndex(j))];
    P.x0_[idx] = t;
  }
  for (std::size_t i = 0; i < P.x0_.size(); ++i) P.x0_[i] = std::clamp(P.x0_[i], P.x_lo_[i], P.x_hi_[i]);

  // Terms, family by family; the order of these calls is the order of the nonzeros.
  NlpBuilder b(P);
  b.addEq32(uav.energy_coeff * query.load_kg, eps2);
  b.addSmoothness(settings.smoothness_weight_s / (cs * cs), {1.0, -2.0, 1.0, 0.0}, 3);
  b.addSmoothness(settings.jerk_weight_s / (cs * cs), {-1.0, 3.0, -3.0, 1.0}, 4);
  b.addFlightTimeRow(t_max, eps2);
  b.addTimeLinks(eps2);
  if (uav.max_turn_angle_deg < 180.0) {
    b.addTurnRows(std::cos(uav.max_turn_angle_deg * (1.0 - margin) * M_PI / 180.0), h, eps2);
  }
  b.addAccelRows(uav.max_accel_mps2 * (1.0 - margin), eps2);
  std::vector<char> capped(static_cast<std::size_t>(n_seg), 0);
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const auto& plans = mover_plans[m];
    for (int i = 0; i < n_seg; ++i) {
      const MoverPlan& mp = plans[static_cast<std::size_t>(i)];
      if (mp.pieces == 0) continue;
      capped[static_cast<std::size_t>(i)] = 1;
      const bool close_end = i + 1 == n_seg || plans[static_cast<std::size_t>(i + 1)].pieces == 0;
      b.addMoverRows(static_cast<int>(m), i, mp.pieces, mp.axes, close_end);
    }
  }
  if (n_seg > 1) {  // a single segment between the fixed ends has no freedom to cap
    for (int i = 0; i < n_seg; ++i) {
      if (capped[static_cast<std::size_t>(i)]) b.addLengthCap(i, 2.25 * seg_len(i) * seg_len(i), h);
    }
  }

  out.smoothness_before = P.smoothness(P.x0_.data());
  // Without moving-obstacle rows the optimal speeds are the start's v_hi and the positions start
  // from the corridor-relaxed path (opt/warm_start.hpp) — if the relaxation converged: a half-way
  // point with a small barrier parameter was measured to cost Ipopt more iterations than the coarse
  // path with its defaults.
  if (!timed && !round.warm && settings.warm_start == WarmStart::Relaxed && settings.warm_start_max_iterations > 0) {
    std::vector<double> x = P.x0_;
    if (relaxStart(P, x, settings.warm_start_max_iterations, settings.warm_start_tolerance_cells * cs).converged) {
      P.x0_ = std::move(x);
      P.relaxed_start_ = true;
    }
  }
  out.nlp = std::move(nlp);
  out.status = SmoothStatus::Solved;
  return out;
}

namespace {

// Everything about a result that does not depend on the solver: the trajectory at x, eq 32 after,
// smoothness, the NLP's own violation and the validator's report. A converged status becomes
// Infeasible when x violates the NLP by more than `violation_tol` (naming the row).
void finishResult(const core::World& world, const core::UavParams& uav, const TrajectoryNlp& nlp,
                  const std::vector<double>& x, double violation_tol, SmoothResult& result) {
  result.trajectory = nlp.trajectory(x.data());
  result.after = core::evaluateObjective(result.trajectory, uav);
  result.smoothness_after = nlp.smoothness(x.data());
  result.size = nlp.size();
  std::string where;
  result.max_constraint_violation = nlp.maxViolation(x.data(), &where);
  if (result.converged() && result.max_constraint_violation > violation_tol) {
    std::ostringstream os;
    os << result.solver << " stopped (" << result.solver_status << ") at a point that violates the " << where << " by "
       << result.max_constraint_violation;
    result.status = SmoothStatus::Infeasible;
    result.message = os.str();
  } else if (!result.converged() && result.status != SmoothStatus::MaxIterations &&
             result.status != SmoothStatus::Timeout && result.max_constraint_violation > violation_tol) {
    result.status = SmoothStatus::Infeasible;  // e.g. SLSQP's "incompatible constraints"
  }
  result.validation = core::validateTrajectory(world, result.trajectory, uav);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SmoothResult runSmoothing(const core::World& world, const core::UavParams& uav, const SmoothQuery& query,
                          const SmootherSettings& settings, const std::string& solver, const NlpSolveFn& solve) {
  SmoothResult result;
  result.solver = solver;
  NlpRound round;
  core::Trajectory previous;
  for (int r = 0; r < settings.max_mover_rounds; ++r) {
    const auto t_setup = std::chrono::steady_clock::now();
    NlpBuild build = buildTrajectoryNlp(world, uav, query, settings, round);
    result.setup_ms += msSince(t_setup);
    if (r == 0) {
      result.initial = build.initial;
      if (!build.initial.positions_m.empty()) result.before = core::evaluateObjective(build.initial, uav);
      result.smoothness_before = build.smoothness_before;
    }
    if (!build.nlp) {
      result.status = build.status;
      result.message = build.message;
      result.solver_status = "not_run";
      return result;
    }
    result.message.clear();
    const std::vector<double> x = solve(*build.nlp, result);
    ++result.rounds;
    if (!result.converged() && result.message.empty()) result.message = solver + " returned " + result.solver_status;
    finishResult(world, uav, *build.nlp, x, 1e-5, result);
    if (!result.converged() || world.movers().empty()) break;
    // Rows for the obstacle nearest to every moving collision, where the window left them out.
    bool added = false;
    round.forced = build.mover_rows;
    for (const core::Violation& v : result.validation.violations) {
      if (v.kind != core::ViolationKind::MovingCollision) continue;
      std::size_t nearest = 0;
      double best = kInf;
      for (std::size_t m = 0; m < world.movers().size(); ++m) {
        const double d = world.movers()[m].distance(v.where_m, v.t_s);
        if (d < best) {
          best = d;
          nearest = m;
        }
      }
      auto& row = round.forced[nearest];
      const auto k = static_cast<std::size_t>(settings.mover_row_neighbours);
      const std::size_t lo = v.segment > k ? v.segment - k : 0;
      for (std::size_t s = lo; s <= v.segment + k && s < row.size(); ++s) {
        if (!row[s]) added = true;
        row[s] = 1;
      }
    }
    if (!added) break;
    // The first repeat starts from the planner's timing, which dodged the obstacles; later ones
    // from the last result, which already has rows for the earlier collisions.
    previous = result.trajectory;
    round.warm = r == 0 ? nullptr : &previous;
  }
  if (!result.validation.ok()) {
    const core::Violation& v = result.validation.violations.front();
    std::ostringstream os;
    if (!result.message.empty()) os << result.message << "; ";
    os << "validation: " << result.validation.brief() << " (first: " << v.what << ")";
    result.message = os.str();
  }
  return result;
}

}  // namespace gmaponet::opt
