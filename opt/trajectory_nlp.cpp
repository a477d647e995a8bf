/// @file The assembled trajectory NLP as a solver sees it: objective, gradient, constraint values,
/// Jacobian and Hessian values gathered from the blocks of terms, plus the violation, trajectory and
/// row descriptions of a point. Building the NLP is in trajectory_nlp_build.cpp (bounds, warm start)
/// and nlp_builder.cpp (the families of terms and the sparsity structure); the rounds of solves are
/// in smoothing_run.cpp.

#include "opt/trajectory_nlp.hpp"

#include <algorithm>
#include <array>
#include <sstream>
#include <tuple>

#include "opt/trajectory_nlp_detail.hpp"

namespace gmaponet::opt {

using core::Vec3;
using detail::forEachBlock;
using detail::TermBlock;
using detail::TermSlots;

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

}  // namespace gmaponet::opt
