#include <gtest/gtest.h>

#include "core/procedural.hpp"
#include "core/reachability.hpp"

namespace gmaponet::core {
namespace {

TEST(Procedural, SameSeedSameMapDifferentSeedDifferentMap) {
  ProceduralSettings s;
  s.nx = 20;
  s.ny = 20;
  s.nz = 4;
  s.moving = 2;
  s.seed = 9;
  const Scenario a = generateProcedural(s);
  const Scenario b = generateProcedural(s);
  EXPECT_TRUE(a == b);
  s.seed = 10;
  EXPECT_FALSE(generateProcedural(s) == a);
}

class ProceduralSolvable : public ::testing::TestWithParam<std::tuple<int, int, double, int>> {};

TEST_P(ProceduralSolvable, ManySeedsAreAllSolvableWithTheRequestedDensity) {
  const auto [n, nz, density, moving] = GetParam();
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    ProceduralSettings s;
    s.nx = n;
    s.ny = n;
    s.nz = nz;
    s.density = density;
    s.moving = moving;
    s.seed = seed;
    const Scenario sc = generateProcedural(s);
    const Connectivity conn = defaultConnectivity(sc.world.grid());
    EXPECT_TRUE(staticallyReachable(sc.world, sc.start, sc.goal, conn));
    if (moving > 0) {
      EXPECT_EQ(static_cast<int>(sc.world.movers().size()), moving);
      EXPECT_TRUE(reachableInTime(sc.world, sc.start, sc.goal, conn, 4 * (2 * n + nz)));
    }
    const double filled = static_cast<double>(sc.world.grid().occupiedCount()) / sc.world.grid().cellCount();
    EXPECT_NEAR(filled, density, 0.02);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, ProceduralSolvable,
                         ::testing::Values(std::make_tuple(10, 1, 0.2, 0), std::make_tuple(16, 1, 0.3, 3),
                                           std::make_tuple(8, 4, 0.2, 2), std::make_tuple(24, 6, 0.25, 4)));

TEST(Procedural, RejectsNonsense) {
  ProceduralSettings s;
  s.density = 0.9;
  EXPECT_THROW(generateProcedural(s), std::invalid_argument);
  s.density = 0.2;
  s.nx = 0;
  EXPECT_THROW(generateProcedural(s), std::invalid_argument);
}

// Movers added to an existing map: as many as asked, on its free cells, the same for the same seed.
TEST(Procedural, MoversForAGivenMap) {
  VoxelGrid grid(20, 20, 4, 10.0);
  for (int z = 0; z < 4; ++z) grid.setOccupied({10, 10, z});
  const auto a = proceduralMovers(grid, 6, 1.0, 5);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a, proceduralMovers(grid, 6, 1.0, 5));
  EXPECT_NE(a, proceduralMovers(grid, 6, 1.0, 6));
  for (const MovingObstacle& m : a) {
    ASSERT_EQ(m.waypoints_m.size(), 2u);
    for (const Vec3& w : m.waypoints_m) EXPECT_FALSE(grid.occupied(grid.cellAt(w)));
    EXPECT_GT(m.speed_mps, 0.0);
    EXPECT_LE(m.speed_mps, 10.0 + 1e-9);  // at most one cell per step
  }
  EXPECT_TRUE(proceduralMovers(grid, 0, 1.0, 5).empty());
  EXPECT_THROW(proceduralMovers(grid, -1, 1.0, 5), std::invalid_argument);
  EXPECT_THROW(proceduralMovers(grid, 2, 0.0, 5), std::invalid_argument);
}

}  // namespace
}  // namespace gmaponet::core
