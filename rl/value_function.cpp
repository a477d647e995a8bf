#include "rl/value_function.hpp"

#include <torch/utils.h>

#include "rl/adam_state.hpp"
#include "rl/policy_model.hpp"

namespace gmaponet::rl {

ValueFunction::ValueFunction(const NetworkSettings& network, const WindowSpec& window, double lr)
    : net_(network, window),
      adam_(std::make_unique<torch::optim::Adam>(net_->parameters(), torch::optim::AdamOptions(lr))) {}

torch::Tensor ValueFunction::values(const Batch& b) {
  torch::NoGradGuard no_grad;
  return net_->forward(b.nodes, b.valid, b.global).contiguous();
}

double ValueFunction::fit(const Batch& b, const torch::Tensor& targets, int epochs, int minibatch,
                          std::mt19937_64& rng) {
  double loss_sum = 0.0;
  int loss_count = 0;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    const std::vector<std::int64_t> order = shuffledIndices(b.transitions, rng);
    for (std::int64_t start = 0; start < b.transitions; start += minibatch) {
      const std::int64_t len = std::min<std::int64_t>(minibatch, b.transitions - start);
      const torch::Tensor t_idx = indexTensor(order, start, len);
      const torch::Tensor o_idx = b.obs_of.index_select(0, t_idx);
      const torch::Tensor pred = net_->forward(b.nodes.index_select(0, o_idx), b.valid.index_select(0, o_idx),
                                               b.global.index_select(0, o_idx));
      const torch::Tensor loss = (pred - targets.index_select(0, t_idx)).pow(2).mean();  // eq 14
      adam_->zero_grad();
      loss.backward();
      adam_->step();  // eq 15
      loss_sum += loss.item<double>();
      ++loss_count;
    }
  }
  return loss_count ? loss_sum / loss_count : 0.0;
}

void ValueFunction::save(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive value;
  net_->save(value);
  archive.write(kValueKey, value);
  torch::serialize::OutputArchive optim;
  saveAdamState(*adam_, optim);
  archive.write(kValueOptimKey, optim);
}

void ValueFunction::load(torch::serialize::InputArchive& archive) {
  torch::serialize::InputArchive value;
  archive.read(kValueKey, value);
  net_->load(value);
  torch::serialize::InputArchive optim;
  archive.read(kValueOptimKey, optim);
  loadAdamState(*adam_, optim);
}

}  // namespace gmaponet::rl
