#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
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
  // Without --policy the planner flies the shipped one (tests/cli/install_test.cpp); a missing one is bad input.
  EXPECT_EQ(runGmaponet("plan --builtin paper-2d --planner gmaponet --policy " + dir + " --out " + tmp.file("p"), tmp).code,
            2);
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
  // --resume keeps the closed loop's parameters: one that differs from the checkpoint's is refused.
  const std::string checkpoint = readAll(dir + "/policy.pt");
  for (const auto& [args, expect] : std::vector<std::pair<std::string, std::string>>{
           {"--deviation 0.7", "deviation"}, {"--noncooperative 0.1", "noncooperative"}}) {
    r = runGmaponet("train --resume --episodes 24 --out " + dir + " " + args, tmp);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(args.substr(0, args.find(' '))), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  }
  EXPECT_TRUE(readAll(dir + "/policy.pt") == checkpoint) << "a refused resume wrote";
  // ... and an open-loop run is not turned into a closed-loop one by --resume.
  const std::string open = tmp.file("open");
  ASSERT_EQ(runGmaponet(env + open + " --eval-episodes 1", tmp).code, 0);
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"--closed-loop", "--closed-loop"}, {"--deviation 0.5", "--deviation"}}) {
    r = runGmaponet("train --resume --episodes 24 --out " + open + " " + args, tmp);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
  }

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

// --resume keeps what the checkpoint says: the recording options come back unless given again (then
// the new value wins), and an option that shapes the training is refused (exit 2, naming it) unless
// it repeats the checkpoint's value, so the first command line plus --resume continues the run.
TEST(TrainCli, ResumeRestoresTheRunOptionsAndRefusesConflictingSettings) {
  TempDir tmp;
  const std::string dir = tmp.file("run");
  const std::string first =
      "train --env paper-2d --algo grpo --episodes-per-update 8 --seed 3 --lr 0.002 --out " + dir + " --episodes ";
  RunResult r = runGmaponet(first + "16 --checkpoint-every 3 --checkpoint-seconds 7 --eval-episodes 2", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json kept = {{"checkpoint_every", 3}, {"checkpoint_seconds", 7.0}, {"eval_episodes", 2}};
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/summary.json"))["run_options"], kept);
  const std::string checkpoint = readAll(dir + "/policy.pt");
  const std::string resume = "train --resume --episodes 24 --out " + dir;
  for (const auto& [option, expect] : std::vector<std::pair<std::string, std::string>>{
           {"--lr 0.01", "grpo/policy_lr"}, {"--env paper-3d", "source/"}, {"--no-hover", "env/hover"}}) {
    r = runGmaponet(resume + " " + option, tmp);
    EXPECT_EQ(r.code, 2) << option << ": " << r.err;
    EXPECT_NE(r.err.find(option.substr(0, option.find(' '))), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_TRUE(readAll(dir + "/policy.pt") == checkpoint) << option << ": the refused run wrote";
  }
  r = runGmaponet(resume, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/summary.json"))["run_options"], kept);
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), 24);
  // The first command line again, with --resume and a new checkpoint interval.
  r = runGmaponet(first + "32 --resume --checkpoint-every 1", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(readAll(dir + "/summary.json"));
  EXPECT_EQ(summary["run_options"]["checkpoint_every"], 1);
  EXPECT_EQ(summary["run_options"]["eval_episodes"], 2);
  EXPECT_EQ(summary["resumed_from_episode"], 24);
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), 32);
}

// A checkpoint comes after --checkpoint-seconds of wall time even when --checkpoint-every is far away.
TEST(TrainCli, TheFirstCheckpointComesAfterCheckpointSecondsOfWallTime) {
  TempDir tmp;
  const std::string dir = tmp.file("run");
  const auto b = startGmaponet(
      "train --env paper-2d --algo grpo --episodes 1000000 --episodes-per-update 4 "
      "--checkpoint-every 1000000 --checkpoint-seconds 1 --out " +
          dir,
      tmp);
  ASSERT_GT(b.pid, 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!std::filesystem::exists(dir + "/policy.pt") && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(b.pid, SIGKILL);
  (void)finish(b);
  ASSERT_TRUE(std::filesystem::exists(dir + "/policy.pt")) << "no checkpoint within 120 s";
  EXPECT_GT(csvRows(dir + "/episodes.csv"), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/config.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
  const RunResult r = runGmaponet("eval --policy " + dir + " --env paper-2d --episodes 1", tmp);
  EXPECT_EQ(r.code, 0) << r.err;
}

// SIGINT / SIGTERM: the batch at hand is finished, a final checkpoint written (no summary.json: the
// run is not finished), the JSON on stdout marked incomplete, exit 128 + the signal; --resume then
// ends where the uninterrupted run does.
class TrainStop : public ::testing::TestWithParam<int> {};

TEST_P(TrainStop, WritesAFinalCheckpointAndExits128PlusTheSignal) {
  const int signal = GetParam();
  TempDir tmp;
  const std::string dir = tmp.file("run");
  const std::string args =
      "train --env paper-2d --algo grpo --episodes-per-update 4 --seed 2 --checkpoint-every 1000 "
      "--checkpoint-seconds 0 --eval-episodes 1 --out ";
  const auto b = startGmaponet(args + dir + " --episodes 1000000", tmp);
  ASSERT_GT(b.pid, 0);
  ASSERT_TRUE(waitUntilCatching(b, signal, 120.0)) << "train never installed its handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(b.pid, signal);
  const RunResult r = finish(b);
  EXPECT_EQ(r.code, 128 + signal) << r.err;
  const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
  EXPECT_NE(r.err.find("train stopped by " + name), std::string::npos) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_TRUE(json.contains("incomplete")) << r.out;
  EXPECT_EQ(json["incomplete"]["stopped_by"], name);
  const int done = json["incomplete"]["episodes_done"];
  EXPECT_GT(done, 0);
  EXPECT_EQ(csvRows(dir + "/episodes.csv"), done);
  EXPECT_TRUE(std::filesystem::exists(dir + "/policy.pt"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
  const std::string target = std::to_string(done + 6);
  ASSERT_EQ(runGmaponet("train --resume --episodes " + target + " --out " + dir, tmp).code, 0);
  const std::string straight = tmp.file("straight");
  ASSERT_EQ(runGmaponet(args + straight + " --episodes " + target, tmp).code, 0);
  EXPECT_EQ(readAll(dir + "/episodes.csv"), readAll(straight + "/episodes.csv"));
  EXPECT_TRUE(readAll(dir + "/policy.pt") == readAll(straight + "/policy.pt")) << "policy.pt bytes differ";
}

INSTANTIATE_TEST_SUITE_P(Signals, TrainStop, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return info.param == SIGINT ? "Sigint" : "Sigterm"; });

// SIGKILL at seeded random moments: a training run (a checkpoint after every update) is killed,
// resumed with --resume (or started again when no checkpoint exists yet), killed again (up to four
// kills, each at a moment uniform in the first 70 % of the training left), and finally run to the end: its episodes.csv
// and policy.pt are those of the uninterrupted run, byte for byte, and after every kill the folder holds one whole
// checkpoint (or nothing).
TEST(TrainKill, SigkillAtSeededMomentsThenResumeGivesTheUninterruptedRunByteForByte) {
  TempDir tmp;
  const std::string args =
      "train --env paper-2d --algo grpo --episodes 96 --episodes-per-update 4 --seed 7 "
      "--checkpoint-every 1 --checkpoint-seconds 0 --eval-episodes 1 --out ";
  const std::string reference = tmp.file("reference");
  // The uninterrupted run, timed from its handler installation (the start of training) to its end.
  const auto ref = startGmaponet(args + reference, tmp);
  ASSERT_TRUE(waitUntilCatching(ref, SIGINT, 120.0));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(finish(ref).code, 0);
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string dir = tmp.file("killed");
  std::mt19937_64 rng(15005);
  std::uniform_real_distribution<double> moment(0.0, 0.7);  // of the training time still to go
  int kills = 0;
  int resumes = 0;
  std::vector<int> progress;
  bool finished = false;
  for (int attempt = 0; attempt < 5 && !finished; ++attempt) {
    const bool resume = std::filesystem::exists(dir + "/policy.pt");
    resumes += resume ? 1 : 0;
    const auto b = startGmaponet(resume ? "train --resume --episodes 96 --out " + dir : args + dir, tmp);
    const bool started = waitUntilCatching(b, SIGINT, 120.0);
    if (attempt < 4 && started) {
      const double left = 1.0 - (progress.empty() ? 0 : progress.back()) / 96.0;
      std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng) * left * train_s));
      kill(b.pid, SIGKILL);
    }
    const RunResult r = finish(b);
    if (r.code == 0) {
      finished = true;
      break;
    }
    ASSERT_EQ(r.code, -1) << "attempt " << attempt << " failed: " << r.err;
    ++kills;
    if (std::filesystem::exists(dir + "/policy.pt")) {
      for (const char* f : {"/episodes.csv", "/config.json", "/timing.json"})
        EXPECT_TRUE(std::filesystem::exists(dir + f)) << "kill " << kills << ": a checkpoint without " << f;
      EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
      progress.push_back(csvRows(dir + "/episodes.csv"));
    } else {
      progress.push_back(0);
    }
  }
  ASSERT_TRUE(finished);
  std::string trail;
  for (int p : progress) trail += " " + std::to_string(p);
  std::cout << "[kill test] " << kills << " kills, " << resumes << " resumes, episodes at each kill:" << trail
            << " (training " << train_s << " s)\n";
  EXPECT_GT(kills, 0) << "no kill landed before the run ended";
  EXPECT_EQ(readAll(dir + "/episodes.csv"), readAll(reference + "/episodes.csv"));
  EXPECT_TRUE(readAll(dir + "/policy.pt") == readAll(reference + "/policy.pt")) << "policy.pt bytes differ";
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
  for (const auto& e : std::filesystem::directory_iterator(tmp.path())) {
    EXPECT_EQ(e.path().filename().string().find(".killed.swap-"), std::string::npos) << "a swap folder stayed";
  }
}

}  // namespace
}  // namespace gmaponet::test
