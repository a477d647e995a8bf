// `gmaponet route`: routing benchmarks without a map (CVRPLIB, Solomon), outputs and bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace gmaponet {
namespace {

namespace fs = std::filesystem;
using test::runGmaponet;

TEST(RouteCli, CvrplibInstanceWithItsBestKnownSolution) {
  test::TempDir tmp;
  const std::string out = tmp.file("e13");
  const auto r = runGmaponet("route --cvrp " + test::dataPath("vrp/cvrp/E-n13-k4.vrp") + " --sol " +
                                 test::dataPath("vrp/cvrp/E-n13-k4.sol") + " --iterations 300 --out " + out,
                             tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("cost 247, best known 247, gap 0.00 %"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Route #1:"), std::string::npos);
  const std::string sol = test::readAll(out + "/solution.sol");
  EXPECT_NE(sol.find("Cost 247\n"), std::string::npos) << sol;
  // Every customer 1..12 once over the "Route #k:" lines.
  std::vector<int> seen(13, 0);
  std::istringstream lines(sol);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("Route #", 0) != 0) continue;
    std::istringstream ids(line.substr(line.find(':') + 1));
    int c = 0;
    while (ids >> c) {
      ASSERT_GE(c, 1);
      ASSERT_LE(c, 12);
      ++seen[static_cast<std::size_t>(c)];
    }
  }
  for (int c = 1; c <= 12; ++c) EXPECT_EQ(seen[static_cast<std::size_t>(c)], 1) << c;
  const auto j = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_EQ(j["runs"][0]["cost"], 247.0);
  EXPECT_EQ(j["runs"][0]["gap_pct"], 0.0);
  EXPECT_TRUE(j["runs"][0]["feasible"].get<bool>());
}

TEST(RouteCli, FolderGivesOneRowPerInstanceAndSeed) {
  test::TempDir tmp;
  const std::string out = tmp.file("dir");
  const auto r =
      runGmaponet("route --cvrp-dir " + test::dataPath("vrp/cvrp") + " --iterations 100 --seeds 1,2 --out " + out, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = test::readAll(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;  // header + 3 instances × 2 seeds
  EXPECT_NE(csv.find("A-n32-k5,31,784,hgs,2,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(out + "/solutions/P-n16-k8.seed1.sol"));
  EXPECT_NE(test::readAll(out + "/results.md").find("Mean gap over 3 instances"), std::string::npos);
}

TEST(RouteCli, SolomonInstanceKeepsItsWindows) {
  test::TempDir tmp;
  const std::string out = tmp.file("c101");
  const auto r = runGmaponet("route --vrptw " + test::dataPath("vrp/solomon/C101.txt") + " --sol " +
                                 test::dataPath("vrp/solomon/C101.sol") + " --iterations 50 --out " + out,
                             tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("best known 827.3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(file's fleet: 25)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_TRUE(j["runs"][0]["feasible"].get<bool>());
}

TEST(RouteCli, BadInputExitsTwoNamingTheFileAndLineAndWritesNothing) {
  test::TempDir tmp;
  const std::string bad_vrp = tmp.write("bad.vrp",
                                        "NAME : x\nDIMENSION : 3\nCAPACITY : 10\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                                        "NODE_COORD_SECTION\n1 0 0\n2 a b\n");
  const std::string huge_vrp = tmp.write("huge.vrp", "NAME : x\nDIMENSION : 99999999\n");
  const std::string late = tmp.write("late.txt",
                                     "T\n\nVEHICLE\nNUMBER CAPACITY\n 2 10\n\nCUSTOMER\nCUST NO. ...\n\n"
                                     "0 0 0 0 0 100 0\n1 30 40 1 0 20 5\n");
  const std::string wrong_sol = tmp.write("wrong.sol", "Route #1: 1 2 3 4 5 6 7 8 9 10 11 12\nCost 247\n");
  struct Case {
    std::string args;
    std::string says;
  };
  for (const Case& c : {
           Case{"--cvrp " + bad_vrp, bad_vrp + ": line 7: expected \"id x y\""},
           Case{"--cvrp " + huge_vrp, huge_vrp + ": line 2: DIMENSION 99999999 exceeds"},
           Case{"--vrptw " + late, late + ": line 11: customer 1: cannot be reached before its due date 20"},
           Case{"--cvrp " + test::dataPath("vrp/cvrp/E-n13-k4.vrp") + " --sol " + wrong_sol, wrong_sol + ": "},
           Case{"--cvrp " + tmp.file("none.vrp"), "none.vrp: cannot open file"},
           Case{"--cvrp " + bad_vrp + " --vrptw " + late, "give exactly one of"},
           Case{"--cvrp " + test::dataPath("vrp/cvrp/E-n13-k4.vrp") + " --method genetic", "--method"},
           Case{"--cvrp " + test::dataPath("vrp/cvrp/E-n13-k4.vrp") + " --time-limit-s -1", "--time-limit-s"},
       }) {
    const std::string out = tmp.file("out");
    const auto r = runGmaponet("route " + c.args + " --out " + out, tmp);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_LT(r.err.size(), 400u) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace gmaponet
