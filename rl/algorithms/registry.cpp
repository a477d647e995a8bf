#include "rl/algorithms/registry.hpp"

#include <stdexcept>

#include "rl/algorithms/a3c.hpp"
#include "rl/algorithms/algorithm.hpp"
#include "rl/algorithms/dqn.hpp"
#include "rl/algorithms/group_grpo.hpp"
#include "rl/algorithms/grpo.hpp"
#include "rl/algorithms/ppo.hpp"
#include "rl/algorithms/trpo.hpp"
#include "rl/trainer.hpp"

namespace gmaponet::rl {

namespace {

constexpr Method kMethods[] = {Method::Grpo, Method::GroupGrpo, Method::Ppo, Method::Trpo, Method::A3c, Method::Dqn};

}  // namespace

std::string toString(Method method) {
  switch (method) {
    case Method::Grpo:
      return "grpo";
    case Method::GroupGrpo:
      return "group_grpo";
    case Method::Ppo:
      return "ppo";
    case Method::Trpo:
      return "trpo";
    case Method::A3c:
      return "a3c";
    case Method::Dqn:
      return "dqn";
  }
  return "?";
}

Method parseMethod(const std::string& text) {
  std::string names;
  for (const Method m : kMethods) {
    if (toString(m) == text) return m;
    names += (names.empty() ? "" : ", ") + toString(m);
  }
  throw std::invalid_argument("unknown method '" + text + "' (choose one of " + names + ")");
}

const std::vector<Preset>& presets() {
  static const std::vector<Preset> table = {
      {"gmaponet", Method::Grpo, EncoderKind::GatMha}, {"grpo", Method::Grpo, EncoderKind::Mlp},
      {"gat_grpo", Method::Grpo, EncoderKind::Gat},    {"mha_grpo", Method::Grpo, EncoderKind::Mha},
      {"self_grpo", Method::Grpo, EncoderKind::Self},  {"inter_grpo", Method::Grpo, EncoderKind::Inter},
      {"pos_grpo", Method::Grpo, EncoderKind::Pos},    {"ppo", Method::Ppo, EncoderKind::Mlp},
      {"trpo", Method::Trpo, EncoderKind::Mlp},        {"a3c", Method::A3c, EncoderKind::Mlp},
      {"dqn", Method::Dqn, EncoderKind::Mlp},
  };
  return table;
}

const Preset& preset(const std::string& name) {
  std::string names;
  for (const auto& p : presets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("unknown algorithm '" + name + "' (choose one of " + names + ")");
}

std::string algorithmName(Method method, EncoderKind encoder) {
  const Method family = method == Method::GroupGrpo ? Method::Grpo : method;
  for (const auto& p : presets()) {
    if (p.method == family && p.encoder == encoder) return p.name;
  }
  return toString(method) + "_" + toString(encoder);
}

std::unique_ptr<Algorithm> makeAlgorithm(const TrainerSettings& s, const AlgorithmContext& context) {
  switch (s.method) {
    case Method::Grpo:
      return makeGrpo(s.grpo, context);
    case Method::GroupGrpo:
      return makeGroupGrpo(s.group_grpo, context);
    case Method::Ppo:
      return makePpo(s.ppo, context);
    case Method::Trpo:
      return makeTrpo(s.trpo, context);
    case Method::A3c:
      return makeA3c(s.a3c, context);
    case Method::Dqn:
      return makeDqn(s.dqn, context);
  }
  throw std::logic_error("makeAlgorithm: unknown method");
}

}  // namespace gmaponet::rl
