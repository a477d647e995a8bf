// `gmaponet route`: routing without a map, for benchmarks: CVRPLIB and Solomon instances, one file or
// a folder, with the gap to the best known solution.

#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/route_options.hpp"
#include "cli/seed_options.hpp"
#include "core/error.hpp"
#include "core/output_files.hpp"
#include "delivery/routing.hpp"
#include "study/study.hpp"
#include "logistics/cvrplib.hpp"
#include "logistics/mtvrptwr.hpp"

namespace gmaponet::cli {

namespace {

std::string describe(const delivery::RoutingRun& r) {
  std::ostringstream s;
  s << r.instance << " (" << r.customers << " customers, " << r.method << ", seed " << r.seed << "): cost "
    << logistics::formatCost(r.solution.cost);
  if (r.best_known) {
    s.setf(std::ios::fixed);
    s.precision(2);
    s << ", best known " << logistics::formatCost(*r.best_known) << ", gap " << r.gap_pct << " %";
  }
  s.precision(1);
  if (!r.solution.vehicles.empty()) {
    s << ", " << r.solution.routes.size() << " trips on " << r.vehicles_used << " vehicles (fleet "
      << r.vehicles_allowed << ")";
  } else {
    s << ", " << r.solution.routes.size() << " routes";
    if (r.vehicles_allowed > 0) s << " (file's fleet: " << r.vehicles_allowed << ")";
  }
  if (!r.solution.unserved.empty()) {
    s << ", UNSERVED:";
    for (int c : r.solution.unserved) s << ' ' << c;
  }
  s << ", " << r.cpu_seconds << " s CPU";
  if (r.method == "hgs") s << " (best at " << r.best_cpu_seconds << " s), " << r.iterations << " iterations";
  if (!r.check.empty()) s << ", INFEASIBLE: " << r.check;
  return s.str();
}

int runRoute(const RouteOptions& o) {
  const logistics::RouterSettings base = routerSettings(o);
  std::vector<std::uint64_t> seeds;
  try {
    seeds = study::parseSeedList(o.seeds);
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--seeds", e.what());
  }
  const std::vector<delivery::RoutingInstance> list = routeInstances(o);
  std::vector<delivery::RoutingRun> runs;
  core::OutputSet out(o.out_dir);
  const bool single = list.size() == 1 && seeds.size() == 1;
  bool all_feasible = true;
  for (const auto& inst : list) {
    const bool multi_trip = inst.format == delivery::InstanceFormat::Mtvrptwr;
    std::ptrdiff_t best = -1;  // index into runs (which grows)
    for (std::uint64_t seed : seeds) {
      logistics::RouterSettings s = base;
      s.seed = seed;
      runs.push_back(delivery::runRouting(inst, s));
      const delivery::RoutingRun& r = runs.back();
      all_feasible = all_feasible && r.check.empty();
      std::cout << describe(r) << "\n" << std::flush;
      if (multi_trip) {
        // <name>.sol in the instances' own form; one file per seed beside it when there are several.
        const std::string sol = logistics::formatMultiTripSolution(r.solution);
        if (seeds.size() > 1) out.add("solutions/" + r.instance + ".seed" + std::to_string(seed) + ".sol", sol);
        const auto at = static_cast<std::ptrdiff_t>(runs.size()) - 1;
        if (best < 0 || (r.check.empty() && (!runs[static_cast<std::size_t>(best)].check.empty() ||
                                             r.solution.cost < runs[static_cast<std::size_t>(best)].solution.cost)))
          best = at;
        continue;
      }
      const std::string sol = logistics::formatCvrpSolution(r.solution.routes, r.solution.cost);
      if (single) {
        std::cout << sol;
        out.add("solution.sol", sol);
      } else {
        out.add("solutions/" + r.instance + ".seed" + std::to_string(seed) + ".sol", sol);
      }
    }
    if (best >= 0) {
      const delivery::RoutingRun& b = runs[static_cast<std::size_t>(best)];
      out.add(b.instance + ".sol", logistics::formatMultiTripSolution(b.solution));
    }
  }
  nlohmann::json summary{{"command", "route"}, {"method", o.method}, {"runs", nlohmann::json::array()}};
  summary["limits"] = {{"time_limit_s", o.time_limit_s},
                       {"clock", o.wall_clock ? "wall" : "cpu"},
                       {"max_iterations", o.iterations},
                       {"max_iterations_without_improvement", o.no_improvement}};
  for (const auto& r : runs) summary["runs"].push_back(delivery::toJson(r));
  out.add("results.csv", delivery::routingCsv(runs));
  const std::string table = delivery::routingMarkdown(runs);
  out.add("results.md", table);
  std::vector<std::string> files = out.names();
  files.push_back("summary.json");
  summary["files"] = files;
  out.add("summary.json", summary.dump(1) + "\n");
  out.commit();
  if (!single) std::cout << table;
  const bool vrplib = !o.vrplib_file.empty() || !o.vrplib_dir.empty();
  std::cout << "  wrote " << o.out_dir << "/{"
            << (vrplib ? "<instance>.sol," + std::string(seeds.size() > 1 ? "solutions/," : "")
                       : single ? "solution.sol," : "solutions/,")
            << "results.csv,results.md,summary.json}\n";
  return all_feasible ? 0 : 1;
}

}  // namespace

CommandFn addRouteCommand(CLI::App& app) {
  auto o = std::make_shared<RouteOptions>();
  CLI::App* cmd = app.add_subcommand(
      "route", "Route CVRPLIB / Solomon / MTVRPTWR instances without a map (benchmarks: cost, gap to the best known, time)");
  cmd->add_option("--cvrp", o->cvrp_file, "CVRPLIB .vrp instance");
  cmd->add_option("--vrptw", o->vrptw_file, "Solomon VRPTW .txt instance");
  cmd->add_option("--vrplib", o->vrplib_file,
                  "VRPLIB instance of TYPE MTVRPTWR (multi-trip, time windows, release dates, VEHICLES the fleet); "
                  "writes <name>.sol");
  cmd->add_option("--vrplib-dir", o->vrplib_dir, "Every MTVRPTWR .vrp of a folder (with .sol files beside them)");
  cmd->add_option("--cvrp-dir", o->cvrp_dir, "Every .vrp of a folder (with the .sol of the same name when present)");
  cmd->add_option("--vrptw-dir", o->vrptw_dir, "Every Solomon .txt of a folder (with .sol files beside them)");
  cmd->add_option("--sol", o->sol_file, "Best known solution (.sol) of the single instance, for the gap");
  cmd->add_option("--method", o->method, "hgs (hybrid genetic search) or construction (savings + ruin-and-recreate)")
      ->capture_default_str();
  cmd->add_option("--time-limit-s", o->time_limit_s, "HGS: stop after this many seconds (0: none; restarts until then)")
      ->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "HGS: stop after this many iterations (0: none)")
      ->capture_default_str();
  cmd->add_option("--no-improvement", o->no_improvement,
                  "HGS: iterations without a better solution before stopping (restarting under --time-limit-s)")
      ->capture_default_str();
  cmd->add_flag("--wall-clock", o->wall_clock, "HGS: the time limit counts wall-clock time, not the search's CPU time");
  addSeedListOption(*cmd, o->seeds, "One run per seed");
  cmd->add_option("--solomon-distance", o->solomon_distance,
                  "Solomon edges: truncated (to one decimal, the convention of the published optima) or exact")
      ->capture_default_str();
  cmd->add_option("--out", o->out_dir, "Output folder")->required();
  return [o] { return runRoute(*o); };
}

}  // namespace gmaponet::cli
