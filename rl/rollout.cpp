#include "rl/rollout.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <torch/utils.h>

#include "rl/policy_model.hpp"

namespace gmaponet::rl {

namespace {

int argmax(const float* row, int n) {
  return static_cast<int>(std::max_element(row, row + n) - row);
}

// Appends one observation to an episode's record.
void append(EpisodeData& d, const ObservationView& v, int n, int a) {
  d.nodes.insert(d.nodes.end(), v.nodes, v.nodes + static_cast<std::ptrdiff_t>(n) * kNodeFeatures);
  d.valid.insert(d.valid.end(), v.node_valid, v.node_valid + n);
  d.global.insert(d.global.end(), v.global, v.global + kGlobalFeatures);
  d.mask.insert(d.mask.end(), v.action_mask, v.action_mask + a);
}

// The end of an episode: its outcome, and with `record` its final observation.
void finish(EpisodeData& d, GridEnv& env, const StepResult& last, const WindowSpec& w, bool record) {
  d.terminal = last.terminal;
  d.end = last.event;
  d.episode_return = env.episodeReturn();
  d.task_return = env.taskReturn();
  d.cells = env.path();
  d.length_cells = env.lengthCells();
  if (record) {
    ObservationBatch final_obs(w, 1);
    env.observe(final_obs.row(0));
    append(d, final_obs.row(0), w.nodeCount(), w.actionCount());
  }
}

}  // namespace

ActionRule sampleRule() {
  ActionRule rule;
  rule.reads_log_probs = true;
  rule.choose = [](const ActionInputs& in, std::mt19937_64& rng) {
    // Inverse-CDF draw from π(· | s), accumulated in double.
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double u = uniform(rng);
    int last_legal = 0;
    for (int k = 0; k < in.actions; ++k) {
      const double p = std::exp(static_cast<double>(in.log_probs[k]));
      if (p > 0.0) last_legal = k;
      u -= p;
      if (u <= 0.0) return ActionChoice{k};
    }
    return ActionChoice{last_legal};  // rounding left u slightly above 0
  };
  return rule;
}

ActionRule epsilonGreedyRule(double epsilon) {
  ActionRule rule;
  rule.reads_log_probs = true;
  rule.choose = [epsilon](const ActionInputs& in, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (uniform(rng) < epsilon) {
      std::vector<int> legal;
      for (int k = 0; k < in.actions; ++k) {
        if (in.mask[k]) legal.push_back(k);
      }
      if (!legal.empty()) {
        std::uniform_int_distribution<std::size_t> pick(0, legal.size() - 1);
        return ActionChoice{legal[pick(rng)]};
      }
    }
    return ActionChoice{argmax(in.log_probs, in.actions)};
  };
  return rule;
}

ActionRule greedyRule() {
  ActionRule rule;
  rule.choose = [](const ActionInputs& in, std::mt19937_64&) { return ActionChoice{argmax(in.logits, in.actions)}; };
  return rule;
}

ActionRule shieldRule() {
  ActionRule rule;
  rule.choose = [](const ActionInputs& in, std::mt19937_64&) {
    return shieldedChoice(in.logits, in.mask, in.actions, [&](int a) { return in.env->actionHitsMover(a); });
  };
  return rule;
}

int greedyChoice(const float* logits, int actions) { return argmax(logits, actions); }

ActionChoice shieldedChoice(const float* logits, const std::uint8_t* mask, int actions,
                            const std::function<bool(int)>& hits_mover) {
  const int greedy = argmax(logits, actions);
  if (!hits_mover(greedy)) return ActionChoice{greedy};
  int best = -1;
  for (int a = 0; a < actions; ++a) {
    if (!mask[a] || hits_mover(a)) continue;
    if (best < 0 || logits[a] > logits[best]) best = a;
  }
  return best >= 0 ? ActionChoice{best, true} : ActionChoice{greedy};
}

RolloutCollector::RolloutCollector(PolicyModel& model, EnvSettings env) : model_(&model), env_(std::move(env)) {}

std::vector<EpisodeData> RolloutCollector::collect(const std::vector<std::shared_ptr<const EpisodeMap>>& maps,
                                                   const ActionRule& rule, std::mt19937_64& rng,
                                                   Recording recording) const {
  torch::NoGradGuard no_grad;
  const WindowSpec& w = *model_->window;
  const bool record = recording == Recording::Training;
  const bool log_probs = record || rule.reads_log_probs;
  const int count = static_cast<int>(maps.size());
  std::vector<GridEnv> envs;
  envs.reserve(static_cast<std::size_t>(count));
  std::vector<EpisodeData> data(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    envs.emplace_back(env_, w);
    envs.back().reset(maps[static_cast<std::size_t>(i)]);
  }
  const int n = w.nodeCount();
  const int a = w.actionCount();
  ObservationBatch batch(w, count);
  std::vector<int> active;
  for (;;) {
    active.clear();
    for (int i = 0; i < count; ++i) {
      if (!envs[static_cast<std::size_t>(i)].done()) active.push_back(i);
    }
    if (active.empty()) break;
    const int rows = static_cast<int>(active.size());
    for (int r = 0; r < rows; ++r) {
      const auto i = static_cast<std::size_t>(active[static_cast<std::size_t>(r)]);
      envs[i].observe(batch.row(r));
      if (record) append(data[i], batch.row(r), n, a);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const torch::Tensor logits =
        model_->net->forward(batch.nodes(rows), batch.valid(rows), batch.global(rows), batch.mask(rows)).contiguous();
    torch::Tensor logp_all;
    if (log_probs) logp_all = torch::log_softmax(logits, -1).contiguous();
    std::vector<ActionChoice> choices(static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r) {
      const auto i = static_cast<std::size_t>(active[static_cast<std::size_t>(r)]);
      ActionInputs in;
      in.logits = logits.data_ptr<float>() + static_cast<std::ptrdiff_t>(r) * a;
      in.log_probs = log_probs ? logp_all.data_ptr<float>() + static_cast<std::ptrdiff_t>(r) * a : nullptr;
      in.mask = batch.mask_.data() + static_cast<std::ptrdiff_t>(r) * a;
      in.observation = batch.row(r);
      in.window = &w;
      in.env = &envs[i];
      in.actions = a;
      choices[static_cast<std::size_t>(r)] = rule.choose(in, rng);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (int r = 0; r < rows; ++r) {
      const auto i = static_cast<std::size_t>(active[static_cast<std::size_t>(r)]);
      const ActionChoice& c = choices[static_cast<std::size_t>(r)];
      EpisodeData& d = data[i];
      d.decision_ms += ms;
      d.overrides += c.overridden ? 1 : 0;
      if (record) {
        const float* row = logp_all.data_ptr<float>() + static_cast<std::ptrdiff_t>(r) * a;
        d.actions.push_back(c.action);
        d.logp.push_back(row[c.action]);
        d.logp_all.insert(d.logp_all.end(), row, row + a);
      }
      const StepResult res = envs[i].step(c.action);
      if (record) d.rewards.push_back(static_cast<float>(res.reward));
      ++d.steps;
      if (envs[i].done()) finish(d, envs[i], res, w, record);
    }
  }
  return data;
}

EpisodeData RolloutCollector::reenact(std::shared_ptr<const EpisodeMap> map,
                                      const std::vector<std::int64_t>& actions) const {
  const WindowSpec& w = *model_->window;
  GridEnv env(env_, w);
  env.reset(std::move(map));
  ObservationBatch obs(w, 1);
  EpisodeData d;
  for (const std::int64_t action : actions) {
    if (env.done()) throw std::invalid_argument("reenact: an action after the episode's end");
    if (action < 0 || action >= w.actionCount()) throw std::invalid_argument("reenact: no such action");
    env.observe(obs.row(0));
    append(d, obs.row(0), w.nodeCount(), w.actionCount());
    d.actions.push_back(action);
    const StepResult res = env.step(static_cast<int>(action));
    d.rewards.push_back(static_cast<float>(res.reward));
    ++d.steps;
    if (env.done()) finish(d, env, res, w, true);
  }
  if (!env.done()) throw std::invalid_argument("reenact: the actions end before the episode does");
  return d;
}

NetInputs Batch::inputsOf(const torch::Tensor& t_idx) const {
  const torch::Tensor o_idx = obs_of.index_select(0, t_idx);
  return {nodes.index_select(0, o_idx), valid.index_select(0, o_idx), global.index_select(0, o_idx),
          mask.index_select(0, o_idx)};
}

NetInputs Batch::allTransitions() const {
  return {nodes.index_select(0, obs_of), valid.index_select(0, obs_of), global.index_select(0, obs_of),
          mask.index_select(0, obs_of)};
}

namespace {

template <typename T>
torch::Tensor tensorOf(std::vector<T>& v, std::vector<std::int64_t> shape, torch::Dtype dtype) {
  return torch::from_blob(v.data(), shape, dtype).clone();
}

}  // namespace

Batch makeBatch(const std::vector<EpisodeData>& episodes, const WindowSpec& window) {
  const std::int64_t n = window.nodeCount();
  const std::int64_t a = window.actionCount();
  std::vector<float> nodes, valid, global, logp, logp_all;
  std::vector<std::uint8_t> mask;
  std::vector<std::int64_t> obs_of, actions;
  Batch b;
  std::int64_t obs = 0;
  for (const auto& d : episodes) {
    b.obs_base.push_back(obs);
    b.step_base.push_back(static_cast<std::int64_t>(actions.size()));
    nodes.insert(nodes.end(), d.nodes.begin(), d.nodes.end());
    valid.insert(valid.end(), d.valid.begin(), d.valid.end());
    global.insert(global.end(), d.global.begin(), d.global.end());
    mask.insert(mask.end(), d.mask.begin(), d.mask.end());
    for (int k = 0; k < d.steps; ++k) obs_of.push_back(obs + k);
    actions.insert(actions.end(), d.actions.begin(), d.actions.end());
    logp.insert(logp.end(), d.logp.begin(), d.logp.end());
    logp_all.insert(logp_all.end(), d.logp_all.begin(), d.logp_all.end());
    obs += d.steps + 1;
  }
  b.transitions = static_cast<std::int64_t>(actions.size());
  b.nodes = tensorOf(nodes, {obs, n, kNodeFeatures}, torch::kFloat32);
  b.valid = tensorOf(valid, {obs, n}, torch::kFloat32);
  b.global = tensorOf(global, {obs, kGlobalFeatures}, torch::kFloat32);
  b.mask = tensorOf(mask, {obs, a}, torch::kUInt8).to(torch::kBool);
  b.obs_of = tensorOf(obs_of, {b.transitions}, torch::kInt64);
  b.actions = tensorOf(actions, {b.transitions}, torch::kInt64);
  b.old_logp = tensorOf(logp, {b.transitions}, torch::kFloat32);
  b.old_logp_all = tensorOf(logp_all, {b.transitions, a}, torch::kFloat32);
  return b;
}

std::vector<std::int64_t> shuffledIndices(std::int64_t count, std::mt19937_64& rng) {
  std::vector<std::int64_t> idx(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) idx[static_cast<std::size_t>(i)] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  return idx;
}

torch::Tensor indexTensor(const std::vector<std::int64_t>& order, std::int64_t start, std::int64_t len) {
  std::vector<std::int64_t> mb(order.begin() + start, order.begin() + start + len);
  return torch::from_blob(mb.data(), {len}, torch::kInt64).clone();
}

torch::Tensor floatTensor(std::vector<float>& values) {
  return torch::from_blob(values.data(), {static_cast<std::int64_t>(values.size())}, torch::kFloat32).clone();
}

}  // namespace gmaponet::rl
