/// @file OmplSettings without OMPL: the names of the algorithm, sampling-region and tree-root
/// choices, the settings' validation and their property list (as an OMPL benchmark log records it).

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "baselines/ompl_planner.hpp"

namespace gmaponet::baselines {

std::string toString(OmplAlgorithm algorithm) {
  switch (algorithm) {
    case OmplAlgorithm::RRTstar:
      return "rrtstar";
    case OmplAlgorithm::InformedRRTstar:
      return "informed_rrtstar";
    case OmplAlgorithm::BITstar:
      return "bitstar";
  }
  return "rrtstar";
}

std::string toString(OmplSamplingRegion region) {
  return region == OmplSamplingRegion::Map ? "map" : "query";
}

std::string toString(OmplTreeRoot root) {
  switch (root) {
    case OmplTreeRoot::Start:
      return "start";
    case OmplTreeRoot::Goal:
      return "goal";
    case OmplTreeRoot::MoreEnclosedEnd:
      return "more_enclosed_end";
  }
  return "start";
}

void OmplSettings::validate() const {
  if (!(time_budget_ms > 0.0) || !std::isfinite(time_budget_ms)) {
    throw std::invalid_argument("ompl.time_budget_ms must be > 0");
  }
  if (!(range_m >= 0.0) || !std::isfinite(range_m)) throw std::invalid_argument("ompl.range_m must be >= 0");
  if (!(range_ratio >= 0.0) || !std::isfinite(range_ratio))
    throw std::invalid_argument("ompl.range_ratio must be >= 0");
  if (!(region_ratio > 1.0) || !std::isfinite(region_ratio))
    throw std::invalid_argument("ompl.region_ratio must be > 1");
  if (!(region_growth > 1.0) || !std::isfinite(region_growth)) {
    throw std::invalid_argument("ompl.region_growth must be > 1");
  }
  if (region_stage_iterations == 0) throw std::invalid_argument("ompl.region_stage_iterations must be > 0");
  if (!(region_margin_cells >= 0.0) || !std::isfinite(region_margin_cells)) {
    throw std::invalid_argument("ompl.region_margin_cells must be >= 0");
  }
  if (!(goal_bias >= 0.0 && goal_bias < 1.0)) throw std::invalid_argument("ompl.goal_bias must be in [0, 1)");
  if (!(rewire_factor > 0.0) || !std::isfinite(rewire_factor)) {
    throw std::invalid_argument("ompl.rewire_factor must be > 0");
  }
  if (samples_per_batch == 0) throw std::invalid_argument("ompl.samples_per_batch must be > 0");
  if (cost_threshold_m && !(*cost_threshold_m > 0.0)) throw std::invalid_argument("ompl.cost_threshold_m must be > 0");
  if (!(stop_ratio == 0.0 || (stop_ratio >= 1.0 && std::isfinite(stop_ratio)))) {
    throw std::invalid_argument("ompl.stop_ratio must be 0 (off) or >= 1");
  }
  if (shortcut_attempts < 0) throw std::invalid_argument("ompl.shortcut_attempts must be >= 0");
  if (max_replans < 0) throw std::invalid_argument("ompl.max_replans must be >= 0");
  if (!(replan_window_s >= 0.0) || !std::isfinite(replan_window_s)) {
    throw std::invalid_argument("ompl.replan_window_s must be >= 0");
  }
}

std::map<std::string, std::string> toProperties(const OmplSettings& s) {
  const auto num = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  return {{"algorithm", toString(s.algorithm)},
          {"time_budget_ms", num(s.time_budget_ms)},
          {"max_iterations", std::to_string(s.max_iterations)},
          {"range_m", num(s.range_m)},
          {"range_ratio", num(s.range_ratio)},
          {"sampling_region", toString(s.sampling_region)},
          {"tree_root", toString(s.tree_root)},
          {"region_ratio", num(s.region_ratio)},
          {"region_growth", num(s.region_growth)},
          {"region_stage_iterations", std::to_string(s.region_stage_iterations)},
          {"region_margin_cells", num(s.region_margin_cells)},
          {"goal_bias", num(s.goal_bias)},
          {"rewire_factor", num(s.rewire_factor)},
          {"samples_per_batch", std::to_string(s.samples_per_batch)},
          {"seed", std::to_string(s.seed)},
          {"cost_threshold_m", s.cost_threshold_m ? num(*s.cost_threshold_m) : "none"},
          {"stop_ratio", num(s.stop_ratio)},
          {"simplify", s.simplify ? "1" : "0"},
          {"shortcut_attempts", std::to_string(s.shortcut_attempts)},
          {"ompl_simplifier", s.ompl_simplifier ? "1" : "0"},
          {"avoid_movers", s.avoid_movers ? "1" : "0"},
          {"max_replans", std::to_string(s.max_replans)},
          {"replan_window_s", num(s.replan_window_s)}};
}

}  // namespace gmaponet::baselines
