#pragma once
/// @file Capacitated routing problems: customers with loads served from one depot by vehicles that
/// fly out and back, minimising distance (classic CVRP), the paper's objective F (eq 32), or eq 32 with
/// a timeliness term; optionally with hard time windows (VRPTW) and soft deadlines.
///
/// Time model (all times in the problem's time unit: seconds for deliveries, Solomon's units for
/// Solomon files): a vehicle leaves the depot at the depot's earliest time, travels each leg in
/// distance / speed, may wait when it arrives before a window opens (service starts at
/// max(arrival, earliest)), must start service no later than the window's latest time (hard), spends
/// the node's service time there, and must be back at the depot by the depot's latest time.
/// A deadline is soft: starting service after it costs `lateness_weight` per time unit late.

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace gmaponet::logistics {

/// Largest number of nodes (depot included) of a problem: the dense distance matrix of this size
/// takes 200 MB. Readers check it before allocating.
inline constexpr std::size_t kMaxVrpNodes = 5001;

/// How a route is priced.
struct RouteCostModel {
  /// Cruise speed: the time term of eq 32 is distance / speed (1 turns time into distance).
  double speed_mps = 1.0;
  /// ρ of eq 32 in cost units per (load unit × distance unit); 0 gives the classic CVRP cost.
  double energy_coeff = 0.0;
  /// Load still on board when the vehicle returns (eq 32's end load ϑ_{i,n_i}; 0 when all is delivered).
  double return_load = 0.0;
  /// Timeliness term: cost per time unit that a customer's service starts after its deadline.
  double lateness_weight = 10.0;
};

/// Hard time window on the start of service at a node.
struct TimeWindow {
  double earliest = 0.0;
  double latest = std::numeric_limits<double>::infinity();
};

/// A routing problem over nodes 0 … n: node 0 is the depot, 1 … n the customers.
struct VrpProblem {
  std::string name;
  std::vector<std::vector<double>> distance;  ///< (n+1)×(n+1), distance[i][j] from node i to node j
  std::vector<double> demand;                 ///< n+1 loads, demand[0] = 0
  double capacity = 0.0;                      ///< largest total load of one route
  double max_route_distance = std::numeric_limits<double>::infinity();  ///< e.g. range from T_max (eq 36)
  RouteCostModel cost;
  /// Optional, n+1 each (empty: none). window[0] bounds departure and return at the depot.
  std::vector<TimeWindow> window;
  std::vector<double> service;   ///< time spent at each node (service[0] = 0)
  std::vector<double> deadline;  ///< soft deadline per node (+inf: none; deadline[0] unused)
  /// Optional planar coordinates per node (n+1, empty: unknown); the HGS uses them to order routes and
  /// to skip SWAP* between routes whose polar sectors around the depot do not overlap.
  std::vector<std::pair<double, double>> coords;
  /// Optional node names for messages (n+1, empty: "customer i").
  std::vector<std::string> names;
  /// Optional release dates (n+1, empty: none; release[0] unused): a trip serving node i leaves the
  /// depot no earlier than release[i] (the goods arrive at the depot then; Cattaruzza et al. 2016).
  std::vector<double> release;
  /// Fleet size: at most this many vehicles fly (0: unbounded). A hard limit of the search.
  int max_vehicles = 0;
  /// Multi-trip: a vehicle flies several routes (trips) in sequence, reloading at the depot; the
  /// solution's `vehicles` says which vehicle flies which trips, and windows, deadlines and release
  /// dates are judged on that schedule (multi_trip.hpp). False: every route is its own vehicle.
  bool multi_trip = false;
  /// Multi-trip: time spent at the depot between two trips of a vehicle (reload, battery swap).
  double turnaround = 0.0;

  std::size_t customers() const { return demand.empty() ? 0 : demand.size() - 1; }
  bool hasTimeWindows() const { return !window.empty(); }
  bool hasDeadlines() const { return !deadline.empty(); }
  /// True when any time data (windows, service times or deadlines) is given.
  bool timed() const { return hasTimeWindows() || hasDeadlines() || hasReleaseDates(); }
  double travelTime(int from, int to) const {
    return distance[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)] / cost.speed_mps;
  }
  TimeWindow windowOf(int node) const { return window.empty() ? TimeWindow{} : window[static_cast<std::size_t>(node)]; }
  double serviceOf(int node) const { return service.empty() ? 0.0 : service[static_cast<std::size_t>(node)]; }
  double releaseOf(int node) const { return release.empty() ? 0.0 : release[static_cast<std::size_t>(node)]; }
  bool hasReleaseDates() const { return !release.empty(); }
  double deadlineOf(int node) const {
    return deadline.empty() ? std::numeric_limits<double>::infinity() : deadline[static_cast<std::size_t>(node)];
  }
  /// "customer 3" or the node's name when names are given.
  std::string nodeName(int node) const;

  /// Throws std::invalid_argument when sizes disagree, a demand exceeds the capacity, a distance is
  /// negative, a window is empty, or a customer cannot be served alone (depot → customer → depot within
  /// the capacity, the route distance limit and the time windows), naming the customer.
  void validate() const;
};

/// A route is the customers of one sortie in visiting order (depot implied at both ends).
using Route = std::vector<int>;

/// A set of routes serving every customer once.
struct VrpSolution {
  std::vector<Route> routes;
  double cost = 0.0;  ///< Σ routeCost (multi-trip: the cost of the schedule, multi_trip.hpp)
  /// Multi-trip problems: per vehicle, the indices into `routes` of its trips in the order flown
  /// (empty: every route is flown by its own vehicle from the depot's opening).
  std::vector<std::vector<int>> vehicles;
  /// Customers no route serves because the fleet limit leaves no room for them (reported, never
  /// silent); empty for a solution that serves everyone.
  std::vector<int> unserved;
};

/// Everything one pass over a route measures.
struct RouteEvaluation {
  double distance = 0.0;
  double load = 0.0;
  double flight_time = 0.0;  ///< Σ legs distance / speed (eq 32's time term)
  double energy = 0.0;       ///< Σ legs ϑ_leg g (eq 32's energy term before ρ)
  double lateness = 0.0;     ///< Σ max(0, service start − deadline)
  int late = 0;              ///< customers served after their deadline
  /// Σ over nodes of how much later than its window's latest time service would start (0 when every
  /// window is kept); time-warp semantics (Vidal et al. 2013): a late vehicle continues as if it had
  /// started service at the latest time, so later violations are counted on their own.
  double time_warp = 0.0;
  double depart = 0.0;       ///< leaves the depot
  double return_time = 0.0;  ///< back at the depot
  double cost = 0.0;         ///< flight_time + ρ · energy + lateness_weight · lateness
};

/// One forward pass: the reference evaluation every faster evaluation is tested against. The vehicle
/// leaves the depot at its earliest time or at the route's latest release date, whichever is later.
RouteEvaluation evaluateRoute(const VrpProblem& problem, const Route& route);
/// The same for a vehicle that is ready at the depot at `ready` (a later trip of a multi-trip
/// schedule): it leaves at max(ready, the depot's earliest time, the route's latest release date).
RouteEvaluation evaluateRouteFrom(const VrpProblem& problem, const Route& route, double ready);

/// Eq 32 for one sortie, Σ_legs g / v + ρ Σ_legs ϑ_leg g, where the load ϑ on a leg is what is still on
/// board (the route's total demand minus what was delivered so far; the return leg carries
/// `cost.return_load`), plus the timeliness term `lateness_weight` · Σ lateness when deadlines are
/// given. With the default model this is the route's length.
double routeCost(const VrpProblem& problem, const Route& route);
/// Length of a sortie, depot to depot.
double routeDistance(const VrpProblem& problem, const Route& route);
double routeLoad(const VrpProblem& problem, const Route& route);
/// Start of service at each customer of the route (waiting included), in visiting order.
std::vector<double> serviceStartTimes(const VrpProblem& problem, const Route& route);
/// Capacity, route distance limit and time windows kept.
bool routeFeasible(const VrpProblem& problem, const Route& route);

/// The earliest deadline or window end among the route's customers (+inf when none): sorties of a
/// multi-trip schedule are flown most urgent first.
double routeUrgency(const VrpProblem& problem, const Route& route);

/// The latest release date among the route's customers (0 when none).
double routeRelease(const VrpProblem& problem, const Route& route);

/// Empty when the solution is feasible; else one sentence saying what is wrong (a customer missing or
/// served twice, a route over capacity, over the distance limit or outside a time window, more
/// vehicles than `max_vehicles`; multi-trip problems: checkSchedule of multi_trip.hpp). Customers in
/// `unserved` are not reported missing (the caller reports them).
std::string checkSolution(const VrpProblem& problem, const VrpSolution& solution);

/// Σ routeCost over the routes.
double solutionCost(const VrpProblem& problem, const std::vector<Route>& routes);

/// A number as the feasibility messages print it: std::to_string without its trailing zeros.
std::string formatNumber(double v);

}  // namespace gmaponet::logistics
