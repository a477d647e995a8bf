// `sipp`: windowed safe-interval search against the prediction's occupancy (baselines/sipp.hpp),
// the exact static distance field beyond the window, plan reuse while it stays safe.

#include <algorithm>
#include <optional>
#include <unordered_map>

#include "baselines/sipp.hpp"
#include "rl/geodesic.hpp"
#include "sim/pilots.hpp"

namespace gmaponet::sim {

using core::Cell;

namespace {

class SippPilot : public Pilot {
 public:
  explicit SippPilot(PilotOptions options) : options_(std::move(options)) {}
  std::string name() const override { return "sipp"; }
  void reset() override {
    field_.reset();
    learned_.clear();
  }

  void preflight(const PilotInput& in) override { updateField(in); }

  void updateField(const PilotInput& in) {
    const core::VoxelGrid& grid = in.world->grid();
    const core::Connectivity conn = options_.connectivity.value_or(core::defaultConnectivity(grid));
    if (!field_ || in.map_changed || field_->goal() != in.goal) {
      field_.emplace(grid, in.goal, conn);
      learned_.clear();
    }
  }

  PilotDecision decide(const PilotInput& in) override {
    const core::World& world = *in.world;
    const core::VoxelGrid& grid = world.grid();
    const core::Connectivity conn = options_.connectivity.value_or(core::defaultConnectivity(grid));
    updateField(in);
    const int w = options_.sipp_window_steps;
    PilotDecision out;
    core::MoverTimeline& occ = occupancy(in);
    // Reuse: the held plan, while it reaches the goal or half a window and meets nothing predicted.
    const std::vector<Cell>& held = *in.held_plan;
    if (held.size() > 1 && (held.back() == in.goal || static_cast<int>(held.size()) > w / 2)) {
      const std::size_t n = std::min(held.size(), static_cast<std::size_t>(w) + 1);
      if (!planConflicts(world, occ, std::vector<Cell>(held.begin(), held.begin() + static_cast<std::ptrdiff_t>(n)),
                         conn)) {
        return out;
      }
    }
    if (in.agent == in.goal) return out;
    baselines::SippSettings s;
    s.connectivity = conn;
    s.window_steps = w;
    s.max_expansions = options_.sipp_max_expansions;
    // 40 % of the step's budget: the rest is for the safety layer and turning the result into a plan.
    s.time_budget_ms = in.budget_ms > 0.0 ? 0.4 * in.budget_ms : 0.0;
    if (!sipp_ || sipp_->settings().window_steps != w || sipp_->settings().connectivity != conn ||
        sipp_->settings().time_budget_ms != s.time_budget_ms) {
      sipp_.emplace(s);
    }
    const auto h = [&](const Cell& c) {
      const double v = field_->at(c);
      if (!grid.inBounds(c)) return v;
      const auto it = learned_.find(grid.index(c));
      return it == learned_.end() ? v : std::max(v, it->second);
    };
    baselines::SippResult r = sipp_->plan(grid, occ, in.agent, in.goal, h);
    if (r.end == baselines::SippEnd::NoPath && hasUncertainty(in)) {
      core::MoverTimeline& nominal = occupancy(in, false);  // no way for certain: the nominal one
      r = sipp_->plan(grid, nominal, in.agent, in.goal, h);
    }
    out.replanned = true;
    if (r.end == baselines::SippEnd::NoPath) {
      out.status = core::PlanStatus::NoPath;
      return out;
    }
    // RTAA*: every expanded cell's heuristic rises to f* − g.
    for (const auto& [cell, g] : r.expanded) {
      double& v = learned_.try_emplace(cell, 0.0).first->second;
      v = std::max(v, r.f - g);
    }
    std::vector<Cell> plan = r.cells;
    if (r.end != baselines::SippEnd::Goal) descend(grid, conn, w, plan);
    if (plan.size() < 2) {
      out.status = core::PlanStatus::NoPath;
      return out;
    }
    out.keep = false;
    out.plan = std::move(plan);
    return out;
  }

 private:
  // Extends the plan beyond the window along the static field, up to `steps` moves (the plan the
  // loop holds, so that it can be reused while it stays safe).
  void descend(const core::VoxelGrid& grid, core::Connectivity conn, int steps, std::vector<Cell>& plan) const {
    const auto blocked = [&](const Cell& c) { return grid.occupied(c); };
    for (int i = 0; i < steps && plan.back() != field_->goal(); ++i) {
      const Cell at = plan.back();
      const core::Move* best = nullptr;
      double best_v = field_->at(at);
      for (const core::Move& m : core::movesFor(conn)) {
        const Cell to{at.x + m.dx, at.y + m.dy, at.z + m.dz};
        if (!core::moveLegal(at, m, blocked)) continue;
        const double v = field_->at(to) + m.length_cells;
        if (v < best_v + 1e-9 && field_->at(to) < field_->at(at)) {
          best = &m;
          best_v = v;
        }
      }
      if (best == nullptr) break;
      plan.push_back({at.x + best->dx, at.y + best->dy, at.z + best->dz});
    }
  }

  PilotOptions options_;
  std::optional<baselines::Sipp> sipp_;
  std::optional<rl::GeodesicField> field_;
  std::unordered_map<std::size_t, double> learned_;  ///< RTAA* heuristic per cell, over the field
};

}  // namespace

std::unique_ptr<Pilot> makeSippPilot(const PilotOptions& o) {
  return std::make_unique<SippPilot>(o);
}

}  // namespace gmaponet::sim
