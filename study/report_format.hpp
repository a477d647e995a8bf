#pragma once
/// @file Number formatting shared by the study's Markdown reports (results.md, claims.md).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace gmaponet::study::report_format {

/// `v` with `precision` decimals, "n/a" when not finite; a rounded negative zero loses its sign.
inline std::string fmt(double v, int precision) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  std::string s = buf;
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s = s[0] == '-' ? s.substr(1) : s;
  return s;
}

/// A fraction as a signed percentage with one decimal: "+12.3 %".
inline std::string percent(double v) {
  if (!std::isfinite(v)) return "n/a";
  return (v > 0 ? "+" : "") + fmt(100.0 * v, 1) + " %";
}

/// A seed list: "1-10" for a run of three or more consecutive seeds, else "1,4,7".
inline std::string seedsText(const std::vector<std::uint64_t>& seeds) {
  if (seeds.size() > 2 && seeds.back() - seeds.front() + 1 == seeds.size())
    return std::to_string(seeds.front()) + "-" + std::to_string(seeds.back());
  std::string s;
  for (auto v : seeds) s += (s.empty() ? "" : ",") + std::to_string(v);
  return s;
}

}  // namespace gmaponet::study::report_format
