#pragma once
/// @file DQN's experience replay (Mnih et al. 2015): a fixed-capacity ring of transitions. No torch.

#include <cstdint>
#include <random>
#include <vector>

namespace gmaponet::rl {

/// A ring of transitions (s, mask(s), a, r, s′, mask(s′), done). Each observation is a fixed number
/// of floats (the window nodes, their validity and the global features, concatenated). Once full, a
/// push overwrites the oldest transition.
class ReplayBuffer {
 public:
  /// Throws std::invalid_argument naming the field for a capacity, width or action count < 1.
  ReplayBuffer(int capacity, int observation_floats, int actions);

  /// Copies one transition in. `done` is true when s′ ended the episode on the goal or a collision
  /// (not at the step limit: there the target bootstraps from s′).
  void push(const float* observation, const std::uint8_t* mask, int action, float reward, const float* next_observation,
            const std::uint8_t* next_mask, bool done);

  int size() const { return size_; }
  int capacity() const { return capacity_; }
  /// Transitions pushed since construction (including overwritten ones).
  std::uint64_t pushed() const { return pushed_; }
  /// Makes an empty buffer continue a ring that had seen `pushed_before` transitions: the next push
  /// counts as transition number `pushed_before` and lands in its slot (pushed_before mod capacity),
  /// so pushing a run's last size() transitions again rebuilds its ring exactly. Throws
  /// std::logic_error on a buffer that is not empty.
  void continueAfter(std::uint64_t pushed_before);
  /// 64-bit FNV-1a hash of every stored transition, slot by slot (a checkpoint's integrity check).
  std::uint64_t fingerprint() const;

  /// `count` slots drawn uniformly with replacement from the stored transitions (size() > 0).
  std::vector<int> sample(int count, std::mt19937_64& rng) const;

  const float* observation(int slot) const;
  const float* nextObservation(int slot) const;
  const std::uint8_t* mask(int slot) const;
  const std::uint8_t* nextMask(int slot) const;
  int action(int slot) const { return actions_[static_cast<std::size_t>(slot)]; }
  float reward(int slot) const { return rewards_[static_cast<std::size_t>(slot)]; }
  bool done(int slot) const { return done_[static_cast<std::size_t>(slot)] != 0; }
  int observationFloats() const { return width_; }
  int actionCount() const { return action_count_; }

 private:
  int capacity_;
  int width_;
  int action_count_;
  int size_ = 0;
  int next_ = 0;  ///< the slot the next push writes
  std::uint64_t pushed_ = 0;
  std::vector<float> obs_;
  std::vector<float> next_obs_;
  std::vector<std::uint8_t> mask_;
  std::vector<std::uint8_t> next_mask_;
  std::vector<int> actions_;
  std::vector<float> rewards_;
  std::vector<std::uint8_t> done_;
};

}  // namespace gmaponet::rl
