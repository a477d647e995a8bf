// `gmaponet eval`: a trained policy on seeded evaluation episodes; one JSON object on stdout.

#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/rl_env_options.hpp"
#include "cli/seed_options.hpp"
#include "core/data_root.hpp"
#include "core/error.hpp"
#include "core/output_files.hpp"
#include "pipeline/evaluate.hpp"
#include "pipeline/planner_factory.hpp"
#include "rl/policy.hpp"

namespace gmaponet::cli {

namespace {

struct EvalOptions {
  std::string policy_dir;
  RlEnvOptions env;
  int episodes = 200;
  std::uint64_t seed = 1;
  std::string out_csv;
  bool shield = false;
  std::string observation;
};

int runEval(const EvalOptions& o) {
  if (o.episodes < 1) throw core::InputError("command line", "--episodes", "must be >= 1");
  // No --policy: the shipped one (core/data_root.hpp).
  const std::string policy_dir = o.policy_dir.empty() ? core::defaultPolicyDir().string() : o.policy_dir;
  const rl::Policy policy = rl::Policy::load(policy_dir);
  pipeline::checkPolicyObservation(policy.config(), o.observation, policy_dir);
  const rl::EpisodeSource source = o.env.resolve();
  Progress progress("eval");
  pipeline::EvalSummary summary;
  try {
    rl::RolloutOptions rollout;
    rollout.shield = o.shield;
    summary = pipeline::evaluatePolicy(
        policy, source, o.episodes, o.seed, [&](std::size_t done, std::size_t total) { progress.update(done, total); },
        rollout);
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--env", e.what());
  }
  nlohmann::json out = pipeline::evalJson(summary);
  out["env"] = source.describe();
  out["seed"] = o.seed;
  out["policy"] = policy_dir;
  if (!o.out_csv.empty()) core::writeFileAtomic(o.out_csv, pipeline::evalCsv(summary));
  std::cout << out.dump() << std::endl;
  return 0;
}

}  // namespace

CommandFn addEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate a trained policy (greedy) against exact A*; JSON on stdout");
  cmd->add_option("--policy", o->policy_dir, "Policy folder (from gmaponet train --out; default: the shipped one)");
  o->env.addOptions(*cmd, true);
  cmd->add_option("--episodes", o->episodes, "Evaluation episodes")->capture_default_str();
  addSeedOption(*cmd, o->seed, "Seed of the evaluation maps, a stream disjoint from the training maps");
  cmd->add_option("--out", o->out_csv, "CSV file with one row per episode");
  cmd->add_option("--observation", o->observation,
                  "full or paper: exit 2 unless the policy was trained with it (default: the policy's own)");
  cmd->add_flag("--shield", o->shield,
                "Veto moves into moving obstacles (the gmaponet_shield planner); default: the policy as trained");
  return [o] { return runEval(*o); };
}

}  // namespace gmaponet::cli
