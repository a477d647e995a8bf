#include "core/objective.hpp"

namespace gmaponet::core {

ObjectiveTerms evaluateObjective(const Trajectory& trajectory, const UavParams& uav) {
  ObjectiveTerms terms;
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i) {
    const double g = trajectory.segmentLength(i);
    terms.time_s += trajectory.isHover(i) ? trajectory.times_s[i + 1] - trajectory.times_s[i]
                                          : g / trajectory.speeds_mps[i];
    terms.energy += uav.energy_coeff * trajectory.load_kg * g;
  }
  return terms;
}

ObjectiveTerms evaluateObjective(const std::vector<Trajectory>& legs, const UavParams& uav) {
  ObjectiveTerms sum;
  for (const auto& leg : legs) {
    const ObjectiveTerms t = evaluateObjective(leg, uav);
    sum.time_s += t.time_s;
    sum.energy += t.energy;
  }
  return sum;
}

}  // namespace gmaponet::core
