#pragma once
/// @file Our augmented-Lagrangian method for the trajectory NLP, with NLopt's L-BFGS as the inner
/// solver ("AUGLAG_SPARSE", the NLopt smoother's choice above a size: see opt/nlopt_smoother.hpp).
///
/// Why not NLopt's own LD_AUGLAG: NLopt hands every constraint function a dense m × n gradient, so
/// each evaluation of its augmented Lagrangian costs O(m n) however sparse the rows are (and MMA /
/// CCSAQ solve an O(m n) dual subproblem per iteration on top). Here the same method works on the
/// sparse rows directly: one evaluation is f, ∇f, g and the Jacobian in triplet form, and the
/// gradient of the penalty is one sparse product Jᵀw, so its cost grows with the nonzeros.
///
/// The method (Powell–Hestenes–Rockafellar augmented Lagrangian with safeguarded multipliers, as in
/// Birgin & Martínez, "Practical Augmented Lagrangian Methods for Constrained Optimization", SIAM 2014,
/// the ALGENCAN update; NLopt's AUGLAG follows the same scheme). Every row lo_r ≤ g_r(x) ≤ hi_r
/// (an equality when lo_r = hi_r) keeps one signed multiplier λ_r; the variable bounds stay with the
/// inner solver. Outer iteration k minimises, over lb ≤ x ≤ ub,
///   L_ρ(x; λ) = f(x) + (ρ/2) Σ_r dist(g_r(x) + λ_r/ρ, [lo_r, hi_r])²
/// with NLopt LD_LBFGS (Nocedal's limited-memory BFGS with simple bounds, in NLopt's code by Lukšan),
/// from the previous point, until the projected gradient of L_ρ is below ε_k; then
///   λ_r ← ρ (z_r − Π_r(z_r)),  z_r = g_r(x) + λ_r/ρ   (Π_r: projection onto [lo_r, hi_r]),
/// and ρ ← 10 ρ unless V = ‖g − Π(g + λ_old/ρ)‖∞ (infeasibility and complementarity together) fell
/// below half its previous value. ε_k starts at 0.1 (relative to ‖∇f(x_0)‖∞) and shrinks tenfold per
/// outer iteration down to the requested tolerance. Stops when the rows hold within
/// `feasibility_tolerance`, V is below it too and the last inner solve reached the stationarity
/// tolerance.
///
/// Diagonal preconditioning (on by default): before every inner solve the variables are scaled by
/// d_i = 1 / sqrt(H_ii), H_ii the diagonal of the Hessian of L_ρ (the exact Hessian of the
/// Lagrangian from the NLP plus ρ Σ J_ri² over the rows whose penalty is active), because L-BFGS is
/// not invariant to scaling and the variables here are metres, metres per second and seconds.

#include <string>
#include <vector>

#include "opt/smoother.hpp"

namespace gmaponet::opt {

class TrajectoryNlp;

struct AugLagSettings {
  /// Largest violation of a row (in the row's units) accepted as feasible.
  double feasibility_tolerance = 1e-7;
  /// Projected gradient of the Lagrangian, infinity norm, relative to max(1, ‖∇f(x_0)‖∞).
  double optimality_tolerance = 1e-7;
  int max_outer_iterations = 60;
  int max_evaluations = 100000;                 ///< inner objective evaluations, all outer iterations together
  double max_time_s = 10.0;                     ///< wall time
  int lbfgs_memory = 10;                        ///< L-BFGS correction pairs
  bool precondition = true;                     ///< diagonal scaling from the Hessian (see the file comment)
  double max_penalty = 1e12;                    ///< ρ beyond this with the rows still violated: Infeasible
  std::vector<IterateRecord>* trace = nullptr;  ///< one record per inner evaluation when set
  int trace_round = 0;
};

struct AugLagResult {
  std::vector<double> x;  ///< final point (within the variable bounds)
  SmoothStatus status = SmoothStatus::Failed;
  std::string detail;  ///< "converged after 9 outer iterations", "penalty 1e12 reached with …"
  int evaluations = 0;
  int outer_iterations = 0;
  double violation = 0.0;     ///< largest row violation at x
  double stationarity = 0.0;  ///< relative projected gradient of the Lagrangian at x
  double penalty = 0.0;       ///< final ρ
};

/// Runs the method from nlp.startPoint(). Expected outcomes are statuses: Solved, MaxIterations
/// (evaluation budget), Timeout, Infeasible (penalty limit reached with rows violated),
/// NumericalFailure (L-BFGS could not make progress on a subproblem and the outer loop stalled).
AugLagResult solveAugmentedLagrangian(const TrajectoryNlp& nlp, const AugLagSettings& settings);

}  // namespace gmaponet::opt
