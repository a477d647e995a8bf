// Fuzz target: Moving AI `.3dmap` (core::io::parseMovingAi3dMap). A grid read is inside the limits and
// survives a write + read unchanged.

#include <cstdint>
#include <string>

#include "core/io/movingai.hpp"
#include "core/resource_limits.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.3dmap";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto grid = fuzz::parseUnderContract(source, [&] { return core::io::parseMovingAi3dMap(text, source); });
  if (!grid) return 0;
  fuzz::require(grid->cellCount() <= core::resourceLimits().max_grid_cells, "grid within the limits");
  const auto again = fuzz::mustSucceed("re-reading the written map", [&] {
    return core::io::parseMovingAi3dMap(core::io::formatMovingAi3dMap(*grid), "rewritten.3dmap");
  });
  fuzz::require(again == *grid, "write + read changed the map");
  return 0;
}
