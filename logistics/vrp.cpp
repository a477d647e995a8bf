#include "logistics/vrp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "logistics/multi_trip.hpp"

namespace gmaponet::logistics {

namespace {

constexpr double kEps = 1e-9;
/// Time tolerance for windows: Solomon times are sums of one-decimal values, exact up to rounding.
constexpr double kTimeEps = 1e-6;


}  // namespace

std::string VrpProblem::nodeName(int node) const {
  if (static_cast<std::size_t>(node) < names.size() && !names[static_cast<std::size_t>(node)].empty()) {
    return "customer '" + names[static_cast<std::size_t>(node)] + "'";
  }
  return "customer " + std::to_string(node);
}

void VrpProblem::validate() const {
  const std::size_t n = demand.size();
  if (n < 2) throw std::invalid_argument("vrp: needs a depot and at least one customer");
  if (n > kMaxVrpNodes) {
    throw std::invalid_argument("vrp: " + std::to_string(n) + " nodes, more than the supported " +
                                std::to_string(kMaxVrpNodes) + " (kMaxVrpNodes)");
  }
  if (distance.size() != n) throw std::invalid_argument("vrp: distance matrix and demands differ in size");
  for (const auto& row : distance) {
    if (row.size() != n) throw std::invalid_argument("vrp: distance matrix is not square");
    for (double d : row) {
      if (!(d >= 0.0) || !std::isfinite(d)) throw std::invalid_argument("vrp: distances must be finite and >= 0");
    }
  }
  if (!(capacity > 0.0) || !std::isfinite(capacity))
    throw std::invalid_argument("vrp: capacity must be finite and > 0");
  if (demand[0] != 0.0) throw std::invalid_argument("vrp: the depot has no demand");
  if (!(cost.speed_mps > 0.0) || !std::isfinite(cost.speed_mps))
    throw std::invalid_argument("vrp: cost.speed_mps must be > 0");
  if (!(cost.energy_coeff >= 0.0)) throw std::invalid_argument("vrp: cost.energy_coeff must be >= 0");
  if (!(cost.return_load >= 0.0)) throw std::invalid_argument("vrp: cost.return_load must be >= 0");
  if (!(cost.lateness_weight >= 0.0)) throw std::invalid_argument("vrp: cost.lateness_weight must be >= 0");
  const auto sized = [&](std::size_t size, const char* what) {
    if (size != 0 && size != n) {
      throw std::invalid_argument(std::string("vrp: ") + what + " must be empty or have one entry per node");
    }
  };
  sized(window.size(), "window");
  sized(service.size(), "service");
  sized(deadline.size(), "deadline");
  sized(coords.size(), "coords");
  sized(names.size(), "names");
  sized(release.size(), "release");
  if (!release.empty() && window.empty()) throw std::invalid_argument("vrp: release dates need time windows");
  for (std::size_t i = 1; i < release.size(); ++i) {
    if (!(release[i] >= 0.0) || !std::isfinite(release[i]))
      throw std::invalid_argument("vrp: release date of " + nodeName(static_cast<int>(i)) + " must be finite and >= 0");
  }
  if (max_vehicles < 0) throw std::invalid_argument("vrp: max_vehicles must be >= 0");
  if (!(turnaround >= 0.0) || !std::isfinite(turnaround))
    throw std::invalid_argument("vrp: turnaround must be finite and >= 0");
  for (std::size_t i = 0; i < window.size(); ++i) {
    const TimeWindow w = window[i];
    if (!std::isfinite(w.earliest) || std::isnan(w.latest) || !(w.earliest <= w.latest)) {
      throw std::invalid_argument(
          "vrp: time window of " + (i == 0 ? std::string("the depot") : nodeName(static_cast<int>(i))) +
          " is empty or not finite (earliest " + formatNumber(w.earliest) + ", latest " + formatNumber(w.latest) + ")");
    }
  }
  for (std::size_t i = 0; i < service.size(); ++i) {
    if (!(service[i] >= 0.0) || !std::isfinite(service[i])) {
      throw std::invalid_argument("vrp: service time of " + nodeName(static_cast<int>(i)) + " must be finite and >= 0");
    }
  }
  for (std::size_t i = 1; i < deadline.size(); ++i) {
    if (std::isnan(deadline[i]))
      throw std::invalid_argument("vrp: deadline of " + nodeName(static_cast<int>(i)) + " is NaN");
  }
  for (std::size_t i = 1; i < n; ++i) {
    const int c = static_cast<int>(i);
    if (!(demand[i] >= 0.0)) throw std::invalid_argument("vrp: demand of " + nodeName(c) + " is negative");
    if (demand[i] > capacity) throw std::invalid_argument("vrp: demand of " + nodeName(c) + " exceeds the capacity");
    if (distance[0][i] + distance[i][0] > max_route_distance) {
      throw std::invalid_argument("vrp: " + nodeName(c) +
                                  " is out of range (depot-customer-depot exceeds the route distance limit)");
    }
    if (hasTimeWindows()) {
      const RouteEvaluation alone = evaluateRoute(*this, {c});
      if (alone.time_warp > kTimeEps) {
        const TimeWindow w = windowOf(c);
        const double arrive = std::max(std::max(windowOf(0).earliest, releaseOf(c)) + travelTime(0, c), w.earliest);
        throw std::invalid_argument(
            "vrp: the time window of " + nodeName(c) + " cannot be kept even by a vehicle serving it alone (" +
            (arrive > w.latest + kTimeEps
                 ? "earliest arrival " + formatNumber(arrive) + " after the window closes at " + formatNumber(w.latest)
                 : "back at the depot at " + formatNumber(alone.return_time) + ", after the depot closes at " +
                       formatNumber(windowOf(0).latest)) +
            ")");
      }
    }
  }
}

RouteEvaluation evaluateRoute(const VrpProblem& p, const Route& route) {
  return evaluateRouteFrom(p, route, p.windowOf(0).earliest);
}

RouteEvaluation evaluateRouteFrom(const VrpProblem& p, const Route& route, double ready) {
  RouteEvaluation e;
  if (route.empty()) return e;
  for (int c : route) e.load += p.demand[static_cast<std::size_t>(c)];
  double on_board = e.load + p.cost.return_load;
  double t = std::max({ready, p.windowOf(0).earliest, routeRelease(p, route)});
  e.depart = t;
  int prev = 0;
  const auto arrive = [&](int node) {
    const double g = p.distance[static_cast<std::size_t>(prev)][static_cast<std::size_t>(node)];
    e.distance += g;
    e.energy += on_board * g;
    t += g / p.cost.speed_mps;
    const TimeWindow w = p.windowOf(node);
    t = std::max(t, w.earliest);
    if (t > w.latest) {
      e.time_warp += t - w.latest;
      t = w.latest;
    }
    prev = node;
  };
  for (int c : route) {
    arrive(c);
    const double late = t - p.deadlineOf(c);
    if (late > 0.0) {
      e.lateness += late;
      ++e.late;
    }
    t += p.serviceOf(c);
    on_board -= p.demand[static_cast<std::size_t>(c)];
  }
  on_board = p.cost.return_load;  // exactly, without the rounding of the subtractions above
  arrive(0);
  e.return_time = t;
  e.flight_time = e.distance / p.cost.speed_mps;
  e.cost = e.flight_time + p.cost.energy_coeff * e.energy + p.cost.lateness_weight * e.lateness;
  return e;
}

double routeDistance(const VrpProblem& p, const Route& route) {
  double d = 0.0;
  int prev = 0;
  for (int c : route) {
    d += p.distance[static_cast<std::size_t>(prev)][static_cast<std::size_t>(c)];
    prev = c;
  }
  return d + p.distance[static_cast<std::size_t>(prev)][0];
}

double routeLoad(const VrpProblem& p, const Route& route) {
  double load = 0.0;
  for (int c : route) load += p.demand[static_cast<std::size_t>(c)];
  return load;
}

double routeCost(const VrpProblem& p, const Route& route) {
  return evaluateRoute(p, route).cost;
}

std::vector<double> serviceStartTimes(const VrpProblem& p, const Route& route) {
  std::vector<double> starts;
  double t = std::max(p.windowOf(0).earliest, routeRelease(p, route));
  int prev = 0;
  for (int c : route) {
    t = std::max(t + p.travelTime(prev, c), p.windowOf(c).earliest);
    starts.push_back(t);
    t += p.serviceOf(c);
    prev = c;
  }
  return starts;
}

bool routeFeasible(const VrpProblem& p, const Route& route) {
  if (route.empty()) return true;
  const RouteEvaluation e = evaluateRoute(p, route);
  return e.load <= p.capacity + kEps && e.distance <= p.max_route_distance + kEps && e.time_warp <= kTimeEps;
}

double routeUrgency(const VrpProblem& p, const Route& route) {
  double u = std::numeric_limits<double>::infinity();
  for (int c : route) u = std::min({u, p.deadlineOf(c), p.windowOf(c).latest});
  return u;
}

double routeRelease(const VrpProblem& p, const Route& route) {
  double r = 0.0;
  if (p.release.empty()) return r;
  for (int c : route) r = std::max(r, p.release[static_cast<std::size_t>(c)]);
  return r;
}

double solutionCost(const VrpProblem& p, const std::vector<Route>& routes) {
  double sum = 0.0;
  for (const auto& r : routes) sum += routeCost(p, r);
  return sum;
}

std::string checkSolution(const VrpProblem& p, const VrpSolution& s) {
  if (p.multi_trip) return checkSchedule(p, s);
  if (p.max_vehicles > 0 && s.routes.size() > static_cast<std::size_t>(p.max_vehicles)) {
    return std::to_string(s.routes.size()) + " routes, more than the fleet of " + std::to_string(p.max_vehicles);
  }
  std::vector<int> seen(p.demand.size(), 0);
  for (int c : s.unserved) {
    if (c >= 1 && static_cast<std::size_t>(c) < seen.size()) seen[static_cast<std::size_t>(c)] = 1;
  }
  for (std::size_t r = 0; r < s.routes.size(); ++r) {
    for (int c : s.routes[r]) {
      if (c < 1 || static_cast<std::size_t>(c) >= p.demand.size()) {
        return "route " + std::to_string(r) + " visits unknown node " + std::to_string(c);
      }
      if (seen[static_cast<std::size_t>(c)]++) return p.nodeName(c) + " is served twice";
    }
    if (routeLoad(p, s.routes[r]) > p.capacity + kEps) return "route " + std::to_string(r) + " exceeds the capacity";
    if (routeDistance(p, s.routes[r]) > p.max_route_distance + kEps) {
      return "route " + std::to_string(r) + " exceeds the route distance limit";
    }
    if (p.hasTimeWindows() && !s.routes[r].empty()) {
      const std::vector<double> starts = serviceStartTimes(p, s.routes[r]);
      for (std::size_t k = 0; k < starts.size(); ++k) {
        const int c = s.routes[r][k];
        if (starts[k] > p.windowOf(c).latest + kTimeEps) {
          return "route " + std::to_string(r) + " serves " + p.nodeName(c) + " at " + formatNumber(starts[k]) +
                 ", after its window closes at " + formatNumber(p.windowOf(c).latest);
        }
      }
      const int last = s.routes[r].back();
      const double back = starts.back() + p.serviceOf(last) + p.travelTime(last, 0);
      if (back > p.windowOf(0).latest + kTimeEps) {
        return "route " + std::to_string(r) + " returns to the depot at " + formatNumber(back) + ", after it closes at " +
               formatNumber(p.windowOf(0).latest);
      }
    }
  }
  for (std::size_t c = 1; c < seen.size(); ++c) {
    if (!seen[c]) return p.nodeName(static_cast<int>(c)) + " is not served";
  }
  return {};
}

std::string formatNumber(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace gmaponet::logistics
