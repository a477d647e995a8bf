#include "rl/policy_step.hpp"

#include <cmath>
#include <stdexcept>

// clip_grad.h uses torch::Tensor without including its declaration.
#include <torch/types.h>

#include <torch/nn/utils/clip_grad.h>
#include <torch/utils.h>

#include "rl/adam_state.hpp"
#include "rl/policy_model.hpp"

namespace gmaponet::rl {

std::string toString(PolicyStep s) {
  return s == PolicyStep::Normalized ? "normalized" : "adam";
}

PolicyStep parsePolicyStep(const std::string& text) {
  if (text == "normalized") return PolicyStep::Normalized;
  if (text == "adam") return PolicyStep::Adam;
  throw std::invalid_argument("policy step must be normalized or adam, got '" + text + "'");
}

PolicyOptimizer::PolicyOptimizer(PolicyNet net, PolicyStep kind, double lr, double norm_constant, double max_grad_norm)
    : net_(std::move(net)), kind_(kind), lr_(lr), norm_constant_(norm_constant), max_grad_norm_(max_grad_norm) {
  if (kind_ == PolicyStep::Adam) {
    adam_ = std::make_unique<torch::optim::Adam>(net_->parameters(), torch::optim::AdamOptions(lr_));
  }
}

void PolicyOptimizer::step(const torch::Tensor& loss) {
  if (adam_) {
    adam_->zero_grad();
    loss.backward();
    if (max_grad_norm_ > 0.0) torch::nn::utils::clip_grad_norm_(net_->parameters(), max_grad_norm_);
    adam_->step();
    return;
  }
  net_->zero_grad();
  loss.backward();
  torch::NoGradGuard no_grad;
  double norm2 = 0.0;
  for (const auto& p : net_->parameters()) {
    if (p.grad().defined()) norm2 += p.grad().pow(2).sum().item<double>();
  }
  // Gradient ascent on J = −loss with a step of length lr (eq 11).
  const double scale = lr_ / std::sqrt(norm2 + norm_constant_);
  for (auto& p : net_->parameters()) {
    if (p.grad().defined()) p.sub_(p.grad() * scale);
  }
}

void PolicyOptimizer::save(torch::serialize::OutputArchive& archive) const {
  if (!adam_) return;
  torch::serialize::OutputArchive o;
  saveAdamState(*adam_, o);
  archive.write(kPolicyOptimKey, o);
}

void PolicyOptimizer::load(torch::serialize::InputArchive& archive) {
  if (!adam_) return;
  torch::serialize::InputArchive o;
  archive.read(kPolicyOptimKey, o);
  loadAdamState(*adam_, o);
}

}  // namespace gmaponet::rl
