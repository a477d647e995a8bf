#pragma once
/// @file Split: the optimal cutting of a giant tour (all customers in one sequence, no depot) into
/// routes that keep the tour's order (Beasley 1983; Prins 2004, "A simple and effective evolutionary
/// algorithm for the vehicle routing problem", Computers & OR 31(12)).
///
/// Bellman's recursion over the acyclic graph whose arc (i, j) is the route tour[i..j-1]:
/// p[j] = min_i p[i] + c(tour[i..j-1]). Each route is extended one customer at a time from its start,
/// so c is priced exactly for every cost model (eq 32, windows, deadlines) in O(1) per extension, and
/// a route stops growing once its load passes `max_load_factor` × capacity: O(n · B) for routes of at
/// most B customers. c is the penalised cost (SegmentAlgebra::penalisedCost), so capacity, time windows
/// and the distance limit are soft: the best cut under the given penalties is returned.

#include <vector>

#include "logistics/route_segment.hpp"

namespace gmaponet::logistics {

struct SplitResult {
  std::vector<Route> routes;
  double penalised_cost = 0.0;
};

/// Throws std::invalid_argument when `tour` is not a sequence of customer ids.
SplitResult splitGiantTour(const SegmentAlgebra& algebra, const std::vector<int>& tour, const Penalties& penalties,
                           double max_load_factor = 1.5);

}  // namespace gmaponet::logistics
