#include "logistics/delivery.hpp"

#include <cmath>
#include <limits>

#include "core/builtin_scenarios.hpp"
#include "core/error.hpp"
#include "core/io/json_reader.hpp"
#include "core/io/scenario_json.hpp"
#include "logistics/cvrplib.hpp"

namespace gmaponet::logistics {

using core::InputError;
using core::io::JsonField;

namespace {

constexpr const char* kFormat = "gmaponet.delivery";

core::Cell cellFrom(const JsonField& f) {
  const auto v = f.integers();
  if (v.size() == 2) return {v[0], v[1], 0};
  if (v.size() == 3) return {v[0], v[1], v[2]};
  f.fail("expected a cell [x, y] or [x, y, z]");
}

void checkFree(const JsonField& f, const core::World& w, const core::Cell& c) {
  if (!w.grid().inBounds(c)) f.fail("cell outside the map");
  if (!w.staticFree(c)) f.fail("cell inside an obstacle");
}

void checkLoads(const DeliveryInstance& d, const std::string& source) {
  const double thrust_max_load = [&] {
    // Largest payload that still allows v_min under eq 34.
    const core::UavParams& u = d.scenario.uav;
    const double drag = u.drag_coeff_ns2_m2 * u.min_speed_mps * u.min_speed_mps;
    const double g = std::sqrt(std::max(0.0, u.max_thrust_n * u.max_thrust_n - drag * drag));
    return g / core::kGravity - u.empty_mass_kg;
  }();
  if (d.fleet.capacity_kg > thrust_max_load) {
    throw InputError(
        source, "fleet.capacity_kg",
        "exceeds what the UAV can lift at v_min (eq 34): at most " + std::to_string(thrust_max_load) + " kg");
  }
}

// Deadline and window of one customer; a window that even a straight flight at v_max from the depot
// cannot reach is rejected here (the exact check on the A* distances happens when solving).
void readTimes(const JsonField& c, const DeliveryInstance& d, Customer& cu) {
  if (c.has("deadline_s")) {
    const double t = c.at("deadline_s").number();
    if (!(t >= 0.0) || !std::isfinite(t)) c.at("deadline_s").fail("must be finite and >= 0");
    cu.deadline_s = t;
  }
  if (!c.has("window_s")) return;
  const JsonField f = c.at("window_s");
  const std::vector<double> w = f.numbers();
  if (w.size() != 2) f.fail("expected [earliest, latest] in s");
  if (!(w[0] >= 0.0) || !std::isfinite(w[0]) || !std::isfinite(w[1])) f.fail("times must be finite and >= 0");
  if (w[0] > w[1]) f.fail("earliest " + std::to_string(w[0]) + " is after latest " + std::to_string(w[1]));
  const core::World& world = d.scenario.world;
  const double cell = world.cellSize();
  const double dx = (cu.cell.x - d.depot.x) * cell, dy = (cu.cell.y - d.depot.y) * cell,
               dz = (cu.cell.z - d.depot.z) * cell;
  const double fastest = std::sqrt(dx * dx + dy * dy + dz * dz) / d.scenario.uav.max_speed_mps;
  if (fastest > w[1]) {
    f.fail("cannot be kept: even a straight flight from the depot at v_max takes " + std::to_string(fastest) +
           " s, after the window closes at " + std::to_string(w[1]) + " s");
  }
  cu.window_s = TimeWindow{w[0], w[1]};
}

}  // namespace

bool DeliveryInstance::hasDeadlines() const {
  for (const auto& c : customers) {
    if (c.deadline_s) return true;
  }
  return false;
}

bool DeliveryInstance::hasWindows() const {
  for (const auto& c : customers) {
    if (c.window_s) return true;
  }
  return false;
}

void addTimes(const DeliveryInstance& d, VrpProblem& p) {
  const std::size_t n = d.customers.size();
  const double cell = d.scenario.world.cellSize();
  p.names = {"depot"};
  p.coords = {{d.depot.x * cell, d.depot.y * cell}};
  for (const Customer& c : d.customers) {
    p.names.push_back(c.name);
    p.coords.emplace_back(c.cell.x * cell, c.cell.y * cell);
  }
  p.window.clear();
  p.deadline.clear();
  if (d.hasWindows()) {
    p.window.assign(n + 1, TimeWindow{});
    for (std::size_t i = 0; i < n; ++i) {
      if (d.customers[i].window_s) p.window[i + 1] = *d.customers[i].window_s;
    }
  }
  if (d.hasDeadlines()) {
    p.deadline.assign(n + 1, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) {
      if (d.customers[i].deadline_s) p.deadline[i + 1] = *d.customers[i].deadline_s;
    }
  }
  p.cost.lateness_weight = d.lateness_weight;
}

Timeliness measureTimeliness(const DeliveryInstance& d, const std::vector<double>& drop_s) {
  if (drop_s.size() != d.customers.size()) throw std::invalid_argument("measureTimeliness: one drop time per customer");
  Timeliness t;
  for (std::size_t i = 0; i < d.customers.size(); ++i) {
    const Customer& c = d.customers[i];
    if (!std::isfinite(drop_s[i])) {
      // Never dropped (its leg failed, or no sortie covered it): not on time, whatever its deadline.
      ++t.undelivered;
      t.missing.push_back(c.name);
      if (c.deadline_s) {
        ++t.with_deadline;
        t.late.push_back(c.name);
      }
      if (c.window_s) ++t.with_window;
      continue;
    }
    if (c.deadline_s) {
      ++t.with_deadline;
      const double late = drop_s[i] - *c.deadline_s;
      if (late <= 1e-9) {
        ++t.on_time;
      } else {
        t.lateness_s += late;
        t.max_lateness_s = std::max(t.max_lateness_s, late);
        t.late.push_back(c.name);
      }
    }
    if (c.window_s) {
      ++t.with_window;
      if (drop_s[i] < c.window_s->earliest - 1e-9 || drop_s[i] > c.window_s->latest + 1e-9) ++t.window_violations;
    }
  }
  t.mtcr = t.with_deadline == 0 ? 1.0 : static_cast<double>(t.on_time) / static_cast<double>(t.with_deadline);
  return t;
}

nlohmann::json toJson(const Timeliness& t) {
  return {{"customers_with_deadline", t.with_deadline},
          {"on_time", t.on_time},
          {"mtcr", t.mtcr},
          {"lateness_s", t.lateness_s},
          {"max_lateness_s", t.max_lateness_s},
          {"late", t.late},
          {"customers_with_window", t.with_window},
          {"window_violations", t.window_violations},
          {"undelivered", t.undelivered},
          {"undelivered_customers", t.missing}};
}

DeliveryInstance deliveryFromJson(const nlohmann::json& json, const std::string& source) {
  const JsonField root(json, source);
  root.allowOnly(
      {"format", "version", "name", "scenario", "builtin", "depot", "customers", "fleet", "lateness_weight"});
  if (root.has("format") && root.at("format").string() != kFormat) {
    root.at("format").fail(std::string("expected \"") + kFormat + "\"");
  }
  if (root.at("version").integer() != 1) root.at("version").fail("unsupported version");
  DeliveryInstance d;
  d.name = root.stringOr("name", "");
  d.source = source;
  if (root.has("lateness_weight")) {
    d.lateness_weight = root.at("lateness_weight").number();
    if (!(d.lateness_weight >= 0.0) || !std::isfinite(d.lateness_weight))
      root.at("lateness_weight").fail("must be finite and >= 0");
  }
  if (root.has("scenario") == root.has("builtin")) root.fail("give exactly one of \"scenario\" and \"builtin\"");
  if (root.has("builtin")) {
    try {
      d.scenario = core::builtinScenario(root.at("builtin").string());
    } catch (const std::invalid_argument& e) {
      root.at("builtin").fail(e.what());
    }
  } else {
    // An embedded scenario; its start/goal must still be valid cells.
    d.scenario = core::io::scenarioFromJson(root.at("scenario").raw(), source, "scenario");
  }
  const core::World& w = d.scenario.world;
  d.depot = cellFrom(root.at("depot"));
  checkFree(root.at("depot"), w, d.depot);
  const JsonField fleet = root.at("fleet");
  fleet.allowOnly({"count", "capacity_kg"});
  d.fleet.count = fleet.at("count").integer();
  if (d.fleet.count < 1) fleet.at("count").fail("must be >= 1");
  d.fleet.capacity_kg = fleet.at("capacity_kg").positive();
  if (d.fleet.capacity_kg > core::io::kMaxLoad_kg) fleet.at("capacity_kg").fail("above the load range");
  const JsonField cs = root.at("customers");
  if (cs.size() == 0) cs.fail("needs at least one customer");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const JsonField c = cs.at(i);
    c.allowOnly({"name", "cell", "load_kg", "deadline_s", "window_s"});
    Customer cu;
    cu.name = c.stringOr("name", "c" + std::to_string(i + 1));
    cu.cell = cellFrom(c.at("cell"));
    checkFree(c.at("cell"), w, cu.cell);
    if (cu.cell == d.depot) c.at("cell").fail("customer at the depot");
    cu.load_kg = c.at("load_kg").numberIn(0.0, core::io::kMaxLoad_kg);
    if (cu.load_kg > d.fleet.capacity_kg) c.at("load_kg").fail("exceeds fleet.capacity_kg");
    readTimes(c, d, cu);
    d.customers.push_back(cu);
  }
  checkLoads(d, source);
  return d;
}

DeliveryInstance loadDelivery(const std::string& path) {
  return deliveryFromJson(core::io::readJsonFile(path), path);
}

nlohmann::json toJson(const DeliveryInstance& d) {
  nlohmann::json customers = nlohmann::json::array();
  for (const auto& c : d.customers) {
    nlohmann::json j{{"name", c.name}, {"cell", {c.cell.x, c.cell.y, c.cell.z}}, {"load_kg", c.load_kg}};
    if (c.deadline_s) j["deadline_s"] = *c.deadline_s;
    if (c.window_s) j["window_s"] = {c.window_s->earliest, c.window_s->latest};
    customers.push_back(j);
  }
  nlohmann::json out{{"format", kFormat},
                     {"version", 1},
                     {"name", d.name},
                     {"scenario", core::io::toJson(d.scenario)},
                     {"depot", {d.depot.x, d.depot.y, d.depot.z}},
                     {"customers", customers},
                     {"fleet", {{"count", d.fleet.count}, {"capacity_kg", d.fleet.capacity_kg}}}};
  if (d.hasDeadlines()) out["lateness_weight"] = d.lateness_weight;
  return out;
}

DeliveryInstance placeCvrpInstance(const std::string& vrp_path, const core::Scenario& scenario,
                                   const CvrpPlacement& placement) {
  const CvrpInstance inst = readCvrplib(vrp_path);
  if (inst.coords.empty()) throw InputError(vrp_path, "NODE_COORD_SECTION", "needed to place the instance on a map");
  const core::VoxelGrid& g = scenario.world.grid();
  if (placement.layer < 0 || placement.layer >= g.nz()) {
    throw InputError("command line", "--layer", "outside the map's " + std::to_string(g.nz()) + " layers");
  }
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  for (const auto& [x, y] : inst.coords) {
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  }
  const double span = std::max({max_x - min_x, max_y - min_y, 1e-9});
  const double usable = std::min(g.nx(), g.ny()) - 3.0;  // one-cell margin on each side
  std::vector<core::Cell> taken;
  auto snap = [&](double x, double y) -> core::Cell {
    const int cx = 1 + static_cast<int>(std::lround((x - min_x) / span * usable));
    const int cy = 1 + static_cast<int>(std::lround((y - min_y) / span * usable));
    // Nearest free, unused cell in growing square rings.
    for (int r = 0; r < std::max(g.nx(), g.ny()); ++r) {
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
          const core::Cell c{cx + dx, cy + dy, placement.layer};
          if (!g.inBounds(c) || !scenario.world.staticFree(c)) continue;
          if (std::find(taken.begin(), taken.end(), c) != taken.end()) continue;
          taken.push_back(c);
          return c;
        }
    }
    throw InputError(vrp_path, "NODE_COORD_SECTION", "no free cell left on layer " + std::to_string(placement.layer));
  };
  DeliveryInstance d;
  d.name = inst.name + "@" + scenario.name;
  d.source = vrp_path;
  d.scenario = scenario;
  d.fleet = placement.fleet;
  d.depot = snap(inst.coords[0].first, inst.coords[0].second);
  const double scale = placement.fleet.capacity_kg / inst.problem.capacity;
  for (std::size_t i = 1; i < inst.coords.size(); ++i) {
    Customer c;
    c.name = "c" + std::to_string(i);
    c.cell = snap(inst.coords[i].first, inst.coords[i].second);
    c.load_kg = inst.problem.demand[i] * scale;
    d.customers.push_back(c);
  }
  checkLoads(d, vrp_path);
  return d;
}

}  // namespace gmaponet::logistics
