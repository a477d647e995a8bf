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
#include "pipeline/bench.hpp"
#include "pipeline/bench_sweep.hpp"
#include "sweep/sweep.hpp"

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
  // Units of work (pipeline/bench_sweep.hpp).
  std::string out_dir;
  std::string shard;
  bool list_units = false;
};

// The options that decide the problems and the runs, as given: a bench sweep's fingerprint.
nlohmann::json sweepOptions(const BenchOptions& o) {
  const auto& p = o.planner_options;
  return {{"scen", o.scen_files},
          {"map_dir", o.map_dir},
          {"builtin", o.builtins},
          {"scenario", o.scenario_files},
          {"procedural", o.procedural.procedural_size},
          {"count", o.count},
          {"density", o.procedural.density},
          {"moving", o.procedural.moving},
          {"map_seed", o.procedural.map_seed},
          {"max_problems", o.max_problems},
          {"sample_seed", o.sample_seed},
          {"connectivity", p.connectivity},
          {"time_budget_ms", p.time_budget_ms},
          {"seed", p.seed},
          {"ignore_movers", p.ignore_movers},
          {"policy", p.policy_dir},
          {"observation", p.observation},
          {"checkpoints_ms", o.checkpoints_ms}};
}

std::vector<pipeline::BenchProblem> collectProblems(const BenchOptions& o) {
  std::vector<pipeline::BenchProblem> problems;
  for (const auto& scen : o.scen_files) {
    auto p = pipeline::movingAiProblems(scen, o.map_dir, o.max_problems, o.sample_seed);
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
  auto more = pipeline::scenarioProblems(scenarios);
  problems.insert(problems.end(), more.begin(), more.end());
  if (problems.empty()) {
    throw core::InputError("command line", "--scen", "give --scen, --builtin, --scenario or --procedural");
  }
  return problems;
}

int runBenchCommand(const BenchOptions& o) {
  if (o.repeats < 1) throw core::InputError("command line", "--repeat", "must be >= 1");
  pipeline::BenchSettings settings;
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
  for (const auto& name : settings.planners) (void)pipeline::makePlanner(name, settings.planner_options);
  const auto problems = collectProblems(o);
  for (const auto& p : problems) o.planner_options.checkFits(p.world->grid(), p.map);
  const std::vector<pipeline::BenchUnit> units = pipeline::benchUnits(problems, settings);
  sweep::Shard shard;
  if (!o.shard.empty()) {
    try {
      shard = sweep::parseShard(o.shard);
    } catch (const std::invalid_argument& e) {
      throw core::InputError("command line", "--shard", e.what());
    }
    if (o.out_dir.empty() && !o.list_units)
      throw core::InputError("command line", "--shard", "needs --out-dir DIR (the folder the shards share)");
  }
  if (o.list_units) {
    for (std::size_t i : sweep::shardUnits(units.size(), shard)) std::cout << i << '\t' << units[i].id << '\n';
    return 0;
  }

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
  const auto show = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  std::vector<pipeline::BenchRow> rows;
  if (o.out_dir.empty()) {
    rows = pipeline::runBench(problems, settings, show);
  } else {
    const auto sweep = pipeline::benchFingerprint(sweepOptions(o), problems, settings, units);
    const auto run = pipeline::runBenchSweep(problems, settings, units, sweep, shard, o.out_dir, show);
    rows = run.rows;
    if (core::stopRequested() && run.finished < run.units) {
      // The units finished so far are in DIR/units; run the same command again for the rest.
      std::cout << nlohmann::json{{"out", o.out_dir},
                                  {"incomplete",
                                   {{"stopped_by", core::stopSignalName()},
                                    {"units_done", run.finished},
                                    {"units", run.units}}}}
                       .dump()
                << std::endl;
      std::cerr << "gmaponet: bench stopped by " << core::stopSignalName() << " after " << run.finished << " of "
                << run.units << " units: run it again to finish\n";
      return core::stoppedExitCode();
    }
    if (!o.shard.empty()) {
      // A shard writes its units only; `gmaponet merge DIR` writes bench.csv and summary.json.
      std::cout << nlohmann::json{{"out", o.out_dir},         {"shard", shard.toString()}, {"units", run.units},
                                  {"of_units", units.size()}, {"executed", run.executed},  {"sweep", sweep.hash()}}
                       .dump()
                << std::endl;
      return 0;
    }
    pipeline::writeBenchReport(rows, o.out_dir);
  }
  const auto summaries = pipeline::summarize(rows);
  nlohmann::json out = pipeline::benchSummaryJson(rows);
  const std::size_t per_problem = settings.planners.size() * static_cast<std::size_t>(settings.repeats);
  const std::size_t problems_done = rows.size() / per_problem;
  const bool stopped = core::stopRequested() && problems_done < problems.size();
  if (stopped) {
    out["incomplete"] = {
        {"stopped_by", core::stopSignalName()}, {"problems_done", problems_done}, {"problems", problems.size()}};
  }
  if (!o.out_csv.empty()) core::writeFileAtomic(o.out_csv, pipeline::benchCsv(rows));
  if (!o.ompl_log_dir.empty()) {
    for (const auto& [name, text] : pipeline::benchOmplLogs(problems, rows, settings)) {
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
  cmd->add_option("--out-dir", o->out_dir,
                  "Run as units of work (one map x planner x repeat each) in DIR/units/<id>/, reusing finished ones; "
                  "writes DIR/bench.csv and DIR/summary.json (unless --shard)");
  cmd->add_option("--shard", o->shard,
                  "With --out-dir: run only the units whose index is I modulo N (I/N); `gmaponet merge DIR` then "
                  "writes the reports");
  cmd->add_flag("--list-units", o->list_units, "Print the units (index, tab, id; the shard's with --shard) and exit");
  return [o] { return runBenchCommand(*o); };
}

}  // namespace gmaponet::cli
