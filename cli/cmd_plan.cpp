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
#include "experiments/bench.hpp"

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

nlohmann::json cellJson(const core::Cell& c) { return {c.x, c.y, c.z}; }

int runPlan(const PlanOptions& o) {
  const std::string smooth = parseSmoother(o.smooth);
  const std::vector<core::io::FlightFormat> formats =
      o.exports.empty() ? std::vector<core::io::FlightFormat>{} : core::io::parseFlightFormats(o.exports, "--export");
  const core::Scenario scenario = o.source.resolve();
  const experiments::PlannerOptions popts = o.planner_options.resolve();
  o.planner_options.checkFits(scenario.world.grid(), scenario.name);
  const auto planner = experiments::makePlanner(o.planner, popts);
  const core::PlanResult result = planner->plan(scenario.world, {scenario.start, scenario.goal});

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
    const std::vector<double> times =
        scenario.world.hasMovers() ? core::planTimes(result, scenario.world) : result.times_s;
    const core::ValidationReport report = core::validatePath(scenario.world, result.waypoints_m, times);
    nlohmann::json violations = nlohmann::json::array();
    for (const auto& v : report.violations) {
      violations.push_back({{"kind", core::toString(v.kind)}, {"segment", v.segment}, {"what", v.what}});
    }
    summary["validation"] = {{"ok", report.ok()},
                             {"violations", violations},
                             {"min_static_clearance_m", report.min_static_clearance_m},
                             {"timed", !times.empty()}};
    out.add("path.csv", core::io::pathCsv(result));
    out.add("path.json", core::io::pathJson(result).dump(1) + "\n");
  }
  // The trajectory stage: the smoothed flight, or the coarse path flown as planned (--smooth none).
  bool flight_ok = true;
  std::string flight_line;
  if (result && (smooth != "none" || !formats.empty())) {
    core::Trajectory flight;
    if (smooth != "none") {
      const auto smoother = opt::makeSmoother(smooth);
      const opt::SmoothQuery query{result.waypoints_m, core::planTimes(result, scenario.world), scenario.load_kg, 0.0};
      const opt::SmoothResult sr = smoother->smooth(scenario.world, scenario.uav, query);
      summary["smoother"] = smootherJson(smooth, sr);
      flight_ok = sr.usable();
      std::ostringstream os;
      os.precision(4);
      os << "\n  " << sr.brief();
      if (!flight_ok && !sr.message.empty()) os << "\n  " << sr.message;
      flight_line = os.str();
      if (flight_ok) flight = sr.trajectory;
    } else {
      flight = core::flyAsPlanned(result, scenario.world, scenario.load_kg);
    }
    if (flight_ok) {
      const core::ValidationReport report = core::validateTrajectory(scenario.world, flight, scenario.uav);
      summary["trajectory"] = {{"source", smooth == "none" ? "as-planned" : smooth},
                               {"flight_time_s", flight.duration()},
                               {"length_m", flight.length()},
                               {"waypoints", flight.positions_m.size()},
                               {"objective", objectiveJson(core::evaluateObjective(flight, scenario.uav))},
                               {"validation", validationJson(report)}};
      if (!formats.empty()) {
        addFlightFiles(out, core::io::makeFlightTrack(flight, scenario.world, scenario.uav, scenario.name), formats);
      }
    }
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
    std::cout << ", length " << result.length_m << " m, " << result.waypoints_m.size() << " waypoints, "
              << ms.str() << " ms, validation " << (summary["validation"]["ok"].get<bool>() ? "ok" : "FAILED");
  } else if (!result.message.empty()) {
    std::cout << " (" << result.message << ")";
  }
  std::cout << flight_line << "\n  wrote " << o.out_dir << "/{";
  for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? "," : "") << files[i];
  std::cout << "}\n";
  return result && flight_ok ? 0 : 1;
}

}  // namespace

CommandFn addPlanCommand(CLI::App& app) {
  auto opts = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan one path and write path.csv, path.json and summary.json");
  opts->source.addOptions(*cmd);
  cmd->add_option("--planner", opts->planner, "Planner: " + [] {
    std::string s;
    for (const auto& n : experiments::plannerNames()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }())->capture_default_str();
  opts->planner_options.addOptions(*cmd);
  cmd->add_option("--out", opts->out_dir, "Output folder")->required();
  cmd->add_option("--smooth", opts->smooth, "Trajectory stage: ipopt, nlopt or none")->capture_default_str();
  cmd->add_option("--export", opts->exports,
                  "Flight files of the trajectory: comma-separated csv, json, qgc, plan, geojson, all");
  return [opts] { return runPlan(*opts); };
}

}  // namespace gmaponet::cli
