// The OMPL planners' levers, measured: each configuration of OmplSettings runs on the same seeded
// sample of Moving AI problems (per scenario file), every path re-checked by the validator as in
// `gmaponet bench`, and one table row per configuration, planner and map is printed.
//
//   cmake --build build --target bench_ompl
//   build/bench/bench_ompl --scen data/movingai/3d/A1.3dmap.3dscen --scen data/movingai/3d/Simple.3dmap.3dscen
//     --max-problems 100 --planners rrtstar --config before=region=map --config default=
//
// A configuration is NAME=KEY=VALUE,KEY=VALUE,… applied on top of the defaults of OmplSettings.
// Keys: region (map|query), root (start|goal|enclosed), range (map: OMPL's rule on the whole map, a fifth of its
// diagonal — today's default before the sampling region; region: OMPL's rule on the region sampled; or a length in
// metres), range_ratio, goal_bias, region_ratio, region_growth, region_stage_iterations, region_margin_cells,
// ompl_simplifier (0|1), simplify (0|1), stop_ratio, rewire_factor, samples_per_batch. Columns: success, median and
// mean time to the first solution, median time used, and at each checkpoint the runs solved by then and their mean
// length / optimum.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "pipeline/bench.hpp"

namespace {

using namespace gmaponet;

struct Config {
  std::string name;
  std::map<std::string, std::string> values;
};

Config parseConfig(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw core::InputError("command line", "--config", "expected NAME=KEY=VALUE,…, got '" + text + "'");
  }
  Config c{text.substr(0, eq), {}};
  std::stringstream rest(text.substr(eq + 1));
  std::string item;
  while (std::getline(rest, item, ',')) {
    if (item.empty()) continue;
    const auto e = item.find('=');
    if (e == std::string::npos)
      throw core::InputError("command line", "--config", "expected KEY=VALUE, got '" + item + "'");
    c.values[item.substr(0, e)] = item.substr(e + 1);
  }
  return c;
}

double toDouble(const std::string& key, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw core::InputError("command line", "--config", key + ": not a number: '" + v + "'");
}

// The configuration's settings for one map (range=map depends on the map's extent).
baselines::OmplSettings settingsFor(const Config& c, const core::World& world) {
  baselines::OmplSettings s;
  for (const auto& [key, v] : c.values) {
    if (key == "region") {
      if (v != "map" && v != "query") throw core::InputError("command line", "--config", "region: map or query");
      s.sampling_region = v == "map" ? baselines::OmplSamplingRegion::Map : baselines::OmplSamplingRegion::Query;
    } else if (key == "root") {
      if (v == "start") {
        s.tree_root = baselines::OmplTreeRoot::Start;
      } else if (v == "goal") {
        s.tree_root = baselines::OmplTreeRoot::Goal;
      } else if (v == "enclosed") {
        s.tree_root = baselines::OmplTreeRoot::MoreEnclosedEnd;
      } else {
        throw core::InputError("command line", "--config", "root: start, goal or enclosed");
      }
    } else if (key == "range") {
      if (v == "map") {
        s.range_m = 0.2 * world.grid().extent().head(world.grid().is2D() ? 2 : 3).norm();
      } else if (v == "region") {
        s.range_m = 0.0;
        s.range_ratio = 0.0;
      } else {
        s.range_m = toDouble(key, v);
      }
    } else if (key == "range_ratio") {
      s.range_ratio = toDouble(key, v);
    } else if (key == "goal_bias") {
      s.goal_bias = toDouble(key, v);
    } else if (key == "region_ratio") {
      s.region_ratio = toDouble(key, v);
    } else if (key == "region_growth") {
      s.region_growth = toDouble(key, v);
    } else if (key == "region_stage_iterations") {
      s.region_stage_iterations = static_cast<std::uint64_t>(toDouble(key, v));
    } else if (key == "region_margin_cells") {
      s.region_margin_cells = toDouble(key, v);
    } else if (key == "ompl_simplifier") {
      s.ompl_simplifier = v == "1";
    } else if (key == "simplify") {
      s.simplify = v == "1";
    } else if (key == "stop_ratio") {
      s.stop_ratio = toDouble(key, v);
    } else if (key == "rewire_factor") {
      s.rewire_factor = toDouble(key, v);
    } else if (key == "samples_per_batch") {
      s.samples_per_batch = static_cast<unsigned int>(toDouble(key, v));
    } else {
      throw core::InputError("command line", "--config", "unknown key '" + key + "'");
    }
  }
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--config " + c.name, e.what());
  }
  return s;
}

int run(int argc, char** argv) {
  CLI::App app("OMPL planner levers on Moving AI samples");
  std::vector<std::string> scen_files;
  std::vector<std::string> planners{"rrtstar", "informed_rrtstar", "bitstar"};
  std::vector<std::string> config_texts;
  std::size_t max_problems = 100;
  std::uint64_t sample_seed = 1;
  int repeats = 1;
  double budget_ms = 1000.0;
  std::uint64_t seed = 1;
  std::vector<double> checkpoints{10.0, 100.0, 1000.0};
  std::string out_csv;
  app.add_option("--scen", scen_files, "Moving AI .3dscen / .scen files (repeatable)")->required();
  app.add_option("--planners", planners, "OMPL planners")->delimiter(',')->capture_default_str();
  app.add_option("--config", config_texts, "NAME=KEY=VALUE,… (repeatable; see the file comment)")->required();
  app.add_option("--max-problems", max_problems, "Seeded sample per scenario file (0: all)")->capture_default_str();
  app.add_option("--sample-seed", sample_seed, "Seed of the sample")->capture_default_str();
  app.add_option("--repeat", repeats, "Runs per problem (seeds seed, seed+1, …)")->capture_default_str();
  app.add_option("--seed", seed, "First planner seed")->capture_default_str();
  app.add_option("--time-budget-ms", budget_ms, "Wall-time budget per query, ms")->capture_default_str();
  app.add_option("--checkpoints-ms", checkpoints, "Checkpoints of the anytime curve, ms")->delimiter(',');
  app.add_option("--out", out_csv, "CSV of every run (with a config column)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  std::vector<Config> configs;
  for (const auto& t : config_texts) configs.push_back(parseConfig(t));

  std::string csv;
  std::printf("%-18s %-17s %-13s %8s %9s %9s %9s", "config", "planner", "map", "success", "first_md", "first_mn",
              "time_md");
  for (double t : checkpoints) std::printf("   @%-5g solved ratio", t);
  std::printf("\n");
  for (const auto& scen : scen_files) {
    const auto problems = pipeline::movingAiProblems(scen, "", max_problems, sample_seed);
    for (const auto& c : configs) {
      pipeline::BenchSettings bs;
      bs.planners = planners;
      bs.repeats = repeats;
      bs.checkpoints_ms = checkpoints;
      bs.planner_options.time_budget_ms = budget_ms;
      bs.planner_options.seed = seed;
      bs.planner_options.ompl = settingsFor(c, *problems.front().world);
      const auto rows = pipeline::runBench(problems, bs);
      for (const auto& s : pipeline::summarize(rows)) {
        std::printf("%-18s %-17s %-13s %4zu/%-4zu %9.1f %9.1f %9.1f", c.name.c_str(), s.planner.c_str(),
                    problems.front().map.c_str(), s.solved, s.problems, s.median_first_solution_ms,
                    s.mean_first_solution_ms, s.median_time_ms);
        for (const auto& a : s.at) std::printf("   %5zu %6.3f", a.solved, a.mean_length_ratio);
        std::printf("\n");
        std::fflush(stdout);
      }
      if (!out_csv.empty()) {
        std::stringstream lines(pipeline::benchCsv(rows));
        std::string line;
        bool header = true;
        while (std::getline(lines, line)) {
          if (header) {
            if (csv.empty()) csv = "config," + line + "\n";
            header = false;
            continue;
          }
          csv += c.name + "," + line + "\n";
        }
      }
    }
  }
  if (!out_csv.empty()) core::writeFileAtomic(out_csv, csv);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const core::InputError& e) {
    std::cerr << e.what() << std::endl;
    return 2;
  }
}
