#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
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

const std::string kEnv = "--env procedural --size 8x8x3 --density 0.1 --moving 1";

TEST(ExperimentCli, TrainsEveryAlgorithmAndEvaluatesEachLikeTheEvalCommand) {
  TempDir tmp;
  const std::string dir = tmp.file("exp");
  const RunResult r = runGmaponet(
      "experiment " + kEnv + " --algos ppo,grpo --episodes 48 --eval-episodes 10 --seed 2 --out " + dir, tmp);
  ASSERT_EQ(r.code, 0) << r.err;

  const auto csv = lines(dir + "/results.csv");
  ASSERT_EQ(csv.size(), 3u);  // header + one row per algorithm, in the order asked
  EXPECT_EQ(csv[0].rfind("algo,encoder,episodes,env_steps,wall_s,nce,ar,", 0), 0u) << csv[0];
  EXPECT_EQ(csv[1].rfind("ppo,mlp,48,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("grpo,mlp,48,", 0), 0u) << csv[2];
  EXPECT_EQ(lines(dir + "/results.md").size(), 6u);  // caption, blank, header, rule, two rows

  const auto out = nlohmann::json::parse(r.out);
  for (const char* algo : {"ppo", "grpo"}) {
    const std::string run = dir + "/" + algo;
    for (const char* f : {"policy.pt", "episodes.csv", "config.json", "summary.json"}) {
      EXPECT_TRUE(std::filesystem::exists(run + "/" + f)) << run << "/" << f;
    }
    EXPECT_EQ(lines(run + "/episodes.csv").size(), 49u);
    const auto summary = nlohmann::json::parse(readAll(run + "/summary.json"));
    EXPECT_EQ(summary["algo"], algo);
    EXPECT_EQ(out["results"][algo]["train"]["env_steps"], summary["env_steps"]);
    // The experiment's evaluation is the eval command's, on the same seeded episodes.
    const RunResult e = runGmaponet("eval --policy " + run + " " + kEnv + " --episodes 10 --seed 2", tmp);
    ASSERT_EQ(e.code, 0) << e.err;
    const auto eval = nlohmann::json::parse(e.out);
    const auto& mine = out["results"][algo]["eval"];
    for (const char* key : {"success_rate", "collision_rate", "spl", "mean_steps", "episodes"}) {
      EXPECT_EQ(mine[key], eval[key]) << algo << " " << key;
    }
  }
  // A run of the experiment is the train command's run with the same algorithm and seed.
  const RunResult t = runGmaponet("train " + kEnv + " --algo grpo --episodes 48 --seed 2 --out " + tmp.file("t"), tmp);
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(readAll(tmp.file("t") + "/episodes.csv"), readAll(dir + "/grpo/episodes.csv"));
  // Same seed, different algorithm: the runs differ (they are not copies of one another).
  EXPECT_NE(readAll(dir + "/ppo/episodes.csv"), readAll(dir + "/grpo/episodes.csv"));
}

TEST(ExperimentCli, BadAlgorithmListsExitTwoBeforeAnyTraining) {
  TempDir tmp;
  for (const std::string algos : {"grpo,nope", "grpo,grpo", "grpo,", ""}) {
    const std::string dir = tmp.file("exp");
    const RunResult r = runGmaponet("experiment " + kEnv + " --algos '" + algos + "' --out " + dir, tmp);
    EXPECT_EQ(r.code, 2) << algos;
    EXPECT_NE(r.err.find("--algos"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << algos;
  }
  const RunResult r = runGmaponet("experiment --env procedural --size 0x4 --out " + tmp.file("exp"), tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(std::filesystem::exists(tmp.file("exp")));
}

}  // namespace
}  // namespace gmaponet::test

namespace gmaponet::test {
namespace {

// The shipped policy meets a moving obstacle on this unseen map (found by `gmaponet bench`, map seed
// 1006); the safety shield vetoes that move and the flight reaches the goal, validated.
TEST(ShieldCli, VetoesTheMoverCollisionOfTheShippedPolicy) {
  TempDir tmp;
  const std::string policy = std::string(GMAPONET_SOURCE_DIR) + "/models/gmaponet-3d";
  const std::string map = "--procedural 16x16x6 --density 0.2 --moving 6 --map-seed 1006 --policy " + policy;
  RunResult r = runGmaponet("plan " + map + " --planner gmaponet --out " + tmp.file("bare"), tmp);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("mover_collision"), std::string::npos) << r.out;

  r = runGmaponet("plan " + map + " --planner gmaponet_shield --out " + tmp.file("shield"), tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto summary = nlohmann::json::parse(readAll(tmp.file("shield") + "/summary.json"));
  EXPECT_EQ(summary["planner"], "gmaponet_shield");
  EXPECT_TRUE(summary["validation"]["ok"].get<bool>());
  EXPECT_GE(summary["counters"]["shield_overrides"].get<double>(), 1.0);
  EXPECT_EQ(summary["counters"]["collision"].get<double>(), 0.0);

  // Seeded episodes in denser traffic than training (16 movers): measured 2 % collisions and 98 %
  // success without the shield, none and 100 % with it.
  const std::string env = "--policy " + policy +
                          " --env procedural --size 16x16x6 --density 0.2 --moving 16 "
                          "--episodes 150 --seed 7";
  const RunResult bare = runGmaponet("eval " + env, tmp);
  const RunResult shield = runGmaponet("eval " + env + " --shield", tmp);
  ASSERT_EQ(bare.code, 0) << bare.err;
  ASSERT_EQ(shield.code, 0) << shield.err;
  const auto b = nlohmann::json::parse(bare.out);
  const auto s = nlohmann::json::parse(shield.out);
  EXPECT_FALSE(b["shield"].get<bool>());
  EXPECT_TRUE(s["shield"].get<bool>());
  EXPECT_EQ(b["shield_overrides"], 0);
  EXPECT_GT(b["collision_rate"].get<double>(), 0.0);
  EXPECT_EQ(s["collision_rate"].get<double>(), 0.0);
  EXPECT_GT(s["shield_overrides"].get<int>(), 0);
  EXPECT_GE(s["success_rate"].get<double>(), b["success_rate"].get<double>());
}

}  // namespace
}  // namespace gmaponet::test
