// `gmaponet plan`: one scenario, one planner, path files and a summary.

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/flight_output.hpp"
#include "cli/plan_run.hpp"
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

int runPlan(const PlanOptions& o) {
  parseSmoother(o.smooth);  // the options are judged before any file is read
  const std::vector<core::io::FlightFormat> formats =
      o.exports.empty() ? std::vector<core::io::FlightFormat>{} : core::io::parseFlightFormats(o.exports, "--export");
  const core::Scenario scenario = o.source.resolve();
  PlanRun run = runPlanQuery(scenario, o.planner, o.planner_options, o.smooth, formats);
  const pipeline::LegResult& leg = run.leg;
  const core::PlanResult& result = leg.plan;
  nlohmann::json& summary = run.summary;
  core::OutputSet out(o.out_dir);
  if (result) {
    out.add("path.csv", core::io::pathCsv(result));
    out.add("path.json", core::io::pathJson(result).dump(1) + "\n");
  }
  if (leg.hasFlight()) {
    for (const auto& [name, content] : leg.files) out.add(name, content);
  }
  std::vector<std::string> files = out.names();
  files.push_back("summary.json");
  summary["files"] = files;
  out.add("summary.json", summary.dump(1) + "\n");
  out.commit();

  std::cout << scenario.name << ": " << run.planner << " " << core::toString(result.status);
  if (result) {
    std::ostringstream ms;
    ms << std::fixed << std::setprecision(1) << result.planning_ms;
    std::cout << ", length " << result.length_m << " m, " << result.waypoints_m.size() << " waypoints, " << ms.str()
              << " ms, validation " << (summary["validation"]["ok"].get<bool>() ? "ok" : "FAILED");
  } else if (!result.message.empty()) {
    std::cout << " (" << result.message << ")";
  }
  std::cout << run.flight_line << "\n  wrote " << o.out_dir << "/{";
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
