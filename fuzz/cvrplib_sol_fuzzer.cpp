// Fuzz target: CVRPLIB `.sol` (logistics::parseCvrpSolution).

#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/contract.hpp"
#include "logistics/cvrplib.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.sol";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto sol = fuzz::parseUnderContract(source, [&] { return logistics::parseCvrpSolution(text, source); });
  if (!sol) return 0;
  fuzz::require(std::isfinite(sol->cost), "finite cost");
  for (const auto& r : sol->routes) {
    for (int c : r) fuzz::require(c >= 1, "customer ids >= 1");
  }
  return 0;
}
