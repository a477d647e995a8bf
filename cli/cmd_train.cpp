// `gmaponet train`: training of a G-MAPONet (or ablation, or baseline) policy with checkpoints and a summary.

#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/rl_env_options.hpp"
#include "cli/train_options.hpp"
#include "core/error.hpp"
#include "core/grid_moves.hpp"
#include "core/stop_request.hpp"
#include "pipeline/training.hpp"
#include "rl/trainer.hpp"

namespace gmaponet::cli {

namespace {

// The options that decide what a run learns (settings and episodes): a resumed run keeps the
// checkpoint's, so a command line giving one of them must agree with it.
constexpr const char* kRunShapingOptions[] = {"--env",
                                              "--size",
                                              "--density",
                                              "--moving",
                                              "--algo",
                                              "--method",
                                              "--encoder",
                                              "--seed",
                                              "--grpo",
                                              "--policy-step",
                                              "--lr",
                                              "--value-lr",
                                              "--discount",
                                              "--episodes-per-update",
                                              "--group-size",
                                              "--connectivity",
                                              "--window",
                                              "--window-z",
                                              "--observation",
                                              "--max-steps",
                                              "--no-hover",
                                              "--closed-loop",
                                              "--deviation",
                                              "--noncooperative",
                                              "--sensing-radius-cells",
                                              "--prediction"};

// The episode source with the set --env options applied onto `s` (the checkpoint's source).
rl::EpisodeSource applyEnvOptions(const RlEnvOptions& env, const Given& given, rl::EpisodeSource s) {
  if (given("--env")) {
    const rl::EpisodeSource fresh = env.resolve();  // checks --env (and the procedural options)
    s.kind = fresh.kind;
    s.builtin = fresh.builtin;
  }
  if (s.kind == rl::EpisodeSource::Kind::Procedural) {
    rl::EpisodeSource probe = s;
    probe.procedural = RlEnvOptions{"procedural", env.size, env.density, env.moving}.resolve().procedural;
    if (given("--size")) {
      s.procedural.nx = probe.procedural.nx;
      s.procedural.ny = probe.procedural.ny;
      s.procedural.nz = probe.procedural.nz;
    }
    if (given("--density")) s.procedural.density = env.density;
    if (given("--moving")) s.procedural.moving = env.moving;
  }
  if (given("--closed-loop")) s.closed_loop.enabled = env.closed_loop;
  if (given("--deviation")) s.closed_loop.deviation = env.deviation;
  if (given("--noncooperative")) s.closed_loop.noncooperative_share = env.noncooperative;
  if (given("--sensing-radius-cells")) s.closed_loop.sensing_radius_cells = env.sensing_radius_cells;
  if (given("--prediction")) {
    try {
      s.closed_loop.prediction = traffic::parsePredictionModel(env.prediction);
    } catch (const std::invalid_argument& e) {
      throw core::InputError("command line", "--prediction", e.what());
    }
  }
  if (!s.closed_loop.enabled) {
    // An open-loop source has no closed-loop parameters to set (its JSON leaves them out, so the
    // comparison with the checkpoint would not see them).
    for (const char* name : {"--deviation", "--noncooperative", "--sensing-radius-cells", "--prediction"}) {
      if (given(name)) throw core::InputError("command line", name, "needs --closed-loop");
    }
  }
  return s;
}

// A resumed run given options that shape the run: each must agree with the checkpoint, or the
// command is refused naming it (exit 2). The same command line as the first run's plus --resume
// passes.
void checkAgainstCheckpoint(const TrainOptions& o, const Given& given, const rl::Trainer& trainer) {
  std::vector<std::string> set;
  for (const char* name : kRunShapingOptions) {
    if (given(name)) set.emplace_back(name);
  }
  if (set.empty()) return;
  const auto record = [&](const Given& g) {
    return nlohmann::json{{"source", applyEnvOptions(o.env, g, trainer.source()).toJson()},
                          {"settings", rl::toJson(applyOptions(o, g, trainer.settings()))}};
  };
  const nlohmann::json saved = {{"source", trainer.source().toJson()}, {"settings", rl::toJson(trainer.settings())}};
  if (record(given) == saved) return;
  const auto conflict = [&](const std::string& names, const nlohmann::json& asked) {
    const nlohmann::json patch = nlohmann::json::diff(saved, asked);
    std::string what;
    if (!patch.empty()) {
      const std::string path = patch[0].at("path").get<std::string>();
      const nlohmann::json::json_pointer ptr(path);
      what = " (the checkpoint has " + path.substr(1) + " = " + (saved.contains(ptr) ? saved.at(ptr).dump() : "none") +
             ")";
    }
    return core::InputError("command line", names,
                            "differs from the run being resumed" + what +
                                "; a resumed run keeps the checkpoint's settings: drop the option, or train a new "
                                "run into another folder");
  };
  for (const std::string& name : set) {
    const nlohmann::json alone = record([&](const std::string& n) { return n == name; });
    if (alone != saved) throw conflict(name, alone);
  }
  std::string names;
  for (const std::string& name : set) names += (names.empty() ? "" : "/") + name;
  throw conflict(names, record(given));
}

int runTrain(const TrainOptions& o, const Given& given) {
  using core::InputError;
  checkRecordingOptions(o);
  const std::filesystem::path dir(o.out_dir);
  const std::filesystem::path checkpoint = dir / rl::kPolicyFile;
  std::unique_ptr<rl::Trainer> trainer;
  pipeline::TrainRunSettings run;
  if (o.resume) {
    trainer = std::make_unique<rl::Trainer>(rl::Trainer::resume(checkpoint));
    checkAgainstCheckpoint(o, given, *trainer);
    try {
      run = pipeline::TrainRunSettings::fromJson(trainer->runOptions());
    } catch (const std::invalid_argument& e) {
      throw InputError(checkpoint.string(), "run_options", e.what());
    }
  } else {
    if (!o.env.given()) throw InputError("command line", "--env", "is required (unless --resume)");
    const rl::EpisodeSource source = o.env.resolve();
    const rl::TrainerSettings settings = settingsFrom(o);
    try {
      trainer = std::make_unique<rl::Trainer>(settings, source);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--env/--connectivity", e.what());
    }
  }
  // The recording options: a resumed run keeps the checkpoint's unless the command line sets them.
  if (!o.resume || given("--checkpoint-every")) run.checkpoint_every = o.checkpoint_every;
  if (!o.resume || given("--checkpoint-seconds")) run.checkpoint_seconds = o.checkpoint_seconds;
  if (!o.resume || given("--eval-episodes")) run.eval_episodes = o.eval_episodes;
  const int already = trainer->episodes();
  if (already >= o.episodes) {
    throw InputError("command line", "--episodes",
                     "the checkpoint already holds " + std::to_string(already) + " episodes; ask for more");
  }

  // From here on SIGINT / SIGTERM end the run after the batch at hand, with a final checkpoint.
  core::installStopHandlers();
  Progress progress("train");
  const nlohmann::json summary =
      pipeline::trainToFolder(*trainer, o.episodes, dir, run, [&] { showTraining(progress, *trainer, o.episodes); });
  std::cout << summary.dump() << std::endl;
  if (summary.contains("incomplete")) {
    std::cerr << "gmaponet: train stopped by " << core::stopSignalName() << " after " << trainer->episodes() << " of "
              << o.episodes << " episodes; the checkpoint in " << dir.string()
              << " holds them (continue with --resume)\n";
    return core::stoppedExitCode();
  }
  return 0;
}

}  // namespace

CommandFn addTrainCommand(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train a G-MAPONet policy with GRPO (or a PPO, TRPO, A3C, DQN baseline); writes DIR/{policy.pt,episodes.csv,"
      "config.json,summary.json}");
  addTrainOptions(*cmd, *o);
  cmd->add_option("--out", o->out_dir, "Policy folder")->required();
  cmd->add_flag("--resume", o->resume,
                "Continue from DIR/policy.pt with its settings: an option that shapes the run (--env, --algo, --lr, "
                "...) may be repeated only with the checkpoint's value (exit 2 otherwise); --checkpoint-every, "
                "--checkpoint-seconds and --eval-episodes keep the checkpoint's values unless given");
  return [o, cmd] { return runTrain(*o, [cmd](const std::string& name) { return cmd->count(name) > 0; }); };
}

}  // namespace gmaponet::cli
