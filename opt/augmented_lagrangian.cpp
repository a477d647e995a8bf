#include "opt/augmented_lagrangian.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <nlopt.h>

#include "opt/trajectory_nlp.hpp"

namespace gmaponet::opt {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMultiplierLimit = 1e20;  // safeguard of the multipliers (Birgin & Martínez)

// One augmented-Lagrangian problem: the NLP, the multipliers and penalty of the current outer
// iteration, the scaling x = d ∘ y the inner solver works in, and the scratch of one evaluation.
struct AugLag {
  const TrajectoryNlp& nlp;
  const AugLagSettings& settings;
  const std::vector<double>& lo;  // row bounds
  const std::vector<double>& hi;
  const std::vector<int>& jrow;
  const std::vector<int>& jcol;
  std::vector<double> lambda;
  double rho = 1.0;
  std::vector<double> d;  // x = d ∘ y
  // Scratch.
  std::vector<double> x, gf, g, jac, w;
  // The inner solve's stopping rule and what it found.
  nlopt_opt inner = nullptr;
  double inner_tolerance = 0.0;  // absolute, on the projected gradient in x
  double gradient_scale = 1.0;   // max(1, ‖∇f(x_0)‖∞)
  std::vector<double> best_y;    // lowest L_ρ seen, or the point that met the stopping rule
  double best_value = kInf;
  bool stationary = false;  // best_y met the stopping rule
  bool out_of_evaluations = false;
  int evaluations = 0;

  AugLag(const TrajectoryNlp& p, const AugLagSettings& s)
      : nlp(p),
        settings(s),
        lo(p.constraintLower()),
        hi(p.constraintUpper()),
        jrow(p.jacobianRows()),
        jcol(p.jacobianCols()),
        lambda(static_cast<std::size_t>(p.constraintCount()), 0.0),
        d(static_cast<std::size_t>(p.variableCount()), 1.0),
        x(static_cast<std::size_t>(p.variableCount())),
        gf(static_cast<std::size_t>(p.variableCount())),
        g(static_cast<std::size_t>(p.constraintCount())),
        jac(p.jacobianNonzeros()),
        w(static_cast<std::size_t>(p.constraintCount())) {}

  static double project(double v, double l, double h) { return std::min(h, std::max(l, v)); }

  // Largest distance of g from its bounds.
  double infeasibility() const {
    double worst = 0.0;
    for (std::size_t r = 0; r < g.size(); ++r) worst = std::max(worst, std::abs(g[r] - project(g[r], lo[r], hi[r])));
    return worst;
  }

  // w_r = ρ (z_r − Π(z_r)), z_r = g_r + λ_r / ρ: the multiplier estimate at g; returns Σ w² / (2ρ).
  double penaltyWeights() {
    double p = 0.0;
    for (std::size_t r = 0; r < g.size(); ++r) {
      const double z = g[r] + lambda[r] / rho;
      w[r] = rho * (z - project(z, lo[r], hi[r]));
      p += w[r] * w[r];
    }
    return p / (2.0 * rho);
  }

  // gx ← ∇f + Jᵀw at x (needs gf, w; evaluates the Jacobian).
  void lagrangianGradient(std::vector<double>& gx) {
    nlp.jacobianValues(x.data(), jac.data());
    gx = gf;
    for (std::size_t k = 0; k < jac.size(); ++k) {
      gx[static_cast<std::size_t>(jcol[k])] += jac[k] * w[static_cast<std::size_t>(jrow[k])];
    }
  }

  // ‖P(∇)‖∞ for the bounds: components pushing out of an active bound do not count.
  double projectedGradientNorm(const std::vector<double>& gx) const {
    const auto& lb = nlp.lowerBounds();
    const auto& ub = nlp.upperBounds();
    double worst = 0.0;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double tol = 1e-12 * std::max(1.0, std::abs(x[i]));
      if (gx[i] > 0.0 && x[i] <= lb[i] + tol) continue;
      if (gx[i] < 0.0 && x[i] >= ub[i] - tol) continue;
      worst = std::max(worst, std::abs(gx[i]));
    }
    return worst;
  }

  double evaluate(const double* y, double* grad_y) {
    const std::size_t n = x.size();
    for (std::size_t i = 0; i < n; ++i) x[i] = d[i] * y[i];
    ++evaluations;
    const double f = nlp.objective(x.data());
    nlp.constraintValues(x.data(), g.data());
    const double value = f + penaltyWeights();
    if (settings.trace) {
      IterateRecord rec;
      rec.round = settings.trace_round;
      rec.iteration = evaluations - 1;
      rec.objective = f;
      rec.primal_infeasibility = infeasibility();
      rec.barrier = rho;  // the penalty parameter stands where Ipopt's barrier parameter would
      settings.trace->push_back(rec);
    }
    if (grad_y) {
      nlp.objectiveGradient(x.data(), gf.data());
      std::vector<double>& gx = scratch_gradient;
      lagrangianGradient(gx);
      for (std::size_t i = 0; i < n; ++i) grad_y[i] = d[i] * gx[i];
      if (!stationary && std::isfinite(value) && projectedGradientNorm(gx) <= inner_tolerance) {
        stationary = true;
        best_value = value;
        best_y.assign(y, y + n);
        nlopt_force_stop(inner);
        return value;
      }
    }
    if (!stationary && value < best_value) {
      best_value = value;
      best_y.assign(y, y + n);
    }
    if (evaluations >= settings.max_evaluations) {
      out_of_evaluations = true;
      nlopt_force_stop(inner);
    }
    return value;
  }

  // d_i = 1 / sqrt(H_ii) of L_ρ at x (see the header), floored relative to the mean curvature.
  void updateScaling() {
    const std::size_t n = x.size();
    std::vector<double> diag(n, 0.0);
    std::vector<double> h(nlp.hessianNonzeros());
    nlp.hessianValues(x.data(), 1.0, w.data(), h.data());
    const auto& hr = nlp.hessianRows();
    const auto& hc = nlp.hessianCols();
    for (std::size_t k = 0; k < h.size(); ++k) {
      if (hr[k] == hc[k]) diag[static_cast<std::size_t>(hr[k])] += h[k];
    }
    nlp.jacobianValues(x.data(), jac.data());
    for (std::size_t k = 0; k < jac.size(); ++k) {
      const auto r = static_cast<std::size_t>(jrow[k]);
      const double z = g[r] + lambda[r] / rho;
      if (z < lo[r] || z > hi[r]) diag[static_cast<std::size_t>(jcol[k])] += rho * jac[k] * jac[k];
    }
    double sum = 0.0;
    int count = 0;
    for (double v : diag) {
      if (v > 0.0 && std::isfinite(v)) {
        sum += v;
        ++count;
      }
    }
    const double floor = count > 0 ? 1e-3 * sum / count : 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = std::isfinite(diag[i]) ? std::max(diag[i], floor) : floor;
      d[i] = 1.0 / std::sqrt(v);
    }
  }

  std::vector<double> scratch_gradient;
};

double innerFn(unsigned, const double* y, double* grad, void* data) {
  return static_cast<AugLag*>(data)->evaluate(y, grad);
}

}  // namespace

AugLagResult solveAugmentedLagrangian(const TrajectoryNlp& nlp, const AugLagSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  AugLagResult result;
  const auto n = static_cast<std::size_t>(nlp.variableCount());
  AugLag al(nlp, s);
  al.x = nlp.startPoint();
  al.scratch_gradient.resize(n);

  // ρ_0 (Birgin & Martínez): balances the objective against the initial infeasibility.
  const double f0 = nlp.objective(al.x.data());
  nlp.objectiveGradient(al.x.data(), al.gf.data());
  nlp.constraintValues(al.x.data(), al.g.data());
  double sq = 0.0;
  for (std::size_t r = 0; r < al.g.size(); ++r) {
    const double e = al.g[r] - AugLag::project(al.g[r], al.lo[r], al.hi[r]);
    sq += e * e;
  }
  al.rho = std::clamp(10.0 * std::max(1.0, std::abs(f0)) / std::max(1.0, 0.5 * sq), 1e-8, 1e8);
  double gmax = 0.0;
  for (double v : al.gf) gmax = std::max(gmax, std::abs(v));
  al.gradient_scale = std::max(1.0, gmax);

  nlopt_opt inner = nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(n));
  if (!inner) {
    result.x = al.x;
    result.status = SmoothStatus::Failed;
    result.detail = "NLopt could not create an LD_LBFGS optimizer";
    return result;
  }
  al.inner = inner;
  nlopt_set_min_objective(inner, innerFn, &al);
  nlopt_set_vector_storage(inner, static_cast<unsigned>(s.lbfgs_memory));
  // The inner stops on the projected gradient (innerFn); these only catch a solver that stalls.
  nlopt_set_ftol_rel(inner, 1e-15);
  nlopt_set_xtol_rel(inner, 1e-15);

  double eps = 1e-2;
  double v_prev = kInf;
  std::vector<double> y(n), ylo(n), yhi(n);
  int stalls = 0;
  for (int k = 0; k < s.max_outer_iterations; ++k) {
    result.outer_iterations = k + 1;
    // Scale, then minimise L_ρ over the bounds from the current point.
    nlp.constraintValues(al.x.data(), al.g.data());
    al.penaltyWeights();
    if (s.precondition) al.updateScaling();
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = al.x[i] / al.d[i];
      ylo[i] = nlp.lowerBounds()[i] / al.d[i];
      yhi[i] = nlp.upperBounds()[i] / al.d[i];
    }
    nlopt_set_lower_bounds(inner, ylo.data());
    nlopt_set_upper_bounds(inner, yhi.data());
    const double remaining = s.max_time_s - elapsed();
    if (remaining <= 0.0) {
      result.status = SmoothStatus::Timeout;
      break;
    }
    nlopt_set_maxtime(inner, remaining);
    al.inner_tolerance = std::max(eps, s.optimality_tolerance) * al.gradient_scale;
    al.stationary = false;
    al.best_value = kInf;
    al.best_y.clear();
    double fy = 0.0;
    const nlopt_result code = nlopt_optimize(inner, y.data(), &fy);
    if (!al.best_y.empty()) y = al.best_y;
    for (std::size_t i = 0; i < n; ++i)
      al.x[i] = std::clamp(al.d[i] * y[i], nlp.lowerBounds()[i], nlp.upperBounds()[i]);

    // Multipliers, measures, penalty.
    nlp.constraintValues(al.x.data(), al.g.data());
    nlp.objectiveGradient(al.x.data(), al.gf.data());
    double v = 0.0;
    for (std::size_t r = 0; r < al.g.size(); ++r) {
      const double z = al.g[r] + al.lambda[r] / al.rho;
      v = std::max(v, std::abs(al.g[r] - AugLag::project(z, al.lo[r], al.hi[r])));
    }
    al.penaltyWeights();  // w = λ_new
    std::vector<double> gx(n);
    al.lagrangianGradient(gx);
    result.violation = al.infeasibility();
    result.stationarity = al.projectedGradientNorm(gx) / al.gradient_scale;
    for (std::size_t r = 0; r < al.lambda.size(); ++r) {
      al.lambda[r] = std::clamp(al.w[r], -kMultiplierLimit, kMultiplierLimit);
    }
    result.penalty = al.rho;
    if (result.violation <= s.feasibility_tolerance && v <= s.feasibility_tolerance &&
        result.stationarity <= s.optimality_tolerance) {
      result.status = SmoothStatus::Solved;
      break;
    }
    if (al.out_of_evaluations) {
      result.status = SmoothStatus::MaxIterations;
      break;
    }
    if (code == NLOPT_MAXTIME_REACHED || elapsed() >= s.max_time_s) {
      result.status = SmoothStatus::Timeout;
      break;
    }
    if (code == NLOPT_INVALID_ARGS || code == NLOPT_OUT_OF_MEMORY) {
      result.status = code == NLOPT_INVALID_ARGS ? SmoothStatus::InvalidInput : SmoothStatus::Failed;
      break;
    }
    // Rows that already hold (V within the feasibility tolerance) gain nothing from a larger
    // penalty, which only worsens the conditioning of the next subproblem.
    const bool feasible = result.violation <= s.feasibility_tolerance && v <= s.feasibility_tolerance;
    // An inner solve that neither reached its tolerance nor halved V is a stall.
    stalls = !al.stationary && !feasible && v > 0.5 * v_prev ? stalls + 1 : 0;
    if (stalls >= 5) {
      result.status = SmoothStatus::NumericalFailure;
      break;
    }
    if (v > 0.5 * v_prev && !feasible) al.rho *= 10.0;
    if (al.rho > s.max_penalty) {
      result.status = result.violation > s.feasibility_tolerance ? SmoothStatus::Infeasible : SmoothStatus::Failed;
      break;
    }
    v_prev = v;
    eps = std::max(s.optimality_tolerance, 0.1 * eps);
    result.status = SmoothStatus::MaxIterations;  // unless a later iteration converges
  }
  nlopt_destroy(inner);
  result.x = al.x;
  result.evaluations = al.evaluations;
  std::ostringstream os;
  os.precision(3);
  os << toString(result.status) << " after " << result.outer_iterations << " outer iterations, " << result.evaluations
     << " evaluations (violation " << result.violation << ", stationarity " << result.stationarity << ", penalty "
     << result.penalty << ")";
  result.detail = os.str();
  return result;
}

}  // namespace gmaponet::opt
