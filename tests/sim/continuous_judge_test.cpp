// Closed-loop flights judged in continuous time (sim/continuous_judge.hpp): one constructed flight
// per way the judgement can relate to the grid's, and properties over random flights.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>

#include "core/reachability.hpp"
#include "sim/continuous_judge.hpp"
#include "sim/flight.hpp"
#include "sim/pilots.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace gmaponet::sim {
namespace {

using core::Cell;
using core::Vec3;

// A mover at positions[k] at step k − 1 (held after the last).
traffic::MoverTrack mover(std::vector<Vec3> positions) {
  traffic::MoverTrack t;
  t.positions_m = std::move(positions);
  t.half_extent_m = Vec3::Constant(0.45);
  return t;
}

traffic::Traffic trafficOf(std::vector<traffic::MoverTrack> movers) {
  traffic::Traffic t;
  t.movers = std::move(movers);
  t.time_step_s = 1.0;
  return t;
}

// A flight of the given cells (one per completed move) that ended as `end` at `end_step`, with the
// cell decided at each step (the last one, on a collision, the move that collided).
FlightResult flight(std::vector<Cell> cells, std::vector<Cell> decided, FlightEnd end, int end_step) {
  FlightResult f;
  f.cells = std::move(cells);
  f.steps = static_cast<int>(f.cells.size()) - 1;
  for (const Cell& c : decided) {
    StepRecord r;
    r.decided = c;
    f.records.push_back(r);
  }
  f.end = end;
  f.end_step = end_step;
  return f;
}

const core::World& plane() {
  static const core::World world(core::VoxelGrid(8, 8, 1, 1.0));
  return world;
}

bool gridCollides(const traffic::Traffic& t, const Cell& from, const Cell& to, double t0) {
  core::MoverTimeline timeline = t.timeline(plane());
  return core::moveCollidesWithMovers(timeline, from, *moveBetween(from, to, core::Connectivity::Eight), t0);
}

ContinuousJudgement judge(const FlightResult& f, const traffic::Traffic& t) {
  return judgeContinuous(f, t, plane(), core::Connectivity::Eight, core::UavParams{}, 0.0);
}

// The grid's rule calls the diagonal move (1, 1) → (2, 2) a collision: at arrival a mover is in
// the bounding-box cell (2, 1). But it flies beside the UAV, one cell below it all step long.
TEST(ContinuousJudge, GridOnlyABoundingBoxCellTheUavNeverEnters) {
  const traffic::Traffic t = trafficOf({mover({{2.5, -0.5, 0.5}, {2.5, 0.5, 0.5}, {2.5, 1.5, 0.5}})});
  ASSERT_TRUE(gridCollides(t, {1, 1, 0}, {2, 2, 0}, 0.0));
  const ContinuousJudgement j = judge(flight({{1, 1, 0}}, {{2, 2, 0}}, FlightEnd::MoverCollision, 0), t);
  EXPECT_TRUE(j.grid_collision);
  EXPECT_FALSE(j.contact.collided);
  EXPECT_EQ(j.difference, JudgementDifference::GridOnly);
  EXPECT_EQ(j.cause, DifferenceCause::BoundingBoxCell);
  EXPECT_NEAR(j.contact.min_separation_m, 0.05, 1e-12);  // 1 − 0.5 − 0.45 apart along y
}

// A mover flying four cells per step crosses the UAV's move (1, 2) → (2, 2) half-way through it:
// clear of every cell at both ends of the step, so the flight arrives by the grid's judgement.
TEST(ContinuousJudge, ContinuousOnlyACrossingBetweenTheStepInstants) {
  const traffic::Traffic t = trafficOf({mover({{2.0, 8.5, 0.5}, {2.0, 4.5, 0.5}, {2.0, 0.5, 0.5}})});
  ASSERT_FALSE(gridCollides(t, {1, 2, 0}, {2, 2, 0}, 0.0));
  const ContinuousJudgement j = judge(flight({{1, 2, 0}, {2, 2, 0}}, {{2, 2, 0}}, FlightEnd::Goal, 0), t);
  ASSERT_TRUE(j.contact.collided);
  EXPECT_NEAR(j.contact.first_contact_s, 0.2625, 1e-12);
  EXPECT_EQ(j.contact_step, 0);
  EXPECT_EQ(j.difference, JudgementDifference::ContinuousOnly);
  EXPECT_EQ(j.cause, DifferenceCause::CrossedMidStep);
  EXPECT_NEAR(j.contact_uav_move_cells, 1.0, 1e-12);
  EXPECT_NEAR(j.contact_mover_move_cells, 4.0, 1e-12);
  EXPECT_TRUE(j.contact_cooperative);
}

// The grid's rule forbids a swap of cells, not half of one. The UAV enters (2, 2) while the mover
// leaves it sideways for (2, 3); then the UAV leaves (1, 2) while a mover enters it from (1, 3).
// At both ends of each step the two are in different cells; half-way through they overlap.
TEST(ContinuousJudge, ContinuousOnlyHalfASwap) {
  const traffic::Traffic leaving = trafficOf({mover({{2.5, 1.5, 0.5}, {2.5, 2.5, 0.5}, {2.5, 3.5, 0.5}})});
  ASSERT_FALSE(gridCollides(leaving, {1, 2, 0}, {2, 2, 0}, 0.0));
  const ContinuousJudgement a = judge(flight({{1, 2, 0}, {2, 2, 0}}, {{2, 2, 0}}, FlightEnd::Goal, 0), leaving);
  ASSERT_TRUE(a.contact.collided);
  EXPECT_NEAR(a.contact.first_contact_s, 0.05, 1e-12);
  EXPECT_EQ(a.difference, JudgementDifference::ContinuousOnly);
  EXPECT_EQ(a.cause, DifferenceCause::EnteredAsItLeft);

  const traffic::Traffic entering = trafficOf({mover({{1.5, 4.5, 0.5}, {1.5, 3.5, 0.5}, {1.5, 2.5, 0.5}})});
  ASSERT_FALSE(gridCollides(entering, {1, 2, 0}, {2, 2, 0}, 0.0));
  const ContinuousJudgement b = judge(flight({{1, 2, 0}, {2, 2, 0}}, {{2, 2, 0}}, FlightEnd::Goal, 0), entering);
  ASSERT_TRUE(b.contact.collided);
  EXPECT_EQ(b.difference, JudgementDifference::ContinuousOnly);
  EXPECT_EQ(b.cause, DifferenceCause::LeftAsItEntered);
  EXPECT_EQ(toString(b.cause), "left_as_it_entered");
}

// A mover that sits on the start at t = 0 and leaves during the first move: the grid judges cells
// on arrival, and the start is never arrived at.
TEST(ContinuousJudge, ContinuousOnlyAnOverlapAtTheStart) {
  const traffic::Traffic t = trafficOf({mover({{1.5, 1.5, 0.5}, {1.5, 1.5, 0.5}, {0.5, 1.5, 0.5}})});
  ASSERT_FALSE(gridCollides(t, {1, 1, 0}, {2, 1, 0}, 0.0));
  const ContinuousJudgement j = judge(flight({{1, 1, 0}, {2, 1, 0}}, {{2, 1, 0}}, FlightEnd::Goal, 0), t);
  ASSERT_TRUE(j.contact.collided);
  EXPECT_EQ(j.contact.first_contact_s, 0.0);
  EXPECT_EQ(j.difference, JudgementDifference::ContinuousOnly);
  EXPECT_EQ(j.cause, DifferenceCause::AtStart);
}

// The crossing of step 0, then a parked mover on the cell the UAV reaches at step 1: the grid ends
// the flight at step 1, the boxes had met in step 0.
TEST(ContinuousJudge, ContinuousEarlierThanTheGridsCollision) {
  const traffic::Traffic t = trafficOf({mover({{2.0, 8.5, 0.5}, {2.0, 4.5, 0.5}, {2.0, 0.5, 0.5}}),
                                        mover({{3.5, 2.5, 0.5}})});
  ASSERT_TRUE(gridCollides(t, {2, 2, 0}, {3, 2, 0}, 1.0));
  const ContinuousJudgement j =
      judge(flight({{1, 2, 0}, {2, 2, 0}}, {{2, 2, 0}, {3, 2, 0}}, FlightEnd::MoverCollision, 1), t);
  ASSERT_TRUE(j.contact.collided);
  EXPECT_EQ(j.contact.first_mover, 0u);
  EXPECT_EQ(j.contact_step, 0);
  EXPECT_EQ(j.difference, JudgementDifference::ContinuousEarlier);
  EXPECT_EQ(j.cause, DifferenceCause::CrossedMidStep);
}

// The grid's and the continuous judgement agree on a mover parked on the target.
TEST(ContinuousJudge, AgreesOnAMoverOnTheTarget) {
  const traffic::Traffic t = trafficOf({mover({{2.5, 2.5, 0.5}})});
  const ContinuousJudgement j = judge(flight({{1, 2, 0}}, {{2, 2, 0}}, FlightEnd::MoverCollision, 0), t);
  ASSERT_TRUE(j.contact.collided);
  EXPECT_EQ(j.contact_step, 0);
  EXPECT_NEAR(j.contact.first_contact_s, 0.05, 1e-12);  // the faces meet 1 − 0.95 into the step
  EXPECT_EQ(j.difference, JudgementDifference::None);
  EXPECT_EQ(j.cause, DifferenceCause::None);
  EXPECT_EQ(toString(j.difference), "none");
  EXPECT_EQ(toString(JudgementDifference::ContinuousEarlier), "continuous_earlier");
  EXPECT_EQ(toString(DifferenceCause::BoundingBoxCell), "bounding_box_cell");
}

bool overlapAt(const core::BoxTrack& a, const core::BoxTrack& b, double t) {
  const Vec3 d = b.positionAt(t) - a.positionAt(t);
  return ((d.cwiseAbs() - (a.half_extent_m + b.half_extent_m)).maxCoeff() < 0.0);
}

// Random flights through stochastic traffic (a pilot that picks a random statically legal move every
// step): the judgement agrees with 64 samples per step, the grid's collisions that the boxes confirm
// are found in the same step, a grid-only collision is always a bounding-box cell, a continuous-only
// or earlier contact between the steps holds at no step instant, and the flown length, time and
// eq 32 terms are the grid flight's.
TEST(ContinuousJudge, RandomFlightsAgreeWithDenseSamplingAndTheGridsRule) {
  const core::Scenario sc = test::proceduralScenario(12, 12, 3, 24, 5);
  const core::World& world = sc.world;
  const core::VoxelGrid& grid = world.grid();
  const core::Connectivity conn = core::Connectivity::TwentySix;
  FlightSettings fs;
  fs.max_steps = 30;
  core::UavParams uav;
  const double load = 2.5;
  std::map<JudgementDifference, int> seen;
  int agreed_collisions = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const traffic::Traffic t = traffic::simulateTraffic(world, traffic::DeviationSettings::fromLevel(1.0), 30, seed);
    std::mt19937_64 rng(seed);
    test::ScriptedPilot pilot([&](int, const PilotInput& in) {
      std::vector<Cell> options;
      for (const core::Move& m : movesWithWait(conn)) {
        const Cell n{in.agent.x + m.dx, in.agent.y + m.dy, in.agent.z + m.dz};
        if (grid.inBounds(n) && core::moveLegal(in.agent, m, [&](const Cell& c) { return grid.occupied(c); }))
          options.push_back(n);
      }
      return std::vector<Cell>{in.agent, options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)]};
    });
    const Mission m{sc.name, &world, sc.start, sc.goal};
    const FlightResult f = fly(m, t, pilot, fs, seed);
    const ContinuousJudgement j = judgeContinuous(f, t, world, conn, uav, load);
    ++seen[j.difference];
    EXPECT_NEAR(j.flown_length_m, f.length_m, 1e-9);
    EXPECT_NEAR(j.flown_time_s, f.timeS(world.timeStep()), 1e-9);
    EXPECT_NEAR(j.flown_objective.time_s, f.timeS(world.timeStep()), 1e-6);
    EXPECT_NEAR(j.flown_objective.energy, uav.energy_coeff * load * f.length_m, 1e-9);

    std::vector<Cell> flown = f.cells;
    if (f.end == FlightEnd::MoverCollision) flown.push_back(f.records.back().decided);
    const core::BoxTrack box = flownBoxTrack(flown, grid, world.timeStep());
    const std::vector<core::BoxTrack> movers = moverBoxTracks(t);
    const double dt = world.timeStep();
    const int pieces = static_cast<int>(flown.size()) - 1;
    double sampled_gap = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= pieces * 64; ++k) {
      const double time = k * dt / 64.0;
      for (const core::BoxTrack& b : movers) {
        if (overlapAt(box, b, time)) {
          EXPECT_LE(j.contact.first_contact_s, time + 1e-9) << seed;
        }
        sampled_gap = std::min(sampled_gap, core::boxGap(b.positionAt(time) - box.positionAt(time),
                                                         box.half_extent_m + b.half_extent_m));
      }
    }
    EXPECT_LE(j.contact.min_separation_m, sampled_gap + 1e-9) << seed;
    if (j.grid_collision && j.difference == JudgementDifference::None) {
      EXPECT_EQ(j.contact_step, f.end_step) << seed;
      ++agreed_collisions;
    }
    if (j.difference == JudgementDifference::GridOnly) {
      EXPECT_EQ(j.cause, DifferenceCause::BoundingBoxCell) << seed;
    }
    if (ContinuousJudgement::betweenSteps(j.cause)) {
      for (int k = 1; k <= j.contact_step + 1; ++k) {
        for (const core::BoxTrack& b : movers) EXPECT_FALSE(overlapAt(box, b, k * dt)) << seed << " step " << k;
      }
    }
  }
  // The random flights meet movers: some collide by both judgements in the same step.
  EXPECT_GT(agreed_collisions, 0);
  for (const auto& [d, n] : seen) std::cout << toString(d) << ": " << n << " flights\n";
}

}  // namespace
}  // namespace gmaponet::sim
