#pragma once
/// @file The same trajectory NLP solved by a gradient-based NLopt algorithm (SLSQP by default:
/// sequential quadratic programming, Kraft 1988), for comparison with Ipopt.

#include "opt/smoother.hpp"

namespace gmaponet::opt {

/// NLopt behind the Smoother interface: same variables, objective, constraints and exact gradients
/// as the Ipopt smoother; NLopt takes dense constraint gradients and builds its own quasi-Newton
/// Hessian, so its cost grows much faster with the path length (SLSQP is dense: O(n²) memory,
/// O(n³) per iteration). The time budget is wall time (NLopt has no CPU clock); `iterations` counts
/// objective evaluations.
class NloptSmoother : public Smoother {
 public:
  /// Throws std::invalid_argument for invalid settings or an unknown algorithm name.
  explicit NloptSmoother(SmootherSettings settings = {});

  std::string name() const override { return "nlopt"; }
  SmoothResult smooth(const core::World& world, const core::UavParams& uav, const SmoothQuery& query) override;
  const SmootherSettings& settings() const { return settings_; }

 private:
  SmootherSettings settings_;
};

}  // namespace gmaponet::opt
