// VoxelGrid::revision(): what a planner's cached copy of a grid relies on to recognise it in
// constant time (baselines::Jps).

#include <gtest/gtest.h>

#include <utility>

#include "core/voxel_grid.hpp"

namespace gmaponet::core {
namespace {

TEST(VoxelGridRevision, EveryChangeDrawsAFreshOne) {
  VoxelGrid g(4, 3, 1, 1.0);
  const auto r0 = g.revision();
  EXPECT_NE(r0, 0u);
  EXPECT_EQ(g.revision(), r0);  // reading changes nothing
  g.setOccupied({1, 1, 0});
  const auto r1 = g.revision();
  EXPECT_NE(r1, r0);
  g.setOccupied({1, 1, 0}, false);  // back to the first cells: still a new revision
  EXPECT_NE(g.revision(), r1);
  EXPECT_NE(g.revision(), r0);
}

TEST(VoxelGridRevision, CopiesAreEqualUnderAnotherRevisionAndMovesKeepIt) {
  VoxelGrid g(5, 5, 2, 2.0);
  g.setOccupied({2, 3, 1});
  const VoxelGrid copy(g);
  EXPECT_EQ(copy, g);
  EXPECT_NE(copy.revision(), g.revision());
  VoxelGrid assigned(1, 1, 1, 1.0);
  const auto before = assigned.revision();
  assigned = g;
  EXPECT_EQ(assigned, g);
  EXPECT_NE(assigned.revision(), g.revision());
  EXPECT_NE(assigned.revision(), before);

  const auto r = g.revision();
  VoxelGrid moved(std::move(g));
  EXPECT_EQ(moved.revision(), r);
  EXPECT_TRUE(moved.occupied({2, 3, 1}));
  EXPECT_NE(g.revision(), r);  // NOLINT(bugprone-use-after-move): the moved-from grid is empty, renamed
  EXPECT_EQ(g.cellCount(), 0u);

  VoxelGrid target(3, 3, 1, 1.0);
  const auto rm = moved.revision();
  target = std::move(moved);
  EXPECT_EQ(target.revision(), rm);
  EXPECT_NE(moved.revision(), rm);  // NOLINT(bugprone-use-after-move)
}

}  // namespace
}  // namespace gmaponet::core
