#include "delivery/solve_detail.hpp"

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

// One sortie: its flight assembled from legs, holds and pad pieces, planned and flown at one
// departure, and the same sortie shifted later in time.
namespace gmaponet::delivery::detail {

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

}  // namespace gmaponet::delivery::detail
