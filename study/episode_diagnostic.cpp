#include "study/episode_diagnostic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "baselines/astar.hpp"
#include "core/grid_moves.hpp"
#include "core/reachability.hpp"
#include "pipeline/evaluate.hpp"
#include "rl/observation.hpp"
#include "study/report_format.hpp"

namespace gmaponet::study {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double straightLine(const core::Cell& a, const core::Cell& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  const double dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

core::Cell plus(const core::Cell& c, const core::Move& m) {
  return {c.x + m.dx, c.y + m.dy, c.z + m.dz};
}

bool hovering(const core::Move& m) {
  return m.dx == 0 && m.dy == 0 && m.dz == 0;
}

template <class Distance>
ShapingMinima shapingMinima(const core::VoxelGrid& grid, const rl::GeodesicField& field, const core::Cell& goal,
                            core::Connectivity connectivity, Distance&& d) {
  ShapingMinima out;
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  for (int z = 0; z < grid.nz(); ++z)
    for (int y = 0; y < grid.ny(); ++y)
      for (int x = 0; x < grid.nx(); ++x) {
        const core::Cell c{x, y, z};
        if (grid.occupied(c) || c == goal || !std::isfinite(field.at(c))) continue;
        ++out.cells;
        const double here = d(c);
        bool any_lower = false;
        bool all_higher = true;
        for (const core::Move& m : core::movesFor(connectivity)) {
          if (!core::moveLegal(c, m, blocked)) continue;
          const double there = d(plus(c, m));
          any_lower = any_lower || there < here - 1e-12;
          all_higher = all_higher && there > here + 1e-12;
        }
        if (!any_lower) ++out.non_strict;
        if (all_higher) {
          ++out.strict;
          out.strict_cells.push_back(c);
        }
      }
  return out;
}

// Follows the distance d down from the start: at every step the action whose arrival cell has the
// smallest d among the actions that are statically legal and do not collide with a mover.
template <class Distance>
ShapingDescent descend(const rl::EnvSettings& env, const rl::WindowSpec& window,
                       std::shared_ptr<const rl::EpisodeMap> map, bool oracle, Distance&& d) {
  rl::GridEnv e(env, window);
  e.reset(map);
  core::MoverTimeline movers(*map->world);
  const core::VoxelGrid& grid = map->world->grid();
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  ShapingDescent out;
  while (!e.done()) {
    const double t0 = map->start_time_s + e.steps() * map->world->timeStep();
    int best = -1;
    double best_d = kInf;
    int hover = -1;
    for (int a = 0; a < window.actionCount(); ++a) {
      const core::Move& m = window.actionMove(a);
      if (hovering(m)) hover = a;
      const core::Cell to = plus(e.agent(), m);
      if (!grid.inBounds(to) || !core::moveLegal(e.agent(), m, blocked)) continue;
      if (oracle && core::moveCollidesWithMovers(movers, e.agent(), m, t0)) continue;
      if (d(to) < best_d - 1e-12) {
        best_d = d(to);
        best = a;
      }
    }
    const int action = best >= 0 ? best : std::max(hover, 0);
    if (core::moveCollidesWithMovers(movers, e.agent(), window.actionMove(action), t0)) {
      // What the paper observation showed just before the collision.
      const int n = window.nodeCount();
      std::vector<float> nodes(static_cast<std::size_t>(n) * rl::kNodeFeatures);
      std::vector<float> valid(static_cast<std::size_t>(n));
      std::vector<float> global(rl::kGlobalFeatures);
      std::vector<std::uint8_t> mask(static_cast<std::size_t>(window.actionCount()));
      core::MoverTimeline obs_movers(*map->world);
      rl::buildPaperObservation(window, *map->world, obs_movers, e.agent(), map->goal, e.steps(), map->start_time_s,
                                env.observation.sensor_range_cells, env.mask_static,
                                {nodes.data(), valid.data(), global.data(), mask.data()});
      const auto flag = [&](int node) {
        return nodes[static_cast<std::size_t>(node) * rl::kNodeFeatures + rl::kPaperMoverNow] > 0.5f;
      };
      for (int i = 0; i < n; ++i) out.mover_in_window = out.mover_in_window || flag(i);
      out.mover_on_target = flag(window.actionNodes()[static_cast<std::size_t>(action)]);
    }
    out.end = e.step(action).event;
  }
  out.steps = e.steps();
  out.final_cell = e.agent();
  out.final_distance = d(e.agent());
  return out;
}

}  // namespace

EpisodeDiagnostic diagnoseEpisode(const rl::EpisodeSource& source, const rl::EnvSettings& env, int eval_episodes) {
  if (source.kind != rl::EpisodeSource::Kind::Builtin)
    throw std::invalid_argument("diagnoseEpisode: source must be a fixed (built-in) map");
  const rl::EpisodeMaps maps(source, env);
  const auto map = maps.map(1, rl::MapStream::Training, 0);
  const core::World& world = *map->world;
  const core::VoxelGrid& grid = world.grid();
  const rl::WindowSpec window(maps.connectivity(), env.observation, env.hover);
  const rl::RewardSettings& rw = env.reward;
  const core::Cell goal = map->goal;
  EpisodeDiagnostic out;
  out.source = source.describe();
  out.observation = rl::toString(env.observation.mode);
  out.window_xy = env.observation.radius_xy;
  out.window_z = grid.is2D() ? 0 : env.observation.radius_z;
  out.start = map->start;
  out.goal = goal;
  out.max_steps = env.maxStepsFor(grid);
  out.movers = static_cast<int>(world.movers().size());
  out.free_cells = static_cast<int>(grid.nx() * grid.ny() * grid.nz() - grid.occupiedCount());
  out.geodesic_cells = map->field.at(map->start);

  // Cost-to-go over (step, cell): the least step cost to the goal within the step limit.
  const int T = out.max_steps;
  const std::size_t cells = static_cast<std::size_t>(grid.nx()) * grid.ny() * grid.nz();
  const int actions = window.actionCount();
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  const double dt = world.timeStep();
  core::MoverTimeline movers(world);
  std::vector<std::vector<double>> cost(static_cast<std::size_t>(T) + 1, std::vector<double>(cells, kInf));
  std::vector<std::vector<std::uint32_t>> best(static_cast<std::size_t>(T), std::vector<std::uint32_t>(cells, 0));
  // legal[t][cell]: bit a set when action a neither collides nor leaves the map at step t.
  std::vector<std::vector<std::uint32_t>> legal(static_cast<std::size_t>(T), std::vector<std::uint32_t>(cells, 0));
  const auto stepCost = [&](const core::Move& m) {
    return rw.step_cost_per_cell * (hovering(m) ? rw.hover_cost_cells : m.length_cells);
  };
  for (int t = T - 1; t >= 0; --t) {
    const double t0 = map->start_time_s + t * dt;
    for (int z = 0; z < grid.nz(); ++z)
      for (int y = 0; y < grid.ny(); ++y)
        for (int x = 0; x < grid.nx(); ++x) {
          const core::Cell c{x, y, z};
          if (grid.occupied(c) || c == goal) continue;
          const std::size_t i = grid.index(c);
          double least = kInf;
          std::vector<double> value(static_cast<std::size_t>(actions), kInf);
          for (int a = 0; a < actions; ++a) {
            const core::Move& m = window.actionMove(a);
            const core::Cell to = plus(c, m);
            if (!grid.inBounds(to) || !core::moveLegal(c, m, blocked)) continue;
            if (core::moveCollidesWithMovers(movers, c, m, t0)) continue;
            legal[static_cast<std::size_t>(t)][i] |= 1u << a;
            const double v = stepCost(m) + (to == goal ? 0.0 : cost[static_cast<std::size_t>(t) + 1][grid.index(to)]);
            value[static_cast<std::size_t>(a)] = v;
            least = std::min(least, v);
          }
          cost[static_cast<std::size_t>(t)][i] = least;
          if (!std::isfinite(least)) continue;
          for (int a = 0; a < actions; ++a)
            if (value[static_cast<std::size_t>(a)] <= least + 1e-9) best[static_cast<std::size_t>(t)][i] |= 1u << a;
        }
  }

  // The optimal episode from the start: the lowest-index optimal action at each step.
  std::vector<std::pair<int, core::Cell>> optimal;
  if (std::isfinite(cost[0][grid.index(map->start)])) {
    core::Cell c = map->start;
    int t = 0;
    while (c != goal && t < T) {
      optimal.emplace_back(t, c);
      const std::uint32_t set = best[static_cast<std::size_t>(t)][grid.index(c)];
      int a = 0;
      while (!(set & (1u << a))) ++a;
      const core::Move& m = window.actionMove(a);
      out.optimal_length_cells += hovering(m) ? 0.0 : m.length_cells;
      out.optimal_hovers += hovering(m) ? 1 : 0;
      const core::Cell to = plus(c, m);
      if (straightLine(to, goal) > straightLine(c, goal) + 1e-12) ++out.optimal_steps_against_straight_line;
      c = to;
      ++t;
    }
    out.optimal_steps = t;
    out.optimal_task_return = rw.goal_reward - cost[0][grid.index(map->start)];
  }

  // Exact time-aware A* on the training episode and the evaluation episodes.
  baselines::AStarSettings astar_settings;
  astar_settings.connectivity = maps.connectivity();
  baselines::AStar astar(astar_settings);
  const core::PlanResult training = astar.plan(world, {map->start, goal, map->start_time_s});
  out.astar_training_solved = static_cast<bool>(training);
  out.astar_training_length_cells = training ? training.length_m / grid.cellSize() : 0.0;
  out.eval_episodes = eval_episodes;
  for (int k = 0; k < eval_episodes; ++k) {
    const auto e = pipeline::evaluationMap(maps, 1, static_cast<std::uint64_t>(k));
    if (astar.plan(*e->world, {e->start, e->goal, e->start_time_s})) ++out.astar_eval_solved;
  }

  // Shaping: the straight line (paper mode) and the geodesic field (full mode).
  const auto euclid = [&](const core::Cell& c) { return straightLine(c, goal); };
  const auto geodesic = [&](const core::Cell& c) { return map->field.at(c); };
  out.straight_line = shapingMinima(grid, map->field, goal, maps.connectivity(), euclid);
  out.geodesic = shapingMinima(grid, map->field, goal, maps.connectivity(), geodesic);
  out.straight_descent = descend(env, window, map, true, euclid);
  out.geodesic_descent = descend(env, window, map, true, geodesic);
  out.straight_descent_blind = descend(env, window, map, false, euclid);
  out.geodesic_descent_blind = descend(env, window, map, false, geodesic);

  // The untrained policy's exploration: uniformly random actions among the statically legal ones.
  {
    std::mt19937_64 rng(20250101);
    rl::GridEnv e(env, window);
    const int n = window.nodeCount();
    std::vector<float> nodes(static_cast<std::size_t>(n) * rl::kNodeFeatures);
    std::vector<float> valid(static_cast<std::size_t>(n));
    std::vector<float> global(rl::kGlobalFeatures);
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(actions));
    out.random.episodes = 2000;
    for (int k = 0; k < out.random.episodes; ++k) {
      e.reset(map);
      rl::StepEvent end = rl::StepEvent::None;
      while (!e.done()) {
        e.observe({nodes.data(), valid.data(), global.data(), mask.data()});
        std::vector<int> allowed;
        for (int a = 0; a < actions; ++a)
          if (mask[static_cast<std::size_t>(a)]) allowed.push_back(a);
        std::uniform_int_distribution<std::size_t> pick(0, allowed.size() - 1);
        end = e.step(allowed[pick(rng)]).event;
      }
      out.random.goal += end == rl::StepEvent::Goal ? 1 : 0;
      out.random.collisions += rl::isCollision(end) ? 1 : 0;
      out.random.step_limit += end == rl::StepEvent::StepLimit ? 1 : 0;
    }
  }

  // Aliasing: reachable states with a finite cost-to-go, keyed by their observation's bytes.
  std::vector<std::vector<char>> reach(static_cast<std::size_t>(T) + 1, std::vector<char>(cells, 0));
  reach[0][grid.index(map->start)] = 1;
  const int n = window.nodeCount();
  std::vector<float> nodes(static_cast<std::size_t>(n) * rl::kNodeFeatures);
  std::vector<float> valid(static_cast<std::size_t>(n));
  std::vector<float> global(rl::kGlobalFeatures);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(actions));
  const rl::ObservationView view{nodes.data(), valid.data(), global.data(), mask.data()};
  std::map<std::string, std::vector<std::uint32_t>> groups;  // observation bytes → optimal action sets
  std::map<std::pair<int, std::size_t>, std::string> key_of;
  for (int t = 0; t < T; ++t) {
    for (int z = 0; z < grid.nz(); ++z)
      for (int y = 0; y < grid.ny(); ++y)
        for (int x = 0; x < grid.nx(); ++x) {
          const core::Cell c{x, y, z};
          const std::size_t i = grid.index(c);
          if (!reach[static_cast<std::size_t>(t)][i] || c == goal) continue;
          const std::uint32_t ok = legal[static_cast<std::size_t>(t)][i];
          for (int a = 0; a < actions; ++a)
            if (ok & (1u << a)) reach[static_cast<std::size_t>(t) + 1][grid.index(plus(c, window.actionMove(a)))] = 1;
          if (!std::isfinite(cost[static_cast<std::size_t>(t)][i])) continue;
          core::MoverTimeline obs_movers(world);
          if (env.observation.mode == rl::ObservationMode::Paper) {
            rl::buildPaperObservation(window, world, obs_movers, c, goal, t, map->start_time_s,
                                      env.observation.sensor_range_cells, env.mask_static, view);
          } else {
            rl::buildObservation(window, world, map->field, obs_movers, c, goal, t, map->start_time_s, T,
                                 env.mask_static, view);
          }
          std::string key(reinterpret_cast<const char*>(nodes.data()), nodes.size() * sizeof(float));
          key.append(reinterpret_cast<const char*>(valid.data()), valid.size() * sizeof(float));
          key.append(reinterpret_cast<const char*>(global.data()), global.size() * sizeof(float));
          key.append(reinterpret_cast<const char*>(mask.data()), mask.size());
          groups[key].push_back(best[static_cast<std::size_t>(t)][i]);
          key_of[{t, i}] = key;
          ++out.aliasing.states;
        }
  }
  const auto conflicted = [](const std::vector<std::uint32_t>& sets, std::uint32_t own) {
    return std::any_of(sets.begin(), sets.end(), [&](std::uint32_t s) { return (s & own) == 0; });
  };
  out.aliasing.observations = static_cast<int>(groups.size());
  for (const auto& [key, sets] : groups) {
    const bool aliased = std::any_of(sets.begin(), sets.end(), [&](std::uint32_t s) { return conflicted(sets, s); });
    if (!aliased) continue;
    ++out.aliasing.aliased_groups;
    out.aliasing.aliased_states += static_cast<int>(sets.size());
  }
  for (const auto& [t, c] : optimal) {
    const std::size_t i = grid.index(c);
    ++out.aliasing.optimal_path_states;
    if (conflicted(groups.at(key_of.at({t, i})), best[static_cast<std::size_t>(t)][i]))
      ++out.aliasing.optimal_path_aliased;
  }
  return out;
}

std::string diagnosticMarkdown(const std::vector<EpisodeDiagnostic>& d) {
  using report_format::fmt;
  const auto cell = [](const core::Cell& c) {
    return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " + std::to_string(c.z) + ")";
  };
  const auto descent = [&](const ShapingDescent& s) {
    std::string text = rl::toString(s.end) + " after " + std::to_string(s.steps) + " steps at " + cell(s.final_cell) +
                       ", " + fmt(s.final_distance, 2) + " cells from the goal";
    if (s.end == rl::StepEvent::MoverCollision)
      text += std::string("; the paper observation before it: a mover ") +
              (s.mover_in_window ? "in the window" : "not in the window") +
              (s.mover_on_target ? ", on the target cell" : ", not on the target cell");
    return text;
  };
  std::ostringstream o;
  const auto row = [&](const std::string& name, auto&& value) {
    o << "| " << name << " |";
    for (const EpisodeDiagnostic& e : d) o << ' ' << value(e) << " |";
    o << '\n';
  };
  o << "| quantity |";
  for (const EpisodeDiagnostic& e : d) {
    const int xy = 2 * e.window_xy + 1;
    o << ' ' << e.source << ", `" << e.observation << "`, window " << xy << "×" << xy << "×" << 2 * e.window_z + 1
      << " |";
  }
  o << "\n|---|";
  for (std::size_t k = 0; k < d.size(); ++k) o << "---|";
  o << '\n';
  row("start → goal, step limit, movers", [&](const EpisodeDiagnostic& e) {
    return cell(e.start) + " → " + cell(e.goal) + ", " + std::to_string(e.max_steps) + ", " + std::to_string(e.movers);
  });
  row("free cells; static shortest path", [&](const EpisodeDiagnostic& e) {
    return std::to_string(e.free_cells) + "; " + fmt(e.geodesic_cells, 2) + " cells";
  });
  row("optimum over space and time: steps, length, hovers, task return", [&](const EpisodeDiagnostic& e) {
    if (e.optimal_steps < 0) return std::string("no collision-free episode");
    return std::to_string(e.optimal_steps) + ", " + fmt(e.optimal_length_cells, 2) + " cells, " +
           std::to_string(e.optimal_hovers) + ", " + fmt(e.optimal_task_return, 4);
  });
  row("exact A*: training episode; evaluation episodes solved", [&](const EpisodeDiagnostic& e) {
    return (e.astar_training_solved ? fmt(e.astar_training_length_cells, 2) + " cells" : std::string("failed")) + "; " +
           std::to_string(e.astar_eval_solved) + "/" + std::to_string(e.eval_episodes);
  });
  row("optimal steps that move away from the goal in straight line",
      [&](const EpisodeDiagnostic& e) { return std::to_string(e.optimal_steps_against_straight_line); });
  row("straight-line shaping: strict / non-strict local minima, of cells", [&](const EpisodeDiagnostic& e) {
    std::string cells;
    for (const core::Cell& c : e.straight_line.strict_cells) cells += (cells.empty() ? " " : ", ") + cell(c);
    return std::to_string(e.straight_line.strict) + " / " + std::to_string(e.straight_line.non_strict) + " of " +
           std::to_string(e.straight_line.cells) + cells;
  });
  row("geodesic shaping: strict / non-strict local minima", [&](const EpisodeDiagnostic& e) {
    return std::to_string(e.geodesic.strict) + " / " + std::to_string(e.geodesic.non_strict);
  });
  row("descent of the straight-line distance (mover oracle)",
      [&](const EpisodeDiagnostic& e) { return descent(e.straight_descent); });
  row("descent of the geodesic distance (mover oracle)",
      [&](const EpisodeDiagnostic& e) { return descent(e.geodesic_descent); });
  row("descent of the straight-line distance, blind to the movers",
      [&](const EpisodeDiagnostic& e) { return descent(e.straight_descent_blind); });
  row("descent of the geodesic distance, blind to the movers",
      [&](const EpisodeDiagnostic& e) { return descent(e.geodesic_descent_blind); });
  row("random legal actions: goal / mover collision / step limit, of episodes", [&](const EpisodeDiagnostic& e) {
    return std::to_string(e.random.goal) + " / " + std::to_string(e.random.collisions) + " / " +
           std::to_string(e.random.step_limit) + " of " + std::to_string(e.random.episodes);
  });
  row("reachable states (cell, step) that can still reach the goal; distinct observations",
      [&](const EpisodeDiagnostic& e) {
        return std::to_string(e.aliasing.states) + "; " + std::to_string(e.aliasing.observations);
      });
  row("aliased observations (states needing disjoint optimal actions); their states", [&](const EpisodeDiagnostic& e) {
    return std::to_string(e.aliasing.aliased_groups) + "; " + std::to_string(e.aliasing.aliased_states);
  });
  row("optimal episode's states aliased with a state needing other actions", [&](const EpisodeDiagnostic& e) {
    return std::to_string(e.aliasing.optimal_path_aliased) + " of " + std::to_string(e.aliasing.optimal_path_states);
  });
  return o.str();
}

}  // namespace gmaponet::study
