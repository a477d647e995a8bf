#pragma once
/// @file The same trajectory NLP solved with NLopt, for comparison with Ipopt: by default SLSQP
/// (sequential quadratic programming, Kraft 1988; dense, O(n³) per iteration) on small problems and
/// AUGLAG_SPARSE (our augmented Lagrangian around NLopt's LD_LBFGS, O(nnz) per evaluation) beyond.

#include "opt/smoother.hpp"

namespace gmaponet::opt {

/// SmootherSettings::nlopt_algorithm: SLSQP up to nlopt_slsqp_max_waypoints, AUGLAG_SPARSE beyond.
inline constexpr const char* kNloptAuto = "auto";
/// Our augmented Lagrangian with sparse rows around NLopt's LD_LBFGS (opt/augmented_lagrangian.hpp).
inline constexpr const char* kSparseAugLag = "AUGLAG_SPARSE";

/// NLopt behind the Smoother interface: same variables, objective, constraints and exact gradients
/// as the Ipopt smoother. NLopt's own constrained algorithms take dense constraint gradients
/// (m × n per evaluation) and SLSQP is dense (O(n²) memory, O(n³) per iteration), so beyond
/// SmootherSettings::nlopt_slsqp_max_waypoints "auto" uses AUGLAG_SPARSE, whose evaluations work on
/// the sparse rows. The time budget is wall time (NLopt has no CPU clock); `iterations` counts
/// objective evaluations (budget: SmootherSettings::nlopt_max_evaluations).
class NloptSmoother : public Smoother {
 public:
  /// Throws std::invalid_argument for invalid settings or an unknown algorithm name.
  explicit NloptSmoother(SmootherSettings settings = {});

  std::string name() const override { return "nlopt"; }
  SmoothResult smooth(const core::World& world, const core::UavParams& uav, const SmoothQuery& query) override;
  const SmootherSettings& settings() const { return settings_; }
  /// The algorithm a problem of this many waypoints gets (resolves "auto").
  std::string algorithmFor(std::size_t waypoints) const;

 private:
  SmootherSettings settings_;
};

}  // namespace gmaponet::opt
