#include "rl/algorithms/group_grpo.hpp"

#include "rl/advantages.hpp"
#include "rl/algorithms/actor_critic.hpp"
#include "rl/policy_model.hpp"
#include "rl/policy_step.hpp"

namespace gmaponet::rl {

void GroupGrpoSettings::validate() const {
  const char* o = "group_grpo";
  validateClippedPolicy(o);
  require(kl_threshold >= 0.0, o, "kl_threshold", "must be >= 0");
  require(rollback > 0.0 && rollback <= 1.0, o, "rollback", "must lie in (0, 1]");
  require(group_size >= 2, o, "group_size", "must be >= 2");
  require(kl_coef >= 0.0, o, "kl_coef", "must be >= 0");
}

namespace {

/// episodes.csv: policy_loss the mean clipped-surrogate loss (with the k3 penalty and the entropy
/// bonus), value_loss 0 (no value network), kl the last KL(π_old ‖ π_new), rollback eq 12.
class GroupGrpo final : public Algorithm {
 public:
  GroupGrpo(const GroupGrpoSettings& s, AlgorithmContext ctx)
      : s_(s), ctx_(std::move(ctx)), step_(ctx_.model->net, s.policy_step, s.policy_lr, s.norm_constant) {}

  // Group returns are ranked undiscounted: with γ < 1 in the shaping a long loiter far from the
  // goal would collect (1 − γ)·|Φ| per step and outscore arriving.
  double discount() const override { return 1.0; }
  // Every rollout of a group starts on the map of the group's first episode.
  int mapSlot(int i) const override { return (i / s_.group_size) * s_.group_size; }

  UpdateStats update(std::vector<EpisodeData>& episodes) override {
    const Batch b = makeBatch(episodes, *ctx_.model->window);
    std::vector<double> returns;
    for (const EpisodeData& d : episodes) returns.push_back(d.episode_return);
    const std::vector<double> group_adv = groupNormalizedReturns(returns, s_.group_size, s_.norm_constant);
    std::vector<float> adv(static_cast<std::size_t>(b.transitions));
    for (std::size_t e = 0; e < episodes.size(); ++e) {
      for (int k = 0; k < episodes[e].steps; ++k) {
        adv[static_cast<std::size_t>(b.step_base[e] + k)] = static_cast<float>(group_adv[e]);
      }
    }
    ClippedUpdateSettings u = clippedUpdateSettingsOf(s_);
    u.kl_threshold = s_.kl_threshold;
    u.rollback = s_.rollback;
    u.k3_coef = s_.kl_coef;
    return clippedRatioUpdate(ctx_.model->net, step_, b, floatTensor(adv), u, *ctx_.rng);
  }

  void save(torch::serialize::OutputArchive& archive) const override { step_.save(archive); }
  void load(torch::serialize::InputArchive& archive) override { step_.load(archive); }

 private:
  GroupGrpoSettings s_;
  AlgorithmContext ctx_;
  PolicyOptimizer step_;
};

}  // namespace

std::unique_ptr<Algorithm> makeGroupGrpo(const GroupGrpoSettings& settings, const AlgorithmContext& context) {
  return std::make_unique<GroupGrpo>(settings, context);
}

}  // namespace gmaponet::rl
