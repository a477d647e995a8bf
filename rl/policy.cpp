#include "rl/policy.hpp"

#include <chrono>
#include <random>
#include <stdexcept>

#include <torch/utils.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/grid_moves.hpp"
#include "core/reachability.hpp"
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

const WindowSpec& Policy::window() const {
  return *model_->window;
}

std::vector<float> Policy::logits(const ObservationView& observation) const {
  torch::NoGradGuard no_grad;
  const WindowSpec& w = *model_->window;
  const std::int64_t n = w.nodeCount();
  // Views of the caller's arrays (read only: the network does not write its inputs).
  const torch::Tensor nodes = torch::from_blob(observation.nodes, {1, n, kNodeFeatures}, torch::kFloat32);
  const torch::Tensor valid = torch::from_blob(observation.node_valid, {1, n}, torch::kFloat32);
  const torch::Tensor global = torch::from_blob(observation.global, {1, kGlobalFeatures}, torch::kFloat32);
  const torch::Tensor mask =
      torch::from_blob(observation.action_mask, {1, w.actionCount()}, torch::kUInt8).to(torch::kBool);
  const torch::Tensor out = model_->net->forward(nodes, valid, global, mask).contiguous();
  const float* row = out.data_ptr<float>();
  return std::vector<float>(row, row + w.actionCount());
}

int Policy::act(const ObservationView& observation) const {
  const std::vector<float> l = logits(observation);
  return greedyChoice(l.data(), static_cast<int>(l.size()));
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

PolicyDecision Policy::decide(const DecisionState& state, core::MoverTimeline& movers,
                              const RolloutOptions& options) const {
  const PolicyConfig& config = model_->config;
  const core::VoxelGrid& grid = state.world->grid();
  if (grid.is2D() != core::isPlanar(config.connectivity)) {
    throw std::invalid_argument("the policy was trained for " +
                                std::string(core::isPlanar(config.connectivity) ? "2D" : "3D") + " maps");
  }
  torch::NoGradGuard no_grad;
  ObservationBatch batch(*model_->window, 1);
  const ObservationSettings& obs = config.env.observation;
  if (obs.mode == ObservationMode::Paper) {
    buildPaperObservation(*model_->window, *state.world, movers, state.agent, state.goal, state.step,
                          state.start_time_s, obs.sensor_range_cells, config.env.mask_static, batch.row(0));
  } else {
    if (state.field == nullptr)
      throw std::invalid_argument("Policy::decide: the full observation needs a geodesic field");
    buildObservation(*model_->window, *state.world, *state.field, movers, state.agent, state.goal, state.step,
                     state.start_time_s, config.env.maxStepsFor(grid), config.env.mask_static, batch.row(0));
  }
  // The shield's check, made directly: a statically legal move that collides with a mover now.
  const double t_now = state.start_time_s + state.step * state.world->timeStep();
  const auto blocked = [&](const core::Cell& c) { return grid.occupied(c); };
  const auto hits_mover = [&](int a) {
    const core::Move& m = model_->window->actionMove(a);
    return core::moveLegal(state.agent, m, blocked) && core::moveCollidesWithMovers(movers, state.agent, m, t_now);
  };
  PolicyDecision d;
  const auto t0 = std::chrono::steady_clock::now();
  const torch::Tensor logits =
      model_->net->forward(batch.nodes(1), batch.valid(1), batch.global(1), batch.mask(1)).contiguous();
  const float* row = logits.data_ptr<float>();
  const int actions = model_->window->actionCount();
  if (options.shield) {
    const ActionChoice c = shieldedChoice(row, batch.row(0).action_mask, actions, hits_mover);
    d.action = c.action;
    d.shield_override = c.overridden;
  } else {
    d.action = greedyChoice(row, actions);
  }
  d.decision_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  d.move = model_->window->actionMove(d.action);
  return d;
}

}  // namespace gmaponet::rl
