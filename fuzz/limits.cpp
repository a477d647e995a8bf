// Smaller resource limits for every fuzz target (the same checks as in production, only lower), so
// that one execution never spends its time zeroing a quarter-gigabyte grid. libFuzzer calls this once;
// the replay driver calls it too.

#include <cstdint>

#include "core/resource_limits.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  gmaponet::core::ResourceLimits limits;
  limits.max_grid_cells = std::uint64_t{1} << 18;     // 256 Ki cells
  limits.max_memory_bytes = std::uint64_t{16} << 20;  // 16 MiB
  gmaponet::core::setResourceLimits(limits);
  return 0;
}
