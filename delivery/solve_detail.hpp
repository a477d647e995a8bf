#pragma once
/// @file Internal to delivery/: the pieces of the solve that delivery.cpp (the solve),
/// sortie.cpp (one sortie planned and flown, its flight pieces) and fleet.cpp (the fleet's
/// deconfliction: pad slots, conflicts between own UAVs, take-off times) share. Not installed, not
/// included outside delivery/.

#include <array>
#include <chrono>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "delivery/delivery.hpp"

namespace gmaponet::delivery::detail {

using Clock = std::chrono::steady_clock;
inline double msSince(Clock::time_point t0) {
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

// One use of the depot pad: a take-off [depart − slot, depart] or a landing [return, return + slot].
struct PadUse {
  double from_s;
  double to_s;
  // Touching ends (one UAV lifts off as the other's landing ends) do not overlap.
  bool overlaps(const PadUse& o) const { return from_s < o.to_s - 1e-9 && o.from_s < to_s - 1e-9; }
};

// --- sortie.cpp: flight pieces, one sortie planned and flown, a sortie shifted in time ---------

// Appends `piece` (starting where `flight` ends) to `flight`.
void appendFlight(core::Trajectory& flight, const core::Trajectory& piece);

void appendHold(core::Trajectory& flight, double hold_s);

// The sortie's flight with the vertical take-off before it and the landing after it, from and to
// `pad` (the ground, or just under it for the obstacle the other UAVs plan around).
core::Trajectory withPadPieces(const core::Trajectory& flight, const core::Vec3& pad, double slot_s);

// True when every hold of `flight` (hover segments) keeps the safety radius from the world's movers,
// sampled every tenth of a second (the validator does not see the holds: they lie between legs).
bool holdsClear(const core::World& world, const core::Trajectory& flight, double safety_radius_m);

// Plans and flies one sortie departing at `depart_s` in `world`.
Candidate flySortie(const FleetContext& fc, const core::World& world, const RouteStops& route, int uav, int index,
                    double ready_s, double depart_s);

// The candidate departing `shift` later: every time moves, and what depends on time (the moving
// obstacles) is checked again.
Candidate shifted(const Candidate& c, double shift, const core::World& world, const core::UavParams& uav);

// --- fleet.cpp: pad slots, conflicts with the committed sorties, the earliest clear take-off ---

std::array<PadUse, 2> padUses(const SortieReport& s, double slot_s);

// The committed sorties of other UAVs that `track` comes closer to than the separation.
std::size_t conflictsWith(const core::Trajectory& track, int uav, const std::vector<SortieReport>& committed,
                          double separation_m);

// The committed sorties of other UAVs whose use of the pad overlaps one of `s`'s.
std::size_t padConflictsWith(const SortieReport& s, const std::vector<SortieReport>& committed, double slot_s);

// How much later `s` must depart so that its landing no longer overlaps a use of the pad by another
// UAV (0 when it does not).
double landingShift(const SortieReport& s, const std::vector<SortieReport>& committed, double slot_s);

// Acceptable for the fleet: every leg flown and valid, the holds clear of the world's movers, eq 36,
// no more drops after their window than `window_breaks` (those of the sortie planned alone: a remedy
// may not break a window the plan alone keeps), the pad free at its take-off and landing, and clear
// of every committed sortie of the other UAVs.
bool acceptable(const Candidate& c, const core::World& world, const core::UavParams& uav,
                const std::vector<SortieReport>& committed, const DeliverySettings& settings, int window_breaks);

// The world with the committed sorties of the other UAVs as timed moving obstacles: boxes of half
// side separation − safety radius, so that keeping the safety radius from one keeps the separation
// from the UAV at its centre. Their pad ends sit just under the ground, where they block nothing.
core::World worldWithTraffic(const core::World& world, const std::vector<SortieReport>& committed, int uav,
                             const DeliverySettings& settings, const core::UavParams& params, const core::Vec3& pad);

// The earliest departure at or after `from` (on the delay grid from `ready`) whose take-off and
// first moment at the depot cell are clear of the committed sorties; nullopt beyond max_delay_s.
std::optional<double> clearTakeoff(const FleetContext& fc, int uav, double ready, double from,
                                   const std::vector<SortieReport>& committed);

}  // namespace gmaponet::delivery::detail
