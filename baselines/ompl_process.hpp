#pragma once
/// @file Internal to the OMPL planner (baselines/ompl_*.cpp): OMPL's process-wide state and how a
/// query owns it — OMPL's console routed to the log of the query running on this thread, the mutex
/// that serialises queries, and the per-attempt seed of OMPL's RNG seed sequence.

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace gmaponet::baselines::detail {

/// Sends OMPL's messages on this thread to `sink` (null or empty: dropped) while in scope.
class LogSinkScope {
 public:
  explicit LogSinkScope(const std::function<void(const std::string&)>* sink);
  ~LogSinkScope();
  LogSinkScope(const LogSinkScope&) = delete;
  LogSinkScope& operator=(const LogSinkScope&) = delete;

 private:
  const std::function<void(const std::string&)>* previous_;
};

/// Installs the forwarder as OMPL's output handler (once per process).
void routeOmplOutput();

/// One OMPL query at a time: the RNG seed sequence and the output handler are process-wide.
std::mutex& omplMutex();

/// The seed of attempt `attempt` of a query with `seed` (never 0, which OMPL ignores).
std::uint32_t omplSeed(std::uint64_t seed, int attempt);

}  // namespace gmaponet::baselines::detail
