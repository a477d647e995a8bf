#include "delivery/delivery.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "baselines/astar.hpp"
#include "core/error.hpp"
#include "core/export/flight_track.hpp"
#include "core/export/geo_frame.hpp"
#include "opt/smoother.hpp"

namespace gmaponet::delivery {

std::string toString(Deconfliction mode) {
  switch (mode) {
    case Deconfliction::None:
      return "none";
    case Deconfliction::Delay:
      return "delay";
    case Deconfliction::Reroute:
      return "reroute";
    case Deconfliction::Auto:
      return "auto";
  }
  return "auto";
}

Deconfliction parseDeconfliction(const std::string& name) {
  for (Deconfliction m : {Deconfliction::None, Deconfliction::Delay, Deconfliction::Reroute, Deconfliction::Auto}) {
    if (toString(m) == name) return m;
  }
  throw std::invalid_argument("delivery.deconfliction must be none, delay, reroute or auto, got '" + name + "'");
}

std::string toString(SortieMethod method) {
  switch (method) {
    case SortieMethod::Independent:
      return "independent";
    case SortieMethod::Delayed:
      return "delayed";
    case SortieMethod::Rerouted:
      return "rerouted";
    case SortieMethod::Unresolved:
      return "unresolved";
  }
  return "unresolved";
}

std::string SortieReport::folder() const {
  return "uav-" + std::to_string(uav + 1) + "/sortie-" + std::to_string(index + 1);
}

void DeliverySettings::validate() const {
  router.validate();
  if (!(turnaround_s >= 0.0)) throw std::invalid_argument("delivery.turnaround_s must be >= 0");
  if (!(range_margin > 0.0 && range_margin <= 1.0))
    throw std::invalid_argument("delivery.range_margin must lie in (0, 1]");
  const auto names = opt::smootherNames();
  if (smoother != "none" && std::find(names.begin(), names.end(), smoother) == names.end()) {
    throw std::invalid_argument("delivery.smoother must be none, ipopt or nlopt, got '" + smoother + "'");
  }
  if (!(separation_m > 0.0) || !std::isfinite(separation_m))
    throw std::invalid_argument("delivery.separation_m must be > 0");
  if (!(pad_slot_s > 0.0) || !std::isfinite(pad_slot_s)) throw std::invalid_argument("delivery.pad_slot_s must be > 0");
  if (!(drop_hold_s >= 0.0) || !std::isfinite(drop_hold_s))
    throw std::invalid_argument("delivery.drop_hold_s must be >= 0");
  if (!(delay_step_s > 0.0) || !std::isfinite(delay_step_s))
    throw std::invalid_argument("delivery.delay_step_s must be > 0");
  if (!(max_delay_s >= 0.0) || !std::isfinite(max_delay_s))
    throw std::invalid_argument("delivery.max_delay_s must be >= 0");
  if (!(delay_cost >= 0.0) || !std::isfinite(delay_cost))
    throw std::invalid_argument("delivery.delay_cost must be >= 0");
  if (reroute_attempts < 1) throw std::invalid_argument("delivery.reroute_attempts must be >= 1");
}

std::string toString(DeliveryStatus status) {
  switch (status) {
    case DeliveryStatus::Solved:
      return "solved";
    case DeliveryStatus::LegFailed:
      return "leg_failed";
    case DeliveryStatus::SeparationViolated:
      return "separation_violated";
    case DeliveryStatus::WindowViolated:
      return "window_violated";
  }
  return "leg_failed";
}

std::string LegReport::smootherStatus() const {
  if (leg.smooth) return opt::toString(leg.smooth->status);
  return leg.hasFlight() ? "none" : "";
}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// One route of the router, as the solve flies it.
struct RouteStops {
  std::vector<int> visits;          // stop indices after the depot, the depot (0) last
  std::vector<double> on_board_kg;  // per leg: the parcels of this and the later stops
  double load_kg = 0.0;
};

// A sortie as planned at one departure: its legs, its report, and whether it is acceptable.
struct Candidate {
  std::vector<LegReport> legs;
  SortieReport sortie;
  bool flown = true;    // every leg planned (and smoothed when asked)
  std::string message;  // the first leg failure
  double cost = kInf;
  std::vector<double> window_latest;  // per drop (parallel to sortie.drop_s): its window's end, +inf when none

  // Drops after their window's end (a UAV early for a window waits, so none is before its start).
  int windowBreaks() const {
    int n = 0;
    for (std::size_t k = 0; k < window_latest.size(); ++k) n += sortie.drop_s[k] > window_latest[k] + 1e-9 ? 1 : 0;
    return n;
  }
};

// Everything the sortie planner needs that does not change between sorties.
struct FleetContext {
  const logistics::DeliveryInstance& d;
  const DeliverySettings& settings;
  const std::vector<core::Cell>& stops;
  const std::vector<std::string>& names;
  core::Planner& planner;
  const pipeline::LegStages& stages;
  core::Vec3 depot_m;                // centre of the depot cell
  core::Vec3 pad_m;                  // the pad: the ground under it
  const logistics::VrpProblem& vrp;  // the routed problem (windows per stop)
};

// Appends `piece` (starting where `flight` ends) to `flight`.
void appendFlight(core::Trajectory& flight, const core::Trajectory& piece) {
  if (flight.positions_m.empty()) {
    flight.positions_m = piece.positions_m;
    flight.speeds_mps = piece.speeds_mps;
    flight.times_s = piece.times_s;
    return;
  }
  flight.speeds_mps.insert(flight.speeds_mps.end(), piece.speeds_mps.begin(), piece.speeds_mps.end());
  flight.positions_m.insert(flight.positions_m.end(), piece.positions_m.begin() + 1, piece.positions_m.end());
  flight.times_s.insert(flight.times_s.end(), piece.times_s.begin() + 1, piece.times_s.end());
}

void appendHold(core::Trajectory& flight, double hold_s) {
  if (hold_s <= 0.0 || flight.positions_m.empty()) return;
  flight.positions_m.push_back(flight.positions_m.back());
  flight.speeds_mps.push_back(0.0);
  flight.times_s.push_back(flight.times_s.back() + hold_s);
}

// The sortie's flight with the vertical take-off before it and the landing after it, from and to
// `pad` (the ground, or just under it for the obstacle the other UAVs plan around).
core::Trajectory withPadPieces(const core::Trajectory& flight, const core::Vec3& pad, double slot_s) {
  core::Trajectory t;
  t.load_kg = flight.load_kg;
  const double climb = (flight.positions_m.front() - pad).norm();
  t.positions_m.push_back(pad);
  t.times_s.push_back(flight.times_s.front() - slot_s);
  t.speeds_mps.push_back(climb > 0.0 ? climb / slot_s : 0.0);
  // The whole flight follows the climb (its first point, the depot cell, is not the pad).
  t.positions_m.insert(t.positions_m.end(), flight.positions_m.begin(), flight.positions_m.end());
  t.times_s.insert(t.times_s.end(), flight.times_s.begin(), flight.times_s.end());
  t.speeds_mps.insert(t.speeds_mps.end(), flight.speeds_mps.begin(), flight.speeds_mps.end());
  const double descent = (flight.positions_m.back() - pad).norm();
  t.positions_m.push_back(pad);
  t.times_s.push_back(flight.times_s.back() + slot_s);
  t.speeds_mps.push_back(descent > 0.0 ? descent / slot_s : 0.0);
  return t;
}

// True when every hold of `flight` (hover segments) keeps the safety radius from the world's movers,
// sampled every tenth of a second (the validator does not see the holds: they lie between legs).
bool holdsClear(const core::World& world, const core::Trajectory& flight, double safety_radius_m) {
  if (!world.hasMovers()) return true;
  for (std::size_t i = 0; i < flight.segmentCount(); ++i) {
    if (!flight.isHover(i)) continue;
    const double t0 = flight.times_s[i];
    const double t1 = flight.times_s[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / 0.1)));
    for (int k = 0; k <= n; ++k) {
      if (world.movingClearance(flight.positions_m[i], t0 + (t1 - t0) * k / n) <= safety_radius_m) return false;
    }
  }
  return true;
}

// Plans and flies one sortie departing at `depart_s` in `world`.
Candidate flySortie(const FleetContext& fc, const core::World& world, const RouteStops& route, int uav, int index,
                    double ready_s, double depart_s) {
  Candidate c;
  SortieReport& s = c.sortie;
  s.uav = uav;
  s.index = index;
  s.ready_s = ready_s;
  s.depart_s = depart_s;
  s.load_kg = route.load_kg;
  s.flight.load_kg = route.load_kg;
  double now = depart_s;
  int prev = 0;
  for (std::size_t v = 0; v < route.visits.size(); ++v) {
    const int stop = route.visits[v];
    LegReport leg;
    leg.uav = uav;
    leg.sortie = index;
    leg.from = fc.names[static_cast<std::size_t>(prev)];
    leg.to = fc.names[static_cast<std::size_t>(stop)];
    leg.load_kg = route.on_board_kg[v];
    const pipeline::LegQuery q{fc.stops[static_cast<std::size_t>(prev)], fc.stops[static_cast<std::size_t>(stop)], now,
                               leg.load_kg};
    leg.leg = pipeline::flyLeg(world, fc.d.scenario.uav, fc.planner, q, fc.stages);
    if (!leg.leg.flown() && c.flown) {
      c.flown = false;
      c.message = "leg " + leg.from + " -> " + leg.to + ": " + leg.leg.message;
    }
    s.flyable = s.flyable && leg.leg.exportable();
    if (leg.leg.hasFlight()) {
      now = leg.leg.flight.times_s.back();
      appendFlight(s.flight, leg.leg.flight);
      s.terms.time_s += leg.leg.terms.time_s;
      s.terms.energy += leg.leg.terms.energy;
    }
    if (stop != 0) {
      // Early for a window: hover at the drop point until it opens (a hold of its own, before the
      // drop, so that a mission releases the parcel after it). Not priced by eq 32 (flight time).
      const logistics::TimeWindow window = fc.vrp.windowOf(stop);
      if (now < window.earliest) {
        appendHold(s.flight, window.earliest - now);
        now = window.earliest;
      }
      s.customers.push_back(fc.names[static_cast<std::size_t>(stop)]);
      s.drop_s.push_back(now);
      c.window_latest.push_back(window.latest);
      if (!s.flight.positions_m.empty()) s.drops.push_back(s.flight.positions_m.size() - 1);
      appendHold(s.flight, fc.settings.drop_hold_s);
      now += fc.settings.drop_hold_s;
    }
    c.legs.push_back(std::move(leg));
    prev = stop;
  }
  s.return_s = now;
  s.within_flight_time = s.return_s - s.depart_s <= fc.d.scenario.uav.max_flight_time_s + 1e-9;
  if (s.flight.positions_m.empty()) {  // no leg flew: the UAV never left the depot cell
    s.flight.positions_m = {fc.depot_m};
    s.flight.times_s = {depart_s};
  }
  s.track = withPadPieces(s.flight, fc.pad_m, fc.settings.pad_slot_s);
  return c;
}

// The candidate departing `shift` later: every time moves, and what depends on time (the moving
// obstacles) is checked again.
Candidate shifted(const Candidate& c, double shift, const core::World& world, const core::UavParams& uav) {
  Candidate out = c;
  if (shift == 0.0) return out;
  const auto move = [shift](std::vector<double>& times) {
    for (double& t : times) t += shift;
  };
  for (LegReport& l : out.legs) {
    pipeline::LegResult& leg = l.leg;
    move(leg.plan.times_s);
    move(leg.path_times_s);
    move(leg.flight.times_s);
    if (!world.hasMovers()) continue;
    leg.path_validation = core::validatePath(world, leg.plan.waypoints_m, leg.path_times_s);
    if (leg.hasFlight()) leg.flight_validation = core::validateTrajectory(world, leg.flight, uav);
  }
  SortieReport& s = out.sortie;
  s.depart_s += shift;
  s.return_s += shift;
  move(s.drop_s);
  move(s.flight.times_s);
  move(s.track.times_s);
  return out;
}

// One use of the depot pad: a take-off [depart − slot, depart] or a landing [return, return + slot].
struct PadUse {
  double from_s;
  double to_s;
  // Touching ends (one UAV lifts off as the other's landing ends) do not overlap.
  bool overlaps(const PadUse& o) const { return from_s < o.to_s - 1e-9 && o.from_s < to_s - 1e-9; }
};

std::array<PadUse, 2> padUses(const SortieReport& s, double slot_s) {
  return {PadUse{s.depart_s - slot_s, s.depart_s}, PadUse{s.return_s, s.return_s + slot_s}};
}

// The committed sorties of other UAVs that `track` comes closer to than the separation.
std::size_t conflictsWith(const core::Trajectory& track, int uav, const std::vector<SortieReport>& committed,
                          double separation_m) {
  std::size_t n = 0;
  for (const SortieReport& o : committed) {
    if (o.uav == uav) continue;
    if (o.track.times_s.back() < track.times_s.front() || o.track.times_s.front() > track.times_s.back()) continue;
    n += core::checkSeparation({o.track, track}, separation_m).conflicts.size();
  }
  return n;
}

// The committed sorties of other UAVs whose use of the pad overlaps one of `s`'s.
std::size_t padConflictsWith(const SortieReport& s, const std::vector<SortieReport>& committed, double slot_s) {
  std::size_t n = 0;
  for (const SortieReport& o : committed) {
    if (o.uav == s.uav) continue;
    for (const PadUse& a : padUses(s, slot_s)) {
      for (const PadUse& b : padUses(o, slot_s)) n += a.overlaps(b) ? 1 : 0;
    }
  }
  return n;
}

// How much later `s` must depart so that its landing no longer overlaps a use of the pad by another
// UAV (0 when it does not).
double landingShift(const SortieReport& s, const std::vector<SortieReport>& committed, double slot_s) {
  const PadUse landing = padUses(s, slot_s)[1];
  double shift = 0.0;
  for (const SortieReport& o : committed) {
    if (o.uav == s.uav) continue;
    for (const PadUse& b : padUses(o, slot_s)) {
      if (landing.overlaps(b)) shift = std::max(shift, b.to_s - landing.from_s);
    }
  }
  return shift;
}

// Acceptable for the fleet: every leg flown and valid, the holds clear of the world's movers, eq 36,
// no more drops after their window than `window_breaks` (those of the sortie planned alone: a remedy
// may not break a window the plan alone keeps), the pad free at its take-off and landing, and clear
// of every committed sortie of the other UAVs.
bool acceptable(const Candidate& c, const core::World& world, const core::UavParams& uav,
                const std::vector<SortieReport>& committed, const DeliverySettings& settings, int window_breaks) {
  if (!c.flown || !c.sortie.within_flight_time || c.windowBreaks() > window_breaks) return false;
  for (const LegReport& l : c.legs) {
    if (!l.valid()) return false;
  }
  return holdsClear(world, c.sortie.flight, uav.safety_radius_m) &&
         padConflictsWith(c.sortie, committed, settings.pad_slot_s) == 0 &&
         conflictsWith(c.sortie.track, c.sortie.uav, committed, settings.separation_m) == 0;
}

// The world with the committed sorties of the other UAVs as timed moving obstacles: boxes of half
// side separation − safety radius, so that keeping the safety radius from one keeps the separation
// from the UAV at its centre. Their pad ends sit just under the ground, where they block nothing.
core::World worldWithTraffic(const core::World& world, const std::vector<SortieReport>& committed, int uav,
                             const DeliverySettings& settings, const core::UavParams& params, const core::Vec3& pad) {
  std::vector<core::MovingObstacle> movers = world.movers();
  const double half = settings.separation_m - params.safety_radius_m;
  const core::Vec3 sunk = pad - core::Vec3(0.0, 0.0, half + 0.01 * world.cellSize());
  for (const SortieReport& o : committed) {
    if (o.uav == uav) continue;
    const core::Trajectory t = withPadPieces(o.flight, sunk, settings.pad_slot_s);
    movers.push_back(core::MovingObstacle::timed(t.positions_m, t.times_s, core::Vec3::Constant(half)));
  }
  return core::World(core::VoxelGrid(world.grid()), world.terrain(), std::move(movers), world.origin(),
                     world.timeStep());
}

// The earliest departure at or after `from` (on the delay grid from `ready`) whose take-off and
// first moment at the depot cell are clear of the committed sorties; nullopt beyond max_delay_s.
std::optional<double> clearTakeoff(const FleetContext& fc, int uav, double ready, double from,
                                   const std::vector<SortieReport>& committed) {
  const DeliverySettings& st = fc.settings;
  const double k0 = std::max(0.0, std::ceil((from - ready) / st.delay_step_s - 1e-9));
  for (double k = k0; k * st.delay_step_s <= st.max_delay_s + 1e-9; k += 1.0) {
    const double t = ready + k * st.delay_step_s;
    core::Trajectory hold;
    hold.positions_m = {fc.depot_m, fc.depot_m};
    hold.speeds_mps = {0.0};
    hold.times_s = {t, t + st.delay_step_s};
    const PadUse takeoff{t - st.pad_slot_s, t};
    const bool pad_free = std::none_of(committed.begin(), committed.end(), [&](const SortieReport& o) {
      if (o.uav == uav) return false;
      const auto uses = padUses(o, st.pad_slot_s);
      return takeoff.overlaps(uses[0]) || takeoff.overlaps(uses[1]);
    });
    if (pad_free && conflictsWith(withPadPieces(hold, fc.pad_m, st.pad_slot_s), uav, committed, st.separation_m) == 0)
      return t;
  }
  return std::nullopt;
}

}  // namespace

DeliveryReport solveDelivery(const logistics::DeliveryInstance& d, const DeliverySettings& settings) {
  settings.validate();
  if (settings.separation_m <= d.scenario.uav.safety_radius_m) {
    throw std::invalid_argument("delivery.separation_m must exceed the UAV's safety radius");
  }
  const core::World& world = d.scenario.world;
  const core::UavParams& uav = d.scenario.uav;
  const std::size_t n = d.customers.size();
  std::vector<core::Cell> stops{d.depot};
  std::vector<std::string> names{"depot"};
  for (const auto& c : d.customers) {
    stops.push_back(c.cell);
    names.push_back(c.name);
  }
  DeliveryReport report;

  // 1. Exact static distances between every pair of stops (A* is symmetric on this grid).
  auto t0 = Clock::now();
  baselines::AStarSettings as;
  as.connectivity = settings.planner_options.connectivity;
  as.time_aware = false;
  baselines::AStar astar(as);
  logistics::VrpProblem vrp;
  vrp.name = d.name;
  vrp.distance.assign(n + 1, std::vector<double>(n + 1, 0.0));
  for (std::size_t i = 0; i <= n; ++i) {
    for (std::size_t j = i + 1; j <= n; ++j) {
      const core::PlanResult r = astar.plan(world, {stops[i], stops[j]});
      if (!r) {
        throw core::InputError(d.name, "customers", names[i] + " and " + names[j] + " are not connected: " + r.message);
      }
      vrp.distance[i][j] = vrp.distance[j][i] = r.length_m;
    }
  }
  report.matrix_ms = msSince(t0);

  // 2. Routes: capacity per sortie, range from T_max (eq 36) at grid speed, cost eq 32.
  t0 = Clock::now();
  const double speed = world.cellSize() / world.timeStep();
  vrp.demand.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) vrp.demand[i + 1] = d.customers[i].load_kg;
  vrp.capacity = d.fleet.capacity_kg;
  vrp.max_route_distance = settings.range_margin * uav.max_flight_time_s * speed;
  vrp.cost.speed_mps = speed;
  vrp.cost.energy_coeff = uav.energy_coeff;
  logistics::addTimes(d, vrp);
  if (vrp.timed()) {
    // The router's clock: each drop holds the UAV drop_hold_s (its service time).
    vrp.service.assign(n + 1, settings.drop_hold_s);
    vrp.service[0] = 0.0;
  }
  try {
    vrp.validate();
  } catch (const std::invalid_argument& e) {
    throw core::InputError(d.source.empty() ? d.name : d.source, "customers", e.what());
  }
  const logistics::VrpSolution routes = logistics::solveVrp(vrp, settings.router);
  report.routing_estimate = routes.cost;
  report.routing_ms = msSince(t0);

  // 3. Sorties to UAVs: longest first onto the UAV that is free earliest; with deadlines or windows,
  // the most urgent first (earliest deadline or window end of its customers).
  std::vector<std::size_t> order(routes.routes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return logistics::routeDistance(vrp, routes.routes[a]) > logistics::routeDistance(vrp, routes.routes[b]);
  });
  if (vrp.timed()) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return logistics::routeUrgency(vrp, routes.routes[a]) < logistics::routeUrgency(vrp, routes.routes[b]);
    });
  }
  std::vector<double> drop_time(n, 0.0);  // per customer, as flown
  std::vector<double> clock(static_cast<std::size_t>(d.fleet.count), 0.0);
  std::vector<int> sorties_of(static_cast<std::size_t>(d.fleet.count), 0);

  // 4. Sorties committed one by one, each leg planned at the time it is flown, the fleet kept apart.
  t0 = Clock::now();
  const auto planner = pipeline::makePlanner(settings.planner, settings.planner_options);
  const std::unique_ptr<opt::Smoother> smoother =
      settings.smoother == "none" ? nullptr : opt::makeSmoother(settings.smoother);
  pipeline::LegStages stages;
  stages.smoother = smoother.get();
  const core::Vec3 depot_m = world.grid().center(d.depot);
  const FleetContext fc{d,        settings, stops,   names,
                        *planner, stages,   depot_m, core::Vec3(depot_m.x(), depot_m.y(), world.terrainAt(depot_m)),
                        vrp};
  for (std::size_t k : order) {
    const logistics::Route& r = routes.routes[k];
    RouteStops route;
    route.visits.assign(r.begin(), r.end());
    route.visits.push_back(0);
    route.load_kg = logistics::routeLoad(vrp, r);
    for (std::size_t v = 0; v < route.visits.size(); ++v) {
      // The parcels of this and the later stops (summed, so the return leg is exactly 0).
      double on_board = 0.0;
      for (std::size_t w = v; w + 1 < route.visits.size(); ++w) {
        on_board += vrp.demand[static_cast<std::size_t>(route.visits[w])];
      }
      route.on_board_kg.push_back(on_board);
    }
    const auto u = static_cast<std::size_t>(std::min_element(clock.begin(), clock.end()) - clock.begin());
    const int uav_id = static_cast<int>(u);
    const double ready = clock[u];
    const Candidate alone = flySortie(fc, world, route, uav_id, sorties_of[u], ready, ready);
    std::optional<Candidate> chosen;
    if (settings.deconfliction == Deconfliction::None ||
        acceptable(alone, world, uav, report.sorties, settings, alone.windowBreaks())) {
      chosen = alone;
    } else if (alone.flown) {
      std::optional<Candidate> delayed;
      std::optional<Candidate> rerouted;
      if (settings.deconfliction != Deconfliction::Reroute) {
        for (double step = 1.0; step * settings.delay_step_s <= settings.max_delay_s + 1e-9; step += 1.0) {
          const double shift = step * settings.delay_step_s;
          Candidate c = shifted(alone, shift, world, uav);
          if (acceptable(c, world, uav, report.sorties, settings, alone.windowBreaks())) {
            c.sortie.method = SortieMethod::Delayed;
            c.cost = c.sortie.terms.total() + settings.delay_cost * shift;
            delayed = std::move(c);
            break;
          }
        }
      }
      if (settings.deconfliction != Deconfliction::Delay) {
        const core::World traffic = worldWithTraffic(world, report.sorties, uav_id, settings, uav, fc.pad_m);
        double from = ready;
        for (int attempt = 0; attempt < settings.reroute_attempts; ++attempt) {
          const std::optional<double> depart = clearTakeoff(fc, uav_id, ready, from, report.sorties);
          if (!depart) break;
          const double lower_bound = alone.sortie.terms.total() + settings.delay_cost * (*depart - ready);
          if (delayed && lower_bound >= delayed->cost) break;  // cannot beat the delay any more
          Candidate c = flySortie(fc, traffic, route, uav_id, sorties_of[u], ready, *depart);
          if (acceptable(c, world, uav, report.sorties, settings, alone.windowBreaks())) {
            c.sortie.method = SortieMethod::Rerouted;
            c.cost = c.sortie.terms.total() + settings.delay_cost * (*depart - ready);
            rerouted = std::move(c);
            break;
          }
          // A landing that meets another UAV's use of the pad: depart late enough to land after it.
          from = *depart + std::max(settings.delay_step_s, landingShift(c.sortie, report.sorties, settings.pad_slot_s));
        }
      }
      if (delayed && (!rerouted || delayed->cost <= rerouted->cost)) {
        chosen = std::move(delayed);
      } else if (rerouted) {
        chosen = std::move(rerouted);
      }
    }
    if (!chosen) {
      chosen = alone;
      chosen->sortie.method = SortieMethod::Unresolved;
    }
    Candidate& c = *chosen;
    if (!c.flown && report.status == DeliveryStatus::Solved) {
      report.status = DeliveryStatus::LegFailed;
      report.message = c.message;
    }
    SortieReport& sortie = c.sortie;
    for (std::size_t v = 0; v < sortie.drop_s.size(); ++v) {
      drop_time[static_cast<std::size_t>(route.visits[v] - 1)] = sortie.drop_s[v];
    }
    sortie.flyable = sortie.flyable && holdsClear(world, sortie.flight, uav.safety_radius_m);
    sortie.first_leg = report.legs.size();
    sortie.leg_count = c.legs.size();
    for (LegReport& leg : c.legs) {
      report.all_valid = report.all_valid && leg.valid();
      if (leg.leg.hasFlight()) report.distance_m += leg.leg.flight.length();
      report.legs.push_back(std::move(leg));
    }
    report.all_valid = report.all_valid && sortie.within_flight_time && sortie.flyable;
    report.total.time_s += sortie.terms.time_s;
    report.total.energy += sortie.terms.energy;
    // The landing and the next take-off are part of the turnaround.
    clock[u] = sortie.return_s + std::max(settings.turnaround_s, 2.0 * settings.pad_slot_s);
    ++sorties_of[u];
    report.makespan_s = std::max(report.makespan_s, sortie.return_s);
    report.sorties.push_back(std::move(sortie));
  }
  report.planning_ms = msSince(t0);

  // 5. Every pair of sorties of different UAVs, checked exactly.
  std::vector<core::Trajectory> tracks;
  std::vector<int> vehicles;
  for (const SortieReport& s : report.sorties) {
    tracks.push_back(s.track);
    vehicles.push_back(s.uav);
  }
  report.separation = core::checkSeparation(tracks, settings.separation_m, vehicles);
  for (const core::SeparationConflict& c : report.separation.conflicts) {
    ++report.sorties[c.a].conflicts;
    ++report.sorties[c.b].conflicts;
  }
  // The pad: one take-off or landing at a time.
  for (std::size_t a = 0; a < report.sorties.size(); ++a) {
    for (std::size_t b = a + 1; b < report.sorties.size(); ++b) {
      SortieReport& sa = report.sorties[a];
      SortieReport& sb = report.sorties[b];
      if (sa.uav == sb.uav) continue;
      for (const PadUse& x : padUses(sa, settings.pad_slot_s)) {
        for (const PadUse& y : padUses(sb, settings.pad_slot_s)) {
          if (!x.overlaps(y)) continue;
          ++report.pad_conflicts;
          ++sa.conflicts;
          ++sb.conflicts;
        }
      }
    }
  }
  if (!report.separation.ok() || report.pad_conflicts > 0) {
    report.all_valid = false;
    if (report.status == DeliveryStatus::Solved) {
      report.status = DeliveryStatus::SeparationViolated;
      report.message = std::to_string(report.separation.conflicts.size()) + " separation conflicts between own UAVs (" +
                       report.separation.brief() + "), " + std::to_string(report.pad_conflicts) +
                       " overlapping uses of the depot pad";
    }
  }

  // 6. Timeliness of the drops as flown; a broken hard window makes the plan invalid.
  report.timeliness = logistics::measureTimeliness(d, drop_time);
  if (report.timeliness.window_violations > 0) {
    report.all_valid = false;
    if (report.status == DeliveryStatus::Solved) {
      report.status = DeliveryStatus::WindowViolated;
      report.message = std::to_string(report.timeliness.window_violations) + " of " +
                       std::to_string(report.timeliness.with_window) + " drops outside their time window";
    }
  }
  return report;
}

namespace {

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json toJson(const DeliveryReport& r, const logistics::DeliveryInstance& d, const DeliverySettings& settings) {
  nlohmann::json sorties = nlohmann::json::array();
  for (const auto& s : r.sorties) {
    sorties.push_back({{"uav", s.uav},
                       {"sortie", s.index},
                       {"customers", s.customers},
                       {"drop_s", s.drop_s},
                       {"ready_s", s.ready_s},
                       {"depart_s", s.depart_s},
                       {"return_s", s.return_s},
                       {"delay_s", s.delay_s()},
                       {"method", toString(s.method)},
                       {"load_kg", s.load_kg},
                       {"F", s.terms.total()},
                       {"within_flight_time", s.within_flight_time},
                       {"conflicts", s.conflicts},
                       {"exported", s.exported()},
                       {"folder", s.folder()}});
  }
  nlohmann::json legs = nlohmann::json::array();
  for (const auto& l : r.legs) {
    const core::Trajectory& flight = l.leg.flight;
    legs.push_back(
        {{"uav", l.uav},
         {"sortie", l.sortie},
         {"from", l.from},
         {"to", l.to},
         {"load_kg", l.load_kg},
         {"status", core::toString(l.leg.plan.status)},
         {"smoother", l.smootherStatus()},
         {"length_m", l.leg.plan.length_m},
         {"depart_s", flight.times_s.empty() ? 0.0 : flight.times_s.front()},
         {"arrive_s", flight.times_s.empty() ? 0.0 : flight.times_s.back()},
         {"F", l.leg.terms.total()},
         {"valid", l.valid()},
         {"smoother_message", l.leg.status == pipeline::LegStatus::SmoothingFailed ? l.leg.smooth->message : ""},
         {"violations", l.leg.validation().brief()}});
  }
  nlohmann::json conflicts = nlohmann::json::array();
  for (const auto& c : r.separation.conflicts) {
    const SortieReport& a = r.sorties[c.a];
    const SortieReport& b = r.sorties[c.b];
    conflicts.push_back({{"a", {{"uav", a.uav}, {"sortie", a.index}}},
                         {"b", {{"uav", b.uav}, {"sortie", b.index}}},
                         {"t_start_s", c.t_start_s},
                         {"t_end_s", c.t_end_s},
                         {"min_distance_m", c.min_distance_m},
                         {"t_min_s", c.t_min_s},
                         {"where_m", {c.where_m.x(), c.where_m.y(), c.where_m.z()}}});
  }
  std::size_t delayed = 0, rerouted = 0, unresolved = 0;
  double delay_total = 0.0;
  for (const auto& s : r.sorties) {
    delayed += s.method == SortieMethod::Delayed;
    rerouted += s.method == SortieMethod::Rerouted;
    unresolved += s.method == SortieMethod::Unresolved;
    delay_total += s.delay_s();
  }
  return {{"instance", d.name},
          {"status", toString(r.status)},
          {"message", r.message},
          {"customers", d.customers.size()},
          {"fleet", {{"count", d.fleet.count}, {"capacity_kg", d.fleet.capacity_kg}}},
          {"F", r.total.total()},
          {"time_s", r.total.time_s},
          {"energy", r.total.energy},
          {"mtcr", r.timeliness.mtcr},
          {"timeliness", logistics::toJson(r.timeliness)},
          {"routing_estimate_F", r.routing_estimate},
          {"distance_m", r.distance_m},
          {"makespan_s", r.makespan_s},
          {"all_valid", r.all_valid},
          {"min_separation_m", finiteOrNull(r.separation.min_separation_m)},
          {"deconfliction",
           {{"mode", toString(settings.deconfliction)},
            {"separation_m", settings.separation_m},
            {"pad_slot_s", settings.pad_slot_s},
            {"drop_hold_s", settings.drop_hold_s},
            {"delay_step_s", settings.delay_step_s},
            {"delay_cost", settings.delay_cost},
            {"conflicts", r.separation.conflicts.size()},
            {"pad_conflicts", r.pad_conflicts},
            {"pairs_checked", r.separation.pairs_checked},
            {"delayed_sorties", delayed},
            {"rerouted_sorties", rerouted},
            {"unresolved_sorties", unresolved},
            {"total_delay_s", delay_total}}},
          {"conflicts", conflicts},
          {"matrix_ms", r.matrix_ms},
          {"routing_ms", r.routing_ms},
          {"planning_ms", r.planning_ms},
          {"sorties", sorties},
          {"legs", legs}};
}

std::string legsCsv(const DeliveryReport& r) {
  std::ostringstream os;
  os.precision(10);
  os << "uav,sortie,from,to,load_kg,length_m,depart_s,arrive_s,time_s,energy,F,status,valid\n";
  for (const auto& l : r.legs) {
    const core::Trajectory& flight = l.leg.flight;
    const bool flown = !flight.times_s.empty();
    os << l.uav << ',' << l.sortie << ',' << l.from << ',' << l.to << ',' << l.load_kg << ',' << l.leg.plan.length_m
       << ',' << (flown ? flight.times_s.front() : 0.0) << ',' << (flown ? flight.times_s.back() : 0.0) << ','
       << l.leg.terms.time_s << ',' << l.leg.terms.energy << ',' << l.leg.terms.total() << ','
       << core::toString(l.leg.plan.status) << ',' << (l.valid() ? 1 : 0) << '\n';
  }
  return os.str();
}

std::string sortiesCsv(const DeliveryReport& r) {
  std::ostringstream os;
  os.precision(10);
  os << "uav,sortie,ready_s,depart_s,return_s,delay_s,method,load_kg,F,customers,conflicts,exported\n";
  for (const auto& s : r.sorties) {
    std::string customers;
    for (const auto& c : s.customers) customers += (customers.empty() ? "" : " ") + c;
    os << s.uav << ',' << s.index << ',' << s.ready_s << ',' << s.depart_s << ',' << s.return_s << ',' << s.delay_s()
       << ',' << toString(s.method) << ',' << s.load_kg << ',' << s.terms.total() << ',' << customers << ','
       << s.conflicts << ',' << (s.exported() ? 1 : 0) << '\n';
  }
  return os.str();
}

std::string fleetCsv(const DeliveryReport& r) {
  std::ostringstream os;
  os.precision(10);
  os << "uav,sortie,t_s,x_m,y_m,z_m,phase\n";
  for (const auto& s : r.sorties) {
    const auto& t = s.track;
    for (std::size_t i = 0; i < t.positions_m.size(); ++i) {
      const char* phase = i == 0 ? "takeoff" : i + 1 == t.positions_m.size() ? "landing" : "air";
      const core::Vec3& p = t.positions_m[i];
      os << s.uav << ',' << s.index << ',' << t.times_s[i] << ',' << p.x() << ',' << p.y() << ',' << p.z() << ','
         << phase << '\n';
    }
  }
  return os.str();
}

std::string stopsCsv(const logistics::DeliveryInstance& d) {
  const core::VoxelGrid& grid = d.scenario.world.grid();
  std::ostringstream os;
  os.precision(10);
  os << "kind,name,x_m,y_m,z_m,load_kg\n";
  const auto row = [&](const char* kind, const std::string& name, const core::Cell& c, double load) {
    const core::Vec3 p = grid.center(c);
    os << kind << ',' << name << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << load << '\n';
  };
  row("depot", "depot", d.depot, 0.0);
  for (const auto& c : d.customers) row("customer", c.name, c.cell, c.load_kg);
  return os.str();
}

std::string mapTopCsv(const core::World& world) {
  const core::VoxelGrid& grid = world.grid();
  const double cs = grid.cellSize();
  std::ostringstream os;
  os.precision(10);
  os << "x_m,y_m,cell_m,top_m\n";
  for (int y = 0; y < grid.ny(); ++y) {
    for (int x = 0; x < grid.nx(); ++x) {
      const double ground = world.terrainHeight(x, y);
      double top = -1.0;
      for (int z = grid.nz() - 1; z >= 0 && top < 0.0; --z) {
        // Cells under the ground are blocked too; a column counts when something stands on the ground.
        if (grid.occupied({x, y, z}) && (z + 1) * cs > ground + 1e-9) top = (z + 1) * cs;
      }
      if (top >= 0.0) os << x * cs << ',' << y * cs << ',' << cs << ',' << top << '\n';
    }
  }
  return os.str();
}

core::io::FlightTrack sortieTrack(const SortieReport& sortie, const logistics::DeliveryInstance& d) {
  core::io::FlightTrack track =
      core::io::makeFlightTrack(sortie.flight, d.scenario.world, d.scenario.uav, d.name + " " + sortie.folder());
  track.actions.takeoff = true;
  track.actions.land = true;
  track.actions.drops = sortie.drops;
  return track;
}

std::vector<std::pair<std::string, std::string>> deliveryFlightFiles(
    const DeliveryReport& r, const logistics::DeliveryInstance& d, const std::vector<core::io::FlightFormat>& formats) {
  using core::io::FlightFormat;
  std::vector<FlightFormat> per_sortie;
  bool fleet_geojson = false;
  for (FlightFormat f : formats) {
    if (f == FlightFormat::GeoJson) {
      fleet_geojson = true;
    } else {
      per_sortie.push_back(f);
    }
  }
  std::vector<std::pair<std::string, std::string>> files;
  nlohmann::json features = nlohmann::json::array();
  const core::io::GeoFrame frame(d.scenario.world.origin());
  const auto point = [&](const core::Vec3& p) {
    const core::io::GeoPoint g = frame.toGeo(p);
    return nlohmann::json::array({g.longitude_deg, g.latitude_deg, g.altitude_m});
  };
  for (const SortieReport& s : r.sorties) {
    if (!s.exported()) continue;
    const core::io::FlightTrack track = sortieTrack(s, d);
    for (auto& [name, content] : core::io::renderFlightFiles(track, per_sortie)) {
      files.emplace_back(s.folder() + "/" + name, std::move(content));
    }
    nlohmann::json line = nlohmann::json::array();
    for (const auto& p : track.points) line.push_back({p.geo.longitude_deg, p.geo.latitude_deg, p.geo.altitude_m});
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                        {"properties",
                         {{"kind", "sortie"},
                          {"uav", s.uav},
                          {"sortie", s.index},
                          {"folder", s.folder()},
                          {"depart_s", s.depart_s},
                          {"return_s", s.return_s},
                          {"load_kg", s.load_kg},
                          {"customers", s.customers},
                          {"F", s.terms.total()}}}});
  }
  if (fleet_geojson) {
    const core::VoxelGrid& grid = d.scenario.world.grid();
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", point(grid.center(d.depot))}}},
                        {"properties", {{"kind", "depot"}, {"name", "depot"}}}});
    for (const auto& c : d.customers) {
      features.push_back({{"type", "Feature"},
                          {"geometry", {{"type", "Point"}, {"coordinates", point(grid.center(c.cell))}}},
                          {"properties", {{"kind", "customer"}, {"name", c.name}, {"load_kg", c.load_kg}}}});
    }
    files.emplace_back("fleet.geojson",
                       nlohmann::json({{"type", "FeatureCollection"}, {"features", features}}).dump(1) + "\n");
  }
  return files;
}

}  // namespace gmaponet::delivery
