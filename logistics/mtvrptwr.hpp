#pragma once
/// @file VRPLIB instances of TYPE MTVRPTWR (multi-trip VRP with time windows and release dates, the
/// form of the Yang 2023 / 2024 instances as PyVRP's instance collection publishes them) and their
/// solutions.
///
/// An instance: NAME, TYPE: MTVRPTWR, EDGE_WEIGHT_TYPE: EUC_2D, DIMENSION (nodes, depot included),
/// VEHICLES (the fleet), CAPACITY (per trip), SERVICE_TIME (every customer), then NODE_COORD_SECTION,
/// DEMAND_SECTION, TIME_WINDOW_SECTION, RELEASE_TIME_SECTION, VEHICLES_RELOAD_DEPOT_SECTION (each
/// vehicle reloads at depot 1), DEPOT_SECTION (1), EOF. Node 1 is the depot.
///
/// Units follow the DIMACS convention the instances' optima use: every distance is the Euclidean
/// distance truncated to one decimal and durations likewise, kept here as integers in tenths (⌊10 d⌋,
/// and 10 × every time of the file), so that costs are the integers of the `.sol` files. Travel time
/// equals distance; the cost is the total distance. No turnaround between trips.
///
/// A solution: one "Route #k: …" line per vehicle, customer ids as node number − 1, a 0 inside a
/// route being a reload at the depot (the end of one trip and the start of the next), then
/// "Cost: N" (an "Optimal: True|False" line may follow).

#include <string>

#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

/// Scale of the DIMACS convention: times and distances in tenths of the file's unit.
inline constexpr double kDimacsScale = 10.0;

/// A parsed MTVRPTWR instance.
struct MultiTripInstance {
  std::string name;
  int vehicles = 0;    ///< VEHICLES: the fleet size (problem.max_vehicles)
  VrpProblem problem;  ///< multi_trip, windows, service times and release dates in tenths, speed 1
};

/// Throws core::InputError naming the file and the field or line for anything malformed: a TYPE other
/// than MTVRPTWR, a missing section or node, a reload depot other than node 1, a customer no vehicle
/// can serve alone.
MultiTripInstance readMtvrptwr(const std::string& path);
/// The same on text in memory; `source` names it in errors.
MultiTripInstance parseMtvrptwr(const std::string& text, const std::string& source);

/// A solution file: routes are trips, `vehicles` lists each route line's trips in order.
struct MultiTripSolutionFile {
  VrpSolution solution;  ///< routes, vehicles and the stated cost
  bool optimal = false;  ///< "Optimal: True"
};
/// Throws core::InputError naming the file and the line (an empty trip, a non-integer id, no Cost).
MultiTripSolutionFile readMultiTripSolution(const std::string& path);
MultiTripSolutionFile parseMultiTripSolution(const std::string& text, const std::string& source);

/// The same form: "Route #k: …" per vehicle with 0 between its trips, then "Cost: N".
std::string formatMultiTripSolution(const VrpSolution& solution);

}  // namespace gmaponet::logistics
