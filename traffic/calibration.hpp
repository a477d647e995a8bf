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
///
/// Directional sets (PredictionSettings::directional, the default). A mover's error is mostly along
/// its track (speed noise, stops) and leaves it only where it can turn, so an isotropic radius
/// grows every mover's box by its largest error in every axis. Instead each forecast class is
/// calibrated on its own (Mondrian conformal prediction, Vovk et al. 2005), an intent forecast
/// further split by whether a vertex of its intent lies within twice its announced progress of the
/// next k steps (a junction, where a mover can turn), and the error of a forecast whose nominal
/// step k moves (direction u) is split into its component along u and the largest axis component
/// across it. The set of step k is then [lo, hi] along u times a cross radius c: lo, hi and c are
/// the δ/4 and 1 − δ/4 quantiles of the along component and the 1 − δ/2 quantile of the cross one
/// (conformal ranks), so that by the union bound it holds the realised centre with probability
/// ≥ 1 − δ. A forecast that does not move (a
/// stationary prediction) keeps the isotropic radius of its class. A class with fewer than
/// 4 / δ errors takes the quantiles of its class without the junction split, then of every forecast
/// at constant velocity.
///
/// Beside the radii it keeps the signed errors themselves, per forecast class (traffic/prediction.hpp:
/// along the intent, non-conforming at constant velocity, any mover at constant velocity, a mover
/// without a measured velocity predicted to stay) and jointly over the steps 1 … kOffsetSteps: the
/// empirical distribution behind Prediction::moveRisk, the collision risk the safety layer minimises
/// where no move is certain.

#include <cstdint>
#include <vector>

#include "core/world.hpp"
#include "traffic/prediction.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::traffic {

/// Steps ahead the signed errors are kept for (the move and one step of its continuation).
constexpr int kOffsetSteps = 2;
/// Signed errors kept per class (evenly subsampled beyond this).
constexpr std::size_t kMaxOffsetSamples = 512;

/// The prediction set of one forecast class, junction flag and step (see the file comment).
struct PredictionSet {
  double along_lo_m = 0.0;  ///< lower end along the nominal direction (≤ 0 usually), metres
  double along_hi_m = 0.0;  ///< upper end along it, metres
  double cross_m = 0.0;     ///< largest axis offset across it, metres
  double iso_m = 0.0;       ///< largest axis offset of a forecast that does not move, metres
  std::size_t directed_samples = 0;    ///< errors behind along and cross
  std::size_t undirected_samples = 0;  ///< errors behind iso
};

/// The radii of one world and traffic model.
struct Calibration {
  double delta = 0.05;
  std::vector<double> intent_m;  ///< radius k steps ahead along the intent, k = 0 … guard (intent_m[0] = 0)
  std::vector<double> cv_m;      ///< the same at constant velocity
  std::size_t intent_samples = 0;  ///< errors per step behind intent_m
  std::size_t cv_samples = 0;
  /// Per forecast class, samples of realised − predicted centre at steps 1 … kOffsetSteps, one
  /// sample's kOffsetSteps offsets consecutive.
  std::vector<core::Vec3> offsets[kForecastClasses];
  /// Per class and step k = 1 … kOffsetSteps ([k − 1]), the largest axis offset among the samples.
  double max_offset_m[kForecastClasses][kOffsetSteps] = {};

  /// Directional sets: sets[class][junction][k], k = 0 … guard (sets[.][.][0] empty).
  std::vector<PredictionSet> sets[kForecastClasses][2];

  /// The radius k steps ahead (0 beyond the calibrated steps or k ≤ 0).
  double radius(bool intent, int k) const;
  /// The directional set of a class k steps ahead (an empty set beyond the calibrated steps or k ≤ 0).
  const PredictionSet& set(ForecastClass c, bool junction, int k) const;
  /// Number of offset samples of a class.
  std::size_t offsetSamples(ForecastClass c) const { return offsets[static_cast<int>(c)].size() / kOffsetSteps; }
  /// The offset of sample j of class c at step k (1 … kOffsetSteps).
  const core::Vec3& offset(ForecastClass c, std::size_t j, int k) const {
    return offsets[static_cast<int>(c)][j * kOffsetSteps + static_cast<std::size_t>(k - 1)];
  }
};

/// Prediction errors k = 1 … steps ahead, pooled over movers and steps.
struct PredictionErrors {
  std::vector<std::vector<double>> intent;  ///< [k − 1]: errors along the intent (conforming cooperative movers)
  std::vector<std::vector<double>> cv;      ///< [k − 1]: errors at constant velocity (every mover)
  /// Per forecast class, the signed errors at steps 1 … kOffsetSteps of each prediction made (one
  /// sample's offsets consecutive); Unmeasured: the displacement from where the mover was.
  std::vector<core::Vec3> offsets[kForecastClasses];
  /// [class][junction][k − 1]: the errors of directed forecasts, along and across (interleaved
  /// pairs), and the largest axis errors of forecasts that do not move.
  std::vector<std::vector<double>> directed[kForecastClasses][2];
  std::vector<std::vector<double>> undirected[kForecastClasses][2];
};

/// Whether a vertex of `nominal` (a predicted motion, time 0 = now) lies within twice its
/// progress of the next `k` steps: the junction flag of an intent forecast.
bool junctionAhead(const core::MovingObstacle& nominal, int k, double time_step_s);

/// The directed part of an error: its component along the unit direction u and the largest axis
/// component of the rest.
void splitError(const core::Vec3& error, const core::Vec3& u, double& along, double& cross);

/// Appends the errors of predicting `traffic`'s movers 1 … steps ahead, from every step at which the
/// prediction can be compared, to `out` (the signed offsets over kOffsetSteps steps, from every step
/// at which those can be compared). Conformance as the sensor judges it (tolerance in cells).
void collectErrors(const core::World& world, const Traffic& traffic, double conformance_tolerance_cells, int steps,
                   PredictionErrors& out);

/// The calibration of `world` under `deviation`: `rollouts` rollouts of `flight_steps` steps from
/// seeds derived from `seed`. Throws std::invalid_argument on invalid settings.
Calibration calibrate(const core::World& world, const DeviationSettings& deviation, const PredictionSettings& settings,
                      double conformance_tolerance_cells, int flight_steps, std::uint64_t seed, int rollouts = 4);

/// The ⌈(n + 1)(1 − δ)⌉-th smallest value (the largest when that exceeds n; 0 when empty).
double conformalQuantile(std::vector<double> values, double delta);

}  // namespace gmaponet::traffic
