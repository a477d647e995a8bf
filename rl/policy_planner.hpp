#pragma once
/// @file The trained policy as a core::Planner ("gmaponet"): a greedy rollout, compressed to waypoints.

#include <string>

#include "core/planner.hpp"
#include "rl/policy.hpp"

namespace gmaponet::rl {

/// Rolls the policy out greedily from the query's start (moving obstacles evaluated from its start
/// time), under the environment rules the policy was trained with. Success when it reaches the
/// goal: `cells` holds one cell per step (hovering repeats the cell), `waypoints_m` keeps the turns
/// (core::turnIndices) and `times_s` the step times (t0 + k · world.timeStep()). NoPath when the
/// rollout ends on a collision or at the step limit, or when the goal is statically unreachable.
class PolicyPlanner : public core::Planner {
 public:
  /// With `shield`, the rollout vetoes moves into moving obstacles (RolloutOptions::shield); the
  /// planner is then named gmaponet_shield.
  explicit PolicyPlanner(Policy policy, bool shield = false) : policy_(std::move(policy)), shield_(shield) {}

  std::string name() const override { return shield_ ? "gmaponet_shield" : "gmaponet"; }
  core::PlanResult plan(const core::World& world, const core::PlanQuery& query) override;
  const Policy& policy() const { return policy_; }

 private:
  Policy policy_;
  bool shield_ = false;
};

}  // namespace gmaponet::rl
