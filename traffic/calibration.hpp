#pragma once
/// @file Calibrated prediction radii: split-conformal quantiles of prediction errors on seeded
/// rollouts of the traffic model (Vovk, Gammerman & Shafer 2005; Lei et al. 2018).
///
/// The UAV's operator knows the traffic model (traffic/traffic.hpp: its deviation settings), not the
/// episode's random numbers. Before a flight, `rollouts` traffic rollouts of the world are simulated
/// from seeds of their own (never an episode's), and every mover at every step is predicted as the
/// loop would predict it: along its intent while its conformance monitor says it conforms
/// (cooperative movers), and at constant velocity (every mover: the model of silent and
/// non-conforming movers). The error of a prediction k steps ahead is the largest axis offset
/// |realised − predicted|∞ (a box grown by r in every axis contains the realised box exactly when
/// it is ≤ r). The radius of step k is the ⌈(n + 1)(1 − δ)⌉-th smallest of the n errors: on
/// exchangeable data it covers a new error with probability ≥ 1 − δ. Errors of one rollout are
/// correlated in time, so the guarantee is the empirical one the tests check on held-out traffic.

#include <cstdint>
#include <vector>

#include "core/world.hpp"
#include "traffic/prediction.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::traffic {

/// The radii of one world and traffic model.
struct Calibration {
  double delta = 0.05;
  std::vector<double> intent_m;  ///< radius k steps ahead along the intent, k = 0 … guard (intent_m[0] = 0)
  std::vector<double> cv_m;      ///< the same at constant velocity
  std::size_t intent_samples = 0;  ///< errors per step behind intent_m
  std::size_t cv_samples = 0;

  /// The radius k steps ahead (0 beyond the calibrated steps or k ≤ 0).
  double radius(bool intent, int k) const;
};

/// Prediction errors k = 1 … steps ahead, pooled over movers and steps.
struct PredictionErrors {
  std::vector<std::vector<double>> intent;  ///< [k − 1]: errors along the intent (conforming cooperative movers)
  std::vector<std::vector<double>> cv;      ///< [k − 1]: errors at constant velocity (every mover)
};

/// Appends the errors of predicting `traffic`'s movers 1 … steps ahead, from every step at which the
/// prediction can be compared, to `out`. Conformance as the sensor judges it (tolerance in cells).
void collectErrors(const core::World& world, const Traffic& traffic, double conformance_tolerance_cells, int steps,
                   PredictionErrors& out);

/// The calibration of `world` under `deviation`: `rollouts` rollouts of `flight_steps` steps from
/// seeds derived from `seed`. Throws std::invalid_argument on invalid settings.
Calibration calibrate(const core::World& world, const DeviationSettings& deviation, const PredictionSettings& settings,
                      double conformance_tolerance_cells, int flight_steps, std::uint64_t seed, int rollouts = 4);

/// The ⌈(n + 1)(1 − δ)⌉-th smallest value (the largest when that exceeds n; 0 when empty).
double conformalQuantile(std::vector<double> values, double delta);

}  // namespace gmaponet::traffic
