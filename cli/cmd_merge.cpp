// `gmaponet merge DIR [MORE...]`: the reports of a sharded sweep from its unit folders
// (sweep/sweep.hpp); the same files the unsharded command writes.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "pipeline/bench_sweep.hpp"
#include "study/study_report.hpp"
#include "study/study_runner.hpp"
#include "sweep/sweep.hpp"

namespace gmaponet::cli {

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
};

int mergeExperiment(const std::vector<std::filesystem::path>& dirs) {
  const auto [spec, rows] = study::mergeStudy(dirs);
  const std::filesystem::path& out = dirs.front();
  study::writeStudyReport(spec, rows, out);
  nlohmann::json summary = {{"out", out.string()},
                            {"command", "experiment"},
                            {"runs", study::expandRuns(spec).size()},
                            {"sweep", study::studyFingerprint(spec).hash()},
                            {"observation", rl::toString(spec.observation)},
                            {"seeds", spec.seeds}};
  for (const auto& c : study::evaluateClaims(spec, rows)) summary["claims"][c.claim.id] = toString(c.verdict);
  std::cout << summary.dump() << std::endl;
  return 0;
}

int mergeBench(const std::vector<std::filesystem::path>& dirs) {
  sweep::SweepFingerprint sweep;
  const std::vector<pipeline::BenchRow> rows = pipeline::mergeBench(dirs, &sweep);
  pipeline::writeBenchReport(rows, dirs.front());
  // What the unsharded bench prints.
  std::cout << pipeline::benchSummaryJson(rows).dump(2) << std::endl;
  return 0;
}

int runMerge(const MergeOptions& o) {
  std::vector<std::filesystem::path> dirs(o.dirs.begin(), o.dirs.end());
  for (const auto& d : dirs) {
    if (!std::filesystem::is_directory(d)) throw core::InputError(d.string(), "", "not a folder");
  }
  std::string command;
  for (const auto& d : dirs) {
    const std::string c = sweep::sweepCommand(d);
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
