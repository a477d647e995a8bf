// `gmaponet experiment`: the paper's comparisons as one command — train every algorithm of a list on
// the same environment and seed, evaluate each on the same unseen episodes against exact A*, and
// write the table.

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/rl_env_options.hpp"
#include "core/error.hpp"
#include "core/output_files.hpp"
#include "experiments/evaluate.hpp"
#include "experiments/training.hpp"
#include "rl/trainer.hpp"

namespace gmaponet::cli {

namespace {

struct ExperimentOptions {
  RlEnvOptions env;
  std::string algos = "ablation";
  int episodes = 1500;
  std::uint64_t seed = 1;
  int eval_episodes = 200;
  int episodes_per_update = 16;
  std::string out_dir;
};

// The named lists, and any comma-separated list of algorithm names.
std::vector<std::string> algorithmList(const std::string& text) {
  // The paper's comparisons: Table 1's ablation, Experiments 1-2's attention variants, Experiment 4's
  // RL baselines.
  if (text == "ablation") return {"grpo", "gat_grpo", "mha_grpo", "gmaponet"};
  if (text == "attention") return {"self_grpo", "inter_grpo", "pos_grpo", "gat_grpo", "mha_grpo", "gmaponet"};
  if (text == "baselines") return {"gmaponet", "grpo", "ppo", "trpo", "a3c", "dqn"};
  if (text == "all") {
    std::vector<std::string> names;
    for (const auto& a : rl::algorithms()) names.push_back(a.name);
    return names;
  }
  std::vector<std::string> names;
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    try {
      (void)rl::algorithm(name);
    } catch (const std::invalid_argument& e) {
      throw core::InputError("command line", "--algos", e.what());
    }
    for (const auto& seen : names) {
      if (seen == name) throw core::InputError("command line", "--algos", "'" + name + "' is listed twice");
    }
    names.push_back(name);
  }
  if (names.empty() || text.back() == ',') {
    throw core::InputError("command line", "--algos",
                           "expected ablation, attention, baselines, all or a list like grpo,gmaponet");
  }
  return names;
}

// NCE is an episode number, or "NE" when the run never converged.
std::string nceText(const nlohmann::json& train) {
  return train["nce"].is_string() ? train["nce"].get<std::string>() : train["nce"].dump();
}

std::string resultsCsv(const std::vector<nlohmann::json>& rows) {
  std::ostringstream os;
  os << "algo,encoder,episodes,env_steps,wall_s,nce,ar,train_success_last100,eval_episodes,success_rate,"
        "collision_rate,spl,mean_steps\n";
  for (const auto& r : rows) {
    const auto& t = r["train"];
    const auto& e = r["eval"];
    os << r["algo"].get<std::string>() << ',' << t["encoder"].get<std::string>() << ',' << t["episodes"] << ','
       << t["env_steps"] << ',' << t["wall_s"] << ',' << nceText(t) << ',' << t["ar"] << ','
       << t["train_success_last100"] << ',' << e["episodes"] << ',' << e["success_rate"] << ',' << e["collision_rate"]
       << ',' << e["spl"] << ',' << e["mean_steps"] << '\n';
  }
  return os.str();
}

std::string resultsMarkdown(const std::vector<nlohmann::json>& rows, const std::string& env, int eval_episodes) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os << "Trained and evaluated on " << env << "; evaluation: " << eval_episodes
     << " greedy episodes of the evaluation stream (maps no run trained on, for procedural sources),"
        " SPL against exact A*.\n\n"
     << "| algorithm (encoder) | training wall time | NCE | training success, last 100 | eval success | "
        "collisions | SPL |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const auto& t = r["train"];
    const auto& e = r["eval"];
    os.precision(1);
    os << "| " << r["algo"].get<std::string>() << " (" << t["encoder"].get<std::string>() << ") | "
       << t["wall_s"].get<double>() << " s | ";
    os.precision(0);
    os << nceText(t) << " | " << 100.0 * t["train_success_last100"].get<double>() << " % | ";
    os.precision(1);
    os << 100.0 * e["success_rate"].get<double>() << " % | " << 100.0 * e["collision_rate"].get<double>() << " % | ";
    os.precision(3);
    os << e["spl"].get<double>() << " |\n";
  }
  return os.str();
}

int runExperiment(const ExperimentOptions& o) {
  using core::InputError;
  if (o.episodes < 1) throw InputError("command line", "--episodes", "must be >= 1");
  if (o.eval_episodes < 1) throw InputError("command line", "--eval-episodes", "must be >= 1");
  const std::vector<std::string> algos = algorithmList(o.algos);
  const rl::EpisodeSource source = o.env.resolve();
  // Every run's settings are checked before the first one trains: bad input costs no training.
  std::vector<rl::TrainerSettings> settings;
  for (const auto& name : algos) {
    rl::TrainerSettings s;
    s.algo = name;
    s.network.encoder = rl::algorithm(name).encoder;
    s.seed = o.seed;
    s.episodes_per_update = o.episodes_per_update;
    try {
      s.validate();
      (void)rl::Trainer(s, source);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--env/--algos", name + ": " + e.what());
    }
    settings.push_back(s);
  }

  const std::filesystem::path dir(o.out_dir);
  std::vector<nlohmann::json> rows;
  for (const auto& s : settings) {
    rl::Trainer trainer(s, source);
    Progress progress("train " + s.algo);
    const nlohmann::json train = experiments::trainToFolder(trainer, o.episodes, dir / s.algo, {},
                                                            [&] { showTraining(progress, trainer, o.episodes); });
    Progress eval_progress("eval " + s.algo);
    const experiments::EvalSummary eval =
        experiments::evaluatePolicy(trainer.policy(), source, o.eval_episodes, o.seed,
                                    [&](std::size_t done, std::size_t total) { eval_progress.update(done, total); });
    rows.push_back({{"algo", s.algo}, {"train", train}, {"eval", experiments::evalJson(eval)}});
    // Rewritten after every algorithm, so a long experiment shows its finished rows.
    core::writeFileAtomic(dir / "results.csv", resultsCsv(rows));
    core::writeFileAtomic(dir / "results.md", resultsMarkdown(rows, source.describe(), o.eval_episodes));
    std::cerr << s.algo << ": trained " << train["wall_s"].get<double>() << " s, eval success " << eval.success_rate
              << ", spl " << eval.spl << "\n";
  }
  nlohmann::json out = {{"env", source.describe()}, {"seed", o.seed}, {"episodes", o.episodes}};
  for (const auto& r : rows)
    out["results"][r["algo"].get<std::string>()] = {{"train", r["train"]}, {"eval", r["eval"]}};
  std::cout << out.dump() << std::endl;
  return 0;
}

}  // namespace

CommandFn addExperimentCommand(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "Train several algorithms on one environment and seed, evaluate each on the same unseen episodes; "
      "writes DIR/ALGO/ (as train does), DIR/results.csv and DIR/results.md");
  o->env.addOptions(*cmd, true);
  cmd->add_option(
         "--algos", o->algos,
         "ablation (grpo, gat_grpo, mha_grpo, gmaponet), attention (self_grpo, inter_grpo, pos_grpo, gat_grpo, "
         "mha_grpo, gmaponet), baselines (gmaponet, grpo, ppo, trpo, a3c, dqn), all, or a list a,b,c")
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Training episodes per algorithm")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of weights, sampling, training and evaluation maps")->capture_default_str();
  cmd->add_option("--eval-episodes", o->eval_episodes, "Evaluation episodes per algorithm")->capture_default_str();
  cmd->add_option("--episodes-per-update", o->episodes_per_update, "Episodes per update")->capture_default_str();
  cmd->add_option("--out", o->out_dir, "Experiment folder")->required();
  return [o] { return runExperiment(*o); };
}

}  // namespace gmaponet::cli
