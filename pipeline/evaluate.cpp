#include "pipeline/evaluate.hpp"

#include <algorithm>
#include <sstream>

#include "baselines/astar.hpp"

namespace gmaponet::pipeline {

std::shared_ptr<const rl::EpisodeMap> evaluationMap(const rl::EpisodeMaps& maps, std::uint64_t seed, std::uint64_t k) {
  const auto map = maps.map(seed, rl::MapStream::Evaluation, k);
  if (!maps.fixed() || k == 0) return map;
  return rl::makeEpisodeMap(map->world, map->start, map->goal, map->connectivity,
                            map->start_time_s + static_cast<double>(k) * map->world->timeStep());
}

EvalSummary evaluatePolicy(const rl::Policy& policy, const rl::EpisodeSource& source, int count, std::uint64_t seed,
                           const EvalProgress& progress, const rl::RolloutOptions& rollout) {
  rl::EnvSettings env = policy.config().env;
  env.connectivity = policy.config().connectivity;
  const rl::EpisodeMaps maps(source, env);
  baselines::AStarSettings astar_settings;
  astar_settings.connectivity = policy.config().connectivity;
  baselines::AStar astar(astar_settings);
  EvalSummary s;
  s.episodes = count;
  s.shield = rollout.shield;
  double decisions = 0.0;
  double decision_ms = 0.0;
  for (int k = 0; k < count; ++k) {
    const auto map = evaluationMap(maps, seed, static_cast<std::uint64_t>(k));
    const rl::PolicyRollout r = policy.rollout(map, rollout);
    EvalEpisode e;
    e.index = static_cast<std::uint64_t>(k);
    e.start_time_s = map->start_time_s;
    e.episode_return = r.episode_return;
    e.task_return = r.task_return;
    e.end = rl::toString(r.end);
    e.success = r.end == rl::StepEvent::Goal;
    e.collision = rl::isCollision(r.end);
    e.steps = r.steps;
    e.length_m = r.length_cells * map->world->cellSize();
    e.decision_ms = r.decision_ms;
    e.shield_overrides = r.shield_overrides;
    s.shield_overrides += r.shield_overrides;
    const core::PlanResult ref = astar.plan(*map->world, {map->start, map->goal, map->start_time_s});
    e.reference_found = static_cast<bool>(ref);
    e.optimal_length_m = ref ? ref.length_m : 0.0;
    if (e.success && e.reference_found) e.spl_term = e.optimal_length_m / std::max(e.length_m, e.optimal_length_m);
    s.success_rate += e.success ? 1.0 : 0.0;
    s.collision_rate += e.collision ? 1.0 : 0.0;
    s.spl += e.spl_term;
    s.mean_steps += e.steps;
    s.reference_missing += e.reference_found ? 0 : 1;
    decisions += e.steps;
    decision_ms += e.decision_ms;
    s.rows.push_back(e);
    if (progress) progress(static_cast<std::size_t>(k + 1), static_cast<std::size_t>(count));
  }
  if (count > 0) {
    s.success_rate /= count;
    s.collision_rate /= count;
    s.spl /= count;
    s.mean_steps /= count;
  }
  s.mean_decision_ms = decisions > 0 ? decision_ms / decisions : 0.0;
  return s;
}

nlohmann::json evalJson(const EvalSummary& s) {
  return {{"episodes", s.episodes},
          {"success_rate", s.success_rate},
          {"collision_rate", s.collision_rate},
          {"spl", s.spl},
          {"mean_steps", s.mean_steps},
          {"reference_missing", s.reference_missing},
          {"mean_decision_ms", s.mean_decision_ms},
          {"shield", s.shield},
          {"shield_overrides", s.shield_overrides}};
}

std::string evalCsv(const EvalSummary& s) {
  std::ostringstream o;
  o.precision(9);
  o << "episode,end,success,collision,steps,length_m,optimal_length_m,spl_term,decision_ms,shield_overrides,start_time_"
       "s,"
       "return,task_return\n";
  for (const auto& e : s.rows) {
    o << e.index << ',' << e.end << ',' << (e.success ? 1 : 0) << ',' << (e.collision ? 1 : 0) << ',' << e.steps << ','
      << e.length_m << ',' << e.optimal_length_m << ',' << e.spl_term << ',' << e.decision_ms << ','
      << e.shield_overrides << ',' << e.start_time_s << ',' << e.episode_return << ',' << e.task_return << '\n';
  }
  return o.str();
}

}  // namespace gmaponet::pipeline
