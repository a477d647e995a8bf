// The router against CVRPLIB instances with known optima, and eq 32 route pricing.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "logistics/cvrplib.hpp"
#include "logistics/router.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::logistics {
namespace {

struct Known {
  const char* name;
  double optimum;
  double max_gap;  // the router reaches every optimum here (measured), so any regression shows
};

class CvrplibInstances : public ::testing::TestWithParam<Known> {};

// The published solution, priced by our reader's distances, reproduces the published cost: this checks
// the reader (TSPLIB rounding, LOWER_ROW matrices) independently of the router.
TEST_P(CvrplibInstances, PublishedSolutionReproducesItsCost) {
  const Known k = GetParam();
  const CvrpInstance inst = readCvrplib(test::dataPath(std::string("vrp/cvrp/") + k.name + ".vrp"));
  const CvrpSolutionFile sol = readCvrpSolution(test::dataPath(std::string("vrp/cvrp/") + k.name + ".sol"));
  EXPECT_DOUBLE_EQ(sol.cost, k.optimum);
  VrpSolution s{sol.routes, 0.0, {}, {}};
  EXPECT_EQ(checkSolution(inst.problem, s), "");
  EXPECT_DOUBLE_EQ(solutionCost(inst.problem, sol.routes), k.optimum);
}

TEST_P(CvrplibInstances, RouterIsFeasibleAndNearTheOptimum) {
  const Known k = GetParam();
  const CvrpInstance inst = readCvrplib(test::dataPath(std::string("vrp/cvrp/") + k.name + ".vrp"));
  RouterSettings settings;
  settings.seed = 11;
  const VrpSolution s = solveVrp(inst.problem, settings);
  EXPECT_EQ(checkSolution(inst.problem, s), "");
  EXPECT_GE(s.cost, k.optimum - 1e-9);  // nothing beats the proven optimum
  EXPECT_LE(s.cost, k.optimum * (1.0 + k.max_gap)) << k.name << ": " << s.cost;
  RecordProperty("cost", std::to_string(s.cost));
  EXPECT_DOUBLE_EQ(s.cost, solutionCost(inst.problem, s.routes));
  // Same seed, same answer.
  EXPECT_EQ(solveVrp(inst.problem, settings).routes, s.routes);
}

INSTANTIATE_TEST_SUITE_P(Cvrplib, CvrplibInstances,
                         ::testing::Values(Known{"E-n13-k4", 247, 0.0}, Known{"P-n16-k8", 450, 0.0},
                                           Known{"A-n32-k5", 784, 0.0}),
                         [](const ::testing::TestParamInfo<Known>& i) {
                           std::string n = i.param.name;
                           for (char& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

// Eq 32: with ρ > 0 the load order matters — the heavy customer is served first.
TEST(RouteCost, EnergyTermPrefersDeliveringHeavyLoadsFirst) {
  VrpProblem p;
  // Depot at 0, customers 1 (light) and 2 (heavy) on a line: 0 --10-- 1 --10-- 2; symmetric distances.
  p.distance = {{0, 10, 20}, {10, 0, 10}, {20, 10, 0}};
  p.demand = {0, 1, 5};
  p.capacity = 10;
  p.cost.speed_mps = 10.0;
  p.cost.energy_coeff = 0.1;
  // Route 1→2: legs 10 (load 6), 10 (load 5), 20 back (load 0): time 4, energy 0.1·(60+50) = 11.
  EXPECT_DOUBLE_EQ(routeCost(p, {1, 2}), 4.0 + 11.0);
  // Route 2→1: legs 20 (load 6), 10 (load 1), 10 back: time 4, energy 0.1·(120+10) = 13.
  EXPECT_DOUBLE_EQ(routeCost(p, {2, 1}), 4.0 + 13.0);
  p.cost.return_load = 2.0;  // a return leg that carries an end load pays for it
  EXPECT_DOUBLE_EQ(routeCost(p, {1, 2}), 4.0 + 0.1 * (8 * 10 + 7 * 10 + 2 * 20));
  p.cost.return_load = 0.0;
  const VrpSolution s = solveVrp(p);
  ASSERT_EQ(s.routes.size(), 1u);
  EXPECT_EQ(s.routes[0], (Route{1, 2}));
}

TEST(Router, RespectsCapacityAndRouteDistanceOnRandomInstances) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> coord(0, 100);
  std::uniform_int_distribution<int> q(1, 9);
  for (int trial = 0; trial < 5; ++trial) {
    VrpProblem p;
    const int n = 25;
    std::vector<std::pair<double, double>> xy(n + 1);
    for (auto& c : xy) c = {coord(rng), coord(rng)};
    p.distance.assign(n + 1, std::vector<double>(n + 1));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        p.distance[i][j] = std::hypot(xy[i].first - xy[j].first, xy[i].second - xy[j].second);
    p.demand.assign(n + 1, 0.0);
    for (int i = 1; i <= n; ++i) p.demand[i] = q(rng);
    p.capacity = 20;
    p.max_route_distance = 300;
    const VrpSolution s = solveVrp(p);
    EXPECT_EQ(checkSolution(p, s), "");
    // Never worse than serving each customer alone.
    double singles = 0;
    for (int i = 1; i <= n; ++i) singles += routeCost(p, {i});
    EXPECT_LT(s.cost, 0.6 * singles);
  }
}

TEST(Cvrplib, MalformedFilesNameFileAndLine) {
  test::TempDir tmp;
  const std::string bad = tmp.write("bad.vrp",
                                    "NAME : x\nDIMENSION : 3\nCAPACITY : 10\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                                    "NODE_COORD_SECTION\n1 0 0\n2 a b\n");
  try {
    (void)readCvrplib(bad);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "line 7");
  }
  const std::string over = tmp.write("over.vrp",
                                     "NAME : x\nDIMENSION : 2\nCAPACITY : 10\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                                     "NODE_COORD_SECTION\n1 0 0\n2 3 4\nDEMAND_SECTION\n1 0\n2 11\nEOF\n");
  EXPECT_THROW((void)readCvrplib(over), core::InputError);
  EXPECT_THROW((void)readCvrplib(tmp.file("none.vrp")), core::InputError);
}

}  // namespace
}  // namespace gmaponet::logistics
