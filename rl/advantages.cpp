#include "rl/advantages.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gmaponet::rl {

namespace {

void check(const Trajectory& e) {
  if (e.steps < 1 || e.rewards == nullptr || e.values == nullptr) {
    throw std::invalid_argument("trajectory: needs >= 1 step, its rewards and its values");
  }
}

// V(s_{t+1}) as the targets see it: 0 after the last step of a terminal episode.
double nextValue(const Trajectory& e, int t) {
  const bool last = t == e.steps - 1;
  const double not_done = last && e.terminal ? 0.0 : 1.0;
  return not_done * e.values[t + 1];
}

}  // namespace

std::vector<double> gaeAdvantages(const Trajectory& e, double discount, double lambda) {
  check(e);
  std::vector<double> adv(static_cast<std::size_t>(e.steps));
  double next_adv = 0.0;
  for (int t = e.steps - 1; t >= 0; --t) {
    const bool last = t == e.steps - 1;
    const double delta = e.rewards[t] + discount * nextValue(e, t) - e.values[t];  // eq 5
    const double a = delta + discount * lambda * (last ? 0.0 : next_adv);          // eq 6
    adv[static_cast<std::size_t>(t)] = a;
    next_adv = a;
  }
  return adv;
}

std::vector<double> tdTargets(const Trajectory& e, double discount) {
  check(e);
  std::vector<double> y(static_cast<std::size_t>(e.steps));
  for (int t = 0; t < e.steps; ++t) y[static_cast<std::size_t>(t)] = e.rewards[t] + discount * nextValue(e, t);
  return y;
}

std::vector<double> lambdaReturns(const Trajectory& e, const std::vector<double>& advantages) {
  check(e);
  if (advantages.size() != static_cast<std::size_t>(e.steps)) {
    throw std::invalid_argument("lambdaReturns: one advantage per step expected");
  }
  std::vector<double> g(advantages.size());
  for (std::size_t t = 0; t < g.size(); ++t) g[t] = advantages[t] + e.values[t];
  return g;
}

std::vector<double> nStepReturns(const Trajectory& e, double discount, int n) {
  check(e);
  if (n < 1) throw std::invalid_argument("nStepReturns: n must be >= 1");
  std::vector<double> ret(static_cast<std::size_t>(e.steps));
  for (int t = 0; t < e.steps; ++t) {
    const int end = std::min(t + n, e.steps);
    double r = end == e.steps && e.terminal ? 0.0 : e.values[end];
    for (int j = end - 1; j >= t; --j) r = e.rewards[j] + discount * r;
    ret[static_cast<std::size_t>(t)] = r;
  }
  return ret;
}

torch::Tensor normalizedAdvantages(const torch::Tensor& advantages, double norm_constant) {
  const double sd = advantages.numel() > 1 ? advantages.std().item<double>() : 0.0;
  return (advantages - advantages.mean()) / (sd + norm_constant);  // eq 7
}

std::vector<double> groupNormalizedReturns(const std::vector<double>& returns, int group_size, double norm_constant) {
  if (group_size < 1) throw std::invalid_argument("groupNormalizedReturns: group_size must be >= 1");
  std::vector<double> adv(returns.size());
  const auto g = static_cast<std::size_t>(group_size);
  for (std::size_t first = 0; first < returns.size(); first += g) {
    const std::size_t last = std::min(returns.size(), first + g);
    double mean = 0.0;
    for (std::size_t e = first; e < last; ++e) mean += returns[e];
    mean /= static_cast<double>(last - first);
    double var = 0.0;
    for (std::size_t e = first; e < last; ++e) var += (returns[e] - mean) * (returns[e] - mean);
    const double sd = last - first > 1 ? std::sqrt(var / static_cast<double>(last - first - 1)) : 0.0;
    for (std::size_t e = first; e < last; ++e) adv[e] = (returns[e] - mean) / (sd + norm_constant);
  }
  return adv;
}

Trajectory trajectoryOf(const std::vector<EpisodeData>& episodes, const Batch& batch, const float* values,
                        std::size_t e) {
  const EpisodeData& d = episodes[e];
  return {d.rewards.data(), values + batch.obs_base[e], d.steps, d.terminal};
}

BatchAdvantages gaeOverBatch(const std::vector<EpisodeData>& episodes, const Batch& batch, const torch::Tensor& values,
                             double discount, double lambda, double norm_constant, ValueTargets targets) {
  const float* v = values.data_ptr<float>();
  std::vector<float> adv(static_cast<std::size_t>(batch.transitions));
  std::vector<float> target(adv.size());
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const Trajectory t = trajectoryOf(episodes, batch, v, e);
    const std::vector<double> a = gaeAdvantages(t, discount, lambda);
    const std::vector<double> y = targets == ValueTargets::TdZero ? tdTargets(t, discount) : lambdaReturns(t, a);
    const auto base = static_cast<std::size_t>(batch.step_base[e]);
    for (std::size_t k = 0; k < a.size(); ++k) {
      adv[base + k] = static_cast<float>(a[k]);
      target[base + k] = static_cast<float>(y[k]);
    }
  }
  return {normalizedAdvantages(floatTensor(adv), norm_constant), floatTensor(target)};
}

}  // namespace gmaponet::rl
