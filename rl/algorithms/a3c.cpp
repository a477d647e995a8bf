#include "rl/algorithms/a3c.hpp"

#include <torch/utils.h>

#include "rl/advantages.hpp"
#include "rl/algorithms/actor_critic.hpp"
#include "rl/policy_model.hpp"

namespace gmaponet::rl {

void A3cSettings::validate() const {
  const char* o = "a3c";
  require(discount > 0.0 && discount <= 1.0, o, "discount", "must lie in (0, 1]");
  require(policy_lr > 0.0 && policy_lr < 10.0, o, "policy_lr", "must lie in (0, 10)");
  require(norm_constant > 0.0, o, "norm_constant", "must be > 0");
  require(value_lr > 0.0 && value_lr < 10.0, o, "value_lr", "must lie in (0, 10)");
  require(entropy_coef >= 0.0, o, "entropy_coef", "must be >= 0");
  require(n_steps >= 1, o, "n_steps", "must be >= 1");
  require(minibatch >= 1, o, "minibatch", "must be >= 1");
}

namespace {

/// n-step returns bootstrapped from the value net (at the step limit too; not after the goal or a
/// collision), advantage R − V(s), one pass of shuffled minibatches. episodes.csv: policy_loss the
/// mean actor loss, value_loss the value net's MSE, kl KL(π_old ‖ π_new) after the update,
/// rollback never.
class A3c final : public ActorCritic {
 public:
  A3c(const A3cSettings& s, AlgorithmContext ctx)
      : ActorCritic(std::move(ctx), s.policy_step, s.policy_lr, s.value_lr, s.norm_constant), s_(s) {}

  double discount() const override { return s_.discount; }

  UpdateStats update(std::vector<EpisodeData>& episodes) override {
    PolicyNet& net = ctx_.model->net;
    const Batch b = makeBatch(episodes, *ctx_.model->window);
    const torch::Tensor values = value_.values(b);
    const float* v = values.data_ptr<float>();
    std::vector<float> adv(static_cast<std::size_t>(b.transitions));
    std::vector<float> ret(adv.size());
    for (std::size_t e = 0; e < episodes.size(); ++e) {
      const Trajectory t = trajectoryOf(episodes, b, v, e);
      const std::vector<double> r = nStepReturns(t, s_.discount, s_.n_steps);
      const auto base = static_cast<std::size_t>(b.step_base[e]);
      for (std::size_t k = 0; k < r.size(); ++k) {
        ret[base + k] = static_cast<float>(r[k]);
        adv[base + k] = static_cast<float>(r[k] - t.values[k]);
      }
    }
    const torch::Tensor advantages = floatTensor(adv);
    const torch::Tensor returns = floatTensor(ret);
    UpdateStats st;
    double loss_sum = 0.0;
    int loss_count = 0;
    const std::int64_t mbs = s_.minibatch;
    const std::vector<std::int64_t> order = shuffledIndices(b.transitions, *ctx_.rng);
    for (std::int64_t start = 0; start < b.transitions; start += mbs) {
      const std::int64_t len = std::min<std::int64_t>(mbs, b.transitions - start);
      const torch::Tensor t_idx = indexTensor(order, start, len);
      const NetInputs in = b.inputsOf(t_idx);
      const torch::Tensor logp_all = torch::log_softmax(net->forward(in.nodes, in.valid, in.global, in.mask), -1);
      const torch::Tensor logp = logp_all.gather(1, b.actions.index_select(0, t_idx).unsqueeze(1)).squeeze(1);
      torch::Tensor loss = -(logp * advantages.index_select(0, t_idx)).mean();
      if (s_.entropy_coef > 0.0) loss = loss + s_.entropy_coef * (torch::exp(logp_all) * logp_all).sum(-1).mean();
      step_.step(loss);
      loss_sum += loss.item<double>();
      ++loss_count;
    }
    st.policy_loss = loss_count ? loss_sum / loss_count : 0.0;
    {
      torch::NoGradGuard no_grad;
      const NetInputs all = b.allTransitions();
      st.kl = meanKl(b.old_logp_all, torch::log_softmax(net->forward(all.nodes, all.valid, all.global, all.mask), -1))
                  .item<double>();
    }
    st.value_loss = value_.fit(b, returns, 1, static_cast<int>(mbs), *ctx_.rng);
    return st;
  }

 private:
  A3cSettings s_;
};

}  // namespace

std::unique_ptr<Algorithm> makeA3c(const A3cSettings& settings, const AlgorithmContext& context) {
  return std::make_unique<A3c>(settings, context);
}

}  // namespace gmaponet::rl
