// Fuzz target: trajectory.json (core::io::parseJson + readTrajectoryJson), the file `export` reads. A
// track read has a consistent shape and survives a write + read unchanged.

#include <cmath>
#include <cstdint>
#include <string>

#include "core/export/flight_track.hpp"
#include "core/io/json_reader.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto track = fuzz::parseUnderContract(
      source, [&] { return core::io::readTrajectoryJson(core::io::parseJson(text, source), source); });
  if (!track) return 0;
  fuzz::require(track->points.size() >= 2, "at least two points");
  fuzz::mustSucceed("Trajectory::validateShape", [&] {
    track->trajectory().validateShape();
    return 0;
  });
  for (const auto& p : track->points) {
    fuzz::require(p.local_m.allFinite() && std::isfinite(p.geo.latitude_deg) && std::isfinite(p.geo.longitude_deg) &&
                      std::isfinite(p.geo.altitude_m) && std::isfinite(p.t_s) && std::isfinite(p.speed_mps),
                  "finite point");
  }
  const std::string written = core::io::trajectoryJson(*track).dump();
  const auto again = fuzz::mustSucceed("re-reading the written track", [&] {
    return core::io::readTrajectoryJson(core::io::parseJson(written, "rewritten.json"), "rewritten.json");
  });
  fuzz::require(core::io::trajectoryJson(again).dump() == written, "write + read changed the track");
  return 0;
}
