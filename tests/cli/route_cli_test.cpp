// `gmaponet route`: routing benchmarks without a map (CVRPLIB, Solomon, MTVRPTWR), outputs and bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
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

// MTVRPTWR (multi-trip, windows, release dates): `<name>.sol` in the instances' own form, which
// reads back as a feasible reference pricing to its stated cost; bad input exits 2 naming the file
// and the field, with no output.
TEST(RouteCli, MultiTripInstanceWritesItsSolutionInTheSameForm) {
  test::TempDir tmp;
  const std::string vrp = test::dataPath("vrp/mtvrptwr/R201R0.5.vrp");
  const std::string out = tmp.file("mt");
  const auto r = runGmaponet("route --vrplib " + vrp + " --sol " + test::dataPath("vrp/mtvrptwr/R201R0.5.sol") +
                                 " --iterations 20 --out " + out,
                             tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("best known 14426"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vehicles (fleet 8)"), std::string::npos) << r.out;
  const std::string sol = test::readAll(out + "/R201R0.5.sol");
  EXPECT_NE(sol.find("Route #1:"), std::string::npos) << sol;
  EXPECT_NE(sol.find("\nCost: "), std::string::npos) << sol;
  const auto j = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_TRUE(j["runs"][0]["feasible"].get<bool>());
  EXPECT_LE(j["runs"][0]["vehicles"].size(), 8u);
  const auto again = runGmaponet("route --vrplib " + vrp + " --sol " + out + "/R201R0.5.sol --iterations 1 --out " +
                                     tmp.file("again"),
                                 tmp);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("best known " + std::to_string(j["runs"][0]["cost"].get<long long>())), std::string::npos)
      << again.out;
  const std::string wrong = tmp.write("wrong.sol", "Route #1: 1 2\nCost: 5\n");
  const std::string cvrp = test::dataPath("vrp/cvrp/E-n13-k4.vrp");
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--vrplib " + cvrp, cvrp + ": line 3: TYPE"},
           {"--vrplib " + vrp + " --sol " + wrong, wrong + ": not a feasible solution"},
           {"--vrplib " + vrp + " --cvrp " + cvrp, "give exactly one of"}}) {
    const auto bad = runGmaponet("route " + args + " --out " + tmp.file("bad"), tmp);
    EXPECT_EQ(bad.code, 2) << args;
    EXPECT_NE(bad.err.find(says), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(tmp.file("bad")));
  }
}

// `solve` on the delivery with deadlines in data/: MTCR is printed and written, and equals the
// on-time fraction recomputed here from the drop times of the sorties and the file's deadlines.
TEST(SolveCli, DeliveryWithDeadlinesReportsMtcrOfTheDropsAsFlown) {
  test::TempDir tmp;
  const std::string file = test::dataPath("vrp/delivery/A-n32-k5-deadlines.json");
  const std::string out = tmp.file("d");
  const auto r = runGmaponet("solve --instance " + file + " --smooth none --out " + out, tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(", MTCR "), std::string::npos) << r.out;
  const auto instance = nlohmann::json::parse(test::readAll(file));
  std::map<std::string, double> deadline;
  for (const auto& c : instance["customers"]) {
    if (c.contains("deadline_s")) deadline[c["name"].get<std::string>()] = c["deadline_s"].get<double>();
  }
  ASSERT_EQ(deadline.size(), 10u);
  const auto j = nlohmann::json::parse(test::readAll(out + "/delivery.json"));
  int on_time = 0, served = 0;
  for (const auto& s : j["sorties"]) {
    ASSERT_EQ(s["drop_s"].size(), s["customers"].size());
    for (std::size_t k = 0; k < s["customers"].size(); ++k) {
      const auto it = deadline.find(s["customers"][k].get<std::string>());
      if (it == deadline.end()) continue;
      ++served;
      on_time += s["drop_s"][k].get<double>() <= it->second + 1e-9 ? 1 : 0;
    }
  }
  EXPECT_EQ(served, 10);
  EXPECT_EQ(j["timeliness"]["customers_with_deadline"], 10);
  EXPECT_EQ(j["timeliness"]["on_time"], on_time);
  EXPECT_DOUBLE_EQ(j["mtcr"].get<double>(), on_time / 10.0);
  // A bad router name is refused before anything is computed.
  const auto bad = runGmaponet("solve --instance " + file + " --router savings --out " + tmp.file("bad"), tmp);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--router"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp.file("bad")));
}

}  // namespace
}  // namespace gmaponet
