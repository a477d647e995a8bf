// Fuzz target: Moving AI `.3dscen` (core::io::parseMovingAi3dScen).

#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/movingai.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.3dscen";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto problems = fuzz::parseUnderContract(source, [&] { return core::io::parseMovingAi3dScen(text, source); });
  if (!problems) return 0;
  fuzz::require(!problems->empty(), "no problems returned");
  for (const auto& p : *problems) {
    fuzz::require(p.start.x >= 0 && p.start.y >= 0 && p.start.z >= 0 && p.goal.x >= 0 && p.goal.y >= 0 && p.goal.z >= 0,
                  "coordinates >= 0");
    fuzz::require(std::isfinite(p.optimal_length) && p.optimal_length >= 0.0, "optimal cost finite, >= 0");
    fuzz::require(!p.map_name.empty() && p.map_name.find('/') == std::string::npos, "map name is a file name");
    fuzz::require(p.map_width == 0 && p.map_height == 0, "3D lines declare no map size");
  }
  return 0;
}
