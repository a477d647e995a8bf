// Fuzz target: Moving AI 2D `.map` (core::io::parseMovingAiMap). A grid read is inside the limits and
// survives a write + read unchanged.

#include <cstdint>
#include <string>

#include "core/io/movingai.hpp"
#include "core/resource_limits.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.map";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto grid = fuzz::parseUnderContract(source, [&] { return core::io::parseMovingAiMap(text, source); });
  if (!grid) return 0;
  fuzz::require(grid->is2D() && grid->cellCount() <= core::resourceLimits().max_grid_cells, "grid within the limits");
  fuzz::require(grid->cellCount() <= size, "grid larger than the bytes present");
  const auto again = fuzz::mustSucceed("re-reading the written map", [&] {
    return core::io::parseMovingAiMap(core::io::formatMovingAiMap(*grid), "rewritten.map");
  });
  fuzz::require(again == *grid, "write + read changed the map");
  return 0;
}
