// `gmaponet experiment`: the paper's tables and figures as a study over seeds (study/).
// This file only parses options; the run list, the runs and the aggregation live in study/.

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/rl_env_options.hpp"
#include "cli/seed_options.hpp"
#include "core/error.hpp"
#include "core/stop_request.hpp"
#include "rl/trainer.hpp"
#include "study/study.hpp"
#include "study/study_report.hpp"
#include "study/study_runner.hpp"

namespace gmaponet::cli {

namespace {

struct ExperimentOptions {
  std::string presets;
  RlEnvOptions env;
  std::string algos;
  std::string seeds = "1";
  std::string observation = "paper";
  std::string ne;
  int episodes = 0;
  int eval_episodes = 20;
  bool list_units = false;
  std::string shard;
  int resume_every = 50;
  std::string out_dir;
};

// The named algorithm lists of a custom study, and any comma-separated list of names.
std::vector<std::string> algorithmList(const std::string& text) {
  if (text == "ablation") return {"grpo", "gat_grpo", "mha_grpo", "gmaponet"};
  if (text == "attention") return {"self_grpo", "inter_grpo", "pos_grpo", "gat_grpo", "mha_grpo", "gmaponet"};
  if (text == "baselines") return {"gmaponet", "grpo", "ppo", "trpo", "a3c", "dqn"};
  if (text == "all") {
    std::vector<std::string> names;
    for (const auto& a : rl::presets()) names.push_back(a.name);
    return names;
  }
  std::vector<std::string> names;
  std::stringstream ss(text);
  for (std::string name; std::getline(ss, name, ',');) names.push_back(name);
  if (names.empty() || text.back() == ',') {
    throw core::InputError("command line", "--algos",
                           "expected ablation, attention, baselines, all or a list like grpo,gmaponet");
  }
  return names;
}

template <typename F>
auto option(const char* name, F&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", name, e.what());
  }
}

study::StudySpec studySpec(const ExperimentOptions& o) {
  using core::InputError;
  study::StudySpec spec;
  spec.seeds = option("--seeds", [&] { return study::parseSeedList(o.seeds); });
  spec.observation = option("--observation", [&] { return rl::parseObservationMode(o.observation); });
  if (o.eval_episodes < 1) throw InputError("command line", "--eval-episodes", "must be >= 1");
  spec.eval_episodes = o.eval_episodes;
  if (!o.presets.empty()) {
    if (o.env.given() || !o.algos.empty()) {
      throw InputError("command line", "--preset", "a preset fixes the environment and algorithms; drop --env/--algos");
    }
    if (o.episodes != 0) throw InputError("command line", "--episodes", "with --preset, give the checkpoints as --ne");
    spec.presets = option("--preset", [&] { return study::parsePresetList(o.presets); });
    if (!o.ne.empty()) spec.ne = option("--ne", [&] { return study::parseNeList(o.ne); });
  } else {
    if (!o.env.given()) throw InputError("command line", "--preset", "give --preset LIST, or --env and --algos");
    if (o.algos.empty()) throw InputError("command line", "--algos", "a study without --preset needs --algos");
    spec.custom_source = o.env.resolve();
    spec.custom_algorithms = algorithmList(o.algos);
    if (o.episodes != 0 && !o.ne.empty()) throw InputError("command line", "--episodes", "give --episodes or --ne");
    if (o.episodes < 0) throw InputError("command line", "--episodes", "must be >= 1");
    if (o.episodes > 0) spec.ne = {o.episodes};
    if (!o.ne.empty()) spec.ne = option("--ne", [&] { return study::parseNeList(o.ne); });
  }
  const std::vector<study::RunSpec> runs = option("--algos", [&] { return study::expandRuns(spec); });
  // Every run's settings are checked before the first one trains: bad input costs no training.
  for (const auto& run : runs) {
    if (run.isApf()) continue;
    try {
      (void)rl::Trainer(run.trainerSettings(), run.source);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", spec.custom_source ? "--env/--algos" : "--preset",
                       run.algorithm + ": " + e.what());
    }
  }
  return spec;
}

int runExperiment(const ExperimentOptions& o) {
  const study::StudySpec spec = studySpec(o);
  const std::vector<study::RunSpec> runs = study::expandRuns(spec);
  study::StudyRunOptions run_options;
  if (!o.shard.empty()) run_options.shard = option("--shard", [&] { return sweep::parseShard(o.shard); });
  if (o.resume_every < 0) throw core::InputError("command line", "--resume-every", "must be >= 0");
  run_options.resume_every_episodes = o.resume_every;
  if (o.list_units) {
    for (std::size_t i : sweep::shardUnits(runs.size(), run_options.shard))
      std::cout << i << '\t' << runs[i].id() << '\n';
    return 0;
  }
  if (o.out_dir.empty()) throw core::InputError("command line", "--out", "is required (the study folder)");
  const std::filesystem::path out(o.out_dir);
  std::unique_ptr<Progress> progress;
  std::string current;
  std::size_t index = 0;
  const auto show = [&](const study::RunSpec& run, int episodes, int total) {
    if (run.id() != current) {
      current = run.id();
      ++index;
      progress = std::make_unique<Progress>("run " + std::to_string(index) + " " + current);
    }
    progress->update(static_cast<std::size_t>(episodes), static_cast<std::size_t>(total));
  };
  // From here on SIGINT / SIGTERM stop the study after the training batch at hand (its run saves its
  // state; running the command again resumes it); the finished runs are reported, marked incomplete.
  core::installStopHandlers();
  const study::StudyRun done = study::runStudy(spec, out, run_options, show);
  progress.reset();
  nlohmann::json resumed = nlohmann::json::object();  // run id -> episodes its earlier attempt had trained
  for (const auto& [id, episodes] : done.resumed) resumed[id] = episodes;
  nlohmann::json summary = {{"out", out.string()},
                            {"runs", done.runs},
                            {"executed", done.executed},
                            {"resumed", resumed},
                            {"observation", rl::toString(spec.observation)},
                            {"seeds", spec.seeds}};
  std::string incomplete;
  if (done.stopped) {
    summary["incomplete"] = {{"stopped_by", core::stopSignalName()}, {"runs_done", done.finished}, {"runs", done.runs}};
    incomplete = "stopped by " + std::string(core::stopSignalName()) + " after " + std::to_string(done.finished) +
                 " of " + std::to_string(done.runs) +
                 " runs; these results cover the finished runs only (the same "
                 "command resumes the study)";
  }
  const auto finish = [&] {
    std::cout << summary.dump() << std::endl;
    if (!done.stopped) return 0;
    std::cerr << "gmaponet: experiment " << incomplete << "\n";
    return core::stoppedExitCode();
  };
  if (!o.shard.empty()) {
    // A shard writes its runs only; `gmaponet merge` writes the study's reports from all shards.
    summary["shard"] = run_options.shard.toString();
    summary["of_runs"] = runs.size();
    return finish();
  }
  if (done.finished > 0) {
    study::writeStudyReport(spec, done.rows, out, incomplete);
    for (const auto& c : study::evaluateClaims(spec, done.rows)) summary["claims"][c.claim.id] = toString(c.verdict);
  }
  return finish();
}

}  // namespace

CommandFn addExperimentCommand(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "Regenerate the paper's tables and figures over seeds: --preset table1,table2,table3,fig9,fig10 (or a custom "
      "--env/--algos study); writes DIR/runs/<run>/, DIR/runs.csv, results.csv, results.md and claims.md. Runs "
      "already finished in DIR are reused; a run killed mid-training resumes from its last saved state.");
  cmd->add_option("--preset", o->presets,
                  "table1 (ablation), table2 (RL algorithms), table3 (FRV/OASR vs APF) on paper-flight-coarse; fig9 "
                  "/ fig10 (attention variants on paper-2d / paper-3d); a comma-separated list runs several");
  o->env.addOptions(*cmd, false);
  cmd->add_option(
      "--algos", o->algos,
      "Custom study: ablation, attention, baselines, all, or a list a,b,c (with --env; add apf for the benchmark)");
  addSeedListOption(*cmd, o->seeds, "Seeds of every run");
  cmd->add_option("--observation", o->observation,
                  "paper (only the paper's state, straight-line shaping) or full (ours, with map-derived features)")
      ->capture_default_str();
  cmd->add_option("--ne", o->ne, "Checkpoints NE of every training run (default 100,300,500)");
  cmd->add_option("--episodes", o->episodes, "Custom study: training episodes (one checkpoint)");
  cmd->add_option("--eval-episodes", o->eval_episodes,
                  "Greedy evaluation episodes per checkpoint (a fixed map: later and later start times)")
      ->capture_default_str();
  cmd->add_flag("--list-units,--list", o->list_units,
                "Print the units of work, the runs (index, tab, run id; only the shard's with --shard), and exit "
                "(--list: deprecated alias)");
  cmd->add_option("--shard", o->shard,
                  "Run only the units whose index is I modulo N (I/N, 0 <= I < N), into a folder shards may share; "
                  "`gmaponet merge DIR` then writes the reports");
  cmd->add_option("--resume-every", o->resume_every,
                  "Save a training run's state every this many episodes, so that a killed run resumes there (0: at "
                  "its checkpoints only)")
      ->capture_default_str();
  cmd->add_option("--out", o->out_dir, "Study folder (required unless --list-units)");
  return [o] { return runExperiment(*o); };
}

}  // namespace gmaponet::cli
