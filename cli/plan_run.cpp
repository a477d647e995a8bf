#include "cli/plan_run.hpp"

#include <memory>
#include <sstream>

#include "cli/flight_output.hpp"
#include "core/validator.hpp"
#include "pipeline/planner_factory.hpp"

namespace gmaponet::cli {

namespace {

nlohmann::json cellJson(const core::Cell& c) {
  return {c.x, c.y, c.z};
}

}  // namespace

PlanRun runPlanQuery(const core::Scenario& scenario, const std::string& planner_name, const PlannerCliOptions& options,
                     const std::string& smooth_option, const std::vector<core::io::FlightFormat>& formats) {
  PlanRun run;
  run.smooth = parseSmoother(smooth_option);
  const std::string& smooth = run.smooth;
  const pipeline::PlannerOptions popts = options.resolve();
  options.checkFits(scenario.world.grid(), scenario.name);
  const auto planner = pipeline::makePlanner(planner_name, popts);
  run.planner = planner->name();
  const std::unique_ptr<opt::Smoother> smoother = smooth == "none" ? nullptr : opt::makeSmoother(smooth);
  pipeline::LegStages stages;
  stages.fly = smooth != "none" || !formats.empty();
  stages.smoother = smoother.get();
  stages.exports = formats;
  stages.name = scenario.name;
  run.leg = pipeline::flyLeg(scenario.world, scenario.uav, *planner,
                             {scenario.start, scenario.goal, 0.0, scenario.load_kg}, stages);
  const pipeline::LegResult& leg = run.leg;
  const core::PlanResult& result = leg.plan;

  nlohmann::json summary = {{"status", core::toString(result.status)},
                            {"message", result.message},
                            {"planner", planner->name()},
                            {"scenario", scenario.name},
                            {"start", cellJson(scenario.start)},
                            {"goal", cellJson(scenario.goal)},
                            {"length_m", result.length_m},
                            {"planning_ms", result.planning_ms},
                            {"waypoints", result.waypoints_m.size()},
                            {"counters", result.counters}};
  if (result) {
    const core::ValidationReport& report = leg.path_validation;
    nlohmann::json violations = nlohmann::json::array();
    for (const auto& v : report.violations) {
      violations.push_back({{"kind", core::toString(v.kind)}, {"segment", v.segment}, {"what", v.what}});
    }
    summary["validation"] = {{"ok", report.ok()},
                             {"violations", violations},
                             {"min_static_clearance_m", report.min_static_clearance_m},
                             {"timed", !leg.path_times_s.empty()}};
  }
  // The trajectory stage: the smoothed flight, the coarse path flown as planned (--smooth none), or
  // that path as the fallback of a failed smoothing (reported, never exported: pipeline/leg.hpp).
  if (leg.smooth) {
    const opt::SmoothResult& sr = *leg.smooth;
    summary["smoother"] = smootherJson(smooth, sr);
    std::ostringstream os;
    os.precision(4);
    os << "\n  " << sr.brief();
    if (!sr.usable() && !sr.message.empty()) os << "\n  " << sr.message;
    run.flight_line = os.str();
  }
  if (leg.hasFlight()) {
    const core::Trajectory& flight = leg.flight;
    const std::string source = leg.source == pipeline::FlightSource::Smoothed ? smooth : toString(leg.source);
    summary["trajectory"] = {{"source", source},
                             {"flight_time_s", flight.duration()},
                             {"length_m", flight.length()},
                             {"waypoints", flight.positions_m.size()},
                             {"objective", objectiveJson(leg.terms)},
                             {"validation", validationJson(leg.flight_validation)}};
  }
  run.summary = std::move(summary);
  return run;
}

}  // namespace gmaponet::cli
