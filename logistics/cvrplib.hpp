#pragma once
/// @file CVRPLIB / TSPLIB95 capacitated instances (`.vrp`) and their solutions (`.sol`).

#include <string>
#include <vector>

#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

/// A parsed `.vrp` file. Node 0 is the depot (TSPLIB node 1).
struct CvrpInstance {
  std::string name;
  std::string edge_weight_type;                  ///< EUC_2D or EXPLICIT
  std::vector<std::pair<double, double>> coords; ///< per node when NODE_COORD_SECTION is given
  VrpProblem problem;                            ///< distances as TSPLIB defines them (EUC_2D: nearest integer)
};

/// Throws core::InputError naming the file and the line for anything malformed.
/// The dense distance matrix (8 bytes × DIMENSION²) is checked against the memory limit
/// (core/resource_limits.hpp) before it is allocated.
CvrpInstance readCvrplib(const std::string& path);
/// The same on text in memory; `source` names it in errors.
CvrpInstance parseCvrplib(const std::string& text, const std::string& source);

/// A `.sol` file: "Route #k: c1 c2 …" lines (customer ids = node number − 1, as in CVRPLIB) and "Cost N".
struct CvrpSolutionFile {
  std::vector<Route> routes;
  double cost = 0.0;
};
CvrpSolutionFile readCvrpSolution(const std::string& path);
CvrpSolutionFile parseCvrpSolution(const std::string& text, const std::string& source);

}  // namespace gmaponet::logistics
