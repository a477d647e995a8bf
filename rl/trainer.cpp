#include "rl/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include <torch/optim/adam.h>
#include <torch/utils.h>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "rl/policy_model.hpp"

namespace gmaponet::rl {

std::string toString(GrpoVariant v) {
  return v == GrpoVariant::Paper ? "paper" : "group";
}

GrpoVariant parseGrpoVariant(const std::string& text) {
  if (text == "paper") return GrpoVariant::Paper;
  if (text == "group") return GrpoVariant::Group;
  throw std::invalid_argument("GRPO variant must be paper or group, got '" + text + "'");
}

std::string toString(PolicyStep s) {
  return s == PolicyStep::Normalized ? "normalized" : "adam";
}

PolicyStep parsePolicyStep(const std::string& text) {
  if (text == "normalized") return PolicyStep::Normalized;
  if (text == "adam") return PolicyStep::Adam;
  throw std::invalid_argument("policy step must be normalized or adam, got '" + text + "'");
}

void GrpoSettings::validate() const {
  auto fail = [](const std::string& field, const std::string& rule) {
    throw std::invalid_argument("grpo." + field + " " + rule);
  };
  if (!(discount > 0.0 && discount <= 1.0)) fail("discount", "must lie in (0, 1]");
  if (!(gae_lambda >= 0.0 && gae_lambda <= 1.0)) fail("gae_lambda", "must lie in [0, 1]");
  if (!(clip > 0.0 && clip < 1.0)) fail("clip", "must lie in (0, 1)");
  if (!(policy_lr > 0.0 && policy_lr < 10.0)) fail("policy_lr", "must lie in (0, 10)");
  if (!(value_lr > 0.0 && value_lr < 10.0)) fail("value_lr", "must lie in (0, 10)");
  if (!(norm_constant > 0.0)) fail("norm_constant", "must be > 0");
  if (!(kl_threshold >= 0.0)) fail("kl_threshold", "must be >= 0");
  if (!(rollback > 0.0 && rollback <= 1.0)) fail("rollback", "must lie in (0, 1]");
  if (policy_epochs < 1) fail("policy_epochs", "must be >= 1");
  if (value_epochs < 1) fail("value_epochs", "must be >= 1");
  if (minibatch < 1) fail("minibatch", "must be >= 1");
  if (!(entropy_coef >= 0.0)) fail("entropy_coef", "must be >= 0");
  if (group_size < 2) fail("group_size", "must be >= 2");
  if (!(kl_coef >= 0.0)) fail("kl_coef", "must be >= 0");
}

void TrainerSettings::validate() const {
  (void)algorithm(algo);
  network.validate();
  env.validate();
  grpo.validate();
  if (episodes_per_update < 1) throw std::invalid_argument("trainer.episodes_per_update must be >= 1");
  if (algorithm(algo).ppo && grpo.variant == GrpoVariant::Group) {
    throw std::invalid_argument("trainer.algo ppo uses GAE with a value network; the group variant does not apply");
  }
  if (grpo.variant == GrpoVariant::Group && episodes_per_update < grpo.group_size) {
    throw std::invalid_argument("trainer.episodes_per_update must be >= grpo.group_size for group GRPO");
  }
}

namespace {

nlohmann::json grpoJson(const GrpoSettings& g) {
  return {{"variant", toString(g.variant)},
          {"discount", g.discount},
          {"gae_lambda", g.gae_lambda},
          {"clip", g.clip},
          {"policy_step", toString(g.policy_step)},
          {"policy_lr", g.policy_lr},
          {"value_lr", g.value_lr},
          {"norm_constant", g.norm_constant},
          {"kl_threshold", g.kl_threshold},
          {"rollback", g.rollback},
          {"policy_epochs", g.policy_epochs},
          {"value_epochs", g.value_epochs},
          {"minibatch", g.minibatch},
          {"entropy_coef", g.entropy_coef},
          {"group_size", g.group_size},
          {"kl_coef", g.kl_coef}};
}

GrpoSettings grpoFromJson(const nlohmann::json& j) {
  GrpoSettings g;
  g.variant = parseGrpoVariant(j.at("variant").get<std::string>());
  g.discount = j.at("discount").get<double>();
  g.gae_lambda = j.at("gae_lambda").get<double>();
  g.clip = j.at("clip").get<double>();
  g.policy_step = parsePolicyStep(j.at("policy_step").get<std::string>());
  g.policy_lr = j.at("policy_lr").get<double>();
  g.value_lr = j.at("value_lr").get<double>();
  g.norm_constant = j.at("norm_constant").get<double>();
  g.kl_threshold = j.at("kl_threshold").get<double>();
  g.rollback = j.at("rollback").get<double>();
  g.policy_epochs = j.at("policy_epochs").get<int>();
  g.value_epochs = j.at("value_epochs").get<int>();
  g.minibatch = j.at("minibatch").get<int>();
  g.entropy_coef = j.at("entropy_coef").get<double>();
  g.group_size = j.at("group_size").get<int>();
  g.kl_coef = j.at("kl_coef").get<double>();
  return g;
}

// One episode's data, gathered during the lockstep rollout.
struct EpisodeData {
  std::vector<float> nodes;
  std::vector<float> valid;
  std::vector<float> global;
  std::vector<std::uint8_t> mask;
  std::vector<std::int64_t> actions;
  std::vector<float> logp;      // log π_old(a_t | s_t)
  std::vector<float> logp_all;  // log π_old(· | s_t), A per step
  std::vector<float> rewards;
  int steps = 0;  // observations = steps + 1 (the final one bootstraps truncations)
  bool terminal = false;
  StepEvent end = StepEvent::None;
  double episode_return = 0.0;
};

// Concatenated batch of episodes as tensors.
struct Batch {
  torch::Tensor nodes;                  // [O, N, F]
  torch::Tensor valid;                  // [O, N]
  torch::Tensor global;                 // [O, G]
  torch::Tensor mask;                   // [O, A] bool
  torch::Tensor obs_of;                 // [T] observation index of transition t
  torch::Tensor actions;                // [T]
  torch::Tensor old_logp;               // [T]
  torch::Tensor old_logp_all;           // [T, A]
  std::vector<std::int64_t> obs_base;   // first observation of each episode
  std::vector<std::int64_t> step_base;  // first transition of each episode
  std::int64_t transitions = 0;
};

template <typename T>
torch::Tensor tensorOf(std::vector<T>& v, std::vector<std::int64_t> shape, torch::Dtype dtype) {
  return torch::from_blob(v.data(), shape, dtype).clone();
}

}  // namespace

struct Trainer::Impl {
  TrainerSettings settings;
  EpisodeSource source;
  std::unique_ptr<EpisodeMaps> maps;
  std::shared_ptr<PolicyModel> model;
  ValueNet value{nullptr};
  std::unique_ptr<torch::optim::Adam> policy_adam;
  std::unique_ptr<torch::optim::Adam> value_adam;
  std::mt19937_64 rng;
  std::vector<EpisodeRecord> records;
  std::uint64_t env_steps = 0;
  double wall_s = 0.0;
  bool ppo = false;        // the PPO baseline instead of GRPO
  double collect_s = 0.0;  // this process only (not checkpointed)
  double update_s = 0.0;

  Impl(TrainerSettings s, EpisodeSource src) : settings(std::move(s)), source(std::move(src)) {
    settings.network.encoder = algorithm(settings.algo).encoder;
    // The shaping's γ must be the discount of the return it is summed into, or the potentials do not
    // telescope: group GRPO ranks undiscounted episode returns, and with γ < 1 in the shaping a long
    // loiter far from the goal would collect (1 − γ)·|Φ| per step and outscore arriving.
    settings.env.reward.discount = settings.grpo.variant == GrpoVariant::Group ? 1.0 : settings.grpo.discount;
    settings.validate();
    ppo = algorithm(settings.algo).ppo;
    maps = std::make_unique<EpisodeMaps>(source, settings.env);
    torch::set_num_threads(1);  // tiny networks run faster on one thread than split across cores
    torch::manual_seed(settings.seed);
    PolicyConfig config;
    config.algo = settings.algo;
    config.network = settings.network;
    config.env = settings.env;
    config.connectivity = maps->connectivity();
    model = std::make_shared<PolicyModel>(config);
    value = ValueNet(settings.network, *model->window);
    if (settings.grpo.policy_step == PolicyStep::Adam) {
      policy_adam = std::make_unique<torch::optim::Adam>(model->net->parameters(),
                                                         torch::optim::AdamOptions(settings.grpo.policy_lr));
    }
    value_adam =
        std::make_unique<torch::optim::Adam>(value->parameters(), torch::optim::AdamOptions(settings.grpo.value_lr));
    rng.seed(settings.seed ^ 0x5eedULL);
  }

  nlohmann::json settingsJson() const {
    return {{"algo", settings.algo},
            {"network", model->config.toJson().at("network")},
            {"env", toJson(settings.env)},
            {"grpo", grpoJson(settings.grpo)},
            {"episodes_per_update", settings.episodes_per_update},
            {"seed", settings.seed}};
  }

  // Runs `count` episodes in lockstep; episode i starts on map `map_index[i]`.
  std::vector<EpisodeData> collect(const std::vector<std::uint64_t>& map_index) {
    torch::NoGradGuard no_grad;
    const WindowSpec& w = *model->window;
    const int count = static_cast<int>(map_index.size());
    std::vector<GridEnv> envs;
    envs.reserve(static_cast<std::size_t>(count));
    std::vector<EpisodeData> data(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      envs.emplace_back(settings.env, w);
      envs.back().reset(maps->map(settings.seed, MapStream::Training, map_index[static_cast<std::size_t>(i)]));
    }
    const int n = w.nodeCount();
    const int a = w.actionCount();
    ObservationBatch batch(w, count);
    std::vector<int> active;
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    auto append = [&](EpisodeData& d, const ObservationView& v) {
      d.nodes.insert(d.nodes.end(), v.nodes, v.nodes + n * kNodeFeatures);
      d.valid.insert(d.valid.end(), v.node_valid, v.node_valid + n);
      d.global.insert(d.global.end(), v.global, v.global + kGlobalFeatures);
      d.mask.insert(d.mask.end(), v.action_mask, v.action_mask + a);
    };
    for (;;) {
      active.clear();
      for (int i = 0; i < count; ++i) {
        if (!envs[static_cast<std::size_t>(i)].done()) active.push_back(i);
      }
      if (active.empty()) break;
      const int rows = static_cast<int>(active.size());
      for (int r = 0; r < rows; ++r) {
        const auto i = static_cast<std::size_t>(active[static_cast<std::size_t>(r)]);
        const ObservationView v = batch.row(r);
        envs[i].observe(v);
        append(data[i], v);
      }
      const torch::Tensor logits =
          model->net->forward(batch.nodes(rows), batch.valid(rows), batch.global(rows), batch.mask(rows));
      const torch::Tensor logp_all = torch::log_softmax(logits, -1).contiguous();
      const float* lp = logp_all.data_ptr<float>();
      for (int r = 0; r < rows; ++r) {
        const auto i = static_cast<std::size_t>(active[static_cast<std::size_t>(r)]);
        const float* row = lp + static_cast<std::ptrdiff_t>(r) * a;
        // Sample from π_old(· | s) with the trainer's own generator (reproducible, checkpointed).
        double u = uniform(rng);
        int action = -1;
        int last_legal = 0;
        for (int k = 0; k < a; ++k) {
          const double p = std::exp(static_cast<double>(row[k]));
          if (p > 0.0) last_legal = k;
          u -= p;
          if (u <= 0.0) {
            action = k;
            break;
          }
        }
        if (action < 0) action = last_legal;  // rounding left u slightly above 0
        EpisodeData& d = data[i];
        d.actions.push_back(action);
        d.logp.push_back(row[action]);
        d.logp_all.insert(d.logp_all.end(), row, row + a);
        const StepResult res = envs[i].step(action);
        d.rewards.push_back(static_cast<float>(res.reward));
        ++d.steps;
        ++env_steps;
        if (envs[i].done()) {
          d.terminal = res.terminal;
          d.end = res.event;
          d.episode_return = envs[i].episodeReturn();
          ObservationBatch last(w, 1);
          envs[i].observe(last.row(0));
          append(d, last.row(0));
        }
      }
    }
    return data;
  }

  Batch makeBatch(std::vector<EpisodeData>& data) const {
    const WindowSpec& w = *model->window;
    const std::int64_t n = w.nodeCount();
    const std::int64_t a = w.actionCount();
    std::vector<float> nodes, valid, global, logp, logp_all;
    std::vector<std::uint8_t> mask;
    std::vector<std::int64_t> obs_of, actions;
    Batch b;
    std::int64_t obs = 0;
    for (auto& d : data) {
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

  std::vector<std::int64_t> shuffled(std::int64_t count) {
    std::vector<std::int64_t> idx(static_cast<std::size_t>(count));
    for (std::int64_t i = 0; i < count; ++i) idx[static_cast<std::size_t>(i)] = i;
    std::shuffle(idx.begin(), idx.end(), rng);
    return idx;
  }

  // One policy step on the loss (eq 11 or Adam).
  void policyStep(const torch::Tensor& loss) {
    if (policy_adam) {
      policy_adam->zero_grad();
      loss.backward();
      policy_adam->step();
      return;
    }
    model->net->zero_grad();
    loss.backward();
    torch::NoGradGuard no_grad;
    double norm2 = 0.0;
    for (const auto& p : model->net->parameters()) {
      if (p.grad().defined()) norm2 += p.grad().pow(2).sum().item<double>();
    }
    // Gradient ascent on J = −loss with a step of length lr (eq 11).
    const double scale = settings.grpo.policy_lr / std::sqrt(norm2 + settings.grpo.norm_constant);
    for (auto& p : model->net->parameters()) {
      if (p.grad().defined()) p.sub_(p.grad() * scale);
    }
  }

  // Policy epochs over the transitions with per-transition advantages; returns the stats.
  UpdateStats policyUpdate(const Batch& b, const torch::Tensor& advantages, bool allow_rollback = true) {
    GrpoSettings g = settings.grpo;
    if (!allow_rollback) g.kl_threshold = 0.0;
    UpdateStats st;
    std::vector<torch::Tensor> old_params;
    {
      torch::NoGradGuard no_grad;
      for (const auto& p : model->net->parameters()) old_params.push_back(p.detach().clone());
    }
    double loss_sum = 0.0;
    int loss_count = 0;
    // KL(π_old ‖ π_new) > δ triggers the rollback θ ← θ − η (θ − θ_old) and ends the update (eq 12).
    // The KL after a step is measured on the next minibatch's forward pass (fresh states, no extra
    // pass), and after the last step on that step's own minibatch.
    auto klOf = [](const torch::Tensor& old_all, const torch::Tensor& new_all) {
      return (torch::exp(old_all) * (old_all - new_all)).sum(-1).mean().item<double>();
    };
    auto rollBack = [&] {
      torch::NoGradGuard no_grad;
      auto params = model->net->parameters();
      for (std::size_t k = 0; k < params.size(); ++k) params[k].sub_(g.rollback * (params[k] - old_params[k]));
      st.rollback = true;
    };
    torch::Tensor last_nodes, last_valid, last_global, last_mask, last_old_all;
    for (int epoch = 0; epoch < g.policy_epochs && !st.rollback; ++epoch) {
      const std::vector<std::int64_t> order = shuffled(b.transitions);
      for (std::int64_t start = 0; start < b.transitions; start += g.minibatch) {
        const std::int64_t len = std::min<std::int64_t>(g.minibatch, b.transitions - start);
        std::vector<std::int64_t> mb(order.begin() + start, order.begin() + start + len);
        const torch::Tensor t_idx = torch::from_blob(mb.data(), {len}, torch::kInt64).clone();
        const torch::Tensor o_idx = b.obs_of.index_select(0, t_idx);
        const torch::Tensor nodes = b.nodes.index_select(0, o_idx);
        const torch::Tensor valid = b.valid.index_select(0, o_idx);
        const torch::Tensor global = b.global.index_select(0, o_idx);
        const torch::Tensor mask = b.mask.index_select(0, o_idx);
        const torch::Tensor act = b.actions.index_select(0, t_idx).unsqueeze(1);
        const torch::Tensor old_logp = b.old_logp.index_select(0, t_idx);
        const torch::Tensor old_all = b.old_logp_all.index_select(0, t_idx);
        const torch::Tensor adv = advantages.index_select(0, t_idx);

        const torch::Tensor logp_all = torch::log_softmax(model->net->forward(nodes, valid, global, mask), -1);
        if (loss_count > 0) {
          st.kl = klOf(old_all, logp_all.detach());
          if (g.kl_threshold > 0.0 && st.kl > g.kl_threshold) {
            rollBack();
            break;
          }
        }
        const torch::Tensor logp = logp_all.gather(1, act).squeeze(1);
        const torch::Tensor log_ratio = logp - old_logp;
        const torch::Tensor ratio = torch::exp(log_ratio);  // eq 8
        const torch::Tensor surrogate =
            torch::min(ratio * adv, torch::clamp(ratio, 1.0 - g.clip, 1.0 + g.clip) * adv);  // eqs 8–9, clipped
        torch::Tensor objective = surrogate;
        if (g.variant == GrpoVariant::Group && g.kl_coef > 0.0) {
          // k3 estimator of KL(π_θ ‖ π_ref) with π_ref the rollout policy: r − log r − 1, r = π_ref / π_θ.
          const torch::Tensor k3 = torch::exp(-log_ratio) + log_ratio - 1.0;
          objective = objective - g.kl_coef * k3;
        }
        torch::Tensor loss = -objective.mean();
        if (g.entropy_coef > 0.0) {
          const torch::Tensor entropy = -(torch::exp(logp_all) * logp_all).sum(-1).mean();
          loss = loss - g.entropy_coef * entropy;
        }
        policyStep(loss);
        loss_sum += loss.item<double>();
        ++loss_count;
        last_nodes = nodes;
        last_valid = valid;
        last_global = global;
        last_mask = mask;
        last_old_all = old_all;
      }
    }
    if (!st.rollback && loss_count > 0) {
      torch::NoGradGuard no_grad;
      st.kl = klOf(last_old_all,
                   torch::log_softmax(model->net->forward(last_nodes, last_valid, last_global, last_mask), -1));
      if (g.kl_threshold > 0.0 && st.kl > g.kl_threshold) rollBack();
    }
    st.policy_loss = loss_count ? loss_sum / loss_count : 0.0;
    return st;
  }

  UpdateStats updatePaper(std::vector<EpisodeData>& data) {
    const GrpoSettings& g = settings.grpo;
    Batch b = makeBatch(data);
    // Values of every observation under the current value net, then GAE (eqs 5–6) and TD targets
    // (eq 13) per episode, backwards in time.
    torch::Tensor values;
    {
      torch::NoGradGuard no_grad;
      values = value->forward(b.nodes, b.valid, b.global).contiguous();
    }
    const float* v = values.data_ptr<float>();
    std::vector<float> adv(static_cast<std::size_t>(b.transitions));
    std::vector<float> target(static_cast<std::size_t>(b.transitions));
    for (std::size_t e = 0; e < data.size(); ++e) {
      const EpisodeData& d = data[e];
      const std::int64_t ob = b.obs_base[e];
      const std::int64_t sb = b.step_base[e];
      double next_adv = 0.0;
      for (int k = d.steps - 1; k >= 0; --k) {
        const bool last = k == d.steps - 1;
        const double not_done = last && d.terminal ? 0.0 : 1.0;
        const double next_v = not_done * v[ob + k + 1];
        const double delta = d.rewards[static_cast<std::size_t>(k)] + g.discount * next_v - v[ob + k];  // eq 5
        const double a = delta + g.discount * g.gae_lambda * (last ? 0.0 : next_adv);                   // eq 6
        adv[static_cast<std::size_t>(sb + k)] = static_cast<float>(a);
        // GRPO: TD(0) targets (eq 13); PPO: λ-returns (advantage + value).
        target[static_cast<std::size_t>(sb + k)] =
            ppo ? static_cast<float>(a + v[ob + k])
                : static_cast<float>(d.rewards[static_cast<std::size_t>(k)] + g.discount * next_v);
        next_adv = a;
      }
    }
    torch::Tensor advantages = torch::from_blob(adv.data(), {b.transitions}, torch::kFloat32).clone();
    const double std_a = b.transitions > 1 ? advantages.std().item<double>() : 0.0;
    advantages = (advantages - advantages.mean()) / (std_a + g.norm_constant);  // eq 7
    UpdateStats st = policyUpdate(b, advantages, !ppo);
    // Value net on the TD targets, mean squared error, gradient steps (eqs 13–15).
    const torch::Tensor targets = torch::from_blob(target.data(), {b.transitions}, torch::kFloat32).clone();
    double vloss_sum = 0.0;
    int vloss_count = 0;
    for (int epoch = 0; epoch < g.value_epochs; ++epoch) {
      const std::vector<std::int64_t> order = shuffled(b.transitions);
      for (std::int64_t start = 0; start < b.transitions; start += g.minibatch) {
        const std::int64_t len = std::min<std::int64_t>(g.minibatch, b.transitions - start);
        std::vector<std::int64_t> mb(order.begin() + start, order.begin() + start + len);
        const torch::Tensor t_idx = torch::from_blob(mb.data(), {len}, torch::kInt64).clone();
        const torch::Tensor o_idx = b.obs_of.index_select(0, t_idx);
        const torch::Tensor pred = value->forward(b.nodes.index_select(0, o_idx), b.valid.index_select(0, o_idx),
                                                  b.global.index_select(0, o_idx));
        const torch::Tensor loss = (pred - targets.index_select(0, t_idx)).pow(2).mean();  // eq 14
        value_adam->zero_grad();
        loss.backward();
        value_adam->step();  // eq 15
        vloss_sum += loss.item<double>();
        ++vloss_count;
      }
    }
    st.value_loss = vloss_count ? vloss_sum / vloss_count : 0.0;
    return st;
  }

  UpdateStats updateGroup(std::vector<EpisodeData>& data, int group_size) {
    const GrpoSettings& g = settings.grpo;
    Batch b = makeBatch(data);
    std::vector<float> adv(static_cast<std::size_t>(b.transitions));
    for (std::size_t first = 0; first < data.size(); first += static_cast<std::size_t>(group_size)) {
      const std::size_t last = std::min(data.size(), first + static_cast<std::size_t>(group_size));
      double mean = 0.0;
      for (std::size_t e = first; e < last; ++e) mean += data[e].episode_return;
      mean /= static_cast<double>(last - first);
      double var = 0.0;
      for (std::size_t e = first; e < last; ++e)
        var += (data[e].episode_return - mean) * (data[e].episode_return - mean);
      const double sd = last - first > 1 ? std::sqrt(var / static_cast<double>(last - first - 1)) : 0.0;
      for (std::size_t e = first; e < last; ++e) {
        const double a = (data[e].episode_return - mean) / (sd + g.norm_constant);
        for (int k = 0; k < data[e].steps; ++k)
          adv[static_cast<std::size_t>(b.step_base[e] + k)] = static_cast<float>(a);
      }
    }
    const torch::Tensor advantages = torch::from_blob(adv.data(), {b.transitions}, torch::kFloat32).clone();
    return policyUpdate(b, advantages);
  }
};

Trainer::Trainer(TrainerSettings settings, EpisodeSource source)
    : impl_(std::make_unique<Impl>(std::move(settings), std::move(source))) {}
Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;
Trainer::Trainer(Trainer&&) noexcept = default;
Trainer& Trainer::operator=(Trainer&&) noexcept = default;

void Trainer::train(int total_episodes, const UpdateCallback& after_update) {
  Impl& m = *impl_;
  const auto& s = m.settings;
  while (static_cast<int>(m.records.size()) < total_episodes) {
    const auto t0 = std::chrono::steady_clock::now();
    const int done = static_cast<int>(m.records.size());
    const int count = std::min(s.episodes_per_update, total_episodes - done);
    const bool group = s.grpo.variant == GrpoVariant::Group;
    std::vector<std::uint64_t> map_index(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      // Group GRPO: every rollout of a group starts on the map of the group's first episode.
      const int first = group ? (i / s.grpo.group_size) * s.grpo.group_size : i;
      map_index[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(done + first);
    }
    std::vector<EpisodeData> data = m.collect(map_index);
    const auto t1 = std::chrono::steady_clock::now();
    const UpdateStats st = group ? m.updateGroup(data, s.grpo.group_size) : m.updatePaper(data);
    m.collect_s += std::chrono::duration<double>(t1 - t0).count();
    m.update_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::vector<EpisodeRecord> fresh;
    for (int i = 0; i < count; ++i) {
      const EpisodeData& d = data[static_cast<std::size_t>(i)];
      EpisodeRecord r;
      r.episode = done + i + 1;
      r.episode_return = d.episode_return;
      r.success = d.end == StepEvent::Goal;
      r.collision = isCollision(d.end);
      r.steps = d.steps;
      r.policy_loss = st.policy_loss;
      r.value_loss = st.value_loss;
      r.kl = st.kl;
      r.rollback = st.rollback;
      fresh.push_back(r);
    }
    m.records.insert(m.records.end(), fresh.begin(), fresh.end());
    m.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (after_update) after_update(fresh);
  }
}

void Trainer::save(const std::filesystem::path& file) const {
  const Impl& m = *impl_;
  torch::serialize::OutputArchive archive;
  archive.write(kFormatKey, c10::IValue(std::string(kFormatTag)));
  archive.write(kConfigKey, c10::IValue(m.model->config.toJson().dump()));
  torch::serialize::OutputArchive policy;
  m.model->net->save(policy);
  archive.write(kPolicyKey, policy);
  torch::serialize::OutputArchive value;
  m.value->save(value);
  archive.write(kValueKey, value);
  if (m.policy_adam) {
    torch::serialize::OutputArchive o;
    m.policy_adam->save(o);
    archive.write(kPolicyOptimKey, o);
  }
  torch::serialize::OutputArchive vo;
  m.value_adam->save(vo);
  archive.write(kValueOptimKey, vo);
  std::ostringstream rng_state;
  rng_state << m.rng;
  const nlohmann::json state = {{"settings", m.settingsJson()}, {"source", m.source.toJson()},
                                {"env_steps", m.env_steps},     {"wall_s", m.wall_s},
                                {"rng", rng_state.str()},       {"records", toJson(m.records)}};
  archive.write(kTrainerKey, c10::IValue(state.dump()));
  std::ostringstream bytes;
  archive.save_to(bytes);
  core::writeFileAtomic(file, bytes.str());
}

Trainer Trainer::resume(const std::filesystem::path& checkpoint) {
  if (!std::filesystem::is_regular_file(checkpoint)) {
    throw core::InputError(checkpoint.string(), "", "no checkpoint to resume from");
  }
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(checkpoint.string());
    if (readString(archive, kFormatKey) != kFormatTag) throw std::runtime_error("not a gmaponet checkpoint");
    const nlohmann::json state = nlohmann::json::parse(readString(archive, kTrainerKey));
    const nlohmann::json& sj = state.at("settings");
    TrainerSettings s;
    s.algo = sj.at("algo").get<std::string>();
    const PolicyConfig pc = PolicyConfig::fromJson(nlohmann::json::parse(readString(archive, kConfigKey)));
    s.network = pc.network;
    s.env = envSettingsFromJson(sj.at("env"));
    s.grpo = grpoFromJson(sj.at("grpo"));
    s.episodes_per_update = sj.at("episodes_per_update").get<int>();
    s.seed = sj.at("seed").get<std::uint64_t>();
    auto impl = std::make_unique<Impl>(s, EpisodeSource::fromJson(state.at("source")));
    torch::serialize::InputArchive policy;
    archive.read(kPolicyKey, policy);
    impl->model->net->load(policy);
    torch::serialize::InputArchive value;
    archive.read(kValueKey, value);
    impl->value->load(value);
    if (impl->policy_adam) {
      torch::serialize::InputArchive o;
      archive.read(kPolicyOptimKey, o);
      impl->policy_adam->load(o);
    }
    torch::serialize::InputArchive vo;
    archive.read(kValueOptimKey, vo);
    impl->value_adam->load(vo);
    impl->env_steps = state.at("env_steps").get<std::uint64_t>();
    impl->wall_s = state.at("wall_s").get<double>();
    std::istringstream rng_state(state.at("rng").get<std::string>());
    rng_state >> impl->rng;
    impl->records = recordsFromJson(state.at("records"));
    return Trainer(std::move(impl));
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw core::InputError(checkpoint.string(), "", std::string("cannot resume from this checkpoint: ") + e.what());
  }
}

Policy Trainer::policy() const {
  return Policy(impl_->model);
}
const std::vector<EpisodeRecord>& Trainer::records() const {
  return impl_->records;
}
int Trainer::episodes() const {
  return static_cast<int>(impl_->records.size());
}
std::uint64_t Trainer::envSteps() const {
  return impl_->env_steps;
}
double Trainer::wallSeconds() const {
  return impl_->wall_s;
}
double Trainer::rolloutSeconds() const {
  return impl_->collect_s;
}
double Trainer::updateSeconds() const {
  return impl_->update_s;
}
const TrainerSettings& Trainer::settings() const {
  return impl_->settings;
}
const EpisodeSource& Trainer::source() const {
  return impl_->source;
}
const EpisodeMaps& Trainer::maps() const {
  return *impl_->maps;
}

}  // namespace gmaponet::rl
