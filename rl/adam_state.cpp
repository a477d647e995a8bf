#include "rl/adam_state.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gmaponet::rl {

namespace {

constexpr const char* kAdamStateFormat = "adam-by-parameter-index-1";

std::vector<torch::Tensor> parametersInOrder(const torch::optim::Adam& adam) {
  std::vector<torch::Tensor> out;
  for (const auto& group : adam.param_groups()) {
    for (const auto& p : group.params()) out.push_back(p);
  }
  return out;
}

// The key LibTorch's optimisers use for a parameter's state.
std::string stateKey(const torch::Tensor& p) {
  return c10::guts::to_string(p.unsafeGetTensorImpl());
}

std::string entry(std::size_t index, const char* field) {
  return "p" + std::to_string(index) + "/" + field;
}

}  // namespace

void saveAdamState(const torch::optim::Adam& adam, torch::serialize::OutputArchive& archive) {
  const std::vector<torch::Tensor> params = parametersInOrder(adam);
  archive.write("format", c10::IValue(std::string(kAdamStateFormat)));
  archive.write("parameters", c10::IValue(static_cast<std::int64_t>(params.size())));
  for (std::size_t k = 0; k < params.size(); ++k) {
    const auto it = adam.state().find(stateKey(params[k]));
    if (it == adam.state().end()) continue;  // no step taken with a gradient for it yet
    const auto& s = static_cast<const torch::optim::AdamParamState&>(*it->second);
    archive.write(entry(k, "step"), c10::IValue(s.step()));
    archive.write(entry(k, "exp_avg"), s.exp_avg(), /*is_buffer=*/true);
    archive.write(entry(k, "exp_avg_sq"), s.exp_avg_sq(), /*is_buffer=*/true);
    if (s.max_exp_avg_sq().defined()) archive.write(entry(k, "max_exp_avg_sq"), s.max_exp_avg_sq(), true);
  }
}

void loadAdamState(torch::optim::Adam& adam, torch::serialize::InputArchive& archive) {
  c10::IValue format;
  if (!archive.try_read("format", format)) {
    adam.load(archive);  // written by Adam::save
    return;
  }
  if (!format.isString() || format.toStringRef() != kAdamStateFormat) {
    throw std::runtime_error("unknown optimiser state format");
  }
  const std::vector<torch::Tensor> params = parametersInOrder(adam);
  c10::IValue count;
  archive.read("parameters", count);
  if (!count.isInt() || count.toInt() != static_cast<std::int64_t>(params.size())) {
    const std::string saved = count.isInt() ? std::to_string(count.toInt()) : std::string("?");
    throw std::runtime_error("the optimiser state has " + saved + " parameters, the network " +
                             std::to_string(params.size()));
  }
  adam.state().clear();
  for (std::size_t k = 0; k < params.size(); ++k) {
    c10::IValue step;
    if (!archive.try_read(entry(k, "step"), step)) continue;
    auto s = std::make_unique<torch::optim::AdamParamState>();
    s->step(step.toInt());
    torch::Tensor exp_avg;
    torch::Tensor exp_avg_sq;
    torch::Tensor max_exp_avg_sq;
    archive.read(entry(k, "exp_avg"), exp_avg, true);
    archive.read(entry(k, "exp_avg_sq"), exp_avg_sq, true);
    if (!exp_avg.sizes().equals(params[k].sizes()) || !exp_avg_sq.sizes().equals(params[k].sizes())) {
      throw std::runtime_error("the optimiser state of parameter " + std::to_string(k) + " has another shape");
    }
    s->exp_avg(exp_avg);
    s->exp_avg_sq(exp_avg_sq);
    if (archive.try_read(entry(k, "max_exp_avg_sq"), max_exp_avg_sq, true)) s->max_exp_avg_sq(max_exp_avg_sq);
    adam.state()[stateKey(params[k])] = std::move(s);
  }
}

}  // namespace gmaponet::rl
