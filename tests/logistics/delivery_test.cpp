// Delivery instances: JSON checks, CVRPLIB placement, and the end-to-end solve on the built-in worlds.

#include <gtest/gtest.h>

#include <set>

#include "core/builtin_scenarios.hpp"
#include "core/error.hpp"
#include "experiments/delivery.hpp"
#include "logistics/delivery.hpp"
#include "tests/test_util.hpp"

namespace gmaponet {
namespace {

nlohmann::json smallInstance() {
  return nlohmann::json::parse(R"({
    "version": 1, "name": "p3", "builtin": "paper-3d", "depot": [0, 0, 0],
    "customers": [{"name": "a", "cell": [5, 0, 1], "load_kg": 1.0},
                  {"name": "b", "cell": [0, 5, 2], "load_kg": 1.5},
                  {"name": "c", "cell": [5, 5, 3], "load_kg": 2.0},
                  {"name": "d", "cell": [3, 2, 2], "load_kg": 0.5}],
    "fleet": {"count": 2, "capacity_kg": 3.0}})");
}

TEST(DeliveryJson, RoundTripAndFieldErrors) {
  const auto d = logistics::deliveryFromJson(smallInstance(), "i.json");
  EXPECT_EQ(d.customers.size(), 4u);
  const auto again = logistics::deliveryFromJson(logistics::toJson(d), "again.json");
  EXPECT_TRUE(again.scenario == d.scenario);
  EXPECT_EQ(again.customers[2].cell, d.customers[2].cell);
  struct Bad {
    const char* patch;
    const char* field;
  };
  for (const Bad& b :
       {Bad{R"({"depot": [2, 0, 0]})", "depot"},  // inside the wall
        Bad{R"({"depot": [9, 0, 0]})", "depot"}, Bad{R"({"fleet": {"count": 0, "capacity_kg": 3}})", "fleet.count"},
        Bad{R"({"fleet": {"count": 1, "capacity_kg": 40}})", "fleet.capacity_kg"},
        Bad{R"({"customers": [{"cell": [5, 5, 3], "load_kg": 9}]})", "customers[0].load_kg"},
        Bad{R"({"customers": [{"cell": [0, 0, 0], "load_kg": 1}]})", "customers[0].cell"},
        Bad{R"({"customers": []})", "customers"}, Bad{R"({"builtin": "paper-9d"})", "builtin"}}) {
    nlohmann::json j = smallInstance();
    j.merge_patch(nlohmann::json::parse(b.patch));
    try {
      (void)logistics::deliveryFromJson(j, "i.json");
      ADD_FAILURE() << b.patch;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), b.field) << e.what();
    }
  }
}

void expectConsistent(const experiments::DeliveryReport& r, const logistics::DeliveryInstance& d,
                      const experiments::DeliverySettings& settings) {
  ASSERT_EQ(r.status, experiments::DeliveryStatus::Solved) << r.message;
  EXPECT_TRUE(r.all_valid);
  std::multiset<std::string> served;
  for (const auto& s : r.sorties) {
    served.insert(s.customers.begin(), s.customers.end());
    EXPECT_LE(s.load_kg, d.fleet.capacity_kg + 1e-9);
    EXPECT_TRUE(s.within_flight_time);
  }
  EXPECT_EQ(served.size(), d.customers.size());
  EXPECT_EQ(std::set<std::string>(served.begin(), served.end()).size(), d.customers.size());
  double F = 0.0;
  for (const auto& l : r.legs) {
    EXPECT_TRUE(l.leg.plan);
    EXPECT_TRUE(l.valid()) << l.from << "->" << l.to << ": " << l.smootherStatus() << " " << l.leg.validation().brief();
    F += l.leg.terms.total();
  }
  EXPECT_NEAR(F, r.total.total(), 1e-6 * F);
  // Each leg starts where the previous leg of the sortie ended, when the drop hold there is over.
  for (std::size_t i = 1; i < r.legs.size(); ++i) {
    if (r.legs[i].uav == r.legs[i - 1].uav && r.legs[i].sortie == r.legs[i - 1].sortie) {
      EXPECT_EQ(r.legs[i].from, r.legs[i - 1].to);
      EXPECT_DOUBLE_EQ(r.legs[i].leg.flight.times_s.front(),
                       r.legs[i - 1].leg.flight.times_s.back() + settings.drop_hold_s);
      EXPECT_LE(r.legs[i].load_kg, r.legs[i - 1].load_kg);
    }
  }
}

TEST(Delivery, SolvesASmallInstanceWithMovingObstacles) {
  const auto d = logistics::deliveryFromJson(smallInstance(), "i.json");
  const experiments::DeliverySettings settings;  // A* legs smoothed by Ipopt
  const auto r = experiments::solveDelivery(d, settings);
  expectConsistent(r, d, settings);
  EXPECT_GE(r.sorties.size(), 2u);  // 5 kg of parcels, 3 kg per sortie
  EXPECT_GT(r.total.energy, 0.0);
  for (const auto& l : r.legs) EXPECT_EQ(l.smootherStatus(), "solved");
  // Smoothing lowers eq 32 against flying the coarse legs as planned.
  experiments::DeliverySettings coarse;
  coarse.smoother = "none";
  const auto c = experiments::solveDelivery(d, coarse);
  expectConsistent(c, d, coarse);
  EXPECT_LT(r.total.total(), c.total.total());
}

TEST(Delivery, CvrplibInstanceOnThePaperFlightArea) {
  logistics::CvrpPlacement placement;
  placement.layer = 4;
  placement.fleet = {3, 3.0};
  const auto d = logistics::placeCvrpInstance(test::dataPath("vrp/cvrp/P-n16-k8.vrp"),
                                              core::builtinScenario("paper-flight"), placement);
  ASSERT_EQ(d.customers.size(), 15u);
  std::set<std::tuple<int, int, int>> cells{{d.depot.x, d.depot.y, d.depot.z}};
  for (const auto& c : d.customers) {
    EXPECT_TRUE(d.scenario.world.staticFree(c.cell));
    cells.insert({c.cell.x, c.cell.y, c.cell.z});
  }
  EXPECT_EQ(cells.size(), 16u);  // distinct drop points
  experiments::DeliverySettings s;
  s.router.ruin_iterations = 500;
  const auto r = experiments::solveDelivery(d, s);
  expectConsistent(r, d, s);
  EXPECT_GE(r.makespan_s, 0.0);
  // Same settings, same answer.
  EXPECT_DOUBLE_EQ(experiments::solveDelivery(d, s).total.total(), r.total.total());
}

}  // namespace
}  // namespace gmaponet
