// `gmaponet bench`: time to the first solution and path lengths at fixed times (the anytime curve),
// and the OMPL benchmark logs it writes, read back by OMPL's own ompl_benchmark_statistics.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace gmaponet {
namespace {

namespace fs = std::filesystem;
using test::runGmaponet;

// CSV rows as column name → text.
std::vector<std::map<std::string, std::string>> readCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::size_t k = 0;
    std::string field;
    std::istringstream l(line);
    while (std::getline(l, field, ',')) row[names.at(k++)] = field;
    for (; k < names.size(); ++k) row[names[k]] = "";
    rows.push_back(row);
  }
  return rows;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return std::stod(s);
}

TEST(BenchCli, FirstSolutionTimeAndLengthsAtCheckpointsAreConsistent) {
  test::TempDir tmp;
  const std::string csv = tmp.file("rows.csv");
  const auto r = runGmaponet(
      "bench --builtin paper-3d,paper-flight --scen " + test::dataPath("movingai/3d/Simple.3dmap.3dscen") +
          " --max-problems 4 --planners astar,rrtstar,informed_rrtstar,bitstar --repeat 2 --time-budget-ms 200"
          " --checkpoints-ms 1,10,100,1000 --out " +
          csv,
      tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = readCsv(test::readAll(csv));
  ASSERT_EQ(rows.size(), 6u * 4u * 2u);
  const std::vector<double> checkpoints = {1, 10, 100, 1000};
  int solved = 0;
  for (const auto& row : rows) {
    const std::string what = row.at("planner") + " problem " + row.at("problem") + " run " + row.at("run");
    const double time_ms = std::stod(row.at("time_ms"));
    const auto first = number(row.at("first_solution_ms"));
    if (row.at("solved") != "1") {
      EXPECT_FALSE(first) << what;
      for (const double t : checkpoints) {
        std::ostringstream key;
        key << "length_at_" << t << "ms";
        EXPECT_FALSE(number(row.at(key.str()))) << what;
      }
      continue;
    }
    ++solved;
    ASSERT_TRUE(first) << what;
    EXPECT_GE(*first, 0.0) << what;
    EXPECT_LE(*first, time_ms) << what;
    const double length = std::stod(row.at("length"));
    std::optional<double> previous;
    for (const double t : checkpoints) {
      std::ostringstream key;
      key << "length_at_" << t << "ms";
      const auto at = number(row.at(key.str()));
      EXPECT_EQ(static_cast<bool>(at), t >= *first) << what << " at " << t << " ms";
      if (!at) continue;
      EXPECT_GE(*at, length - 1e-6) << what;
      if (previous) {
        EXPECT_LE(*at, *previous + 1e-9) << what << ": the length grew at " << t << " ms";
      }
      if (t >= time_ms) {
        EXPECT_NEAR(*at, length, 1e-6) << what;
      }
      previous = at;
    }
  }
  EXPECT_GE(solved, 40);
  // The summary's anytime curve: runs solved by each checkpoint never decrease, never exceed the
  // runs solved, and reach them by the last checkpoint (after every budget).
  const auto j = nlohmann::json::parse(r.out);
  for (const char* planner : {"astar", "rrtstar", "informed_rrtstar", "bitstar"}) {
    const auto& p = j.at(planner);
    EXPECT_LE(p.at("median_first_solution_ms").get<double>(), p.at("median_time_ms").get<double>() + 1e-9) << planner;
    std::size_t before = 0;
    for (const char* t : {"1", "10", "100", "1000"}) {
      const std::size_t n = p.at("at_ms").at(t).at("solved").get<std::size_t>();
      EXPECT_GE(n, before) << planner << " at " << t;
      EXPECT_LE(n, p.at("solved").get<std::size_t>()) << planner;
      before = n;
    }
    EXPECT_EQ(before, p.at("solved").get<std::size_t>()) << planner;
    EXPECT_NEAR(p.at("at_ms").at("1000").at("mean_length_ratio").get<double>(), p.at("mean_length_ratio").get<double>(),
                1e-9)
        << planner;
  }
}

// The logs go through OMPL's own parser into its SQLite database (the input of Planner Arena); the
// database is then read back with Python's sqlite3. Skipped, saying so, only where OMPL's tool is
// not installed (scripts/setup.sh installs it, so CI runs it).
TEST(BenchCli, OmplLogsAreReadByOmplsBenchmarkStatistics) {
  if (!fs::exists(OMPL_BENCHMARK_STATISTICS)) {
    GTEST_SKIP() << OMPL_BENCHMARK_STATISTICS
                 << " is not installed (Debian package ompl-demos; scripts/setup.sh installs it): the OMPL logs are"
                    " not checked against OMPL's parser";
  }
  test::TempDir tmp;
  const std::string logs = tmp.file("logs");
  const auto r = runGmaponet("bench --builtin paper-3d --scen " + test::dataPath("movingai/3d/Simple.3dmap.3dscen") +
                                 " --max-problems 2 --planners astar,rrtstar,bitstar --repeat 3 --time-budget-ms 100"
                                 " --ompl-log " +
                                 logs,
                             tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(logs)) files.push_back(e.path().string());
  ASSERT_EQ(files.size(), 3u);  // one per problem
  std::sort(files.begin(), files.end());
  std::string args;
  for (const auto& f : files) args += " " + f;
  const std::string db = tmp.file("bench.db");
  const std::string parse =
      std::string(OMPL_BENCHMARK_STATISTICS) + args + " -d " + db + " >" + tmp.file("parse.out") + " 2>&1";
  ASSERT_EQ(std::system(parse.c_str()), 0) << test::readAll(tmp.file("parse.out"));
  const std::string script = tmp.write("read.py", R"py(
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1]).cursor()
out = {}
out["experiments"] = c.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
out["planners"] = sorted(set(n for (n,) in c.execute("SELECT name FROM plannerConfigs")))
out["runs"] = c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
out["solved"] = c.execute("SELECT COUNT(*) FROM runs WHERE solved = 1").fetchone()[0]
out["columns"] = sorted(col[1] for col in c.execute("PRAGMA table_info(runs)"))
bad = 0
first_after_time = 0
for (run, t_used, first) in c.execute("SELECT id, time, first_solution_time FROM runs").fetchall():
    if first is not None and first > t_used + 1e-9:
        first_after_time += 1
    costs = [b for (_, b) in c.execute("SELECT time, best_cost FROM progress WHERE runid = ? ORDER BY time", (run,))]
    seen = [b for b in costs if b is not None]
    if any(b > a + 1e-9 for a, b in zip(seen, seen[1:])) or (costs and costs[-1] is None and seen):
        bad += 1
out["progress_rows"] = c.execute("SELECT COUNT(*) FROM progress").fetchone()[0]
out["increasing_progress"] = bad
out["first_after_time"] = first_after_time
out["optimal"] = [v for (v,) in c.execute("SELECT optimal_length FROM experiments")]
print(json.dumps(out))
)py");
  const std::string reader = "python3 " + script + " " + db + " >" + tmp.file("read.out") + " 2>&1";
  ASSERT_EQ(std::system(reader.c_str()), 0) << test::readAll(tmp.file("read.out"));
  const auto j = nlohmann::json::parse(test::readAll(tmp.file("read.out")));
  EXPECT_EQ(j["experiments"], 3);
  EXPECT_EQ(j["planners"], nlohmann::json({"astar", "bitstar", "rrtstar"}));
  EXPECT_EQ(j["runs"], 3 * 3 * 3);
  EXPECT_GE(j["solved"].get<int>(), 20);
  for (const char* column : {"time", "solved", "status", "best_cost", "solution_length", "length_ratio",
                             "first_solution_time", "iterations", "graph_states", "seed"}) {
    EXPECT_NE(std::find(j["columns"].begin(), j["columns"].end(), column), j["columns"].end()) << column;
  }
  EXPECT_GT(j["progress_rows"].get<int>(), 27);
  EXPECT_EQ(j["increasing_progress"], 0);
  EXPECT_EQ(j["first_after_time"], 0);
  for (const auto& v : j["optimal"]) EXPECT_GT(v.get<double>(), 0.0);
}

TEST(BenchCli, BadCheckpointsAndLogFolderAreUsageErrors) {
  test::TempDir tmp;
  const auto bad = runGmaponet("bench --builtin paper-2d --checkpoints-ms 100,10", tmp);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--checkpoints-ms"), std::string::npos) << bad.err;
  const std::string file = tmp.write("not-a-folder", "x");
  const auto folder = runGmaponet("bench --builtin paper-2d --ompl-log " + file, tmp);
  EXPECT_EQ(folder.code, 2);
  EXPECT_NE(folder.err.find("--ompl-log"), std::string::npos) << folder.err;
  EXPECT_EQ(folder.out, "");
}

}  // namespace
}  // namespace gmaponet
