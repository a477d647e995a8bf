#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::test {
namespace {

int csvRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int n = -1;  // header
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(TrainCli, WritesCheckpointEpisodesAndSummaryAndResumeContinuesTheCount) {
  TempDir tmp;
  const std::string dir = tmp.file("p2d");
  RunResult r = runGmaponet("train --env paper-2d --algo grpo --episodes 20 --seed 3 --out " + dir, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/policy.pt"));
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), 20);
  const auto summary = nlohmann::json::parse(readAll(dir + "/summary.json"));
  for (const char* key : {"nce", "ar", "pptc", "frv", "oasr", "episodes", "env_steps", "wall_s"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["episodes"], 20);

  const std::string first20 = readAll(dir + "/episodes.csv");
  r = runGmaponet("train --resume --episodes 36 --out " + dir, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), 36);
  // Prefix consistency: 20 episodes (not a multiple of the 16 per update) resumed to 36 are the
  // 36-episode run, and the 20-episode run's rows are its first 20, byte for byte.
  const std::string straight = tmp.file("p2d-36");
  ASSERT_EQ(runGmaponet("train --env paper-2d --algo grpo --episodes 36 --seed 3 --out " + straight, tmp).code, 0);
  const std::string rows36 = readAll(straight + "/episodes.csv");
  EXPECT_EQ(readAll(dir + "/episodes.csv"), rows36);
  EXPECT_EQ(rows36.substr(0, first20.size()), first20);
  std::ifstream in(dir + "/episodes.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,return,success,collision,steps,policy_loss,value_loss,kl,rollback,task_return");
  for (int k = 1; k <= 36; ++k) {
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(k));
  }
  const auto resumed = nlohmann::json::parse(readAll(dir + "/summary.json"));
  EXPECT_EQ(resumed["episodes"], 36);
  EXPECT_EQ(resumed["resumed_from_episode"], 20);

  r = runGmaponet("eval --policy " + dir + " --env paper-2d --episodes 3 --seed 1", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto ev = nlohmann::json::parse(r.out);
  for (const char* key : {"success_rate", "collision_rate", "spl", "mean_steps", "episodes"}) {
    EXPECT_TRUE(ev.contains(key)) << key;
  }
  EXPECT_EQ(ev["episodes"], 3);

  r = runGmaponet("plan --builtin paper-2d --planner gmaponet --policy " + dir + " --out " + tmp.file("plan"), tmp);
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;  // a 36-episode policy may or may not reach the goal
  EXPECT_TRUE(std::filesystem::exists(tmp.file("plan") + "/summary.json"));
}

TEST(TrainCli, DqnPolicyServesEvalAndPlanAndItsRunResumes) {
  TempDir tmp;
  const std::string dir = tmp.file("dqn");
  RunResult r = runGmaponet("train --env paper-2d --algo dqn --episodes 48 --seed 2 --out " + dir, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), 48);
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/config.json"))["algo"], "dqn");
  r = runGmaponet("eval --policy " + dir + " --env paper-2d --episodes 1 --seed 1", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["episodes"], 1);
  r = runGmaponet("plan --builtin paper-2d --planner gmaponet --policy " + dir + " --out " + tmp.file("plan"), tmp);
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
  r = runGmaponet("train --resume --episodes 64 --out " + dir, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), 64);
  // The same 64 episodes as one uninterrupted run.
  const std::string straight = tmp.file("dqn64");
  r = runGmaponet("train --env paper-2d --algo dqn --episodes 64 --seed 2 --out " + straight, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readAll(dir + "/episodes.csv"), readAll(straight + "/episodes.csv"));
}

TEST(TrainCli, MethodAndEncoderAreIndependentChoices) {
  TempDir tmp;
  const std::string dir = tmp.file("ppo-gat");
  RunResult r = runGmaponet(
      "train --env paper-2d --algo grpo --method ppo --encoder gat --episodes 16 --seed 1 --eval-episodes 1 --out " +
          dir,
      tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto config = nlohmann::json::parse(readAll(dir + "/config.json"));
  EXPECT_EQ(config["algo"], "ppo_gat");
  EXPECT_EQ(config["network"]["encoder"], "gat");
  const auto summary = nlohmann::json::parse(readAll(dir + "/summary.json"));
  EXPECT_EQ(summary["method"], "ppo");
  EXPECT_EQ(summary["encoder"], "gat");
  // A preset chosen through its parts keeps the preset's name, and trains exactly as the preset.
  const std::string parts = tmp.file("parts");
  const std::string named = tmp.file("named");
  ASSERT_EQ(
      runGmaponet("train --env paper-2d --method grpo --encoder gat_mha --episodes 16 --eval-episodes 1 --out " + parts,
                  tmp)
          .code,
      0);
  ASSERT_EQ(
      runGmaponet("train --env paper-2d --algo gmaponet --episodes 16 --eval-episodes 1 --out " + named, tmp).code, 0);
  EXPECT_EQ(nlohmann::json::parse(readAll(parts + "/config.json"))["algo"], "gmaponet");
  EXPECT_EQ(readAll(parts + "/episodes.csv"), readAll(named + "/episodes.csv"));
  // --grpo group is the group_grpo method.
  const std::string group = tmp.file("group");
  const std::string method = tmp.file("method");
  ASSERT_EQ(
      runGmaponet("train --env paper-2d --algo grpo --grpo group --episodes 16 --eval-episodes 1 --out " + group, tmp)
          .code,
      0);
  ASSERT_EQ(
      runGmaponet(
          "train --env paper-2d --algo grpo --method group_grpo --episodes 16 --eval-episodes 1 --out " + method, tmp)
          .code,
      0);
  EXPECT_EQ(readAll(group + "/episodes.csv"), readAll(method + "/episodes.csv"));
  EXPECT_EQ(nlohmann::json::parse(readAll(group + "/summary.json"))["grpo"], "group");
}

TEST(TrainCli, BadInputExitsWithCode2AndWritesNothing) {
  TempDir tmp;
  const std::string dir = tmp.file("bad");
  EXPECT_EQ(runGmaponet("train --env nowhere --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env procedural --size 8x8x0 --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --algo sarsa --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --algo trpo --grpo group --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --algo a3c --grpo group --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(
      runGmaponet("train --env paper-2d --algo trpo --policy-step normalized --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --algo dqn --policy-step normalized --episodes 5 --out " + dir, tmp).code,
            2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --method sarsa --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --encoder cnn --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --env paper-2d --method group_grpo --grpo paper --episodes 5 --out " + dir, tmp).code,
            2);
  EXPECT_EQ(runGmaponet("train --env paper-3d --connectivity 8 --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_EQ(runGmaponet("train --resume --episodes 5 --out " + dir, tmp).code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir));
  const RunResult r = runGmaponet("eval --policy " + dir + " --env paper-2d", tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("policy.pt"), std::string::npos) << r.err;
  EXPECT_EQ(runGmaponet("plan --builtin paper-2d --planner gmaponet --out " + tmp.file("p"), tmp).code, 2);
}

// `--closed-loop`: episodes against `gmaponet fly`'s stochastic traffic; the source (and so a resume)
// keeps its settings; the closed-loop options are checked and need the flag.
TEST(TrainCli, ClosedLoopTrainingKeepsItsSourceAndChecksItsOptions) {
  TempDir tmp;
  const std::string dir = tmp.file("cl");
  const std::string env = "train --env procedural --size 8x8x3 --moving 3 --episodes 16 --out ";
  RunResult r = runGmaponet(env + dir + " --closed-loop --deviation 0.5 --noncooperative 0.4 --eval-episodes 3", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(readAll(dir + "/summary.json"));
  EXPECT_EQ(summary["env"],
            "procedural 8x8x3 density 0.2 moving 3, closed loop deviation 0.5 noncooperative 0.4 sensing 3");
  r = runGmaponet("train --resume --episodes 20 --eval-episodes 3 --out " + dir, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/summary.json"))["env"], summary["env"]);
  r = runGmaponet("eval --policy " + dir + " --env procedural --size 8x8x3 --moving 3 --closed-loop --episodes 3", tmp);
  EXPECT_EQ(r.code, 0) << r.err;

  const std::string bad = tmp.file("bad");
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"--deviation 0.5", "--deviation"},
           {"--noncooperative 0.1", "--noncooperative"},
           {"--closed-loop --deviation 1.5", "--deviation"},
           {"--closed-loop --noncooperative -0.1", "--noncooperative"},
           {"--closed-loop --sensing-radius-cells 1", "--sensing-radius-cells"}}) {
    r = runGmaponet(env + bad + " " + args, tmp);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(bad));
}

}  // namespace
}  // namespace gmaponet::test
