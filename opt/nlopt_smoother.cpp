#include "opt/nlopt_smoother.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <nlopt.hpp>

#include "opt/augmented_lagrangian.hpp"
#include "opt/trajectory_nlp.hpp"

namespace gmaponet::opt {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The NLP's rows in NLopt's form: equalities h(x) = 0 and inequalities c(x) ≤ 0, with dense
// gradients (row-major, one row of n per constraint).
struct NloptView {
  const TrajectoryNlp* nlp = nullptr;
  struct Piece {
    int row;
    double sign;  // c = sign · (g_row − bound)
    double bound;
  };
  std::vector<Piece> equalities;
  std::vector<Piece> inequalities;
  std::vector<std::vector<std::pair<int, double>>> pieces_of_row;  // (piece index, sign) per row, per set
  std::vector<std::vector<std::pair<int, double>>> eq_pieces_of_row;
  mutable std::vector<double> g;
  mutable std::vector<double> jac;
  std::vector<IterateRecord>* trace = nullptr;  // one record per objective evaluation when set
  int round = 0;
  mutable int evaluations = 0;

  /// `split_equalities`: an equality row becomes two inequalities (for algorithms without equality
  /// constraints, MMA and CCSAQ).
  NloptView(const TrajectoryNlp& p, bool split_equalities) : nlp(&p) {
    const int m = p.constraintCount();
    pieces_of_row.resize(static_cast<std::size_t>(m));
    eq_pieces_of_row.resize(static_cast<std::size_t>(m));
    for (int r = 0; r < m; ++r) {
      const double lo = p.constraintLower()[static_cast<std::size_t>(r)];
      const double hi = p.constraintUpper()[static_cast<std::size_t>(r)];
      if (lo == hi && !split_equalities) {
        eq_pieces_of_row[static_cast<std::size_t>(r)].push_back({static_cast<int>(equalities.size()), 1.0});
        equalities.push_back({r, 1.0, hi});
        continue;
      }
      if (std::isfinite(hi)) {
        pieces_of_row[static_cast<std::size_t>(r)].push_back({static_cast<int>(inequalities.size()), 1.0});
        inequalities.push_back({r, 1.0, hi});
      }
      if (std::isfinite(lo)) {
        pieces_of_row[static_cast<std::size_t>(r)].push_back({static_cast<int>(inequalities.size()), -1.0});
        inequalities.push_back({r, -1.0, lo});
      }
    }
    g.resize(static_cast<std::size_t>(m));
    jac.resize(p.jacobianNonzeros());
  }

  void fill(bool equality, unsigned count, double* result, unsigned n, const double* x, double* grad) const {
    nlp->constraintValues(x, g.data());
    const auto& pieces = equality ? equalities : inequalities;
    for (unsigned i = 0; i < count; ++i) {
      const Piece& pc = pieces[i];
      result[i] = pc.sign * (g[static_cast<std::size_t>(pc.row)] - pc.bound);
    }
    if (!grad) return;
    std::fill(grad, grad + static_cast<std::size_t>(count) * n, 0.0);
    nlp->jacobianValues(x, jac.data());
    const auto& rows = nlp->jacobianRows();
    const auto& cols = nlp->jacobianCols();
    const auto& map = equality ? eq_pieces_of_row : pieces_of_row;
    for (std::size_t k = 0; k < jac.size(); ++k) {
      for (const auto& [piece, sign] : map[static_cast<std::size_t>(rows[k])]) {
        grad[static_cast<std::size_t>(piece) * n + static_cast<std::size_t>(cols[k])] = sign * jac[k];
      }
    }
  }
};

double objectiveFn(unsigned, const double* x, double* grad, void* data) {
  const auto* view = static_cast<const NloptView*>(data);
  if (grad) view->nlp->objectiveGradient(x, grad);
  const double f = view->nlp->objective(x);
  if (view->trace) {
    IterateRecord rec;
    rec.round = view->round;
    rec.iteration = view->evaluations++;
    rec.objective = f;
    rec.primal_infeasibility = view->nlp->maxViolation(x);
    view->trace->push_back(rec);
  }
  return f;
}

void inequalityFn(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  static_cast<const NloptView*>(data)->fill(false, m, result, n, x, grad);
}

void equalityFn(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  static_cast<const NloptView*>(data)->fill(true, m, result, n, x, grad);
}

SmoothStatus statusOf(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      return SmoothStatus::Solved;
    case nlopt::MAXEVAL_REACHED:
      return SmoothStatus::MaxIterations;
    case nlopt::MAXTIME_REACHED:
      return SmoothStatus::Timeout;
    case nlopt::ROUNDOFF_LIMITED:
      return SmoothStatus::NumericalFailure;
    case nlopt::INVALID_ARGS:
      return SmoothStatus::InvalidInput;
    default:
      return SmoothStatus::Failed;
  }
}

// NLopt's algorithms that take equality constraints; the others get each as two inequalities.
bool takesEqualities(nlopt::algorithm a) {
  return a == nlopt::LD_SLSQP || a == nlopt::LD_AUGLAG || a == nlopt::LD_AUGLAG_EQ || a == nlopt::AUGLAG ||
         a == nlopt::AUGLAG_EQ;
}

bool isAugmentedLagrangian(nlopt::algorithm a) {
  return a == nlopt::LD_AUGLAG || a == nlopt::LD_AUGLAG_EQ || a == nlopt::AUGLAG || a == nlopt::AUGLAG_EQ;
}

}  // namespace

NloptSmoother::NloptSmoother(SmootherSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  const std::string& a = settings_.nlopt_algorithm;
  if (a != kNloptAuto && a != kSparseAugLag && nlopt_algorithm_from_string(a.c_str()) < 0) {
    throw std::invalid_argument("smoother.nlopt_algorithm: unknown NLopt algorithm '" + a + "' (choose " +
                                std::string(kNloptAuto) + ", " + kSparseAugLag + " or an NLopt name such as LD_SLSQP)");
  }
}

std::string NloptSmoother::algorithmFor(std::size_t waypoints) const {
  if (settings_.nlopt_algorithm != kNloptAuto) return settings_.nlopt_algorithm;
  return waypoints <= static_cast<std::size_t>(settings_.nlopt_slsqp_max_waypoints) ? "LD_SLSQP" : kSparseAugLag;
}

namespace {

// Our augmented Lagrangian around NLopt's L-BFGS (opt/augmented_lagrangian.hpp).
std::vector<double> solveSparseAugLag(const TrajectoryNlp& nlp, const SmootherSettings& settings,
                                      SmoothResult& result) {
  AugLagSettings s;
  s.feasibility_tolerance = settings.constraint_tolerance;
  s.optimality_tolerance = settings.nlopt_optimality_tolerance;
  s.max_evaluations = settings.nlopt_max_evaluations;
  s.max_time_s = settings.max_cpu_time_s;
  s.precondition = settings.nlopt_precondition;
  if (settings.record_iterates) {
    s.trace = &result.iterates;
    s.trace_round = result.rounds;
  }
  const auto t_solve = std::chrono::steady_clock::now();
  AugLagResult r = solveAugmentedLagrangian(nlp, s);
  result.solve_ms += msSince(t_solve);
  result.iterations += r.evaluations;
  result.status = r.status;
  result.solver_status = r.detail;
  return std::move(r.x);
}

// One of NLopt's own constrained algorithms on the NLP with dense constraint gradients.
std::vector<double> solveWithNlopt(const TrajectoryNlp& nlp, const SmootherSettings& settings, const std::string& name,
                                   SmoothResult& result) {
  const auto n = static_cast<unsigned>(nlp.variableCount());
  const auto algorithm = static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
  NloptView view(nlp, !takesEqualities(algorithm));
  if (settings.record_iterates) {
    view.trace = &result.iterates;
    view.round = result.rounds;
  }
  nlopt::opt opt(algorithm, n);
  if (isAugmentedLagrangian(algorithm)) {
    // The subproblems (bounds only) go to L-BFGS with the same tolerances.
    nlopt::opt local(nlopt::LD_LBFGS, n);
    local.set_xtol_rel(settings.nlopt_relative_tolerance);
    local.set_ftol_rel(settings.nlopt_relative_tolerance);
    opt.set_local_optimizer(local);
  }
  opt.set_lower_bounds(nlp.lowerBounds());
  opt.set_upper_bounds(nlp.upperBounds());
  opt.set_min_objective(objectiveFn, const_cast<NloptView*>(&view));
  if (!view.inequalities.empty()) {
    opt.add_inequality_mconstraint(inequalityFn, const_cast<NloptView*>(&view),
                                   std::vector<double>(view.inequalities.size(), settings.constraint_tolerance));
  }
  if (!view.equalities.empty()) {
    opt.add_equality_mconstraint(equalityFn, const_cast<NloptView*>(&view),
                                 std::vector<double>(view.equalities.size(), settings.constraint_tolerance));
  }
  opt.set_xtol_rel(settings.nlopt_relative_tolerance);
  opt.set_ftol_rel(settings.nlopt_relative_tolerance);
  opt.set_maxeval(settings.nlopt_max_evaluations);
  opt.set_maxtime(settings.max_cpu_time_s);
  std::vector<double> x = nlp.startPoint();
  double f = 0.0;
  const auto t_solve = std::chrono::steady_clock::now();
  nlopt::result code = nlopt::FAILURE;
  std::string thrown;
  try {
    code = opt.optimize(x, f);
  } catch (const std::bad_alloc&) {
    code = nlopt::OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    // The C++ wrapper throws for negative results; x holds the last point either way.
    code = opt.last_optimize_result();
    thrown = e.what();
  }
  result.solve_ms += msSince(t_solve);
  result.iterations += opt.get_numevals();
  result.status = statusOf(code);
  result.solver_status = nlopt_result_to_string(static_cast<nlopt_result>(code));
  if (!thrown.empty()) result.solver_status += " (" + thrown + ")";
  return x;
}

}  // namespace

SmoothResult NloptSmoother::smooth(const core::World& world, const core::UavParams& uav, const SmoothQuery& query) {
  return runSmoothing(world, uav, query, settings_, "nlopt:" + settings_.nlopt_algorithm,
                      [&](const TrajectoryNlp& nlp, SmoothResult& result) {
                        const std::string algorithm = algorithmFor(nlp.size().waypoints);
                        result.solver = "nlopt:" + algorithm;
                        if (algorithm == kSparseAugLag) return solveSparseAugLag(nlp, settings_, result);
                        return solveWithNlopt(nlp, settings_, algorithm, result);
                      });
}

}  // namespace gmaponet::opt
