/// @file OMPL's process-wide state (baselines/ompl_process.hpp): the output handler that forwards
/// OMPL's console to the query's log, the query mutex, the attempt seeds.

#include "baselines/ompl_process.hpp"

#include <ompl/util/Console.h>

namespace gmaponet::baselines::detail {

namespace {

// The query running on this thread sends OMPL's messages here (OMPL's output handler is global).
thread_local const std::function<void(const std::string&)>* t_log_sink = nullptr;

class LogForwarder final : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (t_log_sink == nullptr || !*t_log_sink) return;
    const char* tag = level >= ompl::msg::LOG_ERROR  ? "error"
                      : level == ompl::msg::LOG_WARN ? "warning"
                      : level == ompl::msg::LOG_INFO ? "info"
                                                     : "debug";
    (*t_log_sink)(std::string(tag) + ": " + text);
  }
};

}  // namespace

LogSinkScope::LogSinkScope(const std::function<void(const std::string&)>* sink) : previous_(t_log_sink) {
  t_log_sink = sink;
}

LogSinkScope::~LogSinkScope() {
  t_log_sink = previous_;
}

void routeOmplOutput() {
  static LogForwarder forwarder;
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::useOutputHandler(&forwarder); });
}

std::mutex& omplMutex() {
  static std::mutex m;
  return m;
}

std::uint32_t omplSeed(std::uint64_t seed, int attempt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(attempt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  const auto s = static_cast<std::uint32_t>(z % 0xFFFFFFFEULL) + 1U;  // OMPL ignores seed 0
  return s;
}

}  // namespace gmaponet::baselines::detail
