#include "sim/pilots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <stdexcept>
#include <utility>

#include "baselines/apf.hpp"
#include "baselines/astar.hpp"
#include "baselines/ompl_planner.hpp"
#include "core/data_root.hpp"
#include "core/error.hpp"
#include "core/raycast.hpp"
#include "sim/policy_pilot.hpp"

namespace gmaponet::sim {

using core::Cell;
using core::Connectivity;
using core::Move;

std::string toString(ReplanTrigger trigger) {
  return trigger == ReplanTrigger::EveryStep ? "every" : "conflict";
}

ReplanTrigger parseReplanTrigger(const std::string& text) {
  if (text == "every") return ReplanTrigger::EveryStep;
  if (text == "conflict") return ReplanTrigger::OnConflict;
  throw std::invalid_argument("replan trigger must be 'every' or 'conflict', got '" + text + "'");
}

void PilotOptions::validate() const {
  if (!(sampling_budget_ms > 0.0)) throw std::invalid_argument("pilot.sampling_budget_ms must be > 0");
  if (sipp_window_steps < 1) throw std::invalid_argument("pilot.sipp_window_steps must be >= 1");
  if (sipp_max_expansions < 1) throw std::invalid_argument("pilot.sipp_max_expansions must be >= 1");
}

const Move* moveBetween(const Cell& from, const Cell& to, Connectivity connectivity) {
  static const Move kWait = [] {
    Move m;
    m.length_cells = 0.0;
    return m;
  }();
  const int dx = to.x - from.x;
  const int dy = to.y - from.y;
  const int dz = to.z - from.z;
  if (dx == 0 && dy == 0 && dz == 0) return &kWait;
  for (const Move& m : core::movesFor(connectivity)) {
    if (m.dx == dx && m.dy == dy && m.dz == dz) return &m;
  }
  return nullptr;
}

bool moveStaticallyLegal(const core::VoxelGrid& grid, const Cell& from, const Move& m) {
  const auto blocked = [&](const Cell& c) { return grid.occupied(c); };
  return grid.inBounds({from.x + m.dx, from.y + m.dy, from.z + m.dz}) && core::moveLegal(from, m, blocked);
}

bool moveClear(const core::VoxelGrid& grid, core::MoverTimeline& movers, const Cell& from, const Move& m,
               double t0_s) {
  return moveStaticallyLegal(grid, from, m) && !core::moveCollidesWithMovers(movers, from, m, t0_s);
}

const std::vector<core::Move>& movesWithWait(core::Connectivity conn) {
  static const auto build = [](core::Connectivity c) {
    std::vector<core::Move> moves;
    core::Move wait;
    wait.length_cells = 0.0;
    moves.push_back(wait);
    for (const core::Move& m : core::movesFor(c)) moves.push_back(m);
    return moves;
  };
  static const std::vector<core::Move> k4 = build(core::Connectivity::Four);
  static const std::vector<core::Move> k8 = build(core::Connectivity::Eight);
  static const std::vector<core::Move> k6 = build(core::Connectivity::Six);
  static const std::vector<core::Move> k18 = build(core::Connectivity::Eighteen);
  static const std::vector<core::Move> k26 = build(core::Connectivity::TwentySix);
  switch (conn) {
    case core::Connectivity::Four:
      return k4;
    case core::Connectivity::Eight:
      return k8;
    case core::Connectivity::Six:
      return k6;
    case core::Connectivity::Eighteen:
      return k18;
    default:
      return k26;
  }
}

bool planConflicts(const core::World& world, core::MoverTimeline& movers, const std::vector<Cell>& plan,
                   Connectivity connectivity) {
  const core::VoxelGrid& grid = world.grid();
  const auto blocked = [&](const Cell& c) { return grid.occupied(c); };
  for (std::size_t i = 0; i + 1 < plan.size(); ++i) {
    const Move* m = moveBetween(plan[i], plan[i + 1], connectivity);
    if (m == nullptr || !core::moveLegal(plan[i], *m, blocked)) return true;
    if (core::moveCollidesWithMovers(movers, plan[i], *m, static_cast<double>(i) * world.timeStep())) return true;
  }
  return false;
}

std::vector<Cell> gridMovesAlong(const core::VoxelGrid& grid, const std::vector<core::Vec3>& path, const Cell& start,
                                 Connectivity connectivity) {
  // The cells the path enters, in order, sampled every tenth of a cell of arc.
  const double cs = grid.cellSize();
  std::vector<Cell> entered{start};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const core::Vec3 d = path[i + 1] - path[i];
    const int samples = static_cast<int>(std::ceil(10.0 * d.norm() / cs));
    for (int k = 1; k <= samples; ++k) {
      const Cell c = grid.cellAt(path[i] + d * (static_cast<double>(k) / samples));
      if (c != entered.back()) entered.push_back(c);
    }
  }
  const auto blocked = [&](const Cell& c) { return grid.occupied(c); };
  const auto legal = [&](const Cell& from, const Cell& to) {
    const Move* m = moveBetween(from, to, connectivity);
    return m != nullptr && m->length_cells > 0.0 && core::moveLegal(from, *m, blocked);
  };
  std::vector<Cell> out{start};
  std::size_t at = 0;
  // From each cell, the farthest of the next entered cells one legal move reaches (a sampled walk
  // steps a face at a time, so three entries reach a corner-diagonal neighbour); where none does, a
  // free face neighbour bridges to the next one.
  constexpr std::size_t kLookahead = 3;
  while (at + 1 < entered.size()) {
    std::size_t best = 0;
    for (std::size_t j = at + 1; j < entered.size() && j <= at + kLookahead; ++j) {
      if (legal(out.back(), entered[j])) best = j;
    }
    if (best == 0) {
      const Cell from = out.back();
      const Cell& to = entered[at + 1];
      bool bridged = false;
      for (const Move& m : core::movesFor(connectivity)) {
        const Cell via{from.x + m.dx, from.y + m.dy, from.z + m.dz};
        if (m.length_cells != 1.0 || !legal(from, via) || !legal(via, to)) continue;
        out.push_back(via);
        bridged = true;
        break;
      }
      if (!bridged) break;
      best = at + 1;
    }
    out.push_back(entered[best]);
    at = best;
  }
  return out;
}

namespace {

// The held plan can be flown on: it has a next step, or the agent is at the goal.
bool hasPlan(const PilotInput& in) {
  return in.held_plan->size() > 1 || in.agent == in.goal;
}

Connectivity connectivityOf(const PilotOptions& o, const core::World& world) {
  return o.connectivity.value_or(core::defaultConnectivity(world.grid()));
}

// `astar_replan`: exact space–time A* against the predictions.
class AStarReplanPilot : public Pilot {
 public:
  explicit AStarReplanPilot(PilotOptions options) : options_(std::move(options)) {}
  std::string name() const override { return "astar_replan"; }

  PilotDecision decide(const PilotInput& in) override {
    const Connectivity conn = connectivityOf(options_, *in.world);
    PilotDecision out;
    if (options_.replan == ReplanTrigger::OnConflict && hasPlan(in)) {
      core::MoverTimeline& movers = occupancy(in);
      if (!planConflicts(*in.world, movers, *in.held_plan, conn)) return out;
    }
    baselines::AStarSettings s;
    s.connectivity = conn;
    s.time_budget_ms = in.budget_ms;
    if (!astar_ || astar_->settings().time_budget_ms != s.time_budget_ms || astar_->settings().connectivity != conn) {
      astar_.emplace(s);
    }
    core::MoverTimeline& movers = occupancy(in);
    core::PlanResult r = astar_->plan(*in.world, {in.agent, in.goal, 0.0}, movers);
    if (r.status != core::PlanStatus::Success && r.status != core::PlanStatus::Timeout && hasUncertainty(in)) {
      core::MoverTimeline& nominal = occupancy(in, false);  // no way for certain: the nominal one
      r = astar_->plan(*in.world, {in.agent, in.goal, 0.0}, nominal);
    }
    out.replanned = true;
    out.status = r.status;
    if (r.status == core::PlanStatus::Success) {
      out.keep = false;
      out.plan = r.cells;
    }
    return out;
  }

 private:
  PilotOptions options_;
  std::optional<baselines::AStar> astar_;
};

// `astar_static`: A* on the static map, a safety check against the predictions before each move.
class StaticAStarPilot : public Pilot {
 public:
  explicit StaticAStarPilot(PilotOptions options) : options_(std::move(options)) {}
  std::string name() const override { return "astar_static"; }

  PilotDecision decide(const PilotInput& in) override {
    const core::World& world = *in.world;
    const Connectivity conn = connectivityOf(options_, world);
    core::MoverTimeline& movers = occupancy(in);
    const core::World static_world(world.grid(), {}, {}, world.origin(), world.timeStep());
    PilotDecision out;
    std::vector<Cell> plan = *in.held_plan;
    core::MoverTimeline none(static_world);
    const bool blocked = in.map_changed && planConflicts(static_world, none, plan, conn);
    if ((!hasPlan(in) || blocked) && in.agent != in.goal) {
      out.replanned = true;
      out.status = staticPlan(static_world, in.agent, in.goal, conn, plan);
      if (out.status != core::PlanStatus::Success) plan = {in.agent};
    }
    const Move* next = plan.size() > 1 ? moveBetween(plan[0], plan[1], conn) : nullptr;
    if (next != nullptr && core::moveCollidesWithMovers(movers, in.agent, *next, 0.0)) {
      out.vetoed = true;
      const Move* wait = moveBetween(in.agent, in.agent, conn);
      if (!core::moveCollidesWithMovers(movers, in.agent, *wait, 0.0)) {
        plan.insert(plan.begin() + 1, in.agent);
      } else if (const Move* dodge = safestMove(world, movers, in.agent, in.goal, conn)) {
        const Cell to{in.agent.x + dodge->dx, in.agent.y + dodge->dy, in.agent.z + dodge->dz};
        std::vector<Cell> rest;
        out.replanned = true;
        out.status = staticPlan(static_world, to, in.goal, conn, rest);
        plan = {in.agent};
        if (out.status == core::PlanStatus::Success) {
          plan.insert(plan.end(), rest.begin(), rest.end());
        } else {
          plan.push_back(to);
        }
      } else {
        plan.insert(plan.begin() + 1, in.agent);  // nothing is safe: hovering is the least bad
      }
    }
    out.keep = plan == *in.held_plan;
    if (!out.keep) out.plan = std::move(plan);
    return out;
  }

 private:
  core::PlanStatus staticPlan(const core::World& world, const Cell& from, const Cell& goal, Connectivity conn,
                              std::vector<Cell>& cells) {
    baselines::AStarSettings s;
    s.connectivity = conn;
    s.time_aware = false;
    if (!astar_ || astar_->settings().connectivity != conn) astar_.emplace(s);
    core::PlanResult r = astar_->plan(world, {from, goal, 0.0});
    if (r.status == core::PlanStatus::Success) cells = std::move(r.cells);
    return r.status;
  }

  // The statically legal move that meets no predicted mover and ends nearest the goal.
  static const Move* safestMove(const core::World& world, core::MoverTimeline& movers, const Cell& at, const Cell& goal,
                                Connectivity conn) {
    const auto blocked = [&](const Cell& c) { return world.grid().occupied(c); };
    const Move* best = nullptr;
    double best_h = 0.0;
    for (const Move& m : core::movesFor(conn)) {
      if (!core::moveLegal(at, m, blocked) || core::moveCollidesWithMovers(movers, at, m, 0.0)) continue;
      const double h = core::gridHeuristic(conn, {at.x + m.dx, at.y + m.dy, at.z + m.dz}, goal);
      if (best == nullptr || h < best_h) {
        best = &m;
        best_h = h;
      }
    }
    return best;
  }

  PilotOptions options_;
  std::optional<baselines::AStar> astar_;
};

// The loop's rule is the cell rule: a mover box overlapping the UAV's cell is a collision, and a cell
// is overlapped exactly when its centre lies inside the box grown by half a cell. The continuous
// planners check the vehicle as a point, so they get grown boxes; a box is grown less where half a
// cell would already cover the UAV's own cell now (the margin is then violated, and a planner that
// saw its start covered could not plan the way out).
core::World grownMovers(const core::World& world, const Cell& agent) {
  const double cs = world.cellSize();
  const core::Vec3 uav = world.grid().center(agent);
  std::vector<core::MovingObstacle> grown = world.movers();
  for (auto& m : grown) {
    const core::Vec3 gap = (uav - m.positionAt(0.0)).cwiseAbs() - m.half_extent_m;
    const double room = gap.maxCoeff() - 0.5 * cs - 1e-6 * cs;
    m.half_extent_m.array() += std::clamp(room, 0.0, 0.5 * cs);
  }
  return core::World(world.grid(), {}, std::move(grown), world.origin(), world.timeStep());
}

// `apf`, `rrtstar`: a continuous planner against the predictions, flown as grid moves.
class ContinuousPilot : public Pilot {
 public:
  using Factory = std::function<std::unique_ptr<core::Planner>(const PilotInput&)>;
  ContinuousPilot(std::string name, PilotOptions options, Factory factory)
      : name_(std::move(name)), options_(std::move(options)), factory_(std::move(factory)) {}
  std::string name() const override { return name_; }

  PilotDecision decide(const PilotInput& in) override {
    const Connectivity conn = connectivityOf(options_, *in.world);
    PilotDecision out;
    if (options_.replan == ReplanTrigger::OnConflict && hasPlan(in)) {
      core::MoverTimeline& movers = occupancy(in);
      if (!planConflicts(*in.world, movers, *in.held_plan, conn)) return out;
    }
    const core::World world = grownMovers(*in.world, in.agent);
    const core::PlanResult r = factory_(in)->plan(world, {in.agent, in.goal, 0.0});
    out.replanned = true;
    out.status = r.status;
    std::vector<Cell> plan = *in.held_plan;
    if (r.status == core::PlanStatus::Success) {
      std::vector<Cell> cells = gridMovesAlong(in.world->grid(), r.waypoints_m, in.agent, conn);
      if (cells.size() >= 2) {
        plan = std::move(cells);
      } else {
        out.status = core::PlanStatus::Failed;  // no legal first move along the path
      }
    }
    // The path was checked in the planner's motion model (a point at constant speed); the move the
    // loop flies is a grid move under the cell rule. A first move the predictions say collides under
    // that rule becomes a hover when hovering is predicted safe (counted as a veto).
    core::MoverTimeline& movers = occupancy(in);
    if (plan.size() > 1 && planConflicts(*in.world, movers, {plan[0], plan[1]}, conn) &&
        !planConflicts(*in.world, movers, {in.agent, in.agent}, conn)) {
      plan.insert(plan.begin() + 1, in.agent);
      out.vetoed = true;
    }
    out.keep = plan == *in.held_plan;
    if (!out.keep) out.plan = std::move(plan);
    return out;
  }

 private:
  std::string name_;
  PilotOptions options_;
  Factory factory_;
};

}  // namespace

std::unique_ptr<Pilot> makePolicyPilot(const PilotOptions& o, bool shield) {
  // No --policy: the shipped one (core/data_root.hpp).
  rl::Policy policy = rl::Policy::load(o.policy_dir.empty() ? core::defaultPolicyDir().string() : o.policy_dir);
  if (o.connectivity && *o.connectivity != policy.config().connectivity) {
    throw core::InputError("command line", "--connectivity",
                           "the policy was trained with connectivity " + core::toString(policy.config().connectivity));
  }
  return std::make_unique<PolicyPilot>(std::move(policy), shield);
}

std::unique_ptr<Pilot> makeAStarReplanPilot(const PilotOptions& o) {
  return std::make_unique<AStarReplanPilot>(o);
}

std::unique_ptr<Pilot> makeStaticAStarPilot(const PilotOptions& o) {
  return std::make_unique<StaticAStarPilot>(o);
}

std::unique_ptr<Pilot> makeApfPilot(const PilotOptions& o) {
  return std::make_unique<ContinuousPilot>("apf", o, [o](const PilotInput& in) {
    baselines::ApfSettings s;
    s.connectivity = o.connectivity;
    s.seed = in.seed;
    // The loop flies the descent itself, cell by cell; pruning its trace would only cost time
    // (and it is not bounded by the time budget).
    s.prune = false;
    if (in.budget_ms > 0.0) s.time_budget_ms = in.budget_ms;
    return std::make_unique<baselines::ApfPlanner>(s);
  });
}

std::unique_ptr<Pilot> makeRrtStarPilot(const PilotOptions& o) {
  return std::make_unique<ContinuousPilot>("rrtstar", o, [o](const PilotInput& in) {
    baselines::OmplSettings s;
    s.algorithm = baselines::OmplAlgorithm::RRTstar;
    s.seed = in.seed;
    s.time_budget_ms = in.budget_ms > 0.0 ? 0.8 * in.budget_ms : o.sampling_budget_ms;
    s.max_iterations = o.sampling_max_iterations;
    return std::make_unique<baselines::OmplPlanner>(s);
  });
}

}  // namespace gmaponet::sim
