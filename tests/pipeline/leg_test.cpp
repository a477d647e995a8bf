// The leg pipeline (pipeline::flyLeg): its stages, and its rule for a failed smoothing.

#include <gtest/gtest.h>

#include "baselines/astar.hpp"
#include "core/builtin_scenarios.hpp"
#include "core/export/flight_track.hpp"
#include "opt/smoother.hpp"
#include "pipeline/leg.hpp"

namespace gmaponet {
namespace {

using pipeline::FlightSource;
using pipeline::LegStatus;

core::Scenario paper3d() {
  return core::builtinScenario("paper-3d");
}

pipeline::LegQuery queryOf(const core::Scenario& s) {
  return {s.start, s.goal, 0.0, s.load_kg};
}

const std::vector<core::io::FlightFormat> kAll = core::io::parseFlightFormats("all", "--export");

TEST(LegPipeline, SmoothedFlightIsValidatedPricedAndExported) {
  const core::Scenario s = paper3d();
  baselines::AStar astar;
  const auto smoother = opt::makeSmoother("ipopt");
  pipeline::LegStages stages;
  stages.smoother = smoother.get();
  stages.exports = kAll;
  stages.name = s.name;
  const auto leg = pipeline::flyLeg(s.world, s.uav, astar, queryOf(s), stages);
  ASSERT_EQ(leg.status, LegStatus::Flown) << leg.message;
  EXPECT_TRUE(leg.message.empty());
  EXPECT_EQ(leg.source, FlightSource::Smoothed);
  ASSERT_TRUE(leg.smooth.has_value());
  EXPECT_TRUE(leg.smooth->usable());
  EXPECT_EQ(leg.flight.positions_m, leg.smooth->trajectory.positions_m);
  EXPECT_TRUE(leg.valid());
  EXPECT_EQ(&leg.validation(), &leg.flight_validation);
  // paper-3d has movers: the path was checked at its planned times.
  EXPECT_EQ(leg.path_times_s, core::planTimes(leg.plan, s.world));
  EXPECT_NEAR(leg.terms.total(), core::evaluateObjective(leg.flight, s.uav).total(), 1e-12);
  ASSERT_EQ(leg.files.size(), 5u);
  const auto track = core::io::readTrajectoryJson(nlohmann::json::parse(leg.files[1].second), "t.json");
  EXPECT_EQ(track.points.size(), leg.flight.positions_m.size());
}

TEST(LegPipeline, FailedSmoothingFliesTheFallbackInTheReportOnly) {
  core::Scenario s = paper3d();
  s.uav.max_flight_time_s = 30.0;  // eq 36 cannot hold: about a minute even at v_max
  baselines::AStar astar;
  const auto smoother = opt::makeSmoother("ipopt");
  pipeline::LegStages stages;
  stages.smoother = smoother.get();
  stages.exports = kAll;
  const auto leg = pipeline::flyLeg(s.world, s.uav, astar, {s.start, s.goal, 7.0, s.load_kg}, stages);
  EXPECT_EQ(leg.status, LegStatus::SmoothingFailed);
  EXPECT_FALSE(leg.flown());
  EXPECT_FALSE(leg.valid());
  EXPECT_EQ(leg.message.rfind("smoothing failed: infeasible", 0), 0u) << leg.message;
  EXPECT_EQ(leg.source, FlightSource::Fallback);
  EXPECT_FALSE(leg.exportable());
  EXPECT_TRUE(leg.files.empty());  // exports were asked for; the rule writes none
  // The fallback is the coarse path flown as planned from the query's start time, checked in full.
  const core::Trajectory expected = core::flyAsPlanned(leg.plan, s.world, s.load_kg, 7.0);
  EXPECT_EQ(leg.flight.positions_m, expected.positions_m);
  EXPECT_EQ(leg.flight.times_s, expected.times_s);
  EXPECT_GT(leg.flight_validation.count(core::ViolationKind::FlightTime), 0u);
  EXPECT_EQ(&leg.validation(), &leg.flight_validation);
  EXPECT_GT(leg.terms.total(), 0.0);
}

TEST(LegPipeline, AsPlannedIsExportedAndJudgedByThePathCheck) {
  const core::Scenario s = core::builtinScenario("paper-2d");
  baselines::AStar astar;
  pipeline::LegStages stages;
  stages.exports = kAll;
  const auto leg = pipeline::flyLeg(s.world, s.uav, astar, queryOf(s), stages);
  ASSERT_EQ(leg.status, LegStatus::Flown);
  EXPECT_EQ(leg.source, FlightSource::AsPlanned);
  EXPECT_FALSE(leg.smooth.has_value());
  EXPECT_TRUE(leg.exportable());
  EXPECT_EQ(leg.files.size(), 5u);
  EXPECT_TRUE(leg.path_times_s.empty());  // static world, untimed planner: a geometric check
  EXPECT_EQ(&leg.validation(), &leg.path_validation);
  EXPECT_TRUE(leg.valid());
  EXPECT_GT(leg.flight_validation.count(core::ViolationKind::TurnAngle), 0u);  // reported beside it
}

TEST(LegPipeline, PathOnlyAndPlanFailure) {
  const core::Scenario s = paper3d();
  baselines::AStar astar;
  pipeline::LegStages path_only;
  path_only.fly = false;
  const auto leg = pipeline::flyLeg(s.world, s.uav, astar, queryOf(s), path_only);
  EXPECT_EQ(leg.status, LegStatus::Flown);
  EXPECT_FALSE(leg.hasFlight());
  EXPECT_TRUE(leg.path_validation.ok());
  EXPECT_TRUE(leg.valid());
  // A goal inside an obstacle: the planner's status, no flight.
  core::Cell blocked{2, 0, 0};
  ASSERT_FALSE(s.world.staticFree(blocked));
  const auto failed = pipeline::flyLeg(s.world, s.uav, astar, {s.start, blocked, 0.0, 0.0});
  EXPECT_EQ(failed.status, LegStatus::PlanFailed);
  EXPECT_EQ(failed.message.rfind("invalid_goal", 0), 0u) << failed.message;
  EXPECT_FALSE(failed.hasFlight());
  EXPECT_FALSE(failed.valid());
}

}  // namespace
}  // namespace gmaponet
