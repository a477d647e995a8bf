#include "logistics/route_segment.hpp"

namespace gmaponet::logistics {

SegmentAlgebra::SegmentAlgebra(const VrpProblem& problem)
    : problem_(&problem),
      stride_(problem.demand.size()),
      inv_speed_(1.0 / problem.cost.speed_mps),
      capacity_(problem.capacity),
      max_distance_(problem.max_route_distance),
      linear_(1.0 / problem.cost.speed_mps + problem.cost.energy_coeff * problem.cost.return_load),
      windows_(problem.hasTimeWindows()),
      deadlines_(problem.hasDeadlines()),
      releases_(problem.hasReleaseDates()),
      distance_only_(problem.cost.energy_coeff == 0.0 && !problem.timed()) {
  const std::size_t n = problem.demand.size();
  nodes_.resize(n);
  dist_.resize(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) dist_[i * n + j] = problem.distance[i][j];
    RouteSegment& s = nodes_[i];
    s.first = s.last = static_cast<int>(i);
    s.load = problem.demand[i];
    s.duration = problem.serviceOf(static_cast<int>(i));
    const TimeWindow w = problem.windowOf(static_cast<int>(i));
    s.earliest = w.earliest;
    s.latest = w.latest;
    if (i > 0) s.release = problem.releaseOf(static_cast<int>(i));
  }
}

}  // namespace gmaponet::logistics
