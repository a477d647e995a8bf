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
    throw InputError(source, "fleet.capacity_kg",
                     "exceeds what the UAV can lift at v_min (eq 34): at most " + std::to_string(thrust_max_load) + " kg");
  }
}

}  // namespace

DeliveryInstance deliveryFromJson(const nlohmann::json& json, const std::string& source) {
  const JsonField root(json, source);
  root.allowOnly({"format", "version", "name", "scenario", "builtin", "depot", "customers", "fleet"});
  if (root.has("format") && root.at("format").string() != kFormat) {
    root.at("format").fail(std::string("expected \"") + kFormat + "\"");
  }
  if (root.at("version").integer() != 1) root.at("version").fail("unsupported version");
  DeliveryInstance d;
  d.name = root.stringOr("name", "");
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
    c.allowOnly({"name", "cell", "load_kg"});
    Customer cu;
    cu.name = c.stringOr("name", "c" + std::to_string(i + 1));
    cu.cell = cellFrom(c.at("cell"));
    checkFree(c.at("cell"), w, cu.cell);
    if (cu.cell == d.depot) c.at("cell").fail("customer at the depot");
    cu.load_kg = c.at("load_kg").numberIn(0.0, core::io::kMaxLoad_kg);
    if (cu.load_kg > d.fleet.capacity_kg) c.at("load_kg").fail("exceeds fleet.capacity_kg");
    d.customers.push_back(cu);
  }
  checkLoads(d, source);
  return d;
}

DeliveryInstance loadDelivery(const std::string& path) { return deliveryFromJson(core::io::readJsonFile(path), path); }

nlohmann::json toJson(const DeliveryInstance& d) {
  nlohmann::json customers = nlohmann::json::array();
  for (const auto& c : d.customers) {
    customers.push_back({{"name", c.name}, {"cell", {c.cell.x, c.cell.y, c.cell.z}}, {"load_kg", c.load_kg}});
  }
  return {{"format", kFormat},
          {"version", 1},
          {"name", d.name},
          {"scenario", core::io::toJson(d.scenario)},
          {"depot", {d.depot.x, d.depot.y, d.depot.z}},
          {"customers", customers},
          {"fleet", {{"count", d.fleet.count}, {"capacity_kg", d.fleet.capacity_kg}}}};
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
  d.scenario = scenario;
  d.fleet = placement.fleet;
  d.depot = snap(inst.coords[0].first, inst.coords[0].second);
  const double scale = placement.fleet.capacity_kg / inst.problem.capacity;
  for (std::size_t i = 1; i < inst.coords.size(); ++i) {
    d.customers.push_back({"c" + std::to_string(i), snap(inst.coords[i].first, inst.coords[i].second),
                           inst.problem.demand[i] * scale});
  }
  checkLoads(d, vrp_path);
  return d;
}

}  // namespace gmaponet::logistics
