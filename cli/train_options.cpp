#include "cli/train_options.hpp"

#include "core/error.hpp"
#include "core/grid_moves.hpp"

namespace gmaponet::cli {

namespace {

// The shared options (learning rates, discount, policy step, group size) into the fields of the
// chosen method that have them; the others ignore them, as a method without a value net ignores
// --value-lr.
void applySharedOptions(const TrainOptions& o, const Given& given, rl::PolicyStep step, rl::TrainerSettings& s) {
  const bool lr = given("--lr");
  const bool value_lr = given("--value-lr");
  const bool discount = given("--discount");
  const bool policy_step = given("--policy-step");
  const auto set = [](bool apply, auto& field, auto value) {
    if (apply) field = value;
  };
  switch (s.method) {
    case rl::Method::Grpo:
      set(policy_step, s.grpo.policy_step, step);
      set(lr, s.grpo.policy_lr, o.lr);
      set(value_lr, s.grpo.value_lr, o.value_lr);
      set(discount, s.grpo.discount, o.discount);
      break;
    case rl::Method::GroupGrpo:
      set(policy_step, s.group_grpo.policy_step, step);
      set(lr, s.group_grpo.policy_lr, o.lr);
      set(given("--group-size"), s.group_grpo.group_size, o.group_size);
      break;
    case rl::Method::Ppo:
      set(policy_step, s.ppo.policy_step, step);
      set(lr, s.ppo.policy_lr, o.lr);
      set(value_lr, s.ppo.value_lr, o.value_lr);
      set(discount, s.ppo.discount, o.discount);
      break;
    case rl::Method::Trpo:
      set(value_lr, s.trpo.value_lr, o.value_lr);
      set(discount, s.trpo.discount, o.discount);
      break;
    case rl::Method::A3c:
      set(policy_step, s.a3c.policy_step, step);
      set(lr, s.a3c.policy_lr, o.lr);
      set(value_lr, s.a3c.value_lr, o.value_lr);
      set(discount, s.a3c.discount, o.discount);
      break;
    case rl::Method::Dqn:
      set(lr, s.dqn.policy_lr, o.lr);
      set(discount, s.dqn.discount, o.discount);
      break;
  }
}

}  // namespace

// The options set (see Given) applied onto `s`: a preset's settings for a fresh run, a
// checkpoint's for a resumed one. Throws core::InputError naming the option.
rl::TrainerSettings applyOptions(const TrainOptions& o, const Given& given, rl::TrainerSettings s) {
  using core::InputError;
  if (given("--algo")) {
    try {
      const rl::TrainerSettings p = rl::TrainerSettings::preset(o.algo);
      s.method = p.method;
      s.network.encoder = p.network.encoder;
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--algo", e.what());
    }
  }
  const bool method_given = given("--method") && !o.method.empty();
  if (method_given) {
    try {
      s.method = rl::parseMethod(o.method);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--method", e.what());
    }
  }
  if (given("--encoder") && !o.encoder.empty()) {
    try {
      s.network.encoder = rl::parseEncoderKind(o.encoder);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--encoder", e.what());
    }
  }
  if (given("--grpo")) {
    if (o.grpo != "paper" && o.grpo != "group") {
      throw InputError("command line", "--grpo", "GRPO variant must be paper or group, got '" + o.grpo + "'");
    }
    const bool grpo_family = s.method == rl::Method::Grpo || s.method == rl::Method::GroupGrpo;
    if (o.grpo == "group") {
      if (!grpo_family) {
        throw InputError("command line", "--grpo",
                         "method " + rl::toString(s.method) + " is not GRPO; the group variant does not apply");
      }
      s.method = rl::Method::GroupGrpo;
    } else if (o.grpo_given && s.method == rl::Method::GroupGrpo) {
      if (method_given) throw InputError("command line", "--grpo", "--grpo paper contradicts --method group_grpo");
      s.method = rl::Method::Grpo;  // a resumed group_grpo run asked for the paper's variant: a conflict
    }
  }
  rl::PolicyStep step = rl::PolicyStep::Adam;
  if (given("--policy-step")) {
    try {
      step = rl::parsePolicyStep(o.policy_step);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--policy-step", e.what());
    }
    if (step == rl::PolicyStep::Normalized && s.method == rl::Method::Trpo) {
      throw InputError("command line", "--policy-step",
                       "trpo takes its own natural-gradient step; the normalized policy step does not apply");
    }
    if (step == rl::PolicyStep::Normalized && s.method == rl::Method::Dqn) {
      throw InputError("command line", "--policy-step",
                       "dqn takes Adam steps; the normalized policy step does not apply");
    }
  }
  if (given("--connectivity") && !o.connectivity.empty()) {
    try {
      s.env.connectivity = core::parseConnectivity(o.connectivity);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--connectivity", e.what());
    }
  }
  applySharedOptions(o, given, step, s);
  if (given("--episodes-per-update")) s.episodes_per_update = o.episodes_per_update;
  if (given("--seed")) s.seed = o.seed;
  if (given("--window")) s.env.observation.radius_xy = o.window;
  if (given("--window-z")) s.env.observation.radius_z = o.window_z;
  if (given("--observation")) {
    try {
      s.env.observation.mode = rl::parseObservationMode(o.observation);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--observation", e.what());
    }
  }
  if (given("--max-steps")) s.env.max_steps = o.max_steps;
  if (given("--no-hover")) s.env.hover = !o.no_hover;
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "train settings", e.what());
  }
  s.env.reward.discount = s.discount();  // as the trainer sets it
  return s;
}

// The settings of a fresh run: every option (given or default) onto the preset of --algo.
rl::TrainerSettings settingsFrom(const TrainOptions& o) {
  rl::TrainerSettings base;
  try {
    base = rl::TrainerSettings::preset(o.algo);
  } catch (const std::invalid_argument& e) {
    throw core::InputError("command line", "--algo", e.what());
  }
  return applyOptions(
      o, [](const std::string&) { return true; }, base);
}

}  // namespace gmaponet::cli
