#pragma once
// Shared by the traffic tests: a seeded procedural scenario and sensors that see every mover.

#include <cstdint>

#include "core/procedural.hpp"
#include "core/scenario.hpp"
#include "traffic/sensing.hpp"

namespace gmaponet::traffic::test {

/// A seeded procedural scenario at density 0.15.
inline core::Scenario scenario(int nx, int ny, int nz, int moving, std::uint64_t seed) {
  core::ProceduralSettings s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.moving = moving;
  s.density = 0.15;
  s.seed = seed;
  return core::generateProcedural(s);
}

/// Sensing that sees silent movers everywhere: the property tests see every mover.
inline SensingSettings everywhere() {
  SensingSettings s;
  s.radius_cells = 1e6;
  return s;
}

}  // namespace gmaponet::traffic::test
