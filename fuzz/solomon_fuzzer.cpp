// Fuzz target: Solomon VRPTW text (logistics::parseSolomon). An instance read passes
// VrpProblem::validate(), has finite distances and windows, a stated fleet, and every customer can be
// served alone within its window and the depot's (what the reader promises to check).

#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/contract.hpp"
#include "logistics/solomon.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.txt";
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Byte 0 picks the distance convention (even: truncated to one decimal, odd: exact).
  const auto distances =
      size > 0 && (data[0] & 1) ? logistics::SolomonDistance::Exact : logistics::SolomonDistance::TruncatedOneDecimal;
  const auto inst = fuzz::parseUnderContract(source, [&] { return logistics::parseSolomon(text, source, distances); });
  if (!inst) return 0;
  const logistics::VrpProblem& p = inst->problem;
  fuzz::mustSucceed("VrpProblem::validate", [&] {
    p.validate();
    return 0;
  });
  const std::size_t n = p.demand.size();
  fuzz::require(n >= 2 && p.distance.size() == n && p.window.size() == n && p.service.size() == n,
                "one row, window and service time per node");
  fuzz::require(inst->vehicles >= 1, "a stated fleet");
  fuzz::require(std::isfinite(p.capacity) && p.capacity > 0.0, "finite capacity > 0");
  for (std::size_t i = 0; i < n; ++i) {
    fuzz::require(p.distance[i].size() == n, "square matrix");
    for (double v : p.distance[i]) fuzz::require(std::isfinite(v) && v >= 0.0, "finite distances >= 0");
    fuzz::require(std::isfinite(p.window[i].earliest) && std::isfinite(p.window[i].latest) &&
                      p.window[i].earliest <= p.window[i].latest,
                  "finite, non-empty windows");
    fuzz::require(std::isfinite(p.service[i]) && p.service[i] >= 0.0, "finite service times >= 0");
    fuzz::require(p.demand[i] >= 0.0 && p.demand[i] <= p.capacity, "demand within the capacity");
  }
  for (std::size_t i = 1; i < n; ++i) {
    const int c = static_cast<int>(i);
    fuzz::require(logistics::routeFeasible(p, {c}), "customer " + std::to_string(i) + " cannot be served alone");
  }
  return 0;
}
