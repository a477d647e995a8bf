// The directional prediction sets of `safe` and the estimated collision risk of the UAV's moves.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/reachability.hpp"
#include "traffic/calibration.hpp"
#include "traffic/prediction.hpp"
#include "traffic/risk.hpp"
#include "traffic/sensing.hpp"
#include "traffic/traffic.hpp"
#include "tests/traffic/traffic_test_util.hpp"

namespace gmaponet::traffic {
namespace {

using core::Cell;
using core::Vec3;

using test::everywhere;
using test::scenario;

bool inSet(const PredictionSet& s, double along, double cross) {
  return along >= s.along_lo_m && along <= s.along_hi_m && cross <= s.cross_m;
}

// Each class's directional set, calibrated on rollouts, holds at least 1 − δ of the errors of
// held-out traffic (other seeds), within 2 percentage points, at every calibrated step, for every
// class and junction flag calibrated on its own errors; the sets of forecasts that do not move
// likewise.
TEST(DirectionalSets, EachClassCoversHeldOutTraffic) {
  for (double delta : {0.05, 0.2}) {
    for (std::uint64_t seed : {7u, 8u}) {
      const core::Scenario sc = scenario(24, 24, 6, 40, seed);
      const DeviationSettings dev = DeviationSettings::fromLevel(1.0, 0.2);
      PredictionSettings ps;
      ps.delta = delta;
      ps.guard_steps = 2;
      const int steps = 120;
      const Calibration c = calibrate(sc.world, dev, ps, 0.5, steps, seed, 4);
      PredictionErrors held;
      for (std::uint64_t s = 0; s < 4; ++s) {
        collectErrors(sc.world, simulateTraffic(sc.world, dev, steps + ps.guard_steps, 5000 + s), 0.5,
                      ps.guard_steps, held);
      }
      int checked = 0;
      for (int cls = 0; cls < kForecastClasses; ++cls) {
        for (int j = 0; j < 2; ++j) {
          for (int k = 1; k <= ps.guard_steps; ++k) {
            const PredictionSet& set = c.set(static_cast<ForecastClass>(cls), j == 1, k);
            const auto& dir = held.directed[cls][j];
            const auto& und = held.undirected[cls][j];
            const auto kk = static_cast<std::size_t>(k - 1);
            const std::size_t n_dir = kk < dir.size() ? dir[kk].size() / 2 : 0;
            // Only where the class had enough errors of its own (else its set is a coarser pool's).
            if (n_dir >= 2000 && set.directed_samples >= 2000) {
              std::size_t in = 0;
              for (std::size_t i = 0; i < n_dir; ++i) in += inSet(set, dir[kk][2 * i], dir[kk][2 * i + 1]) ? 1 : 0;
              EXPECT_GE(static_cast<double>(in) / n_dir, 1.0 - delta - 0.02)
                  << "delta " << delta << " seed " << seed << " class " << cls << " junction " << j << " k " << k;
              ++checked;
            }
            const std::size_t n_und = kk < und.size() ? und[kk].size() : 0;
            if (n_und >= 2000 && set.undirected_samples >= 2000) {
              const double covered =
                  static_cast<double>(std::count_if(und[kk].begin(), und[kk].end(),
                                                    [&](double x) { return x <= set.iso_m; })) /
                  n_und;
              EXPECT_GE(covered, 1.0 - delta - 0.02) << "iso class " << cls << " k " << k;
              ++checked;
            }
          }
        }
      }
      EXPECT_GE(checked, 8);
      // Away from junctions a conforming mover errs mostly along its track: the set across it is
      // narrower than the isotropic radius of the same model.
      EXPECT_LT(c.set(ForecastClass::Intent, false, 1).cross_m, c.radius(true, 1));
    }
  }
}

// The box of a directional set: [lo, hi] along the nominal direction, the cross radius on the
// other axes only; a forecast that does not move gets the isotropic radius; the junction flag of an
// intent forecast picks its set.
TEST(DirectionalSets, TheBoxIsTheSetAlongAndAcrossTheTrack) {
  const core::VoxelGrid g(30, 20, 1, 10.0);
  core::MovingObstacle route;
  route.waypoints_m = {Vec3(55, 55, 5), Vec3(255, 55, 5)};
  route.speed_mps = 10.0;
  route.half_extent_m = Vec3::Constant(4.5);
  Calibration c;
  c.intent_m = {0.0, 50.0};
  c.cv_m = {0.0, 50.0};
  for (auto& per_class : c.sets) {
    for (auto& v : per_class) v.assign(2, PredictionSet{});
  }
  c.sets[static_cast<int>(ForecastClass::Intent)][0][1] = {-8.0, 3.0, 2.0, 7.0, 100, 100};
  c.sets[static_cast<int>(ForecastClass::Intent)][1][1] = {-8.0, 3.0, 12.0, 7.0, 100, 100};
  c.sets[static_cast<int>(ForecastClass::ConstantVelocity)][0][1] = {-1.0, 1.0, 1.0, 6.0, 100, 100};
  PredictionSettings ps;  // safe, directional, guard 1
  // Mid-route, moving +x: no vertex within twice the next step's progress.
  MoverEstimate mid{0, Vec3(105, 55, 5), Vec3(10, 0, 0), Vec3::Constant(4.5), true};
  mid.intent = &route;
  mid.conforming = true;
  mid.intent_progress_s = 5.0;
  // Near the far end: the vertex at x = 255 lies within 2 · 10 m of x = 240.
  MoverEstimate end = mid;
  end.position_m = Vec3(240, 55, 5);
  end.intent_progress_s = 18.5;
  // A silent mover standing still (a measured zero velocity).
  MoverEstimate still{0, Vec3(105, 155, 5), Vec3::Zero(), Vec3::Constant(4.5), false};
  const auto p = predict(g, {mid, end, still}, ps, &c, 1.0, 30, 40.0);
  ASSERT_EQ(p->forecasts()[0].kind, ForecastClass::Intent);
  ASSERT_EQ(p->forecasts()[2].kind, ForecastClass::ConstantVelocity);
  const core::MoverBox a = p->setBox(0, 1.0);
  EXPECT_NEAR(a.center_m.x(), 115.0 + 0.5 * (3.0 - 8.0), 1e-9);
  EXPECT_NEAR(a.half_extent_m.x(), 4.5 + 0.5 * (3.0 + 8.0), 1e-9);
  EXPECT_NEAR(a.half_extent_m.y(), 4.5 + 2.0, 1e-9);
  EXPECT_NEAR(a.half_extent_m.z(), 4.5 + 2.0, 1e-9);
  EXPECT_NEAR(p->setBox(1, 1.0).half_extent_m.y(), 4.5 + 12.0, 1e-9);  // the junction set
  const core::MoverBox s = p->setBox(2, 1.0);
  EXPECT_EQ(s.center_m, Vec3(105, 155, 5));
  EXPECT_NEAR(s.half_extent_m.x(), 4.5 + 6.0, 1e-9);
  // Beyond the guard: the nominal box.
  EXPECT_NEAR(p->setBox(0, 2.0).half_extent_m.y(), 4.5, 1e-12);
  // Isotropic: the radius of the model in every axis.
  ps.directional = false;
  const auto q = predict(g, {mid}, ps, &c, 1.0, 30, 40.0);
  EXPECT_NEAR(q->setBox(0, 1.0).half_extent_m.y(), 4.5 + 50.0, 1e-9);
}

// The risk of a move, computed from the bit masks, is the brute-force share of calibration
// samples that put some mover on it (core::moveCollidesWithMovers' rule per mover, movers
// independent), for every move at both steps, around UAV cells next to movers.
TEST(LocalRisk, EqualsTheBruteForceShareOfSamples) {
  const core::Scenario sc = scenario(16, 16, 5, 30, 11);
  const DeviationSettings dev = DeviationSettings::fromLevel(1.0, 0.2);
  const Traffic t = simulateTraffic(sc.world, dev, 60, 3);
  PredictionSettings ps;
  const Calibration cal = calibrate(sc.world, dev, ps, 0.5, 60, 3, 2);
  ASSERT_EQ(cal.offsetSamples(ForecastClass::ConstantVelocity), kMaxOffsetSamples);
  Sensor sensor(sc.world, t, everywhere());
  const core::VoxelGrid& grid = sc.world.grid();
  const core::Connectivity conn = core::defaultConnectivity(grid);
  std::vector<core::Move> moves{core::Move{}};
  moves[0].length_cells = 0.0;
  for (const core::Move& m : core::movesFor(conn)) moves.push_back(m);
  int positive = 0;
  int compared = 0;
  for (int step = 0; step < 12; ++step) {
    sensor.sense(step, grid.center(sc.start));
    const auto p = predict(sensor.knownGrid(), sensor.movers(), ps, &cal, sc.world.timeStep(), 30,
                           reachSpeedMps(sc.world, ps));
    ASSERT_TRUE(p->hasRiskModel());
    // UAV cells: one cell beside each of the first few movers.
    for (std::size_t i = 0; i < std::min<std::size_t>(p->forecasts().size(), 4); ++i) {
      Cell at = grid.cellAt(p->forecasts()[i].position_m);
      at.x = std::clamp(at.x + 1, 1, grid.nx() - 2);
      at.y = std::clamp(at.y, 1, grid.ny() - 2);
      at.z = std::clamp(at.z, 1, grid.nz() - 2);
      const LocalRisk risk(*p, at);
      for (const core::Move& m : moves) {
        for (int k = 1; k <= kOffsetSteps; ++k) {
          const Cell to{at.x + m.dx, at.y + m.dy, at.z + m.dz};
          double clear = 1.0;
          const double dt = sc.world.timeStep();
          for (std::size_t f = 0; f < p->forecasts().size(); ++f) {
            const MoverForecast& fc = p->forecasts()[f];
            const std::size_t n = cal.offsetSamples(fc.kind);
            const core::MovingObstacle& nominal = p->world().movers()[f];
            std::size_t hits = 0;
            for (std::size_t j = 0; j < n; ++j) {
              const Vec3 c1 = nominal.positionAt(k * dt) + cal.offset(fc.kind, j, k);
              const Vec3 c0 = nominal.positionAt((k - 1) * dt) + (k > 1 ? cal.offset(fc.kind, j, k - 1) : Vec3::Zero());
              const auto covers = [&](const Vec3& c, const Cell& q) {
                return core::boxOverlapsCell(c, fc.half_extent_m, q, grid.cellSize());
              };
              bool hit = covers(c1, to);
              for (const auto& o : m.box_offsets) hit = hit || covers(c1, {at.x + o[0], at.y + o[1], at.z + o[2]});
              hit = hit || (to != at && covers(c1, at) && covers(c0, to));
              hits += hit ? 1 : 0;
            }
            clear *= 1.0 - static_cast<double>(hits) / static_cast<double>(n);
          }
          EXPECT_NEAR(risk.moveRisk(at, m, k), 1.0 - clear, 1e-12) << "step " << step << " move " << m.dx << m.dy << m.dz;
          positive += 1.0 - clear > 0.0 ? 1 : 0;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(positive, 50);  // the comparison is not all zeros
  // Outside its domain it refuses.
  const auto p = predict(sensor.knownGrid(), sensor.movers(), ps, &cal, sc.world.timeStep(), 30, 40.0);
  const LocalRisk risk(*p, {5, 5, 2});
  EXPECT_THROW((void)risk.moveRisk({8, 5, 2}, moves[0], 1), std::invalid_argument);
  EXPECT_THROW((void)risk.moveRisk({5, 5, 2}, moves[0], 3), std::invalid_argument);
}

// Without a risk model (no calibration) a risk is the nominal occupancy's verdict, 0 or 1.
TEST(LocalRisk, WithoutACalibrationItIsTheNominalVerdict) {
  const core::VoxelGrid g(10, 10, 1, 10.0);
  MoverEstimate e{0, Vec3(55, 55, 5), Vec3(10, 0, 0), Vec3::Constant(4.5), false};
  PredictionSettings ps;
  const auto p = predict(g, {e}, ps, nullptr, 1.0, 10, 20.0);
  ASSERT_FALSE(p->hasRiskModel());
  const LocalRisk risk(*p, {6, 6, 0});
  core::Move down;  // (6, 6) → (6, 5): where the mover arrives at step 1
  down.dy = -1;
  EXPECT_EQ(risk.moveRisk({6, 6, 0}, down, 1), 1.0);
  core::Move wait;
  wait.length_cells = 0.0;
  EXPECT_EQ(risk.moveRisk({6, 6, 0}, wait, 1), 0.0);
}

}  // namespace
}  // namespace gmaponet::traffic
