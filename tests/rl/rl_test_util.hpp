#pragma once
// Episode sources and statistics shared by the rl test suites.

#include <cstddef>
#include <string>
#include <vector>

#include "rl/episode_source.hpp"
#include "rl/metrics.hpp"

namespace gmaponet::rl::rltest {

/// One of the paper's fixed maps (paper-2d, paper-3d).
inline EpisodeSource builtin(const std::string& name) {
  EpisodeSource s;
  s.kind = EpisodeSource::Kind::Builtin;
  s.builtin = name;
  return s;
}

/// A fresh 8 × 8 × 3 procedural map per episode with two moving obstacles: small and fast.
inline EpisodeSource procedural3d() {
  EpisodeSource s;
  s.kind = EpisodeSource::Kind::Procedural;
  s.procedural.nx = 8;
  s.procedural.ny = 8;
  s.procedural.nz = 3;
  s.procedural.moving = 2;
  return s;
}

/// Fraction of successful episodes among records[first, first + count).
inline double successRate(const std::vector<EpisodeRecord>& r, std::size_t first, std::size_t count) {
  double ok = 0.0;
  for (std::size_t i = first; i < first + count; ++i) ok += r[i].success ? 1.0 : 0.0;
  return ok / static_cast<double>(count);
}

}  // namespace gmaponet::rl::rltest
