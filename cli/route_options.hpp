#pragma once
/// @file The options of `gmaponet route` as raw values, the instances and router settings they
/// give: the one reading of them, shared by the command and the Python module (python/).

#include <cstdint>
#include <string>
#include <vector>

#include "delivery/routing.hpp"
#include "logistics/router.hpp"

namespace gmaponet::cli {

/// Raw option values of `gmaponet route`; instances() and routerSettings() check them.
struct RouteOptions {
  std::string cvrp_file;
  std::string vrptw_file;
  std::string cvrp_dir;
  std::string vrptw_dir;
  std::string vrplib_file;  ///< --vrplib: a VRPLIB MTVRPTWR instance
  std::string vrplib_dir;   ///< --vrplib-dir
  std::string sol_file;
  std::string method = "hgs";
  double time_limit_s = 0.0;
  std::int64_t iterations = 0;
  std::int64_t no_improvement = 20000;
  bool wall_clock = false;
  std::string seeds = "1";  ///< --seeds / --seed (cli/seed_options.hpp)
  std::string solomon_distance = "truncated";
  std::string out_dir;
};

/// The instances the options name (one file or a folder). Throws core::InputError naming the option
/// or the file.
std::vector<delivery::RoutingInstance> routeInstances(const RouteOptions& o);

/// The router's settings (method and limits; the seed is set per run). Throws core::InputError
/// naming the option.
logistics::RouterSettings routerSettings(const RouteOptions& o);

}  // namespace gmaponet::cli
