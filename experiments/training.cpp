#include "experiments/training.hpp"

#include <stdexcept>

#include "core/output_files.hpp"
#include "rl/metrics.hpp"

namespace gmaponet::experiments {

nlohmann::json greedySummary(const rl::Trainer& trainer, int episodes) {
  const rl::Policy policy = trainer.policy();
  const rl::EpisodeMaps& maps = trainer.maps();
  const int runs = maps.fixed() ? 1 : episodes;
  int clean = 0;
  int success = 0;
  nlohmann::json first;
  for (int k = 0; k < runs; ++k) {
    const rl::PolicyRollout r =
        policy.rollout(maps.map(trainer.settings().seed, rl::MapStream::Evaluation, static_cast<std::uint64_t>(k)));
    const bool ok = r.end == rl::StepEvent::Goal;
    success += ok ? 1 : 0;
    clean += rl::isCollision(r.end) ? 0 : 1;
    if (k == 0) first = {{"pptc", ok}, {"frv", r.episode_return}, {"greedy_end", rl::toString(r.end)}};
  }
  first["oasr"] = static_cast<double>(clean) / runs;
  first["greedy_episodes"] = runs;
  first["greedy_success_rate"] = static_cast<double>(success) / runs;
  return first;
}

nlohmann::json trainToFolder(rl::Trainer& trainer, int total_episodes, const std::filesystem::path& dir,
                             const TrainRunSettings& settings, const std::function<void()>& after_update) {
  if (settings.checkpoint_every < 1) throw std::invalid_argument("checkpoint_every must be >= 1");
  if (settings.eval_episodes < 1) throw std::invalid_argument("eval_episodes must be >= 1");
  const int already = trainer.episodes();
  const std::filesystem::path checkpoint = dir / rl::kPolicyFile;
  const auto writeCheckpoint = [&] {
    core::writeFileAtomic(dir / "episodes.csv", rl::episodesCsv(trainer.records()));
    trainer.save(checkpoint);
  };
  int updates = 0;
  trainer.train(total_episodes, [&](const std::vector<rl::EpisodeRecord>&) {
    ++updates;
    if (updates % settings.checkpoint_every == 0) writeCheckpoint();
    if (after_update) after_update();
  });
  writeCheckpoint();

  const auto& records = trainer.records();
  nlohmann::json summary = greedySummary(trainer, settings.eval_episodes);
  const auto nce = rl::convergenceEpisode(records);
  summary["nce"] = nce ? nlohmann::json(*nce) : nlohmann::json("NE");
  summary["ar"] = rl::averageReturn(records);
  summary["episodes"] = trainer.episodes();
  summary["env_steps"] = trainer.envSteps();
  summary["wall_s"] = trainer.wallSeconds();
  summary["env_steps_per_s"] = trainer.wallSeconds() > 0 ? trainer.envSteps() / trainer.wallSeconds() : 0.0;
  summary["rollout_s"] = trainer.rolloutSeconds();
  summary["update_s"] = trainer.updateSeconds();
  summary["train_success_last100"] = rl::recentSuccessRate(records, 100);
  summary["algo"] = trainer.settings().algorithmName();
  summary["method"] = rl::toString(trainer.settings().method);
  summary["encoder"] = rl::toString(trainer.settings().network.encoder);
  summary["grpo"] = trainer.settings().method == rl::Method::GroupGrpo ? "group" : "paper";
  summary["env"] = trainer.source().describe();
  summary["seed"] = trainer.settings().seed;
  summary["resumed_from_episode"] = already;
  core::writeFileAtomic(dir / "config.json", trainer.policy().config().toJson().dump(1) + "\n");
  core::writeFileAtomic(dir / "summary.json", summary.dump(1) + "\n");
  return summary;
}

}  // namespace gmaponet::experiments
