#include "rl/algorithms/actor_critic.hpp"

#include "rl/advantages.hpp"
#include "rl/policy_model.hpp"

namespace gmaponet::rl {

ActorCritic::ActorCritic(AlgorithmContext ctx, PolicyStep policy_step, double policy_lr, double value_lr,
                         double norm_constant)
    : ctx_(std::move(ctx)),
      value_(ctx_.model->config.network, *ctx_.model->window, value_lr),
      step_(ctx_.model->net, policy_step, policy_lr, norm_constant) {}

UpdateStats ActorCritic::clippedUpdateThenFit(const Batch& batch, const BatchAdvantages& advantages,
                                              const ClippedUpdateSettings& update, int value_epochs, int minibatch) {
  UpdateStats st = clippedRatioUpdate(ctx_.model->net, step_, batch, advantages.advantages, update, *ctx_.rng);
  st.value_loss = value_.fit(batch, advantages.targets, value_epochs, minibatch, *ctx_.rng);
  return st;
}

void ActorCritic::save(torch::serialize::OutputArchive& archive) const {
  value_.save(archive);
  step_.save(archive);
}

void ActorCritic::load(torch::serialize::InputArchive& archive) {
  value_.load(archive);
  step_.load(archive);
}

void ActorCritic::appendParameterBytes(std::vector<TensorBytes>& out) const {
  appendModuleBytes("value/", value_.module(), out);
}

}  // namespace gmaponet::rl
