#pragma once
/// @file Order crossover (OX) of two giant tours (Oliver, Smith & Holland 1987), as HGS uses it
/// (Vidal 2022, Sec. 3): the child keeps parent A's customers at positions start … end (cyclically)
/// and takes the remaining customers in parent B's order, starting after `end`.

#include <random>
#include <vector>

namespace gmaponet::logistics {

/// Both parents must be permutations of the same customers. `start` and `end` are positions in
/// [0, n); the copied part runs from start to end inclusive, wrapping around when end < start.
std::vector<int> orderCrossover(const std::vector<int>& a, const std::vector<int>& b, std::size_t start,
                                std::size_t end);
/// With random distinct cut points.
std::vector<int> orderCrossover(const std::vector<int>& a, const std::vector<int>& b, std::mt19937_64& rng);

}  // namespace gmaponet::logistics
