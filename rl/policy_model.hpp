#pragma once
/// @file The network behind a Policy, shared by the trainer and inference. Internal (torch).

#include <memory>
#include <string>

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "rl/networks.hpp"
#include "rl/observation.hpp"
#include "rl/policy_config.hpp"

namespace gmaponet::rl {

struct PolicyModel {
  PolicyConfig config;
  std::unique_ptr<WindowSpec> window;
  PolicyNet net{nullptr};

  /// Builds a freshly initialised network (torch's global seed decides the weights).
  explicit PolicyModel(PolicyConfig c);
};

/// Checkpoint keys and format tag.
inline constexpr const char* kFormatKey = "format";
inline constexpr const char* kFormatTag = "gmaponet-policy-1";
inline constexpr const char* kConfigKey = "config";
inline constexpr const char* kPolicyKey = "policy";
inline constexpr const char* kTrainerKey = "trainer";
inline constexpr const char* kValueKey = "value";
inline constexpr const char* kPolicyOptimKey = "policy_optim";
inline constexpr const char* kValueOptimKey = "value_optim";

/// Reads a string entry; throws std::runtime_error when it is missing or not a string.
std::string readString(torch::serialize::InputArchive& archive, const std::string& key);

/// Tensors over a batch of observations, filled row by row by GridEnv::observe.
struct ObservationBatch {
  ObservationBatch(const WindowSpec& window, int rows);
  ObservationView row(int r);
  /// The first `rows` rows as tensors (views of the buffers, valid until the next fill).
  torch::Tensor nodes(int rows);
  torch::Tensor valid(int rows);
  torch::Tensor global(int rows);
  torch::Tensor mask(int rows);

  int n;
  int a;
  std::vector<float> nodes_;
  std::vector<float> valid_;
  std::vector<float> global_;
  std::vector<std::uint8_t> mask_;
};

}  // namespace gmaponet::rl
