#pragma once
/// @file Errors in user-supplied input: always name the file and the field or line.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace gmaponet::core {

/// Longest field and problem kept in an InputError message, characters. Longer ones are cut (with a
/// note of how much was cut), so that a message stays one readable line whatever the input held.
inline constexpr std::size_t kMaxErrorFieldChars = 160;
inline constexpr std::size_t kMaxErrorProblemChars = 480;

/// At most `max_chars` of `text` for quoting input back in a message: longer text is cut and ends in
/// "… (N bytes)"; control characters are shown as '?' so that the message stays one line.
std::string excerpt(std::string_view text, std::size_t max_chars = 60);

/// Bad input (a file, a JSON field, a command-line value). The CLI turns it into exit code 2.
/// what() reads "<source>: <field>: <problem>", e.g. "maps/a.json: world.size[2]: must be > 0";
/// its length is at most source().size() + kMaxErrorFieldChars + kMaxErrorProblemChars + 4.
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
    if (!field.empty()) s += ": " + excerpt(field, kMaxErrorFieldChars);
    return s + ": " + excerpt(problem, kMaxErrorProblemChars);
  }
  std::string source_;
  std::string field_;
};

inline std::string excerpt(std::string_view text, std::size_t max_chars) {
  const bool cut = text.size() > max_chars;
  std::size_t keep = cut ? (max_chars > 24 ? max_chars - 24 : max_chars) : text.size();
  // Never cut inside a UTF-8 sequence.
  while (cut && keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;
  std::string out;
  out.reserve(keep + 24);
  for (std::size_t i = 0; i < keep; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (cut) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace gmaponet::core
