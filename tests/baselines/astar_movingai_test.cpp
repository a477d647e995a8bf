// Exact A* against the published optimal lengths of the Moving AI benchmarks.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <thread>

#include "baselines/astar.hpp"
#include "core/io/movingai.hpp"
#include "core/world.hpp"
#include "tests/test_util.hpp"

namespace gmaponet {
namespace {

using core::io::MovingAiProblem;

struct Stats {
  int problems = 0;
  double max_rel_error = 0.0;
};

// Runs every problem (or a seeded sample of `sample` of them) and checks |len − opt| / opt ≤ 1e-4.
// With threads > 1 the problems are split over that many A* objects (each keeps its own memory).
Stats runScenario(const std::string& map_file, const std::string& scen_file, std::size_t sample, unsigned seed,
                  int threads = 1) {
  const core::World world(core::io::readMovingAiAnyMap(test::dataPath(map_file)));
  std::vector<MovingAiProblem> problems = core::io::readMovingAiAnyScen(test::dataPath(scen_file));
  if (sample > 0 && sample < problems.size()) {
    std::mt19937 rng(seed);
    std::shuffle(problems.begin(), problems.end(), rng);
    problems.resize(sample);
  }
  std::vector<Stats> per_thread(static_cast<std::size_t>(threads));
  auto work = [&](int t) {
    baselines::AStar astar;
    Stats& stats = per_thread[static_cast<std::size_t>(t)];
    for (std::size_t i = static_cast<std::size_t>(t); i < problems.size(); i += static_cast<std::size_t>(threads)) {
      const auto& p = problems[i];
      const auto r = astar.plan(world, {p.start, p.goal});
      EXPECT_EQ(r.status, core::PlanStatus::Success) << scen_file << " line " << p.line << ": " << r.message;
      if (!r) continue;
      const double rel = p.optimal_length > 0.0 ? std::abs(r.length_m - p.optimal_length) / p.optimal_length
                                                : std::abs(r.length_m);
      EXPECT_LE(rel, 1e-4) << scen_file << " line " << p.line << ": got " << r.length_m << ", optimal "
                           << p.optimal_length;
      stats.max_rel_error = std::max(stats.max_rel_error, rel);
      ++stats.problems;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  Stats total;
  for (const Stats& s : per_thread) {
    total.problems += s.problems;
    total.max_rel_error = std::max(total.max_rel_error, s.max_rel_error);
  }
  return total;
}

TEST(AStarMovingAi, ArenaEveryScenario) {
  const Stats s = runScenario("movingai/2d/arena.map", "movingai/2d/arena.map.scen", 0, 0);
  EXPECT_EQ(s.problems, 160);
}

TEST(AStarMovingAi, Maze32EveryScenario) {
  const Stats s = runScenario("movingai/2d/maze-32-32-2.map", "movingai/2d/maze-32-32-2-random-1.scen", 0, 0);
  EXPECT_EQ(s.problems, 333);
}

TEST(AStarMovingAi, Random32EveryScenario) {
  const Stats s = runScenario("movingai/2d/random-32-32-10.map", "movingai/2d/random-32-32-10-random-1.scen", 0, 0);
  EXPECT_EQ(s.problems, 461);
}

TEST(AStarMovingAi, Room32EveryScenario) {
  const Stats s = runScenario("movingai/2d/room-32-32-4.map", "movingai/2d/room-32-32-4-random-1.scen", 0, 0);
  EXPECT_EQ(s.problems, 341);
}

// The den312d file holds 320 problems, fewer than the 500 the issue asked to sample: all are run.
TEST(AStarMovingAi, Den312dEveryScenario) {
  const Stats s = runScenario("movingai/2d/den312d.map", "movingai/2d/den312d.map.scen", 0, 0);
  EXPECT_EQ(s.problems, 320);
}

TEST(AStarMovingAi, Simple3dEveryScenario) {
  const Stats s = runScenario("movingai/3d/Simple.3dmap", "movingai/3d/Simple.3dmap.3dscen", 0, 0);
  EXPECT_EQ(s.problems, 10000);
}

// The slowest test of the suite (a few problems expand millions of nodes): two threads.
TEST(AStarMovingAi, A1SeededSampleOf200) {
  const Stats s = runScenario("movingai/3d/A1.3dmap", "movingai/3d/A1.3dmap.3dscen", 200, 20251213, 2);
  EXPECT_EQ(s.problems, 200);
}

}  // namespace
}  // namespace gmaponet
