#pragma once
// Worlds, traffic and a scripted pilot shared by the closed-loop simulator's tests.

#include <time.h>

#include <functional>
#include <string>
#include <vector>

#include "core/procedural.hpp"
#include "core/scenario.hpp"
#include "sim/pilot.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::test {

/// A seeded procedural scenario.
inline core::Scenario proceduralScenario(int nx, int ny, int nz, int moving, std::uint64_t seed, double density = 0.2) {
  core::ProceduralSettings s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.moving = moving;
  s.density = density;
  s.seed = seed;
  return core::generateProcedural(s);
}

/// Traffic whose every mover sits at `position` at every step (the tests then move them by hand).
inline traffic::Traffic parkedTraffic(const core::World& world, int steps, const core::Vec3& position) {
  traffic::Traffic t;
  t.time_step_s = world.timeStep();
  for (const auto& m : world.movers()) {
    traffic::MoverTrack track;
    track.half_extent_m = m.half_extent_m;
    track.positions_m.assign(static_cast<std::size_t>(steps) + 2, position);
    t.movers.push_back(track);
  }
  return t;
}

/// A pilot that flies what a script says: `plan_at(step, input)` returns the new plan (empty: keep
/// the held one); `burn_ms_at(step)` burns that much thread CPU time first.
class ScriptedPilot : public sim::Pilot {
 public:
  using PlanFn = std::function<std::vector<core::Cell>(int, const sim::PilotInput&)>;
  using BurnFn = std::function<double(int)>;
  explicit ScriptedPilot(PlanFn plan_at, BurnFn burn_ms_at = {})
      : plan_at_(std::move(plan_at)), burn_(std::move(burn_ms_at)) {}

  std::string name() const override { return "scripted"; }
  sim::PilotDecision decide(const sim::PilotInput& in) override {
    if (burn_) {
      const double until = cpuMs() + burn_(in.step);
      volatile double sink = 0.0;
      while (cpuMs() < until) sink = sink + 1.0;
    }
    sim::PilotDecision d;
    d.plan = plan_at_(in.step, in);
    d.keep = d.plan.empty();
    d.replanned = !d.keep;
    return d;
  }

 private:
  static double cpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
  PlanFn plan_at_;
  BurnFn burn_;
};

/// Cells (x0..x1, y, z) in order.
inline std::vector<core::Cell> row(int x0, int x1, int y, int z = 0) {
  std::vector<core::Cell> cells;
  for (int x = x0; x <= x1; ++x) cells.push_back({x, y, z});
  return cells;
}

}  // namespace gmaponet::test
