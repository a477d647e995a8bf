/// @file runSmoothing: the run both smoothers share — build the NLP, solve it, re-check the result
/// with the validator, and while it meets a moving obstacle on segments without rows for it, add
/// rows there and solve again (up to SmootherSettings::max_mover_rounds solves).

#include <chrono>
#include <sstream>

#include "core/objective.hpp"
#include "opt/trajectory_nlp.hpp"
#include "opt/trajectory_nlp_detail.hpp"

namespace gmaponet::opt {

using detail::kInf;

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
