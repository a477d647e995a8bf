#pragma once
/// @file What the methods' settings structs share: the policy-step choice, a field check that names
/// the field, and JSON written and read through each struct's list of fields. No torch types.

#include <stdexcept>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

namespace gmaponet::rl {

/// How the policy parameters move (rl/policy_step.hpp).
enum class PolicyStep {
  Normalized,  ///< θ ← θ + lr · ∇J / sqrt(∇Jᵀ∇J + C), the paper's eq 11
  Adam,        ///< Adam (Kingma & Ba 2015) with learning rate lr on −J
};

std::string toString(PolicyStep s);
/// Parses "normalized" or "adam"; throws std::invalid_argument otherwise.
PolicyStep parsePolicyStep(const std::string& text);

/// Throws std::invalid_argument("<owner>.<field> <rule>") unless `ok`.
inline void require(bool ok, const std::string& owner, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument(owner + "." + field + " " + rule);
}

/// Every settings struct of a method lists its fields once, as
///   template <class Self, class Visit> static void visit(Self& s, Visit&& v)
/// calling v("name", s.field) for each field (Self is the struct or the const struct); JSON and the
/// command line's shared options go through it.
template <class Settings>
nlohmann::json settingsToJson(const Settings& s) {
  nlohmann::json j = nlohmann::json::object();
  Settings::visit(s, [&j](const char* key, const auto& field) {
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, PolicyStep>) {
      j[key] = toString(field);
    } else {
      j[key] = field;
    }
  });
  return j;
}

/// Sets each field from j[name] when present (a checkpoint written before the field existed keeps
/// the default); throws nlohmann::json::exception for a value of the wrong type.
template <class Settings>
void settingsFromJson(const nlohmann::json& j, Settings& s) {
  Settings::visit(s, [&j](const char* key, auto& field) {
    if (!j.contains(key)) return;
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, PolicyStep>) {
      field = parsePolicyStep(j.at(key).get<std::string>());
    } else {
      field = j.at(key).get<std::decay_t<decltype(field)>>();
    }
  });
}

}  // namespace gmaponet::rl
