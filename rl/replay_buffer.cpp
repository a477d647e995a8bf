#include "rl/replay_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace gmaponet::rl {

ReplayBuffer::ReplayBuffer(int capacity, int observation_floats, int actions)
    : capacity_(capacity), width_(observation_floats), action_count_(actions) {
  if (capacity < 1) throw std::invalid_argument("replay.capacity must be >= 1");
  if (observation_floats < 1) throw std::invalid_argument("replay.observation_floats must be >= 1");
  if (actions < 1) throw std::invalid_argument("replay.actions must be >= 1");
  const auto c = static_cast<std::size_t>(capacity);
  obs_.resize(c * static_cast<std::size_t>(width_));
  next_obs_.resize(obs_.size());
  mask_.resize(c * static_cast<std::size_t>(action_count_));
  next_mask_.resize(mask_.size());
  actions_.resize(c);
  rewards_.resize(c);
  done_.resize(c);
}

void ReplayBuffer::push(const float* observation, const std::uint8_t* mask, int action, float reward,
                        const float* next_observation, const std::uint8_t* next_mask, bool done) {
  const auto s = static_cast<std::size_t>(next_);
  const auto w = static_cast<std::size_t>(width_);
  const auto a = static_cast<std::size_t>(action_count_);
  std::copy(observation, observation + w, obs_.begin() + static_cast<std::ptrdiff_t>(s * w));
  std::copy(next_observation, next_observation + w, next_obs_.begin() + static_cast<std::ptrdiff_t>(s * w));
  std::copy(mask, mask + a, mask_.begin() + static_cast<std::ptrdiff_t>(s * a));
  std::copy(next_mask, next_mask + a, next_mask_.begin() + static_cast<std::ptrdiff_t>(s * a));
  actions_[s] = action;
  rewards_[s] = reward;
  done_[s] = done ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  ++pushed_;
}

void ReplayBuffer::continueAfter(std::uint64_t pushed_before) {
  if (pushed_ != 0) throw std::logic_error("replay: continueAfter needs an empty buffer");
  pushed_ = pushed_before;
  next_ = static_cast<int>(pushed_before % static_cast<std::uint64_t>(capacity_));
}

namespace {

// FNV-1a over 64-bit words (and the trailing bytes), fast enough for a full replay.
std::uint64_t mix(std::uint64_t h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t k = 0;
  for (; k + 8 <= bytes; k += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + k, 8);
    h = (h ^ w) * 0x100000001b3ULL;
  }
  for (; k < bytes; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;
  return h;
}

}  // namespace

std::uint64_t ReplayBuffer::fingerprint() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto n = static_cast<std::size_t>(size_);
  const auto w = static_cast<std::size_t>(width_) * sizeof(float);
  const auto a = static_cast<std::size_t>(action_count_);
  h = mix(h, obs_.data(), n * w);
  h = mix(h, next_obs_.data(), n * w);
  h = mix(h, mask_.data(), n * a);
  h = mix(h, next_mask_.data(), n * a);
  h = mix(h, actions_.data(), n * sizeof(int));
  h = mix(h, rewards_.data(), n * sizeof(float));
  return mix(h, done_.data(), n);
}

std::vector<int> ReplayBuffer::sample(int count, std::mt19937_64& rng) const {
  if (size_ < 1) throw std::invalid_argument("replay: cannot sample from an empty buffer");
  std::uniform_int_distribution<int> slot(0, size_ - 1);
  std::vector<int> out(static_cast<std::size_t>(count));
  for (int& s : out) s = slot(rng);
  return out;
}

const float* ReplayBuffer::observation(int slot) const {
  return obs_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(width_);
}
const float* ReplayBuffer::nextObservation(int slot) const {
  return next_obs_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(width_);
}
const std::uint8_t* ReplayBuffer::mask(int slot) const {
  return mask_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(action_count_);
}
const std::uint8_t* ReplayBuffer::nextMask(int slot) const {
  return next_mask_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(action_count_);
}

}  // namespace gmaponet::rl
