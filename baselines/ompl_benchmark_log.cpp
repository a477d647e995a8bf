#include "baselines/ompl_benchmark_log.hpp"

#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <ompl/base/PlannerStatus.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/tools/benchmark/MachineSpecs.h>

namespace gmaponet::baselines {

namespace ob = ompl::base;

namespace {

// ompl::tools::Benchmark holds its experiment in a protected member and writes it with
// saveResultsToStream; this gives that writer an experiment collected elsewhere. The Benchmark
// needs a SimpleSetup to exist, which the writer never reads.
class RecordedBenchmark final : public ompl::tools::Benchmark {
 public:
  explicit RecordedBenchmark(ompl::geometric::SimpleSetup& setup) : Benchmark(setup) {}
  CompleteExperiment& experiment() { return exp_; }
};

void checkProgress(const OmplLogPlanner& planner) {
  const OmplLogProperties* first = nullptr;
  for (const auto& run : planner.runs) {
    if (run.progress.empty()) {
      throw std::invalid_argument("OMPL log: planner '" + planner.name + "' has a run without progress samples");
    }
    for (const auto& sample : run.progress) {
      if (sample.count("time REAL") == 0) {
        throw std::invalid_argument("OMPL log: a progress sample of '" + planner.name + "' has no 'time REAL'");
      }
      if (first == nullptr) first = &sample;
      bool same = sample.size() == first->size();
      for (auto a = sample.begin(), b = first->begin(); same && a != sample.end(); ++a, ++b)
        same = a->first == b->first;
      if (!same) {
        throw std::invalid_argument("OMPL log: the progress samples of '" + planner.name + "' differ in their keys");
      }
    }
  }
}

}  // namespace

std::string omplBenchmarkLog(const OmplLogExperiment& experiment) {
  if (experiment.planners.empty()) throw std::invalid_argument("OMPL log: no planners");
  ompl::geometric::SimpleSetup setup(std::make_shared<ob::RealVectorStateSpace>(1));
  RecordedBenchmark benchmark(setup);
  auto& exp = benchmark.experiment();
  exp.name = experiment.name;
  exp.host = experiment.host;
  exp.startTime = experiment.start_time;
  exp.setupInfo = experiment.setup_info;
  exp.cpuInfo = ompl::machine::getCPUInfo();
  exp.seed = experiment.seed;
  exp.maxTime = experiment.max_time_s;
  exp.maxMem = experiment.max_memory_mb;
  exp.runCount = experiment.run_count;
  exp.totalDuration = experiment.total_duration_s;
  exp.parameters = experiment.parameters;
  for (const auto& planner : experiment.planners) {
    ompl::tools::Benchmark::PlannerExperiment p;
    p.name = planner.name;
    p.common = planner.common;
    // Progress: all runs or none (the writer takes the property names from the first sample).
    const bool any_progress = [&] {
      for (const auto& run : planner.runs) {
        if (!run.progress.empty()) return true;
      }
      return false;
    }();
    if (any_progress) checkProgress(planner);
    for (const auto& run : planner.runs) {
      p.runs.push_back(run.properties);
      if (any_progress) p.runsProgressData.push_back(run.progress);
    }
    if (any_progress) {
      for (const auto& [key, value] : planner.runs.front().progress.front()) p.progressPropertyNames.push_back(key);
    }
    exp.planners.push_back(std::move(p));
  }
  std::ostringstream os;
  if (!benchmark.saveResultsToStream(os)) throw std::invalid_argument("OMPL log: the writer refused the experiment");
  std::string log = os.str();
  // Debian's OMPL 1.5.2 is built with an empty OMPL_VERSION string, so its writer's first line is
  // "OMPL version " alone; name the version from the numeric macros, which are set.
  const std::string bare = "OMPL version \n";
  if (log.rfind(bare, 0) == 0) {
    log.replace(0, bare.size(),
                "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                    std::to_string(OMPL_PATCH_VERSION) + "\n");
  }
  return log;
}

int omplStatusCode(core::PlanStatus status) {
  switch (status) {
    case core::PlanStatus::Success:
      return ob::PlannerStatus::EXACT_SOLUTION;
    case core::PlanStatus::Timeout:
      return ob::PlannerStatus::TIMEOUT;
    case core::PlanStatus::InvalidStart:
      return ob::PlannerStatus::INVALID_START;
    case core::PlanStatus::InvalidGoal:
      return ob::PlannerStatus::INVALID_GOAL;
    case core::PlanStatus::NoPath:
      return ob::PlannerStatus::ABORT;
    case core::PlanStatus::Failed:
      return ob::PlannerStatus::CRASH;
  }
  return ob::PlannerStatus::UNKNOWN;
}

std::string omplHostName() {
  return ompl::machine::getHostname();
}

}  // namespace gmaponet::baselines
