#include "logistics/text_input.hpp"

namespace gmaponet::logistics {

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

LineReader::LineReader(const std::string& text, std::string source) : source_(std::move(source)), in_(text) {}

bool LineReader::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_;
  line = trimmed(line);
  return true;
}

void LineReader::fail(const std::string& problem) const {
  throw core::InputError(source_, "line " + std::to_string(line_), problem);
}

}  // namespace gmaponet::logistics
