#pragma once
/// @file A start point close to the smoother's optimum: the NLP's positions relaxed inside their
/// corridor boxes on the objective alone, with the speeds held at their start values.
///
/// Without moving-obstacle rows every limit of the NLP that involves a speed (eqs 34–36, the
/// tangential acceleration row) holds with every segment at the top speed v_hi, and nothing rewards
/// a slower one, so the optimal speeds are v_hi (the start) and what is left is geometric: minimise
///   Σ l_i / v_hi + ρ · load · Σ l_i + the smoothness terms
/// over the interior points, each in its corridor box, under the turn limit. Without the turn rows
/// this is convex (lengths and squares of linear maps, over boxes); relaxStart() solves it by
/// projected Newton (Bertsekas 1982: the coordinates held at a bound by the gradient are fixed, the
/// others take a Newton step on the NLP's own sparse Hessian, and a projected Armijo search keeps the
/// boxes), O(N) per step on the banded Hessian. The turn rows are left to the NLP solver. Measured
/// with bench_smoother (docs/results/trajectory.md): from this start and a small initial barrier parameter Ipopt needs
/// about a third of the iterations it needs from the coarse path, at every size.

#include <vector>

namespace gmaponet::opt {

class TrajectoryNlp;

/// What relaxStart() did.
struct RelaxReport {
  int iterations = 0;             ///< Newton steps taken
  double last_step_m = 0.0;       ///< largest coordinate move of the last step, m
  double objective_before = 0.0;  ///< NLP objective at the start, s
  double objective_after = 0.0;
  bool converged = false;  ///< the last step moved no coordinate more than the tolerance
};

/// Moves the position variables of `x` (a point of `nlp`, speeds and times untouched) to lower the
/// NLP objective inside the variable bounds; at most `max_iterations` Newton steps, stopping when no
/// coordinate moves more than `tolerance_m`. Never increases the objective.
RelaxReport relaxStart(const TrajectoryNlp& nlp, std::vector<double>& x, int max_iterations, double tolerance_m);

}  // namespace gmaponet::opt
