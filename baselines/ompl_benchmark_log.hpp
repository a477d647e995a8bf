#pragma once
/// @file OMPL's benchmark log format — what ompl::tools::Benchmark writes and OMPL's statistics tooling
/// (`ompl_benchmark_statistics`, which turns logs into the SQLite database Planner Arena plots)
/// reads — for runs made outside ompl::tools::Benchmark. The text is produced by OMPL's own writer
/// (ompl::tools::Benchmark::saveResultsToStream) from the experiment given here, so the layout is
/// OMPL's by construction: header, experiment properties, "status" enum, then per planner its common
/// properties, its per-run properties (one "; "-terminated line per run) and its progress samples
/// (one line per run, samples separated by ";", values by ",").
///
/// Property names carry their SQL type the way OMPL's do ("time REAL", "solved BOOLEAN",
/// "status ENUM", "iterations INTEGER"): the parser creates one database column per name.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/planner.hpp"

namespace gmaponet::baselines {

/// "name TYPE" → value, as in ompl::tools::Benchmark::RunProperties.
using OmplLogProperties = std::map<std::string, std::string>;

/// One run of one planner.
struct OmplLogRun {
  OmplLogProperties properties;
  /// Progress samples in time order, each with the same keys, one of them "time REAL" (seconds
  /// since the run started). OMPL's own runs sample "best cost REAL" every
  /// Request::timeBetweenUpdates seconds.
  std::vector<OmplLogProperties> progress;
};

/// One planner configuration and its runs.
struct OmplLogPlanner {
  std::string name;
  OmplLogProperties common;  ///< settings shared by every run ("name = value" lines; keys without a type)
  std::vector<OmplLogRun> runs;
};

/// One experiment: one problem, every planner on it.
struct OmplLogExperiment {
  std::string name;
  std::string host;
  std::chrono::system_clock::time_point start_time;  ///< when the experiment started
  std::string setup_info;                            ///< free text: the problem and how it was run
  std::uint32_t seed = 0;                            ///< the random seed of the experiment
  double max_time_s = 0.0;                           ///< time limit per run, seconds
  double max_memory_mb = 0.0;                        ///< memory limit per run, MB (0: none)
  unsigned int run_count = 0;                        ///< runs per planner
  double total_duration_s = 0.0;                     ///< wall time spent collecting the data, seconds
  OmplLogProperties parameters;                      ///< experiment properties, "name TYPE" → value
  std::vector<OmplLogPlanner> planners;
};

/// The experiment as OMPL's benchmark log. Throws std::invalid_argument when there is no planner,
/// a progress sample lacks "time REAL", or the samples of one planner differ in their keys.
std::string omplBenchmarkLog(const OmplLogExperiment& experiment);

/// The value of the log's "status ENUM" column for a planning outcome: the index of the
/// ompl::base::PlannerStatus it corresponds to (Success → "Exact solution", Timeout → "Timeout",
/// InvalidStart / InvalidGoal → "Invalid start" / "Invalid goal", NoPath → "Aborted",
/// Failed → "Crash").
int omplStatusCode(core::PlanStatus status);

/// The host name, as ompl::tools::Benchmark records it.
std::string omplHostName();

}  // namespace gmaponet::baselines
