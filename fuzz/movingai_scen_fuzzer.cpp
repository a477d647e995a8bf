// Fuzz target: Moving AI 2D `.scen` (core::io::parseMovingAiScen), then each problem against a map of
// the declared size (core::io::checkProblemOnMap). Every problem lies inside the size it declares.

#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/movingai.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.scen";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto problems = fuzz::parseUnderContract(source, [&] { return core::io::parseMovingAiScen(text, source); });
  if (!problems) return 0;
  fuzz::require(!problems->empty(), "no problems returned");
  int last_line = 0;
  for (const auto& p : *problems) {
    fuzz::require(p.map_width > 0 && p.map_height > 0, "declared size positive");
    fuzz::require(p.start.x >= 0 && p.start.y >= 0 && p.start.x < p.map_width && p.start.y < p.map_height &&
                      p.goal.x >= 0 && p.goal.y >= 0 && p.goal.x < p.map_width && p.goal.y < p.map_height &&
                      p.start.z == 0 && p.goal.z == 0,
                  "start and goal inside the declared map");
    fuzz::require(std::isfinite(p.optimal_length) && p.optimal_length >= 0.0, "optimal length finite, >= 0");
    fuzz::require(!p.map_name.empty() && p.map_name.find('/') == std::string::npos, "map name is a file name");
    fuzz::require(p.line > last_line, "line numbers increase");
    last_line = p.line;
  }
  // A small map of another size than the first problem declares must be refused, naming the line.
  const auto& p = problems->front();
  if (static_cast<long long>(p.map_width) * p.map_height <= 4096) {
    const core::VoxelGrid declared(p.map_width, p.map_height, 1, 1.0);
    fuzz::mustSucceed("a problem on the map it declares", [&] {
      core::io::checkProblemOnMap(p, declared, source);
      return 0;
    });
    const core::VoxelGrid other(p.map_width + 1, p.map_height, 1, 1.0);
    const auto refused = fuzz::parseUnderContract(source, [&] {
      core::io::checkProblemOnMap(p, other, source);
      return 0;
    });
    fuzz::require(!refused, "a map of another size than declared was accepted");
  }
  return 0;
}
