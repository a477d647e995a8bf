// Jump point search against exact A* on Moving AI problems: the query time of each on every problem
// of each scenario file, and the check that both find the same length (and the published one).
//
//   cmake --build build --target bench_jps
//   build/bench/bench_jps --scen data/movingai/2d/den312d.map.scen --scen data/movingai/2d/arena.map.scen
//
// Both planners keep their search memory between queries (one object each, as `gmaponet bench` does).
// Rounds alternate the order (A* first in even rounds, JPS first in odd ones); in each round a problem
// is answered --inner times in a row by one planner and the thread CPU time of that batch, divided by
// --inner, is the round's time for it (so the clock's own cost is spread). Per problem and planner the
// minimum over rounds is kept; a map's line gives the median of these minima for each planner and their
// ratio JPS / A*, measured in the same run. Lengths must agree to 1e-9 (relative) with each other and to
// 1e-4 with the file's optimum: a mismatch is printed and makes the exit status 1.
// --out writes the map table as CSV; --problems-out one line per problem (lengths and both minima).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "baselines/astar.hpp"
#include "baselines/jps.hpp"
#include "core/error.hpp"
#include "core/io/movingai.hpp"
#include "core/output_files.hpp"

namespace {

using namespace gmaponet;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Problem {
  core::io::MovingAiProblem p;
  double astar_length = 0.0;
  double jps_length = 0.0;
  double astar_min_us = 1e300;
  double jps_min_us = 1e300;
};

// CPU time of `inner` consecutive answers, per answer, microseconds; the length of the last.
double timeQuery(core::Planner& planner, const core::World& world, const core::PlanQuery& q, int inner,
                 double& length, bool& solved) {
  const double t0 = threadCpuSeconds();
  core::PlanResult r;
  for (int i = 0; i < inner; ++i) r = planner.plan(world, q);
  const double us = (threadCpuSeconds() - t0) * 1e6 / inner;
  length = r.length_m;
  solved = static_cast<bool>(r);
  return us;
}

int run(int argc, char** argv) {
  CLI::App app{"JPS against A* on Moving AI problems: CPU time per query and equal lengths"};
  std::vector<std::string> scen_files;
  int rounds = 5;
  int inner = 10;
  std::string out_csv;
  std::string problems_csv;
  app.add_option("--scen", scen_files, "Moving AI 2D .scen files (repeatable); maps are looked up beside them")
      ->required();
  app.add_option("--rounds", rounds, "Alternating rounds per problem")->capture_default_str();
  app.add_option("--inner", inner, "Answers per problem, planner and round (timed together)")->capture_default_str();
  app.add_option("--out", out_csv, "CSV of the map table");
  app.add_option("--problems-out", problems_csv, "CSV with one line per problem");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (rounds < 1) throw core::InputError("command line", "--rounds", "must be >= 1");
  if (inner < 1) throw core::InputError("command line", "--inner", "must be >= 1");

  baselines::AStarSettings as;
  as.time_aware = false;
  baselines::AStar astar(as);
  baselines::Jps jps;
  int mismatches = 0;
  std::string table = "map,problems,rounds,inner,astar_median_us,jps_median_us,ratio_jps_over_astar,mismatches\n";
  std::string per_problem = "map,line,start_x,start_y,goal_x,goal_y,optimal,astar_length,jps_length,astar_min_us,jps_min_us\n";
  std::printf("%-22s %8s %14s %14s %10s %10s\n", "map", "problems", "A* median us", "JPS median us", "JPS/A*",
              "mismatch");
  for (const auto& scen : scen_files) {
    auto problems = core::io::readMovingAiAnyScen(scen);
    if (problems.empty()) throw core::InputError(scen, "", "no problems");
    const std::string map_name = problems.front().map_name;
    const std::string map_path = (std::filesystem::path(scen).parent_path() / map_name).string();
    const core::World world(core::io::readMovingAiAnyMap(map_path));
    if (!world.grid().is2D()) throw core::InputError(scen, "map", "jump point search runs on 2D maps only");
    std::vector<Problem> rows;
    for (const auto& p : problems) {
      if (p.map_name != map_name) throw core::InputError(scen, "line " + std::to_string(p.line), "names another map");
      core::io::checkProblemOnMap(p, world.grid(), scen);
      rows.push_back({p});
    }
    int map_mismatches = 0;
    for (int r = 0; r < rounds; ++r) {
      for (auto& row : rows) {
        const core::PlanQuery q{row.p.start, row.p.goal};
        bool a_ok = false;
        bool j_ok = false;
        double a_len = 0.0;
        double j_len = 0.0;
        double a_us = 0.0;
        double j_us = 0.0;
        if (r % 2 == 0) {
          a_us = timeQuery(astar, world, q, inner, a_len, a_ok);
          j_us = timeQuery(jps, world, q, inner, j_len, j_ok);
        } else {
          j_us = timeQuery(jps, world, q, inner, j_len, j_ok);
          a_us = timeQuery(astar, world, q, inner, a_len, a_ok);
        }
        row.astar_min_us = std::min(row.astar_min_us, a_us);
        row.jps_min_us = std::min(row.jps_min_us, j_us);
        row.astar_length = a_len;
        row.jps_length = j_len;
        if (r > 0) continue;
        const double opt = row.p.optimal_length;
        const bool bad = !a_ok || !j_ok || std::abs(a_len - j_len) > 1e-9 * std::max(1.0, a_len) ||
                         std::abs(j_len - opt) > 1e-4 * std::max(1.0, opt);
        if (bad) {
          ++map_mismatches;
          std::fprintf(stderr, "%s line %d: A* %s %.9f, JPS %s %.9f, optimal %.9f\n", scen.c_str(), row.p.line,
                       a_ok ? "solved" : "failed", a_len, j_ok ? "solved" : "failed", j_len, opt);
        }
      }
    }
    std::vector<double> a_times;
    std::vector<double> j_times;
    for (const auto& row : rows) {
      a_times.push_back(row.astar_min_us);
      j_times.push_back(row.jps_min_us);
      char line[512];
      std::snprintf(line, sizeof line, "%s,%d,%d,%d,%d,%d,%.9f,%.9f,%.9f,%.3f,%.3f\n", map_name.c_str(), row.p.line,
                    row.p.start.x, row.p.start.y, row.p.goal.x, row.p.goal.y, row.p.optimal_length, row.astar_length,
                    row.jps_length, row.astar_min_us, row.jps_min_us);
      per_problem += line;
    }
    const double a_med = median(a_times);
    const double j_med = median(j_times);
    const double ratio = a_med > 0.0 ? j_med / a_med : 0.0;
    std::printf("%-22s %8zu %14.2f %14.2f %10.3f %10d\n", map_name.c_str(), rows.size(), a_med, j_med, ratio,
                map_mismatches);
    std::fflush(stdout);
    char line[512];
    std::snprintf(line, sizeof line, "%s,%zu,%d,%d,%.3f,%.3f,%.4f,%d\n", map_name.c_str(), rows.size(), rounds, inner,
                  a_med, j_med, ratio, map_mismatches);
    table += line;
    mismatches += map_mismatches;
  }
  if (!out_csv.empty()) core::writeFileAtomic(out_csv, table);
  if (!problems_csv.empty()) core::writeFileAtomic(problems_csv, per_problem);
  return mismatches == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const gmaponet::core::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
