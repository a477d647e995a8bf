#include "pipeline/bench.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "baselines/astar.hpp"
#include "core/error.hpp"
#include "core/io/movingai.hpp"
#include "core/stop_request.hpp"
#include "core/validator.hpp"
#include "opt/smoother.hpp"
#include "pipeline/leg.hpp"
#include "sweep/sweep.hpp"

// The benchmark's problems and runs: problems from Moving AI scenarios and scenarios, the reference
// optimum, runs of every planner on every problem (whole or as units of a sweep), and the rows as
// JSON for the units' files (bench_report.cpp writes the summaries and reports).

namespace gmaponet::pipeline {

namespace fs = std::filesystem;

void BenchSettings::validate() const {
  if (repeats < 1) throw std::invalid_argument("bench.repeats must be >= 1");
  const auto names = opt::smootherNames();
  if (smoother != "none" && std::find(names.begin(), names.end(), smoother) == names.end()) {
    throw std::invalid_argument("bench.smoother must be none, ipopt or nlopt, got '" + smoother + "'");
  }
}

std::vector<BenchProblem> movingAiProblems(const std::string& scen_path, const std::string& map_dir,
                                           std::size_t max_problems, std::uint64_t seed) {
  std::vector<core::io::MovingAiProblem> entries = core::io::readMovingAiAnyScen(scen_path);
  if (max_problems > 0 && max_problems < entries.size()) {
    std::mt19937_64 rng(seed);
    std::shuffle(entries.begin(), entries.end(), rng);
    entries.resize(max_problems);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.line < b.line; });
  }
  const fs::path folder = map_dir.empty() ? fs::path(scen_path).parent_path() : fs::path(map_dir);
  std::map<std::string, std::shared_ptr<const core::World>> maps;
  std::vector<BenchProblem> out;
  for (const auto& e : entries) {
    auto& world = maps[e.map_name];
    if (!world) {
      const fs::path map_path = folder / e.map_name;
      if (!fs::exists(map_path)) {
        throw core::InputError(scen_path, "line " + std::to_string(e.line),
                               "map '" + e.map_name + "' not found in " + folder.string());
      }
      world = std::make_shared<const core::World>(core::io::readMovingAiAnyMap(map_path.string()));
    }
    core::io::checkProblemOnMap(e, world->grid(), scen_path);
    out.push_back(
        {e.map_name, world, e.start, e.goal, e.optimal_length * world->cellSize(), e.line, core::UavParams{}, 0.0});
  }
  return out;
}

std::vector<BenchProblem> scenarioProblems(const std::vector<core::Scenario>& scenarios) {
  std::vector<BenchProblem> out;
  for (const auto& s : scenarios) {
    out.push_back(
        {s.name, std::make_shared<const core::World>(s.world), s.start, s.goal, std::nullopt, 0, s.uav, s.load_kg});
  }
  return out;
}

namespace {

struct Optimum {
  double length_m = 0.0;
  std::string source;
  bool exists = false;
};

Optimum optimumFor(const BenchProblem& p, const PlannerOptions& options) {
  const core::Connectivity conn = options.connectivity.value_or(core::defaultConnectivity(p.world->grid()));
  const bool benchmark_rule = conn == core::defaultConnectivity(p.world->grid());
  if (p.published_optimum_m && benchmark_rule && !p.world->hasMovers())
    return {*p.published_optimum_m, "scenario", true};
  baselines::AStarSettings s;
  s.connectivity = conn;
  s.time_aware = true;
  const auto r = baselines::AStar(s).plan(*p.world, {p.start, p.goal});
  return {r.length_m, "astar", static_cast<bool>(r)};
}

std::string pathSafe(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    out += keep ? c : '-';
  }
  return out.empty() || out[0] == '.' ? "m" + out : out;
}

}  // namespace

std::optional<double> lengthAt(const std::vector<core::ProgressSample>& progress, double time_ms) {
  std::optional<double> length;
  for (const auto& sample : progress) {
    if (sample.time_ms > time_ms) break;
    length = sample.length_m;
  }
  return length;
}

std::vector<BenchRow> runBench(const std::vector<BenchProblem>& problems, const BenchSettings& settings,
                               const BenchProgress& progress) {
  return runBenchUnits(problems, settings, benchUnits(problems, settings), progress);
}

std::vector<BenchUnit> benchUnits(const std::vector<BenchProblem>& problems, const BenchSettings& settings) {
  settings.validate();
  std::vector<std::string> maps;
  std::map<std::string, std::vector<std::size_t>> by_map;
  for (std::size_t pi = 0; pi < problems.size(); ++pi) {
    auto& list = by_map[problems[pi].map];
    if (list.empty()) maps.push_back(problems[pi].map);
    list.push_back(pi);
  }
  std::vector<BenchUnit> units;
  std::set<std::string> ids;
  for (const std::string& map : maps) {
    for (std::size_t k = 0; k < settings.planners.size(); ++k) {
      for (int run = 0; run < settings.repeats; ++run) {
        BenchUnit u{map, k, run, by_map[map], pathSafe(map) + "." + settings.planners[k] + ".r" + std::to_string(run)};
        // Two maps whose names differ only in characters a path cannot hold: number the later one.
        for (int n = 2; !ids.insert(u.id).second; ++n)
          u.id = pathSafe(map) + "~" + std::to_string(n) + "." + settings.planners[k] + ".r" + std::to_string(run);
        units.push_back(std::move(u));
      }
    }
  }
  return units;
}

std::vector<BenchRow> runBenchUnits(const std::vector<BenchProblem>& problems, const BenchSettings& settings,
                                    const std::vector<BenchUnit>& units, const BenchProgress& progress,
                                    const BenchUnitDone& done_unit) {
  settings.validate();
  const std::unique_ptr<opt::Smoother> smoother =
      settings.smoother == "none" ? nullptr : opt::makeSmoother(settings.smoother);
  LegStages stages;
  stages.fly = smoother != nullptr;
  stages.smoother = smoother.get();
  // Problem by problem (so that a stop leaves whole problems), each with the units that hold it in
  // unit order (planner, then run). A unit's planner object sees its problems in ascending order
  // either way, so a unit gives the same rows whether it runs here with others or alone.
  std::vector<std::vector<std::size_t>> units_of(problems.size());
  std::size_t total = 0;
  for (std::size_t ui = 0; ui < units.size(); ++ui) {
    for (std::size_t pi : units[ui].problems) units_of.at(pi).push_back(ui);
    total += units[ui].problems.size();
  }
  std::vector<std::unique_ptr<core::Planner>> planners(units.size());
  std::vector<std::vector<BenchRow>> unit_rows(units.size());
  std::vector<BenchRow> rows;
  std::size_t done = 0;
  for (std::size_t pi = 0; pi < problems.size(); ++pi) {
    if (units_of[pi].empty()) continue;
    if (core::stopRequested()) break;  // SIGINT / SIGTERM: every problem done so far has all its rows
    const BenchProblem& p = problems[pi];
    const Optimum opt = optimumFor(p, settings.planner_options);
    for (std::size_t ui : units_of[pi]) {
      const BenchUnit& unit = units[ui];
      const std::string& name = settings.planners.at(unit.planner);
      const int run = unit.run;
      if (!planners[ui]) {
        // One planner object per unit: planners keep search memory between queries.
        PlannerOptions o = settings.planner_options;
        o.seed = settings.planner_options.seed + static_cast<std::uint64_t>(run);
        planners[ui] = makePlanner(name, o);
      }
      const LegResult leg = flyLeg(*p.world, p.uav, *planners[ui], {p.start, p.goal, 0.0, p.load_kg}, stages);
      const core::PlanResult& r = leg.plan;
      BenchRow row;
      row.planner = name;
      row.map = p.map;
      row.problem = pi;
      row.run = run;
      row.start = p.start;
      row.goal = p.goal;
      row.optimal_length_m = opt.exists ? opt.length_m : 0.0;
      row.optimum_source = opt.exists ? opt.source : "none";
      row.status = core::toString(r.status);
      row.time_ms = r.planning_ms;
      if (r) {
        row.valid = leg.path_validation.ok();
        row.solved = row.valid && leg.valid();
        row.length_m = r.length_m;
        row.min_clearance_m = leg.path_validation.min_static_clearance_m;
      }
      if (leg.smooth) {
        row.smoother_status = opt::toString(leg.smooth->status);
        row.flight = toString(leg.source);
        row.F = leg.terms.total();
        row.smooth_ms = leg.smooth->setup_ms + leg.smooth->solve_ms;
      }
      const auto counter = [&](const char* key) -> std::optional<double> {
        const auto it = r.counters.find(key);
        return it == r.counters.end() ? std::nullopt : std::optional<double>(it->second);
      };
      row.iterations = counter("iterations");
      row.tree_size = counter("tree_size");
      row.expansions = counter("expansions");
      row.seed = settings.planner_options.seed + static_cast<std::uint64_t>(run);
      if (row.solved) {
        row.progress = r.progress.empty() ? std::vector<core::ProgressSample>{{r.planning_ms, r.length_m}} : r.progress;
        row.first_solution_ms = row.progress.front().time_ms;
      }
      for (const double t : settings.checkpoints_ms) row.length_at.push_back({t, lengthAt(row.progress, t)});
      unit_rows[ui].push_back(row);
      rows.push_back(std::move(row));
      if (progress) progress(++done, total);
    }
    for (std::size_t ui : units_of[pi]) {
      if (units[ui].problems.back() != pi) continue;
      planners[ui].reset();
      if (done_unit) done_unit(units[ui], unit_rows[ui]);
      unit_rows[ui].clear();
    }
  }
  return rows;
}

std::string benchProblemsDigest(const std::vector<BenchProblem>& problems) {
  nlohmann::json j = nlohmann::json::array();
  for (const BenchProblem& p : problems) {
    const core::VoxelGrid& g = p.world->grid();
    j.push_back({p.map,
                 {p.start.x, p.start.y, p.start.z},
                 {p.goal.x, p.goal.y, p.goal.z},
                 p.published_optimum_m ? nlohmann::json(*p.published_optimum_m) : nlohmann::json(nullptr),
                 {g.nx(), g.ny(), g.nz()},
                 g.cellSize(),
                 p.world->hasMovers(),
                 p.load_kg});
  }
  return sweep::fnv1aHex(j.dump());
}

namespace {

nlohmann::json cellJson(const core::Cell& c) {
  return {c.x, c.y, c.z};
}

core::Cell cellFromJson(const nlohmann::json& j) {
  return {j.at(0).get<int>(), j.at(1).get<int>(), j.at(2).get<int>()};
}

nlohmann::json optionalJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::optional<double> optionalFromJson(const nlohmann::json& j) {
  return j.is_null() ? std::nullopt : std::optional<double>(j.get<double>());
}

nlohmann::json lengthAtJson(const std::vector<BenchRow::LengthAt>& at) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& a : at) j.push_back({a.time_ms, optionalJson(a.length_m)});
  return j;
}

nlohmann::json progressJson(const std::vector<core::ProgressSample>& progress) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& s : progress) j.push_back({s.time_ms, s.length_m});
  return j;
}

}  // namespace

nlohmann::json benchRowToJson(const BenchRow& r) {
  return {{"planner", r.planner},
          {"map", r.map},
          {"problem", r.problem},
          {"run", r.run},
          {"start", cellJson(r.start)},
          {"goal", cellJson(r.goal)},
          {"optimal_length_m", r.optimal_length_m},
          {"optimum_source", r.optimum_source},
          {"status", r.status},
          {"solved", r.solved},
          {"valid", r.valid},
          {"length_m", r.length_m},
          {"time_ms", r.time_ms},
          {"min_clearance_m", r.min_clearance_m},
          {"iterations", optionalJson(r.iterations)},
          {"tree_size", optionalJson(r.tree_size)},
          {"expansions", optionalJson(r.expansions)},
          {"smoother_status", r.smoother_status},
          {"flight", r.flight},
          {"F", r.F},
          {"smooth_ms", r.smooth_ms},
          {"first_solution_ms", optionalJson(r.first_solution_ms)},
          {"length_at", lengthAtJson(r.length_at)},
          {"progress", progressJson(r.progress)},
          {"seed", r.seed}};
}

BenchRow benchRowFromJson(const nlohmann::json& j) {
  BenchRow r;
  try {
    r.planner = j.at("planner").get<std::string>();
    r.map = j.at("map").get<std::string>();
    r.problem = j.at("problem").get<std::size_t>();
    r.run = j.at("run").get<int>();
    r.start = cellFromJson(j.at("start"));
    r.goal = cellFromJson(j.at("goal"));
    r.optimal_length_m = j.at("optimal_length_m").get<double>();
    r.optimum_source = j.at("optimum_source").get<std::string>();
    r.status = j.at("status").get<std::string>();
    r.solved = j.at("solved").get<bool>();
    r.valid = j.at("valid").get<bool>();
    r.length_m = j.at("length_m").get<double>();
    r.time_ms = j.at("time_ms").get<double>();
    r.min_clearance_m = j.at("min_clearance_m").get<double>();
    r.iterations = optionalFromJson(j.at("iterations"));
    r.tree_size = optionalFromJson(j.at("tree_size"));
    r.expansions = optionalFromJson(j.at("expansions"));
    r.smoother_status = j.at("smoother_status").get<std::string>();
    r.flight = j.at("flight").get<std::string>();
    r.F = j.at("F").get<double>();
    r.smooth_ms = j.at("smooth_ms").get<double>();
    r.first_solution_ms = optionalFromJson(j.at("first_solution_ms"));
    for (const auto& a : j.at("length_at")) r.length_at.push_back({a.at(0).get<double>(), optionalFromJson(a.at(1))});
    for (const auto& s : j.at("progress")) r.progress.push_back({s.at(0).get<double>(), s.at(1).get<double>()});
    r.seed = j.at("seed").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("bench row: ") + e.what());
  }
  return r;
}

}  // namespace gmaponet::pipeline
