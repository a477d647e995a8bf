// Fuzz target: scenario JSON (core::io::parseJson + scenarioFromJson). A scenario read has its start
// and goal free inside the grid, a valid UAV, and survives a write + read unchanged.

#include <cstdint>
#include <string>

#include "core/io/json_reader.hpp"
#include "core/io/scenario_json.hpp"
#include "core/resource_limits.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto s = fuzz::parseUnderContract(
      source, [&] { return core::io::scenarioFromJson(core::io::parseJson(text, source), source); });
  if (!s) return 0;
  const core::VoxelGrid& g = s->world.grid();
  fuzz::require(g.cellCount() > 0 && g.cellCount() <= core::resourceLimits().max_grid_cells, "grid within the limits");
  fuzz::require(s->world.staticFree(s->start) && s->world.staticFree(s->goal), "start and goal free");
  fuzz::mustSucceed("UavParams::validate", [&] {
    s->uav.validate();
    return 0;
  });
  const auto again = fuzz::mustSucceed("re-reading the written scenario", [&] {
    return core::io::scenarioFromJson(core::io::parseJson(core::io::toJson(*s).dump(), "rewritten.json"),
                                      "rewritten.json");
  });
  fuzz::require(again == *s, "write + read changed the scenario");
  return 0;
}
