#pragma once
/// @file The contract every parser's fuzz target asserts: on any input the parser either returns an
/// object that passes its own checks (the target's `check`), or throws core::InputError whose
/// message names the source and is one bounded line. Anything else (another exception type, a
/// failed check, a crash, a sanitizer report, a leak, a timeout) is a finding: the target aborts.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include "core/error.hpp"

namespace gmaponet::fuzz {

/// Reports a broken contract and aborts (libFuzzer keeps the input as a crash reproducer).
[[noreturn]] inline void finding(const std::string& what, const std::string& detail = {}) {
  std::fprintf(stderr, "FUZZ FINDING: %s%s%s\n", what.c_str(), detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

/// Aborts unless `condition` holds.
inline void require(bool condition, const std::string& what) {
  if (!condition) finding("check failed", what);
}

/// The message of an InputError names `source` first, the field (when given) next, and is one line of
/// bounded length.
inline void checkInputError(const core::InputError& e, const std::string& source) {
  const std::string what = e.what();
  require(e.source() == source, "InputError names source '" + e.source() + "', expected '" + source + "'");
  require(what.rfind(source + ": ", 0) == 0, "message does not start with the source: " + what.substr(0, 200));
  require(what.size() <= source.size() + core::kMaxErrorFieldChars + core::kMaxErrorProblemChars + 4,
          "message of " + std::to_string(what.size()) + " characters");
  require(what.find('\n') == std::string::npos, "message spans several lines: " + what.substr(0, 200));
  require(what.size() > source.size() + 2, "empty problem in the message");
}

/// Runs `parse` under the contract: returns its value, or nullopt after a well-formed InputError.
template <class Parse>
auto parseUnderContract(const std::string& source, Parse&& parse) -> std::optional<decltype(parse())> {
  try {
    return parse();
  } catch (const core::InputError& e) {
    checkInputError(e, source);
    return std::nullopt;
  } catch (const std::exception& e) {
    finding("exception other than core::InputError", e.what());
  } catch (...) {
    finding("exception that is not a std::exception");
  }
}

/// Runs a step that must not throw at all (a re-parse of our own output, a check).
template <class Step>
auto mustSucceed(const std::string& what, Step&& step) -> decltype(step()) {
  try {
    return step();
  } catch (const std::exception& e) {
    finding(what + " threw", e.what());
  } catch (...) {
    finding(what + " threw a non-std exception");
  }
}

}  // namespace gmaponet::fuzz
