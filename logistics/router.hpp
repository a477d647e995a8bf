#pragma once
/// @file Route construction and improvement for VrpProblem.
///
/// Construction: Clarke & Wright savings (1964) with the Altinel & Öncan (2005) shape parameters,
/// several seeded restarts drawing (λ, μ) at random. Improvement: local search (intra-route 2-opt and
/// relocation, inter-route relocate and swap, first improvement until no move improves), then an
/// iterated local search with ruin-and-recreate (Schrimpf et al. 2000): remove a few random or
/// neighbouring customers, re-insert each at its cheapest feasible place, improve, and accept under a
/// simulated-annealing threshold. Every move is priced with routeCost(), so the same search minimises
/// distance (CVRP) or the paper's objective (eq 32).

#include <cstdint>

#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

/// Router options.
struct RouterSettings {
  int restarts = 32;         ///< savings constructions with random (λ, μ); the first uses λ = 1, μ = 0
  std::uint64_t seed = 1;
  int max_passes = 200;      ///< local-search passes per restart
  int ruin_iterations = 3000;  ///< ruin-and-recreate iterations after the restarts (0: none)
  double start_temperature = 0.01;  ///< initial acceptance threshold as a fraction of the cost

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Best solution found; always feasible (every customer served, capacity and distance limits kept)
/// because each customer alone is a feasible route (VrpProblem::validate checks that).
VrpSolution solveVrp(const VrpProblem& problem, const RouterSettings& settings = {});

/// Improves routes in place with the local search alone (used by tests and after external construction).
void improveRoutes(const VrpProblem& problem, std::vector<Route>& routes, int max_passes);

}  // namespace gmaponet::logistics
