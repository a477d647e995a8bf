#include "logistics/crossover.hpp"

#include <algorithm>
#include <stdexcept>

namespace gmaponet::logistics {

std::vector<int> orderCrossover(const std::vector<int>& a, const std::vector<int>& b, std::size_t start,
                                std::size_t end) {
  const std::size_t n = a.size();
  if (b.size() != n || start >= n || end >= n) throw std::invalid_argument("orderCrossover: bad parents or cut points");
  if (n == 0) return {};
  const int max_id = *std::max_element(a.begin(), a.end());
  std::vector<char> taken(static_cast<std::size_t>(max_id) + 1, 0);
  std::vector<int> child(n, -1);
  for (std::size_t k = start;; k = (k + 1) % n) {
    child[k] = a[k];
    taken[static_cast<std::size_t>(a[k])] = 1;
    if (k == end) break;
  }
  std::size_t out = (end + 1) % n;
  for (std::size_t i = 1; i <= n; ++i) {
    const int c = b[(end + i) % n];
    if (c < 0 || c > max_id) throw std::invalid_argument("orderCrossover: parents hold different customers");
    if (taken[static_cast<std::size_t>(c)]) continue;
    taken[static_cast<std::size_t>(c)] = 1;
    child[out] = c;
    out = (out + 1) % n;
  }
  if (std::find(child.begin(), child.end(), -1) != child.end()) {
    throw std::invalid_argument("orderCrossover: parents hold different customers");
  }
  return child;
}

std::vector<int> orderCrossover(const std::vector<int>& a, const std::vector<int>& b, std::mt19937_64& rng) {
  const std::size_t n = a.size();
  if (n < 2) return a;
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  const std::size_t start = pick(rng);
  std::size_t end = pick(rng);
  while (end == start) end = pick(rng);
  return orderCrossover(a, b, start, end);
}

}  // namespace gmaponet::logistics
