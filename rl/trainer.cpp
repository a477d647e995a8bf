#include "rl/trainer.hpp"

#include <chrono>
#include <random>
#include <sstream>
#include <stdexcept>

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <torch/utils.h>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "rl/algorithms/algorithm.hpp"
#include "rl/policy_model.hpp"
#include "rl/rollout.hpp"

namespace gmaponet::rl {

TrainerSettings TrainerSettings::preset(const std::string& name) {
  const Preset& p = rl::preset(name);
  TrainerSettings s;
  s.method = p.method;
  s.network.encoder = p.encoder;
  return s;
}

std::string TrainerSettings::algorithmName() const {
  return rl::algorithmName(method, network.encoder);
}

double TrainerSettings::discount() const {
  switch (method) {
    case Method::Grpo:
      return grpo.discount;
    case Method::GroupGrpo:
      return 1.0;
    case Method::Ppo:
      return ppo.discount;
    case Method::Trpo:
      return trpo.discount;
    case Method::A3c:
      return a3c.discount;
    case Method::Dqn:
      return dqn.discount;
  }
  return 1.0;
}

void TrainerSettings::validate() const {
  network.validate();
  env.validate();
  switch (method) {
    case Method::Grpo:
      grpo.validate();
      break;
    case Method::GroupGrpo:
      group_grpo.validate();
      if (episodes_per_update < group_grpo.group_size) {
        throw std::invalid_argument("trainer.episodes_per_update must be >= group_grpo.group_size for group GRPO");
      }
      break;
    case Method::Ppo:
      ppo.validate();
      break;
    case Method::Trpo:
      trpo.validate();
      break;
    case Method::A3c:
      a3c.validate();
      break;
    case Method::Dqn:
      dqn.validate();
      break;
  }
  if (episodes_per_update < 1) throw std::invalid_argument("trainer.episodes_per_update must be >= 1");
}

namespace {

// The method's own settings in the checkpoint, under its name.
nlohmann::json methodJson(const TrainerSettings& s) {
  switch (s.method) {
    case Method::Grpo:
      return settingsToJson(s.grpo);
    case Method::GroupGrpo:
      return settingsToJson(s.group_grpo);
    case Method::Ppo:
      return settingsToJson(s.ppo);
    case Method::Trpo:
      return settingsToJson(s.trpo);
    case Method::A3c:
      return settingsToJson(s.a3c);
    case Method::Dqn:
      return settingsToJson(s.dqn);
  }
  return {};
}

void readMethodSettings(const nlohmann::json& j, TrainerSettings& s) {
  switch (s.method) {
    case Method::Grpo:
      return settingsFromJson(j, s.grpo);
    case Method::GroupGrpo:
      return settingsFromJson(j, s.group_grpo);
    case Method::Ppo:
      return settingsFromJson(j, s.ppo);
    case Method::Trpo:
      return settingsFromJson(j, s.trpo);
    case Method::A3c:
      return settingsFromJson(j, s.a3c);
    case Method::Dqn:
      return settingsFromJson(j, s.dqn);
  }
}

nlohmann::json settingsJson(const TrainerSettings& s, const PolicyConfig& config) {
  return {{"algo", s.algorithmName()},
          {"method", toString(s.method)},
          {"network", config.toJson().at("network")},
          {"env", toJson(s.env)},
          {toString(s.method), methodJson(s)},
          {"episodes_per_update", s.episodes_per_update},
          {"seed", s.seed}};
}

// The trainer's settings from a checkpoint; `network` comes from the policy's config. Checkpoints
// written before the methods had settings of their own (no "method" entry) name a preset in "algo",
// keep every shared field in one "grpo" block (with "variant": paper or group) and TRPO's, A3C's
// and DQN's own fields in blocks of those names (absent before those methods existed).
TrainerSettings trainerSettingsFromJson(const nlohmann::json& sj, const NetworkSettings& network) {
  TrainerSettings s;
  if (sj.contains("method")) {
    s.method = parseMethod(sj.at("method").get<std::string>());
    readMethodSettings(sj.at(toString(s.method)), s);
  } else {
    const nlohmann::json& shared = sj.at("grpo");
    s.method = preset(sj.at("algo").get<std::string>()).method;
    if (s.method == Method::Grpo && shared.at("variant").get<std::string>() == "group") s.method = Method::GroupGrpo;
    nlohmann::json merged = shared;
    const std::string own = toString(s.method);
    if (sj.contains(own) && own != "grpo") merged.update(sj.at(own));
    readMethodSettings(merged, s);
  }
  s.network = network;
  s.env = envSettingsFromJson(sj.at("env"));
  s.episodes_per_update = sj.at("episodes_per_update").get<int>();
  s.seed = sj.at("seed").get<std::uint64_t>();
  return s;
}

}  // namespace

nlohmann::json toJson(const TrainerSettings& settings) {
  PolicyConfig config;
  config.network = settings.network;
  return settingsJson(settings, config);
}

struct Trainer::Impl {
  TrainerSettings settings;
  EpisodeSource source;
  std::unique_ptr<EpisodeMaps> maps;
  std::shared_ptr<PolicyModel> model;
  std::unique_ptr<RolloutCollector> collector;
  std::unique_ptr<Algorithm> algorithm;
  std::mt19937_64 rng;
  std::vector<EpisodeRecord> records;
  int trained = 0;          // episodes the updates have learned from: where the next batch starts
  UpdateStats last_update;  // of the latest update (the loss columns of the episodes collected after it)
  std::uint64_t env_steps = 0;
  double wall_s = 0.0;
  double collect_s = 0.0;  // this process only (not checkpointed)
  double update_s = 0.0;
  nlohmann::json run_options;  // the command's own options, kept verbatim (Trainer::runOptions)

  Impl(TrainerSettings s, EpisodeSource src) : settings(std::move(s)), source(std::move(src)) {
    // The shaping's γ must be the discount of the return it is summed into, or the potentials do not
    // telescope.
    settings.env.reward.discount = settings.discount();
    settings.validate();
    maps = std::make_unique<EpisodeMaps>(source, settings.env);
    torch::set_num_threads(1);  // tiny networks run faster on one thread than split across cores
    torch::manual_seed(settings.seed);
    PolicyConfig config;
    config.algo = settings.algorithmName();
    config.network = settings.network;
    config.env = settings.env;
    config.connectivity = maps->connectivity();
    model = std::make_shared<PolicyModel>(config);
    collector = std::make_unique<RolloutCollector>(*model, settings.env);
    AlgorithmContext context;
    context.model = model;
    context.rng = &rng;
    context.reenact = [this](std::uint64_t map_index, const std::vector<std::int64_t>& actions) {
      return collector->reenact(maps->map(settings.seed, MapStream::Training, map_index), actions);
    };
    algorithm = makeAlgorithm(settings, context);
    rng.seed(settings.seed ^ 0x5eedULL);
  }
};

Trainer::Trainer(TrainerSettings settings, EpisodeSource source)
    : impl_(std::make_unique<Impl>(std::move(settings), std::move(source))) {}
Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;
Trainer::Trainer(Trainer&&) noexcept = default;
Trainer& Trainer::operator=(Trainer&&) noexcept = default;

void Trainer::train(int total_episodes, const UpdateCallback& after_update, const StopPredicate& stop) {
  Impl& m = *impl_;
  const int batch = m.settings.episodes_per_update;
  while (static_cast<int>(m.records.size()) < total_episodes && !(stop && stop())) {
    const auto t0 = std::chrono::steady_clock::now();
    const int done = static_cast<int>(m.records.size());
    // Every batch has `batch` episodes and starts where the updates so far end (m.trained). A call
    // that stops inside a batch records the batch's first episodes, makes no update and rewinds the
    // generator to the batch's start; the next call (or a resumed run) collects the same batch again
    // and records on from there. So train(n) is a prefix of train(n') for every n < n'.
    const int first = m.trained;
    const int end = std::min(first + batch, total_episodes);
    const bool complete = end == first + batch;
    const std::mt19937_64 rng_at_start = m.rng;
    std::vector<std::uint64_t> map_index(static_cast<std::size_t>(batch));
    std::vector<std::shared_ptr<const EpisodeMap>> batch_maps;
    for (int i = 0; i < batch; ++i) {
      map_index[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(first + m.algorithm->mapSlot(i));
      batch_maps.push_back(m.maps->map(m.settings.seed, MapStream::Training, map_index[static_cast<std::size_t>(i)]));
    }
    std::vector<EpisodeData> data =
        m.collector->collect(batch_maps, m.algorithm->actionRule(first), m.rng, Recording::Training);
    for (int i = 0; i < batch; ++i)
      data[static_cast<std::size_t>(i)].map_index = map_index[static_cast<std::size_t>(i)];
    for (int e = first; e < done; ++e) {
      const EpisodeData& d = data[static_cast<std::size_t>(e - first)];
      const EpisodeRecord& r = m.records[static_cast<std::size_t>(e)];
      if (d.steps != r.steps || d.episode_return != r.episode_return) {
        throw std::logic_error("Trainer: episode " + std::to_string(e + 1) +
                               " collected again differs from its record (the collection is not deterministic)");
      }
    }
    const UpdateStats before = m.last_update;  // the loss columns: the update that made the policy run
    const auto t1 = std::chrono::steady_clock::now();
    if (complete) {
      m.last_update = m.algorithm->update(data);
      m.trained = first + batch;
    } else {
      m.rng = rng_at_start;
    }
    m.collect_s += std::chrono::duration<double>(t1 - t0).count();
    m.update_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::vector<EpisodeRecord> fresh;
    for (int e = done; e < end; ++e) {
      const EpisodeData& d = data[static_cast<std::size_t>(e - first)];
      m.env_steps += static_cast<std::uint64_t>(d.steps);
      EpisodeRecord r;
      r.episode = e + 1;
      r.episode_return = d.episode_return;
      r.task_return = d.task_return;
      r.success = d.end == StepEvent::Goal;
      r.collision = isCollision(d.end);
      r.steps = d.steps;
      r.policy_loss = before.policy_loss;
      r.value_loss = before.value_loss;
      r.kl = before.kl;
      r.rollback = before.rollback;
      fresh.push_back(r);
    }
    m.records.insert(m.records.end(), fresh.begin(), fresh.end());
    m.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (after_update) after_update(fresh);
  }
}

void Trainer::save(const std::filesystem::path& file) const {
  core::writeFileAtomic(file, checkpointBytes());
}

std::string Trainer::checkpointBytes() const {
  const Impl& m = *impl_;
  torch::serialize::OutputArchive archive;
  archive.write(kFormatKey, c10::IValue(std::string(kFormatTag)));
  archive.write(kConfigKey, c10::IValue(m.model->config.toJson().dump()));
  torch::serialize::OutputArchive policy;
  m.model->net->save(policy);
  archive.write(kPolicyKey, policy);
  m.algorithm->save(archive);
  std::ostringstream rng_state;
  rng_state << m.rng;
  const nlohmann::json state = {{"settings", settingsJson(m.settings, m.model->config)},
                                {"source", m.source.toJson()},
                                {"env_steps", m.env_steps},
                                {"trained", m.trained},
                                {"last_update",
                                 {{"policy_loss", m.last_update.policy_loss},
                                  {"value_loss", m.last_update.value_loss},
                                  {"kl", m.last_update.kl},
                                  {"rollback", m.last_update.rollback}}},
                                {"rng", rng_state.str()},
                                {"records", toJson(m.records)},
                                {"run_options", m.run_options}};
  archive.write(kTrainerKey, c10::IValue(state.dump()));
  std::ostringstream bytes;
  archive.save_to(bytes);
  return bytes.str();
}

Trainer Trainer::resume(const std::filesystem::path& checkpoint) {
  if (!std::filesystem::is_regular_file(checkpoint)) {
    throw core::InputError(checkpoint.string(), "", "no checkpoint to resume from");
  }
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(checkpoint.string());
    if (readString(archive, kFormatKey) != kFormatTag) throw std::runtime_error("not a gmaponet checkpoint");
    const nlohmann::json state = nlohmann::json::parse(readString(archive, kTrainerKey));
    const PolicyConfig pc = PolicyConfig::fromJson(nlohmann::json::parse(readString(archive, kConfigKey)));
    auto impl = std::make_unique<Impl>(trainerSettingsFromJson(state.at("settings"), pc.network),
                                       EpisodeSource::fromJson(state.at("source")));
    torch::serialize::InputArchive policy;
    archive.read(kPolicyKey, policy);
    impl->model->net->load(policy);
    impl->algorithm->load(archive);
    impl->env_steps = state.at("env_steps").get<std::uint64_t>();
    // Checkpoints written before they were byte-reproducible also held the wall time so far.
    if (state.contains("wall_s")) impl->wall_s = state.at("wall_s").get<double>();
    std::istringstream rng_state(state.at("rng").get<std::string>());
    rng_state >> impl->rng;
    impl->records = recordsFromJson(state.at("records"));
    if (state.contains("run_options")) impl->run_options = state.at("run_options");
    if (state.contains("trained")) {
      impl->trained = state.at("trained").get<int>();
      const nlohmann::json& u = state.at("last_update");
      impl->last_update.policy_loss = u.at("policy_loss").get<double>();
      impl->last_update.value_loss = u.at("value_loss").get<double>();
      impl->last_update.kl = u.at("kl").get<double>();
      impl->last_update.rollback = u.at("rollback").get<bool>();
    } else if (!impl->records.empty()) {
      // Written before batches were kept whole: every recorded episode had been trained on, and the
      // last record carries the stats of the last update.
      impl->trained = static_cast<int>(impl->records.size());
      const EpisodeRecord& r = impl->records.back();
      impl->last_update = {r.policy_loss, r.value_loss, r.kl, r.rollback};
    }
    if (impl->trained < 0 || impl->trained > static_cast<int>(impl->records.size()) ||
        static_cast<int>(impl->records.size()) - impl->trained >= impl->settings.episodes_per_update) {
      throw std::runtime_error("trainer.trained does not fit the records");
    }
    return Trainer(std::move(impl));
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw core::InputError(checkpoint.string(), "", std::string("cannot resume from this checkpoint: ") + e.what());
  }
}

Policy Trainer::policy() const {
  return Policy(impl_->model);
}
Policy Trainer::targetPolicy() const {
  const std::shared_ptr<PolicyModel> target = dqnTarget(*impl_->algorithm);
  if (!target) throw std::logic_error("only a dqn trainer has a target network");
  return Policy(target);
}
std::uint64_t Trainer::gradientSteps() const {
  return dqnGradientSteps(*impl_->algorithm);
}
std::vector<TensorBytes> Trainer::parameterBytes() const {
  std::vector<TensorBytes> out;
  appendModuleBytes("policy/", *impl_->model->net, out);
  impl_->algorithm->appendParameterBytes(out);
  return out;
}
void Trainer::setRunOptions(nlohmann::json options) {
  impl_->run_options = std::move(options);
}
const nlohmann::json& Trainer::runOptions() const {
  return impl_->run_options;
}
const std::vector<EpisodeRecord>& Trainer::records() const {
  return impl_->records;
}
int Trainer::episodes() const {
  return static_cast<int>(impl_->records.size());
}
std::uint64_t Trainer::envSteps() const {
  return impl_->env_steps;
}
double Trainer::wallSeconds() const {
  return impl_->wall_s;
}
double Trainer::rolloutSeconds() const {
  return impl_->collect_s;
}
double Trainer::updateSeconds() const {
  return impl_->update_s;
}
const TrainerSettings& Trainer::settings() const {
  return impl_->settings;
}
const EpisodeSource& Trainer::source() const {
  return impl_->source;
}
ReplayedEpisode Trainer::replay(std::uint64_t map_index, const std::vector<std::int64_t>& actions) const {
  const Impl& m = *impl_;
  EpisodeData d = m.collector->reenact(m.maps->map(m.settings.seed, MapStream::Training, map_index), actions);
  ReplayedEpisode r;
  r.nodes = std::move(d.nodes);
  r.valid = std::move(d.valid);
  r.global = std::move(d.global);
  r.mask = std::move(d.mask);
  r.rewards = std::move(d.rewards);
  r.steps = d.steps;
  r.end = d.end;
  return r;
}

const EpisodeMaps& Trainer::maps() const {
  return *impl_->maps;
}

}  // namespace gmaponet::rl
