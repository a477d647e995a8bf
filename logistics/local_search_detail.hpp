#pragma once
/// @file Internal to the local search (logistics/local_search*.cpp): the least improvement a move
/// must bring to be applied, and the polar-angle arithmetic of SWAP*'s route sectors.

namespace gmaponet::logistics::detail {

/// A move is applied only when it lowers the penalised cost by more than this.
inline constexpr double kMoveEps = 1e-7;
/// Polar angles around the depot are integers in [0, kCircle).
inline constexpr int kCircle = 65536;

inline int positiveMod(int a) {
  return ((a % kCircle) + kCircle) % kCircle;
}

}  // namespace gmaponet::logistics::detail
