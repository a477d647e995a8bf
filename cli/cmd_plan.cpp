// `gmaponet plan`: one scenario, one planner, path files and a summary.

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/flight_output.hpp"
#include "cli/planner_options.hpp"
#include "cli/scenario_source.hpp"
#include "core/error.hpp"
#include "core/export/flight_track.hpp"
#include "core/io/path_io.hpp"
#include "core/output_files.hpp"
#include "core/validator.hpp"
#include "pipeline/leg.hpp"
#include "pipeline/planner_factory.hpp"

namespace gmaponet::cli {

namespace {

struct PlanOptions {
  ScenarioSource source;
  PlannerCliOptions planner_options;
  std::string planner = "astar";
  std::string out_dir;
  std::string smooth = "none";  ///< trajectory stage: ipopt, nlopt or none
  std::string exports;          ///< flight formats, e.g. "csv,json,qgc,plan,geojson"
};

nlohmann::json cellJson(const core::Cell& c) {
  return {c.x, c.y, c.z};
}

int runPlan(const PlanOptions& o) {
  const std::string smooth = parseSmoother(o.smooth);
  const std::vector<core::io::FlightFormat> formats =
      o.exports.empty() ? std::vector<core::io::FlightFormat>{} : core::io::parseFlightFormats(o.exports, "--export");
  const core::Scenario scenario = o.source.resolve();
  const pipeline::PlannerOptions popts = o.planner_options.resolve();
  o.planner_options.checkFits(scenario.world.grid(), scenario.name);
  const auto planner = pipeline::makePlanner(o.planner, popts);
  const std::unique_ptr<opt::Smoother> smoother = smooth == "none" ? nullptr : opt::makeSmoother(smooth);
  pipeline::LegStages stages;
  stages.fly = smooth != "none" || !formats.empty();
  stages.smoother = smoother.get();
  stages.exports = formats;
  stages.name = scenario.name;
  const pipeline::LegResult leg = pipeline::flyLeg(scenario.world, scenario.uav, *planner,
                                                   {scenario.start, scenario.goal, 0.0, scenario.load_kg}, stages);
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
  core::OutputSet out(o.out_dir);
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
    out.add("path.csv", core::io::pathCsv(result));
    out.add("path.json", core::io::pathJson(result).dump(1) + "\n");
  }
  // The trajectory stage: the smoothed flight, the coarse path flown as planned (--smooth none), or
  // that path as the fallback of a failed smoothing (reported, never exported: pipeline/leg.hpp).
  std::string flight_line;
  if (leg.smooth) {
    const opt::SmoothResult& sr = *leg.smooth;
    summary["smoother"] = smootherJson(smooth, sr);
    std::ostringstream os;
    os.precision(4);
    os << "\n  " << sr.brief();
    if (!sr.usable() && !sr.message.empty()) os << "\n  " << sr.message;
    flight_line = os.str();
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
    for (const auto& [name, content] : leg.files) out.add(name, content);
  }
  std::vector<std::string> files = out.names();
  files.push_back("summary.json");
  summary["files"] = files;
  out.add("summary.json", summary.dump(1) + "\n");
  out.commit();

  std::cout << scenario.name << ": " << planner->name() << " " << core::toString(result.status);
  if (result) {
    std::ostringstream ms;
    ms << std::fixed << std::setprecision(1) << result.planning_ms;
    std::cout << ", length " << result.length_m << " m, " << result.waypoints_m.size() << " waypoints, " << ms.str()
              << " ms, validation " << (summary["validation"]["ok"].get<bool>() ? "ok" : "FAILED");
  } else if (!result.message.empty()) {
    std::cout << " (" << result.message << ")";
  }
  std::cout << flight_line << "\n  wrote " << o.out_dir << "/{";
  for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? "," : "") << files[i];
  std::cout << "}\n";
  return leg.flown() ? 0 : 1;
}

}  // namespace

CommandFn addPlanCommand(CLI::App& app) {
  auto opts = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan one path and write path.csv, path.json and summary.json");
  opts->source.addOptions(*cmd);
  cmd->add_option(
         "--planner", opts->planner,
         "Planner: " +
             [] {
               std::string s;
               for (const auto& n : pipeline::plannerNames()) s += (s.empty() ? "" : ", ") + n;
               return s;
             }())
      ->capture_default_str();
  opts->planner_options.addOptions(*cmd);
  cmd->add_option("--out", opts->out_dir, "Output folder")->required();
  cmd->add_option("--smooth", opts->smooth, "Trajectory stage: ipopt, nlopt or none")->capture_default_str();
  cmd->add_option("--export", opts->exports,
                  "Flight files of the trajectory: comma-separated csv, json, qgc, plan, geojson, all");
  return [opts] { return runPlan(*opts); };
}

}  // namespace gmaponet::cli
