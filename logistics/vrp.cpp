#include "logistics/vrp.hpp"

#include <cmath>
#include <stdexcept>

namespace gmaponet::logistics {

void VrpProblem::validate() const {
  const std::size_t n = demand.size();
  if (n < 2) throw std::invalid_argument("vrp: needs a depot and at least one customer");
  if (distance.size() != n) throw std::invalid_argument("vrp: distance matrix and demands differ in size");
  for (const auto& row : distance) {
    if (row.size() != n) throw std::invalid_argument("vrp: distance matrix is not square");
    for (double d : row) {
      if (!(d >= 0.0) || !std::isfinite(d)) throw std::invalid_argument("vrp: distances must be finite and >= 0");
    }
  }
  if (!(capacity > 0.0)) throw std::invalid_argument("vrp: capacity must be > 0");
  if (demand[0] != 0.0) throw std::invalid_argument("vrp: the depot has no demand");
  for (std::size_t i = 1; i < n; ++i) {
    if (!(demand[i] >= 0.0)) throw std::invalid_argument("vrp: demand of customer " + std::to_string(i) + " is negative");
    if (demand[i] > capacity) {
      throw std::invalid_argument("vrp: demand of customer " + std::to_string(i) + " exceeds the capacity");
    }
    if (distance[0][i] + distance[i][0] > max_route_distance) {
      throw std::invalid_argument("vrp: customer " + std::to_string(i) + " is out of range (depot-customer-depot " +
                                  "exceeds the route distance limit)");
    }
  }
  if (!(cost.speed_mps > 0.0)) throw std::invalid_argument("vrp: cost.speed_mps must be > 0");
  if (!(cost.energy_coeff >= 0.0)) throw std::invalid_argument("vrp: cost.energy_coeff must be >= 0");
}

double routeDistance(const VrpProblem& p, const Route& route) {
  double d = 0.0;
  int prev = 0;
  for (int c : route) {
    d += p.distance[static_cast<std::size_t>(prev)][static_cast<std::size_t>(c)];
    prev = c;
  }
  return d + p.distance[static_cast<std::size_t>(prev)][0];
}

double routeLoad(const VrpProblem& p, const Route& route) {
  double load = 0.0;
  for (int c : route) load += p.demand[static_cast<std::size_t>(c)];
  return load;
}

double routeCost(const VrpProblem& p, const Route& route) {
  if (route.empty()) return 0.0;
  double on_board = routeLoad(p, route) + p.cost.return_load;
  double time = 0.0;
  double energy = 0.0;
  int prev = 0;
  for (int c : route) {
    const double g = p.distance[static_cast<std::size_t>(prev)][static_cast<std::size_t>(c)];
    time += g / p.cost.speed_mps;
    energy += on_board * g;
    on_board -= p.demand[static_cast<std::size_t>(c)];
    prev = c;
  }
  const double back = p.distance[static_cast<std::size_t>(prev)][0];
  time += back / p.cost.speed_mps;
  energy += p.cost.return_load * back;
  return time + p.cost.energy_coeff * energy;
}

double solutionCost(const VrpProblem& p, const std::vector<Route>& routes) {
  double sum = 0.0;
  for (const auto& r : routes) sum += routeCost(p, r);
  return sum;
}

std::string checkSolution(const VrpProblem& p, const VrpSolution& s) {
  std::vector<int> seen(p.demand.size(), 0);
  for (std::size_t r = 0; r < s.routes.size(); ++r) {
    for (int c : s.routes[r]) {
      if (c < 1 || static_cast<std::size_t>(c) >= p.demand.size()) {
        return "route " + std::to_string(r) + " visits unknown node " + std::to_string(c);
      }
      if (seen[static_cast<std::size_t>(c)]++) return "customer " + std::to_string(c) + " is served twice";
    }
    if (routeLoad(p, s.routes[r]) > p.capacity + 1e-9) return "route " + std::to_string(r) + " exceeds the capacity";
    if (routeDistance(p, s.routes[r]) > p.max_route_distance + 1e-9) {
      return "route " + std::to_string(r) + " exceeds the route distance limit";
    }
  }
  for (std::size_t c = 1; c < seen.size(); ++c) {
    if (!seen[c]) return "customer " + std::to_string(c) + " is not served";
  }
  return {};
}

}  // namespace gmaponet::logistics
