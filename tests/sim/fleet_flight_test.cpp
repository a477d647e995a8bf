// A fleet flown together in the closed loop (sim/fleet_flight.hpp): crossing paths kept apart by the
// intent exchange and lost without it, a late sortie shifting the next, the same seed the same day.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/world.hpp"
#include "sim/fleet_flight.hpp"
#include "sim/pilots.hpp"
#include "sim/shield.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet {
namespace {

using core::Cell;

// 21 × 21 × 3 cells of 10 m, nothing in the way; the depot in a corner at z = 1 and its pad below.
core::World openWorld() { return core::World(core::VoxelGrid(21, 21, 3, 10.0), {}, {}, {}, 1.0); }

sim::FleetFlightSettings settingsFor(bool share) {
  sim::FleetFlightSettings s;
  s.flight.max_steps = 400;
  s.flight.prediction.model = traffic::PredictionModel::Intent;
  s.depot = {0, 0, 1};
  s.pad_m = core::Vec3(5.0, 5.0, 0.0);
  s.pad_slot_s = 2.0;
  s.turnaround_s = 10.0;
  s.separation_m = 10.0;
  s.share_intents = share;
  return s;
}

sim::FleetStop stop(Cell c, double earliest_s = 0.0) {
  sim::FleetStop s;
  s.cell = c;
  s.earliest_s = earliest_s;
  s.on_board_kg = 1.0;
  s.label = 0;
  return s;
}

sim::FleetStop home() {
  sim::FleetStop s;
  s.cell = {0, 0, 1};
  s.drop = false;
  return s;
}

struct Pilots {
  std::vector<std::unique_ptr<sim::Pilot>> owned;
  std::vector<sim::Pilot*> raw;
  explicit Pilots(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      owned.push_back(std::make_unique<sim::ShieldedPilot>(sim::makeSippPilot({}), sim::ShieldSettings{}));
      raw.push_back(owned.back().get());
    }
  }
};

// UAV 1 waits at (0, 10) and UAV 2 at (10, 0) until t = 60 s, then each flies 20 cells straight on:
// their lines cross at (10, 10), which both reach 10 steps later, at the same step.
std::vector<std::vector<sim::FleetSortie>> crossingPlans() {
  sim::FleetSortie a;
  a.stops = {stop({0, 10, 1}, 60.0), stop({20, 10, 1}), home()};
  sim::FleetSortie b;
  b.planned_takeoff_s = 0.0;
  b.stops = {stop({10, 0, 1}, 60.0), stop({10, 20, 1}), home()};
  return {{a}, {b}};
}

sim::FleetFlightResult flyCrossing(bool share) {
  const core::World world = openWorld();
  const traffic::Traffic traffic = traffic::simulateTraffic(world, {}, 401, 1);
  Pilots pilots(2);
  return sim::flyFleet(world, traffic, nullptr, crossingPlans(), pilots.raw, settingsFor(share), 7);
}

TEST(FleetFlight, CrossingPathsKeepTheSeparationWithIntents) {
  const sim::FleetFlightResult r = flyCrossing(true);
  EXPECT_EQ(r.losses_of_separation, 0);
  EXPECT_EQ(r.collisions(), 0);
  EXPECT_GE(r.min_separation_m, 10.0 - 1e-9);
  for (const auto& u : r.uavs) {
    EXPECT_EQ(u.end, sim::FlightEnd::Goal);
    ASSERT_EQ(u.sorties.size(), 1u);
    EXPECT_TRUE(u.sorties[0].completed());
    // Both parcels dropped at 60 s or later (the stop's earliest time).
    EXPECT_GE(u.sorties[0].drop_s[0], 60.0 - 1e-9);
    EXPECT_GE(u.intents_published, 3);
  }
}

TEST(FleetFlight, CrossingPathsLoseTheSeparationWithoutIntents) {
  const sim::FleetFlightResult r = flyCrossing(false);
  EXPECT_GE(r.losses_of_separation, 1);
  EXPECT_LT(r.min_separation_m, 10.0);
}

TEST(FleetFlight, SameSeedSameDay) {
  const sim::FleetFlightResult a = flyCrossing(true);
  const sim::FleetFlightResult b = flyCrossing(true);
  ASSERT_EQ(a.uavs.size(), b.uavs.size());
  for (std::size_t u = 0; u < a.uavs.size(); ++u) {
    ASSERT_EQ(a.uavs[u].track.size(), b.uavs[u].track.size());
    for (std::size_t i = 0; i < a.uavs[u].track.size(); ++i) {
      EXPECT_EQ(a.uavs[u].track[i].position_m, b.uavs[u].track[i].position_m);
    }
  }
  EXPECT_EQ(a.min_separation_m, b.min_separation_m);
}

// One UAV, two sorties. The first waits for a stop whose earliest time (100 s) is after the second
// sortie's planned take-off (30 s): the second leaves after the first has landed and turned around,
// and its drop is later than planned.
TEST(FleetFlight, ALateSortieShiftsTheNext) {
  const core::World world = openWorld();
  const traffic::Traffic traffic = traffic::simulateTraffic(world, {}, 401, 1);
  sim::FleetSortie first;
  first.stops = {stop({5, 5, 1}, 100.0), home()};
  sim::FleetSortie second;
  second.planned_takeoff_s = 30.0;
  second.stops = {stop({0, 8, 1}), home()};
  Pilots pilots(1);
  const sim::FleetFlightSettings s = settingsFor(true);
  const sim::FleetFlightResult r = sim::flyFleet(world, traffic, nullptr, {{first, second}}, pilots.raw, s, 3);
  ASSERT_EQ(r.uavs.size(), 1u);
  const auto& u = r.uavs[0];
  EXPECT_EQ(u.end, sim::FlightEnd::Goal);
  ASSERT_EQ(u.sorties.size(), 2u);
  EXPECT_GE(u.sorties[0].drop_s[0], 100.0 - 1e-9);
  ASSERT_TRUE(u.sorties[0].completed());
  ASSERT_TRUE(u.sorties[1].completed());
  const double ground = s.turnaround_s - 2.0 * s.pad_slot_s;
  EXPECT_GE(u.sorties[1].takeoff_s, u.sorties[0].landed_s + ground - 1e-9);
  EXPECT_GT(u.sorties[1].takeoff_s, second.planned_takeoff_s + 60.0);
  EXPECT_GT(u.sorties[1].drop_s[0], u.sorties[0].landed_s);
}

TEST(FleetFlight, BadSettingsAndPlansAreRefused) {
  const core::World world = openWorld();
  const traffic::Traffic traffic = traffic::simulateTraffic(world, {}, 401, 1);
  Pilots pilots(1);
  sim::FleetSortie no_home;
  no_home.stops = {stop({5, 5, 1})};
  EXPECT_THROW(sim::flyFleet(world, traffic, nullptr, {{no_home}}, pilots.raw, settingsFor(true), 1),
               std::invalid_argument);
  sim::FleetFlightSettings s = settingsFor(true);
  s.pad_slot_s = 0.0;
  sim::FleetSortie ok;
  ok.stops = {stop({5, 5, 1}), home()};
  EXPECT_THROW(sim::flyFleet(world, traffic, nullptr, {{ok}}, pilots.raw, s, 1), std::invalid_argument);
  EXPECT_THROW(sim::flyFleet(world, traffic, nullptr, {{ok}, {ok}}, pilots.raw, settingsFor(true), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet
