// One spelling per option across commands (cli/seed_options.hpp): `--seed N` for one seed and
// `--seeds LIST` for a list, both accepted by every command that takes seeds; `--list-units` the one
// listing option, with `--list` kept as a deprecated alias that gives the same result.

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace gmaponet::test {
namespace {

namespace fs = std::filesystem;

// The subcommands `gmaponet --help` lists.
std::vector<std::string> commands(const TempDir& tmp) {
  const RunResult help = runGmaponet("--help", tmp);
  EXPECT_EQ(help.code, 0);
  std::vector<std::string> names;
  std::istringstream in(help.out.substr(help.out.find("Subcommands:")));
  std::string line;
  std::getline(in, line);
  const std::regex entry(R"(^  ([a-z]+)\s)");
  for (std::smatch m; std::getline(in, line);) {
    if (std::regex_search(line, m, entry)) names.push_back(m[1]);
  }
  return names;
}

bool mentions(const std::string& help, const std::string& option) {
  return std::regex_search(help, std::regex("(^|[ ,])" + option + "([ ,=]|$)", std::regex::multiline));
}

// Column `name` of a CSV text, one value per row.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  const auto at = std::find(header.begin(), header.end(), name);
  if (at == header.end()) return {};
  const auto k = static_cast<std::size_t>(at - header.begin());
  std::vector<std::string> values;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (std::size_t i = 0; i <= k && std::getline(ls, v, ','); ++i) {
    }
    values.push_back(v);
  }
  return values;
}

const std::set<std::string> kSeedCommands = {"plan", "bench", "solve", "train", "eval", "fly", "route", "experiment"};

TEST(OptionAliases, EveryCommandThatTakesSeedsNamesBothSpellingsAndListUnitsIsTheOneListingOption) {
  TempDir tmp;
  const std::vector<std::string> names = commands(tmp);
  ASSERT_GE(names.size(), 10u);
  std::set<std::string> with_seeds;
  for (const std::string& name : names) {
    const RunResult help = runGmaponet(name + " --help", tmp);
    ASSERT_EQ(help.code, 0) << name;
    const bool seed = mentions(help.out, "--seed");
    const bool seeds = mentions(help.out, "--seeds");
    EXPECT_EQ(seed, seeds) << name << " names only one of --seed / --seeds:\n" << help.out;
    if (seed || seeds) with_seeds.insert(name);
    if (mentions(help.out, "--list")) {
      EXPECT_TRUE(mentions(help.out, "--list-units")) << name;
      EXPECT_NE(help.out.find("--list: deprecated alias"), std::string::npos) << name;
    }
  }
  EXPECT_EQ(with_seeds, kSeedCommands);
}

// A command that takes one seed, given --seeds naming several: one clear usage error, exit 2, no output.
TEST(OptionAliases, ACommandThatTakesOneSeedRefusesSeveral) {
  TempDir tmp;
  const std::string out = tmp.file("out");
  const std::vector<std::string> commands = {
      "plan --builtin paper-2d --planner apf --out " + out,
      "bench --builtin paper-2d --planners astar --out " + out,
      "solve --cvrp " + dataPath("vrp/cvrp/E-n13-k4.vrp") + " --builtin paper-flight --out " + out,
      "train --env paper-2d --episodes 1 --out " + out,
      "eval --env paper-3d --episodes 1 --out " + out,
      "fly --builtin paper-2d --count 1 --planners astar_static --out " + out,
  };
  for (const std::string& command : commands) {
    for (const std::string list : {"1,2", "2-3"}) {
      const RunResult r = runGmaponet(command + " --seeds " + list, tmp);
      EXPECT_EQ(r.code, 2) << command << "\n" << r.err;
      EXPECT_NE(r.err.find("--seed: this command takes one seed; '" + list + "' names 2"), std::string::npos)
          << command << "\n" << r.err;
      EXPECT_FALSE(fs::exists(out)) << command;
    }
  }
}

TEST(OptionAliases, PlanBenchEvalAndTrainReadSeedsWithOneSeedAsSeed) {
  TempDir tmp;
  // plan: the same path.
  std::vector<std::string> paths;
  for (const std::string seed : {"--seed 3", "--seeds 3", "--seeds 3-3"}) {
    const std::string out = tmp.file("plan" + std::to_string(paths.size()));
    const RunResult r = runGmaponet("plan --builtin paper-2d --planner apf " + seed + " --out " + out, tmp);
    ASSERT_EQ(r.code, 0) << seed << "\n" << r.err;
    paths.push_back(readAll(out + "/path.csv"));
  }
  EXPECT_FALSE(paths[0].empty());
  EXPECT_EQ(paths[1], paths[0]);
  EXPECT_EQ(paths[2], paths[0]);
  // bench: the runs' seeds (--repeat 2: seed, seed + 1), as its units record them.
  int k = 0;
  for (const std::string seed : {"--seed 5", "--seeds 5"}) {
    const std::string dir = tmp.file("bench" + std::to_string(k++));
    const RunResult r =
        runGmaponet("bench --builtin paper-2d --planners astar --repeat 2 " + seed + " --out-dir " + dir, tmp);
    ASSERT_EQ(r.code, 0) << seed << "\n" << r.err;
    for (const int run : {0, 1}) {
      const auto unit = nlohmann::json::parse(readAll(dir + "/units/paper-2d.astar.r" + std::to_string(run) + "/unit.json"));
      EXPECT_EQ(unit.at("rows").at(0).at("seed"), 5 + run) << seed;
    }
  }
  // eval: the same episodes and the seed recorded.
  std::vector<nlohmann::json> evals;
  for (const std::string seed : {"--seed 4", "--seeds 4"}) {
    const RunResult r = runGmaponet("eval --env paper-3d --episodes 2 " + seed, tmp);
    ASSERT_EQ(r.code, 0) << seed << "\n" << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("seed"), 4) << seed;
    j.erase("mean_decision_ms");
    evals.push_back(j);
  }
  EXPECT_EQ(evals[1], evals[0]);
  // train: the same policy, byte for byte.
  std::vector<std::string> policies;
  for (const std::string seed : {"--seed 7", "--seeds 7"}) {
    const std::string out = tmp.file("train" + std::to_string(policies.size()));
    const RunResult r = runGmaponet(
        "train --env paper-2d --algo grpo --episodes 2 --episodes-per-update 2 --eval-episodes 1 " + seed + " --out " + out,
        tmp);
    ASSERT_EQ(r.code, 0) << seed << "\n" << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at("seed"), 7) << r.out;
    policies.push_back(readAll(out + "/policy.pt"));
  }
  EXPECT_FALSE(policies[0].empty());
  EXPECT_EQ(policies[1], policies[0]);
}

TEST(OptionAliases, FlyReadsSeedsWithOneSeedAsSeed) {
  TempDir tmp;
  std::vector<std::string> flights;
  for (const std::string seed : {"--seed 9", "--seeds 9"}) {
    const std::string out = tmp.file("fly" + std::to_string(flights.size()));
    const RunResult r = runGmaponet(
        "fly --procedural 12x12x3 --moving 3 --count 2 --planners astar_static --no-paths " + seed + " --out " + out,
        tmp);
    ASSERT_LE(r.code, 1) << seed << "\n" << r.err;
    flights.push_back(readAll(out + "/flights.csv"));
  }
  EXPECT_FALSE(flights[0].empty());
  for (const std::string& f : flights) EXPECT_EQ(column(f, "traffic_seed"), (std::vector<std::string>{"9", "10"}));
  EXPECT_EQ(column(flights[1], "steps"), column(flights[0], "steps"));
  EXPECT_EQ(column(flights[1], "min_separation_cells"), column(flights[0], "min_separation_cells"));
}

// A command that takes a list, given --seed N: the list {N}.
TEST(OptionAliases, RouteAndExperimentReadSeedAsTheListOfOneSeed) {
  TempDir tmp;
  std::vector<std::string> solutions;
  for (const std::string seed : {"--seed 2", "--seeds 2"}) {
    const std::string out = tmp.file("route" + std::to_string(solutions.size()));
    const RunResult r = runGmaponet(
        "route --cvrp " + dataPath("vrp/cvrp/E-n13-k4.vrp") + " --iterations 300 " + seed + " --out " + out, tmp);
    ASSERT_EQ(r.code, 0) << seed << "\n" << r.err;
    const auto summary = nlohmann::json::parse(readAll(out + "/summary.json"));
    ASSERT_EQ(summary.at("runs").size(), 1u);
    EXPECT_EQ(summary.at("runs")[0].at("seed"), 2);
    solutions.push_back(readAll(out + "/solution.sol"));
  }
  EXPECT_EQ(solutions[1], solutions[0]);
  // The seed list syntax of every command: a range of seeds runs each once.
  const std::string out = tmp.file("route-range");
  const RunResult range = runGmaponet(
      "route --cvrp " + dataPath("vrp/cvrp/E-n13-k4.vrp") + " --iterations 300 --seeds 1-3 --out " + out, tmp);
  ASSERT_EQ(range.code, 0) << range.err;
  EXPECT_EQ(nlohmann::json::parse(readAll(out + "/summary.json")).at("runs").size(), 3u);

  const std::string study = "experiment --preset table3 --list-units ";
  const RunResult one = runGmaponet(study + "--seed 3", tmp);
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(runGmaponet(study + "--seeds 3", tmp).out, one.out);
  EXPECT_NE(one.out.find(".s3\n"), std::string::npos) << one.out;
  EXPECT_EQ(one.out.find(".s1\n"), std::string::npos) << one.out;
  // Both at once: a usage error.
  for (const std::string& both : {study + "--seed 3 --seeds 4", std::string("route --cvrp x.vrp --seed 1 --seeds 2 --out x")}) {
    const RunResult r = runGmaponet(both, tmp);
    EXPECT_EQ(r.code, 2) << both;
    EXPECT_NE(r.err.find("excludes"), std::string::npos) << both << "\n" << r.err;
  }
}

TEST(OptionAliases, ListIsADeprecatedAliasOfListUnitsWithTheSameOutput) {
  TempDir tmp;
  for (const std::string& study : {std::string("experiment --preset table1,table2,table3 --seeds 1-10"),
                                   std::string("experiment --preset table1 --seeds 1-4 --shard 1/3")}) {
    const RunResult units = runGmaponet(study + " --list-units", tmp);
    ASSERT_EQ(units.code, 0) << units.err;
    const RunResult list = runGmaponet(study + " --list", tmp);
    ASSERT_EQ(list.code, 0) << list.err;
    EXPECT_EQ(list.out, units.out) << study;
    EXPECT_FALSE(units.out.empty());
  }
}

}  // namespace
}  // namespace gmaponet::test
