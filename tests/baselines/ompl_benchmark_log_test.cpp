// OMPL's benchmark log, written by OMPL's own writer from runs made elsewhere: the layout that
// ompl_benchmark_statistics parses (the script itself reads a real log in tests/cli/bench_cli_test.cpp).

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "baselines/ompl_benchmark_log.hpp"

namespace gmaponet {
namespace {

using baselines::OmplLogExperiment;
using baselines::OmplLogPlanner;
using baselines::OmplLogRun;

OmplLogRun run(double time_s, bool solved, double cost) {
  OmplLogRun r;
  r.properties = {{"time REAL", std::to_string(time_s)}, {"solved BOOLEAN", solved ? "1" : "0"}};
  if (solved) r.properties["best cost REAL"] = std::to_string(cost);
  r.progress = {{{"time REAL", "0"}, {"best cost REAL", "inf"}},
                {{"time REAL", std::to_string(time_s)}, {"best cost REAL", solved ? std::to_string(cost) : "inf"}}};
  return r;
}

OmplLogExperiment experiment() {
  OmplLogExperiment e;
  e.name = "A1.3dmap problem 3";
  e.host = "testhost";
  e.setup_info = "map: A1.3dmap\n";
  e.seed = 7;
  e.max_time_s = 1.0;
  e.run_count = 2;
  e.total_duration_s = 0.5;
  e.parameters = {{"problem INTEGER", "3"}};
  OmplLogPlanner p;
  p.name = "rrtstar";
  p.common = {{"range_m", "12.5"}};
  p.runs = {run(0.25, true, 101.5), run(1.0, false, 0.0)};
  e.planners = {p};
  return e;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::size_t find(const std::vector<std::string>& v, const std::string& line) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == line) return i;
  }
  return v.size();
}

TEST(OmplBenchmarkLog, HasTheLayoutOmplsParserReads) {
  const auto l = lines(baselines::omplBenchmarkLog(experiment()));
  ASSERT_GT(l.size(), 20u);
  EXPECT_EQ(l[0].rfind("OMPL version 1.", 0), 0u) << l[0];
  EXPECT_EQ(l[1], "Experiment A1.3dmap problem 3");
  EXPECT_EQ(l[2], "1 experiment properties");
  EXPECT_EQ(l[3], "problem INTEGER = 3");
  EXPECT_EQ(l[4], "Running on testhost");
  EXPECT_EQ(l[5].rfind("Starting at ", 0), 0u);
  EXPECT_EQ(l[6], "<<<|");
  EXPECT_EQ(l[7], "map: A1.3dmap");
  EXPECT_EQ(l[8], "|>>>");
  // cpu info block, then the numbers
  const std::size_t seed = find(l, "7 is the random seed");
  ASSERT_LT(seed, l.size());
  EXPECT_EQ(l[seed + 1], "1 seconds per run");
  EXPECT_EQ(l[seed + 3], "2 runs per planner");
  EXPECT_EQ(l[seed + 4], "0.5 seconds spent to collect the data");
  EXPECT_EQ(l[seed + 5], "1 enum type");
  EXPECT_EQ(l[seed + 6].rfind("status|", 0), 0u);
  EXPECT_EQ(l[seed + 7], "1 planners");
  EXPECT_EQ(l[seed + 8], "rrtstar");
  EXPECT_EQ(l[seed + 9], "1 common properties");
  EXPECT_EQ(l[seed + 10], "range_m = 12.5");
  EXPECT_EQ(l[seed + 11], "3 properties for each run");
  EXPECT_EQ(l[seed + 12], "best cost REAL");
  EXPECT_EQ(l[seed + 13], "solved BOOLEAN");
  EXPECT_EQ(l[seed + 14], "time REAL");
  EXPECT_EQ(l[seed + 15], "2 runs");
  EXPECT_EQ(l[seed + 16], "101.500000; 1; 0.250000; ");
  EXPECT_EQ(l[seed + 17], "; 0; 1.000000; ");  // no best cost: an empty field (NULL in the database)
  EXPECT_EQ(l[seed + 18], "2 progress properties for each run");
  EXPECT_EQ(l[seed + 19], "best cost REAL");
  EXPECT_EQ(l[seed + 20], "time REAL");
  EXPECT_EQ(l[seed + 21], "2 runs");
  EXPECT_EQ(l[seed + 22], "inf,0,;101.500000,0.250000,;");
  EXPECT_EQ(l[seed + 23], "inf,0,;inf,1.000000,;");
  EXPECT_EQ(l[seed + 24], ".");
  EXPECT_EQ(l.size(), seed + 25);
}

TEST(OmplBenchmarkLog, StatusCodesAreOmplsPlannerStatusOrder) {
  const auto l = lines(baselines::omplBenchmarkLog(experiment()));
  std::string status;
  for (const auto& line : l) {
    if (line.rfind("status|", 0) == 0) status = line;
  }
  std::vector<std::string> names;
  std::istringstream in(status);
  for (std::string item; std::getline(in, item, '|');) names.push_back(item);
  const auto name = [&](core::PlanStatus s) { return names.at(1 + baselines::omplStatusCode(s)); };
  EXPECT_EQ(name(core::PlanStatus::Success), "Exact solution");
  EXPECT_EQ(name(core::PlanStatus::Timeout), "Timeout");
  EXPECT_EQ(name(core::PlanStatus::InvalidStart), "Invalid start");
  EXPECT_EQ(name(core::PlanStatus::InvalidGoal), "Invalid goal");
}

TEST(OmplBenchmarkLog, RejectsWhatOmplsWriterCannotRepresent) {
  const std::vector<std::pair<const char*, void (*)(OmplLogExperiment&)>> cases = {
      {"no planner", [](OmplLogExperiment& e) { e.planners.clear(); }},
      {"a progress sample without time",
       [](OmplLogExperiment& e) { e.planners[0].runs[1].progress[0].erase("time REAL"); }},
      {"progress keys that differ between samples",
       [](OmplLogExperiment& e) { e.planners[0].runs[1].progress[1]["iterations INTEGER"] = "5"; }},
      {"progress in some runs only", [](OmplLogExperiment& e) { e.planners[0].runs[1].progress.clear(); }},
  };
  for (const auto& [what, mutate] : cases) {
    OmplLogExperiment e = experiment();
    mutate(e);
    EXPECT_THROW(baselines::omplBenchmarkLog(e), std::invalid_argument) << what;
  }
  // No progress at all is fine: the section is left out.
  OmplLogExperiment without = experiment();
  for (auto& r : without.planners[0].runs) r.progress.clear();
  const auto l = lines(baselines::omplBenchmarkLog(without));
  EXPECT_EQ(l.back(), ".");
  EXPECT_EQ(find(l, "2 progress properties for each run"), l.size());
}

}  // namespace
}  // namespace gmaponet
