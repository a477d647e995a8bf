// Sharded sweeps through the CLI: `experiment --shard I/N` into one folder, `merge`, the unsharded
// run's files; a killed run resumed; merge refusing mixed sweeps, duplicates and gaps.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"
#include "tests/test_util.hpp"

extern char** environ;

namespace gmaponet::test {
namespace {

namespace fs = std::filesystem;

const std::string kStudy =
    "experiment --env procedural --size 8x8x3 --density 0.1 --moving 1 --algos grpo,ppo,apf --episodes 32 "
    "--eval-episodes 2 --seeds 1-2";
// Only the APF benchmark: units of a few milliseconds, for the refusals.
const std::string kApfBase = "experiment --env procedural --size 8x8x3 --density 0.1 --moving 1 --algos apf";
const std::string kApfStudy = kApfBase + " --seeds 1-4";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// runs.csv without its timing column (wall_s, the last).
std::string withoutWallTime(const std::string& csv) {
  std::string out;
  for (const std::string& line : lines(csv)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// A CSV without the columns whose names end in `suffix` (timing columns: "_ms", "ms").
std::string withoutColumn(const std::string& csv, const std::string& suffix) {
  std::string out;
  std::vector<bool> drop;
  for (const std::string& line : lines(csv)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (drop.empty()) {
      for (const auto& c : cells)
        drop.push_back(c.size() >= suffix.size() && c.compare(c.size() - suffix.size(), suffix.size(), suffix) == 0);
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i >= drop.size() || !drop[i]) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

// The rows of run.json without wall_s.
nlohmann::json rowsWithoutWallTime(const std::string& run_json) {
  nlohmann::json rows = nlohmann::json::parse(run_json)["rows"];
  for (auto& r : rows) r.erase("wall_s");
  return rows;
}

// Every shard count 1..7 is checked on the unit lists themselves (sweep_tests, Sweep.*); here
// the command's --list-units --shard goes through the same partition (each call is a process start).
TEST(ShardCli, ListUnitsOfTheShardsPartitionTheUnitList) {
  TempDir tmp;
  const std::string list = kApfBase + " --seeds 1-27 --list-units";
  const RunResult all = runGmaponet(list, tmp);
  ASSERT_EQ(all.code, 0) << all.err;
  const std::vector<std::string> units = lines(all.out);
  ASSERT_EQ(units.size(), 27u);
  for (std::size_t i = 0; i < units.size(); ++i) EXPECT_EQ(units[i].rfind(std::to_string(i) + "\t", 0), 0u);
  EXPECT_EQ(units[26], "26\tprocedural-8x8x3-density-0.1-moving-1.paper.apf.s27");
  for (int n : {7}) {
    std::multiset<std::string> seen;
    for (int i = 0; i < n; ++i) {
      const RunResult r = runGmaponet(list + " --shard " + std::to_string(i) + "/" + std::to_string(n), tmp);
      ASSERT_EQ(r.code, 0) << r.err;
      for (const std::string& u : lines(r.out)) {
        EXPECT_EQ(std::stoul(u) % n, static_cast<unsigned long>(i)) << u;
        seen.insert(u);
      }
    }
    EXPECT_EQ(seen, std::multiset<std::string>(units.begin(), units.end())) << "N = " << n;
  }
  for (const char* bad : {"3/3", "a/2", "1/2/3"}) {
    const RunResult r = runGmaponet(kApfStudy + " --shard '" + bad + "' --out " + tmp.file("x"), tmp);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(tmp.file("x"))) << bad;
  }
}

TEST(ShardCli, MergedShardsEqualTheUnshardedRun) {
  TempDir tmp;
  const std::string full = tmp.file("full");
  const std::string shared = tmp.file("shared");
  const RunResult u = runGmaponet(kStudy + " --out " + full, tmp);
  ASSERT_EQ(u.code, 0) << u.err;
  // Three shards into one folder, in reverse order; a shard writes no report.
  for (int i = 2; i >= 0; --i) {
    const RunResult r = runGmaponet(kStudy + " --shard " + std::to_string(i) + "/3 --out " + shared, tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["runs"], 2);
    EXPECT_EQ(j["executed"], 2);
    EXPECT_FALSE(fs::exists(shared + "/results.csv"));
  }
  const RunResult m = runGmaponet("merge " + shared, tmp);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(nlohmann::json::parse(m.out)["runs"], 6);
  for (const char* f : {"results.csv", "results.md", "claims.md"}) {
    EXPECT_EQ(readAll(shared + "/" + f), readAll(full + "/" + f)) << f;
    EXPECT_FALSE(readAll(full + "/" + f).empty()) << f;
  }
  EXPECT_EQ(withoutWallTime(readAll(shared + "/runs.csv")), withoutWallTime(readAll(full + "/runs.csv")));
  EXPECT_NE(readAll(shared + "/runs.csv"), "");
  // Shards on machines without a shared folder: merge reads them all and writes into the first.
  // (Here: the shared folder's units moved into two folders.)
  const std::string a = tmp.file("a");
  const std::string b = tmp.file("b");
  fs::create_directories(a + "/runs");
  fs::create_directories(b + "/runs");
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(shared + "/runs")) folders.push_back(e.path());
  ASSERT_EQ(folders.size(), 6u);
  for (const fs::path& f : folders) {
    const nlohmann::json rec = nlohmann::json::parse(readAll((f / "run.json").string()));
    fs::rename(f, fs::path(rec["unit"]["index"].get<int>() < 3 ? a : b) / "runs" / f.filename());
  }
  const RunResult m2 = runGmaponet("merge " + a + " " + b, tmp);
  ASSERT_EQ(m2.code, 0) << m2.err;
  EXPECT_EQ(readAll(a + "/results.csv"), readAll(full + "/results.csv"));
  // Each unit says which sweep, unit and shard it is.
  const auto rec =
      nlohmann::json::parse(readAll(a + "/runs/procedural-8x8x3-density-0.1-moving-1.paper.grpo.s2/run.json"));
  EXPECT_EQ(rec["shard"], "1/3");
  EXPECT_EQ(rec["unit"]["index"], 1);
  EXPECT_EQ(rec["sweep"]["command"], "experiment");
  EXPECT_EQ(rec["sweep"]["fingerprint"].get<std::string>().size(), 16u);
  EXPECT_EQ(rec["sweep"]["code_version"].get<std::string>().rfind("0.1.0+", 0), 0u);
}

// Starts gmaponet in the background; returns its pid.
pid_t spawnGmaponet(const std::vector<std::string>& args, const TempDir& tmp) {
  std::vector<std::string> argv = {GMAPONET_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string out = tmp.file(".bg-stdout");
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, GMAPONET_EXE, &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

TEST(ShardCli, AKilledRunResumesFromItsSavedStateAndEndsAsTheUninterruptedRun) {
  TempDir tmp;
  const std::string env = "--env procedural --size 8x8x3 --density 0.1 --moving 1";
  const std::vector<std::string> args = {
      "experiment", "--env",          "procedural", "--size", "8x8x3",           "--density",       "0.1", "--moving",
      "1",          "--algos",        "ppo",        "--ne",   "16,200",          "--eval-episodes", "2",   "--seeds",
      "3",          "--resume-every", "16",         "--out",  tmp.file("killed")};
  const std::string id = "procedural-8x8x3-density-0.1-moving-1.paper.ppo.s3";
  const fs::path staging = fs::path(tmp.file("killed")) / "runs" / ("." + id + ".partial");
  const pid_t pid = spawnGmaponet(args, tmp);
  ASSERT_GT(pid, 0);
  // SIGKILL once the run has saved a state past its first checkpoint (no chance to clean up).
  const auto t0 = std::chrono::steady_clock::now();
  bool saved = false;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    if (fs::exists(staging / "resume.pt") && fs::exists(staging / "eval-16.csv")) {
      saved = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(saved) << readAll(tmp.file(".bg-stdout"));
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  // Killed: no finished unit, only its staging folder.
  EXPECT_FALSE(fs::exists(fs::path(tmp.file("killed")) / "runs" / id));
  const RunResult merge_gap = runGmaponet("merge " + tmp.file("killed"), tmp);
  EXPECT_EQ(merge_gap.code, 2);

  std::string again;
  for (const std::string& a : args) again += a + " ";
  const RunResult resumed = runGmaponet(again, tmp);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const auto j = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(j["executed"], 1);
  ASSERT_EQ(j["resumed"].size(), 1u) << resumed.out;
  // It went on from the state saved after 16 + k * 16 episodes, not from scratch.
  const int from = j["resumed"][id].get<int>();
  EXPECT_GE(from, 16) << resumed.out;
  EXPECT_LT(from, 200) << resumed.out;
  EXPECT_FALSE(fs::exists(staging));
  // The same run uninterrupted.
  const RunResult clean = runGmaponet(
      "experiment " + env + " --algos ppo --ne 16,200 --eval-episodes 2 --seeds 3 --out " + tmp.file("clean"), tmp);
  ASSERT_EQ(clean.code, 0) << clean.err;
  const std::string a = tmp.file("killed") + "/runs/" + id;
  const std::string b = tmp.file("clean") + "/runs/" + id;
  EXPECT_EQ(readAll(a + "/episodes.csv"), readAll(b + "/episodes.csv"));
  EXPECT_EQ(lines(readAll(a + "/episodes.csv")).size(), 201u);
  EXPECT_EQ(readAll(a + "/config.json"), readAll(b + "/config.json"));
  for (const char* f : {"eval-16.csv", "eval-200.csv"})
    EXPECT_EQ(withoutColumn(readAll(a + "/" + f), "decision_ms"), withoutColumn(readAll(b + "/" + f), "decision_ms"))
        << f;
  EXPECT_EQ(rowsWithoutWallTime(readAll(a + "/run.json")), rowsWithoutWallTime(readAll(b + "/run.json")));
  for (const char* f : {"resume.pt", "progress.json"}) EXPECT_FALSE(fs::exists(a + "/" + f)) << f;
  EXPECT_EQ(readAll(tmp.file("killed") + "/results.csv"), readAll(tmp.file("clean") + "/results.csv"));
}

void expectRefusal(const RunResult& r, const std::vector<std::string>& words, const std::string& dir) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << w << " in " << r.err;
  EXPECT_FALSE(fs::exists(dir + "/results.csv"));
}

TEST(ShardCli, MergeRefusesMixedSweepsDuplicatesAndGapsNamingThem) {
  TempDir tmp;
  const std::string id1 = "procedural-8x8x3-density-0.1-moving-1.paper.apf.s2";  // unit 1
  // Gap: shard 1/2 never ran.
  const std::string gap = tmp.file("gap");
  ASSERT_EQ(runGmaponet(kApfStudy + " --shard 0/2 --out " + gap, tmp).code, 0);
  expectRefusal(runGmaponet("merge " + gap, tmp), {"2 of 4 units missing", "1 " + id1, "shards 1 of 2", "--array=1"},
                gap);
  // The rest: now it merges.
  ASSERT_EQ(runGmaponet(kApfStudy + " --shard 1/2 --out " + gap, tmp).code, 0);
  ASSERT_EQ(runGmaponet("merge " + gap, tmp).code, 0);
  EXPECT_TRUE(fs::exists(gap + "/results.csv"));

  // Duplicates: the same unit in two shard folders.
  const std::string a = tmp.file("a");
  const std::string b = tmp.file("b");
  ASSERT_EQ(runGmaponet(kApfStudy + " --shard 0/2 --out " + a, tmp).code, 0);
  ASSERT_EQ(runGmaponet(kApfStudy + " --shard 1/2 --out " + b, tmp).code, 0);
  fs::copy(a + "/runs/procedural-8x8x3-density-0.1-moving-1.paper.apf.s1", b + "/runs/copy-of-s1");
  expectRefusal(runGmaponet("merge " + a + " " + b, tmp),
                {"more than once", "procedural-8x8x3-density-0.1-moving-1.paper.apf.s1", "copy-of-s1"}, a);

  // Mixed sweeps: a shard of another sweep (other evaluation episodes) in the same folder.
  const std::string mixed = tmp.file("mixed");
  ASSERT_EQ(runGmaponet(kApfStudy + " --shard 0/2 --out " + mixed, tmp).code, 0);
  ASSERT_EQ(runGmaponet(kApfStudy + " --eval-episodes 3 --shard 1/2 --out " + mixed, tmp).code, 0);
  expectRefusal(runGmaponet("merge " + mixed, tmp), {"2 different sweeps", "options.eval_episodes", "2 units"}, mixed);

  // A unit written by other code (its fingerprint says so).
  const std::string other = tmp.file("other");
  ASSERT_EQ(runGmaponet(kApfStudy + " --out " + other, tmp).code, 0);
  fs::remove(other + "/results.csv");
  const std::string rec_path = other + "/runs/" + id1 + "/run.json";
  nlohmann::json rec = nlohmann::json::parse(readAll(rec_path));
  rec["sweep"]["code_version"] = "0.0.9+gdeadbeef0000";
  std::ofstream(rec_path) << rec.dump(1);
  expectRefusal(runGmaponet("merge " + other, tmp), {"fingerprint does not match", id1}, other);

  // Nothing to merge.
  expectRefusal(runGmaponet("merge " + tmp.file("none"), tmp), {"not a folder"}, tmp.file("none"));
  fs::create_directories(tmp.file("empty"));
  expectRefusal(runGmaponet("merge " + tmp.file("empty"), tmp), {"no finished unit"}, tmp.file("empty"));
}

// JSON without timing keys (names ending in _ms), recursively.
nlohmann::json withoutTimes(nlohmann::json j) {
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k.size() > 3 && k.compare(k.size() - 3, 3, "_ms") == 0) continue;
    out[k] = withoutTimes(it.value());
  }
  return out;
}

TEST(ShardCli, BenchShardsMergeToTheUnshardedBench) {
  TempDir tmp;
  // Deterministic planners (RRT*'s wall-time budget is not), three maps, two repeats: 12 units.
  const std::string bench = "bench --planners astar,apf --procedural 16x16 --count 3 --repeat 2";
  const RunResult list = runGmaponet(bench + " --list-units", tmp);
  ASSERT_EQ(list.code, 0) << list.err;
  const auto units = lines(list.out);
  ASSERT_EQ(units.size(), 12u);
  EXPECT_EQ(units[0], "0\tprocedural-16x16x1-seed1.astar.r0");
  EXPECT_EQ(units[3], "3\tprocedural-16x16x1-seed1.apf.r1");
  EXPECT_EQ(units[11], "11\tprocedural-16x16x1-seed3.apf.r1");

  const RunResult plain = runGmaponet(bench + " --out " + tmp.file("plain.csv"), tmp);
  ASSERT_EQ(plain.code, 0) << plain.err;
  const std::string dir = tmp.file("shared");
  for (int i : {3, 1, 0, 2}) {
    const RunResult r = runGmaponet(bench + " --shard " + std::to_string(i) + "/4 --out-dir " + dir, tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["executed"], 3);
    EXPECT_FALSE(fs::exists(dir + "/bench.csv"));
  }
  // A shard run again finds its units finished.
  const RunResult again = runGmaponet(bench + " --shard 2/4 --out-dir " + dir, tmp);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["executed"], 0);
  const RunResult m = runGmaponet("merge " + dir, tmp);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(withoutColumn(readAll(dir + "/bench.csv"), "ms"), withoutColumn(readAll(tmp.file("plain.csv")), "ms"));
  EXPECT_EQ(lines(readAll(dir + "/bench.csv")).size(), 1u + 3u * 2u * 2u);
  EXPECT_EQ(withoutTimes(nlohmann::json::parse(m.out)), withoutTimes(nlohmann::json::parse(plain.out)));
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/summary.json")), nlohmann::json::parse(m.out));
  EXPECT_TRUE(nlohmann::json::parse(m.out)["astar"].contains("by_map"));

  // The unsharded bench with --out-dir writes the same two files.
  const RunResult whole = runGmaponet(bench + " --out-dir " + tmp.file("whole"), tmp);
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_EQ(withoutColumn(readAll(tmp.file("whole") + "/bench.csv"), "ms"),
            withoutColumn(readAll(dir + "/bench.csv"), "ms"));

  // A missing unit, and a unit of another bench, are refused.
  fs::remove_all(dir + "/units/procedural-16x16x1-seed2.apf.r0");
  fs::remove(dir + "/bench.csv");
  expectRefusal(runGmaponet("merge " + dir, tmp),
                {"1 of 12 units missing: 6 procedural-16x16x1-seed2.apf.r0", "shards 2 of 4"}, dir);
  ASSERT_EQ(runGmaponet(bench + " --shard 2/4 --out-dir " + dir, tmp).code, 0);
  ASSERT_EQ(
      runGmaponet("bench --planners astar,apf --procedural 16x16 --count 3 --repeat 2 --seed 5 --shard 0/4 --out-dir " +
                      tmp.file("other"),
                  tmp)
          .code,
      0);
  fs::rename(tmp.file("other") + "/units/procedural-16x16x1-seed1.astar.r0", dir + "/units/stray");
  expectRefusal(runGmaponet("merge " + dir, tmp), {"2 different sweeps", "options.cli"}, dir);
  // --shard without a folder to share.
  const RunResult no_dir = runGmaponet(bench + " --shard 0/2", tmp);
  EXPECT_EQ(no_dir.code, 2);
  EXPECT_NE(no_dir.err.find("--out-dir"), std::string::npos) << no_dir.err;
}

}  // namespace
}  // namespace gmaponet::test
