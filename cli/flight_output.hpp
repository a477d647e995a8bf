#pragma once
/// @file What `plan` and `export` share: the trajectory stage's part of summary.json and the
/// flight files of a trajectory.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/export/flight_formats.hpp"
#include "core/objective.hpp"
#include "core/output_files.hpp"
#include "core/validator.hpp"
#include "opt/smoother.hpp"

namespace gmaponet::cli {

/// {"ok", "brief", "violations": [{"kind", "segment", "t_s", "where_m", "value", "limit", "what"}]}.
nlohmann::json validationJson(const core::ValidationReport& report);

/// {"F", "time_s", "energy"} (eq 32, seconds).
nlohmann::json objectiveJson(const core::ObjectiveTerms& terms);

/// The smoother's part of summary.json: status, solver status, message, solve and setup time,
/// iterations, rounds, problem size, objective before and after, flight time, validation.
nlohmann::json smootherJson(const std::string& name, const opt::SmoothResult& result);

/// Queues the flight files of `track` in `out`.
void addFlightFiles(core::OutputSet& out, const core::io::FlightTrack& track,
                    const std::vector<core::io::FlightFormat>& formats);

/// Parses --smooth: "ipopt", "nlopt" or "none"; throws core::InputError naming the option.
std::string parseSmoother(const std::string& value);

}  // namespace gmaponet::cli
