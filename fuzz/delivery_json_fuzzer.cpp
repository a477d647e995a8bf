// Fuzz target: delivery JSON (core::io::parseJson + logistics::deliveryFromJson). An instance read
// has free depot and customer cells, loads within the capacity, valid deadlines and windows, and
// survives a write + read.

#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/json_reader.hpp"
#include "fuzz/contract.hpp"
#include "logistics/delivery.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  const std::string source = "fuzz-input.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto d = fuzz::parseUnderContract(
      source, [&] { return logistics::deliveryFromJson(core::io::parseJson(text, source), source); });
  if (!d) return 0;
  const core::World& w = d->scenario.world;
  fuzz::require(w.staticFree(d->depot), "depot free");
  fuzz::require(!d->customers.empty() && d->fleet.count >= 1 && d->fleet.capacity_kg > 0.0, "customers and a fleet");
  for (const auto& c : d->customers) {
    fuzz::require(w.staticFree(c.cell) && !(c.cell == d->depot), "customer cell free, not the depot");
    fuzz::require(c.load_kg >= 0.0 && c.load_kg <= d->fleet.capacity_kg, "load within the capacity");
    fuzz::require(!c.deadline_s || (std::isfinite(*c.deadline_s) && *c.deadline_s >= 0.0), "deadline finite, >= 0");
    fuzz::require(!c.window_s || (c.window_s->earliest >= 0.0 && c.window_s->earliest <= c.window_s->latest &&
                                  std::isfinite(c.window_s->latest)),
                  "window finite, 0 <= earliest <= latest");
  }
  fuzz::require(std::isfinite(d->lateness_weight) && d->lateness_weight >= 0.0, "lateness weight finite, >= 0");
  const std::string written = logistics::toJson(*d).dump();
  const auto again = fuzz::mustSucceed("re-reading the written instance", [&] {
    return logistics::deliveryFromJson(core::io::parseJson(written, "rewritten.json"), "rewritten.json");
  });
  fuzz::require(logistics::toJson(again).dump() == written, "write + read changed the instance");
  return 0;
}
