#pragma once
/// @file A benchmark as a sweep of units (sweep/sweep.hpp): each unit (one map × planner ×
/// repeat, pipeline::BenchUnit) writes DIR/units/<id>/unit.json; shards share DIR; a merge writes
/// the CSV and summary the unsharded benchmark writes.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/bench.hpp"
#include "sweep/sweep.hpp"

namespace gmaponet::pipeline {

/// The sweep a benchmark is: command "bench"; options: `cli_options` (what decides the problems and
/// the runs, as given), the settings' planners, repeats and smoother, the problem list's digest, and
/// the unit count and the digest of the unit ids.
sweep::SweepFingerprint benchFingerprint(const nlohmann::json& cli_options, const std::vector<BenchProblem>& problems,
                                         const BenchSettings& settings, const std::vector<BenchUnit>& units);

/// What runBenchSweep did.
struct BenchSweepRun {
  std::vector<BenchRow> rows;  ///< of the shard's units, in benchmark order
  std::size_t units = 0;       ///< units of the shard
  std::size_t executed = 0;    ///< of which run now (the others were found finished, same sweep)
  std::size_t finished = 0;    ///< units finished now or before (fewer than `units` after a stop request)
};

/// Runs the shard's units that `dir` does not hold finished for this sweep. Each unit works in its
/// staging folder and is renamed into DIR/units/<id>/ when done (unit.json: rows and stamp); the unit
/// list is written once to DIR/units/.list-<fingerprint>.json for merge to name missing units.
/// After a stop request (core::stopRequested) the units finished so far are kept; the rest are not
/// written and the rows hold the finished units only.
BenchSweepRun runBenchSweep(const std::vector<BenchProblem>& problems, const BenchSettings& settings,
                            const std::vector<BenchUnit>& units, const sweep::SweepFingerprint& sweep,
                            const sweep::Shard& shard, const std::filesystem::path& dir,
                            const BenchProgress& progress = {});

/// The rows of a whole benchmark from the unit folders in `dirs`, in benchmark order, after
/// collectSweep's checks. Throws core::InputError (one message) as collectSweep does.
std::vector<BenchRow> mergeBench(const std::vector<std::filesystem::path>& dirs,
                                 sweep::SweepFingerprint* sweep = nullptr);

/// Writes DIR/bench.csv (benchCsv) and DIR/summary.json (benchSummaryJson, as printed), each atomically.
void writeBenchReport(const std::vector<BenchRow>& rows, const std::filesystem::path& dir);

}  // namespace gmaponet::pipeline
