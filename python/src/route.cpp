// route(): one run of `gmaponet route` on one instance (cli::routeInstances, cli::routerSettings,
// delivery::runRouting).

#include <string>

#include <pybind11/stl.h>

#include "cli/route_options.hpp"
#include "core/error.hpp"
#include "delivery/routing.hpp"
#include "logistics/cvrplib.hpp"
#include "python/src/bindings.hpp"

namespace gmaponet::python {

void addRoute(py::module_& m) {
  m.def(
      "route",
      [](const std::string& path, const std::string& format, double time_limit_s, std::uint64_t seed,
         const std::string& method, std::int64_t iterations, std::int64_t no_improvement, bool wall_clock,
         const std::string& sol, const std::string& solomon_distance) {
        cli::RouteOptions o;
        if (format == "cvrplib") {
          o.cvrp_file = path;
        } else if (format == "solomon") {
          o.vrptw_file = path;
        } else {
          throw core::InputError("route()", "format", "must be cvrplib or solomon, got '" + format + "'");
        }
        o.sol_file = sol;
        o.method = method;
        o.time_limit_s = time_limit_s;
        o.iterations = iterations;
        o.no_improvement = no_improvement;
        o.wall_clock = wall_clock;
        o.solomon_distance = solomon_distance;
        logistics::RouterSettings settings = cli::routerSettings(o);
        settings.seed = seed;
        const std::vector<delivery::RoutingInstance> instances = cli::routeInstances(o);
        delivery::RoutingRun run;
        {
          py::gil_scoped_release release;
          run = delivery::runRouting(instances.front(), settings);
        }
        py::dict out;
        out["summary"] = delivery::toJson(run).dump();
        out["routes"] = run.solution.routes;
        out["cost"] = run.solution.cost;
        out["solution"] = logistics::formatCvrpSolution(run.solution.routes, run.solution.cost);
        return out;
      },
      py::arg("path"), py::arg("format"), py::arg("time_limit_s") = 0.0, py::arg("seed") = 1, py::arg("method") = "hgs",
      py::arg("iterations") = 0, py::arg("no_improvement") = 20000, py::arg("wall_clock") = false,
      py::arg("sol") = "", py::arg("solomon_distance") = "truncated",
      "One routing run, as `gmaponet route` makes it; a dict the package turns into a RouteResult");
}

}  // namespace gmaponet::python
