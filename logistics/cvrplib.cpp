#include "logistics/cvrplib.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "core/resource_limits.hpp"
#include "logistics/text_input.hpp"

namespace gmaponet::logistics {

using core::InputError;

namespace {

bool isSection(const std::string& s) {
  return s == "NODE_COORD_SECTION" || s == "DEMAND_SECTION" || s == "DEPOT_SECTION" || s == "EDGE_WEIGHT_SECTION" ||
         s == "DISPLAY_DATA_SECTION";
}

}  // namespace

CvrpInstance readCvrplib(const std::string& path) {
  return parseCvrplib(core::io::readInputFile(path), path);
}

CvrpInstance parseCvrplib(const std::string& text, const std::string& path) {
  LineReader in(text, path);
  CvrpInstance inst;
  std::size_t dimension = 0;
  std::string format;
  std::vector<double> weights;
  std::vector<double> demand;
  std::vector<char> have_coord;
  std::string line;
  std::string section;
  const auto number = [&](const std::string& value, const char* key) {
    std::istringstream ls(value);
    double v = 0.0;
    std::string rest;
    if (!(ls >> v) || (ls >> rest) || !std::isfinite(v)) in.fail(std::string(key) + " must be a number");
    return v;
  };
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
        } else if (key == "DIMENSION") {
          if (dimension != 0) in.fail("DIMENSION given twice");
          const double d = number(value, "DIMENSION");
          if (d != std::floor(d) || d < 2) in.fail("DIMENSION must be an integer >= 2");
          if (d > static_cast<double>(kMaxVrpNodes)) {
            in.fail("DIMENSION " + core::excerpt(value) + " exceeds the supported " + std::to_string(kMaxVrpNodes) +
                    " nodes (kMaxVrpNodes in logistics/vrp.hpp)");
          }
          // The distance matrix is dense: check its size before anything is allocated. Every node
          // also needs a demand line of at least 4 bytes ("N D\n"), so the text bounds it too.
          const std::string problem =
              core::memoryLimitProblem(8.0 * d * d, "the " + std::to_string(static_cast<long long>(d)) + "x" +
                                                        std::to_string(static_cast<long long>(d)) + " distance matrix");
          if (!problem.empty()) in.fail(problem);
          if (d > static_cast<double>(text.size()) / 4.0) {
            in.fail("DIMENSION " + core::excerpt(value) + " needs more lines than the " + std::to_string(text.size()) +
                    "-byte file can hold");
          }
          dimension = static_cast<std::size_t>(d);
        } else if (key == "CAPACITY") {
          inst.problem.capacity = number(value, "CAPACITY");
          if (!(inst.problem.capacity > 0)) in.fail("CAPACITY must be > 0");
        } else if (key == "EDGE_WEIGHT_TYPE") {
          if (value != "EUC_2D" && value != "EXPLICIT") in.fail("unsupported EDGE_WEIGHT_TYPE " + core::excerpt(value));
          inst.edge_weight_type = value;
        } else if (key == "EDGE_WEIGHT_FORMAT") {
          format = value;
        }
        continue;
      }
      if (!isSection(line)) in.fail("unknown section " + core::excerpt(line));
      section = line;
      if (dimension == 0) in.fail(section + " before DIMENSION");
      if (section == "NODE_COORD_SECTION") {
        inst.coords.assign(dimension, {0.0, 0.0});
        have_coord.assign(dimension, 0);
      }
      if (section == "DEMAND_SECTION") demand.assign(dimension, -1.0);
      continue;
    }
    std::istringstream ls(line);
    const auto node = [&](const char* expected) {
      long long id = 0;
      if (!(ls >> id)) in.fail(std::string("expected \"") + expected + "\"");
      if (id < 1 || static_cast<std::size_t>(id) > dimension)
        in.fail("node id out of range 1.." + std::to_string(dimension));
      return static_cast<std::size_t>(id - 1);
    };
    if (section == "NODE_COORD_SECTION" || section == "DISPLAY_DATA_SECTION") {
      const std::size_t id = node("id x y");
      double x = 0, y = 0;
      if (!(ls >> x >> y) || !std::isfinite(x) || !std::isfinite(y)) in.fail("expected \"id x y\" with finite numbers");
      if (section == "NODE_COORD_SECTION") {
        if (have_coord[id]) in.fail("node " + std::to_string(id + 1) + " given twice");
        have_coord[id] = 1;
        inst.coords[id] = {x, y};
      }
    } else if (section == "DEMAND_SECTION") {
      const std::size_t id = node("id demand");
      double q = 0;
      if (!(ls >> q) || !std::isfinite(q)) in.fail("expected \"id demand\"");
      if (q < 0) in.fail("negative demand");
      if (demand[id] >= 0) in.fail("demand of node " + std::to_string(id + 1) + " given twice");
      demand[id] = q;
    } else if (section == "EDGE_WEIGHT_SECTION") {
      double w = 0;
      while (ls >> w) {
        if (!std::isfinite(w) || w < 0) in.fail("edge weights must be finite and >= 0");
        if (weights.size() >= dimension * dimension) in.fail("more edge weights than DIMENSION allows");
        weights.push_back(w);
      }
      if (!ls.eof()) in.fail("non-numeric edge weight");
    } else if (section == "DEPOT_SECTION") {
      long long id = 0;
      if (!(ls >> id)) in.fail("expected a depot id");
      if (id != -1 && id != 1) in.fail("only node 1 as the depot is supported");
    } else {
      in.fail("data outside a section");
    }
  }
  if (dimension == 0) throw InputError(path, "DIMENSION", "missing");
  if (!(inst.problem.capacity > 0)) throw InputError(path, "CAPACITY", "missing");
  if (demand.empty()) throw InputError(path, "DEMAND_SECTION", "missing");
  for (std::size_t i = 0; i < demand.size(); ++i) {
    if (demand[i] < 0) throw InputError(path, "DEMAND_SECTION", "no demand for node " + std::to_string(i + 1));
  }
  for (std::size_t i = 0; i < have_coord.size(); ++i) {
    if (!have_coord[i])
      throw InputError(path, "NODE_COORD_SECTION", "no coordinates for node " + std::to_string(i + 1));
  }
  const std::size_t n = dimension;
  auto& d = inst.problem.distance;
  if (inst.edge_weight_type == "EUC_2D") {
    if (inst.coords.size() != n) throw InputError(path, "NODE_COORD_SECTION", "missing");
    d.assign(n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double dx = inst.coords[i].first - inst.coords[j].first;
        const double dy = inst.coords[i].second - inst.coords[j].second;
        d[i][j] = std::nearbyint(std::sqrt(dx * dx + dy * dy));  // TSPLIB nint
      }
  } else if (inst.edge_weight_type == "EXPLICIT") {
    std::size_t expected = 0;
    if (format == "LOWER_ROW" || format == "UPPER_ROW") {
      expected = n * (n - 1) / 2;
    } else if (format == "LOWER_DIAG_ROW") {
      expected = n * (n + 1) / 2;
    } else if (format == "FULL_MATRIX") {
      expected = n * n;
    } else {
      throw InputError(path, "EDGE_WEIGHT_FORMAT", "unsupported format '" + core::excerpt(format) + "'");
    }
    if (weights.size() != expected) {
      throw InputError(path, "EDGE_WEIGHT_SECTION",
                       std::to_string(weights.size()) + " weights, " + format + " of DIMENSION " + std::to_string(n) +
                           " needs " + std::to_string(expected));
    }
    d.assign(n, std::vector<double>(n, 0.0));
    std::size_t k = 0;
    if (format == "LOWER_ROW") {
      for (std::size_t i = 1; i < n; ++i)
        for (std::size_t j = 0; j < i; ++j) d[i][j] = d[j][i] = weights[k++];
    } else if (format == "FULL_MATRIX") {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) d[i][j] = weights[k++];
    } else if (format == "UPPER_ROW") {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) d[i][j] = d[j][i] = weights[k++];
    } else {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j <= i; ++j) d[i][j] = d[j][i] = weights[k++];
    }
  } else {
    throw InputError(path, "EDGE_WEIGHT_TYPE", "missing");
  }
  inst.problem.name = inst.name;
  inst.problem.demand = demand;
  inst.problem.coords = inst.coords;
  try {
    inst.problem.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", e.what());
  }
  return inst;
}

CvrpSolutionFile readCvrpSolution(const std::string& path) {
  return parseCvrpSolution(core::io::readInputFile(path), path);
}

CvrpSolutionFile parseCvrpSolution(const std::string& text, const std::string& path) {
  LineReader in(text, path);
  CvrpSolutionFile sol;
  bool have_cost = false;
  std::string line;
  while (in.next(line)) {
    if (line.empty()) continue;
    if (line.rfind("Route", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) in.fail("expected \"Route #k: ...\"");
      std::istringstream ls(line.substr(colon + 1));
      Route r;
      long long c = 0;
      while (ls >> c) {
        if (c < 1 || c >= static_cast<long long>(kMaxVrpNodes))
          in.fail("customer id " + std::to_string(c) + " out of range (ids start at 1, 0 is the depot)");
        r.push_back(static_cast<int>(c));
      }
      if (!ls.eof()) in.fail("non-integer customer id");
      sol.routes.push_back(std::move(r));
    } else if (line.rfind("Cost", 0) == 0) {
      if (have_cost) in.fail("Cost given twice");
      std::istringstream ls(line.substr(4));
      std::string rest;
      if (!(ls >> sol.cost) || (ls >> rest) || !std::isfinite(sol.cost)) in.fail("expected \"Cost N\"");
      have_cost = true;
    } else {
      in.fail("unexpected line \"" + core::excerpt(line) + "\"");
    }
  }
  if (!have_cost) throw InputError(path, "Cost", "missing");
  return sol;
}

std::string formatCost(double cost) {
  const double rounded = std::round(cost);
  if (std::abs(cost - rounded) < 1e-6) return std::to_string(static_cast<long long>(rounded));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", cost);
  std::string s = buf;
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string formatCvrpSolution(const std::vector<Route>& routes, double cost) {
  std::ostringstream out;
  int k = 0;
  for (const Route& r : routes) {
    if (r.empty()) continue;
    out << "Route #" << ++k << ":";
    for (int c : r) out << ' ' << c;
    out << '\n';
  }
  out << "Cost " << formatCost(cost) << '\n';
  return out.str();
}

}  // namespace gmaponet::logistics
