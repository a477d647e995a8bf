#pragma once
/// @file A logistics delivery instance: a world, a depot, customers with loads and a fleet of UAVs.
/// Format: docs/delivery-format.md ("gmaponet.delivery", version 1).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"

namespace gmaponet::logistics {

struct Customer {
  std::string name;
  core::Cell cell;        ///< where the parcel is dropped (a free cell of the world)
  double load_kg = 0.0;   ///< parcel mass
};

struct Fleet {
  int count = 1;              ///< UAVs flying in parallel; each flies its sorties one after another
  double capacity_kg = 3.0;   ///< payload of one sortie
};

struct DeliveryInstance {
  std::string name;
  core::Scenario scenario;    ///< world and UAV; its start/goal are unused
  core::Cell depot;
  std::vector<Customer> customers;
  Fleet fleet;
};

/// Throws core::InputError naming `source` and the field (cells outside the map or blocked, loads
/// above the capacity or the thrust limit of eq 34, a non-positive fleet …).
DeliveryInstance deliveryFromJson(const nlohmann::json& json, const std::string& source);
DeliveryInstance loadDelivery(const std::string& path);
nlohmann::json toJson(const DeliveryInstance& instance);

/// Places a CVRPLIB instance onto a world: coordinates are scaled into the map's horizontal extent
/// (keeping a margin of one cell), snapped to the nearest free cell at `layer`, and demands are scaled
/// so that the instance's vehicle capacity becomes `fleet.capacity_kg`. The depot is node 1.
struct CvrpPlacement {
  int layer = 0;      ///< z cell of the drop points
  Fleet fleet;
};
DeliveryInstance placeCvrpInstance(const std::string& vrp_path, const core::Scenario& scenario,
                                   const CvrpPlacement& placement);

}  // namespace gmaponet::logistics
