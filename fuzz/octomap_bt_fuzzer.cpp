// Fuzz target: OctoMap `.bt` through our reader (core::io::parseOctomap, which calls OctoMap's own
// binary reader). The first input byte picks the planning resolution (0: the file's own).

#include <cstdint>
#include <string>

#include "core/io/octomap_io.hpp"
#include "core/resource_limits.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  if (size == 0) return 0;
  const std::string source = "fuzz-input.bt";
  const double resolutions[] = {0.0, 0.0, 0.0, 0.0, 0.05, 0.1, 0.25, 1.0};
  const double resolution = resolutions[data[0] % 8];
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto map = fuzz::parseUnderContract(source, [&] { return core::io::parseOctomap(bytes, source, resolution); });
  if (!map) return 0;
  fuzz::require(map->grid.cellCount() > 0 && map->grid.cellCount() <= core::resourceLimits().max_grid_cells,
                "grid within the limits");
  fuzz::require(map->source_nodes > 0 && map->source_resolution_m > 0.0, "a non-empty tree with a resolution");
  fuzz::require(map->grid.cellSize() == (resolution > 0.0 ? resolution : map->source_resolution_m),
                "grid at the asked resolution");
  fuzz::require(map->min_corner_m.allFinite(), "finite grid corner");
  return 0;
}
