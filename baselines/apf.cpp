#include "baselines/apf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "baselines/timed_path.hpp"

namespace gmaponet::baselines {

using core::Cell;
using core::PlanResult;
using core::PlanStatus;
using core::Vec3;
using Clock = std::chrono::steady_clock;

void ApfSettings::validate() const {
  const auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("apf.") + field + " must be > 0");
  };
  positive(attractive_gain, "attractive_gain");
  positive(conic_radius_cells, "conic_radius_cells");
  if (!(repulsive_gain >= 0.0) || !std::isfinite(repulsive_gain)) {
    throw std::invalid_argument("apf.repulsive_gain must be >= 0");
  }
  positive(influence_cells, "influence_cells");
  positive(mover_influence_cells, "mover_influence_cells");
  positive(step_cells, "step_cells");
  if (step_cells > 1.0) throw std::invalid_argument("apf.step_cells must be <= 1 (a step crosses at most one cell)");
  positive(time_budget_ms, "time_budget_ms");
  if (stall_iterations < 1) throw std::invalid_argument("apf.stall_iterations must be >= 1");
  if (random_walks < 0) throw std::invalid_argument("apf.random_walks must be >= 0");
  if (walk_steps < 1) throw std::invalid_argument("apf.walk_steps must be >= 1");
  if (max_escapes < 0) throw std::invalid_argument("apf.max_escapes must be >= 0");
  if (wavefront_max_cells == 0) throw std::invalid_argument("apf.wavefront_max_cells must be > 0");
  if (connectivity) (void)core::movesFor(*connectivity);
}

ApfPlanner::ApfPlanner(ApfSettings settings) : settings_(std::move(settings)) { settings_.validate(); }

namespace {

// One query's state: position, time, trace, and the bookkeeping of local minima.
class ApfSearch {
 public:
  ApfSearch(const core::World& world, const core::PlanQuery& query, const ApfSettings& s)
      : world_(world),
        grid_(world.grid()),
        s_(s),
        checker_(world, s.avoid_movers),
        cs_(grid_.cellSize()),
        planar_(grid_.is2D()),
        goal_(grid_.center(query.goal)),
        goal_cell_(query.goal),
        step_m_(s.step_cells * grid_.cellSize()),
        rng_(s.seed),
        deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double, std::milli>(s.time_budget_ms))) {
    p_ = grid_.center(query.start);
    t_ = query.start_time_s;
    t0_ = query.start_time_s;
    trace_.push_back(p_);
    best_m_ = (p_ - goal_).norm();
    minimum_ref_m_ = best_m_;
    max_iterations_ = s.max_iterations > 0
                          ? s.max_iterations
                          : static_cast<std::uint64_t>(50.0 * (grid_.nx() + grid_.ny() + grid_.nz()) / s.step_cells);
  }

  PlanResult run() {
    PlanResult r;
    while (true) {
      if (const auto out = outOfBudget()) return fail(*out, budgetMessage());
      if ((p_ - goal_).norm() <= step_m_ * (1.0 + 1e-9) && checker_.segmentFree(p_, goal_, t_)) {
        advance(goal_);
        return success();
      }
      ++iterations_;
      bool moved = false;
      const Vec3 force = totalForce();
      if (force.norm() > 1e-12) {
        const Vec3 dir = force.normalized();
        for (double scale = 1.0; scale > 0.1 && !moved; scale *= 0.5) moved = tryStep(p_ + dir * (scale * step_m_));
      }
      const bool stalled = iterations_ - last_progress_ > static_cast<std::uint64_t>(s_.stall_iterations);
      if (moved && !stalled) continue;
      if (auto failed = escape()) return *failed;
    }
  }

 private:
  // ---- potentials -----------------------------------------------------------------------------

  // −∇U at the current position and time, in units of the cell-based potentials.
  Vec3 totalForce() const {
    const Vec3 to_goal = (goal_ - p_) / cs_;
    const double d = to_goal.norm();
    Vec3 f = d <= s_.conic_radius_cells ? Vec3(s_.attractive_gain * to_goal)
                                        : Vec3(s_.attractive_gain * s_.conic_radius_cells * to_goal / d);
    if (s_.repulsive_gain > 0.0) {
      Vec3 q;
      const double rho0 = s_.influence_cells;
      if (nearestStatic(rho0 * cs_, q)) f += repulsion(q, rho0);
      if (checker_.checksMovers()) {
        const double mrho0 = s_.mover_influence_cells;
        for (const auto& m : world_.movers()) {
          const Vec3 c = m.positionAt(t_);
          const Vec3 nearest = p_.cwiseMax(c - m.half_extent_m).cwiseMin(c + m.half_extent_m);
          if ((nearest - p_).norm() < mrho0 * cs_) f += repulsion(nearest, mrho0);
        }
      }
    }
    if (planar_) f.z() = 0.0;
    return f;
  }

  // Khatib's repulsive force from obstacle point q with influence distance rho0 (cells).
  Vec3 repulsion(const Vec3& q, double rho0) const {
    const Vec3 away = (p_ - q) / cs_;
    const double rho = std::max(away.norm(), 1e-3);
    if (rho >= rho0) return Vec3::Zero();
    return s_.repulsive_gain * (1.0 / rho - 1.0 / rho0) / (rho * rho) * (away / rho);
  }

  // Nearest point of the static obstacles (occupied cells, and everything outside the grid) within
  // radius_m of the current position; false when there is none.
  bool nearestStatic(double radius_m, Vec3& point) const {
    double best2 = radius_m * radius_m;
    bool found = false;
    const Vec3 extent = grid_.extent();
    for (int k = 0; k < (planar_ ? 2 : 3); ++k) {
      for (const double plane : {0.0, extent[k]}) {
        const double d = p_[k] - plane;
        if (d * d < best2) {
          best2 = d * d;
          point = p_;
          point[k] = plane;
          found = true;
        }
      }
    }
    const int r = static_cast<int>(std::ceil(radius_m / cs_));
    const Cell c0 = grid_.cellAt(p_);
    const int z_lo = planar_ ? 0 : std::max(0, c0.z - r);
    const int z_hi = planar_ ? 0 : std::min(grid_.nz() - 1, c0.z + r);
    for (int z = z_lo; z <= z_hi; ++z) {
      for (int y = std::max(0, c0.y - r); y <= std::min(grid_.ny() - 1, c0.y + r); ++y) {
        for (int x = std::max(0, c0.x - r); x <= std::min(grid_.nx() - 1, c0.x + r); ++x) {
          const Cell c{x, y, z};
          if (!grid_.occupiedIndex(grid_.index(c))) continue;
          const Vec3 lo(x * cs_, y * cs_, z * cs_);
          const Vec3 q = p_.cwiseMax(lo).cwiseMin(lo + Vec3::Constant(cs_));
          const double d2 = (q - p_).squaredNorm();
          if (d2 < best2) {
            best2 = d2;
            point = q;
            found = true;
          }
        }
      }
    }
    return found;
  }

  // ---- motion ---------------------------------------------------------------------------------

  bool tryStep(Vec3 q) {
    if (planar_) q.z() = p_.z();
    if (!checker_.segmentFree(p_, q, t_)) return false;
    advance(q);
    return true;
  }

  void advance(const Vec3& q) {
    t_ += (q - p_).norm() / checker_.speed();
    p_ = q;
    trace_.push_back(q);
    const double d = (p_ - goal_).norm();
    if (d < best_m_ - 0.1 * step_m_) {
      best_m_ = d;
      last_progress_ = iterations_;
      if (best_m_ < minimum_ref_m_ - 0.5 * cs_) {
        minimum_ref_m_ = best_m_;
        walks_here_ = 0;
      }
    } else if (d < best_m_) {
      best_m_ = d;
    }
  }

  // ---- local minima ---------------------------------------------------------------------------

  // Runs one escape; a result when the search must end.
  std::optional<PlanResult> escape() {
    if (s_.escape == ApfEscape::None) return fail(PlanStatus::NoPath, "local minimum (no escape configured)");
    if (escapes_ >= static_cast<std::uint64_t>(s_.max_escapes)) {
      return fail(PlanStatus::NoPath, "still in a local minimum after " + std::to_string(escapes_) + " escapes");
    }
    ++escapes_;
    last_progress_ = iterations_;
    // Within a cell of the goal the wavefront has nothing nearer to offer: what blocks the last
    // segment is a mover, and a walk lets time pass.
    const bool wavefront = s_.escape == ApfEscape::RandomWalkThenWavefront && walks_here_ >= s_.random_walks &&
                           best_m_ >= cs_;
    if (!wavefront) {
      ++walks_here_;
      ++random_walks_;
      randomWalk();
      return std::nullopt;
    }
    walks_here_ = 0;
    ++wavefronts_;
    return wavefrontEscape();
  }

  Vec3 randomDirection() {
    std::normal_distribution<double> n(0.0, 1.0);
    Vec3 d;
    do {
      d = Vec3(n(rng_), n(rng_), planar_ ? 0.0 : n(rng_));
    } while (d.norm() < 1e-9);
    return d.normalized();
  }

  void randomWalk() {
    constexpr int kTries = 10;
    for (int k = 0; k < s_.walk_steps; ++k) {
      ++iterations_;
      bool moved = false;
      for (int attempt = 0; attempt < kTries && !moved; ++attempt) moved = tryStep(p_ + randomDirection() * step_m_);
      if (!moved) return;
    }
  }

  // Breadth-first search over free cells (legal grid moves) for the nearest cell at least one cell
  // closer to the goal than the best distance so far, then flies its cell centres.
  std::optional<PlanResult> wavefrontEscape() {
    const core::Connectivity conn = s_.connectivity.value_or(core::defaultConnectivity(grid_));
    const auto& moves = core::movesFor(conn);
    const Cell from = grid_.cellAt(p_);
    const double target_m = best_m_ - cs_;
    std::unordered_map<std::size_t, std::size_t> parent;
    std::deque<Cell> queue{from};
    parent.emplace(grid_.index(from), grid_.index(from));
    std::optional<Cell> found;
    const auto blocked = [&](const Cell& c) { return grid_.occupied(c); };
    while (!queue.empty() && !found) {
      const Cell c = queue.front();
      queue.pop_front();
      for (const auto& m : moves) {
        if (!core::moveLegal(c, m, blocked)) continue;
        const Cell n{c.x + m.dx, c.y + m.dy, c.z + m.dz};
        if (!parent.emplace(grid_.index(n), grid_.index(c)).second) continue;
        if ((grid_.center(n) - goal_).norm() < target_m || n == goal_cell_) {
          found = n;
          break;
        }
        if (parent.size() >= s_.wavefront_max_cells) {
          return fail(PlanStatus::Timeout, "wavefront escape exceeded " + std::to_string(s_.wavefront_max_cells) +
                                               " cells");
        }
        queue.push_back(n);
      }
    }
    if (!found) return fail(PlanStatus::NoPath, "no cell nearer the goal is reachable from the local minimum");
    std::vector<Vec3> centres;
    for (std::size_t i = grid_.index(*found);; i = parent.at(i)) {
      centres.push_back(grid_.center(grid_.cellOf(i)));
      if (parent.at(i) == i) break;
    }
    std::reverse(centres.begin(), centres.end());
    for (const Vec3& c : centres) {
      ++iterations_;
      if ((c - p_).norm() < 1e-12) continue;
      if (!tryStep(c)) break;  // a mover is in the way: resume the descent from here
    }
    return std::nullopt;
  }

  // ---- results --------------------------------------------------------------------------------

  std::optional<PlanStatus> outOfBudget() {
    if (iterations_ >= max_iterations_) return PlanStatus::Timeout;
    if ((++budget_checks_ & 63U) == 0 && Clock::now() >= deadline_) return PlanStatus::Timeout;
    return std::nullopt;
  }

  std::string budgetMessage() const {
    return iterations_ >= max_iterations_ ? "step limit of " + std::to_string(max_iterations_) + " reached"
                                          : "time budget exhausted";
  }

  void addCounters(PlanResult& r) const {
    r.counters["iterations"] = static_cast<double>(iterations_);
    r.counters["escapes"] = static_cast<double>(escapes_);
    r.counters["random_walks"] = static_cast<double>(random_walks_);
    r.counters["wavefronts"] = static_cast<double>(wavefronts_);
    r.counters["trace_points"] = static_cast<double>(trace_.size());
    r.counters["raw_length_m"] = core::polylineLength(trace_);
  }

  PlanResult fail(PlanStatus status, std::string message) const {
    PlanResult r;
    r.status = status;
    r.message = std::move(message);
    addCounters(r);
    return r;
  }

  PlanResult success() const {
    PlanResult r;
    addCounters(r);
    std::vector<Vec3> path = s_.prune ? pruneWaypoints(checker_, trace_, t0_) : trace_;
    if (!checker_.pathFree(path, t0_)) {
      return fail(PlanStatus::Failed, "internal: the final path failed its exact re-check");
    }
    r.status = PlanStatus::Success;
    r.length_m = core::polylineLength(path);
    if (checker_.checksMovers()) r.times_s = checker_.times(path, t0_);
    r.waypoints_m = std::move(path);
    return r;
  }

  const core::World& world_;
  const core::VoxelGrid& grid_;
  const ApfSettings& s_;
  const TimedPathChecker checker_;
  const double cs_;
  const bool planar_;
  const Vec3 goal_;
  const Cell goal_cell_;
  const double step_m_;
  std::mt19937_64 rng_;
  const Clock::time_point deadline_;
  std::uint64_t max_iterations_ = 0;

  Vec3 p_;
  double t_ = 0.0;
  double t0_ = 0.0;
  std::vector<Vec3> trace_;
  double best_m_ = 0.0;
  double minimum_ref_m_ = 0.0;  // best distance when the current local minimum began
  std::uint64_t iterations_ = 0;
  std::uint64_t budget_checks_ = 0;
  std::uint64_t last_progress_ = 0;
  std::uint64_t escapes_ = 0;
  std::uint64_t random_walks_ = 0;
  std::uint64_t wavefronts_ = 0;
  int walks_here_ = 0;
};

}  // namespace

PlanResult ApfPlanner::plan(const core::World& world, const core::PlanQuery& query) {
  const auto t_begin = Clock::now();
  PlanResult result;
  std::string why;
  if (const PlanStatus ends = core::checkQueryEnds(world, query, &why); ends != PlanStatus::Success) {
    result.status = ends;
    result.message = why;
  } else if (query.start == query.goal) {
    result.status = PlanStatus::Success;
    result.waypoints_m = {world.grid().center(query.start)};
    if (settings_.avoid_movers && world.hasMovers()) result.times_s = {query.start_time_s};
  } else {
    result = ApfSearch(world, query, settings_).run();
  }
  result.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
  return result;
}

}  // namespace gmaponet::baselines
