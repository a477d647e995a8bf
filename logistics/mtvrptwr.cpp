#include "logistics/mtvrptwr.hpp"

#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "core/resource_limits.hpp"
#include "logistics/cvrplib.hpp"
#include "logistics/text_input.hpp"

namespace gmaponet::logistics {

using core::InputError;

namespace {

/// The sections of the format and the number of values after the node id on each of their lines.
const std::map<std::string, int>& sections() {
  static const std::map<std::string, int> s{{"NODE_COORD_SECTION", 2},   {"DEMAND_SECTION", 1},
                                            {"TIME_WINDOW_SECTION", 2},  {"RELEASE_TIME_SECTION", 1},
                                            {"SERVICE_TIME_SECTION", 1}, {"VEHICLES_RELOAD_DEPOT_SECTION", 1},
                                            {"DEPOT_SECTION", 0}};
  return s;
}

}  // namespace

MultiTripInstance readMtvrptwr(const std::string& path) { return parseMtvrptwr(core::io::readInputFile(path), path); }

MultiTripInstance parseMtvrptwr(const std::string& text, const std::string& path) {
  LineReader in(text, path);
  MultiTripInstance inst;
  std::size_t n = 0;
  double service_all = 0.0;
  bool have_type = false, have_capacity = false, have_vehicles = false, have_edge = false;
  std::string section;
  // Per section, the values of each node (empty until the section is read).
  std::map<std::string, std::vector<std::vector<double>>> data;
  std::map<std::string, std::vector<char>> given;
  std::vector<int> depots;
  const auto number = [&](const std::string& value, const char* key) {
    std::istringstream ls(value);
    double v = 0.0;
    std::string rest;
    if (!(ls >> v) || (ls >> rest) || !std::isfinite(v)) in.fail(std::string(key) + " must be a number");
    return v;
  };
  const auto integer = [&](const std::string& value, const char* key, double min) {
    const double v = number(value, key);
    if (v != std::floor(v) || v < min) in.fail(std::string(key) + " must be an integer >= " + std::to_string(int(min)));
    return v;
  };
  std::string line;
  while (in.next(line)) {
    if (line.empty()) continue;
    if (line == "EOF") break;
    if (std::isalpha(static_cast<unsigned char>(line[0]))) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        const std::string key = trimmed(line.substr(0, colon));
        const std::string value = trimmed(line.substr(colon + 1));
        if (key == "NAME") {
          inst.name = value;
        } else if (key == "COMMENT") {
        } else if (key == "TYPE") {
          if (value != "MTVRPTWR") in.fail("TYPE " + core::excerpt(value) + " is not MTVRPTWR");
          have_type = true;
        } else if (key == "EDGE_WEIGHT_TYPE") {
          if (value != "EUC_2D") in.fail("EDGE_WEIGHT_TYPE " + core::excerpt(value) + " is not EUC_2D");
          have_edge = true;
        } else if (key == "DIMENSION") {
          if (n != 0) in.fail("DIMENSION given twice");
          const double d = integer(value, "DIMENSION", 2);
          if (d > static_cast<double>(kMaxVrpNodes)) {
            in.fail("DIMENSION " + core::excerpt(value) + " exceeds the supported " + std::to_string(kMaxVrpNodes) +
                    " nodes (kMaxVrpNodes in logistics/vrp.hpp)");
          }
          const std::string problem = core::memoryLimitProblem(8.0 * d * d, "the distance matrix");
          if (!problem.empty()) in.fail(problem);
          if (d > static_cast<double>(text.size()) / 4.0) in.fail("DIMENSION is larger than the file can hold");
          n = static_cast<std::size_t>(d);
        } else if (key == "VEHICLES") {
          inst.vehicles = static_cast<int>(integer(value, "VEHICLES", 1));
          if (inst.vehicles > 100000) in.fail("VEHICLES must be at most 100000");
          have_vehicles = true;
        } else if (key == "CAPACITY") {
          inst.problem.capacity = number(value, "CAPACITY");
          if (!(inst.problem.capacity > 0)) in.fail("CAPACITY must be > 0");
          have_capacity = true;
        } else if (key == "SERVICE_TIME") {
          service_all = number(value, "SERVICE_TIME");
          if (service_all < 0) in.fail("SERVICE_TIME must be >= 0");
        } else {
          in.fail("unknown key " + core::excerpt(key));
        }
        continue;
      }
      if (!sections().count(line)) in.fail("unknown section " + core::excerpt(line));
      section = line;
      if (n == 0) in.fail(section + " before DIMENSION");
      if (section != "DEPOT_SECTION" && section != "VEHICLES_RELOAD_DEPOT_SECTION") {
        if (data.count(section)) in.fail(section + " given twice");
        data[section].assign(n, {});
        given[section].assign(n, 0);
      }
      continue;
    }
    if (section.empty()) in.fail("data outside a section");
    std::istringstream ls(line);
    long long id = 0;
    if (!(ls >> id)) in.fail("expected a node id");
    std::vector<double> values;
    double v = 0.0;
    while (ls >> v) {
      if (!std::isfinite(v)) in.fail("values must be finite");
      values.push_back(v);
    }
    if (!ls.eof()) in.fail("non-numeric value");
    const auto arity = static_cast<std::size_t>(sections().at(section));
    if (values.size() != arity) {
      in.fail(section + " lines hold " + std::to_string(arity + 1) + " numbers, this one " +
              std::to_string(values.size() + 1));
    }
    if (section == "DEPOT_SECTION") {
      if (id == -1) continue;
      if (id != 1) in.fail("only node 1 as the depot is supported");
      depots.push_back(1);
      continue;
    }
    if (section == "VEHICLES_RELOAD_DEPOT_SECTION") {
      if (id < 1 || (have_vehicles && id > inst.vehicles)) in.fail("vehicle id out of range 1..VEHICLES");
      if (values[0] != 1) in.fail("vehicles reload at node 1 only (the depot)");
      continue;
    }
    if (id < 1 || static_cast<std::size_t>(id) > n) in.fail("node id out of range 1.." + std::to_string(n));
    const auto i = static_cast<std::size_t>(id - 1);
    if (given[section][i]) in.fail("node " + std::to_string(id) + " given twice in " + section);
    given[section][i] = 1;
    for (double x : values) {
      if (section != "NODE_COORD_SECTION" && x < 0) in.fail(section + " values must be >= 0");
    }
    data[section][i] = values;
  }
  if (!have_type) throw InputError(path, "TYPE", "missing");
  if (n == 0) throw InputError(path, "DIMENSION", "missing");
  if (!have_edge) throw InputError(path, "EDGE_WEIGHT_TYPE", "missing");
  if (!have_vehicles) throw InputError(path, "VEHICLES", "missing");
  if (!have_capacity) throw InputError(path, "CAPACITY", "missing");
  if (depots.empty()) throw InputError(path, "DEPOT_SECTION", "missing");
  for (const char* s : {"NODE_COORD_SECTION", "DEMAND_SECTION", "TIME_WINDOW_SECTION", "RELEASE_TIME_SECTION"}) {
    if (!data.count(s)) throw InputError(path, s, "missing");
    for (std::size_t i = 0; i < n; ++i) {
      if (!given[s][i]) throw InputError(path, s, "no line for node " + std::to_string(i + 1));
    }
  }
  VrpProblem& p = inst.problem;
  p.name = inst.name;
  p.multi_trip = true;
  p.max_vehicles = inst.vehicles;
  p.coords.resize(n);
  p.demand.resize(n);
  p.window.resize(n);
  p.service.assign(n, 0.0);
  p.release.assign(n, 0.0);
  const bool per_node_service = data.count("SERVICE_TIME_SECTION") > 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.coords[i] = {data["NODE_COORD_SECTION"][i][0], data["NODE_COORD_SECTION"][i][1]};
    p.demand[i] = data["DEMAND_SECTION"][i][0];
    const auto& w = data["TIME_WINDOW_SECTION"][i];
    if (w[0] > w[1]) {
      throw InputError(path, "TIME_WINDOW_SECTION", "node " + std::to_string(i + 1) + ": the window closes before it opens");
    }
    p.window[i] = {kDimacsScale * w[0], kDimacsScale * w[1]};
    if (i == 0) continue;
    double svc = service_all;
    if (per_node_service) {
      if (!given["SERVICE_TIME_SECTION"][i])
        throw InputError(path, "SERVICE_TIME_SECTION", "no line for node " + std::to_string(i + 1));
      svc = data["SERVICE_TIME_SECTION"][i][0];
    }
    p.service[i] = kDimacsScale * svc;
    p.release[i] = kDimacsScale * data["RELEASE_TIME_SECTION"][i][0];
  }
  if (p.demand[0] != 0) throw InputError(path, "DEMAND_SECTION", "the depot (node 1) has a demand");
  p.distance.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = p.coords[i].first - p.coords[j].first;
      const double dy = p.coords[i].second - p.coords[j].second;
      p.distance[i][j] = std::floor(kDimacsScale * std::sqrt(dx * dx + dy * dy));  // DIMACS: truncated
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", e.what());
  }
  return inst;
}

MultiTripSolutionFile readMultiTripSolution(const std::string& path) {
  return parseMultiTripSolution(core::io::readInputFile(path), path);
}

MultiTripSolutionFile parseMultiTripSolution(const std::string& text, const std::string& path) {
  LineReader in(text, path);
  MultiTripSolutionFile f;
  VrpSolution& sol = f.solution;
  bool have_cost = false;
  std::string line;
  const auto after = [](const std::string& l, std::size_t key) {
    std::string rest = trimmed(l.substr(key));
    if (!rest.empty() && rest[0] == ':') rest = trimmed(rest.substr(1));
    return rest;
  };
  while (in.next(line)) {
    if (line.empty()) continue;
    if (line.rfind("Route", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) in.fail("expected \"Route #k: ...\"");
      std::istringstream ls(line.substr(colon + 1));
      std::vector<int> trips;
      Route trip;
      long long c = 0;
      const auto close = [&] {
        if (trip.empty()) in.fail("an empty trip (a 0 at the start or end of the route, or two 0s in a row)");
        trips.push_back(static_cast<int>(sol.routes.size()));
        sol.routes.push_back(std::move(trip));
        trip.clear();
      };
      while (ls >> c) {
        if (c < 0 || c >= static_cast<long long>(kMaxVrpNodes))
          in.fail("customer id " + std::to_string(c) + " out of range (ids start at 1, 0 is a reload)");
        if (c == 0) {
          close();
        } else {
          trip.push_back(static_cast<int>(c));
        }
      }
      if (!ls.eof()) in.fail("non-integer customer id");
      close();
      sol.vehicles.push_back(std::move(trips));
    } else if (line.rfind("Cost", 0) == 0) {
      if (have_cost) in.fail("Cost given twice");
      std::istringstream ls(after(line, 4));
      std::string rest;
      if (!(ls >> sol.cost) || (ls >> rest) || !std::isfinite(sol.cost)) in.fail("expected \"Cost: N\"");
      have_cost = true;
    } else if (line.rfind("Optimal", 0) == 0) {
      const std::string v = after(line, 7);
      if (v != "True" && v != "False") in.fail("expected \"Optimal: True\" or \"Optimal: False\"");
      f.optimal = v == "True";
    } else {
      in.fail("unexpected line \"" + core::excerpt(line) + "\"");
    }
  }
  if (!have_cost) throw InputError(path, "Cost", "missing");
  return f;
}

std::string formatMultiTripSolution(const VrpSolution& sol) {
  std::ostringstream out;
  int k = 0;
  const auto write = [&](const std::vector<int>& trips) {
    bool first = true;
    std::ostringstream line;
    for (int r : trips) {
      const Route& route = sol.routes[static_cast<std::size_t>(r)];
      if (route.empty()) continue;
      if (!first) line << " 0";
      first = false;
      for (int c : route) line << ' ' << c;
    }
    if (!first) out << "Route #" << ++k << ":" << line.str() << '\n';
  };
  if (sol.vehicles.empty()) {
    for (std::size_t r = 0; r < sol.routes.size(); ++r) write({static_cast<int>(r)});
  } else {
    for (const auto& trips : sol.vehicles) write(trips);
  }
  out << "Cost: " << formatCost(sol.cost) << '\n';
  return out.str();
}

}  // namespace gmaponet::logistics
