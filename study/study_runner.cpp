#include "study/study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "baselines/apf.hpp"
#include "baselines/astar.hpp"
#include "core/error.hpp"
#include "core/output_files.hpp"
#include "core/stop_request.hpp"
#include "pipeline/evaluate.hpp"
#include "rl/metrics.hpp"
#include "rl/policy.hpp"

namespace gmaponet::study {

namespace {

constexpr const char* kRunFile = "run.json";

// The version of what a unit's rows mean. A run.json of another version (or none: the records
// before version 2, whose AR was the shaped return and whose training was not prefix-consistent)
// is not reused; the unit runs again. Bump it whenever a change alters the rows a unit writes.
constexpr int kRunRecordVersion = 2;

std::string checkpointName(int ne) {
  return "ne-" + std::to_string(ne) + ".pt";
}

// Mean task return (the return without the shaping term) of training records.
double averageTaskReturn(const std::vector<rl::EpisodeRecord>& records) {
  if (records.empty()) return 0.0;
  double s = 0.0;
  for (const rl::EpisodeRecord& r : records) s += r.task_return;
  return s / static_cast<double>(records.size());
}

// The metrics of a training run's first `ne` records (the checkpoint is a prefix of the run).
void writeTrainingMetrics(const std::vector<rl::EpisodeRecord>& all, int ne, RunRow& row) {
  const std::vector<rl::EpisodeRecord> prefix(all.begin(), all.begin() + ne);
  row.nce = rl::convergenceEpisode(prefix);
  row.ar = averageTaskReturn(prefix);
  row.ar_shaped = rl::averageReturn(prefix);
  row.train_success = rl::recentSuccessRate(prefix, 100);
}

void writeEvaluation(const pipeline::EvalSummary& eval, RunRow& row) {
  const pipeline::EvalEpisode& first = eval.rows.front();
  row.pptc = first.success;
  row.frv = first.task_return;
  row.end = first.end;
  row.eval_episodes = static_cast<int>(eval.rows.size());
  row.oasr = 1.0 - eval.collision_rate;
  row.success = eval.success_rate;
  row.spl = eval.spl;
}

RunRow baseRow(const RunSpec& spec) {
  RunRow row;
  row.run_id = spec.id();
  row.env = spec.source.describe();
  row.observation = rl::toString(spec.observation);
  row.algorithm = spec.algorithm;
  row.seed = spec.seed;
  return row;
}

nlohmann::json runRecord(const RunSpec& spec, const std::vector<RunRow>& rows) {
  nlohmann::json j = {{"version", kRunRecordVersion}, {"spec", spec.toJson()}, {"rows", nlohmann::json::array()}};
  for (const RunRow& r : rows) j["rows"].push_back(r.toJson());
  return j;
}

constexpr const char* kProgressFile = "progress.json";
constexpr const char* kResumeFile = "resume.pt";

// The file a checkpoint NE is saved as: the last one as policy.pt (what eval and plan load).
std::filesystem::path checkpointFile(const RunSpec& spec, const std::filesystem::path& folder, int ne) {
  return folder / (ne == spec.checkpoints.back() ? std::string(rl::kPolicyFile) : checkpointName(ne));
}

// The rows of the checkpoints an earlier attempt in `staging` evaluated; empty (and the folder
// cleared) when it was another spec's, holds no progress.json (written before anything else) or
// cannot be read.
std::vector<RunRow> stagedRows(const RunSpec& spec, const std::filesystem::path& staging) {
  const std::filesystem::path file = staging / kProgressFile;
  std::vector<RunRow> rows;
  if (std::filesystem::is_regular_file(file)) {
    try {
      std::ifstream in(file);
      const nlohmann::json j = nlohmann::json::parse(in);
      if (j.at("spec") == spec.toJson()) {
        for (const auto& r : j.at("rows")) rows.push_back(RunRow::fromJson(r));
        if (rows.size() <= spec.checkpoints.size()) return rows;
      }
    } catch (const std::exception&) {
    }
    rows.clear();
  }
  // No record of this spec: whatever is there (another spec's attempt) goes.
  std::filesystem::remove_all(staging);
  std::filesystem::create_directories(staging);
  return rows;
}

// The trainer an attempt continues with: the newest saved state between the last evaluated
// checkpoint and the next one (resume.pt, else that checkpoint's file), else a fresh one.
rl::Trainer resumeTrainer(const RunSpec& spec, const std::filesystem::path& staging, std::vector<RunRow>& rows,
                          int& resumed_from) {
  const int done_ne = rows.empty() ? 0 : rows.back().ne;
  const int next_ne = rows.size() < spec.checkpoints.size() ? spec.checkpoints[rows.size()] : done_ne;
  std::vector<std::filesystem::path> candidates = {staging / kResumeFile};
  if (done_ne > 0) candidates.push_back(checkpointFile(spec, staging, done_ne));
  for (const auto& file : candidates) {
    if (!std::filesystem::is_regular_file(file)) continue;
    try {
      rl::Trainer t = rl::Trainer::resume(file);
      if (t.episodes() >= done_ne && t.episodes() <= next_ne && t.source().toJson() == spec.source.toJson()) {
        resumed_from = t.episodes();
        return t;
      }
    } catch (const core::InputError&) {
      // A state cut short by the kill: try the next one.
    }
  }
  rows.clear();
  return rl::Trainer(spec.trainerSettings(), spec.source);
}

// The wall time the attempts before this one trained, as the last one recorded it in progress.json
// (with its latest saved state; a kill between the two saves loses the time in between). Not in the
// saved states, whose bytes depend on the run only.
double stagedWallSeconds(const std::filesystem::path& staging) {
  try {
    std::ifstream in(staging / kProgressFile);
    const nlohmann::json j = nlohmann::json::parse(in);
    return j.contains("wall_s") ? j.at("wall_s").get<double>() : 0.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

// Thrown by executeTraining when core::stopRequested(): its state is saved, the run not committed.
struct RunStopped {};

std::vector<RunRow> executeTraining(const RunSpec& spec, const std::filesystem::path& staging,
                                    const StudyRunOptions& options, const RunProgress& progress, int& resumed_from) {
  std::vector<RunRow> rows = stagedRows(spec, staging);
  rl::Trainer trainer = resumeTrainer(spec, staging, rows, resumed_from);
  const double earlier_wall_s = resumed_from >= 0 ? stagedWallSeconds(staging) : 0.0;
  const auto wallSeconds = [&] { return earlier_wall_s + trainer.wallSeconds(); };
  const auto writeProgress = [&] {
    nlohmann::json record = runRecord(spec, rows);
    record["wall_s"] = wallSeconds();
    core::writeFileAtomic(staging / kProgressFile, record.dump(1) + "\n");
  };
  // The spec first: a state saved later in this folder is known to be this run's.
  writeProgress();
  const int total = spec.checkpoints.back();
  int last_save = trainer.episodes();
  for (std::size_t k = rows.size(); k < spec.checkpoints.size(); ++k) {
    const int ne = spec.checkpoints[k];
    trainer.train(
        ne,
        [&](const std::vector<rl::EpisodeRecord>&) {
          if (progress) progress(spec, trainer.episodes(), total);
          const int e = trainer.episodes();
          if (options.resume_every_episodes > 0 && e < ne && e - last_save >= options.resume_every_episodes) {
            trainer.save(staging / kResumeFile);
            writeProgress();
            last_save = e;
          }
        },
        [] { return core::stopRequested(); });
    if (trainer.episodes() < ne) {  // SIGINT / SIGTERM: the next attempt resumes exactly here
      trainer.save(staging / kResumeFile);
      writeProgress();
      throw RunStopped{};
    }
    trainer.save(checkpointFile(spec, staging, ne));
    const pipeline::EvalSummary eval =
        pipeline::evaluatePolicy(trainer.policy(), spec.source, spec.eval_episodes, spec.seed);
    core::writeFileAtomic(staging / ("eval-" + std::to_string(ne) + ".csv"), pipeline::evalCsv(eval));
    RunRow row = baseRow(spec);
    row.ne = ne;
    writeTrainingMetrics(trainer.records(), ne, row);
    writeEvaluation(eval, row);
    row.env_steps = trainer.envSteps();
    row.wall_s = wallSeconds();
    rows.push_back(row);
    writeProgress();
  }
  core::writeFileAtomic(staging / "episodes.csv", rl::episodesCsv(trainer.records()));
  core::writeFileAtomic(staging / "config.json", trainer.policy().config().toJson().dump(1) + "\n");
  std::filesystem::remove(staging / kResumeFile);
  std::filesystem::remove(staging / kProgressFile);
  return rows;
}

std::vector<RunRow> executeApf(const RunSpec& spec, const std::filesystem::path& folder) {
  const auto t0 = std::chrono::steady_clock::now();
  const rl::EnvSettings env = studyEnvSettings(spec.observation);
  const rl::EpisodeMaps maps(spec.source, env);
  baselines::AStarSettings astar_settings;
  astar_settings.connectivity = maps.connectivity();
  baselines::AStar astar(astar_settings);
  std::ostringstream csv;
  csv.precision(9);
  csv << "episode,start_time_s,apf_status,end,success,collision,steps,length_m,optimal_length_m,spl_term,return,task_"
         "return\n";
  RunRow row = baseRow(spec);
  row.trained = false;
  int collisions = 0;
  int successes = 0;
  double spl = 0.0;
  for (int k = 0; k < spec.eval_episodes; ++k) {
    const auto map = pipeline::evaluationMap(maps, spec.seed, static_cast<std::uint64_t>(k));
    const ApfEpisode e = scoreApf(*map, env, spec.seed);
    const bool success = e.end == rl::StepEvent::Goal;
    const bool collision = rl::isCollision(e.end);
    const core::PlanResult ref = astar.plan(*map->world, {map->start, map->goal, map->start_time_s});
    const double length_m = e.length_cells * map->world->cellSize();
    const double spl_term = success && ref ? ref.length_m / std::max(length_m, ref.length_m) : 0.0;
    successes += success ? 1 : 0;
    collisions += collision ? 1 : 0;
    spl += spl_term;
    if (k == 0) {
      row.pptc = success;
      row.frv = e.task_return;
      row.end = rl::toString(e.end);
    }
    csv << k << ',' << map->start_time_s << ',' << core::toString(e.status) << ',' << rl::toString(e.end) << ','
        << (success ? 1 : 0) << ',' << (collision ? 1 : 0) << ',' << e.steps << ',' << length_m << ','
        << (ref ? ref.length_m : 0.0) << ',' << spl_term << ',' << e.episode_return << ',' << e.task_return << '\n';
  }
  row.eval_episodes = spec.eval_episodes;
  row.success = static_cast<double>(successes) / spec.eval_episodes;
  row.oasr = 1.0 - static_cast<double>(collisions) / spec.eval_episodes;
  row.spl = spl / spec.eval_episodes;
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  core::writeFileAtomic(folder / "eval.csv", csv.str());
  return {row};
}

}  // namespace

std::optional<double> RunRow::value(Metric m) const {
  switch (m) {
    case Metric::Nce:
      if (!trained) return std::nullopt;
      return static_cast<double>(nce.value_or(ne));
    case Metric::Ar:
      if (!trained) return std::nullopt;
      return ar;
    case Metric::Pptc:
      return pptc ? 1.0 : 0.0;
    case Metric::Frv:
      return frv;
    case Metric::Oasr:
      return oasr;
    case Metric::Success:
      return success;
    case Metric::Spl:
      return spl;
  }
  return std::nullopt;
}

nlohmann::json RunRow::toJson() const {
  return {{"run_id", run_id},
          {"env", env},
          {"observation", observation},
          {"algorithm", algorithm},
          {"seed", seed},
          {"ne", ne},
          {"trained", trained},
          {"nce", nce ? nlohmann::json(*nce) : nlohmann::json(nullptr)},
          {"ar", ar},
          {"ar_shaped", ar_shaped},
          {"train_success", train_success},
          {"pptc", pptc},
          {"frv", frv},
          {"eval_episodes", eval_episodes},
          {"oasr", oasr},
          {"success", success},
          {"spl", spl},
          {"end", end},
          {"env_steps", env_steps},
          {"wall_s", wall_s}};
}

RunRow RunRow::fromJson(const nlohmann::json& j) {
  RunRow r;
  try {
    r.run_id = j.at("run_id").get<std::string>();
    r.env = j.at("env").get<std::string>();
    r.observation = j.at("observation").get<std::string>();
    r.algorithm = j.at("algorithm").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.ne = j.at("ne").get<int>();
    r.trained = j.at("trained").get<bool>();
    if (!j.at("nce").is_null()) r.nce = j.at("nce").get<int>();
    r.ar = j.at("ar").get<double>();
    r.ar_shaped = j.at("ar_shaped").get<double>();
    r.train_success = j.at("train_success").get<double>();
    r.pptc = j.at("pptc").get<bool>();
    r.frv = j.at("frv").get<double>();
    r.eval_episodes = j.at("eval_episodes").get<int>();
    r.oasr = j.at("oasr").get<double>();
    r.success = j.at("success").get<double>();
    r.spl = j.at("spl").get<double>();
    r.end = j.at("end").get<std::string>();
    r.env_steps = j.at("env_steps").get<std::uint64_t>();
    r.wall_s = j.at("wall_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("run row: ") + e.what());
  }
  return r;
}

std::string runsCsv(const std::vector<RunRow>& rows) {
  std::ostringstream o;
  o.precision(9);
  o << "run_id,env,observation,algorithm,seed,ne,nce,converged,ar,ar_shaped,train_success,pptc,frv,eval_episodes,"
       "oasr,success,spl,end,env_steps,wall_s\n";
  for (const RunRow& r : rows) {
    o << r.run_id << ',' << r.env << ',' << r.observation << ',' << r.algorithm << ',' << r.seed << ',' << r.ne << ',';
    // A run that never converged has no NCE: "NE" (censored at ne), never a number it did not reach.
    if (r.trained) {
      o << (r.nce ? std::to_string(*r.nce) : std::string("NE")) << ',' << (r.nce ? 1 : 0) << ',' << r.ar << ','
        << r.ar_shaped << ',' << r.train_success << ',';
    } else {
      o << ",,,,,";
    }
    o << (r.pptc ? 1 : 0) << ',' << r.frv << ',' << r.eval_episodes << ',' << r.oasr << ',' << r.success << ',' << r.spl
      << ',' << r.end << ',' << r.env_steps << ',' << r.wall_s << '\n';
  }
  return o.str();
}

std::filesystem::path runFolder(const std::filesystem::path& out, const RunSpec& spec) {
  return out / "runs" / spec.id();
}

ExecutedRun executeRun(const RunSpec& spec, const std::filesystem::path& folder, const sweep::UnitStamp& stamp,
                       const StudyRunOptions& options, const RunProgress& progress) {
  const std::filesystem::path staging = sweep::stagingFolder(folder);
  ExecutedRun out;
  if (spec.isApf()) {
    std::filesystem::remove_all(staging);
    std::filesystem::create_directories(staging);
    out.rows = executeApf(spec, staging);
  } else {
    std::filesystem::create_directories(staging);
    try {
      out.rows = executeTraining(spec, staging, options, progress, out.resumed_from);
    } catch (const RunStopped&) {
      out.stopped = true;
      return out;
    }
  }
  nlohmann::json record = runRecord(spec, out.rows);
  stamp.addTo(record);
  core::writeFileAtomic(staging / kRunFile, record.dump(1) + "\n");
  sweep::commitUnitFolder(staging, folder);
  if (progress && spec.isApf()) progress(spec, 0, 0);
  return out;
}

std::optional<std::vector<RunRow>> loadRun(const RunSpec& spec, const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / kRunFile;
  if (!std::filesystem::is_regular_file(file)) return std::nullopt;
  std::ifstream in(file);
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.contains("version") || j.at("version") != kRunRecordVersion) return std::nullopt;
    if (j.at("spec") != spec.toJson()) return std::nullopt;
    std::vector<RunRow> rows;
    for (const auto& r : j.at("rows")) rows.push_back(RunRow::fromJson(r));
    return rows;
  } catch (const std::exception& e) {
    throw core::InputError(file.string(), "", std::string("not a finished run record: ") + e.what());
  }
}

sweep::SweepFingerprint studyFingerprint(const StudySpec& spec) {
  return sweep::SweepFingerprint::of("experiment", spec.toJson());
}

StudyRun runStudy(const StudySpec& spec, const std::filesystem::path& out, const StudyRunOptions& options,
                  const RunProgress& progress) {
  const std::vector<RunSpec> runs = expandRuns(spec);
  const sweep::SweepFingerprint sweep = studyFingerprint(spec);
  StudyRun result;
  for (std::size_t i : sweep::shardUnits(runs.size(), options.shard)) {
    const RunSpec& run = runs[i];
    const std::filesystem::path folder = runFolder(out, run);
    ++result.runs;
    std::optional<std::vector<RunRow>> rows = loadRun(run, folder);
    if (!rows) {
      result.stopped = result.stopped || core::stopRequested();
      if (result.stopped) continue;  // counted, not run
      const ExecutedRun done = executeRun(run, folder, {sweep, i, run.id(), options.shard}, options, progress);
      if (done.stopped) {
        result.stopped = true;
        continue;
      }
      ++result.executed;
      if (done.resumed_from >= 0) result.resumed.emplace_back(run.id(), done.resumed_from);
      rows = done.rows;
    }
    ++result.finished;
    result.rows.insert(result.rows.end(), rows->begin(), rows->end());
  }
  return result;
}

std::pair<StudySpec, std::vector<RunRow>> mergeStudy(const std::vector<std::filesystem::path>& dirs) {
  std::optional<StudySpec> spec;
  std::vector<RunSpec> runs;
  const std::vector<sweep::FoundUnit> units =
      sweep::collectSweep(dirs, "runs", kRunFile, [&](const sweep::SweepFingerprint& sweep) {
        if (sweep.command != "experiment")
          throw std::invalid_argument("the units are a '" + sweep.command + "' sweep, not an experiment");
        spec = StudySpec::fromJson(sweep.options);
        runs = expandRuns(*spec);
        std::vector<std::string> ids;
        for (const RunSpec& r : runs) ids.push_back(r.id());
        return ids;
      });
  std::vector<RunRow> rows;
  for (std::size_t i = 0; i < units.size(); ++i) {
    const std::filesystem::path file = units[i].folder / kRunFile;
    try {
      if (units[i].record.at("spec") != runs[i].toJson())
        throw std::invalid_argument("its spec is not the one the sweep lists as unit " + std::to_string(i));
      for (const auto& r : units[i].record.at("rows")) rows.push_back(RunRow::fromJson(r));
    } catch (const std::exception& e) {
      throw core::InputError(file.string(), "", e.what());
    }
  }
  return {*spec, rows};
}

std::vector<core::Cell> gridCellsAlong(const std::vector<core::Vec3>& polyline_m, const core::VoxelGrid& grid,
                                       core::Connectivity connectivity) {
  std::vector<core::Cell> visited;
  const double step_m = 0.05 * grid.cellSize();
  for (std::size_t i = 0; i < polyline_m.size(); ++i) {
    const core::Vec3& a = polyline_m[i];
    const core::Vec3 b = i + 1 < polyline_m.size() ? polyline_m[i + 1] : a;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
    for (int k = 0; k <= n; ++k) {
      const core::Cell c = grid.cellAt(a + (b - a) * (static_cast<double>(k) / n));
      if (visited.empty() || !(visited.back() == c)) visited.push_back(c);
    }
  }
  if (visited.empty()) return visited;
  // From each cell, the farthest later cell that one legal move reaches; else the next one.
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  const std::vector<core::Move>& moves = core::movesFor(connectivity);
  const auto legalMove = [&](const core::Cell& from, const core::Cell& to) -> const core::Move* {
    for (const core::Move& m : moves) {
      if (from.x + m.dx == to.x && from.y + m.dy == to.y && from.z + m.dz == to.z)
        return core::moveLegal(from, m, blocked) ? &m : nullptr;
    }
    return nullptr;
  };
  std::vector<core::Cell> cells = {visited.front()};
  std::size_t i = 0;
  while (i + 1 < visited.size()) {
    std::size_t next = i + 1;
    for (std::size_t j = i + 1; j < visited.size(); ++j) {
      const core::Cell& a = visited[i];
      const core::Cell& b = visited[j];
      if (std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)}) > 1) break;
      if (legalMove(a, b)) next = j;
    }
    cells.push_back(visited[next]);
    i = next;
  }
  return cells;
}

ApfEpisode scoreApf(const rl::EpisodeMap& map, const rl::EnvSettings& env, std::uint64_t seed) {
  baselines::ApfSettings settings;
  settings.prune = false;
  settings.seed = seed;
  settings.connectivity = map.connectivity;
  baselines::ApfPlanner apf(settings);
  const core::World& world = *map.world;
  const core::PlanResult plan = apf.plan(world, {map.start, map.goal, map.start_time_s});
  ApfEpisode out;
  out.status = plan.status;
  rl::ObservationSettings window_settings = env.observation;
  const rl::WindowSpec window(map.connectivity, window_settings, env.hover);
  rl::GridEnv grid_env(env, window);
  grid_env.reset(std::make_shared<const rl::EpisodeMap>(map));
  const std::vector<core::Cell> cells = gridCellsAlong(plan.waypoints_m, world.grid(), map.connectivity);
  for (std::size_t k = 1; k < cells.size() && !grid_env.done(); ++k) {
    const core::Cell& from = grid_env.agent();
    const core::Cell& to = cells[k];
    int action = -1;
    for (int a = 0; a < window.actionCount(); ++a) {
      const core::Move& m = window.actionMove(a);
      if (from.x + m.dx == to.x && from.y + m.dy == to.y && from.z + m.dz == to.z) action = a;
    }
    if (action < 0) break;  // not a grid move (cannot happen for a trace of adjacent cells)
    grid_env.step(action);
  }
  out.end = grid_env.done() ? grid_env.lastEvent() : rl::StepEvent::None;
  out.episode_return = grid_env.episodeReturn();
  out.task_return = grid_env.taskReturn();
  out.steps = grid_env.steps();
  out.length_cells = grid_env.lengthCells();
  return out;
}

}  // namespace gmaponet::study
