#include "cli/rl_env_options.hpp"

#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace gmaponet::cli {

void RlEnvOptions::addOptions(CLI::App& app, bool env_required) {
  auto* e = app.add_option("--env", env,
                           "Episodes: paper-2d, paper-3d (the paper's fixed maps) or procedural "
                           "(a fresh seeded map per episode)");
  if (env_required) e->required();
  app.add_option("--size", size, "Procedural: map size WxH or WxHxD cells")->capture_default_str();
  app.add_option("--density", density, "Procedural: fraction of blocked cells")->capture_default_str();
  app.add_option("--moving", moving, "Procedural: moving obstacles per map")->capture_default_str();
}

rl::EpisodeSource RlEnvOptions::resolve() const {
  using core::InputError;
  rl::EpisodeSource s;
  if (env == "paper-2d" || env == "paper-3d") {
    s.kind = rl::EpisodeSource::Kind::Builtin;
    s.builtin = env;
    return s;
  }
  if (env != "procedural") {
    throw InputError("command line", "--env", "must be paper-2d, paper-3d or procedural, got '" + env + "'");
  }
  s.kind = rl::EpisodeSource::Kind::Procedural;
  std::vector<int> dims;
  std::stringstream ss(size);
  std::string part;
  while (std::getline(ss, part, 'x')) {
    try {
      std::size_t used = 0;
      dims.push_back(std::stoi(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw InputError("command line", "--size", "expected WxH or WxHxD, got '" + size + "'");
    }
  }
  if (dims.size() != 2 && dims.size() != 3)
    throw InputError("command line", "--size", "expected WxH or WxHxD, got '" + size + "'");
  s.procedural.nx = dims[0];
  s.procedural.ny = dims[1];
  s.procedural.nz = dims.size() == 3 ? dims[2] : 1;
  s.procedural.density = density;
  s.procedural.moving = moving;
  try {
    s.procedural.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--size/--density/--moving", e.what());
  }
  return s;
}

}  // namespace gmaponet::cli
