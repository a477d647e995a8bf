#pragma once
/// @file CVRPLIB / TSPLIB95 capacitated instances (`.vrp`) and their solutions (`.sol`).

#include <string>
#include <vector>

#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

/// A parsed `.vrp` file. Node 0 is the depot (TSPLIB node 1).
struct CvrpInstance {
  std::string name;
  std::string edge_weight_type;                   ///< EUC_2D or EXPLICIT
  std::vector<std::pair<double, double>> coords;  ///< per node when NODE_COORD_SECTION is given
  VrpProblem problem;                             ///< distances as TSPLIB defines them (EUC_2D: nearest integer)
};

/// Throws core::InputError naming the file and the line (or section) for anything malformed, and for
/// a DIMENSION above kMaxVrpNodes or whose dense distance matrix (8 bytes × DIMENSION²) is above the
/// memory limit (core/resource_limits.hpp), before allocating anything of that size.
CvrpInstance readCvrplib(const std::string& path);
/// The same on text in memory; `source` names it in errors.
CvrpInstance parseCvrplib(const std::string& text, const std::string& source);

/// A `.sol` file: "Route #k: c1 c2 …" lines (customer ids = node number − 1, as in CVRPLIB; Solomon
/// files use the same form with their customer numbers) and "Cost N".
struct CvrpSolutionFile {
  std::vector<Route> routes;
  double cost = 0.0;
};
/// Throws core::InputError naming the file and the line.
CvrpSolutionFile readCvrpSolution(const std::string& path);
CvrpSolutionFile parseCvrpSolution(const std::string& text, const std::string& source);

/// The same format: "Route #1: …" per non-empty route, then "Cost N".
std::string formatCvrpSolution(const std::vector<Route>& routes, double cost);
/// A cost as CVRPLIB writes it: an integer when it is one, else up to six decimals.
std::string formatCost(double cost);

}  // namespace gmaponet::logistics
