#include "core/io/path_io.hpp"

#include <sstream>

namespace gmaponet::core::io {

std::string pathCsv(const PlanResult& result) {
  std::ostringstream os;
  os.precision(12);
  os << "index,x_m,y_m,z_m,t_s\n";
  for (std::size_t i = 0; i < result.waypoints_m.size(); ++i) {
    const Vec3& p = result.waypoints_m[i];
    os << i << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',';
    if (i < result.times_s.size()) os << result.times_s[i];
    os << '\n';
  }
  return os.str();
}

nlohmann::json pathJson(const PlanResult& result) {
  nlohmann::json waypoints = nlohmann::json::array();
  for (const auto& p : result.waypoints_m) waypoints.push_back({p.x(), p.y(), p.z()});
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : result.cells) cells.push_back({c.x, c.y, c.z});
  return {{"status", toString(result.status)},
          {"message", result.message},
          {"length_m", result.length_m},
          {"planning_ms", result.planning_ms},
          {"waypoints_m", waypoints},
          {"times_s", result.times_s},
          {"cells", cells},
          {"counters", result.counters}};
}

}  // namespace gmaponet::core::io
