// Solomon VRPTW instances, time windows and deadlines: the published optima reproduce, every route
// the search returns keeps its windows (checked by a simulation written here, independent of the
// router's pricing), malformed files and impossible windows name the file and the line.

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "logistics/cvrplib.hpp"
#include "logistics/hgs.hpp"
#include "logistics/router.hpp"
#include "logistics/solomon.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::logistics {
namespace {

/// Independent check of a VRPTW solution: distances recomputed from the coordinates (truncated to one
/// decimal as the published optima are), each vehicle leaving at the depot's ready time, waiting at
/// early arrival, starting service by the due date, back at the depot by its due date, within capacity;
/// every customer once. Returns "" or what is wrong; `distance` receives the total.
std::string checkWindows(const VrpProblem& p, const std::vector<Route>& routes, double& distance) {
  const auto d = [&](int a, int b) {
    const auto& ca = p.coords[static_cast<std::size_t>(a)];
    const auto& cb = p.coords[static_cast<std::size_t>(b)];
    return std::floor(10.0 * std::hypot(ca.first - cb.first, ca.second - cb.second)) / 10.0;
  };
  std::vector<int> seen(p.demand.size(), 0);
  distance = 0.0;
  for (const Route& r : routes) {
    double t = p.window[0].earliest;
    double load = 0.0;
    int at = 0;
    for (int c : r) {
      if (c < 1 || static_cast<std::size_t>(c) >= p.demand.size()) return "unknown customer";
      ++seen[static_cast<std::size_t>(c)];
      distance += d(at, c);
      t = std::max(t + d(at, c), p.window[static_cast<std::size_t>(c)].earliest);
      if (t > p.window[static_cast<std::size_t>(c)].latest + 1e-9)
        return "customer " + std::to_string(c) + " served late";
      t += p.service[static_cast<std::size_t>(c)];
      load += p.demand[static_cast<std::size_t>(c)];
      at = c;
    }
    distance += d(at, 0);
    if (t + d(at, 0) > p.window[0].latest + 1e-9) return "a route returns after the depot closes";
    if (load > p.capacity + 1e-9) return "a route over capacity";
  }
  for (std::size_t c = 1; c < seen.size(); ++c) {
    if (seen[c] != 1) return "customer " + std::to_string(c) + " served " + std::to_string(seen[c]) + " times";
  }
  return "";
}

struct Published {
  const char* name;
  double optimum;
  std::size_t routes;
};

class SolomonOptima : public ::testing::TestWithParam<Published> {};

// The shipped solutions (published optima under the one-decimal convention) are feasible for the
// independent checker and price to their cost with our reader's distances.
TEST_P(SolomonOptima, PublishedSolutionIsFeasibleAndReproducesItsCost) {
  const Published k = GetParam();
  const SolomonInstance inst = readSolomon(test::dataPath(std::string("vrp/solomon/") + k.name + ".txt"));
  EXPECT_EQ(inst.vehicles, 25);
  EXPECT_EQ(inst.problem.customers(), 100u);
  const CvrpSolutionFile sol = readCvrpSolution(test::dataPath(std::string("vrp/solomon/") + k.name + ".sol"));
  EXPECT_DOUBLE_EQ(sol.cost, k.optimum);
  EXPECT_EQ(sol.routes.size(), k.routes);
  double distance = 0.0;
  EXPECT_EQ(checkWindows(inst.problem, sol.routes, distance), "");
  EXPECT_NEAR(distance, k.optimum, 1e-6);
  EXPECT_NEAR(solutionCost(inst.problem, sol.routes), k.optimum, 1e-6);
  EXPECT_EQ(checkSolution(inst.problem, {sol.routes, sol.cost, {}, {}}), "");
  // With exact (untruncated) distances the same routes cost more, as they must.
  const SolomonInstance exact =
      readSolomon(test::dataPath(std::string("vrp/solomon/") + k.name + ".txt"), SolomonDistance::Exact);
  EXPECT_GT(solutionCost(exact.problem, sol.routes), k.optimum);
}

// The search on the full 100-customer instances under a short iteration limit: every route keeps its
// windows (independent checker), the cost is what routeCost says, and the gap stays within the
// measured threshold (C101 reaches its optimum; R101 is 1.17 % off at this limit).
TEST_P(SolomonOptima, SearchKeepsEveryWindow) {
  const Published k = GetParam();
  const SolomonInstance inst = readSolomon(test::dataPath(std::string("vrp/solomon/") + k.name + ".txt"));
  HgsSettings s;
  s.seed = 2;
  s.max_iterations = 150;
  const HgsResult r = solveHgs(inst.problem, s);
  ASSERT_TRUE(r.found_by_search);
  double distance = 0.0;
  EXPECT_EQ(checkWindows(inst.problem, r.solution.routes, distance), "");
  EXPECT_NEAR(distance, r.solution.cost, 1e-6);
  const double gap = 100.0 * (r.solution.cost - k.optimum) / k.optimum;
  RecordProperty("gap_pct", std::to_string(gap));
  EXPECT_GE(gap, -1e-9);
  EXPECT_LE(gap, std::string(k.name) == "C101" ? 0.0 : 3.0) << r.solution.cost;
  // The construction keeps the windows too.
  RouterSettings construction;
  construction.method = RouterMethod::Construction;
  construction.restarts = 2;
  construction.ruin_iterations = 50;
  const VrpSolution c = solveVrp(inst.problem, construction);
  EXPECT_EQ(checkWindows(inst.problem, c.routes, distance), "");
}

INSTANTIATE_TEST_SUITE_P(Solomon, SolomonOptima,
                         ::testing::Values(Published{"C101", 827.3, 10}, Published{"R101", 1637.7, 20}),
                         [](const ::testing::TestParamInfo<Published>& i) { return std::string(i.param.name); });

std::string header(int vehicles, double capacity) {
  return "T1\n\nVEHICLE\nNUMBER     CAPACITY\n  " + std::to_string(vehicles) + "   " + std::to_string(capacity) +
         "\n\nCUSTOMER\nCUST NO.  XCOORD.   YCOORD.    DEMAND   READY TIME  DUE DATE   SERVICE   TIME\n\n";
}

TEST(Solomon, BadFilesNameTheFileAndTheLine) {
  test::TempDir tmp;
  struct Bad {
    std::string text;
    std::string field;
    std::string says;
  };
  const std::string depot = "0 0 0 0 0 100 0\n";
  for (const Bad& b : {
           Bad{"T1\n\nVEHICLES\n", "line 3", "VEHICLE"},
           Bad{header(2, 10) + depot + "1 3 4 2 0 50\n", "line 11", "7 numbers"},
           Bad{header(2, 10) + depot + "2 3 4 2 0 50 1\n", "line 11", "customer number 2"},
           Bad{header(2, 10) + depot + "1 3 4 12 0 50 1\n", "line 11", "exceeds the capacity"},
           Bad{header(2, 10) + depot + "1 3 4 2 60 50 1\n", "line 11", "after the due date"},
           // Impossible windows: 5 away from the depot, due at 4; or back only after the depot closes.
           Bad{header(2, 10) + depot + "1 3 4 2 0 4 1\n", "line 11", "customer 1: cannot be reached"},
           Bad{header(2, 10) + depot + "1 3 4 2 90 95 10\n", "line 11",
               "customer 1: a vehicle serving it cannot be back"},
           Bad{header(2, 10) + "0 0 0 0 0 100 0\n1 3 4 nan 0 50 1\n", "line 11", "7 numbers"},
           Bad{header(0, 10) + depot, "line 5", "number of vehicles"},
           Bad{header(2, 10), "CUSTOMER", "needs the depot and at least one customer"},
           Bad{"T1\n\nVEHICLE\nNUMBER CAPACITY\n2 10\n", "", "incomplete file"},
       }) {
    const std::string path = tmp.write("bad.txt", b.text);
    try {
      (void)readSolomon(path);
      ADD_FAILURE() << b.text;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_EQ(e.field(), b.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(b.says), std::string::npos) << e.what();
      EXPECT_LT(std::string(e.what()).size(), path.size() + 200);
    }
  }
  EXPECT_THROW((void)readSolomon(tmp.file("missing.txt")), core::InputError);
}

// A long echo of the input is cut in messages (bounded length for hostile files).
TEST(Solomon, LongInputIsNotEchoedWhole) {
  test::TempDir tmp;
  const std::string path = tmp.write("long.txt", "T1\n\n" + std::string(5000, 'X') + "\n");
  try {
    (void)readSolomon(path);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), path.size() + 120);
  }
}

// Soft deadlines: a tour and its reverse have the same length, so only the timeliness term decides
// which way round the vehicle flies: the customer with the tight deadline is served first.
TEST(Deadlines, TimelinessTermOrientsTheRoute) {
  VrpProblem p;
  // Depot 0, customer 1 at (10, 0), customer 2 at (12, 5): d01 = 10, d02 = 13, d12 = 5.39.
  p.coords = {{0, 0}, {10, 0}, {12, 5}};
  p.distance.assign(3, std::vector<double>(3));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      p.distance[i][j] = std::hypot(p.coords[i].first - p.coords[j].first, p.coords[i].second - p.coords[j].second);
  p.demand = {0, 1, 1};
  p.capacity = 2;
  p.cost.lateness_weight = 100.0;
  HgsSettings s;
  s.max_iterations = 50;
  // Customer 2 due at 12: first it is 1 late (arrival 13), second 3.39 late; two sorties (46) lose.
  p.deadline = {0, 1000, 12};
  const VrpSolution two_first = solveHgs(p, s).solution;
  ASSERT_EQ(two_first.routes.size(), 1u);
  EXPECT_EQ(two_first.routes[0], (Route{2, 1}));
  const RouteEvaluation e = evaluateRoute(p, two_first.routes[0]);
  EXPECT_NEAR(e.lateness, 1.0, 1e-9);
  EXPECT_EQ(e.late, 1);
  EXPECT_NEAR(two_first.cost, 10 + 13 + std::hypot(2, 5) + 100.0, 1e-9);
  // Customer 1 due at 10.5: served first at 10, on time.
  p.deadline = {0, 10.5, 1000};
  const VrpSolution one_first = solveHgs(p, s).solution;
  ASSERT_EQ(one_first.routes.size(), 1u);
  EXPECT_EQ(one_first.routes[0], (Route{1, 2}));
  EXPECT_EQ(evaluateRoute(p, one_first.routes[0]).late, 0);
}

TEST(TimeWindows, ValidateNamesTheCustomerThatCannotBeServed) {
  VrpProblem p;
  p.distance = {{0, 10}, {10, 0}};
  p.demand = {0, 1};
  p.capacity = 1;
  p.names = {"depot", "clinic"};
  p.window = {{0, 100}, {0, 5}};
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("customer 'clinic'"), std::string::npos) << e.what();
  }
  p.window = {{0, 15}, {0, 50}};  // reachable at 10, back at 20 after the depot closes at 15
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.window = {{0, 20}, {0, 50}};
  EXPECT_NO_THROW(p.validate());
}

}  // namespace
}  // namespace gmaponet::logistics
