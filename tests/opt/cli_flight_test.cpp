// `gmaponet plan --smooth … --export …` and `gmaponet export` end to end.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/builtin_scenarios.hpp"
#include "core/export/flight_track.hpp"
#include "core/io/scenario_json.hpp"
#include "tests/cli/cli_runner.hpp"

namespace gmaponet {
namespace {

namespace fs = std::filesystem;
using test::runGmaponet;

TEST(CliFlight, PlanSmoothsAndWritesEveryExport) {
  test::TempDir tmp;
  const std::string out = tmp.file("pf");
  const auto r = runGmaponet("plan --builtin paper-flight --smooth ipopt --export all --out " + out, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  const std::vector<std::string> expected = {"path.csv",           "path.json",         "trajectory.csv",
                                             "trajectory.json",    "mission.waypoints", "mission.plan",
                                             "trajectory.geojson", "summary.json"};
  EXPECT_EQ(summary["files"].get<std::vector<std::string>>(), expected);
  for (const auto& f : expected) EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto& sm = summary["smoother"];
  EXPECT_EQ(sm["status"], "solved");
  EXPECT_EQ(sm["solver_status"], "Solve_Succeeded");
  EXPECT_GT(sm["solve_ms"].get<double>(), 0.0);
  const double F = sm["objective"]["F"].get<double>();
  EXPECT_NEAR(F, sm["objective"]["time_s"].get<double>() + sm["objective"]["energy"].get<double>(), 1e-9);
  EXPECT_LT(F, sm["objective_before"]["F"].get<double>());
  EXPECT_TRUE(sm["validation"]["ok"].get<bool>());
  EXPECT_NEAR(summary["trajectory"]["flight_time_s"].get<double>(), sm["flight_time_s"].get<double>(), 1e-9);
  EXPECT_EQ(summary["trajectory"]["source"], "ipopt");
  const core::io::FlightTrack track = core::io::loadTrajectoryJson(out + "/trajectory.json");
  EXPECT_EQ(track.points.size(), sm["waypoints"].get<std::size_t>());
  EXPECT_NEAR(track.points.back().t_s - track.points.front().t_s, sm["flight_time_s"].get<double>(), 1e-6);
  EXPECT_EQ(test::readAll(out + "/mission.waypoints").rfind("QGC WPL 110\n", 0), 0u);
  EXPECT_NE(r.out.find("ipopt solved"), std::string::npos) << r.out;
}

// `--smooth nlopt` on the built-in 3D scenarios (the exact A* path, moving drones in paper-flight):
// the default NLopt algorithm solves, the validator passes, every export is written, and F (eq 32)
// is Ipopt's within 1e-3 relative. paper-3d (12 waypoints) goes to SLSQP, paper-flight (132) to the
// sparse augmented Lagrangian, which is the case SLSQP could not solve in its 10 s budget.
TEST(CliFlight, NloptSolvesAndValidatesTheBuiltinFlightsWithIpoptsF) {
  for (const auto& [scenario, algorithm] :
       {std::pair<std::string, std::string>{"paper-3d", "nlopt:LD_SLSQP"}, {"paper-flight", "nlopt:AUGLAG_SPARSE"}}) {
    test::TempDir tmp;
    const std::string base = "plan --builtin " + scenario + " --planner astar --export all --out ";
    const auto n = runGmaponet(base + tmp.file("n") + " --smooth nlopt", tmp);
    ASSERT_EQ(n.code, 0) << scenario << ": " << n.out << n.err;
    const auto i = runGmaponet(base + tmp.file("i") + " --smooth ipopt", tmp);
    ASSERT_EQ(i.code, 0) << scenario << ": " << i.err;
    const auto summary = nlohmann::json::parse(test::readAll(tmp.file("n") + "/summary.json"));
    const auto& sm = summary["smoother"];
    EXPECT_EQ(sm["solver"], algorithm) << scenario;
    EXPECT_EQ(sm["status"], "solved") << scenario << ": " << sm["solver_status"];
    EXPECT_TRUE(sm["validation"]["ok"].get<bool>()) << scenario << ": " << sm["validation"]["brief"];
    EXPECT_EQ(summary["trajectory"]["source"], "nlopt") << scenario;
    EXPECT_EQ(summary["files"].size(), 8u) << scenario;
    EXPECT_TRUE(fs::exists(tmp.file("n") + "/mission.waypoints")) << scenario;
    const double F = sm["objective"]["F"].get<double>();
    const double F_ipopt =
        nlohmann::json::parse(test::readAll(tmp.file("i") + "/summary.json"))["smoother"]["objective"]["F"];
    EXPECT_NEAR(F, F_ipopt, 1e-3 * F_ipopt) << scenario;
    EXPECT_LT(F, sm["objective_before"]["F"].get<double>()) << scenario;
  }
}

// The README's main command (scripts/run.sh): shipped policy -> Ipopt -> validator -> every export.
TEST(CliFlight, TheMainCommandFliesThePolicysPathOnPaperFlight) {
  test::TempDir tmp;
  const std::string out = tmp.file("main");
  const std::string policy = std::string(GMAPONET_SOURCE_DIR) + "/models/gmaponet-3d";
  const auto r = runGmaponet(
      "plan --builtin paper-flight --planner gmaponet --policy " + policy + " --smooth ipopt --export all --out " + out,
      tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto summary = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_EQ(summary["planner"], "gmaponet");
  EXPECT_EQ(summary["status"], "success");
  EXPECT_TRUE(summary["validation"]["ok"].get<bool>());
  EXPECT_EQ(summary["files"].size(), 8u);
  const auto astar = runGmaponet("plan --builtin paper-flight --planner astar --out " + tmp.file("astar"), tmp);
  ASSERT_EQ(astar.code, 0) << astar.err;
  const auto ref = nlohmann::json::parse(test::readAll(tmp.file("astar") + "/summary.json"));
  // The policy never saw this map; its coarse path is as long as exact A*'s.
  EXPECT_NEAR(summary["length_m"].get<double>(), ref["length_m"].get<double>(), 1e-6);
  const auto& sm = summary["smoother"];
  EXPECT_EQ(sm["status"], "solved");
  EXPECT_TRUE(sm["validation"]["ok"].get<bool>());
  EXPECT_LT(sm["objective"]["F"].get<double>(), sm["objective_before"]["F"].get<double>());
}

TEST(CliFlight, ExportConvertsATrajectoryToTheSameFilesPlanWrote) {
  test::TempDir tmp;
  const std::string a = tmp.file("a");
  ASSERT_EQ(runGmaponet("plan --builtin paper-3d --smooth ipopt --export json,qgc,plan,geojson --out " + a, tmp).code,
            0);
  const std::string b = tmp.file("b");
  const auto r =
      runGmaponet("export --trajectory " + a + "/trajectory.json --formats qgc,plan,geojson,csv --out " + b, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"mission.waypoints", "mission.plan", "trajectory.geojson"}) {
    EXPECT_EQ(test::readAll(a + "/" + f), test::readAll(b + "/" + f)) << f;
  }
  EXPECT_TRUE(fs::exists(b + "/trajectory.csv"));
}

TEST(CliFlight, BadTrajectoryIsExitTwoNamingFileAndFieldWithNoOutput) {
  test::TempDir tmp;
  const std::string a = tmp.file("a");
  ASSERT_EQ(runGmaponet("plan --builtin paper-3d --smooth none --export json --out " + a, tmp).code, 0);
  auto j = nlohmann::json::parse(test::readAll(a + "/trajectory.json"));
  j["points"][2].erase("speed_mps");
  const std::string bad = tmp.write("bad.json", j.dump());
  const std::string out = tmp.file("never");
  const auto r = runGmaponet("export --trajectory " + bad + " --formats all --out " + out, tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("points[2].speed_mps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(runGmaponet("export --trajectory " + a + "/trajectory.json --formats kml --out " + out, tmp).code, 2);
  EXPECT_EQ(runGmaponet("plan --builtin paper-3d --smooth cplex --out " + out, tmp).code, 2);
  EXPECT_EQ(runGmaponet("plan --builtin paper-3d --export kml --out " + out, tmp).code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliFlight, InfeasibleSmoothingExitsOneAndWritesNoFlightFiles) {
  test::TempDir tmp;
  nlohmann::json j = core::io::toJson(core::builtinScenario("paper-3d"));
  j["uav"]["max_flight_time_s"] = 30.0;  // the path needs about a minute even at 14 m/s
  const std::string f = tmp.write("short.json", j.dump());
  const std::string out = tmp.file("o");
  const auto r = runGmaponet("plan --scenario " + f + " --smooth ipopt --export all --out " + out, tmp);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const auto summary = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_EQ(summary["smoother"]["status"], "infeasible");
  EXPECT_FALSE(summary["smoother"]["usable"].get<bool>());
  // The fallback is reported with what it breaks (eq 36 at grid speed), and never exported.
  EXPECT_EQ(summary["trajectory"]["source"], "fallback-as-planned");
  EXPECT_FALSE(summary["trajectory"]["validation"]["ok"].get<bool>());
  EXPECT_FALSE(fs::exists(out + "/trajectory.json"));
  EXPECT_FALSE(fs::exists(out + "/mission.waypoints"));
}

// The smoothing-failure rule of the leg pipeline (pipeline/leg.hpp), asserted in every command
// that flies legs: the leg fails (exit 1), its fallback (the coarse path flown as planned) is
// reported with what it breaks, and no flight file is written from it. The world's flight layer
// (z = 75 m) lies below the eq 33 band (80 m above the ground): A* plans, the smoother finds no
// corridor, at once.
std::string lowWorldScenario() {
  return R"({"version": 1, "name": "low", "start": [0, 0, 1], "goal": [7, 0, 1], "load_kg": 1.0,
             "world": {"size": [8, 8, 3], "cell_size_m": 50.0,
                       "obstacle_boxes": [{"min": [3, 0, 0], "max": [4, 5, 2]}]},
             "uav": {"min_clearance_m": 80.0}})";
}

TEST(SmoothingFailureRule, PlanFailsTheQueryAndExportsNothing) {
  test::TempDir tmp;
  const std::string f = tmp.write("low.json", lowWorldScenario());
  const std::string out = tmp.file("o");
  const auto r = runGmaponet("plan --scenario " + f + " --smooth ipopt --export all --out " + out, tmp);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const auto summary = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_EQ(summary["status"], "success");
  EXPECT_TRUE(summary["validation"]["ok"].get<bool>());  // the coarse path itself is fine
  EXPECT_EQ(summary["smoother"]["status"], "no_corridor");
  EXPECT_EQ(summary["trajectory"]["source"], "fallback-as-planned");
  EXPECT_NE(summary["trajectory"]["validation"]["brief"].get<std::string>().find("altitude_low"), std::string::npos);
  EXPECT_EQ(summary["files"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"path.csv", "path.json", "summary.json"}));
  for (const char* name :
       {"trajectory.csv", "trajectory.json", "mission.waypoints", "mission.plan", "trajectory.geojson"}) {
    EXPECT_FALSE(fs::exists(out + "/" + name)) << name;
  }
  // Without the trajectory stage the same query flies as planned and exports.
  const std::string none = tmp.file("none");
  ASSERT_EQ(runGmaponet("plan --scenario " + f + " --smooth none --export json --out " + none, tmp).code, 0);
  EXPECT_TRUE(fs::exists(none + "/trajectory.json"));
}

TEST(SmoothingFailureRule, SolveFailsTheInstanceAndFliesTheLegsAsPlannedInTheReport) {
  test::TempDir tmp;
  nlohmann::json instance = {{"version", 1},
                             {"name", "low-delivery"},
                             {"scenario", nlohmann::json::parse(lowWorldScenario())},
                             {"depot", {0, 0, 1}},
                             {"customers",
                              {{{"name", "a"}, {"cell", {7, 0, 1}}, {"load_kg", 1.0}},
                               {{"name", "b"}, {"cell", {7, 7, 1}}, {"load_kg", 0.5}}}},
                             {"fleet", {{"count", 1}, {"capacity_kg", 3.0}}}};
  const std::string f = tmp.write("d.json", instance.dump());
  const std::string out = tmp.file("o");
  const auto r = runGmaponet("solve --instance " + f + " --ruin-iterations 50 --export all --out " + out, tmp);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_FALSE(fs::exists(out + "/uav-1")) << "a mission was written from a failed leg";
  const auto j = nlohmann::json::parse(test::readAll(out + "/delivery.json"));
  EXPECT_EQ(j["status"], "leg_failed");
  EXPECT_FALSE(j["sorties"][0]["exported"].get<bool>());
  EXPECT_NE(j["message"].get<std::string>().find("smoothing failed: no_corridor"), std::string::npos) << j["message"];
  EXPECT_FALSE(j["all_valid"].get<bool>());
  const auto& legs = j["legs"];
  ASSERT_EQ(legs.size(), 3u);  // depot -> a -> b -> depot (or the reverse) in one sortie
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_EQ(legs[i]["status"], "success");
    EXPECT_EQ(legs[i]["smoother"], "no_corridor");
    EXPECT_FALSE(legs[i]["valid"].get<bool>());
    EXPECT_NE(legs[i]["violations"].get<std::string>().find("altitude_low"), std::string::npos);
    EXPECT_GT(legs[i]["F"].get<double>(), 0.0);  // the fallback is priced
    if (i > 0) {                                 // after the drop hold at the customer
      EXPECT_DOUBLE_EQ(legs[i]["depart_s"].get<double>(),
                       legs[i - 1]["arrive_s"].get<double>() + j["deconfliction"]["drop_hold_s"].get<double>());
    }
  }
  const double F = j["F"].get<double>();
  double sum = 0.0;
  for (const auto& l : legs) sum += l["F"].get<double>();
  EXPECT_NEAR(sum, F, 1e-9 * F);
}

TEST(SmoothingFailureRule, BenchCountsTheRunAsNotSolved) {
  test::TempDir tmp;
  const std::string f = tmp.write("low.json", lowWorldScenario());
  const std::string rows = tmp.file("rows.csv");
  const auto r = runGmaponet("bench --scenario " + f + " --planners astar --smooth ipopt --out " + rows, tmp);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["astar"]["solved"], 0);
  EXPECT_EQ(j["astar"]["smoothing_failed"], 1);
  EXPECT_EQ(j["astar"]["invalid"], 0);  // the planner's path itself passed
  const std::string csv = test::readAll(rows);
  EXPECT_NE(csv.find(",smoother_status,flight,F,smooth_ms,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",no_corridor,fallback-as-planned,"), std::string::npos) << csv;
  // The path alone (no trajectory stage) is solved; a smoothable scenario is solved with its F.
  const auto plain = runGmaponet("bench --scenario " + f + " --planners astar", tmp);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out)["astar"]["solved"], 1);
  const auto good = runGmaponet("bench --builtin paper-3d --planners astar --smooth ipopt", tmp);
  ASSERT_EQ(good.code, 0) << good.err;
  const auto g = nlohmann::json::parse(good.out)["astar"];
  EXPECT_EQ(g["solved"], 1);
  EXPECT_EQ(g["smoothing_failed"], 0);
  EXPECT_GT(g["mean_F"].get<double>(), 0.0);
}

TEST(CliFlight, AsPlannedExportReportsWhatTheUnsmoothedPathBreaks) {
  test::TempDir tmp;
  const std::string out = tmp.file("p2");
  ASSERT_EQ(runGmaponet("plan --builtin paper-2d --export csv --out " + out, tmp).code, 0);
  const auto summary = nlohmann::json::parse(test::readAll(out + "/summary.json"));
  EXPECT_EQ(summary["trajectory"]["source"], "as-planned");
  EXPECT_FALSE(summary["trajectory"]["validation"]["ok"].get<bool>());  // 90° corners break the 60° limit
  EXPECT_EQ(summary["trajectory"]["validation"]["violations"][0]["kind"], "turn_angle");
  EXPECT_FALSE(summary.contains("smoother"));
}

}  // namespace
}  // namespace gmaponet
