#include "traffic/traffic.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "core/raycast.hpp"
#include "traffic/seeds.hpp"

namespace gmaponet::traffic {

using core::Vec3;

DeviationSettings DeviationSettings::fromLevel(double level, double noncooperative_share) {
  if (!(level >= 0.0 && level <= 1.0)) throw std::invalid_argument("deviation level must lie in [0, 1]");
  DeviationSettings d;
  d.speed_noise = 0.3 * level;
  d.stop_probability = 0.05 * level;
  d.max_stop_steps = 5;
  d.turn_probability = 0.5 * level;
  d.max_detour_cells = 3;
  d.noncooperative_share = noncooperative_share;
  return d;
}

void DeviationSettings::validate() const {
  const auto unit = [](double v, const char* field) {
    if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument(std::string("deviation.") + field + " must lie in [0, 1]");
  };
  unit(speed_noise, "speed_noise");
  unit(stop_probability, "stop_probability");
  unit(turn_probability, "turn_probability");
  unit(noncooperative_share, "noncooperative_share");
  if (max_stop_steps < 1) throw std::invalid_argument("deviation.max_stop_steps must be >= 1");
  if (max_detour_cells < 1) throw std::invalid_argument("deviation.max_detour_cells must be >= 1");
}

const Vec3& MoverTrack::at(int step) const {
  const int i = std::clamp(step + 1, 0, static_cast<int>(positions_m.size()) - 1);
  return positions_m[static_cast<std::size_t>(i)];
}

Vec3 Traffic::positionAt(std::size_t mover, double t_s) const {
  const MoverTrack& m = movers[mover];
  const double u = t_s / time_step_s;
  const double k = std::floor(u);
  const double w = u - k;
  constexpr double kSnap = 1e-9;  // step times computed as t0 + k · step land within rounding of a step
  if (w < kSnap) return m.at(static_cast<int>(k));
  if (w > 1.0 - kSnap) return m.at(static_cast<int>(k) + 1);
  const Vec3& a = m.at(static_cast<int>(k));
  const Vec3& b = m.at(static_cast<int>(k) + 1);
  return a + (b - a) * w;
}

void Traffic::boxesAt(double t_s, std::vector<core::MoverBox>& out) const {
  for (std::size_t i = 0; i < movers.size(); ++i) out.push_back({positionAt(i, t_s), movers[i].half_extent_m});
}

core::MoverTimeline Traffic::timeline(const core::World& world) const {
  return core::MoverTimeline(
      world, [this](double t_s, std::vector<core::MoverBox>& out) { boxesAt(t_s, out); }, !movers.empty());
}

namespace {

using Rng = std::mt19937_64;

double uniform01(Rng& rng) {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}
int uniformInt(Rng& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

// The junctions of an announced route: arc positions of its vertices within one cycle, in the order
// the mover passes them (ping-pong: out along the polyline, back through the inner vertices).
std::vector<double> junctionArcs(const core::MovingObstacle& m) {
  const auto& w = m.waypoints_m;
  std::vector<double> cum{0.0};
  for (std::size_t i = 1; i < w.size(); ++i) cum.push_back(cum.back() + (w[i] - w[i - 1]).norm());
  std::vector<double> arcs = cum;
  if (m.mode == core::MotionMode::PingPong) {
    const double open = cum.back();
    for (std::size_t j = w.size() - 2; j >= 1; --j) arcs.push_back(2.0 * open - cum[j]);
  }
  return arcs;
}

// One mover's realised motion, advanced step by step.
class Walker {
 public:
  Walker(const core::MovingObstacle& route, const core::World& world, const DeviationSettings& d, Rng rng)
      : route_(route), world_(world), dev_(d), rng_(std::move(rng)) {
    const double cycle = route.cycleLength();
    moving_ = route.waypoints_m.size() >= 2 && route.speed_mps > 0.0 && cycle > 0.0;
    cycle_m_ = cycle;
    if (moving_) arcs_ = junctionArcs(route);
    if (dev_.speed_noise > 0.0) noise_ = dev_.speed_noise * std::normal_distribution<double>(0.0, 1.0)(rng_);
    position_ = route.positionAt(0.0);
  }

  const Vec3& position() const { return position_; }

  // Motion from step k − 1 to step k (k ≥ 1).
  void advance(int k) {
    if (!moving_) return;
    const double dt = world_.timeStep();
    if (stop_left_ > 0) {
      --stop_left_;
      reanchor(k);
      return;
    }
    if (dev_.stop_probability > 0.0 && uniform01(rng_) < dev_.stop_probability) {
      stop_left_ = uniformInt(rng_, 1, dev_.max_stop_steps) - 1;
      reanchor(k);
      return;
    }
    double factor = 1.0;
    if (dev_.speed_noise > 0.0) {
      constexpr double kRho = 0.8;
      noise_ = kRho * noise_ +
               std::sqrt(1.0 - kRho * kRho) * dev_.speed_noise * std::normal_distribution<double>(0.0, 1.0)(rng_);
      factor = std::clamp(1.0 + noise_, 0.1, 2.0);
    }
    if (!legs_.empty()) {
      flyLegs(factor * route_.speed_mps * dt, k);
      return;
    }
    // On the route: the progress time runs at `factor`; an undisturbed step stays exactly on the
    // announced schedule (tau = anchor + steps · dt, no accumulated rounding).
    const double tau_b = factor == 1.0 ? anchor_tau_ + (k - anchor_step_) * dt : tau_ + factor * dt;
    if (dev_.turn_probability > 0.0 && turnAtJunction(tau_, tau_b, k)) return;
    tau_ = tau_b;
    if (factor != 1.0) reanchor(k);
    position_ = route_.positionAt(tau_);
  }

 private:
  void reanchor(int k) {
    anchor_tau_ = tau_;
    anchor_step_ = k;
  }

  double arcOf(double tau) const { return (tau + route_.phase_s) * route_.speed_mps; }
  double tauOf(double arc) const { return arc / route_.speed_mps - route_.phase_s; }

  // Looks for junctions passed between tau_a and tau_b; on a turn, leaves the route there and flies
  // the rest of the step's distance along the new legs. Returns true when it turned.
  bool turnAtJunction(double tau_a, double tau_b, int k) {
    const double ua = arcOf(tau_a);
    const double ub = arcOf(tau_b);
    const auto n_arcs = arcs_.size();
    for (double n = std::floor(ua / cycle_m_); n * cycle_m_ <= ub; n += 1.0) {
      for (std::size_t j = 0; j < n_arcs; ++j) {
        const double u = n * cycle_m_ + arcs_[j];
        if (u <= ua || u > ub) continue;
        if (uniform01(rng_) >= dev_.turn_probability) continue;
        const double u_prev = j > 0 ? n * cycle_m_ + arcs_[j - 1] : (n - 1.0) * cycle_m_ + arcs_[n_arcs - 1];
        const double u_next = j + 1 < n_arcs ? n * cycle_m_ + arcs_[j + 1] : (n + 1.0) * cycle_m_ + arcs_[0];
        if (!startDetour(tauOf(u_prev), tauOf(u), tauOf(u_next))) continue;
        flyLegs(ub - u, k);
        return true;
      }
    }
    return false;
  }

  // Plans the legs of a turn at the junction reached at tau_j; false when no free side cell exists.
  bool startDetour(double tau_prev, double tau_j, double tau_next) {
    const core::VoxelGrid& grid = world_.grid();
    const Vec3 junction = route_.positionAt(tau_j);
    const Vec3 next = route_.positionAt(tau_next);
    Vec3 in = junction - route_.positionAt(tau_prev);
    const Vec3 out = next - junction;
    if (in.norm() < 1e-9) in = out;
    const Vec3 in_unit = in.norm() > 0.0 ? Vec3(in.normalized()) : Vec3::Zero();
    const Vec3 out_unit = out.norm() > 0.0 ? Vec3(out.normalized()) : Vec3::Zero();
    std::vector<Vec3> sides;
    for (int axis = 0; axis < (grid.is2D() ? 2 : 3); ++axis) {
      for (int sign : {-1, 1}) {
        Vec3 e = Vec3::Zero();
        e[axis] = sign;
        if (std::abs(e.dot(in_unit)) < 0.5 && e.dot(out_unit) < 0.9) sides.push_back(e);
      }
    }
    if (sides.empty()) return false;
    const Vec3 e = sides[static_cast<std::size_t>(uniformInt(rng_, 0, static_cast<int>(sides.size()) - 1))];
    const int want = uniformInt(rng_, 1, dev_.max_detour_cells);
    const double cs = grid.cellSize();
    int free_cells = 0;
    while (free_cells < want && !grid.occupied(grid.cellAt(junction + e * ((free_cells + 1) * cs)))) ++free_cells;
    if (free_cells == 0) return false;
    const Vec3 side = junction + e * (free_cells * cs);
    legs_ =
        core::segmentFree(grid, side, next) ? std::vector<Vec3>{side, next} : std::vector<Vec3>{side, junction, next};
    position_ = junction;
    rejoin_tau_ = tau_next;
    return true;
  }

  // Flies `distance` metres along the legs; back on the route at their end.
  void flyLegs(double distance, int k) {
    while (distance > 0.0 && !legs_.empty()) {
      const Vec3 d = legs_.front() - position_;
      const double len = d.norm();
      if (len <= distance) {
        position_ = legs_.front();
        legs_.erase(legs_.begin());
        distance -= len;
      } else {
        position_ += d * (distance / len);
        distance = 0.0;
      }
    }
    if (!legs_.empty()) return;
    tau_ = rejoin_tau_ + distance / route_.speed_mps;
    reanchor(k);
    position_ = route_.positionAt(tau_);
  }

  const core::MovingObstacle& route_;
  const core::World& world_;
  DeviationSettings dev_;
  Rng rng_;
  bool moving_ = false;
  double cycle_m_ = 0.0;
  std::vector<double> arcs_;
  Vec3 position_ = Vec3::Zero();
  double tau_ = 0.0;  ///< progress time on the route: the position is route.positionAt(tau)
  double anchor_tau_ = 0.0;
  int anchor_step_ = 0;
  int stop_left_ = 0;
  double noise_ = 0.0;
  std::vector<Vec3> legs_;  ///< off the route: points still to fly to, the route's next vertex last
  double rejoin_tau_ = 0.0;
};

}  // namespace

Traffic simulateTraffic(const core::World& world, const DeviationSettings& deviation, int steps, std::uint64_t seed) {
  deviation.validate();
  if (steps < 0) throw std::invalid_argument("traffic steps must be >= 0");
  Traffic traffic;
  traffic.time_step_s = world.timeStep();
  const auto& movers = world.movers();
  traffic.movers.resize(movers.size());
  // Exactly round(share · n) non-cooperative movers, chosen by the seed.
  std::vector<std::size_t> order(movers.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  Rng pick(mixSeed(seed, 0x6e6f6e636f6f70ULL));
  std::shuffle(order.begin(), order.end(), pick);
  const auto silent = static_cast<std::size_t>(std::llround(deviation.noncooperative_share * movers.size()));
  for (std::size_t i = 0; i < silent; ++i) traffic.movers[order[i]].cooperative = false;

  for (std::size_t i = 0; i < movers.size(); ++i) {
    MoverTrack& track = traffic.movers[i];
    track.half_extent_m = movers[i].half_extent_m;
    track.positions_m.reserve(static_cast<std::size_t>(steps) + 2);
    track.positions_m.push_back(movers[i].positionAt(-world.timeStep()));
    Walker walker(movers[i], world, deviation, Rng(mixSeed(seed, i + 1)));
    track.positions_m.push_back(walker.position());
    for (int k = 1; k <= steps; ++k) {
      walker.advance(k);
      track.positions_m.push_back(walker.position());
    }
  }
  return traffic;
}

}  // namespace gmaponet::traffic
