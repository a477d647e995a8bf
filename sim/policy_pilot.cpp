#include "sim/policy_pilot.hpp"

#include "core/reachability.hpp"

namespace gmaponet::sim {

void PolicyPilot::preflight(const PilotInput& in) {
  // The paper observation reads no geodesic field; the full one needs it over the known map.
  if (policy_.config().env.observation.mode == rl::ObservationMode::Full) {
    field_.emplace(in.world->grid(), in.goal, policy_.config().connectivity);
  }
}

PilotDecision PolicyPilot::decide(const PilotInput& in) {
  const core::World& world = *in.world;
  const bool full = policy_.config().env.observation.mode == rl::ObservationMode::Full;
  if (full && (!field_ || in.map_changed || field_->goal() != in.goal)) {
    field_.emplace(world.grid(), in.goal, policy_.config().connectivity);
  }
  core::MoverTimeline& movers = occupancy(in);
  rl::DecisionState state;
  state.world = &world;
  state.field = full ? &*field_ : nullptr;
  state.agent = in.agent;
  state.goal = in.goal;
  state.step = in.step;
  state.start_time_s = -in.step * world.timeStep();  // the predicted world's clock starts now
  rl::RolloutOptions options;
  options.shield = shield_;
  const rl::PolicyDecision d = policy_.decide(state, movers, options);
  PilotDecision out;
  out.keep = false;
  out.replanned = true;
  out.vetoed = d.shield_override;
  out.plan = {in.agent, core::Cell{in.agent.x + d.move.dx, in.agent.y + d.move.dy, in.agent.z + d.move.dz}};
  return out;
}

}  // namespace gmaponet::sim
