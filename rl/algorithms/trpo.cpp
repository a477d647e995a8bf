#include "rl/algorithms/trpo.hpp"

#include <cmath>

#include <torch/autograd.h>
#include <torch/utils.h>

#include "rl/advantages.hpp"
#include "rl/algorithms/algorithm.hpp"
#include "rl/policy_model.hpp"
#include "rl/value_function.hpp"

namespace gmaponet::rl {

void TrpoSettings::validate() const {
  const char* o = "trpo";
  require(discount > 0.0 && discount <= 1.0, o, "discount", "must lie in (0, 1]");
  require(gae_lambda >= 0.0 && gae_lambda <= 1.0, o, "gae_lambda", "must lie in [0, 1]");
  require(norm_constant > 0.0, o, "norm_constant", "must be > 0");
  require(value_lr > 0.0 && value_lr < 10.0, o, "value_lr", "must lie in (0, 10)");
  require(value_epochs >= 1, o, "value_epochs", "must be >= 1");
  require(minibatch >= 1, o, "minibatch", "must be >= 1");
  require(max_kl > 0.0 && max_kl < 1.0, o, "max_kl", "must lie in (0, 1)");
  require(cg_iterations >= 1, o, "cg_iterations", "must be >= 1");
  require(damping >= 0.0, o, "damping", "must be >= 0");
  require(backtracks >= 1, o, "backtracks", "must be >= 1");
  require(backtrack_ratio > 0.0 && backtrack_ratio < 1.0, o, "backtrack_ratio", "must lie in (0, 1)");
}

namespace {

torch::Tensor flat(const std::vector<torch::Tensor>& tensors, const std::vector<torch::Tensor>& like) {
  std::vector<torch::Tensor> parts;
  for (std::size_t k = 0; k < tensors.size(); ++k) {
    parts.push_back(tensors[k].defined() ? tensors[k].reshape(-1) : torch::zeros({like[k].numel()}));
  }
  return torch::cat(parts);
}

void setFlat(std::vector<torch::Tensor>& params, const torch::Tensor& values) {
  torch::NoGradGuard no_grad;
  std::int64_t at = 0;
  for (auto& p : params) {
    p.copy_(values.slice(0, at, at + p.numel()).view_as(p));
    at += p.numel();
  }
}

/// Schulman et al. 2015, Appendix C. episodes.csv: policy_loss −surrogate after the step,
/// value_loss the value net's MSE, kl the accepted step's KL, rollback = the line search found no
/// acceptable step and the update was abandoned.
class Trpo final : public Algorithm {
 public:
  Trpo(const TrpoSettings& s, AlgorithmContext ctx)
      : s_(s), ctx_(std::move(ctx)), value_(ctx_.model->config.network, *ctx_.model->window, s.value_lr) {}

  double discount() const override { return s_.discount; }

  UpdateStats update(std::vector<EpisodeData>& episodes) override {
    PolicyNet& net = ctx_.model->net;
    const Batch b = makeBatch(episodes, *ctx_.model->window);
    const BatchAdvantages ga = gaeOverBatch(episodes, b, value_.values(b), s_.discount, s_.gae_lambda, s_.norm_constant,
                                            ValueTargets::LambdaReturn);
    const NetInputs t = b.allTransitions();
    const auto logProbs = [&] { return torch::log_softmax(net->forward(t.nodes, t.valid, t.global, t.mask), -1); };
    const torch::Tensor act = b.actions.unsqueeze(1);
    std::vector<torch::Tensor> params = net->parameters();
    torch::Tensor old_all;
    {
      torch::NoGradGuard no_grad;
      old_all = logProbs();
    }
    const torch::Tensor old_logp = old_all.gather(1, act).squeeze(1);
    auto surrogateOf = [&](const torch::Tensor& logp_all) {
      return (torch::exp(logp_all.gather(1, act).squeeze(1) - old_logp) * ga.advantages).mean();
    };
    const torch::Tensor surrogate = surrogateOf(logProbs());
    const double surrogate_old = surrogate.item<double>();
    const torch::Tensor g = flat(torch::autograd::grad({surrogate}, params, {}, false, false, true), params);

    // Fisher-vector products: F v = ∇(∇KL · v) at θ_old, where ∇KL = 0 but its Jacobian is F.
    const torch::Tensor kl = meanKl(old_all, logProbs());
    const torch::Tensor kl_grad = flat(torch::autograd::grad({kl}, params, {}, true, true, true), params);
    auto fisher = [&](const torch::Tensor& v) {
      const torch::Tensor hv =
          flat(torch::autograd::grad({(kl_grad * v).sum()}, params, {}, true, false, true), params);
      return hv + s_.damping * v;
    };
    // Conjugate gradient on F x = g.
    torch::Tensor x = torch::zeros_like(g);
    torch::Tensor r = g.clone();
    torch::Tensor p = g.clone();
    double rr = r.dot(r).item<double>();
    for (int i = 0; i < s_.cg_iterations && rr > 1e-10; ++i) {
      const torch::Tensor fp = fisher(p);
      const double alpha = rr / std::max(p.dot(fp).item<double>(), 1e-12);
      x = x + alpha * p;
      r = r - alpha * fp;
      const double rr_new = r.dot(r).item<double>();
      p = r + (rr_new / rr) * p;
      rr = rr_new;
    }
    UpdateStats st;
    const double xfx = x.dot(fisher(x)).item<double>();
    const torch::Tensor theta_old = flat(params, params).detach().clone();
    bool accepted = false;
    if (xfx > 0.0 && std::isfinite(xfx)) {
      const torch::Tensor full_step = x * std::sqrt(2.0 * s_.max_kl / xfx);
      torch::NoGradGuard no_grad;
      double fraction = 1.0;
      for (int k = 0; k < s_.backtracks; ++k, fraction *= s_.backtrack_ratio) {
        setFlat(params, theta_old + fraction * full_step);
        const torch::Tensor logp_all = logProbs();
        const double kl_new = meanKl(old_all, logp_all).item<double>();
        const double surrogate_new = surrogateOf(logp_all).item<double>();
        if (std::isfinite(kl_new) && kl_new <= s_.max_kl && surrogate_new > surrogate_old) {
          accepted = true;
          st.kl = kl_new;
          st.policy_loss = -surrogate_new;
          break;
        }
      }
    }
    if (!accepted) {
      setFlat(params, theta_old);
      st.policy_loss = -surrogate_old;
      st.rollback = true;
    }
    st.value_loss = value_.fit(b, ga.targets, s_.value_epochs, s_.minibatch, *ctx_.rng);
    return st;
  }

  void save(torch::serialize::OutputArchive& archive) const override { value_.save(archive); }
  void load(torch::serialize::InputArchive& archive) override { value_.load(archive); }
  void appendParameterBytes(std::vector<TensorBytes>& out) const override {
    appendModuleBytes("value/", value_.module(), out);
  }

 private:
  TrpoSettings s_;
  AlgorithmContext ctx_;
  ValueFunction value_;
};

}  // namespace

std::unique_ptr<Algorithm> makeTrpo(const TrpoSettings& settings, const AlgorithmContext& context) {
  return std::make_unique<Trpo>(settings, context);
}

}  // namespace gmaponet::rl
