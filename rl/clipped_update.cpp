#include "rl/clipped_update.hpp"

#include <vector>

#include <torch/utils.h>

namespace gmaponet::rl {

torch::Tensor meanKl(const torch::Tensor& old_all, const torch::Tensor& new_all) {
  return (torch::exp(old_all) * (old_all - new_all)).sum(-1).mean();
}

torch::Tensor k3Estimate(const torch::Tensor& log_ratio) {
  return torch::exp(-log_ratio) + log_ratio - 1.0;
}

UpdateStats clippedRatioUpdate(PolicyNet& net, PolicyOptimizer& optimizer, const Batch& b,
                               const torch::Tensor& advantages, const ClippedUpdateSettings& s, std::mt19937_64& rng) {
  UpdateStats st;
  std::vector<torch::Tensor> old_params;
  if (s.kl_threshold > 0.0) {
    torch::NoGradGuard no_grad;
    for (const auto& p : net->parameters()) old_params.push_back(p.detach().clone());
  }
  auto rollBack = [&] {
    torch::NoGradGuard no_grad;
    auto params = net->parameters();
    for (std::size_t k = 0; k < params.size(); ++k) params[k].sub_(s.rollback * (params[k] - old_params[k]));
    st.rollback = true;
  };
  double loss_sum = 0.0;
  int loss_count = 0;
  NetInputs last;
  torch::Tensor last_old_all;
  for (int epoch = 0; epoch < s.epochs && !st.rollback; ++epoch) {
    const std::vector<std::int64_t> order = shuffledIndices(b.transitions, rng);
    for (std::int64_t start = 0; start < b.transitions; start += s.minibatch) {
      const std::int64_t len = std::min<std::int64_t>(s.minibatch, b.transitions - start);
      const torch::Tensor t_idx = indexTensor(order, start, len);
      const NetInputs in = b.inputsOf(t_idx);
      const torch::Tensor act = b.actions.index_select(0, t_idx).unsqueeze(1);
      const torch::Tensor old_logp = b.old_logp.index_select(0, t_idx);
      const torch::Tensor old_all = b.old_logp_all.index_select(0, t_idx);
      const torch::Tensor adv = advantages.index_select(0, t_idx);

      const torch::Tensor logp_all = torch::log_softmax(net->forward(in.nodes, in.valid, in.global, in.mask), -1);
      if (loss_count > 0) {
        st.kl = meanKl(old_all, logp_all.detach()).item<double>();
        if (s.kl_threshold > 0.0 && st.kl > s.kl_threshold) {
          rollBack();
          break;
        }
      }
      const torch::Tensor logp = logp_all.gather(1, act).squeeze(1);
      const torch::Tensor log_ratio = logp - old_logp;
      const torch::Tensor ratio = torch::exp(log_ratio);  // eq 8
      const torch::Tensor surrogate =
          torch::min(ratio * adv, torch::clamp(ratio, 1.0 - s.clip, 1.0 + s.clip) * adv);  // eqs 8–9, clipped
      torch::Tensor objective = surrogate;
      if (s.k3_coef > 0.0) objective = objective - s.k3_coef * k3Estimate(log_ratio);
      torch::Tensor loss = -objective.mean();
      if (s.entropy_coef > 0.0) {
        const torch::Tensor entropy = -(torch::exp(logp_all) * logp_all).sum(-1).mean();
        loss = loss - s.entropy_coef * entropy;
      }
      optimizer.step(loss);
      loss_sum += loss.item<double>();
      ++loss_count;
      last = in;
      last_old_all = old_all;
    }
  }
  if (!st.rollback && loss_count > 0) {
    torch::NoGradGuard no_grad;
    st.kl = meanKl(last_old_all, torch::log_softmax(net->forward(last.nodes, last.valid, last.global, last.mask), -1))
                .item<double>();
    if (s.kl_threshold > 0.0 && st.kl > s.kl_threshold) rollBack();
  }
  st.policy_loss = loss_count ? loss_sum / loss_count : 0.0;
  return st;
}

}  // namespace gmaponet::rl
