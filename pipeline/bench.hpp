#pragma once
/// @file The planner benchmark: many problems, every planner, each path re-checked by the validator
/// and compared against an optimum. Raw rows go to CSV; the summary is computed from the rows.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "core/uav.hpp"
#include "pipeline/planner_factory.hpp"

namespace gmaponet::pipeline {

/// One benchmark problem.
struct BenchProblem {
  std::string map;  ///< map or scenario name
  std::shared_ptr<const core::World> world;
  core::Cell start;
  core::Cell goal;
  std::optional<double> published_optimum_m;  ///< the benchmark file's own optimum, metres
  int line = 0;                               ///< line in the scenario file (0 when none)
  core::UavParams uav;                        ///< vehicle of the trajectory stage (the scenario's, else defaults)
  double load_kg = 0.0;                       ///< payload of the trajectory stage
};

/// Problems of a Moving AI `.scen` / `.3dscen`. Maps are looked up by file name in `map_dir`
/// (empty: the scenario file's folder) and loaded once each. With `max_problems` > 0, a seeded
/// uniform sample of that many problems is taken. Throws core::InputError on bad files.
std::vector<BenchProblem> movingAiProblems(const std::string& scen_path, const std::string& map_dir,
                                           std::size_t max_problems, std::uint64_t seed);

/// One problem per scenario (its start and goal).
std::vector<BenchProblem> scenarioProblems(const std::vector<core::Scenario>& scenarios);

/// Benchmark options.
struct BenchSettings {
  std::vector<std::string> planners = {"astar"};
  PlannerOptions planner_options;
  int repeats = 1;  ///< runs per problem and planner; run r uses seed planner_options.seed + r
  /// Trajectory stage of every solved run: "none" (plan and check the path only), "ipopt" or "nlopt".
  /// A run whose smoothing fails is not solved (pipeline/leg.hpp has the rule).
  std::string smoother = "none";

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Times at which each run's path length is read off its progress (the anytime curve OMPL's
  /// Planner Arena plots), milliseconds, increasing.
  std::vector<double> checkpoints_ms = {10.0, 100.0, 1000.0};
};

/// One run of one planner on one problem.
struct BenchRow {
  std::string planner;
  std::string map;
  std::size_t problem = 0;
  int run = 0;
  core::Cell start;
  core::Cell goal;
  double optimal_length_m = 0.0;
  std::string optimum_source;  ///< "scenario" (published) or "astar" (exact A*, same connectivity)
  std::string status;
  bool solved = false;  ///< Success and the validator found nothing
  bool valid = false;   ///< the validator found nothing (meaningful when a path came back)
  double length_m = 0.0;
  double time_ms = 0.0;
  double min_clearance_m = 0.0;
  std::optional<double> iterations;
  std::optional<double> tree_size;
  std::optional<double> expansions;
  std::string smoother_status;  ///< opt::SmoothStatus name when smoothing ran, else empty
  std::string flight;           ///< pipeline::FlightSource name of the flight when smoothing ran
  double F = 0.0;               ///< eq 32 of the flight when smoothing ran (the fallback's when it failed)
  double smooth_ms = 0.0;       ///< smoother setup + solve time
  /// Solved runs: when the planner first held a path, ms (its first progress sample; time_ms for
  /// planners that produce one path). Never more than time_ms.
  std::optional<double> first_solution_ms;
  /// Per BenchSettings::checkpoints_ms: the length of the path held at that time (unset before the
  /// first one, and for runs not solved), metres; non-increasing.
  struct LengthAt {
    double time_ms = 0.0;
    std::optional<double> length_m;
  };
  std::vector<LengthAt> length_at;
  /// Solved runs: the planner's progress (planners that produce one path: one sample at time_ms).
  std::vector<core::ProgressSample> progress;
  std::uint64_t seed = 0;  ///< the seed of the run
};

/// Length of the path a run held at `time_ms` (unset before its first path), from its progress.
std::optional<double> lengthAt(const std::vector<core::ProgressSample>& progress, double time_ms);

/// Per-planner summary over the rows.
struct BenchSummary {
  std::string planner;
  std::size_t problems = 0;  ///< runs
  std::size_t solved = 0;
  std::size_t invalid = 0;  ///< paths returned as Success that the validator rejected
  double success_rate = 0.0;
  double mean_length_ratio = 0.0;     ///< mean of length / optimal over solved runs
  double max_rel_length_error = 0.0;  ///< max of |length − optimal| / optimal over solved runs
  double median_time_ms = 0.0;
  double mean_time_ms = 0.0;
  double mean_min_clearance_m = 0.0;      ///< over solved runs
  std::string optimum_source;             ///< optimum of the ratios: "scenario", "astar" or both ("astar+scenario")
  std::optional<double> mean_iterations;  ///< over all runs, for planners that count iterations (OMPL, APF)
  std::optional<double> mean_tree_size;   ///< over all runs, for tree planners (OMPL)
  /// With a trajectory stage: runs whose smoothing failed, and the mean eq 32 F and smoother time
  /// over solved runs.
  std::optional<std::size_t> smoothing_failed;
  std::optional<double> mean_F;
  std::optional<double> mean_smooth_ms;
  double median_first_solution_ms = 0.0;  ///< over solved runs
  double mean_first_solution_ms = 0.0;    ///< over solved runs
  /// The anytime curve, one entry per checkpoint.
  struct AtTime {
    double time_ms = 0.0;
    std::size_t solved = 0;          ///< solved runs that held a path by then
    double success_rate = 0.0;       ///< solved / runs
    double mean_length_ratio = 0.0;  ///< mean of length then / optimal over those runs
  };
  std::vector<AtTime> at;
};

/// Progress: (runs done, runs in total).
using BenchProgress = std::function<void(std::size_t, std::size_t)>;

/// Runs every planner on every problem through the leg pipeline (pipeline::flyLeg). The optimum of a problem is its
/// published one when the connectivity is the benchmark's (8 in 2D, 26 in 3D) and the world is static; otherwise exact
/// A* with the same connectivity (space–time A* with moving obstacles) is run once per problem.
/// Stops before the next problem when core::stopRequested() (SIGINT / SIGTERM): the rows returned then
/// cover the problems done, each with every planner and run.
std::vector<BenchRow> runBench(const std::vector<BenchProblem>& problems, const BenchSettings& settings,
                               const BenchProgress& progress = {});

std::vector<BenchSummary> summarize(const std::vector<BenchRow>& rows);
std::string benchCsv(const std::vector<BenchRow>& rows);
/// {"<planner>": {problems, solved, success_rate, mean_length_ratio, …, "at_ms": {"10": {…}, …}}, …}
nlohmann::json benchJson(const std::vector<BenchSummary>& summaries);

/// The runs of each problem as one experiment in OMPL's benchmark log format (baselines/
/// ompl_benchmark_log.hpp), one log per problem as OMPL's tools expect: {file name, text}.
/// Per run: time, solved, status, best cost (the length), length ratio, first solution time,
/// iterations, graph states, seed; progress: "best cost" every `progress_period_ms` from 0 to the
/// time used (what ompl::tools::Benchmark samples), "inf" before the first path.
std::vector<std::pair<std::string, std::string>> benchOmplLogs(const std::vector<BenchProblem>& problems,
                                                               const std::vector<BenchRow>& rows,
                                                               const BenchSettings& settings,
                                                               double progress_period_ms = 10.0);
// --- Units of work (sweep/sweep.hpp): sharded benchmarks -------------------------------------

/// One unit of a benchmark: run `run` (seed + run) of one planner on every problem of one map, with
/// one planner object (as in runBench, planners keep search memory between a unit's queries).
struct BenchUnit {
  std::string map;
  std::size_t planner = 0;            ///< index into BenchSettings::planners
  int run = 0;                        ///< 0 .. repeats-1
  std::vector<std::size_t> problems;  ///< indices into the problem list, ascending
  std::string id;                     ///< "<map>.<planner>.r<run>", path-safe; unique in the list
};

/// The units, in order: maps in the order they first appear among the problems, then planners in
/// settings order, then runs ascending. Throws std::invalid_argument when the settings are invalid.
std::vector<BenchUnit> benchUnits(const std::vector<BenchProblem>& problems, const BenchSettings& settings);

/// Called after each unit with its rows.
using BenchUnitDone = std::function<void(const BenchUnit&, const std::vector<BenchRow>&)>;

/// Runs `units` in order in this process (each problem's optimum computed once), calling `done`
/// after each; returns their rows in benchmark order (orderBenchRows). runBench is this over every
/// unit, so a benchmark gives the same rows whole or split into units across processes.
std::vector<BenchRow> runBenchUnits(const std::vector<BenchProblem>& problems, const BenchSettings& settings,
                                    const std::vector<BenchUnit>& units, const BenchProgress& progress = {},
                                    const BenchUnitDone& done = {});

/// Sorts rows by problem, then planner in `planners` order, then run: the order of benchCsv.
void orderBenchRows(std::vector<BenchRow>& rows, const std::vector<std::string>& planners);

/// The summary bench prints: benchJson of every planner, and per map inside each planner's entry
/// ("by_map") when the rows cover more than one map.
nlohmann::json benchSummaryJson(const std::vector<BenchRow>& rows);

/// A digest of the problem list (maps, starts, goals, published optima, grid sizes), 16 hex digits:
/// part of a benchmark sweep's fingerprint, so that changed input files make another sweep.
std::string benchProblemsDigest(const std::vector<BenchProblem>& problems);

nlohmann::json benchRowToJson(const BenchRow& row);
/// Throws std::invalid_argument on a malformed record.
BenchRow benchRowFromJson(const nlohmann::json& j);

}  // namespace gmaponet::pipeline
