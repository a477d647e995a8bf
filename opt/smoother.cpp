#include "opt/smoother.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "opt/ipopt_smoother.hpp"
#include "opt/nlopt_smoother.hpp"

namespace gmaponet::opt {

std::string toString(SmoothStatus status) {
  switch (status) {
    case SmoothStatus::Solved:
      return "solved";
    case SmoothStatus::SolvedAcceptable:
      return "solved_acceptable";
    case SmoothStatus::Infeasible:
      return "infeasible";
    case SmoothStatus::NoCorridor:
      return "no_corridor";
    case SmoothStatus::MaxIterations:
      return "max_iterations";
    case SmoothStatus::Timeout:
      return "timeout";
    case SmoothStatus::InvalidInput:
      return "invalid_input";
    case SmoothStatus::NumericalFailure:
      return "numerical_failure";
    case SmoothStatus::Failed:
      return "failed";
  }
  return "unknown";
}

namespace {

void require(bool ok, const char* field, const std::string& rule) {
  if (!ok) throw std::invalid_argument(std::string("smoother.") + field + " " + rule);
}

}  // namespace

void SmootherSettings::validate() const {
  require(smoothness_weight_s >= 0.0 && std::isfinite(smoothness_weight_s), "smoothness_weight_s", "must be >= 0");
  require(jerk_weight_s >= 0.0 && std::isfinite(jerk_weight_s), "jerk_weight_s", "must be >= 0");
  require(max_segment_cells > 0.0 && std::isfinite(max_segment_cells), "max_segment_cells", "must be > 0");
  require(corridor_growth_cells >= 0 && corridor_growth_cells <= 64, "corridor_growth_cells", "must lie in [0, 64]");
  require(std::isfinite(mover_pad_m), "mover_pad_m", "must be finite");
  require(mover_window_fraction >= 0.0 && mover_window_fraction <= 10.0, "mover_window_fraction",
          "must lie in [0, 10]");
  require(mover_window_slack_s >= 0.0 && std::isfinite(mover_window_slack_s), "mover_window_slack_s", "must be >= 0");
  require(max_mover_rounds >= 1 && max_mover_rounds <= 20, "max_mover_rounds", "must lie in [1, 20]");
  require(mover_row_neighbours >= 0 && mover_row_neighbours <= 1000, "mover_row_neighbours", "must lie in [0, 1000]");
  require(limit_margin >= 0.0 && limit_margin < 0.1, "limit_margin", "must lie in [0, 0.1)");
  require(warm_start_max_iterations >= 0 && warm_start_max_iterations <= 1000, "warm_start_max_iterations",
          "must lie in [0, 1000]");
  require(warm_start_tolerance_cells > 0.0 && std::isfinite(warm_start_tolerance_cells), "warm_start_tolerance_cells",
          "must be > 0");
  require(relaxed_mu_init > 0.0 && relaxed_mu_init < 1.0, "relaxed_mu_init", "must lie in (0, 1)");
  require(relaxed_bound_push > 0.0 && relaxed_bound_push < 0.5, "relaxed_bound_push", "must lie in (0, 0.5)");
  require(max_iterations > 0, "max_iterations", "must be > 0");
  require(nlopt_max_evaluations > 0, "nlopt_max_evaluations", "must be > 0");
  require(max_cpu_time_s > 0.0 && std::isfinite(max_cpu_time_s), "max_cpu_time_s", "must be > 0");
  require(tolerance > 0.0 && tolerance < 1.0, "tolerance", "must lie in (0, 1)");
  require(nlopt_relative_tolerance > 0.0 && nlopt_relative_tolerance < 1.0, "nlopt_relative_tolerance",
          "must lie in (0, 1)");
  require(constraint_tolerance > 0.0 && constraint_tolerance < 1.0, "constraint_tolerance", "must lie in (0, 1)");
  require(solver_log_level >= 0 && solver_log_level <= 12, "solver_log_level", "must lie in [0, 12]");
  require(!nlopt_algorithm.empty(), "nlopt_algorithm", "must name an NLopt algorithm");
  require(nlopt_slsqp_max_waypoints >= 0, "nlopt_slsqp_max_waypoints", "must be >= 0");
  require(nlopt_optimality_tolerance > 0.0 && nlopt_optimality_tolerance < 1.0, "nlopt_optimality_tolerance",
          "must lie in (0, 1)");
  for (const auto& [name, value] : ipopt_options) {
    const auto plain = [](const std::string& t) {
      return !t.empty() && t.find_first_of(" \t\r\n#") == std::string::npos;
    };
    require(plain(name) && plain(value), "ipopt_options",
            "'" + name + "' = '" + value + "': name and value must be single words");
  }
}

std::string SmoothResult::brief() const {
  std::ostringstream os;
  os.precision(4);
  os << solver << " " << toString(status);
  if (trajectory.segmentCount() > 0) {
    os << ", F " << before.total() << " -> " << after.total() << " s (time " << after.time_s << " s, energy "
       << after.energy << "), " << size.waypoints << " waypoints, " << iterations << " iterations, " << solve_ms
       << " ms, validation " << validation.brief();
  } else if (!message.empty()) {
    os << " (" << message << ")";
  }
  return os.str();
}

std::vector<std::string> smootherNames() {
  return {"ipopt", "nlopt"};
}

std::unique_ptr<Smoother> makeSmoother(const std::string& name, const SmootherSettings& settings) {
  settings.validate();
  if (name == "ipopt") return std::make_unique<IpoptSmoother>(settings);
  if (name == "nlopt") return std::make_unique<NloptSmoother>(settings);
  throw std::invalid_argument("unknown smoother '" + name + "' (choose ipopt or nlopt)");
}

}  // namespace gmaponet::opt
