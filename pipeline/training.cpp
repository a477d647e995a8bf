#include "pipeline/training.hpp"

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "core/stop_request.hpp"
#include "rl/metrics.hpp"

namespace gmaponet::pipeline {

void TrainRunSettings::validate() const {
  if (checkpoint_every < 1) throw std::invalid_argument("checkpoint_every must be >= 1");
  if (!(checkpoint_seconds >= 0.0)) throw std::invalid_argument("checkpoint_seconds must be >= 0");
  if (eval_episodes < 1) throw std::invalid_argument("eval_episodes must be >= 1");
}

nlohmann::json TrainRunSettings::toJson() const {
  return {{"checkpoint_every", checkpoint_every},
          {"checkpoint_seconds", checkpoint_seconds},
          {"eval_episodes", eval_episodes}};
}

TrainRunSettings TrainRunSettings::fromJson(const nlohmann::json& j) {
  TrainRunSettings s;
  if (j.is_null()) return s;
  try {
    if (j.contains("checkpoint_every")) s.checkpoint_every = j.at("checkpoint_every").get<int>();
    if (j.contains("checkpoint_seconds")) s.checkpoint_seconds = j.at("checkpoint_seconds").get<double>();
    if (j.contains("eval_episodes")) s.eval_episodes = j.at("eval_episodes").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("run options: ") + e.what());
  }
  s.validate();
  return s;
}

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

namespace {

struct Timing {
  double wall_s = 0.0;
  int runs = 0;
};

// The wall time of the earlier runs whose checkpoint `trainer` resumed (timing.json of `dir`).
Timing earlierTiming(const rl::Trainer& trainer, const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kTimingFile;
  if (trainer.episodes() == 0 || !std::filesystem::is_regular_file(file)) return {};
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    return {j.at("wall_s").get<double>(), j.at("runs").get<int>()};
  } catch (const nlohmann::json::exception&) {
    throw core::InputError(file.string(), "wall_s", "not a timing record written by gmaponet train");
  }
}

}  // namespace

nlohmann::json trainToFolder(rl::Trainer& trainer, int total_episodes, const std::filesystem::path& dir,
                             const TrainRunSettings& settings, const std::function<void()>& after_update) {
  settings.validate();
  const int already = trainer.episodes();
  const Timing earlier = earlierTiming(trainer, dir);
  trainer.setRunOptions(settings.toJson());
  const auto wallSeconds = [&] { return earlier.wall_s + trainer.wallSeconds(); };
  const std::string config = trainer.policy().config().toJson().dump(1) + "\n";
  // One checkpoint: every file of the folder replaced at once; an older summary.json goes with it.
  const auto commit = [&](const nlohmann::json* summary) {
    core::OutputSet out(dir);
    out.add(rl::kPolicyFile, trainer.checkpointBytes());
    out.add(kEpisodesFile, rl::episodesCsv(trainer.records()));
    out.add(kConfigFile, config);
    out.add(kTimingFile, nlohmann::json{{"wall_s", wallSeconds()}, {"runs", earlier.runs + 1}}.dump() + "\n");
    if (summary) out.add(kSummaryFile, summary->dump(1) + "\n");
    out.commitReplacing({kSummaryFile});
  };
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_checkpoint = Clock::now();
  int updates = 0;
  trainer.train(
      total_episodes,
      [&](const std::vector<rl::EpisodeRecord>&) {
        ++updates;
        const double since_s = std::chrono::duration<double>(Clock::now() - last_checkpoint).count();
        const bool by_time = settings.checkpoint_seconds > 0.0 && since_s >= settings.checkpoint_seconds;
        if (updates % settings.checkpoint_every == 0 || by_time) {
          commit(nullptr);
          last_checkpoint = Clock::now();
        }
        if (after_update) after_update();
      },
      [] { return core::stopRequested(); });

  const auto& records = trainer.records();
  const bool stopped = trainer.episodes() < total_episodes;
  nlohmann::json summary = stopped ? nlohmann::json::object() : greedySummary(trainer, settings.eval_episodes);
  const auto nce = rl::convergenceEpisode(records);
  summary["nce"] = nce ? nlohmann::json(*nce) : nlohmann::json("NE");
  summary["ar"] = rl::averageReturn(records);
  summary["episodes"] = trainer.episodes();
  summary["env_steps"] = trainer.envSteps();
  summary["wall_s"] = wallSeconds();
  summary["env_steps_per_s"] = wallSeconds() > 0 ? trainer.envSteps() / wallSeconds() : 0.0;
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
  summary["run_options"] = settings.toJson();
  if (stopped) {
    summary["incomplete"] = {
        {"stopped_by", core::stopSignalName()}, {"episodes_done", trainer.episodes()}, {"episodes", total_episodes}};
    commit(nullptr);
  } else {
    commit(&summary);
  }
  return summary;
}

}  // namespace gmaponet::pipeline
