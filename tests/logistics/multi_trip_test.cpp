// Multi-trip schedules and the MTVRPTWR format: the proven optima of the shipped instances validate
// and price to their stated costs (checked also by a simulation written here, independent of the
// schedule code), violations are named (capacity per trip, windows, release dates, fleet, depot
// closing), bad files name the file and the field, and the search keeps its fleet or reports the
// customers it cannot serve.

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "logistics/hgs.hpp"
#include "logistics/mtvrptwr.hpp"
#include "logistics/multi_trip.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::logistics {
namespace {

const char* const kInstances[] = {"C201R0.25", "R201R0.5", "RC201R0.75", "C2_2_01R0.5"};

std::string path(const std::string& name, const char* ext) { return test::dataPath("vrp/mtvrptwr/" + name + ext); }

/// Independent simulation: per vehicle, trips in order, each leaving at max(ready, latest release of
/// its clients), distances ⌊10 · Euclid⌋ from the coordinates; "" when feasible, `cost` the total.
std::string simulate(const VrpProblem& p, const VrpSolution& s, double& cost) {
  const auto d = [&](int a, int b) {
    const auto& ca = p.coords[static_cast<std::size_t>(a)];
    const auto& cb = p.coords[static_cast<std::size_t>(b)];
    return std::floor(10.0 * std::hypot(ca.first - cb.first, ca.second - cb.second));
  };
  cost = 0.0;
  std::vector<int> seen(p.demand.size(), 0);
  if (static_cast<int>(s.vehicles.size()) > p.max_vehicles) return "fleet";
  for (const auto& trips : s.vehicles) {
    double ready = p.window[0].earliest;
    for (int r : trips) {
      const Route& route = s.routes[static_cast<std::size_t>(r)];
      double load = 0.0, t = ready;
      for (int c : route) {
        load += p.demand[static_cast<std::size_t>(c)];
        t = std::max(t, p.release[static_cast<std::size_t>(c)]);
        ++seen[static_cast<std::size_t>(c)];
      }
      if (load > p.capacity) return "capacity";
      int at = 0;
      for (int c : route) {
        cost += d(at, c);
        t = std::max(t + d(at, c), p.window[static_cast<std::size_t>(c)].earliest);
        if (t > p.window[static_cast<std::size_t>(c)].latest) return "window";
        t += p.service[static_cast<std::size_t>(c)];
        at = c;
      }
      cost += d(at, 0);
      t += d(at, 0);
      if (t > p.window[0].latest) return "depot";
      ready = t;
    }
  }
  for (std::size_t c = 1; c < seen.size(); ++c)
    if (seen[c] != 1) return "served " + std::to_string(seen[c]) + " times";
  return "";
}

TEST(Mtvrptwr, ProvenOptimaValidateAndPriceToTheirStatedCost) {
  for (const char* name : kInstances) {
    const MultiTripInstance inst = readMtvrptwr(path(name, ".vrp"));
    const MultiTripSolutionFile f = readMultiTripSolution(path(name, ".sol"));
    EXPECT_EQ(inst.name, name);
    EXPECT_TRUE(inst.problem.multi_trip);
    EXPECT_EQ(inst.problem.max_vehicles, inst.vehicles);
    EXPECT_TRUE(f.optimal);
    EXPECT_EQ(checkSchedule(inst.problem, f.solution), "") << name;
    EXPECT_EQ(checkSolution(inst.problem, f.solution), "") << name;
    const ScheduleEvaluation e = evaluateSchedule(inst.problem, f.solution.routes, f.solution.vehicles);
    EXPECT_DOUBLE_EQ(e.cost, f.solution.cost) << name;
    EXPECT_DOUBLE_EQ(e.time_warp, 0.0) << name;
    double independent = 0.0;
    EXPECT_EQ(simulate(inst.problem, f.solution, independent), "") << name;
    EXPECT_DOUBLE_EQ(independent, f.solution.cost) << name;
    // Written back in the same form, it reads back the same.
    const MultiTripSolutionFile again = parseMultiTripSolution(formatMultiTripSolution(f.solution), "written");
    EXPECT_EQ(again.solution.routes, f.solution.routes);
    EXPECT_EQ(again.solution.vehicles, f.solution.vehicles);
    EXPECT_DOUBLE_EQ(again.solution.cost, f.solution.cost);
  }
}

TEST(Mtvrptwr, ViolationsAreNamed) {
  const MultiTripInstance inst = readMtvrptwr(path("R201R0.5", ".vrp"));
  const VrpSolution opt = readMultiTripSolution(path("R201R0.5", ".sol")).solution;
  {  // Two trips of one vehicle merged: over the capacity of a trip.
    VrpSolution s = opt;
    const int a = s.vehicles[1][0], b = s.vehicles[1][1];
    s.routes[static_cast<std::size_t>(a)].insert(s.routes[static_cast<std::size_t>(a)].end(),
                                                 s.routes[static_cast<std::size_t>(b)].begin(),
                                                 s.routes[static_cast<std::size_t>(b)].end());
    s.routes[static_cast<std::size_t>(b)].clear();
    s.vehicles[1].erase(s.vehicles[1].begin() + 1);
    EXPECT_NE(checkSchedule(inst.problem, s).find("over the capacity"), std::string::npos) << checkSchedule(inst.problem, s);
  }
  {  // Every trip on one vehicle: windows missed or the depot closed.
    VrpSolution s = opt;
    std::vector<int> all;
    for (const auto& v : s.vehicles) all.insert(all.end(), v.begin(), v.end());
    s.vehicles = {all};
    const std::string why = checkSchedule(inst.problem, s);
    EXPECT_TRUE(why.find("window closes") != std::string::npos || why.find("after it closes") != std::string::npos)
        << why;
  }
  {  // One vehicle more than the fleet.
    VrpSolution s = opt;
    s.vehicles.push_back({s.vehicles[0].back()});
    s.vehicles[0].pop_back();
    EXPECT_NE(checkSchedule(inst.problem, s).find("more than the fleet of 8"), std::string::npos);
  }
  {  // A release date later than the trip can wait for.
    VrpProblem p = inst.problem;
    const int c = opt.routes[0][0];
    p.release[static_cast<std::size_t>(c)] = p.window[static_cast<std::size_t>(c)].latest;
    EXPECT_NE(checkSchedule(p, opt).find("window closes"), std::string::npos) << checkSchedule(p, opt);
  }
  {  // A customer left out is reported as not served, unless listed unserved.
    VrpSolution s = opt;
    const int c = s.routes[0].back();
    s.routes[0].pop_back();
    EXPECT_NE(checkSchedule(inst.problem, s).find("is not served"), std::string::npos);
    s.unserved = {c};
    EXPECT_EQ(checkSchedule(inst.problem, s), "");
  }
}

TEST(Mtvrptwr, BadFilesNameTheFileAndTheField) {
  const std::string good = core::io::readInputFile(path("C201R0.25", ".vrp"));
  const auto error = [&](const std::string& text) {
    try {
      parseMtvrptwr(text, "bad.vrp");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_NE(error(replaced("TYPE: MTVRPTWR", "TYPE: CVRP")).find("bad.vrp: line 3: TYPE"), std::string::npos);
  EXPECT_NE(error(replaced("RELEASE_TIME_SECTION", "X_SECTION")).find("unknown section"), std::string::npos);
  EXPECT_NE(error(replaced("VEHICLES: 8\n", "")).find("bad.vrp: VEHICLES: missing"), std::string::npos);
  const std::string no_release = good.substr(0, good.find("RELEASE_TIME_SECTION")) +
                                 good.substr(good.find("VEHICLES_RELOAD_DEPOT_SECTION"));
  EXPECT_NE(error(no_release).find("bad.vrp: RELEASE_TIME_SECTION: missing"), std::string::npos) << error(no_release);
  EXPECT_NE(error(replaced("2\t311\t471", "2\t471\t311")).find("TIME_WINDOW_SECTION: node 2"), std::string::npos);
  EXPECT_NE(error(replaced("DEMAND_SECTION\n1\t0\n2\t10", "DEMAND_SECTION\n1\t0\n2\tten")).find("line"),
            std::string::npos);
  const auto sol_error = [](const std::string& text) {
    try {
      parseMultiTripSolution(text, "bad.sol");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(sol_error("Route #1: 1 0 0 2\nCost: 3\n").find("bad.sol: line 1: an empty trip"), std::string::npos);
  EXPECT_NE(sol_error("Route #1: 1 2\n").find("bad.sol: Cost: missing"), std::string::npos);
  EXPECT_NE(sol_error("Route #1: 1 x\nCost: 3\n").find("non-integer"), std::string::npos);
}

/// A line of customers at distance 10 from the depot, window [0, 100], service 10, load 1 each,
/// capacity 2: a trip of two takes 10 + 10 + 0 + 10 + 10 = 40 (both at the same spot).
VrpProblem tinyMultiTrip(int customers, int fleet) {
  VrpProblem p;
  const auto n = static_cast<std::size_t>(customers + 1);
  p.coords.assign(n, {10.0, 0.0});
  p.coords[0] = {0.0, 0.0};
  p.distance.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 1; i < n; ++i) p.distance[0][i] = p.distance[i][0] = 10.0;
  p.demand.assign(n, 1.0);
  p.demand[0] = 0.0;
  p.capacity = 2.0;
  p.window.assign(n, {0.0, 100.0});
  p.service.assign(n, 10.0);
  p.service[0] = 0.0;
  p.release.assign(n, 0.0);
  p.multi_trip = true;
  p.max_vehicles = fleet;
  return p;
}

TEST(MultiTrip, ReleaseDatesAndTurnaroundShiftTheLaterTrips) {
  VrpProblem p = tinyMultiTrip(4, 1);
  p.release[3] = 50.0;
  p.turnaround = 5.0;
  const std::vector<Route> routes{{1, 2}, {3, 4}};
  const ScheduleEvaluation e = evaluateSchedule(p, routes, {{0, 1}});
  ASSERT_EQ(e.trips.size(), 2u);
  EXPECT_DOUBLE_EQ(e.trips[0].depart, 0.0);
  EXPECT_DOUBLE_EQ(e.trips[0].back, 40.0);
  EXPECT_DOUBLE_EQ(e.trips[1].depart, 50.0);  // its release, later than the turnaround's 45
  EXPECT_DOUBLE_EQ(e.trips[1].back, 90.0);
  EXPECT_DOUBLE_EQ(e.time_warp, 0.0);
  // The release date moved past the window: time warp on that trip only.
  p.release[3] = 80.0;
  EXPECT_GT(evaluateSchedule(p, routes, {{0, 1}}).time_warp, 0.0);
  EXPECT_NE(checkSchedule(p, {routes, 0.0, {{0, 1}}, {}}), "");
}

TEST(MultiTrip, AssignTripsKeepsTheFleet) {
  const VrpProblem p = tinyMultiTrip(8, 2);  // 4 trips of 40 on 2 vehicles within 100
  const SegmentAlgebra algebra(p);
  const std::vector<Route> routes{{1, 2}, {3, 4}, {5, 6}, {7, 8}};
  const auto vehicles = assignTrips(algebra, routes);
  EXPECT_EQ(vehicles.size(), 2u);
  EXPECT_EQ(checkSchedule(p, {routes, 0.0, vehicles, {}}), "");
}

TEST(MultiTrip, SearchKeepsTheFleetOrReportsWhoItCannotServe) {
  HgsSettings s;
  s.max_iterations = 300;
  s.max_iterations_without_improvement = 300;
  {
    const VrpProblem p = tinyMultiTrip(8, 2);
    const HgsResult r = solveHgs(p, s);
    EXPECT_TRUE(r.found_by_search);
    EXPECT_EQ(checkSolution(p, r.solution), "");
    EXPECT_LE(r.solution.vehicles.size(), 2u);
    EXPECT_TRUE(r.solution.unserved.empty());
    EXPECT_DOUBLE_EQ(r.solution.cost, 80.0);  // 4 trips of 20
  }
  {
    // 12 customers need 6 trips of 40; one vehicle flies 2 within [0, 100]: 4 trips on 2 vehicles.
    const VrpProblem p = tinyMultiTrip(12, 2);
    const HgsResult r = solveHgs(p, s);
    EXPECT_FALSE(r.found_by_search);
    EXPECT_GE(r.solution.unserved.size(), 4u);  // at most 4 customers fit one vehicle's day
    EXPECT_EQ(checkSolution(p, r.solution), "");
    EXPECT_LE(r.solution.vehicles.size(), 2u);
  }
}

TEST(MultiTrip, SearchFindsFeasibleSchedulesOfTheShippedInstance) {
  const MultiTripInstance inst = readMtvrptwr(path("R201R0.5", ".vrp"));
  HgsSettings s;
  s.max_iterations = 50;  // after the initial population of 100 educated individuals
  s.max_iterations_without_improvement = 50;
  const HgsResult r = solveHgs(inst.problem, s);
  EXPECT_EQ(checkSolution(inst.problem, r.solution), "");
  EXPECT_TRUE(r.solution.unserved.empty());
  double independent = 0.0;
  EXPECT_EQ(simulate(inst.problem, r.solution, independent), "");
  EXPECT_DOUBLE_EQ(independent, r.solution.cost);
  EXPECT_GE(r.solution.cost, 14426.0);  // the proven optimum bounds every feasible schedule
}

}  // namespace
}  // namespace gmaponet::logistics
