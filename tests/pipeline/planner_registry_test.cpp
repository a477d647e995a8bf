// The one planner registry: every name once, each planner in the loops it says, and an error that
// names the loop when a planner is asked for in the other one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <string>

#include "core/data_root.hpp"
#include "core/error.hpp"
#include "pipeline/planner_factory.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::pipeline {
namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerRegistry, EveryNameIsUniqueAndRunsInAtLeastOneLoop) {
  std::set<std::string> names;
  for (const auto& e : plannerRegistry()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name << " registered twice";
    EXPECT_TRUE(e.plan || e.fly) << e.name << " runs in no loop";
    EXPECT_FALSE(e.summary.empty()) << e.name;
  }
}

TEST(PlannerRegistry, TheOpenAndClosedLoopListsComeFromTheOneTable) {
  const std::vector<std::string> open{"astar", "jps",      "rrtstar",        "informed_rrtstar",
                                      "bitstar", "apf",    "gmaponet",       "gmaponet_shield"};
  const std::vector<std::string> closed{"astar_replan", "astar_static", "sipp",           "rrtstar",
                                        "apf",          "gmaponet",     "gmaponet_shield"};
  EXPECT_EQ(plannerNames(), open);
  EXPECT_EQ(pilotNames(), closed);
}

TEST(PlannerRegistry, EveryClassicalPlannerIsBuiltInEachOfItsLoops) {
  PlannerOptions po;
  sim::PilotOptions fo;
  for (const auto& e : plannerRegistry()) {
    if (e.name.rfind("gmaponet", 0) == 0) continue;  // needs a policy: below
    if (e.plan) {
      EXPECT_NE(makePlanner(e.name, po), nullptr) << e.name;
    }
    if (e.fly) {
      EXPECT_EQ(makePilot(e.name, fo)->name(), e.name);
    }
  }
}

TEST(PlannerRegistry, APlannerAskedForInTheOtherLoopIsRefusedNamingItsLoop) {
  const std::string fly_only = messageOf([] { makePlanner("astar_replan", {}); });
  EXPECT_NE(fly_only.find("--planner"), std::string::npos) << fly_only;
  EXPECT_NE(fly_only.find("only in the closed loop"), std::string::npos) << fly_only;
  const std::string plan_only = messageOf([] { makePilot("bitstar", {}); });
  EXPECT_NE(plan_only.find("--planners"), std::string::npos) << plan_only;
  EXPECT_NE(plan_only.find("only in the open loop"), std::string::npos) << plan_only;
  const std::string unknown = messageOf([] { makePlanner("teleport", {}); });
  EXPECT_NE(unknown.find("unknown planner 'teleport' (choose from astar, "), std::string::npos) << unknown;
}

// Jump point search plans only: fly refuses it, and a connectivity it does not prune is refused by name.
TEST(PlannerRegistry, JumpPointSearchIsOpenLoopAndEightConnected) {
  const std::string fly = messageOf([] { makePilot("jps", {}); });
  EXPECT_NE(fly.find("only in the open loop"), std::string::npos) << fly;
  PlannerOptions four;
  four.connectivity = core::Connectivity::Four;
  const std::string conn = messageOf([&] { makePlanner("jps", four); });
  EXPECT_NE(conn.find("--connectivity"), std::string::npos) << conn;
  PlannerOptions eight;
  eight.connectivity = core::Connectivity::Eight;
  EXPECT_EQ(makePlanner("jps", eight)->name(), "jps");
}

// Without a policy folder both loops load the shipped one (core/data_root.hpp); where the data folder
// holds none, both say how to give one.
TEST(PlannerRegistry, TheLearnedPlannersNeedAPolicyInBothLoops) {
  EXPECT_NE(makePlanner("gmaponet", {}), nullptr);
  EXPECT_EQ(makePilot("gmaponet_shield", {})->name(), "gmaponet_shield");
  const test::TempDir empty;  // a data folder without models/
  setenv(core::kDataDirVariable, empty.path().c_str(), 1);
  const std::string planner = messageOf([] { makePlanner("gmaponet", {}); });
  const std::string pilot = messageOf([] { makePilot("gmaponet_shield", {}); });
  unsetenv(core::kDataDirVariable);
  EXPECT_NE(planner.find("--policy"), std::string::npos) << planner;
  EXPECT_NE(pilot.find("--policy"), std::string::npos) << pilot;
  PlannerOptions po;
  po.policy_dir = std::string(GMAPONET_SOURCE_DIR) + "/models/gmaponet-3d";
  EXPECT_NE(makePlanner("gmaponet", po), nullptr);
  sim::PilotOptions fo;
  fo.policy_dir = po.policy_dir;
  EXPECT_EQ(makePilot("gmaponet_shield", fo)->name(), "gmaponet_shield");
}

}  // namespace
}  // namespace gmaponet::pipeline
