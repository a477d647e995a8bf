// `gmaponet bench`: every planner on many problems; raw rows to CSV, a JSON summary on stdout.

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/flight_output.hpp"
#include "cli/planner_options.hpp"
#include "cli/progress.hpp"
#include "cli/scenario_source.hpp"
#include "core/builtin_scenarios.hpp"
#include "core/error.hpp"
#include "core/io/scenario_json.hpp"
#include "core/output_files.hpp"
#include "core/stop_request.hpp"
#include "experiments/bench.hpp"

namespace gmaponet::cli {

namespace {

struct BenchOptions {
  std::vector<std::string> planners{"astar"};
  std::vector<std::string> scen_files;
  std::string map_dir;
  std::vector<std::string> builtins;
  std::vector<std::string> scenario_files;
  ScenarioSource procedural;  // --procedural/--density/--moving/--map-seed
  int count = 1;
  std::size_t max_problems = 0;
  std::uint64_t sample_seed = 1;
  int repeats = 1;
  PlannerCliOptions planner_options;
  std::string smooth = "none";
  std::string out_csv;
  std::string ompl_log_dir;
  std::vector<double> checkpoints_ms{10.0, 100.0, 1000.0};
};

std::vector<experiments::BenchProblem> collectProblems(const BenchOptions& o) {
  std::vector<experiments::BenchProblem> problems;
  for (const auto& scen : o.scen_files) {
    auto p = experiments::movingAiProblems(scen, o.map_dir, o.max_problems, o.sample_seed);
    problems.insert(problems.end(), p.begin(), p.end());
  }
  std::vector<core::Scenario> scenarios;
  for (const auto& name : o.builtins) {
    try {
      scenarios.push_back(core::builtinScenario(name));
    } catch (const std::invalid_argument& e) {
      throw core::InputError("command line", "--builtin", e.what());
    }
  }
  for (const auto& file : o.scenario_files) scenarios.push_back(core::io::loadScenario(file));
  if (!o.procedural.procedural_size.empty()) {
    if (o.count < 1) throw core::InputError("command line", "--count", "must be >= 1");
    core::ProceduralSettings ps = o.procedural.proceduralSettings();
    const std::uint64_t first = ps.seed;
    for (int k = 0; k < o.count; ++k) {
      ps.seed = first + static_cast<std::uint64_t>(k);
      try {
        scenarios.push_back(core::generateProcedural(ps));
      } catch (const std::runtime_error& e) {
        throw core::InputError("command line", "--procedural", e.what());
      }
    }
  }
  auto more = experiments::scenarioProblems(scenarios);
  problems.insert(problems.end(), more.begin(), more.end());
  if (problems.empty()) {
    throw core::InputError("command line", "--scen", "give --scen, --builtin, --scenario or --procedural");
  }
  return problems;
}

int runBenchCommand(const BenchOptions& o) {
  if (o.repeats < 1) throw core::InputError("command line", "--repeat", "must be >= 1");
  experiments::BenchSettings settings;
  settings.planners = o.planners;
  settings.planner_options = o.planner_options.resolve();
  settings.repeats = o.repeats;
  settings.smoother = parseSmoother(o.smooth);
  for (std::size_t k = 0; k < o.checkpoints_ms.size(); ++k) {
    if (!(o.checkpoints_ms[k] > 0.0) || (k > 0 && !(o.checkpoints_ms[k] > o.checkpoints_ms[k - 1]))) {
      throw core::InputError("command line", "--checkpoints-ms", "must be positive and increasing");
    }
  }
  settings.checkpoints_ms = o.checkpoints_ms;
  for (const auto& name : settings.planners) (void)experiments::makePlanner(name, settings.planner_options);
  const auto problems = collectProblems(o);
  for (const auto& p : problems) o.planner_options.checkFits(p.world->grid(), p.map);

  if (!o.ompl_log_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.ompl_log_dir, ec);
    if (ec || !std::filesystem::is_directory(o.ompl_log_dir)) {
      throw core::InputError("command line", "--ompl-log", "cannot create folder '" + o.ompl_log_dir + "'");
    }
  }

  // From here on SIGINT / SIGTERM stop after the problem at hand; the results so far are written, marked incomplete.
  core::installStopHandlers();
  Progress progress("bench");
  const auto rows = experiments::runBench(problems, settings,
                                          [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  const auto summaries = experiments::summarize(rows);
  nlohmann::json out = experiments::benchJson(summaries);
  const std::size_t per_problem = settings.planners.size() * static_cast<std::size_t>(settings.repeats);
  const std::size_t problems_done = rows.size() / per_problem;
  const bool stopped = core::stopRequested() && problems_done < problems.size();
  if (stopped) {
    out["incomplete"] = {
        {"stopped_by", core::stopSignalName()}, {"problems_done", problems_done}, {"problems", problems.size()}};
  }
  // Per map as well, inside each planner's entry.
  std::map<std::string, std::vector<experiments::BenchRow>> by_map;
  for (const auto& r : rows) by_map[r.map].push_back(r);
  if (by_map.size() > 1) {
    for (const auto& [map, map_rows] : by_map) {
      for (const auto& s : experiments::summarize(map_rows)) {
        out[s.planner]["by_map"][map] = experiments::benchJson({s})[s.planner];
      }
    }
  }
  if (!o.out_csv.empty()) core::writeFileAtomic(o.out_csv, experiments::benchCsv(rows));
  if (!o.ompl_log_dir.empty()) {
    for (const auto& [name, text] : experiments::benchOmplLogs(problems, rows, settings)) {
      core::writeFileAtomic((std::filesystem::path(o.ompl_log_dir) / name).string(), text);
    }
  }
  std::cout << out.dump(2) << std::endl;
  if (stopped) {
    std::cerr << "gmaponet: bench stopped by " << core::stopSignalName() << " after " << problems_done << " of "
              << problems.size() << " problems: the results are incomplete\n";
    return core::stoppedExitCode();
  }
  bool any_solved = false;
  for (const auto& s : summaries) any_solved = any_solved || s.solved > 0;
  return any_solved ? 0 : 1;
}

}  // namespace

CommandFn addBenchCommand(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Run planners on benchmark problems; JSON summary on stdout");
  cmd->add_option("--planners", o->planners, "Comma-separated planners")->delimiter(',')->capture_default_str();
  cmd->add_option("--scen", o->scen_files, "Moving AI .scen or .3dscen file (repeatable)");
  cmd->add_option("--map-dir", o->map_dir, "Folder of the maps named in --scen (default: the scenario's folder)");
  cmd->add_option("--builtin", o->builtins, "Built-in scenarios, comma-separated")->delimiter(',');
  cmd->add_option("--scenario", o->scenario_files, "Scenario JSON files (repeatable)");
  cmd->add_option("--procedural", o->procedural.procedural_size, "Procedural maps of WxH or WxHxD cells");
  cmd->add_option("--count", o->count, "Procedural: number of maps (seeds map-seed, map-seed+1, …)")
      ->capture_default_str();
  cmd->add_option("--density", o->procedural.density, "Procedural: fraction of blocked cells")->capture_default_str();
  cmd->add_option("--moving", o->procedural.moving, "Procedural: moving obstacles per map")->capture_default_str();
  cmd->add_option("--map-seed", o->procedural.map_seed, "Procedural: seed of the first map")->capture_default_str();
  cmd->add_option("--max-problems", o->max_problems, "Seeded sample of N problems per --scen file (0: all)");
  cmd->add_option("--sample-seed", o->sample_seed, "Seed of the --max-problems sample")->capture_default_str();
  cmd->add_option("--repeat", o->repeats, "Runs per problem (seed, seed+1, …)")->capture_default_str();
  o->planner_options.addOptions(*cmd);
  cmd->add_option(
         "--smooth", o->smooth,
         "Trajectory stage of every solved run: ipopt, nlopt or none (a run whose smoothing fails is not solved)")
      ->capture_default_str();
  cmd->add_option("--out", o->out_csv, "CSV file with one row per planner, problem and run");
  cmd->add_option("--checkpoints-ms", o->checkpoints_ms,
                  "Times at which path lengths are read off each run's progress, ms")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--ompl-log", o->ompl_log_dir,
                  "Folder for OMPL benchmark logs, one per problem (ompl_benchmark_statistics reads them)");
  return [o] { return runBenchCommand(*o); };
}

}  // namespace gmaponet::cli
