#pragma once
/// @file Execution of the study's runs (study/study.hpp): each run writes its own folder and a
/// typed record of its checkpoints, so that a study can be resumed, split across processes and
/// aggregated from the folders alone.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry.hpp"
#include "core/planner.hpp"
#include "rl/environment.hpp"
#include "study/study.hpp"
#include "sweep/sweep.hpp"

namespace gmaponet::study {

/// One row of runs.csv: a training run at one checkpoint NE, or the APF benchmark (ne 0).
struct RunRow {
  std::string run_id;
  std::string env;          ///< rl::EpisodeSource::describe()
  std::string observation;  ///< full | paper
  std::string algorithm;
  std::uint64_t seed = 0;
  int ne = 0;              ///< checkpoint (episodes trained); 0 for APF
  bool trained = true;     ///< false for APF: nce, ar and train_success do not apply
  std::optional<int> nce;  ///< empty: did not converge within ne episodes (censored at ne)
  /// AR: mean training task return over episodes 1..ne (EpisodeRecord::task_return: step costs,
  /// collision penalty and goal reward, without the potential-based shaping term).
  double ar = 0.0;
  double ar_shaped = 0.0;       ///< mean training return over episodes 1..ne with the shaping term
  double train_success = 0.0;   ///< training success rate over the last min(100, ne) episodes
  bool pptc = false;            ///< evaluation episode 0 reached the goal
  double frv = 0.0;             ///< task return (rl::GridEnv::taskReturn) of evaluation episode 0
  int eval_episodes = 0;        ///< evaluation episodes behind oasr, success and spl
  double oasr = 0.0;            ///< evaluation episodes without a collision, fraction
  double success = 0.0;         ///< evaluation episodes that reached the goal, fraction
  double spl = 0.0;             ///< SPL against exact A* over the evaluation episodes
  std::string end;              ///< how evaluation episode 0 ended (rl::StepEvent name)
  std::uint64_t env_steps = 0;  ///< training steps up to ne
  double wall_s = 0.0;          ///< training wall time up to ne (APF: planning and scoring)

  /// The metric's value for statistics; NCE of a censored run reads as ne (see censored()). Empty
  /// where the metric does not apply (NCE and AR of APF).
  std::optional<double> value(Metric m) const;
  bool censored() const { return trained && !nce; }

  nlohmann::json toJson() const;
  /// Throws std::invalid_argument on a malformed record.
  static RunRow fromJson(const nlohmann::json& j);
};

/// Header and one line per row.
std::string runsCsv(const std::vector<RunRow>& rows);

/// Reports progress: the run, episodes trained so far and in total (0 / 0 for APF).
using RunProgress = std::function<void(const RunSpec& run, int episodes, int total)>;

/// How a study's runs are executed.
struct StudyRunOptions {
  sweep::Shard shard;  ///< the runs of this shard only (default 0/1: every run)
  /// A training run saves the state it could resume from (resume.pt in its staging folder) at the
  /// first update at least this many episodes after the previous save; 0: at its checkpoints only.
  int resume_every_episodes = 50;
};

/// What executing one run did.
struct ExecutedRun {
  std::vector<RunRow> rows;
  int resumed_from = -1;  ///< episodes an unfinished earlier attempt had trained (-1: started afresh)
  /// core::stopRequested() (SIGINT / SIGTERM) during training: the state is saved in the staging
  /// folder (the next attempt resumes it exactly), nothing committed, `rows` empty.
  bool stopped = false;
};

/// Executes one run into `folder`, working in stagingFolder(folder) (sweep/sweep.hpp) and
/// renaming it to `folder` when complete, so that `folder` holds a finished run or nothing. A
/// training run trains to each checkpoint in turn, saves it (ne-<NE>.pt; the last also as
/// policy.pt, which eval and plan load), evaluates its greedy policy on spec.eval_episodes
/// evaluation episodes (evaluationMap; eval-<NE>.csv), and finally writes episodes.csv,
/// config.json and run.json (the spec, the rows and the unit's stamp). APF is scored by scoreApf on
/// the same episodes (eval.csv, run.json).
///
/// A staging folder left by a killed attempt at the same spec is resumed: the checkpoints it
/// evaluated are kept (progress.json) and training continues from its newest saved state (resume.pt,
/// see StudyRunOptions, or the last checkpoint) — exactly as the uninterrupted run would have
/// (rl::Trainer::resume). A staging folder of another spec, or one that cannot be read, is replaced.
ExecutedRun executeRun(const RunSpec& spec, const std::filesystem::path& folder, const sweep::UnitStamp& stamp,
                       const StudyRunOptions& options = {}, const RunProgress& progress = {});

/// The rows of a finished run in `folder` whose run.json holds exactly this spec and the current
/// record version (bumped when a code change alters what a unit's rows mean, so that a study
/// folder written by older code is run again rather than mixed in); empty otherwise.
/// Throws core::InputError naming the file when run.json exists but cannot be read.
std::optional<std::vector<RunRow>> loadRun(const RunSpec& spec, const std::filesystem::path& folder);

/// The folder of a run inside a study's output folder: out/runs/<id>.
std::filesystem::path runFolder(const std::filesystem::path& out, const RunSpec& spec);

/// The sweep a study is: command "experiment", the study spec as options, this binary's version.
sweep::SweepFingerprint studyFingerprint(const StudySpec& spec);

/// What runStudy did.
struct StudyRun {
  std::vector<RunRow> rows;  ///< of the shard's runs, in expandRuns order
  std::size_t runs = 0;      ///< runs of the shard
  std::size_t executed = 0;  ///< of which executed now (the others were found finished)
  /// Executed runs that resumed an unfinished attempt: id and the episodes that attempt had trained.
  std::vector<std::pair<std::string, int>> resumed;
  std::size_t finished = 0;  ///< runs whose rows are in `rows` (all of them unless stopped)
  /// A stop was requested (core::stopRequested(), SIGINT / SIGTERM): the run in training then saved
  /// its state and the later runs were skipped; `rows` holds the finished runs only.
  bool stopped = false;
};

/// Runs every run of the study's shard that `out` does not already hold finished (in expandRuns
/// order; a finished run of the same RunSpec is reused whichever sweep wrote it). Asks
/// core::stopRequested() before every run and every training batch: once it is true, the training
/// run at hand saves its state and the study returns what is finished (StudyRun::stopped).
StudyRun runStudy(const StudySpec& spec, const std::filesystem::path& out, const StudyRunOptions& options = {},
                  const RunProgress& progress = {});

/// The rows of a whole study from the unit folders in `dirs` (`<dir>/runs/<id>/run.json`, the
/// shards' output), after collectSweep's checks; the study spec comes from the units' fingerprint.
/// Throws core::InputError (one message) as collectSweep does, and when a unit's record does not
/// hold the spec of its place in the list.
std::pair<StudySpec, std::vector<RunRow>> mergeStudy(const std::vector<std::filesystem::path>& dirs);

/// One APF episode scored in the RL environment.
struct ApfEpisode {
  core::PlanStatus status = core::PlanStatus::Failed;  ///< APF's own outcome
  rl::StepEvent end = rl::StepEvent::None;             ///< the replay's outcome
  double episode_return = 0.0;                         ///< under the RL reward, shaping included
  double task_return = 0.0;                            ///< without the shaping term (what FRV reads)
  int steps = 0;
  double length_cells = 0.0;
};

/// APF scored under the RL reward on an RL episode: the planner (default settings, without
/// line-of-sight pruning so that its trace is kept, seeded with `seed`) plans from the episode's
/// start at its start time; the trace is read as the sequence of cells it passes (sampled every
/// 0.05 cell), and flown as grid moves in rl::GridEnv with `env` — from each cell to the farthest
/// later cell of the sequence that is a neighbour reached by a legal move (A*'s bounding-box rule),
/// else to the next cell — with the same step costs, shaping, goal and collision rewards, step limit
/// and moving obstacles advancing one step per move as for the policies. A failed plan is flown as
/// far as its trace goes (usually not at all), so it earns that partial return and no success.
ApfEpisode scoreApf(const rl::EpisodeMap& map, const rl::EnvSettings& env, std::uint64_t seed);

/// The grid moves scoreApf flies along a polyline (exposed for tests): cells of `grid` from the
/// polyline's first point to its last.
std::vector<core::Cell> gridCellsAlong(const std::vector<core::Vec3>& polyline_m, const core::VoxelGrid& grid,
                                       core::Connectivity connectivity);

}  // namespace gmaponet::study
