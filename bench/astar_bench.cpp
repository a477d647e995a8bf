// A* query time and expansion rate on real Moving AI maps (den312d: 2D 8-connected, all 320
// problems; A1.3dmap: 3D 26-connected, a seeded sample of 100 problems).
//
//   cmake --build build --target bench_astar && build/bench/bench_astar
//
// One benchmark iteration answers every problem of the set once. Reported counters:
//   median_query_ms  median over all answered queries
//   mean_query_ms    mean over all answered queries
//   expanded_per_s   node expansions per second of search time

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>

#include "baselines/astar.hpp"
#include "core/io/movingai.hpp"

namespace {

using namespace gmaponet;

struct Suite {
  std::unique_ptr<core::World> world;
  std::vector<core::io::MovingAiProblem> problems;
};

Suite load(const std::string& map, const std::string& scen, std::size_t sample) {
  const std::string dir = GMAPONET_DATA_DIR;
  Suite s;
  s.world = std::make_unique<core::World>(core::io::readMovingAiAnyMap(dir + "/" + map));
  s.problems = core::io::readMovingAiAnyScen(dir + "/" + scen);
  std::mt19937 rng(7);
  std::shuffle(s.problems.begin(), s.problems.end(), rng);
  if (s.problems.size() > sample) s.problems.resize(sample);
  return s;
}

void runQueries(benchmark::State& state, const Suite& suite) {
  baselines::AStar astar;
  std::vector<double> query_ms;
  double expansions = 0.0;
  double search_ms = 0.0;
  for (auto _ : state) {
    for (const auto& p : suite.problems) {
      const auto r = astar.plan(*suite.world, {p.start, p.goal});
      if (!r) state.SkipWithError("A* failed on a benchmark problem");
      expansions += r.counters.at("expansions");
      search_ms += r.planning_ms;
      query_ms.push_back(r.planning_ms);
      benchmark::DoNotOptimize(r.length_m);
    }
  }
  std::sort(query_ms.begin(), query_ms.end());
  double sum = 0.0;
  for (double t : query_ms) sum += t;
  state.counters["queries"] = static_cast<double>(query_ms.size());
  state.counters["median_query_ms"] = query_ms.empty() ? 0.0 : query_ms[query_ms.size() / 2];
  state.counters["mean_query_ms"] = query_ms.empty() ? 0.0 : sum / static_cast<double>(query_ms.size());
  state.counters["expanded_per_s"] = search_ms > 0.0 ? expansions / (search_ms / 1000.0) : 0.0;
}

void BM_AStar_den312d(benchmark::State& state) {
  static const Suite suite = load("movingai/2d/den312d.map", "movingai/2d/den312d.map.scen", 320);
  runQueries(state, suite);
}
BENCHMARK(BM_AStar_den312d)->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_AStar_A1(benchmark::State& state) {
  static const Suite suite = load("movingai/3d/A1.3dmap", "movingai/3d/A1.3dmap.3dscen", 100);
  runQueries(state, suite);
}
BENCHMARK(BM_AStar_A1)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
