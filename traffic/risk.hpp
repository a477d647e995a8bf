#pragma once
/// @file The estimated collision risk of the UAV's next moves, from the calibrated prediction
/// errors: what the safety layer minimises where no move is certain (sim/shield.hpp).
///
/// The model: every known mover is where its forecast puts it (traffic/prediction.hpp) plus an
/// offset drawn from the empirical signed errors of its forecast class (traffic/calibration.hpp,
/// Calibration::offsets: one sample gives the offsets at steps 1 and 2 jointly), the movers
/// independent. A move meets a mover by core::moveCollidesWithMovers' rule (its arrival cells
/// covered at the arrival, or the two swapping cells). The risk of a move is the share of samples in
/// which it meets some mover: 1 − Π_i (1 − p_i). It is the plug-in estimate of the collision
/// probability under the traffic model's error distribution, as in sampling-based chance-constrained
/// planning (Blackmore, Ono & Williams 2011), with the samples the split-conformal radii come from.
///
/// The risks are computed once per decision for the 5 × 5 × 5 cells around the UAV: per mover and
/// sample, a bit mask of the cells its box covers at steps 0, 1 and 2, so that a move's test is a
/// few mask operations.

#include <cstdint>
#include <vector>

#include "core/grid_moves.hpp"
#include "core/voxel_grid.hpp"
#include "traffic/prediction.hpp"

namespace gmaponet::traffic {

/// Collision risks of moves that start within one cell of `centre`, over the next two steps.
class LocalRisk {
 public:
  /// `prediction` must outlive this object. Without a risk model (Prediction::hasRiskModel false)
  /// every risk is 0 or 1: whether the nominal occupancy forbids the move.
  LocalRisk(const Prediction& prediction, const core::Cell& centre);

  /// The estimated probability that the move `from` → from + m, flown from step `step` − 1 to
  /// `step`, meets a known mover. `from` within one cell of the centre (every axis), `step` 1 or 2.
  /// Throws std::invalid_argument otherwise. `cap` (≤ 1): once the risk is known to reach it, the
  /// count stops and some value ≥ cap is returned (a comparison against a best-so-far needs no more).
  double moveRisk(const core::Cell& from, const core::Move& m, int step, double cap = 2.0) const;

 private:
  __extension__ typedef unsigned __int128 Mask;  ///< one bit per cell of the 5 × 5 × 5 neighbourhood
  struct Near {
    std::size_t samples = 0;
    std::vector<Mask> cover;  ///< [time t = 0, 1, 2][sample]: cells covered at step t
  };
  Mask bit(const core::Cell& c) const;  ///< the cell's bit (0 outside the neighbourhood)

  const Prediction* prediction_;
  core::Cell centre_;
  std::vector<Near> near_;  ///< the movers that can come near, with the model
};

}  // namespace gmaponet::traffic
