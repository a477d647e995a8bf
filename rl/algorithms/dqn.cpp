#include "rl/algorithms/dqn.hpp"

#include <algorithm>
#include <deque>
#include <sstream>
#include <stdexcept>

#include <torch/utils.h>

#include "rl/algorithms/algorithm.hpp"
#include "rl/policy_model.hpp"
#include "rl/policy_step.hpp"
#include "rl/replay_buffer.hpp"

namespace gmaponet::rl {

void DqnSettings::validate() const {
  const char* o = "dqn";
  require(discount > 0.0 && discount <= 1.0, o, "discount", "must lie in (0, 1]");
  require(policy_lr > 0.0 && policy_lr < 10.0, o, "policy_lr", "must lie in (0, 10)");
  require(replay_capacity >= 1, o, "replay_capacity", "must be >= 1");
  require(batch >= 1, o, "batch", "must be >= 1");
  require(warmup >= 1 && warmup <= replay_capacity, o, "warmup", "must lie in [1, replay_capacity]");
  require(steps_per_update >= 1, o, "steps_per_update", "must be >= 1");
  require(target_sync >= 1, o, "target_sync", "must be >= 1");
  require(epsilon_start >= 0.0 && epsilon_start <= 1.0, o, "epsilon_start", "must lie in [0, 1]");
  require(epsilon_end >= 0.0 && epsilon_end <= 1.0, o, "epsilon_end", "must lie in [0, 1]");
  require(epsilon_decay_episodes >= 1, o, "epsilon_decay_episodes", "must be >= 1");
  require(max_grad_norm > 0.0, o, "max_grad_norm", "must be > 0");
}

namespace {

constexpr const char* kTargetKey = "dqn_target";
constexpr const char* kStateKey = "dqn_state";

/// After each batch of lockstep episodes has been stored in the replay, one gradient step per
/// steps_per_update of its transitions on minibatches drawn from the replay; the target network
/// copied every target_sync steps. episodes.csv: policy_loss the mean Huber TD loss (0 before the
/// replay's warm-up), value_loss, kl and rollback not applicable (0, false).
///
/// Checkpoints hold the target network, Adam and, instead of the replay's observations (two
/// observations of ~600 floats per transition: ~96 MB for a full default replay), the map and the
/// actions of every episode with a transition still in the replay. The environment is
/// deterministic, so resume() replays those actions to rebuild the ring exactly, and checks it
/// against the fingerprint saved with it.
class Dqn final : public Algorithm {
 public:
  Dqn(const DqnSettings& s, AlgorithmContext ctx)
      : s_(s),
        ctx_(std::move(ctx)),
        target_(std::make_shared<PolicyModel>(ctx_.model->config)),
        step_(ctx_.model->net, PolicyStep::Adam, s.policy_lr, 0.0, s.max_grad_norm),
        replay_(std::make_unique<ReplayBuffer>(s.replay_capacity, observationFloats(), actionCount())) {
    syncTarget();
  }

  double discount() const override { return s_.discount; }

  ActionRule actionRule(int episodes_done) const override {
    const double f = std::min(1.0, static_cast<double>(episodes_done) / s_.epsilon_decay_episodes);
    return epsilonGreedyRule(s_.epsilon_start + f * (s_.epsilon_end - s_.epsilon_start));
  }

  UpdateStats update(std::vector<EpisodeData>& episodes) override {
    std::int64_t fresh = 0;
    for (const EpisodeData& d : episodes) {
      log_.push_back({d.map_index, replay_->pushed(), d.actions});
      store(d, 0);
      fresh += d.steps;
    }
    forgetOverwritten();
    UpdateStats st;
    if (replay_->size() < s_.warmup) return st;
    const std::int64_t steps = std::max<std::int64_t>(1, fresh / s_.steps_per_update);
    double loss_sum = 0.0;
    for (std::int64_t step = 0; step < steps; ++step) loss_sum += gradientStep();
    st.policy_loss = loss_sum / static_cast<double>(steps);
    return st;
  }

  void save(torch::serialize::OutputArchive& archive) const override {
    step_.save(archive);
    torch::serialize::OutputArchive target;
    target_->net->save(target);
    archive.write(kTargetKey, target);
    nlohmann::json episodes = nlohmann::json::array();
    for (const LoggedEpisode& e : log_) {
      episodes.push_back({{"map", e.map_index}, {"first", e.first_transition}, {"actions", e.actions}});
    }
    const nlohmann::json state = {{"gradient_steps", gradient_steps_},
                                  {"replay",
                                   {{"pushed", replay_->pushed()},
                                    {"size", replay_->size()},
                                    {"fingerprint", replay_->fingerprint()},
                                    {"episodes", episodes}}}};
    archive.write(kStateKey, c10::IValue(state.dump()));
  }

  void load(torch::serialize::InputArchive& archive) override {
    c10::IValue state_text;
    if (!archive.try_read(kStateKey, state_text) || !state_text.isString()) {
      throw std::runtime_error(
          "this dqn checkpoint was written before DQN runs could be resumed: its replay buffer and target network "
          "are not in it (the policy in it still loads for eval and plan; train again with more --episodes)");
    }
    step_.load(archive);
    torch::serialize::InputArchive target;
    archive.read(kTargetKey, target);
    target_->net->load(target);
    const nlohmann::json state = nlohmann::json::parse(state_text.toStringRef());
    gradient_steps_ = state.at("gradient_steps").get<std::uint64_t>();
    const nlohmann::json& r = state.at("replay");
    const auto pushed = r.at("pushed").get<std::uint64_t>();
    const int size = r.at("size").get<int>();
    const std::uint64_t first_kept = pushed - static_cast<std::uint64_t>(size);
    replay_->continueAfter(first_kept);
    log_.clear();
    for (const auto& e : r.at("episodes")) {
      LoggedEpisode logged{e.at("map").get<std::uint64_t>(), e.at("first").get<std::uint64_t>(),
                           e.at("actions").get<std::vector<std::int64_t>>()};
      EpisodeData d = ctx_.reenact(logged.map_index, logged.actions);
      const int skip =
          logged.first_transition < first_kept ? static_cast<int>(first_kept - logged.first_transition) : 0;
      store(d, skip);
      log_.push_back(std::move(logged));
    }
    if (replay_->pushed() != pushed || replay_->size() != size ||
        replay_->fingerprint() != r.at("fingerprint").get<std::uint64_t>()) {
      throw std::runtime_error(
          "the dqn replay buffer rebuilt from the checkpoint's episodes differs from the one saved (was the "
          "environment changed since it was written?)");
    }
  }

  std::shared_ptr<PolicyModel> target() const { return target_; }
  std::uint64_t gradientSteps() const { return gradient_steps_; }
  void appendParameterBytes(std::vector<TensorBytes>& out) const override {
    appendModuleBytes("target/", *target_->net, out);
  }

 private:
  struct LoggedEpisode {
    std::uint64_t map_index;
    std::uint64_t first_transition;  ///< number of the replay push of its first step
    std::vector<std::int64_t> actions;
  };

  int observationFloats() const { return ctx_.model->window->nodeCount() * (kNodeFeatures + 1) + kGlobalFeatures; }
  int actionCount() const { return ctx_.model->window->actionCount(); }

  void syncTarget() {
    torch::NoGradGuard no_grad;
    const auto from = ctx_.model->net->parameters();
    auto to = target_->net->parameters();
    for (std::size_t k = 0; k < from.size(); ++k) to[k].copy_(from[k]);
  }

  // Transitions `skip` … steps − 1 of a recorded episode into the replay.
  void store(const EpisodeData& d, int skip) {
    const int n = ctx_.model->window->nodeCount();
    const int a = actionCount();
    std::vector<float> obs(static_cast<std::size_t>(observationFloats()));
    std::vector<float> next(obs.size());
    auto pack = [&](int k, std::vector<float>& out) {
      auto it = std::copy_n(d.nodes.begin() + static_cast<std::ptrdiff_t>(k) * n * kNodeFeatures, n * kNodeFeatures,
                            out.begin());
      it = std::copy_n(d.valid.begin() + static_cast<std::ptrdiff_t>(k) * n, n, it);
      std::copy_n(d.global.begin() + static_cast<std::ptrdiff_t>(k) * kGlobalFeatures, kGlobalFeatures, it);
    };
    for (int k = skip; k < d.steps; ++k) {
      pack(k, obs);
      pack(k + 1, next);
      replay_->push(obs.data(), d.mask.data() + static_cast<std::ptrdiff_t>(k) * a,
                    static_cast<int>(d.actions[static_cast<std::size_t>(k)]), d.rewards[static_cast<std::size_t>(k)],
                    next.data(), d.mask.data() + static_cast<std::ptrdiff_t>(k + 1) * a,
                    k == d.steps - 1 && d.terminal);
    }
  }

  // Drops logged episodes whose transitions have all been overwritten.
  void forgetOverwritten() {
    const std::uint64_t first_kept = replay_->pushed() - static_cast<std::uint64_t>(replay_->size());
    while (!log_.empty() && log_.front().first_transition + log_.front().actions.size() <= first_kept) {
      log_.pop_front();
    }
  }

  // One Adam step on a minibatch drawn from the replay; returns its Huber loss.
  double gradientStep() {
    const WindowSpec& w = *ctx_.model->window;
    const int n = w.nodeCount();
    const int a = w.actionCount();
    const int width = replay_->observationFloats();
    const std::int64_t bs = s_.batch;
    std::vector<float> s_obs(static_cast<std::size_t>(bs * width)), n_obs(s_obs.size());
    std::vector<std::uint8_t> s_mask(static_cast<std::size_t>(bs * a)), n_mask(s_mask.size());
    std::vector<std::int64_t> actions(static_cast<std::size_t>(bs));
    std::vector<float> rewards(static_cast<std::size_t>(bs)), not_done(static_cast<std::size_t>(bs));
    const std::vector<int> slots = replay_->sample(static_cast<int>(bs), *ctx_.rng);
    for (std::int64_t i = 0; i < bs; ++i) {
      const int slot = slots[static_cast<std::size_t>(i)];
      const auto iu = static_cast<std::size_t>(i);
      std::copy_n(replay_->observation(slot), width, s_obs.begin() + static_cast<std::ptrdiff_t>(iu) * width);
      std::copy_n(replay_->nextObservation(slot), width, n_obs.begin() + static_cast<std::ptrdiff_t>(iu) * width);
      std::copy_n(replay_->mask(slot), a, s_mask.begin() + static_cast<std::ptrdiff_t>(iu) * a);
      std::copy_n(replay_->nextMask(slot), a, n_mask.begin() + static_cast<std::ptrdiff_t>(iu) * a);
      actions[iu] = replay_->action(slot);
      rewards[iu] = replay_->reward(slot);
      not_done[iu] = replay_->done(slot) ? 0.0F : 1.0F;
    }
    auto split = [&](std::vector<float>& o, std::vector<std::uint8_t>& m) {
      const torch::Tensor all = torch::from_blob(o.data(), {bs, width}, torch::kFloat32).clone();
      return NetInputs{all.slice(1, 0, n * kNodeFeatures).reshape({bs, n, kNodeFeatures}),
                       all.slice(1, n * kNodeFeatures, n * (kNodeFeatures + 1)),
                       all.slice(1, n * (kNodeFeatures + 1), width),
                       torch::from_blob(m.data(), {bs, a}, torch::kUInt8).to(torch::kBool)};
    };
    const NetInputs s = split(s_obs, s_mask);
    const NetInputs nx = split(n_obs, n_mask);
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      const torch::Tensor q_next_target = target_->net->forward(nx.nodes, nx.valid, nx.global, nx.mask);
      const torch::Tensor best = s_.double_dqn
                                     ? ctx_.model->net->forward(nx.nodes, nx.valid, nx.global, nx.mask).argmax(1, true)
                                     : q_next_target.argmax(1, true);
      // A state with every move masked has no successor value (its outputs are all −1e9).
      const torch::Tensor has_move = nx.mask.any(1).to(torch::kFloat32);
      const torch::Tensor next_q = q_next_target.gather(1, best).squeeze(1) * has_move;
      y = torch::from_blob(rewards.data(), {bs}, torch::kFloat32).clone() +
          s_.discount * torch::from_blob(not_done.data(), {bs}, torch::kFloat32).clone() * next_q;
    }
    const torch::Tensor act = torch::from_blob(actions.data(), {bs, 1}, torch::kInt64).clone();
    const torch::Tensor q = ctx_.model->net->forward(s.nodes, s.valid, s.global, s.mask).gather(1, act).squeeze(1);
    const torch::Tensor loss = torch::huber_loss(q, y, at::Reduction::Mean, 1.0);
    step_.step(loss);
    ++gradient_steps_;
    if (gradient_steps_ % static_cast<std::uint64_t>(s_.target_sync) == 0) syncTarget();
    return loss.item<double>();
  }

  DqnSettings s_;
  AlgorithmContext ctx_;
  std::shared_ptr<PolicyModel> target_;
  PolicyOptimizer step_;
  std::unique_ptr<ReplayBuffer> replay_;
  std::deque<LoggedEpisode> log_;
  std::uint64_t gradient_steps_ = 0;
};

}  // namespace

std::unique_ptr<Algorithm> makeDqn(const DqnSettings& settings, const AlgorithmContext& context) {
  return std::make_unique<Dqn>(settings, context);
}

std::shared_ptr<PolicyModel> dqnTarget(const Algorithm& algorithm) {
  const auto* d = dynamic_cast<const Dqn*>(&algorithm);
  return d ? d->target() : nullptr;
}

std::uint64_t dqnGradientSteps(const Algorithm& algorithm) {
  const auto* d = dynamic_cast<const Dqn*>(&algorithm);
  return d ? d->gradientSteps() : 0;
}

}  // namespace gmaponet::rl
