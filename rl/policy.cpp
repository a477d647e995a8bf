#include "rl/policy.hpp"

#include <random>
#include <stdexcept>

#include <torch/utils.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "rl/policy_model.hpp"
#include "rl/rollout.hpp"

namespace gmaponet::rl {

PolicyModel::PolicyModel(PolicyConfig c) : config(std::move(c)) {
  config.network.validate();
  window = std::make_unique<WindowSpec>(config.connectivity, config.env.observation, config.env.hover);
  net = PolicyNet(config.network, *window);
}

std::string readString(torch::serialize::InputArchive& archive, const std::string& key) {
  c10::IValue v;
  if (!archive.try_read(key, v) || !v.isString()) throw std::runtime_error("missing entry '" + key + "'");
  return v.toStringRef();
}

ObservationBatch::ObservationBatch(const WindowSpec& window, int rows)
    : n(window.nodeCount()),
      a(window.actionCount()),
      nodes_(static_cast<std::size_t>(rows) * n * kNodeFeatures),
      valid_(static_cast<std::size_t>(rows) * n),
      global_(static_cast<std::size_t>(rows) * kGlobalFeatures),
      mask_(static_cast<std::size_t>(rows) * a) {}

ObservationView ObservationBatch::row(int r) {
  const auto rr = static_cast<std::size_t>(r);
  return {nodes_.data() + rr * n * kNodeFeatures, valid_.data() + rr * n, global_.data() + rr * kGlobalFeatures,
          mask_.data() + rr * a};
}

torch::Tensor ObservationBatch::nodes(int rows) {
  return torch::from_blob(nodes_.data(), {rows, n, kNodeFeatures}, torch::kFloat32);
}
torch::Tensor ObservationBatch::valid(int rows) {
  return torch::from_blob(valid_.data(), {rows, n}, torch::kFloat32);
}
torch::Tensor ObservationBatch::global(int rows) {
  return torch::from_blob(global_.data(), {rows, kGlobalFeatures}, torch::kFloat32);
}
torch::Tensor ObservationBatch::mask(int rows) {
  return torch::from_blob(mask_.data(), {rows, a}, torch::kUInt8).to(torch::kBool);
}

Policy::Policy(std::shared_ptr<PolicyModel> model) : model_(std::move(model)) {}

Policy Policy::load(const std::filesystem::path& path) {
  // A folder (existing or not) means its policy.pt; only a path naming a .pt file is taken as is.
  const bool names_file = std::filesystem::is_regular_file(path) || path.extension() == ".pt";
  const std::filesystem::path file = names_file ? path : path / kPolicyFile;
  if (!std::filesystem::is_regular_file(file)) {
    throw core::InputError(file.string(), "", "no policy checkpoint here (train one with `gmaponet train --out DIR`)");
  }
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(file.string());
    if (readString(archive, kFormatKey) != kFormatTag) throw std::runtime_error("not a gmaponet policy checkpoint");
    auto model =
        std::make_shared<PolicyModel>(PolicyConfig::fromJson(nlohmann::json::parse(readString(archive, kConfigKey))));
    torch::serialize::InputArchive weights;
    archive.read(kPolicyKey, weights);
    model->net->load(weights);
    model->net->eval();
    torch::set_num_threads(1);  // tiny networks run faster on one thread than split across cores
    return Policy(std::move(model));
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw core::InputError(file.string(), "", std::string("cannot read the policy: ") + e.what());
  }
}

const PolicyConfig& Policy::config() const {
  return model_->config;
}

std::int64_t Policy::parameterCount() const {
  std::int64_t n = 0;
  for (const auto& p : model_->net->parameters()) n += p.numel();
  return n;
}

PolicyRollout Policy::rollout(std::shared_ptr<const EpisodeMap> map, const RolloutOptions& options) const {
  const RolloutCollector collector(*model_, model_->config.env);
  std::mt19937_64 unused;  // the greedy rules draw nothing
  const EpisodeData d =
      collector.collect({std::move(map)}, options.shield ? shieldRule() : greedyRule(), unused, Recording::Outcome)[0];
  PolicyRollout out;
  out.end = d.end;
  out.cells = d.cells;
  out.length_cells = d.length_cells;
  out.steps = d.steps;
  out.episode_return = d.episode_return;
  out.task_return = d.task_return;
  out.decision_ms = d.decision_ms;
  out.shield_overrides = d.overrides;
  return out;
}

}  // namespace gmaponet::rl
