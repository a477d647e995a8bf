// `gmaponet merge DIR [MORE...]`: the reports of a sharded sweep from its unit folders
// (experiments/sweep.hpp); the same files the unsharded command writes.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "experiments/bench_sweep.hpp"
#include "experiments/study_report.hpp"
#include "experiments/study_runner.hpp"
#include "experiments/sweep.hpp"

namespace gmaponet::cli {

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
};

int mergeExperiment(const std::vector<std::filesystem::path>& dirs) {
  const auto [spec, rows] = experiments::mergeStudy(dirs);
  const std::filesystem::path& out = dirs.front();
  experiments::writeStudyReport(spec, rows, out);
  nlohmann::json summary = {{"out", out.string()},
                            {"command", "experiment"},
                            {"runs", experiments::expandRuns(spec).size()},
                            {"sweep", experiments::studyFingerprint(spec).hash()},
                            {"observation", rl::toString(spec.observation)},
                            {"seeds", spec.seeds}};
  for (const auto& c : experiments::evaluateClaims(spec, rows)) summary["claims"][c.claim.id] = toString(c.verdict);
  std::cout << summary.dump() << std::endl;
  return 0;
}

int mergeBench(const std::vector<std::filesystem::path>& dirs) {
  experiments::SweepFingerprint sweep;
  const std::vector<experiments::BenchRow> rows = experiments::mergeBench(dirs, &sweep);
  experiments::writeBenchReport(rows, dirs.front());
  // What the unsharded bench prints.
  std::cout << experiments::benchSummaryJson(rows).dump(2) << std::endl;
  return 0;
}

int runMerge(const MergeOptions& o) {
  std::vector<std::filesystem::path> dirs(o.dirs.begin(), o.dirs.end());
  for (const auto& d : dirs) {
    if (!std::filesystem::is_directory(d)) throw core::InputError(d.string(), "", "not a folder");
  }
  std::string command;
  for (const auto& d : dirs) {
    const std::string c = experiments::sweepCommand(d);
    if (c.empty()) continue;
    if (!command.empty() && c != command)
      throw core::InputError(d.string(), "", "holds " + c + " units, the others " + command + " units");
    command = c;
  }
  if (command == "experiment") return mergeExperiment(dirs);
  if (command == "bench") return mergeBench(dirs);
  throw core::InputError(dirs.front().string(), "",
                         "no finished unit found (an experiment's DIR/runs/<id>/run.json or a bench's "
                         "DIR/units/<id>/unit.json)");
}

}  // namespace

CommandFn addMergeCommand(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Write the reports of a sharded experiment or bench (run with --shard I/N) from its unit folders: the same "
      "files the unsharded command writes. Refuses (exit 2) units of different sweeps, units found twice and "
      "missing units, naming them.");
  cmd->add_option("dirs", o->dirs,
                  "The sweep's output folder (the reports go here), then any further folders holding units of the "
                  "same sweep (shards that did not share a filesystem)")
      ->required()
      ->expected(1, -1);
  return [o] { return runMerge(*o); };
}

}  // namespace gmaponet::cli
