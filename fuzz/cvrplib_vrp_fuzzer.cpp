// Fuzz target: CVRPLIB `.vrp` (logistics::parseCvrplib). An instance read passes
// VrpProblem::validate() and has finite distances.

#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/contract.hpp"
#include "logistics/cvrplib.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.vrp";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto inst = fuzz::parseUnderContract(source, [&] { return logistics::parseCvrplib(text, source); });
  if (!inst) return 0;
  fuzz::mustSucceed("VrpProblem::validate", [&] {
    inst->problem.validate();
    return 0;
  });
  const auto& d = inst->problem.distance;
  fuzz::require(d.size() >= 2 && d.size() == inst->problem.demand.size(), "one row and one demand per node");
  for (const auto& row : d) {
    fuzz::require(row.size() == d.size(), "square matrix");
    for (double v : row) fuzz::require(std::isfinite(v) && v >= 0.0, "finite distances >= 0");
  }
  fuzz::require(std::isfinite(inst->problem.capacity) && inst->problem.capacity > 0.0, "finite capacity > 0");
  return 0;
}
