#include "logistics/router.hpp"

#include "logistics/multi_trip.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace gmaponet::logistics {

std::string toString(RouterMethod method) {
  return method == RouterMethod::Hgs ? "hgs" : "construction";
}

RouterMethod routerMethodFromString(const std::string& name) {
  if (name == "hgs") return RouterMethod::Hgs;
  if (name == "construction") return RouterMethod::Construction;
  throw std::invalid_argument("router method must be hgs or construction, got '" + name + "'");
}

HgsSettings embeddedHgs() {
  HgsSettings s;
  s.max_iterations_without_improvement = 2000;
  return s;
}

void RouterSettings::validate() const {
  hgs.validate();
  if (restarts < 1) throw std::invalid_argument("router.restarts must be >= 1");
  if (max_passes < 1) throw std::invalid_argument("router.max_passes must be >= 1");
}

namespace {

constexpr double kEps = 1e-9;

// Parallel savings: start from one route per customer and merge route ends in order of saving.
std::vector<Route> savings(const VrpProblem& p, double lambda, double mu) {
  const int n = static_cast<int>(p.customers());
  const auto& d = p.distance;
  struct Saving {
    double value;
    int i;
    int j;
  };
  std::vector<Saving> list;
  for (int i = 1; i <= n; ++i) {
    for (int j = i + 1; j <= n; ++j) {
      const double s = d[0][i] + d[j][0] - lambda * d[i][j] + mu * std::abs(d[0][i] - d[0][j]);
      list.push_back({s, i, j});
    }
  }
  std::stable_sort(list.begin(), list.end(), [](const Saving& a, const Saving& b) { return a.value > b.value; });
  std::vector<Route> routes(static_cast<std::size_t>(n) + 1);
  std::vector<int> owner(static_cast<std::size_t>(n) + 1);
  for (int i = 1; i <= n; ++i) {
    routes[static_cast<std::size_t>(i)] = {i};
    owner[static_cast<std::size_t>(i)] = i;
  }
  for (const Saving& s : list) {
    const int a = owner[static_cast<std::size_t>(s.i)];
    const int b = owner[static_cast<std::size_t>(s.j)];
    if (a == b) continue;
    Route& ra = routes[static_cast<std::size_t>(a)];
    Route& rb = routes[static_cast<std::size_t>(b)];
    // Join so that i and j become neighbours: each must be at an end of its route.
    Route joined;
    const bool i_first = ra.front() == s.i;
    const bool i_last = ra.back() == s.i;
    const bool j_first = rb.front() == s.j;
    const bool j_last = rb.back() == s.j;
    if (i_last && j_first) {
      joined = ra;
      joined.insert(joined.end(), rb.begin(), rb.end());
    } else if (i_first && j_last) {
      joined = rb;
      joined.insert(joined.end(), ra.begin(), ra.end());
    } else if (i_last && j_last) {
      joined = ra;
      joined.insert(joined.end(), rb.rbegin(), rb.rend());
    } else if (i_first && j_first) {
      joined.assign(ra.rbegin(), ra.rend());
      joined.insert(joined.end(), rb.begin(), rb.end());
    } else {
      continue;
    }
    if (!routeFeasible(p, joined)) continue;
    // eq 32 depends on direction (load order): keep the cheaper orientation.
    Route reversed(joined.rbegin(), joined.rend());
    if (routeCost(p, reversed) < routeCost(p, joined) && routeFeasible(p, reversed)) joined.swap(reversed);
    if (routeCost(p, joined) >= routeCost(p, ra) + routeCost(p, rb) - kEps) continue;
    ra = std::move(joined);
    rb.clear();
    for (int c : ra) owner[static_cast<std::size_t>(c)] = a;
  }
  std::vector<Route> out;
  for (auto& r : routes) {
    if (!r.empty()) out.push_back(std::move(r));
  }
  return out;
}

// Best improving 2-opt reversal or relocation inside one route; returns true when the route changed.
bool improveIntra(const VrpProblem& p, Route& r) {
  const double base = routeCost(p, r);
  const std::size_t n = r.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      Route t = r;
      std::reverse(t.begin() + static_cast<std::ptrdiff_t>(i), t.begin() + static_cast<std::ptrdiff_t>(j) + 1);
      if (routeCost(p, t) < base - kEps && routeFeasible(p, t)) {
        r.swap(t);
        return true;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      Route t = r;
      const int c = t[i];
      t.erase(t.begin() + static_cast<std::ptrdiff_t>(i));
      t.insert(t.begin() + static_cast<std::ptrdiff_t>(j), c);
      if (routeCost(p, t) < base - kEps && routeFeasible(p, t)) {
        r.swap(t);
        return true;
      }
    }
  }
  return false;
}

// First improving relocate (customer from a to b) or swap (one customer each way) between two routes.
bool improveInter(const VrpProblem& p, Route& a, Route& b) {
  const double base = routeCost(p, a) + routeCost(p, b);
  for (std::size_t i = 0; i < a.size(); ++i) {
    Route a2 = a;
    const int c = a2[i];
    a2.erase(a2.begin() + static_cast<std::ptrdiff_t>(i));
    const double cost_a2 = routeCost(p, a2);
    for (std::size_t j = 0; j <= b.size(); ++j) {
      Route b2 = b;
      b2.insert(b2.begin() + static_cast<std::ptrdiff_t>(j), c);
      if (cost_a2 + routeCost(p, b2) < base - kEps && routeFeasible(p, b2) && routeFeasible(p, a2)) {
        a.swap(a2);
        b.swap(b2);
        return true;
      }
    }
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      Route a2 = a;
      Route b2 = b;
      std::swap(a2[i], b2[j]);
      if (routeCost(p, a2) + routeCost(p, b2) < base - kEps && routeFeasible(p, a2) && routeFeasible(p, b2)) {
        a.swap(a2);
        b.swap(b2);
        return true;
      }
    }
  }
  return false;
}

// Cheapest feasible insertion of customer c into the routes (or a new route when nothing fits).
void insertCheapest(const VrpProblem& p, std::vector<Route>& routes, int c) {
  double best_delta = std::numeric_limits<double>::infinity();
  std::size_t best_route = routes.size();
  std::size_t best_pos = 0;
  for (std::size_t r = 0; r < routes.size(); ++r) {
    const double before = routeCost(p, routes[r]);
    Route t = routes[r];
    for (std::size_t pos = 0; pos <= routes[r].size(); ++pos) {
      t.insert(t.begin() + static_cast<std::ptrdiff_t>(pos), c);
      if (routeFeasible(p, t)) {
        const double delta = routeCost(p, t) - before;
        if (delta < best_delta) {
          best_delta = delta;
          best_route = r;
          best_pos = pos;
        }
      }
      t.erase(t.begin() + static_cast<std::ptrdiff_t>(pos));
    }
  }
  if (best_route == routes.size() || routeCost(p, {c}) < best_delta) {
    routes.push_back({c});
  } else {
    routes[best_route].insert(routes[best_route].begin() + static_cast<std::ptrdiff_t>(best_pos), c);
  }
}

// Removes `count` customers: a random seed customer and its nearest neighbours (so that the removed
// set is spatially related and can be re-arranged), or, half of the time, uniformly random ones.
std::vector<int> ruin(const VrpProblem& p, std::vector<Route>& routes, int count, std::mt19937_64& rng) {
  const int n = static_cast<int>(p.customers());
  std::vector<int> victims;
  if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) {
    const int seed = std::uniform_int_distribution<int>(1, n)(rng);
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i + 1;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return p.distance[static_cast<std::size_t>(seed)][static_cast<std::size_t>(a)] <
             p.distance[static_cast<std::size_t>(seed)][static_cast<std::size_t>(b)];
    });
    victims.assign(order.begin(), order.begin() + count);
  } else {
    std::vector<int> all(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i + 1;
    std::shuffle(all.begin(), all.end(), rng);
    victims.assign(all.begin(), all.begin() + count);
  }
  for (auto& r : routes) {
    r.erase(std::remove_if(r.begin(), r.end(),
                           [&](int c) { return std::find(victims.begin(), victims.end(), c) != victims.end(); }),
            r.end());
  }
  routes.erase(std::remove_if(routes.begin(), routes.end(), [](const Route& r) { return r.empty(); }), routes.end());
  std::shuffle(victims.begin(), victims.end(), rng);
  return victims;
}

}  // namespace

void improveRoutes(const VrpProblem& p, std::vector<Route>& routes, int max_passes) {
  for (int pass = 0; pass < max_passes; ++pass) {
    bool changed = false;
    for (auto& r : routes) {
      while (improveIntra(p, r)) changed = true;
    }
    for (std::size_t a = 0; a < routes.size(); ++a) {
      for (std::size_t b = 0; b < routes.size(); ++b) {
        if (a != b && !routes[a].empty() && improveInter(p, routes[a], routes[b])) changed = true;
      }
    }
    routes.erase(std::remove_if(routes.begin(), routes.end(), [](const Route& r) { return r.empty(); }), routes.end());
    if (!changed) break;
  }
}

VrpSolution solveVrp(const VrpProblem& problem, const RouterSettings& settings) {
  problem.validate();
  settings.validate();
  if (settings.method == RouterMethod::Hgs) {
    HgsSettings hgs = settings.hgs;
    hgs.seed = settings.seed;
    return solveHgs(problem, hgs).solution;
  }
  std::mt19937_64 rng(settings.seed);
  std::uniform_real_distribution<double> lambda_dist(0.4, 2.0);
  std::uniform_real_distribution<double> mu_dist(0.0, 1.0);
  VrpSolution best;
  best.cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < settings.restarts; ++k) {
    const double lambda = k == 0 ? 1.0 : lambda_dist(rng);
    const double mu = k == 0 ? 0.0 : mu_dist(rng);
    std::vector<Route> routes = savings(problem, lambda, mu);
    improveRoutes(problem, routes, settings.max_passes);
    const double cost = solutionCost(problem, routes);
    if (cost < best.cost - kEps) {
      best.routes = std::move(routes);
      best.cost = cost;
    }
  }
  const int n = static_cast<int>(problem.customers());
  if (n >= 3 && settings.ruin_iterations > 0) {
    std::vector<Route> current = best.routes;
    double current_cost = best.cost;
    const int max_removed = std::max(2, std::min(12, n / 3));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int it = 0; it < settings.ruin_iterations; ++it) {
      // Threshold acceptance with a linearly cooling threshold.
      const double temperature =
          settings.start_temperature * best.cost * (1.0 - static_cast<double>(it) / settings.ruin_iterations);
      std::vector<Route> candidate = current;
      const int count = std::uniform_int_distribution<int>(2, max_removed)(rng);
      for (int c : ruin(problem, candidate, count, rng)) insertCheapest(problem, candidate, c);
      improveRoutes(problem, candidate, 2);
      const double cost = solutionCost(problem, candidate);
      if (cost < current_cost - kEps || cost < current_cost + temperature * unit(rng)) {
        current.swap(candidate);
        current_cost = cost;
        if (cost < best.cost - kEps) {
          best.routes = current;
          best.cost = cost;
        }
      }
    }
  }
  if (problem.multi_trip) {
    // The construction's routes are trips: onto the fleet, and what the fleet cannot fly left out.
    const SegmentAlgebra algebra(problem);
    best.vehicles = assignTrips(algebra, best.routes);
    best.cost = evaluateSchedule(problem, best.routes, best.vehicles).cost;
    if (!checkSchedule(problem, best).empty()) dropInfeasible(problem, best);
  }
  return best;
}

}  // namespace gmaponet::logistics
