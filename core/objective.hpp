#pragma once
/// @file The paper's delivery objective F (eq 32).

#include <vector>

#include "core/trajectory.hpp"
#include "core/uav.hpp"

namespace gmaponet::core {

/// The two terms of eq 32 and their sum.
struct ObjectiveTerms {
  double time_s = 0.0;   ///< "MTCR" term: Σ segment length / segment speed (plus hover time), seconds
  double energy = 0.0;   ///< "MEC" term: ρ · Σ load × segment length, seconds (ρ is in s/(kg·m))
  double total() const { return time_s + energy; }
};

/// Eq 32 on one flight: F = Σ_k g_k / v_k + ρ Σ_k ϑ g_k, with ϑ the trajectory's constant load.
ObjectiveTerms evaluateObjective(const Trajectory& trajectory, const UavParams& uav);

/// Eq 32 on a tour of several flights (legs), each with its own load — e.g. depot → customers → depot,
/// where the return leg carries the end load (0 when everything was delivered).
ObjectiveTerms evaluateObjective(const std::vector<Trajectory>& legs, const UavParams& uav);

}  // namespace gmaponet::core
