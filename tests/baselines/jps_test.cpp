// Jump point search against exact A*: the same lengths on every 2D Moving AI problem of the
// repository and on seeded random grids (corner cutting forbidden, diagonal blocking), the same
// statuses, paths that obey the move rule, and the worlds it refuses.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <string>

#include "baselines/astar.hpp"
#include "baselines/jps.hpp"
#include "core/grid_moves.hpp"
#include "core/io/movingai.hpp"
#include "core/world.hpp"
#include "tests/test_util.hpp"

namespace gmaponet {
namespace {

using core::Cell;
using core::PlanStatus;

baselines::AStar staticAStar() {
  baselines::AStarSettings s;
  s.time_aware = false;
  return baselines::AStar(s);
}

// The path is a chain of legal 8-connected moves from start to goal whose length is length_m.
void expectLegalPath(const core::World& world, const core::PlanQuery& q, const core::PlanResult& r,
                     const std::string& where) {
  ASSERT_FALSE(r.cells.empty()) << where;
  EXPECT_EQ(r.cells.front(), q.start) << where;
  EXPECT_EQ(r.cells.back(), q.goal) << where;
  const auto& moves = core::movesFor(core::Connectivity::Eight);
  double length = 0.0;
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    const Cell& a = r.cells[i - 1];
    const Cell& b = r.cells[i];
    const core::Move* move = nullptr;
    for (const auto& m : moves)
      if (a.x + m.dx == b.x && a.y + m.dy == b.y && a.z + m.dz == b.z) move = &m;
    ASSERT_NE(move, nullptr) << where << ": cells " << i - 1 << " and " << i << " are not neighbours";
    EXPECT_TRUE(core::moveLegal(a, *move, [&](const Cell& c) { return world.grid().occupied(c); }))
        << where << ": illegal move at cell " << i;
    length += move->length_cells;
  }
  EXPECT_NEAR(length * world.cellSize(), r.length_m, 1e-9 * (1.0 + r.length_m)) << where;
  // The waypoints are the path's start, turns and goal, as for every grid planner.
  EXPECT_EQ(r.waypoints_m, core::cellCenters(world.grid(), [&] {
              std::vector<Cell> turns;
              for (std::size_t i : core::turnIndices(r.cells)) turns.push_back(r.cells[i]);
              return turns;
            }()))
      << where;
}

// JPS and A* agree on status and length (relative 1e-12); returns the number of solved problems.
int compare(const core::World& world, const core::PlanQuery& q, baselines::Jps& jps, baselines::AStar& astar,
            const std::string& where) {
  const auto a = astar.plan(world, q);
  const auto j = jps.plan(world, q);
  EXPECT_EQ(j.status, a.status) << where << ": " << j.message;
  if (!a || !j) return 0;
  EXPECT_NEAR(j.length_m, a.length_m, 1e-12 * (1.0 + a.length_m)) << where;
  expectLegalPath(world, q, j, where);
  return 1;
}

struct ScenCase {
  const char* map;
  const char* scen;
  int problems;
};

class JpsMovingAi : public ::testing::TestWithParam<ScenCase> {};

TEST_P(JpsMovingAi, EveryProblemHasAStarsLengthAndThePublishedOne) {
  const ScenCase& c = GetParam();
  const core::World world(core::io::readMovingAiAnyMap(test::dataPath(c.map)));
  const auto problems = core::io::readMovingAiAnyScen(test::dataPath(c.scen));
  baselines::Jps jps;
  auto astar = staticAStar();
  int solved = 0;
  for (const auto& p : problems) {
    const std::string where = std::string(c.scen) + " line " + std::to_string(p.line);
    solved += compare(world, {p.start, p.goal}, jps, astar, where);
    const auto r = jps.plan(world, {p.start, p.goal});
    EXPECT_LE(std::abs(r.length_m - p.optimal_length), 1e-4 * std::max(1.0, p.optimal_length)) << where;
  }
  EXPECT_EQ(solved, c.problems);
}

INSTANTIATE_TEST_SUITE_P(
    Maps, JpsMovingAi,
    ::testing::Values(ScenCase{"movingai/2d/arena.map", "movingai/2d/arena.map.scen", 160},
                      ScenCase{"movingai/2d/den312d.map", "movingai/2d/den312d.map.scen", 320},
                      ScenCase{"movingai/2d/maze-32-32-2.map", "movingai/2d/maze-32-32-2-random-1.scen", 333},
                      ScenCase{"movingai/2d/random-32-32-10.map", "movingai/2d/random-32-32-10-random-1.scen", 461},
                      ScenCase{"movingai/2d/room-32-32-4.map", "movingai/2d/room-32-32-4-random-1.scen", 341}),
    [](const auto& info) {
      std::string n = info.param.map;
      n = n.substr(n.rfind('/') + 1);
      n = n.substr(0, n.find('.'));
      std::string out;
      for (char ch : n)
        if (std::isalnum(static_cast<unsigned char>(ch))) out += ch;
      return out;
    });

// Seeded random grids from sparse to dense: at 0.3–0.45 many diagonal squeezes between two blocked
// cells appear (corner cutting refused) and many goals are unreachable (both say NoPath). Sizes cross
// the 64-cell word of the packed rows.
TEST(Jps, SeededRandomGridsMatchAStarAtEveryDensity) {
  std::mt19937 rng(20261225);
  int solved = 0;
  int no_path = 0;
  baselines::Jps jps;  // one object across grids of equal and different sizes: the packed copy is rebuilt
  auto astar = staticAStar();
  for (double density : {0.0, 0.1, 0.2, 0.3, 0.4, 0.45}) {
    for (int trial = 0; trial < 6; ++trial) {
      std::uniform_int_distribution<int> size(3, 140);
      const int nx = trial == 0 ? 70 : size(rng);
      const int ny = trial == 0 ? 70 : size(rng);
      core::VoxelGrid g(nx, ny, 1, 1.5);
      std::bernoulli_distribution blocked(density);
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x)
          if (blocked(rng)) g.setOccupied({x, y, 0});
      const core::World world(g);
      std::uniform_int_distribution<int> px(0, nx - 1);
      std::uniform_int_distribution<int> py(0, ny - 1);
      for (int q = 0; q < 60; ++q) {
        const Cell s{px(rng), py(rng), 0};
        const Cell t{px(rng), py(rng), 0};
        if (g.occupied(s) || g.occupied(t)) continue;
        const std::string where = "density " + std::to_string(density) + " grid " + std::to_string(nx) + "x" +
                                  std::to_string(ny) + " (" + std::to_string(s.x) + "," + std::to_string(s.y) +
                                  ")->(" + std::to_string(t.x) + "," + std::to_string(t.y) + ")";
        const int ok = compare(world, {s, t}, jps, astar, where);
        solved += ok;
        no_path += ok ? 0 : 1;
      }
    }
  }
  EXPECT_GT(solved, 500);
  EXPECT_GT(no_path, 50);
}

// Past 32766 cells a side the per-cell jump tables are not built and jumps scan the bit lines: the
// same lengths as A* there too.
TEST(Jps, GridsTooLongForTheJumpTablesScanTheBitLines) {
  std::mt19937 rng(7);
  const int nx = 32800;
  core::VoxelGrid g(nx, 5, 1, 1.0);
  std::bernoulli_distribution blocked(0.12);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < nx; ++x)
      if (blocked(rng) && x % 7 != 0) g.setOccupied({x, y, 0});
  for (int y = 0; y < 5; ++y) g.setOccupied({nx / 2, y, 0});  // the halves are apart
  const core::World world(g);
  baselines::Jps jps;
  auto astar = staticAStar();
  std::uniform_int_distribution<int> px(0, 300);
  std::uniform_int_distribution<int> py(0, 4);
  int solved = 0;
  for (int q = 0; q < 40; ++q) {
    const Cell s{q % 2 ? px(rng) : nx - 1 - px(rng), py(rng), 0};
    const Cell t{q % 4 < 2 ? px(rng) : nx - 1 - px(rng), py(rng), 0};
    if (g.occupied(s) || g.occupied(t)) continue;
    solved += compare(world, {s, t}, jps, astar, "long grid query " + std::to_string(q));
  }
  EXPECT_GT(solved, 5);
}

// A grid whose free cells touch only at corners: under no corner cutting nothing connects, although
// every pair of free cells is diagonally adjacent to another.
TEST(Jps, CornerCuttingIsForbidden) {
  core::VoxelGrid g(6, 6, 1, 1.0);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x)
      if ((x + y) % 2 == 1) g.setOccupied({x, y, 0});
  const core::World world(g);
  baselines::Jps jps;
  EXPECT_EQ(jps.plan(world, {{0, 0, 0}, {5, 5, 0}}).status, PlanStatus::NoPath);
  EXPECT_EQ(staticAStar().plan(world, {{0, 0, 0}, {5, 5, 0}}).status, PlanStatus::NoPath);
}

// One blocked cell beside a diagonal makes that diagonal illegal: the path goes round it (2, not √2).
TEST(Jps, OneBlockedSideCellBlocksTheDiagonal) {
  core::VoxelGrid g(3, 3, 1, 1.0);
  g.setOccupied({1, 0, 0});
  const core::World world(g);
  baselines::Jps jps;
  const auto r = jps.plan(world, {{0, 0, 0}, {1, 1, 0}});
  ASSERT_TRUE(r) << r.message;
  EXPECT_DOUBLE_EQ(r.length_m, 2.0);
  // Around a wall end: a forced neighbour behind an obstacle column.
  core::VoxelGrid w(8, 8, 1, 1.0);
  for (int y = 0; y < 6; ++y) w.setOccupied({3, y, 0});
  const core::World walled(w);
  auto astar = staticAStar();
  EXPECT_EQ(compare(walled, {{1, 1, 0}, {6, 1, 0}}, jps, astar, "wall end"), 1);
  EXPECT_EQ(compare(walled, {{6, 1, 0}, {1, 0, 0}}, jps, astar, "wall end, back"), 1);
}

TEST(Jps, StartIsGoal) {
  const core::World world(core::VoxelGrid(5, 5, 1, 2.0));
  const auto r = baselines::Jps().plan(world, {{2, 3, 0}, {2, 3, 0}});
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(r.length_m, 0.0);
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0], (Cell{2, 3, 0}));
}

TEST(Jps, UnreachableGoalIsNoPath) {
  core::VoxelGrid g(9, 5, 1, 1.0);
  for (int y = 0; y < 5; ++y) g.setOccupied({4, y, 0});
  const core::World world(g);
  const auto r = baselines::Jps().plan(world, {{0, 0, 0}, {8, 4, 0}});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(baselines::Jps().plan(world, {{0, 0, 0}, {4, 2, 0}}).status, PlanStatus::InvalidGoal);
}

// The same object on a changed grid of the same size sees the change (the packed copy is checked).
TEST(Jps, AChangedGridOfTheSameSizeIsRepacked) {
  core::VoxelGrid g(10, 3, 1, 1.0);
  baselines::Jps jps;
  const auto open = jps.plan(core::World(g), {{0, 1, 0}, {9, 1, 0}});
  ASSERT_TRUE(open);
  EXPECT_DOUBLE_EQ(open.length_m, 9.0);
  for (int y = 0; y < 3; ++y)
    if (y != 2) g.setOccupied({5, y, 0});
  const auto detour = jps.plan(core::World(g), {{0, 1, 0}, {9, 1, 0}});
  ASSERT_TRUE(detour);
  EXPECT_NEAR(detour.length_m, 7.0 + 2.0 * std::sqrt(2.0), 1e-12);
}

// A world replaced in place between queries (the same object and address, another grid) is
// repacked, and answering the same world again reuses the packed copy with the same answers.
TEST(Jps, AWorldReplacedInPlaceIsRepacked) {
  core::VoxelGrid g(10, 3, 1, 1.0);
  core::World world(g);
  baselines::Jps jps;
  const core::PlanQuery q{{0, 1, 0}, {9, 1, 0}};
  ASSERT_TRUE(jps.plan(world, q));
  EXPECT_DOUBLE_EQ(jps.plan(world, q).length_m, 9.0);
  for (int y = 0; y < 3; ++y)
    if (y != 2) g.setOccupied({5, y, 0});
  world = core::World(g);
  const auto detour = jps.plan(world, q);
  ASSERT_TRUE(detour);
  EXPECT_NEAR(detour.length_m, 7.0 + 2.0 * std::sqrt(2.0), 1e-12);
  g.setOccupied({5, 2, 0});
  world = core::World(g);
  EXPECT_EQ(jps.plan(world, q).status, PlanStatus::NoPath);
  EXPECT_EQ(jps.plan(world, q).status, PlanStatus::NoPath);
}

TEST(Jps, RefusesWhatItCannotSearch) {
  const core::World cube(core::VoxelGrid(4, 4, 4, 1.0));
  const auto r3 = baselines::Jps().plan(cube, {{0, 0, 0}, {3, 3, 3}});
  EXPECT_EQ(r3.status, PlanStatus::Failed);
  EXPECT_NE(r3.message.find("3D"), std::string::npos) << r3.message;

  core::MovingObstacle m;
  m.waypoints_m = {{5.5, 0.5, 0.5}, {5.5, 4.5, 0.5}};
  m.speed_mps = 1.0;
  const core::World moving(core::VoxelGrid(10, 5, 1, 1.0), {}, {m});
  const auto rm = baselines::Jps().plan(moving, {{0, 2, 0}, {9, 2, 0}});
  EXPECT_EQ(rm.status, PlanStatus::Failed);
  EXPECT_NE(rm.message.find("moving obstacles"), std::string::npos) << rm.message;
  baselines::JpsSettings ignore;
  ignore.ignore_movers = true;
  const auto ri = baselines::Jps(ignore).plan(moving, {{0, 2, 0}, {9, 2, 0}});
  ASSERT_TRUE(ri) << ri.message;
  EXPECT_DOUBLE_EQ(ri.length_m, 9.0);

  baselines::JpsSettings four;
  four.connectivity = core::Connectivity::Four;
  EXPECT_THROW(baselines::Jps{four}, std::invalid_argument);
}

TEST(Jps, ExpansionBudgetStopsWithTimeout) {
  // A comb of walls with gaps at alternating ends: every gap is a jump point.
  core::VoxelGrid g(4001, 9, 1, 1.0);
  for (int x = 1; x < 4001; x += 2)
    for (int y = 0; y < 9; ++y)
      if (y != ((x / 2) % 2 == 0 ? 0 : 8)) g.setOccupied({x, y, 0});
  const core::World world(g);
  baselines::JpsSettings s;
  s.max_expansions = 1024;
  const auto r = baselines::Jps(s).plan(world, {{0, 4, 0}, {4000, 4, 0}});
  EXPECT_EQ(r.status, PlanStatus::Timeout);
  EXPECT_TRUE(baselines::Jps().plan(world, {{0, 4, 0}, {4000, 4, 0}}));
}

}  // namespace
}  // namespace gmaponet
