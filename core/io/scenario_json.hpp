#pragma once
/// @file The versioned scenario JSON format (see docs/scenario-format.md).
///
/// Round trip: scenarioFromJson(toJson(s)) == s exactly (doubles are written in shortest
/// round-trip form).

#include <string>

#include <nlohmann/json.hpp>

#include "core/io/json_reader.hpp"
#include "core/scenario.hpp"
#include "core/uav.hpp"

namespace gmaponet::core::io {

/// Format tag and version written into every scenario file.
inline constexpr const char* kScenarioFormat = "gmaponet.scenario";
inline constexpr int kScenarioVersion = 1;

nlohmann::json toJson(const Scenario& scenario);
/// Throws InputError naming `source` and the field on any problem. `path` prefixes field names when
/// the scenario is embedded in a larger document (e.g. "scenario" → "scenario.world.size").
Scenario scenarioFromJson(const nlohmann::json& json, const std::string& source, const std::string& path = "");
/// Reads and parses a scenario file.
Scenario loadScenario(const std::string& path);
/// Writes a scenario file atomically.
void saveScenario(const Scenario& scenario, const std::string& path);

/// UAV parameters: every field optional on input (defaults of UavParams), all written on output.
nlohmann::json toJson(const UavParams& uav);
UavParams uavFromJson(const JsonField& field);

}  // namespace gmaponet::core::io
