#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::test {
namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

// The field `name` of a CSV row, by the header's column names.
double field(const std::string& header, const std::string& row, const std::string& name) {
  const auto names = split(header);
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::runtime_error("no column " + name + " in " + header);
  return std::stod(split(row).at(static_cast<std::size_t>(it - names.begin())));
}

const std::string kEnv = "--env procedural --size 8x8x3 --density 0.1 --moving 1";

// A tiny Figure 9 end to end: six attention variants on paper-2d, two seeds, checkpoints at 16 and 24
// episodes (24 is not a multiple of the 16-episode batch).
TEST(ExperimentCli, TinyPresetRunsEndToEndAndResumes) {
  TempDir tmp;
  const std::string dir = tmp.file("fig9");
  const std::string cmd = "experiment --preset fig9 --seeds 1-2 --ne 16,24 --eval-episodes 2 --out " + dir;
  const RunResult r = runGmaponet(cmd, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["runs"], 12);
  EXPECT_EQ(out["executed"], 12);
  for (const char* claim : {"fig9-success", "fig9-reward"}) {
    const std::string v = out["claims"][claim].get<std::string>();
    EXPECT_TRUE(v == "reproduced" || v == "contradicted" || v == "inconclusive") << v;
  }
  // runs.csv: one row per run and checkpoint.
  const auto runs = lines(dir + "/runs.csv");
  ASSERT_EQ(runs.size(), 1u + 12u * 2u);
  EXPECT_EQ(runs[0].rfind("run_id,env,observation,algorithm,seed,ne,nce,converged,ar,", 0), 0u) << runs[0];
  EXPECT_EQ(runs[1].rfind("paper-2d.paper.self_grpo.s1,paper-2d,paper,self_grpo,1,16,", 0), 0u) << runs[1];
  // results.csv: the required columns, one row per algorithm × NE × metric (5 metrics at NE 24).
  const auto results = lines(dir + "/results.csv");
  ASSERT_EQ(results.size(), 1u + 6u * 5u);
  const auto header = split(results[0]);
  for (const char* col :
       {"algorithm", "ne", "metric", "mean", "ci_low", "ci_high", "median", "runs", "not_converged", "paper"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), col), header.end()) << col;
  }
  EXPECT_EQ(results[1].rfind("fig9,paper-2d,paper,self_grpo,24,nce,", 0), 0u) << results[1];
  EXPECT_NE(readAll(dir + "/results.md").find("Figure 9"), std::string::npos);
  EXPECT_NE(readAll(dir + "/claims.md").find("## fig9-success: "), std::string::npos);
  // Each run folder: both checkpoints, the final one as policy.pt, the episode log, the record.
  const std::string run = dir + "/runs/paper-2d.paper.gmaponet.s2";
  for (const char* f :
       {"ne-16.pt", "policy.pt", "episodes.csv", "config.json", "run.json", "eval-16.csv", "eval-24.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(run + "/" + f)) << f;
  }
  EXPECT_EQ(lines(run + "/episodes.csv").size(), 25u);
  EXPECT_EQ(nlohmann::json::parse(readAll(run + "/config.json"))["env"]["observation"]["mode"], "paper");
  // The checkpoint's evaluation is the eval command's on the same episodes.
  const RunResult e = runGmaponet("eval --policy " + run + " --env paper-2d --episodes 2 --seed 2", tmp);
  ASSERT_EQ(e.code, 0) << e.err;
  const auto eval = nlohmann::json::parse(e.out);
  const auto last = split(runs[24]);  // paper-2d.paper.gmaponet.s2 at NE 24
  ASSERT_EQ(last[0], "paper-2d.paper.gmaponet.s2");
  EXPECT_NEAR(field(runs[0], runs[24], "success"), eval["success_rate"].get<double>(), 1e-8);
  EXPECT_NEAR(field(runs[0], runs[24], "oasr"), 1.0 - eval["collision_rate"].get<double>(), 1e-8);
  EXPECT_EQ(field(runs[0], runs[24], "eval_episodes"), 2.0);
  // AR is the mean task return of the training episodes (the shaped mean beside it).
  const auto episodes = lines(run + "/episodes.csv");
  double task = 0.0;
  for (std::size_t k = 1; k < episodes.size(); ++k) task += field(episodes[0], episodes[k], "task_return");
  EXPECT_NEAR(field(runs[0], runs[24], "ar"), task / 24.0, 1e-8);

  // Run again: every run is reused and the results are the same.
  const std::string before = readAll(dir + "/results.csv");
  const RunResult again = runGmaponet(cmd, tmp);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["executed"], 0);
  EXPECT_EQ(readAll(dir + "/results.csv"), before);
}

TEST(ExperimentCli, ACustomRunIsTheTrainCommandsRun) {
  TempDir tmp;
  const std::string dir = tmp.file("exp");
  const RunResult r = runGmaponet("experiment " + kEnv +
                                      " --algos ppo,grpo --episodes 48 --eval-episodes 10 --seeds 2 --observation full "
                                      "--out " +
                                      dir,
                                  tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string prefix = dir + "/runs/procedural-8x8x3-density-0.1-moving-1.full.";
  const RunResult t = runGmaponet("train " + kEnv + " --algo grpo --episodes 48 --seed 2 --out " + tmp.file("t"), tmp);
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(readAll(tmp.file("t") + "/episodes.csv"), readAll(prefix + "grpo.s2/episodes.csv"));
  EXPECT_NE(readAll(prefix + "ppo.s2/episodes.csv"), readAll(prefix + "grpo.s2/episodes.csv"));
  // Its evaluation on unseen procedural maps is the eval command's.
  const RunResult e = runGmaponet("eval --policy " + prefix + "grpo.s2 " + kEnv + " --episodes 10 --seed 2", tmp);
  ASSERT_EQ(e.code, 0) << e.err;
  const auto eval = nlohmann::json::parse(e.out);
  const auto runs = lines(dir + "/runs.csv");
  ASSERT_EQ(runs.size(), 3u);
  const auto grpo = split(runs[2]);
  EXPECT_EQ(grpo[3], "grpo");
  EXPECT_NEAR(field(runs[0], runs[2], "success"), eval["success_rate"].get<double>(), 1e-8);  // 9 digits
  EXPECT_NEAR(field(runs[0], runs[2], "spl"), eval["spl"].get<double>(), 1e-8);
}

TEST(ExperimentCli, BadInputExitsTwoNamingTheOptionAndWritesNothing) {
  TempDir tmp;
  const std::string dir = tmp.file("exp");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--preset table4", "--preset"},
      {"--preset table1,table1", "--preset"},
      {"--preset ''", "--preset"},
      {"--preset table1 --seeds 5-1", "--seeds"},
      {"--preset table1 --seeds ''", "--seeds"},
      {"--preset table1 --seeds 1,,3", "--seeds"},
      {"--preset table1 --observation geodesic", "--observation"},
      {"--preset table1 --ne 300,100", "--ne"},
      {"--preset table1 --episodes 50", "--episodes"},
      {"--preset table1 --env paper-2d", "--preset"},
      {"--preset fig9 --eval-episodes 0", "--eval-episodes"},
      {kEnv + " --algos grpo,nope", "--algos"},
      {kEnv + " --algos grpo,grpo", "--algos"},
      {kEnv + " --algos grpo,", "--algos"},
      {kEnv + " --algos ''", "--algos"},
      {"--env paper-2d", "--algos"},
      {"--env procedural --size 0x4 --algos grpo", "--size"},
  };
  for (const auto& [args, option] : cases) {
    const RunResult r = runGmaponet("experiment " + args + " --out " + dir, tmp);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << args;
  }
}

TEST(ExperimentCli, ListUnitsPrintsTheRunsOfThePresetsAndWritesNothing) {
  TempDir tmp;
  const RunResult r = runGmaponet("experiment --preset table1,table2,table3 --seeds 1-10 --list-units", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> ids;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    EXPECT_EQ(line.substr(0, line.find('\t')), std::to_string(ids.size()));  // index, tab, run id
    ids.push_back(line.substr(line.find('\t') + 1));
  }
  ASSERT_EQ(ids.size(), 90u);  // 4 + 4 + 1 algorithms (GRPO and G-MAPONet shared) × 10 seeds
  EXPECT_EQ(ids.front(), "paper-flight-coarse.paper.grpo.s1");
  EXPECT_EQ(ids.back(), "paper-flight-coarse.paper.apf.s10");
}

// SIGINT / SIGTERM during a study: the training run at hand saves its state in its staging folder and
// is not committed, the finished runs are reported with the reports marked incomplete, the JSON on
// stdout says "incomplete", and the exit code is 128 + the signal.
TEST(ExperimentCli, ASignalStopsTheStudyAndReportsTheFinishedRunsMarkedIncomplete) {
  for (const int signal : {SIGINT, SIGTERM}) {
    TempDir tmp;
    const std::string dir = tmp.file("study");
    // APF (a few seconds of scoring) finishes first; grpo trains far longer than the test waits.
    const auto b = startGmaponet("experiment --env paper-2d --algos apf,grpo --episodes 1000000 --eval-episodes 2 "
                                 "--resume-every 0 --out " +
                                     dir,
                                 tmp);
    ASSERT_GT(b.pid, 0);
    ASSERT_TRUE(waitUntilCatching(b, signal, 120.0)) << "experiment never installed its handler";
    const std::string apf_run = dir + "/runs/paper-2d.paper.apf.s1";
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!std::filesystem::exists(apf_run + "/run.json") && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // grpo is training now
    kill(b.pid, signal);
    const RunResult r = finish(b);
    const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
    EXPECT_EQ(r.code, 128 + signal) << r.err;
    EXPECT_NE(r.err.find("experiment stopped by " + name + " after 1 of 2 runs"), std::string::npos) << r.err;
    const auto json = nlohmann::json::parse(r.out);
    ASSERT_TRUE(json.contains("incomplete")) << r.out;
    EXPECT_EQ(json["incomplete"]["stopped_by"], name);
    EXPECT_EQ(json["incomplete"]["runs_done"], 1);
    EXPECT_EQ(json["incomplete"]["runs"], 2);
    EXPECT_TRUE(std::filesystem::exists(apf_run + "/run.json"));
    const std::string grpo_run = dir + "/runs/paper-2d.paper.grpo.s1";
    EXPECT_FALSE(std::filesystem::exists(grpo_run)) << "the stopped run was committed";
    EXPECT_TRUE(std::filesystem::exists(dir + "/runs/.paper-2d.paper.grpo.s1.partial/resume.pt"))
        << "the stopped run saved no state to resume";
    EXPECT_EQ(lines(dir + "/runs.csv").size(), 2u);  // the header and APF's row
    EXPECT_EQ(readAll(dir + "/results.md").rfind("> **Incomplete:** stopped by " + name, 0), 0u);
    EXPECT_EQ(readAll(dir + "/claims.md").rfind("> **Incomplete:**", 0), 0u);
  }
}

}  // namespace
}  // namespace gmaponet::test
