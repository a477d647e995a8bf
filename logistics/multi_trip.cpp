#include "logistics/multi_trip.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gmaponet::logistics {

namespace {

constexpr double kEps = 1e-9;
constexpr double kTimeEps = 1e-6;


/// One trip's departure window [earliest, latest], duration and own time warp.
struct TripWindow {
  int route = 0;
  RouteSegment summary;
};

/// Time warp added and the time the vehicle is ready again when `trip` leaves no earlier than `ready`.
std::pair<double, double> place(const RouteSegment& trip, double ready, double turnaround) {
  const double start = std::clamp(ready, trip.earliest, std::max(trip.earliest, trip.latest));
  const double warp = std::max(0.0, ready - trip.latest);
  return {warp, start + trip.duration + turnaround};
}

std::vector<std::vector<int>> listSchedule(const std::vector<TripWindow>& order, int fleet, double opening,
                                           double turnaround, bool best_fit, double& total_warp) {
  std::vector<std::vector<int>> vehicles;
  std::vector<double> ready;
  total_warp = 0.0;
  for (const TripWindow& t : order) {
    int best = -1;
    double best_warp = std::numeric_limits<double>::infinity();
    double best_ready = 0.0;
    double best_next = 0.0;
    for (std::size_t v = 0; v <= vehicles.size(); ++v) {
      if (v == vehicles.size() && fleet > 0 && static_cast<int>(vehicles.size()) >= fleet) break;
      const double r = v < vehicles.size() ? ready[v] : opening;
      const auto [warp, next] = place(t.summary, r, turnaround);
      // Least warp; among equals the vehicle that was ready latest (best fit: keeps early vehicles
      // free for tight windows) or, without windows, the one ready first (an early start, a short day).
      if (warp < best_warp - kTimeEps ||
          (warp < best_warp + kTimeEps && (best_fit ? r > best_ready : r < best_ready))) {
        best = static_cast<int>(v);
        best_warp = warp;
        best_ready = r;
        best_next = next;
      }
    }
    if (best == static_cast<int>(vehicles.size())) {
      vehicles.emplace_back();
      ready.push_back(opening);
    }
    vehicles[static_cast<std::size_t>(best)].push_back(t.route);
    ready[static_cast<std::size_t>(best)] = best_next;
    total_warp += best_warp;
  }
  return vehicles;
}

}  // namespace

ScheduleEvaluation evaluateSchedule(const VrpProblem& p, const std::vector<Route>& routes,
                                    const std::vector<std::vector<int>>& vehicles) {
  ScheduleEvaluation s;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    double ready = p.windowOf(0).earliest;
    bool used = false;
    for (int r : vehicles[v]) {
      const Route& route = routes[static_cast<std::size_t>(r)];
      if (route.empty()) continue;
      used = true;
      const RouteEvaluation e = evaluateRouteFrom(p, route, ready);
      s.distance += e.distance;
      s.cost += e.cost;
      s.time_warp += e.time_warp;
      s.excess_load += std::max(0.0, e.load - p.capacity);
      s.excess_distance += std::max(0.0, e.distance - p.max_route_distance);
      s.lateness += e.lateness;
      s.late += e.late;
      s.trips.push_back({r, static_cast<int>(v), e.depart, e.return_time});
      s.makespan = std::max(s.makespan, e.return_time);
      ready = e.return_time + p.turnaround;
    }
    s.vehicles_used += used ? 1 : 0;
  }
  return s;
}

std::vector<std::vector<int>> assignTrips(const SegmentAlgebra& algebra, const std::vector<Route>& routes) {
  const VrpProblem& p = algebra.problem();
  std::vector<TripWindow> trips;
  for (std::size_t r = 0; r < routes.size(); ++r) {
    if (routes[r].empty()) continue;
    RouteState s = algebra.start();
    for (int c : routes[r]) s = algebra.push(s, c);
    s = algebra.push(s, 0);
    trips.push_back({static_cast<int>(r), algebra.released(s.segment)});
  }
  const double opening = p.windowOf(0).earliest;
  const bool best_fit = p.hasTimeWindows();
  std::vector<std::vector<int>> best;
  double best_warp = std::numeric_limits<double>::infinity();
  double best_cost = std::numeric_limits<double>::infinity();
  // Orders tried: earliest departure, latest departure without lateness, and with deadlines the most
  // urgent first; the schedule of least time warp, then least cost, is kept.
  const int orders = p.hasDeadlines() ? 3 : 2;
  for (int key = 0; key < orders; ++key) {
    std::stable_sort(trips.begin(), trips.end(), [&](const TripWindow& a, const TripWindow& b) {
      if (key == 0) return a.summary.earliest < b.summary.earliest;
      if (key == 1) return a.summary.latest < b.summary.latest;
      return routeUrgency(p, routes[static_cast<std::size_t>(a.route)]) <
             routeUrgency(p, routes[static_cast<std::size_t>(b.route)]);
    });
    double warp = 0.0;
    std::vector<std::vector<int>> vehicles = listSchedule(trips, p.max_vehicles, opening, p.turnaround, best_fit, warp);
    const double cost = p.hasDeadlines() ? evaluateSchedule(p, routes, vehicles).cost : 0.0;
    if (warp < best_warp - kTimeEps || (warp < best_warp + kTimeEps && cost < best_cost - kEps)) {
      best_warp = warp;
      best_cost = cost;
      best = std::move(vehicles);
    }
    if (best_warp <= kTimeEps && !p.hasDeadlines()) break;
  }
  return best;
}

std::string checkSchedule(const VrpProblem& p, const VrpSolution& sol) {
  std::vector<std::vector<int>> vehicles = sol.vehicles;
  if (vehicles.empty()) {
    for (std::size_t r = 0; r < sol.routes.size(); ++r) vehicles.push_back({static_cast<int>(r)});
  }
  if (p.max_vehicles > 0 && vehicles.size() > static_cast<std::size_t>(p.max_vehicles)) {
    return std::to_string(vehicles.size()) + " vehicles, more than the fleet of " + std::to_string(p.max_vehicles);
  }
  std::vector<int> flown(sol.routes.size(), 0);
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    for (int r : vehicles[v]) {
      if (r < 0 || static_cast<std::size_t>(r) >= sol.routes.size())
        return "vehicle " + std::to_string(v + 1) + " flies unknown trip " + std::to_string(r);
      if (flown[static_cast<std::size_t>(r)]++) return "trip " + std::to_string(r) + " is flown twice";
    }
  }
  std::vector<int> seen(p.demand.size(), 0);
  for (int c : sol.unserved) {
    if (c >= 1 && static_cast<std::size_t>(c) < seen.size()) seen[static_cast<std::size_t>(c)] = 1;
  }
  for (std::size_t r = 0; r < sol.routes.size(); ++r) {
    if (!flown[r] && !sol.routes[r].empty()) return "trip " + std::to_string(r) + " is flown by no vehicle";
    for (int c : sol.routes[r]) {
      if (c < 1 || static_cast<std::size_t>(c) >= p.demand.size())
        return "trip " + std::to_string(r) + " visits unknown node " + std::to_string(c);
      if (seen[static_cast<std::size_t>(c)]++) return p.nodeName(c) + " is served twice";
    }
  }
  for (std::size_t c = 1; c < seen.size(); ++c) {
    if (!seen[c]) return p.nodeName(static_cast<int>(c)) + " is not served";
  }
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    double ready = p.windowOf(0).earliest;
    int k = 0;
    for (int r : vehicles[v]) {
      const Route& route = sol.routes[static_cast<std::size_t>(r)];
      if (route.empty()) continue;
      ++k;
      const std::string where = "vehicle " + std::to_string(v + 1) + ", trip " + std::to_string(k);
      if (routeLoad(p, route) > p.capacity + kEps)
        return where + " carries " + formatNumber(routeLoad(p, route)) + ", over the capacity " + formatNumber(p.capacity);
      if (routeDistance(p, route) > p.max_route_distance + kEps) return where + " exceeds the route distance limit";
      double t = std::max({ready, p.windowOf(0).earliest, routeRelease(p, route)});
      int prev = 0;
      for (int c : route) {
        t = std::max(t + p.travelTime(prev, c), p.windowOf(c).earliest);
        if (t > p.windowOf(c).latest + kTimeEps) {
          return where + " serves " + p.nodeName(c) + " at " + formatNumber(t) + ", after its window closes at " +
                 formatNumber(p.windowOf(c).latest);
        }
        t += p.serviceOf(c);
        prev = c;
      }
      t += p.travelTime(prev, 0);
      if (t > p.windowOf(0).latest + kTimeEps)
        return where + " returns to the depot at " + formatNumber(t) + ", after it closes at " + formatNumber(p.windowOf(0).latest);
      ready = t + p.turnaround;
    }
  }
  return {};
}

void dropInfeasible(const VrpProblem& p, VrpSolution& sol) {
  if (sol.vehicles.empty()) {
    for (std::size_t r = 0; r < sol.routes.size(); ++r) sol.vehicles.push_back({static_cast<int>(r)});
  }
  if (p.max_vehicles > 0 && sol.vehicles.size() > static_cast<std::size_t>(p.max_vehicles)) {
    for (std::size_t v = static_cast<std::size_t>(p.max_vehicles); v < sol.vehicles.size(); ++v) {
      for (int r : sol.vehicles[v]) {
        Route& route = sol.routes[static_cast<std::size_t>(r)];
        sol.unserved.insert(sol.unserved.end(), route.begin(), route.end());
        route.clear();
      }
    }
    sol.vehicles.resize(static_cast<std::size_t>(p.max_vehicles));
  }
  for (auto& trips : sol.vehicles) {
    double ready = p.windowOf(0).earliest;
    for (int r : trips) {
      Route& route = sol.routes[static_cast<std::size_t>(r)];
      while (!route.empty() && routeLoad(p, route) > p.capacity + kEps) {
        sol.unserved.push_back(route.back());
        route.pop_back();
      }
      // Dropping a customer never delays the others: the departure (the latest release date) can
      // only move earlier and waiting is allowed.
      double t = std::max({ready, p.windowOf(0).earliest, routeRelease(p, route)});
      int prev = 0;
      Route kept;
      for (int c : route) {
        const double start = std::max(t + p.travelTime(prev, c), p.windowOf(c).earliest);
        if (start > p.windowOf(c).latest + kTimeEps ||
            start + p.serviceOf(c) + p.travelTime(c, 0) > p.windowOf(0).latest + kTimeEps) {
          sol.unserved.push_back(c);
          continue;
        }
        t = start + p.serviceOf(c);
        prev = c;
        kept.push_back(c);
      }
      route = std::move(kept);
      if (route.empty()) continue;
      ready = evaluateRouteFrom(p, route, ready).return_time + p.turnaround;
    }
  }
  // Empty trips out, vehicle indices renumbered.
  std::vector<int> index(sol.routes.size(), -1);
  std::vector<Route> routes;
  for (std::size_t r = 0; r < sol.routes.size(); ++r) {
    if (sol.routes[r].empty()) continue;
    index[r] = static_cast<int>(routes.size());
    routes.push_back(std::move(sol.routes[r]));
  }
  std::vector<std::vector<int>> vehicles;
  for (const auto& trips : sol.vehicles) {
    std::vector<int> kept;
    for (int r : trips) {
      if (index[static_cast<std::size_t>(r)] >= 0) kept.push_back(index[static_cast<std::size_t>(r)]);
    }
    if (!kept.empty()) vehicles.push_back(std::move(kept));
  }
  sol.routes = std::move(routes);
  sol.vehicles = std::move(vehicles);
  std::sort(sol.unserved.begin(), sol.unserved.end());
  sol.cost = evaluateSchedule(p, sol.routes, sol.vehicles).cost;
}

}  // namespace gmaponet::logistics
