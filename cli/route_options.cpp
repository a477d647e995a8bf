#include "cli/route_options.hpp"

#include "core/error.hpp"
#include "logistics/cvrplib.hpp"

namespace gmaponet::cli {

std::vector<delivery::RoutingInstance> routeInstances(const RouteOptions& o) {
  const int given = !o.cvrp_file.empty() + !o.vrptw_file.empty() + !o.cvrp_dir.empty() + !o.vrptw_dir.empty() +
                    !o.vrplib_file.empty() + !o.vrplib_dir.empty();
  if (given != 1) {
    throw core::InputError("command line", "--cvrp",
                           "give exactly one of --cvrp, --vrptw, --vrplib, --cvrp-dir, --vrptw-dir, --vrplib-dir");
  }
  if (!o.sol_file.empty() && (!o.cvrp_dir.empty() || !o.vrptw_dir.empty() || !o.vrplib_dir.empty())) {
    throw core::InputError("command line", "--sol",
                           "with a folder, each instance's .sol is the file of the same name beside it");
  }
  if (o.solomon_distance != "truncated" && o.solomon_distance != "exact") {
    throw core::InputError("command line", "--solomon-distance", "must be truncated or exact");
  }
  const auto distances = o.solomon_distance == "truncated" ? logistics::SolomonDistance::TruncatedOneDecimal
                                                           : logistics::SolomonDistance::Exact;
  using delivery::InstanceFormat;
  if (!o.cvrp_file.empty()) return {delivery::loadRoutingInstance(o.cvrp_file, InstanceFormat::Cvrplib, o.sol_file)};
  if (!o.vrplib_file.empty()) {
    return {delivery::loadRoutingInstance(o.vrplib_file, InstanceFormat::Mtvrptwr, o.sol_file)};
  }
  if (!o.vrplib_dir.empty()) return delivery::loadRoutingFolder(o.vrplib_dir, InstanceFormat::Mtvrptwr);
  if (!o.vrptw_file.empty()) {
    return {delivery::loadRoutingInstance(o.vrptw_file, InstanceFormat::Solomon, o.sol_file, distances)};
  }
  if (!o.cvrp_dir.empty()) return delivery::loadRoutingFolder(o.cvrp_dir, InstanceFormat::Cvrplib);
  return delivery::loadRoutingFolder(o.vrptw_dir, InstanceFormat::Solomon, distances);
}

logistics::RouterSettings routerSettings(const RouteOptions& o) {
  logistics::RouterSettings s;
  try {
    s.method = logistics::routerMethodFromString(o.method);
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--method", e.what());
  }
  s.hgs.time_limit_s = o.time_limit_s;
  s.hgs.max_iterations = o.iterations;
  s.hgs.max_iterations_without_improvement = o.no_improvement;
  s.hgs.cpu_clock = !o.wall_clock;
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const char* flag = what.find("time_limit") != std::string::npos   ? "--time-limit-s"
                       : what.find("without") != std::string::npos    ? "--no-improvement"
                       : what.find("iterations") != std::string::npos ? "--iterations"
                                                                      : "--method";
    throw core::InputError("command line", flag, what);
  }
  return s;
}

}  // namespace gmaponet::cli
