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

// The fleet's deconfliction: uses of the depot pad, conflicts of a sortie with the committed ones
// (own UAVs and the pad), the landing shift, and the earliest clear take-off.
namespace gmaponet::delivery::detail {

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

}  // namespace gmaponet::delivery::detail
