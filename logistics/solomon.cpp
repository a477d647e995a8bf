#include "logistics/solomon.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "core/resource_limits.hpp"
#include "logistics/text_input.hpp"

namespace gmaponet::logistics {

using core::InputError;

namespace {

bool startsWithDigit(const std::string& s) {
  return !s.empty() && std::isdigit(static_cast<unsigned char>(s[0]));
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

SolomonInstance readSolomon(const std::string& path, SolomonDistance distances) {
  return parseSolomon(core::io::readInputFile(path), path, distances);
}

SolomonInstance parseSolomon(const std::string& text, const std::string& path, SolomonDistance distances) {
  LineReader in(text, path);
  SolomonInstance inst;
  enum class Part { Name, Vehicle, VehicleHeader, VehicleData, Customer, CustomerHeader, Rows } part = Part::Name;
  struct Row {
    double x, y, demand, ready, due, service;
    int line;
  };
  std::vector<Row> rows;
  double capacity = 0.0;
  std::string line;
  while (in.next(line)) {
    if (line.empty()) continue;
    switch (part) {
      case Part::Name:
        inst.name = core::excerpt(line);
        part = Part::Vehicle;
        continue;
      case Part::Vehicle:
        if (line != "VEHICLE") in.fail("expected \"VEHICLE\", got \"" + core::excerpt(line) + "\"");
        part = Part::VehicleHeader;
        continue;
      case Part::VehicleHeader:
        if (line.find("NUMBER") == std::string::npos || line.find("CAPACITY") == std::string::npos) {
          in.fail("expected the header \"NUMBER CAPACITY\"");
        }
        part = Part::VehicleData;
        continue;
      case Part::VehicleData: {
        std::istringstream ls(line);
        long long number = 0;
        std::string rest;
        if (!(ls >> number >> capacity) || (ls >> rest)) in.fail("expected \"<number of vehicles> <capacity>\"");
        if (number < 1 || number > static_cast<long long>(kMaxVrpNodes)) in.fail("number of vehicles out of range");
        if (!(capacity > 0.0) || !std::isfinite(capacity)) in.fail("capacity must be > 0");
        inst.vehicles = static_cast<int>(number);
        part = Part::Customer;
        continue;
      }
      case Part::Customer:
        if (line != "CUSTOMER") in.fail("expected \"CUSTOMER\", got \"" + core::excerpt(line) + "\"");
        part = Part::CustomerHeader;
        continue;
      case Part::CustomerHeader:
        if (!startsWithDigit(line)) {  // the column titles
          part = Part::Rows;
          continue;
        }
        [[fallthrough]];
      case Part::Rows: {
        std::istringstream ls(line);
        double id = 0;
        Row r{};
        std::string rest;
        if (!(ls >> id >> r.x >> r.y >> r.demand >> r.ready >> r.due >> r.service) || (ls >> rest)) {
          in.fail("expected 7 numbers \"id x y demand ready due service\"");
        }
        part = Part::Rows;
        if (id != static_cast<double>(rows.size())) {
          in.fail("customer number " + num(id) + " where " + std::to_string(rows.size()) +
                  " was expected (rows in order from 0, the depot)");
        }
        if (rows.size() >= kMaxVrpNodes) {
          in.fail("more than the supported " + std::to_string(kMaxVrpNodes) +
                  " nodes (kMaxVrpNodes in logistics/vrp.hpp)");
        }
        for (double v : {r.x, r.y, r.demand, r.ready, r.due, r.service}) {
          if (!std::isfinite(v)) in.fail("numbers must be finite");
        }
        const std::string who = rows.empty() ? "the depot" : "customer " + num(id);
        if (r.demand < 0) in.fail(who + ": negative demand");
        if (r.demand > capacity) in.fail(who + ": demand " + num(r.demand) + " exceeds the capacity " + num(capacity));
        if (r.service < 0) in.fail(who + ": negative service time");
        if (r.ready > r.due) in.fail(who + ": ready time " + num(r.ready) + " after the due date " + num(r.due));
        if (rows.empty() && r.demand != 0) in.fail("the depot (row 0) has a demand");
        r.line = in.lineNumber();
        rows.push_back(r);
        continue;
      }
    }
  }
  if (part != Part::Rows) throw InputError(path, "", "incomplete file: no customer rows");
  if (rows.size() < 2) throw InputError(path, "CUSTOMER", "needs the depot and at least one customer");
  const std::size_t n = rows.size();
  // The distance matrix is dense: check its size before it is allocated.
  const std::string too_big =
      core::memoryLimitProblem(8.0 * static_cast<double>(n) * static_cast<double>(n),
                               "the " + std::to_string(n) + "x" + std::to_string(n) + " distance matrix");
  if (!too_big.empty()) throw InputError(path, "CUSTOMER", too_big);
  VrpProblem& p = inst.problem;
  p.name = inst.name;
  p.capacity = capacity;
  p.distance.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double d = std::hypot(rows[i].x - rows[j].x, rows[i].y - rows[j].y);
      p.distance[i][j] = distances == SolomonDistance::TruncatedOneDecimal ? std::floor(10.0 * d) / 10.0 : d;
    }
  for (const Row& r : rows) {
    p.demand.push_back(r.demand);
    p.window.push_back({r.ready, r.due});
    p.service.push_back(r.service);
    p.coords.emplace_back(r.x, r.y);
  }
  // A customer no vehicle can serve in time even alone: name its line.
  for (std::size_t i = 1; i < n; ++i) {
    const double arrive = std::max(rows[0].ready + p.distance[0][i], rows[i].ready);
    const double back = arrive + rows[i].service + p.distance[i][0];
    const std::string where = "line " + std::to_string(rows[i].line);
    if (arrive > rows[i].due + 1e-9) {
      throw InputError(path, where,
                       "customer " + std::to_string(i) + ": cannot be reached before its due date " + num(rows[i].due) +
                           " (earliest arrival " + num(arrive) + ")");
    }
    if (back > rows[0].due + 1e-9) {
      throw InputError(path, where,
                       "customer " + std::to_string(i) +
                           ": a vehicle serving it cannot be back before the depot closes at " + num(rows[0].due) +
                           " (earliest return " + num(back) + ")");
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", e.what());
  }
  return inst;
}

}  // namespace gmaponet::logistics
