#include <gtest/gtest.h>

#include <vector>

#include "core/raycast.hpp"

namespace gmaponet::core {
namespace {

std::vector<Cell> walk(const VoxelGrid& g, const Vec3& a, const Vec3& b) {
  std::vector<Cell> cells;
  forEachCellOnSegment(g, a, b, [&](const Cell& c) {
    cells.push_back(c);
    return true;
  });
  return cells;
}

TEST(Raycast, StraightAndDiagonal) {
  const VoxelGrid g(10, 10, 1, 2.0);
  EXPECT_EQ(walk(g, {1, 1, 1}, {7, 1, 1}).size(), 4u);
  // An exact diagonal through corners visits only the diagonal cells.
  const auto d = walk(g, {1, 1, 1}, {7, 7, 1});
  ASSERT_EQ(d.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(d[static_cast<std::size_t>(i)], (Cell{i, i, 0}));
  // A shallow line crosses one extra column per row.
  EXPECT_EQ(walk(g, {1, 1, 1}, {9, 3, 1}).size(), 6u);
}

TEST(Raycast, OneCellWallIsNeverTunnelled) {
  VoxelGrid g(20, 20, 20, 0.5);
  for (int y = 0; y < 20; ++y)
    for (int z = 0; z < 20; ++z) g.setOccupied({10, y, z});
  EXPECT_FALSE(segmentFree(g, {0.2, 0.3, 0.4}, {9.8, 9.7, 9.6}));
  EXPECT_FALSE(segmentFree(g, {4.99, 5.0, 5.0}, {5.51, 5.0, 5.0}));
  EXPECT_TRUE(segmentFree(g, {0.2, 0.3, 0.4}, {4.9, 9.7, 9.6}));
}

}  // namespace
}  // namespace gmaponet::core
