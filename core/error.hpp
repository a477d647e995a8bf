#pragma once
/// @file Errors in user-supplied input: always name the file and the field or line.

#include <stdexcept>
#include <string>
#include <utility>

namespace gmaponet::core {

/// Bad input (a file, a JSON field, a command-line value). The CLI turns it into exit code 2.
/// what() reads "<source>: <field>: <problem>", e.g. "maps/a.json: world.size[2]: must be > 0".
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string field, const std::string& problem)
      : std::runtime_error(compose(source, field, problem)), source_(std::move(source)), field_(std::move(field)) {}

  /// The file (or "command line") the bad value came from.
  const std::string& source() const { return source_; }
  /// The field, key path or "line N" inside the source.
  const std::string& field() const { return field_; }

 private:
  static std::string compose(const std::string& source, const std::string& field, const std::string& problem) {
    std::string s = source;
    if (!field.empty()) s += ": " + field;
    return s + ": " + problem;
  }
  std::string source_;
  std::string field_;
};

}  // namespace gmaponet::core
