#pragma once
/// @file Routing for VrpProblem: the hybrid genetic search (hgs.hpp, the default) or a fast
/// construction.
///
/// Construction: Clarke & Wright savings (1964) with the Altinel & Öncan (2005) shape parameters,
/// several seeded restarts drawing (λ, μ) at random. Improvement: local search (intra-route 2-opt and
/// relocation, inter-route relocate and swap, first improvement until no move improves), then an
/// iterated local search with ruin-and-recreate (Schrimpf et al. 2000): remove a few random or
/// neighbouring customers, re-insert each at its cheapest feasible place, improve, and accept under a
/// simulated-annealing threshold. Every move is priced with routeCost(), so the same search minimises
/// distance (CVRP), the paper's objective (eq 32) or eq 32 with timeliness, and keeps time windows.

#include <cstdint>
#include <string>

#include "logistics/hgs.hpp"
#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

enum class RouterMethod {
  Hgs,           ///< hybrid genetic search (hgs.hpp)
  Construction,  ///< savings restarts + local search + ruin-and-recreate (this file)
};
std::string toString(RouterMethod method);
/// "hgs" or "construction"; throws std::invalid_argument otherwise.
RouterMethod routerMethodFromString(const std::string& name);

/// HgsSettings with the embedded stopping rule of RouterSettings (2000 iterations without improvement).
HgsSettings embeddedHgs();

/// Router options.
struct RouterSettings {
  RouterMethod method = RouterMethod::Hgs;
  std::uint64_t seed = 1;  ///< seeds either method (hgs.seed is overridden by it)
  /// With method Hgs. One change from HgsSettings' defaults (Vidal 2022's, which `gmaponet route`
  /// keeps): the search stops after 2000 iterations without improvement instead of 20000, so that
  /// `solve` routes a delivery of up to ~100 customers in seconds (the small CVRPLIB optima are reached
  /// within 500, hgs_test.cpp).
  HgsSettings hgs = embeddedHgs();
  // With method Construction:
  int restarts = 32;                ///< savings constructions with random (λ, μ); the first uses λ = 1, μ = 0
  int max_passes = 200;             ///< local-search passes per restart
  int ruin_iterations = 3000;       ///< ruin-and-recreate iterations after the restarts (0: none)
  double start_temperature = 0.01;  ///< initial acceptance threshold as a fraction of the cost

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Best solution found; always feasible (every customer served, capacity, distance limit and time
/// windows kept) because each customer alone is a feasible route (VrpProblem::validate checks that).
/// Multi-trip problems: the routes are trips on at most `max_vehicles` vehicles (`vehicles`), and a
/// customer the fleet cannot serve in time is left out and listed in `unserved`.
VrpSolution solveVrp(const VrpProblem& problem, const RouterSettings& settings = {});

/// Improves routes in place with the construction's local search alone.
void improveRoutes(const VrpProblem& problem, std::vector<Route>& routes, int max_passes);

}  // namespace gmaponet::logistics
