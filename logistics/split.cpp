#include "logistics/split.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace gmaponet::logistics {

SplitResult splitGiantTour(const SegmentAlgebra& algebra, const std::vector<int>& tour, const Penalties& penalties,
                           double max_load_factor) {
  const VrpProblem& p = algebra.problem();
  const std::size_t n = tour.size();
  for (int c : tour) {
    if (c < 1 || static_cast<std::size_t>(c) > p.customers())
      throw std::invalid_argument("split: tour holds a non-customer id");
  }
  const double load_limit = max_load_factor * p.capacity;
  std::vector<double> best(n + 1, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> from(n + 1, 0);
  best[0] = 0.0;
  const RouteState depot = algebra.start();
  for (std::size_t i = 0; i < n; ++i) {
    RouteState s = depot;
    for (std::size_t j = i; j < n; ++j) {
      s = algebra.push(s, tour[j]);
      if (j > i && s.segment.load > load_limit) break;  // one customer per route is always allowed
      const double c = best[i] + algebra.penalisedCost(algebra.push(s, 0), penalties);
      if (c < best[j + 1]) {
        best[j + 1] = c;
        from[j + 1] = i;
      }
    }
  }
  SplitResult r;
  r.penalised_cost = best[n];
  for (std::size_t j = n; j > 0; j = from[j])
    r.routes.emplace_back(tour.begin() + static_cast<std::ptrdiff_t>(from[j]),
                          tour.begin() + static_cast<std::ptrdiff_t>(j));
  std::reverse(r.routes.begin(), r.routes.end());
  return r;
}

}  // namespace gmaponet::logistics
