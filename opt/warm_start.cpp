#include "opt/warm_start.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "opt/trajectory_nlp.hpp"

namespace gmaponet::opt {

namespace {

// The positions' block of the NLP's Hessian (lower triangle, every diagonal entry present), with
// the held coordinates' rows and columns replaced by the identity: one pattern, factorised in its
// natural order (the positions are laid out point by point, so it is banded and does not fill).
class PositionHessian {
 public:
  PositionHessian(const TrajectoryNlp& nlp, int n_pos) : nlp_(nlp), n_pos_(n_pos) {
    std::vector<Eigen::Triplet<double>> pattern;
    for (int i = 0; i < n_pos; ++i) pattern.emplace_back(i, i, 0.0);
    const auto& rows = nlp.hessianRows();
    const auto& cols = nlp.hessianCols();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (rows[k] < n_pos && cols[k] < n_pos) pattern.emplace_back(rows[k], cols[k], 0.0);
    }
    h_.resize(n_pos, n_pos);
    h_.setFromTriplets(pattern.begin(), pattern.end());
    h_.makeCompressed();
    entry_.assign(rows.size(), -1);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (rows[k] < n_pos && cols[k] < n_pos) entry_[k] = offset(rows[k], cols[k]);
    }
    diagonal_.resize(static_cast<std::size_t>(n_pos));
    for (int i = 0; i < n_pos; ++i) diagonal_[static_cast<std::size_t>(i)] = offset(i, i);
    ldlt_.analyzePattern(h_);
  }

  /// Factorises the Hessian at the values `hess` (the NLP's nonzeros) with `held` coordinates
  /// fixed; false when it is not definite.
  bool factorize(const std::vector<double>& hess, const std::vector<char>& held) {
    double* v = h_.valuePtr();
    std::fill(v, v + h_.nonZeros(), 0.0);
    const auto& rows = nlp_.hessianRows();
    const auto& cols = nlp_.hessianCols();
    double diag_max = 0.0;
    for (std::size_t k = 0; k < hess.size(); ++k) {
      const int e = entry_[k];
      if (e < 0 || held[static_cast<std::size_t>(rows[k])] || held[static_cast<std::size_t>(cols[k])]) continue;
      v[e] += hess[k];
    }
    for (int i = 0; i < n_pos_; ++i) diag_max = std::max(diag_max, std::abs(v[diagonal_[static_cast<std::size_t>(i)]]));
    // The objective is convex in the positions; a small shift keeps the matrix definite where a
    // straight run makes the length term's curvature vanish.
    const double shift = 1e-10 * std::max(1.0, diag_max);
    for (int i = 0; i < n_pos_; ++i) {
      double& d = v[diagonal_[static_cast<std::size_t>(i)]];
      d = held[static_cast<std::size_t>(i)] ? 1.0 : d + shift;
    }
    ldlt_.factorize(h_);
    return ldlt_.info() == Eigen::Success && (ldlt_.vectorD().array() > 0.0).all();
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const { return ldlt_.solve(rhs); }

 private:
  int offset(int row, int col) const {
    const int* begin = h_.innerIndexPtr() + h_.outerIndexPtr()[col];
    const int* end = h_.innerIndexPtr() + h_.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - h_.innerIndexPtr());
  }

  const TrajectoryNlp& nlp_;
  int n_pos_;
  Eigen::SparseMatrix<double> h_;  // lower triangle, column-major
  std::vector<int> entry_;         // NLP Hessian nonzero -> offset in h_, −1 outside the positions
  std::vector<int> diagonal_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt_;
};

}  // namespace

RelaxReport relaxStart(const TrajectoryNlp& nlp, std::vector<double>& x, int max_iterations, double tolerance_m) {
  RelaxReport report;
  const int n_pos = nlp.layout().firstSpeedIndex();  // positions come first in x
  const std::vector<double>& lo = nlp.lowerBounds();
  const std::vector<double>& hi = nlp.upperBounds();
  for (int i = 0; i < n_pos; ++i) {
    const auto u = static_cast<std::size_t>(i);
    x[u] = std::clamp(x[u], lo[u], hi[u]);
  }
  double f = nlp.objective(x.data());
  report.objective_before = f;
  report.objective_after = f;
  if (n_pos == 0 || max_iterations <= 0) return report;

  PositionHessian hessian(nlp, n_pos);
  std::vector<double> grad(static_cast<std::size_t>(nlp.variableCount()));
  std::vector<double> hess(nlp.hessianNonzeros());
  const std::vector<double> no_multipliers(static_cast<std::size_t>(nlp.constraintCount()), 0.0);
  std::vector<char> held(static_cast<std::size_t>(n_pos));
  std::vector<double> trial(x);
  Eigen::VectorXd rhs(n_pos);
  while (report.iterations < max_iterations) {
    nlp.objectiveGradient(x.data(), grad.data());
    // Coordinates at a bound that the gradient pushes outwards stay there; the others take a
    // Newton step on the objective.
    for (int i = 0; i < n_pos; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double gap = 1e-9 * std::max(1.0, std::abs(x[u]));
      held[u] = (x[u] <= lo[u] + gap && grad[u] > 0.0) || (x[u] >= hi[u] - gap && grad[u] < 0.0);
      rhs[i] = held[u] ? 0.0 : -grad[u];
    }
    nlp.hessianValues(x.data(), 1.0, no_multipliers.data(), hess.data());
    if (!hessian.factorize(hess, held)) break;
    const Eigen::VectorXd step = hessian.solve(rhs);
    // Projected Armijo search along the Newton step.
    bool accepted = false;
    double moved = 0.0;
    for (double t = 1.0; t >= 1.0 / 1024.0 && !accepted; t *= 0.5) {
      double decrease = 0.0;  // gᵀ (x(t) − x), negative for a descent
      moved = 0.0;
      for (int i = 0; i < n_pos; ++i) {
        const auto u = static_cast<std::size_t>(i);
        trial[u] = held[u] ? x[u] : std::clamp(x[u] + t * step[i], lo[u], hi[u]);
        decrease += grad[u] * (trial[u] - x[u]);
        moved = std::max(moved, std::abs(trial[u] - x[u]));
      }
      const double f_trial = nlp.objective(trial.data());
      if (f_trial <= f + 1e-4 * decrease) {
        accepted = true;
        f = f_trial;
        std::copy(trial.begin(), trial.begin() + n_pos, x.begin());
      }
    }
    if (!accepted) break;
    ++report.iterations;
    report.last_step_m = moved;
    if (moved <= tolerance_m) {
      report.converged = true;
      break;
    }
  }
  report.objective_after = f;
  return report;
}

}  // namespace gmaponet::opt
