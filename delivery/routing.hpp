#pragma once
/// @file Routing benchmarks without a map: CVRPLIB (.vrp) and Solomon (.txt) instances routed by
/// logistics::solveVrp's methods, with the gap to the best known solution of the `.sol` beside them.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "logistics/router.hpp"
#include "logistics/solomon.hpp"

namespace gmaponet::delivery {

enum class InstanceFormat {
  Cvrplib,
  Solomon,
  Mtvrptwr,  ///< VRPLIB TYPE MTVRPTWR (logistics/mtvrptwr.hpp): multi-trip, windows, release dates, a fleet
};

/// One benchmark instance and its best known solution.
struct RoutingInstance {
  std::string name;
  std::string path;
  InstanceFormat format = InstanceFormat::Cvrplib;
  logistics::VrpProblem problem;
  int vehicles = 0;                  ///< Solomon: the file's fleet size (0: not given); MTVRPTWR: the fleet
  std::optional<double> best_known;  ///< the `.sol` file's cost, checked against our pricing of its routes
  std::size_t best_known_routes = 0;
  std::string best_known_path;
};

/// Reads the instance and, when `sol_path` is not empty, its solution file: the solution must be
/// feasible and price to its stated cost (within 1e-6 relative), else core::InputError names the file —
/// a reader or distance convention that disagrees with the file would make every gap meaningless.
/// MTVRPTWR solutions are checked as multi-trip schedules (logistics::checkSchedule) and priced by
/// logistics::evaluateSchedule.
RoutingInstance loadRoutingInstance(
    const std::string& path, InstanceFormat format, const std::string& sol_path,
    logistics::SolomonDistance distances = logistics::SolomonDistance::TruncatedOneDecimal);
/// Every `.vrp` (CVRPLIB) or `.txt` (Solomon) file of a folder, sorted by name, each with the `.sol` of
/// the same stem when there is one. Throws core::InputError when the folder holds no instance.
std::vector<RoutingInstance> loadRoutingFolder(
    const std::string& dir, InstanceFormat format,
    logistics::SolomonDistance distances = logistics::SolomonDistance::TruncatedOneDecimal);

/// One routing run.
struct RoutingRun {
  std::string instance;
  std::size_t customers = 0;
  std::optional<double> best_known;
  std::string method;
  std::uint64_t seed = 0;
  logistics::VrpSolution solution;
  std::string check;              ///< logistics::checkSolution (empty: feasible)
  double gap_pct = 0.0;           ///< 100 (cost − best known) / best known, when known
  double cpu_seconds = 0.0;       ///< CPU time of the search thread
  double best_cpu_seconds = 0.0;  ///< HGS: when the returned solution was found
  std::int64_t iterations = 0;    ///< HGS iterations
  int restarts = 0;
  int vehicles_allowed = 0;  ///< Solomon fleet size (the router does not bound it; reported); MTVRPTWR: the bound
  int vehicles_used = 0;     ///< multi-trip: vehicles flying at least one trip
};

RoutingRun runRouting(const RoutingInstance& instance, const logistics::RouterSettings& settings);

/// One row per run:
/// instance,n,best_known,method,seed,cost,gap_pct,routes,cpu_s,best_cpu_s,iterations,restarts,feasible,
/// vehicles (multi-trip: vehicles flying; else empty),unserved (customers the fleet cannot serve).
std::string routingCsv(const std::vector<RoutingRun>& runs);
/// Per instance over its seeds: mean cost, mean gap with a 95 % Student-t interval, best gap, mean
/// CPU time; and the mean gap over all instances.
std::string routingMarkdown(const std::vector<RoutingRun>& runs);
nlohmann::json toJson(const RoutingRun& run);

}  // namespace gmaponet::delivery
