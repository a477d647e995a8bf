#pragma once
/// @file A logistics delivery instance: a world, a depot, customers with loads and a fleet of UAVs.
/// Format: docs/delivery-format.md ("gmaponet.delivery", version 1).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

struct Customer {
  std::string name;
  core::Cell cell;       ///< where the parcel is dropped (a free cell of the world)
  double load_kg = 0.0;  ///< parcel mass
  /// Soft: the parcel should be dropped by this time (s after the fleet starts); lateness is priced by
  /// DeliveryInstance::lateness_weight and counted in MTCR.
  std::optional<double> deadline_s;
  /// Hard: the drop happens within [earliest, latest] s; a UAV that arrives early waits at the drop point.
  std::optional<TimeWindow> window_s;
};

struct Fleet {
  int count = 1;             ///< UAVs flying in parallel; each flies its sorties one after another
  double capacity_kg = 3.0;  ///< payload of one sortie
};

struct DeliveryInstance {
  std::string name;
  std::string source;       ///< the file (or "command line") it was read from, for messages
  core::Scenario scenario;  ///< world and UAV; its start/goal are unused
  core::Cell depot;
  std::vector<Customer> customers;
  Fleet fleet;
  /// Timeliness term of the routing objective: F units (s) per second a drop is after its deadline.
  double lateness_weight = 10.0;

  bool hasDeadlines() const;
  bool hasWindows() const;
};

/// Node names, planar coordinates (cell centres), windows, deadlines and the lateness weight of the
/// instance copied onto its routing problem (node i = customer i − 1; the depot's window is open).
void addTimes(const DeliveryInstance& instance, VrpProblem& problem);

/// The maximum timeliness compliance rate the paper's eq 32 names, measured: of the customers with a
/// deadline, the fraction whose parcel was dropped by it.
struct Timeliness {
  int with_deadline = 0;
  int on_time = 0;
  double mtcr = 1.0;        ///< on_time / with_deadline (1 when no customer has a deadline)
  double lateness_s = 0.0;  ///< Σ max(0, drop − deadline)
  double max_lateness_s = 0.0;
  int with_window = 0;
  int window_violations = 0;      ///< drops outside their hard window (0 for a valid plan)
  std::vector<std::string> late;  ///< names of the late customers (the undelivered with a deadline included)
  int undelivered = 0;               ///< parcels never dropped (a failed or uncovered leg): never on time
  std::vector<std::string> missing;  ///< names of the undelivered customers
};

/// `drop_s[i]`: when customer i's parcel was dropped (after any wait for its window), +inf when it
/// never was (counted undelivered and, with a deadline, not on time; lateness sums the dropped). Throws
/// std::invalid_argument when the sizes differ.
Timeliness measureTimeliness(const DeliveryInstance& instance, const std::vector<double>& drop_s);
nlohmann::json toJson(const Timeliness& timeliness);

/// Throws core::InputError naming `source` and the field (cells outside the map or blocked, loads
/// above the capacity or the thrust limit of eq 34, a non-positive fleet …).
DeliveryInstance deliveryFromJson(const nlohmann::json& json, const std::string& source);
DeliveryInstance loadDelivery(const std::string& path);
nlohmann::json toJson(const DeliveryInstance& instance);

/// Places a CVRPLIB instance onto a world: coordinates are scaled into the map's horizontal extent
/// (keeping a margin of one cell), snapped to the nearest free cell at `layer`, and demands are scaled
/// so that the instance's vehicle capacity becomes `fleet.capacity_kg`. The depot is node 1.
struct CvrpPlacement {
  int layer = 0;  ///< z cell of the drop points
  Fleet fleet;
};
DeliveryInstance placeCvrpInstance(const std::string& vrp_path, const core::Scenario& scenario,
                                   const CvrpPlacement& placement);

}  // namespace gmaponet::logistics
