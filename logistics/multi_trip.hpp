#pragma once
/// @file Multi-trip schedules: the routes of a solution are trips, and each of at most `max_vehicles`
/// vehicles flies its trips in sequence, reloading at the depot between them (multi-trip VRP with time
/// windows and release dates, Cattaruzza, Absi & Feillet 2016, "The Multi-Trip Vehicle Routing
/// Problem with Time Windows and Release Dates", Transportation Science 50(2)).
///
/// Time model (vrp.hpp's, per vehicle): the vehicle is ready at the depot's earliest time; a trip
/// leaves at max(ready, latest release date of its customers); service starts at max(arrival,
/// earliest), must not start after the window's latest time, and the vehicle is back at the depot by
/// the depot's latest time; after a trip the vehicle is ready again `turnaround` later. Windows,
/// deadlines and release dates are judged on these times, not as if every trip left at the opening.
///
/// Assignment of trips to vehicles (assignTrips): a list-scheduling heuristic on the trips' departure
/// windows (the time-warp summary of Vidal et al. 2013 with the release date folded in): trips in
/// order of their earliest departure (and, as a second try, of their latest departure without
/// lateness; with soft deadlines also most urgent first), each given to the vehicle on which it adds
/// the least time warp, among equals the latest-ready one (best fit) when there are windows, else the
/// one ready first; the order giving the least time warp, then the least cost, is kept.

#include <string>
#include <vector>

#include "logistics/route_segment.hpp"
#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

/// One trip as flown in a schedule.
struct TripTiming {
  int route = 0;       ///< index into the solution's routes
  int vehicle = 0;     ///< index into the solution's vehicles
  double depart = 0.0; ///< leaves the depot
  double back = 0.0;   ///< back at the depot (service at every customer done)
};

/// Everything one pass over a schedule measures.
struct ScheduleEvaluation {
  double distance = 0.0;
  double cost = 0.0;         ///< Σ over trips of routeCost's terms, lateness on the scheduled times
  double time_warp = 0.0;    ///< Σ over trips, on the scheduled times (time-warp semantics, vrp.hpp)
  double excess_load = 0.0;  ///< Σ over trips of the load above the capacity
  double excess_distance = 0.0;
  double lateness = 0.0;  ///< Σ max(0, service start − deadline)
  int late = 0;
  int vehicles_used = 0;
  double makespan = 0.0;  ///< the last vehicle back
  std::vector<TripTiming> trips;
};

/// The schedule of `vehicles` (per vehicle, indices into `routes` in flying order). Routes that no
/// vehicle flies are not evaluated.
ScheduleEvaluation evaluateSchedule(const VrpProblem& problem, const std::vector<Route>& routes,
                                    const std::vector<std::vector<int>>& vehicles);

/// Trips assigned to at most `problem.max_vehicles` vehicles (every trip to its own vehicle when it is
/// 0), as described in the file comment. Empty routes are left out.
std::vector<std::vector<int>> assignTrips(const SegmentAlgebra& algebra, const std::vector<Route>& routes);

/// Empty when the multi-trip solution is feasible: every customer served once (or listed unserved),
/// every route flown by exactly one vehicle, at most `max_vehicles` vehicles, every trip within the
/// capacity and the distance limit, leaving no earlier than its release dates, every window kept and
/// every vehicle back before the depot closes. Else one sentence naming the vehicle, the trip and the
/// customer. An empty `vehicles` means one vehicle per route.
std::string checkSchedule(const VrpProblem& problem, const VrpSolution& solution);

/// Makes a schedule feasible by leaving customers out: per vehicle in flying order, a trip over the
/// capacity drops its last customers, a customer whose window would be missed is skipped, and a trip
/// that would return after the depot closes is dropped whole. The left-out customers are appended to
/// `solution.unserved`; empty trips are removed and `solution.cost` is recomputed.
void dropInfeasible(const VrpProblem& problem, VrpSolution& solution);

}  // namespace gmaponet::logistics
