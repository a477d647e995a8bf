#pragma once
/// @file Independent seeds derived from one: each random component of a flight draws from its own
/// generator, so adding draws to one never shifts another's.

#include <cstdint>

namespace gmaponet::traffic {

/// SplitMix64 finaliser of seed and stream (Steele, Lea & Flood 2014): distinct streams of one seed
/// give unrelated generator seeds.
constexpr std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace gmaponet::traffic
