// `gmaponet train`: training of a G-MAPONet (or ablation, or baseline) policy with checkpoints and a summary.

#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/rl_env_options.hpp"
#include "core/error.hpp"
#include "core/grid_moves.hpp"
#include "experiments/training.hpp"
#include "rl/trainer.hpp"

namespace gmaponet::cli {

namespace {

struct TrainOptions {
  RlEnvOptions env;
  std::string algo = "gmaponet";
  std::string method;   // empty: the preset's
  std::string encoder;  // empty: the preset's
  int episodes = 500;
  std::uint64_t seed = 1;
  std::string out_dir;
  bool resume = false;
  std::string grpo = "paper";
  bool grpo_given = false;
  std::string policy_step = "adam";
  double lr = 1e-3;
  double value_lr = 1e-3;
  double discount = 0.95;
  int episodes_per_update = 16;
  int group_size = 8;
  std::string connectivity;
  int window = 1;
  int window_z = 1;
  std::string observation = "full";
  int max_steps = 0;
  bool no_hover = false;
  int checkpoint_every = 10;
  int eval_episodes = 20;
};

// The shared options (learning rates, discount, policy step, group size) into the fields of the
// chosen method that have them; the others ignore them, as a method without a value net ignores
// --value-lr.
void applySharedOptions(const TrainOptions& o, rl::PolicyStep step, rl::TrainerSettings& s) {
  switch (s.method) {
    case rl::Method::Grpo:
      s.grpo.policy_step = step;
      s.grpo.policy_lr = o.lr;
      s.grpo.value_lr = o.value_lr;
      s.grpo.discount = o.discount;
      break;
    case rl::Method::GroupGrpo:
      s.group_grpo.policy_step = step;
      s.group_grpo.policy_lr = o.lr;
      s.group_grpo.group_size = o.group_size;
      break;
    case rl::Method::Ppo:
      s.ppo.policy_step = step;
      s.ppo.policy_lr = o.lr;
      s.ppo.value_lr = o.value_lr;
      s.ppo.discount = o.discount;
      break;
    case rl::Method::Trpo:
      s.trpo.value_lr = o.value_lr;
      s.trpo.discount = o.discount;
      break;
    case rl::Method::A3c:
      s.a3c.policy_step = step;
      s.a3c.policy_lr = o.lr;
      s.a3c.value_lr = o.value_lr;
      s.a3c.discount = o.discount;
      break;
    case rl::Method::Dqn:
      s.dqn.policy_lr = o.lr;
      s.dqn.discount = o.discount;
      break;
  }
}

rl::TrainerSettings settingsFrom(const TrainOptions& o) {
  using core::InputError;
  rl::TrainerSettings s;
  try {
    s = rl::TrainerSettings::preset(o.algo);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--algo", e.what());
  }
  if (!o.method.empty()) {
    try {
      s.method = rl::parseMethod(o.method);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--method", e.what());
    }
  }
  if (!o.encoder.empty()) {
    try {
      s.network.encoder = rl::parseEncoderKind(o.encoder);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--encoder", e.what());
    }
  }
  if (o.grpo != "paper" && o.grpo != "group") {
    throw InputError("command line", "--grpo", "GRPO variant must be paper or group, got '" + o.grpo + "'");
  }
  const bool grpo_family = s.method == rl::Method::Grpo || s.method == rl::Method::GroupGrpo;
  if (o.grpo == "group") {
    if (!grpo_family) {
      throw InputError("command line", "--grpo",
                       "method " + rl::toString(s.method) + " is not GRPO; the group variant does not apply");
    }
    s.method = rl::Method::GroupGrpo;
  } else if (o.grpo_given && s.method == rl::Method::GroupGrpo) {
    throw InputError("command line", "--grpo", "--grpo paper contradicts --method group_grpo");
  }
  rl::PolicyStep step = rl::PolicyStep::Adam;
  try {
    step = rl::parsePolicyStep(o.policy_step);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--policy-step", e.what());
  }
  if (step == rl::PolicyStep::Normalized && s.method == rl::Method::Trpo) {
    throw InputError("command line", "--policy-step",
                     "trpo takes its own natural-gradient step; the normalized policy step does not apply");
  }
  if (step == rl::PolicyStep::Normalized && s.method == rl::Method::Dqn) {
    throw InputError("command line", "--policy-step",
                     "dqn takes Adam steps; the normalized policy step does not apply");
  }
  if (!o.connectivity.empty()) {
    try {
      s.env.connectivity = core::parseConnectivity(o.connectivity);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--connectivity", e.what());
    }
  }
  applySharedOptions(o, step, s);
  s.episodes_per_update = o.episodes_per_update;
  s.seed = o.seed;
  s.env.observation.radius_xy = o.window;
  s.env.observation.radius_z = o.window_z;
  try {
    s.env.observation.mode = rl::parseObservationMode(o.observation);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--observation", e.what());
  }
  s.env.max_steps = o.max_steps;
  s.env.hover = !o.no_hover;
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "train settings", e.what());
  }
  return s;
}

int runTrain(const TrainOptions& o) {
  using core::InputError;
  if (o.episodes < 1) throw InputError("command line", "--episodes", "must be >= 1");
  if (o.checkpoint_every < 1) throw InputError("command line", "--checkpoint-every", "must be >= 1");
  if (o.eval_episodes < 1) throw InputError("command line", "--eval-episodes", "must be >= 1");
  const std::filesystem::path dir(o.out_dir);
  const std::filesystem::path checkpoint = dir / rl::kPolicyFile;
  std::unique_ptr<rl::Trainer> trainer;
  if (o.resume) {
    trainer = std::make_unique<rl::Trainer>(rl::Trainer::resume(checkpoint));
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
  const int already = trainer->episodes();
  if (already >= o.episodes) {
    throw InputError("command line", "--episodes",
                     "the checkpoint already holds " + std::to_string(already) + " episodes; ask for more");
  }

  Progress progress("train");
  experiments::TrainRunSettings run;
  run.checkpoint_every = o.checkpoint_every;
  run.eval_episodes = o.eval_episodes;
  const nlohmann::json summary =
      experiments::trainToFolder(*trainer, o.episodes, dir, run, [&] { showTraining(progress, *trainer, o.episodes); });
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace

CommandFn addTrainCommand(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train a G-MAPONet policy with GRPO (or a PPO, TRPO, A3C, DQN baseline); writes DIR/{policy.pt,episodes.csv,"
      "config.json,summary.json}");
  o->env.addOptions(*cmd, false);
  cmd->add_option("--algo", o->algo,
                  "GRPO with an encoder: gmaponet (GAT+MHA), grpo (MLP), gat_grpo, mha_grpo, self_grpo, "
                  "inter_grpo, pos_grpo; or a baseline with the MLP encoder: ppo, trpo, a3c, dqn")
      ->capture_default_str();
  cmd->add_option("--method", o->method,
                  "Override the algorithm's training method: grpo, group_grpo, ppo, trpo, a3c or dqn");
  cmd->add_option("--encoder", o->encoder,
                  "Override the algorithm's encoder: mlp, gat, mha, gat_mha, self, inter or pos");
  cmd->add_option("--episodes", o->episodes, "Train until this many episodes in total (counting a resumed run)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of weights, sampling and training maps")->capture_default_str();
  cmd->add_option("--out", o->out_dir, "Policy folder")->required();
  cmd->add_flag("--resume", o->resume,
                "Continue from DIR/policy.pt (its settings; --env/--algo/--method/--encoder are ignored)");
  cmd->add_option("--grpo", o->grpo, "paper (Algorithm 1: value net, GAE, rollback) or group (canonical GRPO)")
      ->capture_default_str()
      ->each([o](const std::string&) { o->grpo_given = true; });
  cmd->add_option("--policy-step", o->policy_step, "adam, or normalized (the paper's eq 11)")->capture_default_str();
  cmd->add_option("--lr", o->lr, "Policy learning rate")->capture_default_str();
  cmd->add_option("--value-lr", o->value_lr, "Value-network learning rate")->capture_default_str();
  cmd->add_option("--discount", o->discount, "Discount factor")->capture_default_str();
  cmd->add_option("--episodes-per-update", o->episodes_per_update, "Episodes per update")->capture_default_str();
  cmd->add_option("--group-size", o->group_size, "Group GRPO: rollouts per start")->capture_default_str();
  cmd->add_option("--connectivity", o->connectivity, "Moves: 4 or 8 (2D), 6, 18 or 26 (3D); default 8 / 26");
  cmd->add_option("--window", o->window, "Observation window radius along x and y, cells")->capture_default_str();
  cmd->add_option("--window-z", o->window_z, "Observation window radius along z, cells (3D)")->capture_default_str();
  cmd->add_option("--observation", o->observation,
                  "full (ours: the paper's state plus map-derived features, geodesic shaping) or paper (only the "
                  "paper's state, straight-line shaping); recorded in the policy folder")
      ->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "Step limit per episode (0: 4 (nx+ny+nz))")->capture_default_str();
  cmd->add_flag("--no-hover", o->no_hover, "Do not offer hovering as an action");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "Updates between checkpoints")->capture_default_str();
  cmd->add_option("--eval-episodes", o->eval_episodes, "Greedy episodes on unseen maps for summary.json")
      ->capture_default_str();
  return [o] { return runTrain(*o); };
}

}  // namespace gmaponet::cli
