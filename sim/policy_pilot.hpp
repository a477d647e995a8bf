#pragma once
/// @file The learned policy in the closed loop: one decision per step (sim/pilots.hpp).

#include <optional>

#include "rl/geodesic.hpp"
#include "rl/policy.hpp"
#include "sim/pilot.hpp"

namespace gmaponet::sim {

/// `gmaponet` / `gmaponet_shield`: rl::Policy::decide on the predicted world at every step.
class PolicyPilot : public Pilot {
 public:
  PolicyPilot(rl::Policy policy, bool shield) : policy_(std::move(policy)), shield_(shield) {}

  std::string name() const override { return shield_ ? "gmaponet_shield" : "gmaponet"; }
  void reset() override { field_.reset(); }
  void preflight(const PilotInput& input) override;
  PilotDecision decide(const PilotInput& input) override;
  const rl::Policy& policy() const { return policy_; }

 private:
  rl::Policy policy_;
  bool shield_;
  std::optional<rl::GeodesicField> field_;  ///< over the known static map, towards the goal
};

}  // namespace gmaponet::sim
