#pragma once
/// @file What the methods' settings structs share: the policy-step choice, a field check that names
/// the field, the clipped-update fields of GRPO, group GRPO and PPO, and JSON written and read
/// through each struct's list of fields. No torch types.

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

/// The fields of the clipped-ratio policy update (eqs 8–9, eq 11 or Adam) that GRPO, group GRPO and
/// PPO share, with one rule per field; each method's settings derive from it and list these fields
/// through `visit` before their own (the JSON keys stay flat).
struct ClippedPolicySettings {
  double clip = 0.2;  ///< ε of eqs 8–9: the ratio is clipped to [1 − ε, 1 + ε]
  PolicyStep policy_step = PolicyStep::Adam;
  double policy_lr = 1e-3;      ///< γ of eq 11 (or Adam's step size)
  double norm_constant = 1e-8;  ///< C of eq 11 and of the advantage normalisation (eq 7)
  int policy_epochs = 4;        ///< passes over a batch per update
  int minibatch = 256;          ///< transitions per gradient step (policy and value)
  double entropy_coef = 0.01;   ///< entropy bonus (exploration; 0 turns it off)

  /// Throws std::invalid_argument("<owner>.<field> <rule>") for the first field out of its range.
  void validateClippedPolicy(const char* owner) const {
    require(clip > 0.0 && clip < 1.0, owner, "clip", "must lie in (0, 1)");
    require(policy_lr > 0.0 && policy_lr < 10.0, owner, "policy_lr", "must lie in (0, 10)");
    require(norm_constant > 0.0, owner, "norm_constant", "must be > 0");
    require(policy_epochs >= 1, owner, "policy_epochs", "must be >= 1");
    require(minibatch >= 1, owner, "minibatch", "must be >= 1");
    require(entropy_coef >= 0.0, owner, "entropy_coef", "must be >= 0");
  }
  template <class Self, class Visit>
  static void visitClippedPolicy(Self& s, Visit&& v) {
    v("clip", s.clip);
    v("policy_step", s.policy_step);
    v("policy_lr", s.policy_lr);
    v("norm_constant", s.norm_constant);
    v("policy_epochs", s.policy_epochs);
    v("minibatch", s.minibatch);
    v("entropy_coef", s.entropy_coef);
  }
};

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
