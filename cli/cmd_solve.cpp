// `gmaponet solve`: a delivery instance (depot, customers with loads, a fleet) solved end to end.

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/planner_options.hpp"
#include "cli/scenario_source.hpp"
#include "core/error.hpp"
#include "core/output_files.hpp"
#include "experiments/delivery.hpp"
#include "experiments/planner_factory.hpp"

namespace gmaponet::cli {

namespace {

struct SolveOptions {
  std::string instance_file;
  std::string cvrp_file;
  ScenarioSource world;  // with --cvrp: the map to place the instance on
  int layer = -1;
  int fleet = 3;
  double capacity_kg = 3.0;
  std::string planner = "astar";
  std::string smoother = "ipopt";
  PlannerCliOptions planner_options;
  int restarts = 32;
  int ruin_iterations = 3000;
  std::uint64_t router_seed = 1;
  double turnaround_s = 60.0;
  std::string out_dir;
};

logistics::DeliveryInstance resolveInstance(const SolveOptions& o) {
  if (!o.instance_file.empty() == !o.cvrp_file.empty()) {
    throw core::InputError("command line", "--instance", "give exactly one of --instance and --cvrp");
  }
  if (!o.instance_file.empty()) return logistics::loadDelivery(o.instance_file);
  if (!o.world.given()) throw core::InputError("command line", "--builtin", "--cvrp needs a map: --builtin or --scenario");
  const core::Scenario scenario = o.world.resolve();
  logistics::CvrpPlacement placement;
  placement.layer = o.layer >= 0 ? o.layer : scenario.start.z;
  if (o.fleet < 1) throw core::InputError("command line", "--fleet", "must be >= 1");
  if (!(o.capacity_kg > 0.0)) throw core::InputError("command line", "--capacity-kg", "must be > 0");
  placement.fleet = {o.fleet, o.capacity_kg};
  return logistics::placeCvrpInstance(o.cvrp_file, scenario, placement);
}

int runSolve(const SolveOptions& o) {
  const logistics::DeliveryInstance instance = resolveInstance(o);
  experiments::DeliverySettings s;
  s.planner = o.planner;
  s.smoother = o.smoother;
  s.planner_options = o.planner_options.resolve();
  o.planner_options.checkFits(instance.scenario.world.grid(), instance.name);
  s.router.restarts = o.restarts;
  s.router.ruin_iterations = o.ruin_iterations;
  s.router.seed = o.router_seed;
  s.turnaround_s = o.turnaround_s;
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw core::InputError("command line", what.find("smoother") != std::string::npos ? "--smooth" : "--restarts", what);
  }
  (void)experiments::makePlanner(s.planner, s.planner_options);
  const experiments::DeliveryReport report = experiments::solveDelivery(instance, s);

  core::OutputSet out(o.out_dir);
  out.add("instance.json", logistics::toJson(instance).dump(1) + "\n");
  out.add("legs.csv", experiments::legsCsv(report));
  nlohmann::json summary = experiments::toJson(report, instance);
  std::vector<std::string> files = out.names();
  files.push_back("delivery.json");
  summary["files"] = files;
  out.add("delivery.json", summary.dump(1) + "\n");
  out.commit();
  std::cout << instance.name << ": " << toString(report.status) << ", " << instance.customers.size() << " customers in "
            << report.sorties.size() << " sorties on " << instance.fleet.count << " UAVs, F = " << report.total.total()
            << " (time " << report.total.time_s << " s, energy " << report.total.energy << "), distance "
            << report.distance_m << " m, makespan " << report.makespan_s << " s, validation "
            << (report.all_valid ? "ok" : "FAILED") << "\n  wrote " << o.out_dir << "/{instance.json,legs.csv,delivery.json}\n";
  return report.status == experiments::DeliveryStatus::Solved ? 0 : 1;
}

}  // namespace

CommandFn addSolveCommand(CLI::App& app) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* cmd = app.add_subcommand("solve", "Solve a delivery instance end to end (routes, legs, eq 32)");
  cmd->add_option("--instance", o->instance_file, "Delivery instance JSON (docs/delivery-format.md)");
  cmd->add_option("--cvrp", o->cvrp_file, "CVRPLIB .vrp instance to place on the map given by --builtin/--scenario");
  o->world.addOptions(*cmd, false);
  cmd->add_option("--layer", o->layer, "With --cvrp: z cell of the drop points (default: the scenario start's)");
  cmd->add_option("--fleet", o->fleet, "With --cvrp: number of UAVs")->capture_default_str();
  cmd->add_option("--capacity-kg", o->capacity_kg, "With --cvrp: payload per sortie, kg")->capture_default_str();
  cmd->add_option("--planner", o->planner, "Planner of every leg")->capture_default_str();
  cmd->add_option("--smooth", o->smoother, "Trajectory stage of every leg: ipopt, nlopt or none")->capture_default_str();
  o->planner_options.addOptions(*cmd);
  cmd->add_option("--restarts", o->restarts, "Router: savings restarts")->capture_default_str();
  cmd->add_option("--ruin-iterations", o->ruin_iterations, "Router: ruin-and-recreate iterations")->capture_default_str();
  cmd->add_option("--router-seed", o->router_seed, "Router: seed")->capture_default_str();
  cmd->add_option("--turnaround-s", o->turnaround_s, "Reload time between sorties, s")->capture_default_str();
  cmd->add_option("--out", o->out_dir, "Output folder")->required();
  return [o] { return runSolve(*o); };
}

}  // namespace gmaponet::cli
