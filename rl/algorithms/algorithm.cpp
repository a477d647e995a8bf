#include "rl/algorithms/algorithm.hpp"

#include "rl/trainer.hpp"

namespace gmaponet::rl {

ActionRule Algorithm::actionRule(int /*episodes_done*/) const {
  return sampleRule();
}

void Algorithm::appendParameterBytes(std::vector<TensorBytes>& /*out*/) const {}

void appendModuleBytes(const std::string& prefix, const torch::nn::Module& module, std::vector<TensorBytes>& out) {
  for (const auto& item : module.named_parameters()) {
    const torch::Tensor t = item.value().detach().to(torch::kFloat32).contiguous();
    out.push_back({prefix + item.key(), std::string(static_cast<const char*>(t.data_ptr()),
                                                    static_cast<std::size_t>(t.numel()) * sizeof(float))});
  }
}

}  // namespace gmaponet::rl
