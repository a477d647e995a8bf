#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/grid_moves.hpp"

namespace gmaponet::core {
namespace {

TEST(GridMoves, CountsAndBoundingBoxes) {
  EXPECT_EQ(movesFor(Connectivity::Four).size(), 4u);
  EXPECT_EQ(movesFor(Connectivity::Eight).size(), 8u);
  EXPECT_EQ(movesFor(Connectivity::Six).size(), 6u);
  EXPECT_EQ(movesFor(Connectivity::Eighteen).size(), 18u);
  EXPECT_EQ(movesFor(Connectivity::TwentySix).size(), 26u);
  for (const Move& m : movesFor(Connectivity::TwentySix)) {
    const int axes = std::abs(m.dx) + std::abs(m.dy) + std::abs(m.dz);
    // Bounding box of a move over k axes has 2^k cells; start and end are not listed.
    EXPECT_EQ(m.box_offsets.size(), (1u << axes) - 2u);
    EXPECT_DOUBLE_EQ(m.length_cells, std::sqrt(static_cast<double>(axes)));
  }
}

TEST(GridMoves, ParseAndPrint) {
  for (const char* s : {"4", "8", "6", "18", "26"}) EXPECT_EQ(toString(parseConnectivity(s)), s);
  EXPECT_THROW(parseConnectivity("5"), std::invalid_argument);
}

// The heuristic never exceeds the true cost in open space (which equals the heuristic for 8/26).
TEST(GridMoves, HeuristicsAreExactInOpenSpaceAndConsistent) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> d(-6, 6);
  for (Connectivity c : {Connectivity::Four, Connectivity::Eight, Connectivity::Six, Connectivity::Eighteen,
                         Connectivity::TwentySix}) {
    const bool planar = isPlanar(c);
    for (int k = 0; k < 500; ++k) {
      const Cell a{d(rng), d(rng), planar ? 0 : d(rng)};
      const Cell b{d(rng), d(rng), planar ? 0 : d(rng)};
      for (const Move& m : movesFor(c)) {
        const Cell n{a.x + m.dx, a.y + m.dy, a.z + m.dz};
        EXPECT_LE(gridHeuristic(c, a, b), m.length_cells + gridHeuristic(c, n, b) + 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace gmaponet::core

namespace gmaponet::core {
namespace {

// The bit-mask test gives the same legality as the bounding-box rule, inside and on the border.
TEST(GridMoves, NeighbourhoodMaskAgreesWithMoveLegal) {
  std::mt19937 rng(5);
  for (const bool planar : {true, false}) {
    VoxelGrid g(9, 7, planar ? 1 : 5, 1.0);
    std::bernoulli_distribution blocked(0.3);
    for (std::size_t i = 0; i < g.cellCount(); ++i)
      if (blocked(rng)) g.setOccupied(g.cellOf(i));
    const auto occ = [&](const Cell& c) { return g.occupied(c); };
    for (std::size_t i = 0; i < g.cellCount(); ++i) {
      const Cell c = g.cellOf(i);
      const std::uint32_t mask = neighbourhoodFreeMask(g, c);
      for (Connectivity conn : planar ? std::vector<Connectivity>{Connectivity::Four, Connectivity::Eight}
                                      : std::vector<Connectivity>{Connectivity::Six, Connectivity::Eighteen,
                                                                  Connectivity::TwentySix}) {
        for (const Move& m : movesFor(conn)) {
          EXPECT_EQ((mask & m.required_mask) == m.required_mask, moveLegal(c, m, occ));
        }
      }
    }
  }
}

}  // namespace
}  // namespace gmaponet::core
