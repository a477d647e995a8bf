#pragma once
/// @file Typed access to JSON input that names the file and the key path in every error.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace gmaponet::core::io {

/// Ranges of numbers accepted on input; values outside are input errors rather than infinities or
/// NaNs later. Generous for any real flight: 10 000 km, a 100 km cell, 10 km/s, ~30 years, 1 t.
inline constexpr double kMaxCoordinate_m = 1e7;
inline constexpr double kMaxCellSize_m = 1e5;
inline constexpr double kMaxSpeed_mps = 1e4;
inline constexpr double kMaxTime_s = 1e9;
inline constexpr double kMaxLoad_kg = 1e3;

/// A view of one JSON value together with where it came from. Every accessor throws InputError
/// "<file>: <path>: <problem>" on a missing key or a wrong type.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string source, std::string path = {})
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  const nlohmann::json& raw() const { return *value_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

  bool has(const std::string& key) const { return value_->is_object() && value_->contains(key); }
  /// Member `key`; throws when missing or when this is not an object.
  JsonField at(const std::string& key) const;
  /// Element `i` of an array.
  JsonField at(std::size_t i) const;
  std::size_t size() const;  ///< array length (throws when not an array)

  double number() const;
  /// A number that is finite and > 0 (sizes, speeds, resolutions).
  double positive() const;
  /// A number in [lo, hi] (out-of-range values are input errors, never inf or NaN downstream).
  double numberIn(double lo, double hi) const;
  int integer() const;
  bool boolean() const;
  std::string string() const;
  std::vector<double> numbers() const;
  std::vector<int> integers() const;

  /// Member `key` as a number when present, else `fallback`.
  double numberOr(const std::string& key, double fallback) const { return has(key) ? at(key).number() : fallback; }
  std::string stringOr(const std::string& key, const std::string& fallback) const {
    return has(key) ? at(key).string() : fallback;
  }

  /// Throws InputError on this field with `problem`.
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(source_, path_, problem); }

  /// Throws when the object has a member not in `allowed` (catches typos in configuration).
  void allowOnly(const std::vector<std::string>& allowed) const;

 private:
  std::string typeName() const;
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

/// Deepest nesting of arrays and objects a JSON input may have (our formats need at most 6).
inline constexpr int kMaxJsonDepth = 64;

/// Parses JSON text; throws InputError naming `source` when it is malformed (with the parser's byte
/// position), nested deeper than kMaxJsonDepth, or holds a number out of the range of a double.
nlohmann::json parseJson(const std::string& text, const std::string& source);

/// Reads and parses a JSON file; throws InputError naming the file (missing, unreadable, too large for
/// the memory limit, or as parseJson).
nlohmann::json readJsonFile(const std::string& path);

}  // namespace gmaponet::core::io
