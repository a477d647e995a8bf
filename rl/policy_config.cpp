#include "rl/policy_config.hpp"

#include <stdexcept>

namespace gmaponet::rl {

std::string toString(EncoderKind kind) {
  switch (kind) {
    case EncoderKind::Mlp:
      return "mlp";
    case EncoderKind::Gat:
      return "gat";
    case EncoderKind::Mha:
      return "mha";
    case EncoderKind::GatMha:
      return "gat_mha";
    case EncoderKind::Self:
      return "self";
    case EncoderKind::Inter:
      return "inter";
    case EncoderKind::Pos:
      return "pos";
  }
  return "?";
}

EncoderKind parseEncoderKind(const std::string& text) {
  for (EncoderKind k : {EncoderKind::Mlp, EncoderKind::Gat, EncoderKind::Mha, EncoderKind::GatMha, EncoderKind::Self,
                        EncoderKind::Inter, EncoderKind::Pos}) {
    if (toString(k) == text) return k;
  }
  throw std::invalid_argument("encoder must be mlp, gat, mha, gat_mha, self, inter or pos, got '" + text + "'");
}

void NetworkSettings::validate() const {
  if (embedding < 4 || embedding > 1024) throw std::invalid_argument("network.embedding must lie in [4, 1024]");
  if (heads < 1 || embedding % heads != 0)
    throw std::invalid_argument("network.heads must be >= 1 and divide embedding");
  if (head_hidden < 1 || head_hidden > 4096) throw std::invalid_argument("network.head_hidden must lie in [1, 4096]");
}

nlohmann::json toJson(const EnvSettings& env) {
  nlohmann::json j = {{"hover", env.hover},
                      {"max_steps", env.max_steps},
                      {"mask_static", env.mask_static},
                      {"reward",
                       {{"goal_reward", env.reward.goal_reward},
                        {"collision_penalty", env.reward.collision_penalty},
                        {"step_cost_per_cell", env.reward.step_cost_per_cell},
                        {"hover_cost_cells", env.reward.hover_cost_cells},
                        {"shaping_per_cell", env.reward.shaping_per_cell},
                        {"discount", env.reward.discount}}},
                      {"observation",
                       {{"radius_xy", env.observation.radius_xy},
                        {"radius_z", env.observation.radius_z},
                        {"mode", toString(env.observation.mode)},
                        {"sensor_range_cells", env.observation.sensor_range_cells}}}};
  j["connectivity"] = env.connectivity ? nlohmann::json(core::toString(*env.connectivity)) : nlohmann::json(nullptr);
  return j;
}

EnvSettings envSettingsFromJson(const nlohmann::json& j) {
  EnvSettings e;
  try {
    if (!j.at("connectivity").is_null())
      e.connectivity = core::parseConnectivity(j.at("connectivity").get<std::string>());
    e.hover = j.at("hover").get<bool>();
    e.max_steps = j.at("max_steps").get<int>();
    e.mask_static = j.at("mask_static").get<bool>();
    const auto& r = j.at("reward");
    e.reward.goal_reward = r.at("goal_reward").get<double>();
    e.reward.collision_penalty = r.at("collision_penalty").get<double>();
    e.reward.step_cost_per_cell = r.at("step_cost_per_cell").get<double>();
    e.reward.hover_cost_cells = r.at("hover_cost_cells").get<double>();
    e.reward.shaping_per_cell = r.at("shaping_per_cell").get<double>();
    e.reward.discount = r.at("discount").get<double>();
    const auto& o = j.at("observation");
    e.observation.radius_xy = o.at("radius_xy").get<int>();
    e.observation.radius_z = o.at("radius_z").get<int>();
    // Policies trained before observation modes existed saw the full observation.
    if (o.contains("mode")) e.observation.mode = parseObservationMode(o.at("mode").get<std::string>());
    if (o.contains("sensor_range_cells")) e.observation.sensor_range_cells = o.at("sensor_range_cells").get<int>();
  } catch (const nlohmann::json::exception& ex) {
    throw std::invalid_argument(std::string("env: ") + ex.what());
  }
  e.validate();
  return e;
}

nlohmann::json PolicyConfig::toJson() const {
  return {{"algo", algo},
          {"network",
           {{"encoder", toString(network.encoder)},
            {"embedding", network.embedding},
            {"heads", network.heads},
            {"head_hidden", network.head_hidden}}},
          {"env", rl::toJson(env)},
          {"connectivity", core::toString(connectivity)}};
}

PolicyConfig PolicyConfig::fromJson(const nlohmann::json& j) {
  PolicyConfig c;
  try {
    c.algo = j.at("algo").get<std::string>();
    const auto& n = j.at("network");
    c.network.encoder = parseEncoderKind(n.at("encoder").get<std::string>());
    c.network.embedding = n.at("embedding").get<int>();
    c.network.heads = n.at("heads").get<int>();
    c.network.head_hidden = n.at("head_hidden").get<int>();
    c.env = envSettingsFromJson(j.at("env"));
    c.connectivity = core::parseConnectivity(j.at("connectivity").get<std::string>());
  } catch (const nlohmann::json::exception& ex) {
    throw std::invalid_argument(std::string("policy config: ") + ex.what());
  }
  c.network.validate();
  return c;
}

}  // namespace gmaponet::rl
