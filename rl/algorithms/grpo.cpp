#include "rl/algorithms/grpo.hpp"

#include "rl/advantages.hpp"
#include "rl/algorithms/actor_critic.hpp"
#include "rl/policy_model.hpp"

namespace gmaponet::rl {

void GrpoSettings::validate() const {
  const char* o = "grpo";
  validateClippedPolicy(o);
  require(discount > 0.0 && discount <= 1.0, o, "discount", "must lie in (0, 1]");
  require(gae_lambda >= 0.0 && gae_lambda <= 1.0, o, "gae_lambda", "must lie in [0, 1]");
  require(value_lr > 0.0 && value_lr < 10.0, o, "value_lr", "must lie in (0, 10)");
  require(kl_threshold >= 0.0, o, "kl_threshold", "must be >= 0");
  require(rollback > 0.0 && rollback <= 1.0, o, "rollback", "must lie in (0, 1]");
  require(value_epochs >= 1, o, "value_epochs", "must be >= 1");
}

namespace {

/// Algorithm 1. episodes.csv: policy_loss the mean clipped-surrogate loss (with the entropy
/// bonus), value_loss the value net's MSE, kl the last KL(π_old ‖ π_new) measured, rollback eq 12.
class Grpo final : public ActorCritic {
 public:
  Grpo(const GrpoSettings& s, AlgorithmContext ctx)
      : ActorCritic(std::move(ctx), s.policy_step, s.policy_lr, s.value_lr, s.norm_constant), s_(s) {}

  double discount() const override { return s_.discount; }

  UpdateStats update(std::vector<EpisodeData>& episodes) override {
    const Batch b = makeBatch(episodes, *ctx_.model->window);
    const BatchAdvantages g = gaeOverBatch(episodes, b, value_.values(b), s_.discount, s_.gae_lambda, s_.norm_constant,
                                           ValueTargets::TdZero);  // eqs 5–7, 13
    ClippedUpdateSettings u = clippedUpdateSettingsOf(s_);
    u.kl_threshold = s_.kl_threshold;
    u.rollback = s_.rollback;
    return clippedUpdateThenFit(b, g, u, s_.value_epochs, s_.minibatch);  // eqs 8–12, 14–15
  }

 private:
  GrpoSettings s_;
};

}  // namespace

std::unique_ptr<Algorithm> makeGrpo(const GrpoSettings& settings, const AlgorithmContext& context) {
  return std::make_unique<Grpo>(settings, context);
}

}  // namespace gmaponet::rl
