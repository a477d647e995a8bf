#pragma once
/// @file Internal to the OMPL planner (baselines/ompl_*.cpp): the world as OMPL sees it — the static
/// occupancy plus the cells blocked after mover conflicts, OMPL's state validity checker and exact
/// motion validator over it — and the grid queries of the replanning loop (blocking the cells a
/// mover covers around a conflict, whether the goal stays reachable, how enclosed a query end is).

#include <cstdint>
#include <unordered_set>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "core/world.hpp"

namespace gmaponet::baselines::detail {

namespace ob = ompl::base;

// Static occupancy plus the cells blocked after mover conflicts.
struct GridView {
  const core::VoxelGrid* grid = nullptr;
  const std::unordered_set<std::size_t>* blocked = nullptr;
  unsigned int dim = 3;
  double z_fixed_m = 0.0;  // 2D worlds: height of every state

  bool cellBlocked(const core::Cell& c) const {
    return grid->occupied(c) || (!blocked->empty() && blocked->count(grid->index(c)) != 0);
  }
  core::Vec3 point(const ob::State* s) const {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return {v[0], v[1], dim == 3 ? v[2] : z_fixed_m};
  }
};

/// A state is valid when the cell containing it is neither occupied nor blocked.
class CellValidityChecker final : public ob::StateValidityChecker {
 public:
  CellValidityChecker(const ob::SpaceInformationPtr& si, const GridView& view)
      : ob::StateValidityChecker(si), view_(view) {}
  bool isValid(const ob::State* state) const override;

 private:
  GridView view_;
};

/// Exact: walks every cell the segment passes through; there is no resolution to tunnel through.
/// Counts every check in `*checks`.
class CellMotionValidator final : public ob::MotionValidator {
 public:
  CellMotionValidator(const ob::SpaceInformationPtr& si, const GridView& view, std::uint64_t* checks)
      : ob::MotionValidator(si), view_(view), checks_(checks) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override;
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override;

 private:
  GridView view_;
  std::uint64_t* checks_;
};

/// Blocks the cells mover m's box covers during [t − w, t + w], except the kept ones.
void blockAround(const core::World& world, const core::MovingObstacle& m, double t_s, double window_s,
                 const core::Cell& keep_a, const core::Cell& keep_b, std::unordered_set<std::size_t>& blocked);

/// Fraction of the cells within `half` cells (a cube, a square on 2D grids) of `c` that are inside
/// the grid and free: how open the surroundings of a query end are.
double openness(const core::VoxelGrid& grid, const core::Cell& c, int half);

/// True when `goal` can be reached from `start` through face-adjacent cells that are neither occupied
/// nor blocked: the passages a sampling planner can use (a passage only as wide as an edge or a
/// corner has measure zero). Grids above 2^23 cells are not searched (assumed connected).
bool faceConnected(const core::VoxelGrid& grid, const std::unordered_set<std::size_t>& blocked, const core::Cell& start,
                   const core::Cell& goal);

}  // namespace gmaponet::baselines::detail
