#pragma once
/// @file Capacitated routing problems: customers with loads served from one depot by vehicles that
/// fly out and back, minimising either distance (classic CVRP) or the paper's objective F (eq 32).

#include <limits>
#include <string>
#include <vector>

namespace gmaponet::logistics {

/// How a route is priced.
struct RouteCostModel {
  /// Cruise speed, m/s: the time term of eq 32 is distance / speed (1 turns time into distance).
  double speed_mps = 1.0;
  /// ρ of eq 32 in cost units per (load unit × distance unit); 0 gives the classic CVRP cost.
  double energy_coeff = 0.0;
  /// Load still on board when the vehicle returns (eq 32's end load ϑ_{i,n_i}; 0 when all is delivered).
  double return_load = 0.0;
};

/// A routing problem over nodes 0 … n: node 0 is the depot, 1 … n the customers.
struct VrpProblem {
  std::string name;
  std::vector<std::vector<double>> distance;  ///< (n+1)×(n+1), distance[i][j] from node i to node j
  std::vector<double> demand;                 ///< n+1 loads, demand[0] = 0
  double capacity = 0.0;                      ///< largest total load of one route
  double max_route_distance = std::numeric_limits<double>::infinity();  ///< e.g. range from T_max (eq 36)
  RouteCostModel cost;

  std::size_t customers() const { return demand.empty() ? 0 : demand.size() - 1; }
  /// Throws std::invalid_argument when sizes disagree, a demand exceeds the capacity, or a distance is negative.
  void validate() const;
};

/// A route is the customers of one sortie in visiting order (depot implied at both ends).
using Route = std::vector<int>;

/// A set of routes serving every customer once.
struct VrpSolution {
  std::vector<Route> routes;
  double cost = 0.0;  ///< Σ routeCost
};

/// Eq 32 for one sortie: Σ_legs g / v + ρ Σ_legs ϑ_leg g, where the load ϑ on a leg is what is still on
/// board (the route's total demand minus what was delivered so far; the return leg carries
/// `cost.return_load`). With the default model this is the route's length.
double routeCost(const VrpProblem& problem, const Route& route);
/// Length of a sortie, depot to depot.
double routeDistance(const VrpProblem& problem, const Route& route);
double routeLoad(const VrpProblem& problem, const Route& route);

/// Empty when the solution is feasible; else one sentence saying what is wrong (a customer missing or
/// served twice, a route over capacity or over the distance limit).
std::string checkSolution(const VrpProblem& problem, const VrpSolution& solution);

/// Σ routeCost over the routes.
double solutionCost(const VrpProblem& problem, const std::vector<Route>& routes);

}  // namespace gmaponet::logistics
