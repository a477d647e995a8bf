#include "cli/flight_output.hpp"

#include "core/error.hpp"

namespace gmaponet::cli {

nlohmann::json validationJson(const core::ValidationReport& report) {
  nlohmann::json violations = nlohmann::json::array();
  for (const auto& v : report.violations) {
    violations.push_back({{"kind", core::toString(v.kind)},
                          {"segment", v.segment},
                          {"t_s", v.t_s},
                          {"where_m", {v.where_m.x(), v.where_m.y(), v.where_m.z()}},
                          {"value", v.value},
                          {"limit", v.limit},
                          {"what", v.what}});
  }
  return {{"ok", report.ok()}, {"brief", report.brief()}, {"violations", violations}};
}

nlohmann::json objectiveJson(const core::ObjectiveTerms& terms) {
  return {{"F", terms.total()}, {"time_s", terms.time_s}, {"energy", terms.energy}};
}

nlohmann::json smootherJson(const std::string& name, const opt::SmoothResult& r) {
  return {{"name", name},
          {"solver", r.solver},
          {"status", opt::toString(r.status)},
          {"usable", r.usable()},
          {"solver_status", r.solver_status},
          {"message", r.message},
          {"solve_ms", r.solve_ms},
          {"setup_ms", r.setup_ms},
          {"iterations", r.iterations},
          {"rounds", r.rounds},
          {"waypoints", r.size.waypoints},
          {"variables", r.size.variables},
          {"constraints", r.size.constraints},
          {"mover_constraints", r.size.mover_constraints},
          {"objective_before", objectiveJson(r.before)},
          {"objective", objectiveJson(r.after)},
          {"smoothness_before_s", r.smoothness_before},
          {"smoothness_s", r.smoothness_after},
          {"max_constraint_violation", r.max_constraint_violation},
          {"flight_time_s", r.trajectory.duration()},
          {"validation", validationJson(r.validation)}};
}

void addFlightFiles(core::OutputSet& out, const core::io::FlightTrack& track,
                    const std::vector<core::io::FlightFormat>& formats) {
  for (auto& [name, content] : core::io::renderFlightFiles(track, formats)) out.add(name, std::move(content));
}

std::string parseSmoother(const std::string& value) {
  if (value == "none") return value;
  for (const auto& n : opt::smootherNames())
    if (n == value) return value;
  throw core::InputError("command line", "--smooth", "unknown smoother '" + value + "' (choose ipopt, nlopt or none)");
}

}  // namespace gmaponet::cli
