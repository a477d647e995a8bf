#include "logistics/cvrplib.hpp"

#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "core/resource_limits.hpp"

namespace gmaponet::logistics {

using core::InputError;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

CvrpInstance readCvrplib(const std::string& path) { return parseCvrplib(core::io::readInputFile(path), path); }

CvrpInstance parseCvrplib(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  CvrpInstance inst;
  int dimension = 0;
  std::string format;
  std::vector<double> weights;
  std::vector<double> demand;
  int line_no = 0;
  std::string line;
  std::string section;
  auto fail = [&](const std::string& what) { throw InputError(path, "line " + std::to_string(line_no), what); };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t == "EOF") break;
    const auto colon = t.find(':');
    if (std::isalpha(static_cast<unsigned char>(t[0]))) {
      if (colon != std::string::npos) {
        const std::string key = trim(t.substr(0, colon));
        const std::string value = trim(t.substr(colon + 1));
        if (key == "NAME") {
          inst.name = value;
        } else if (key == "DIMENSION") {
          // Sections are sized when they start: a second DIMENSION would disagree with them.
          if (dimension != 0) fail("DIMENSION given twice");
          try {
            dimension = std::stoi(value);
          } catch (const std::exception&) {
            fail("DIMENSION must be an integer");
          }
          if (dimension < 2) fail("DIMENSION must be >= 2");
          // The distance matrix is dense: check its size before anything is allocated. Every node
          // also needs a demand line of at least 4 bytes ("N D\n"), so the text bounds it too.
          const std::string problem = core::memoryLimitProblem(
              8.0 * static_cast<double>(dimension) * static_cast<double>(dimension),
              "the " + std::to_string(dimension) + "x" + std::to_string(dimension) + " distance matrix");
          if (!problem.empty()) fail(problem);
          if (static_cast<double>(dimension) > static_cast<double>(text.size()) / 4.0) {
            fail("DIMENSION " + std::to_string(dimension) + " needs more lines than the " +
                 std::to_string(text.size()) + "-byte file can hold");
          }
        } else if (key == "CAPACITY") {
          try {
            inst.problem.capacity = std::stod(value);
          } catch (const std::exception&) {
            fail("CAPACITY must be a number");
          }
        } else if (key == "EDGE_WEIGHT_TYPE") {
          inst.edge_weight_type = value;
          if (value != "EUC_2D" && value != "EXPLICIT") fail("unsupported EDGE_WEIGHT_TYPE " + core::excerpt(value));
        } else if (key == "EDGE_WEIGHT_FORMAT") {
          format = value;
        }
        continue;
      }
      section = t;
      if (section != "NODE_COORD_SECTION" && section != "DEMAND_SECTION" && section != "DEPOT_SECTION" &&
          section != "EDGE_WEIGHT_SECTION" && section != "DISPLAY_DATA_SECTION") {
        fail("unknown section " + core::excerpt(section));
      }
      if (dimension < 2) fail(section + " before DIMENSION");
      if (section == "NODE_COORD_SECTION") inst.coords.assign(static_cast<std::size_t>(dimension), {0.0, 0.0});
      if (section == "DEMAND_SECTION") demand.assign(static_cast<std::size_t>(dimension), -1.0);
      continue;
    }
    std::istringstream ls(t);
    if (section == "NODE_COORD_SECTION" || section == "DISPLAY_DATA_SECTION") {
      int id = 0;
      double x = 0, y = 0;
      if (!(ls >> id >> x >> y)) fail("expected \"id x y\"");
      if (id < 1 || id > dimension) fail("node id out of range");
      if (section == "NODE_COORD_SECTION") inst.coords[static_cast<std::size_t>(id - 1)] = {x, y};
    } else if (section == "DEMAND_SECTION") {
      int id = 0;
      double q = 0;
      if (!(ls >> id >> q)) fail("expected \"id demand\"");
      if (id < 1 || id > dimension) fail("node id out of range");
      if (q < 0) fail("negative demand");
      demand[static_cast<std::size_t>(id - 1)] = q;
    } else if (section == "EDGE_WEIGHT_SECTION") {
      double w = 0;
      while (ls >> w) weights.push_back(w);
      if (!ls.eof()) fail("non-numeric edge weight");
    } else if (section == "DEPOT_SECTION") {
      int id = 0;
      if (!(ls >> id)) fail("expected a depot id");
      if (id != -1 && id != 1) fail("only node 1 as the depot is supported");
    } else {
      fail("data outside a section");
    }
  }
  if (dimension < 2) throw InputError(path, "DIMENSION", "missing");
  if (!(inst.problem.capacity > 0)) throw InputError(path, "CAPACITY", "missing or not > 0");
  if (demand.empty()) throw InputError(path, "DEMAND_SECTION", "missing");
  for (std::size_t i = 0; i < demand.size(); ++i) {
    if (demand[i] < 0) throw InputError(path, "DEMAND_SECTION", "no demand for node " + std::to_string(i + 1));
  }
  const auto n = static_cast<std::size_t>(dimension);
  auto& d = inst.problem.distance;
  d.assign(n, std::vector<double>(n, 0.0));
  if (inst.edge_weight_type == "EUC_2D") {
    if (inst.coords.size() != n) throw InputError(path, "NODE_COORD_SECTION", "missing");
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double dx = inst.coords[i].first - inst.coords[j].first;
        const double dy = inst.coords[i].second - inst.coords[j].second;
        d[i][j] = std::nearbyint(std::sqrt(dx * dx + dy * dy));  // TSPLIB nint
      }
  } else if (inst.edge_weight_type == "EXPLICIT") {
    std::size_t k = 0;
    auto take = [&]() {
      if (k >= weights.size()) throw InputError(path, "EDGE_WEIGHT_SECTION", "too few weights");
      return weights[k++];
    };
    if (format == "LOWER_ROW") {
      for (std::size_t i = 1; i < n; ++i)
        for (std::size_t j = 0; j < i; ++j) d[i][j] = d[j][i] = take();
    } else if (format == "FULL_MATRIX") {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) d[i][j] = take();
    } else if (format == "UPPER_ROW") {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) d[i][j] = d[j][i] = take();
    } else if (format == "LOWER_DIAG_ROW") {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j <= i; ++j) d[i][j] = d[j][i] = take();
    } else {
      throw InputError(path, "EDGE_WEIGHT_FORMAT", "unsupported format '" + core::excerpt(format) + "'");
    }
    if (k != weights.size()) throw InputError(path, "EDGE_WEIGHT_SECTION", "too many weights");
  } else {
    throw InputError(path, "EDGE_WEIGHT_TYPE", "missing");
  }
  inst.problem.name = inst.name;
  inst.problem.demand = demand;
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
  std::istringstream in(text);
  CvrpSolutionFile sol;
  bool have_cost = false;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t.rfind("Route", 0) == 0) {
      const auto colon = t.find(':');
      if (colon == std::string::npos) throw InputError(path, "line " + std::to_string(line_no), "expected \"Route #k: …\"");
      std::istringstream ls(t.substr(colon + 1));
      Route r;
      int c = 0;
      while (ls >> c) {
        // Customers are numbered from 1 (0 is the depot, never listed).
        if (c < 1) {
          throw InputError(path, "line " + std::to_string(line_no), "customer ids start at 1, got " + std::to_string(c));
        }
        r.push_back(c);
      }
      if (!ls.eof()) throw InputError(path, "line " + std::to_string(line_no), "non-integer customer id");
      sol.routes.push_back(std::move(r));
    } else if (t.rfind("Cost", 0) == 0) {
      std::istringstream ls(t.substr(4));
      if (!(ls >> sol.cost)) throw InputError(path, "line " + std::to_string(line_no), "expected \"Cost N\"");
      have_cost = true;
    } else {
      throw InputError(path, "line " + std::to_string(line_no), "unexpected line \"" + core::excerpt(t) + "\"");
    }
  }
  if (!have_cost) throw InputError(path, "Cost", "missing");
  return sol;
}

}  // namespace gmaponet::logistics
