#pragma once
/// @file One `gmaponet plan` query without its files: the planner and smoother built from the
/// options, the leg flown (pipeline::flyLeg) and summary.json composed. Shared by the command and
/// the Python module (python/), so that both answer the same call with the same result.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/planner_options.hpp"
#include "core/export/flight_formats.hpp"
#include "core/scenario.hpp"
#include "pipeline/leg.hpp"

namespace gmaponet::cli {

/// What one plan query produced.
struct PlanRun {
  std::string planner;        ///< the planner's name (core::Planner::name)
  std::string smooth;         ///< the trajectory stage: ipopt, nlopt or none
  pipeline::LegResult leg;    ///< the leg as flown: path, validation, flight and rendered exports
  nlohmann::json summary;     ///< summary.json of `gmaponet plan` without its "files" entry
  std::string flight_line;    ///< the smoother's lines of the command's report (empty without one)
};

/// Plans `scenario` with `planner` (a pipeline::plannerNames() name) and the options, smoothing with
/// `smooth` ("ipopt", "nlopt" or "none") and rendering `formats`. Throws core::InputError naming the
/// option for bad options (the planner, the smoother, a connectivity that does not fit the map).
PlanRun runPlanQuery(const core::Scenario& scenario, const std::string& planner, const PlannerCliOptions& options,
                     const std::string& smooth, const std::vector<core::io::FlightFormat>& formats);

}  // namespace gmaponet::cli
