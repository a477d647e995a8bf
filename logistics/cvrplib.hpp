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
CvrpInstance readCvrplib(const std::string& path);

/// A `.sol` file: "Route #k: c1 c2 …" lines (customer ids = node number − 1, as in CVRPLIB) and "Cost N".
struct CvrpSolutionFile {
  std::vector<Route> routes;
  double cost = 0.0;
};
CvrpSolutionFile readCvrpSolution(const std::string& path);

}  // namespace gmaponet::logistics
