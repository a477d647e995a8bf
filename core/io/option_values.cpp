#include "core/io/option_values.hpp"

#include <cerrno>
#include <cstdlib>
#include <optional>
#include <vector>

#include "core/error.hpp"

namespace gmaponet::core::io {

namespace {

// Integers separated by `sep`; nullopt on anything else (empty parts, signs without digits, spaces,
// trailing characters, values outside int).
std::optional<std::vector<int>> parseInts(const std::string& text, char sep, std::size_t max_parts) {
  std::vector<int> v;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = text.find(sep, pos);
    const std::string part = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    std::size_t digits = (!part.empty() && part[0] == '-') ? 1 : 0;
    if (digits == part.size()) return std::nullopt;
    for (std::size_t i = digits; i < part.size(); ++i) {
      if (part[i] < '0' || part[i] > '9') return std::nullopt;
    }
    errno = 0;
    const long long value = std::strtoll(part.c_str(), nullptr, 10);
    if (errno != 0 || value < INT32_MIN || value > INT32_MAX) return std::nullopt;
    v.push_back(static_cast<int>(value));
    if (v.size() > max_parts) return std::nullopt;
    if (end == std::string::npos) return v;
    pos = end + 1;
  }
}

}  // namespace

Cell parseCellOption(const std::string& text, const std::string& option) {
  const auto v = parseInts(text, ',', 3);
  if (v && v->size() == 2) return {(*v)[0], (*v)[1], 0};
  if (v && v->size() == 3) return {(*v)[0], (*v)[1], (*v)[2]};
  throw InputError("command line", option, "expected integers x,y or x,y,z, got '" + excerpt(text) + "'");
}

std::array<int, 3> parseGridSizeOption(const std::string& text, const std::string& option) {
  const auto v = parseInts(text, 'x', 3);
  if (!v || (v->size() != 2 && v->size() != 3)) {
    throw InputError("command line", option, "expected WxH or WxHxD, got '" + excerpt(text) + "'");
  }
  return {(*v)[0], (*v)[1], v->size() == 3 ? (*v)[2] : 1};
}

}  // namespace gmaponet::core::io
