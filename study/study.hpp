#pragma once
/// @file The paper's experiments as a study: presets that regenerate Tables 1–3 and Figures 9–10,
/// expanded into an enumerable, deterministic list of runs (one training run, or the APF benchmark,
/// per algorithm, environment, observation mode and seed). No I/O here; study_runner.hpp executes
/// runs and study_report.hpp aggregates them.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rl/episode_source.hpp"
#include "rl/observation.hpp"
#include "rl/trainer.hpp"

namespace gmaponet::study {

/// One table or figure of the paper.
enum class Preset {
  Table1,  ///< ablation (Experiment 3): GRPO, Gat_GRPO, Mha_GRPO, G-MAPONet at NE 100, 300, 500
  Table2,  ///< RL algorithms (Experiment 4): GRPO, G-MAPONet, PPO, TRPO, A3C, DQN at NE 100, 300, 500
  Table3,  ///< FRV and OASR of Table 2's algorithms after 500 episodes, and of APF
  Fig9,    ///< the six attention variants on paper-2d (Experiment 1)
  Fig10,   ///< the six attention variants on paper-3d (Experiment 2)
};
std::string toString(Preset p);
/// Throws std::invalid_argument listing the names.
Preset parsePreset(const std::string& text);

/// A metric of the study (DESIGN.md definitions).
enum class Metric {
  Nce,      ///< first episode from which the 10-episode rolling success stays >= 0.9, censored at NE
  Ar,       ///< mean training task return (without the shaping term) over episodes 1..NE
  Pptc,     ///< the greedy policy of the NE checkpoint reaches the goal without collision (episode 0)
  Frv,      ///< return of that greedy episode
  Oasr,     ///< fraction of the evaluation episodes without a collision
  Success,  ///< fraction of the evaluation episodes that reach the goal
  Spl,      ///< success weighted by exact A*'s length over the policy's (Anderson et al. 2018)
};
std::string toString(Metric m);
/// Lower is better for NCE only.
bool lowerIsBetter(Metric m);

/// The name of the APF benchmark in run lists and tables.
inline constexpr const char* kApf = "apf";

/// What one table reports.
struct TableSpec {
  std::string name;                     ///< "table1", …, "fig10", or "custom"
  std::string caption;                  ///< what it regenerates
  rl::EpisodeSource source;             ///< its environment
  std::vector<std::string> algorithms;  ///< rows in the paper's order (kApf for the benchmark)
  std::vector<int> ne;                  ///< NE values of its rows
  std::vector<Metric> metrics;          ///< its columns
};

/// What a study runs. Presets fix the environment and algorithms; a custom study names them.
struct StudySpec {
  std::vector<Preset> presets;             ///< empty: a custom study
  std::vector<std::uint64_t> seeds = {1};  ///< ascending, unique
  rl::ObservationMode observation = rl::ObservationMode::Paper;
  std::vector<int> ne = {100, 300, 500};           ///< checkpoints of every training run, ascending
  int eval_episodes = 20;                          ///< greedy evaluation episodes per checkpoint
  std::optional<rl::EpisodeSource> custom_source;  ///< custom study: the environment
  std::vector<std::string> custom_algorithms;      ///< custom study: the algorithms

  /// Throws std::invalid_argument naming the field ("seeds", "ne", …).
  void validate() const;
  /// Every field (the options of a sweep's fingerprint, sweep/sweep.hpp).
  nlohmann::json toJson() const;
  /// Throws std::invalid_argument on a malformed or invalid record.
  static StudySpec fromJson(const nlohmann::json& j);
};

/// One unit of work: a training run evaluated at its checkpoints, or the APF benchmark on one seed.
/// Its outcome depends on nothing but these fields, so units can run in any order or process.
struct RunSpec {
  rl::EpisodeSource source;
  rl::ObservationMode observation = rl::ObservationMode::Paper;
  std::string algorithm;         ///< a name of rl::presets(), or kApf
  std::uint64_t seed = 1;        ///< training and evaluation seed (APF: its random walks)
  std::vector<int> checkpoints;  ///< NE values, ascending; training runs to the last (empty for APF)
  int eval_episodes = 20;

  bool isApf() const { return algorithm == kApf; }
  /// Stable and path-safe, e.g. "paper-flight-coarse.paper.gmaponet.s3".
  std::string id() const;
  /// The trainer settings of the run: the algorithm's encoder and method, the seed and the
  /// observation mode; every other setting at its default. Throws for APF.
  rl::TrainerSettings trainerSettings() const;
  nlohmann::json toJson() const;
  bool operator==(const RunSpec& o) const { return toJson() == o.toJson(); }
};

/// The environment settings every run of an observation mode uses (for APF's scoring too): the
/// defaults, that mode, and the shaping discount of the trainer (GRPO's discount).
rl::EnvSettings studyEnvSettings(rl::ObservationMode mode);

/// The study's tables: one per preset in the given order, or the custom table.
std::vector<TableSpec> studyTables(const StudySpec& spec);

/// Every run the study needs, each once, in a fixed order: tables in order, algorithms in table
/// order, seeds ascending; a run several tables share (GRPO and G-MAPONet of Tables 1–3) is listed
/// at its first appearance only. Throws std::invalid_argument when the spec is invalid.
std::vector<RunSpec> expandRuns(const StudySpec& spec);

/// Seeds "1-10", "7", "1,4,9", "1-3,8" → ascending unique list. Throws std::invalid_argument for an
/// empty list, a bad number, a reversed range ("5-1") or a list of more than 1000 seeds.
std::vector<std::uint64_t> parseSeedList(const std::string& text);
/// "table1,table2" → presets in the given order. Throws std::invalid_argument on unknown or
/// repeated names and on an empty list.
std::vector<Preset> parsePresetList(const std::string& text);
/// "100,300,500" → ascending unique positive NE values. Throws std::invalid_argument otherwise.
std::vector<int> parseNeList(const std::string& text);

/// The study NE a claim or table row stated at the paper's NE reads: the paper's 100, 300, 500 are
/// the study's first, second and third NE when the study has three; otherwise every paper NE reads
/// the study's last.
int studyNe(int paper_ne, const std::vector<int>& study_ne);

}  // namespace gmaponet::study
