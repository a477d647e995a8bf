#pragma once
/// @file Adam's state in a checkpoint under stable keys. Internal to rl/ (torch types).
///
/// LibTorch 1.13's Adam::save keys each parameter's moments by the address of its TensorImpl (and
/// writes them in the order of a hash map over those addresses), so two runs of one seed wrote
/// different policy.pt bytes. These functions key the moments by the parameter's position in the
/// optimiser's parameter groups instead; the learning-rate options are not stored (the trainer's
/// settings rebuild them).

#include <torch/optim/adam.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

namespace gmaponet::rl {

/// Writes "format", "parameters" and, per parameter k that has a state, "p<k>/step",
/// "p<k>/exp_avg", "p<k>/exp_avg_sq" (and "p<k>/max_exp_avg_sq" with amsgrad).
void saveAdamState(const torch::optim::Adam& adam, torch::serialize::OutputArchive& archive);

/// Reads what saveAdamState wrote, or the archive of Adam::save (checkpoints written before).
/// Throws std::runtime_error when the archive does not fit the optimiser's parameters.
void loadAdamState(torch::optim::Adam& adam, torch::serialize::InputArchive& archive);

}  // namespace gmaponet::rl
