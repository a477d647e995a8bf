#include "study/study.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "rl/policy_config.hpp"

namespace gmaponet::study {

namespace {

rl::EpisodeSource builtinSource(const std::string& name) {
  rl::EpisodeSource s;
  s.kind = rl::EpisodeSource::Kind::Builtin;
  s.builtin = name;
  return s;
}

const std::vector<Preset>& allPresets() {
  static const std::vector<Preset> all = {Preset::Table1, Preset::Table2, Preset::Table3, Preset::Fig9, Preset::Fig10};
  return all;
}

// The six attention variants of Experiments 1–2, in the paper's Figure 4 order of discussion, with
// G-MAPONet (Gat_Mha) last.
const std::vector<std::string> kAttention = {"self_grpo", "inter_grpo", "pos_grpo", "gat_grpo", "mha_grpo", "gmaponet"};

TableSpec presetTable(Preset p, const std::vector<int>& study_ne) {
  TableSpec t;
  t.name = toString(p);
  const int last = study_ne.back();
  switch (p) {
    case Preset::Table1:
      t.caption = "Table 1: ablation of G-MAPONet (Experiment 3)";
      t.source = builtinSource("paper-flight-coarse");
      t.algorithms = {"grpo", "gat_grpo", "mha_grpo", "gmaponet"};
      t.ne = study_ne;
      t.metrics = {Metric::Nce, Metric::Ar, Metric::Pptc};
      break;
    case Preset::Table2:
      t.caption = "Table 2: comparison of RL algorithms (Experiment 4)";
      t.source = builtinSource("paper-flight-coarse");
      t.algorithms = {"grpo", "gmaponet", "ppo", "trpo", "a3c", "dqn"};
      t.ne = study_ne;
      t.metrics = {Metric::Nce, Metric::Ar, Metric::Pptc};
      break;
    case Preset::Table3:
      t.caption = "Table 3: RL algorithms against the APF benchmark";
      t.source = builtinSource("paper-flight-coarse");
      t.algorithms = {"grpo", "gmaponet", "ppo", "trpo", "a3c", "dqn", kApf};
      t.ne = {last};
      t.metrics = {Metric::Frv, Metric::Oasr};
      break;
    case Preset::Fig9:
    case Preset::Fig10:
      t.caption = p == Preset::Fig9 ? "Figure 9: attention variants on the 2D map (Experiment 1)"
                                    : "Figure 10: attention variants on the 3D map (Experiment 2)";
      t.source = builtinSource(p == Preset::Fig9 ? "paper-2d" : "paper-3d");
      t.algorithms = kAttention;
      t.ne = {last};
      t.metrics = {Metric::Nce, Metric::Ar, Metric::Pptc, Metric::Frv, Metric::Success};
      break;
  }
  return t;
}

std::string pathSafe(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    out += keep ? c : '-';
  }
  return out;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.emplace_back();
  return parts;
}

std::uint64_t parseSeed(const std::string& text) {
  if (text.empty() ||
      !std::all_of(text.begin(), text.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    throw std::invalid_argument("'" + text + "' is not a seed (a non-negative integer)");
  if (text.size() > 18) throw std::invalid_argument("seed '" + text + "' is too large");
  return std::stoull(text);
}

}  // namespace

std::string toString(Preset p) {
  switch (p) {
    case Preset::Table1:
      return "table1";
    case Preset::Table2:
      return "table2";
    case Preset::Table3:
      return "table3";
    case Preset::Fig9:
      return "fig9";
    case Preset::Fig10:
      return "fig10";
  }
  return "?";
}

Preset parsePreset(const std::string& text) {
  for (Preset p : allPresets()) {
    if (toString(p) == text) return p;
  }
  throw std::invalid_argument("unknown preset '" + text + "' (choose table1, table2, table3, fig9 or fig10)");
}

std::string toString(Metric m) {
  switch (m) {
    case Metric::Nce:
      return "nce";
    case Metric::Ar:
      return "ar";
    case Metric::Pptc:
      return "pptc";
    case Metric::Frv:
      return "frv";
    case Metric::Oasr:
      return "oasr";
    case Metric::Success:
      return "success";
    case Metric::Spl:
      return "spl";
  }
  return "?";
}

bool lowerIsBetter(Metric m) {
  return m == Metric::Nce;
}

void StudySpec::validate() const {
  if (seeds.empty()) throw std::invalid_argument("seeds: the seed list is empty");
  for (std::size_t i = 1; i < seeds.size(); ++i) {
    if (seeds[i] <= seeds[i - 1]) throw std::invalid_argument("seeds: must be ascending and unique");
  }
  if (ne.empty()) throw std::invalid_argument("ne: the NE list is empty");
  for (std::size_t i = 0; i < ne.size(); ++i) {
    if (ne[i] < 1) throw std::invalid_argument("ne: every NE must be >= 1");
    if (i > 0 && ne[i] <= ne[i - 1]) throw std::invalid_argument("ne: must be ascending and unique");
  }
  if (eval_episodes < 1) throw std::invalid_argument("eval_episodes: must be >= 1");
  if (presets.empty() == !custom_source) {
    throw std::invalid_argument("presets: a study has presets or a custom environment, not both or neither");
  }
  if (custom_source && custom_algorithms.empty()) throw std::invalid_argument("algorithms: the list is empty");
  std::set<std::string> seen;
  for (const auto& a : custom_algorithms) {
    if (a != kApf) (void)rl::preset(a);
    if (!seen.insert(a).second) throw std::invalid_argument("algorithms: '" + a + "' is listed twice");
  }
  std::set<Preset> seen_presets;
  for (Preset p : presets) {
    if (!seen_presets.insert(p).second) throw std::invalid_argument("presets: '" + toString(p) + "' is listed twice");
  }
}

nlohmann::json StudySpec::toJson() const {
  nlohmann::json names = nlohmann::json::array();
  for (Preset p : presets) names.push_back(toString(p));
  nlohmann::json j = {{"presets", names},
                      {"seeds", seeds},
                      {"observation", rl::toString(observation)},
                      {"ne", ne},
                      {"eval_episodes", eval_episodes},
                      {"custom_source", custom_source ? custom_source->toJson() : nlohmann::json(nullptr)},
                      {"custom_algorithms", custom_algorithms}};
  return j;
}

StudySpec StudySpec::fromJson(const nlohmann::json& j) {
  StudySpec s;
  try {
    s.presets.clear();
    for (const auto& name : j.at("presets")) s.presets.push_back(parsePreset(name.get<std::string>()));
    s.seeds = j.at("seeds").get<std::vector<std::uint64_t>>();
    s.observation = rl::parseObservationMode(j.at("observation").get<std::string>());
    s.ne = j.at("ne").get<std::vector<int>>();
    s.eval_episodes = j.at("eval_episodes").get<int>();
    if (!j.at("custom_source").is_null()) s.custom_source = rl::EpisodeSource::fromJson(j.at("custom_source"));
    s.custom_algorithms = j.at("custom_algorithms").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("study: ") + e.what());
  }
  s.validate();
  return s;
}

std::string RunSpec::id() const {
  return pathSafe(source.describe()) + "." + rl::toString(observation) + "." + algorithm + ".s" + std::to_string(seed);
}

rl::EnvSettings studyEnvSettings(rl::ObservationMode mode) {
  rl::TrainerSettings defaults;
  rl::EnvSettings env = defaults.env;
  env.observation.mode = mode;
  env.reward.discount = defaults.grpo.discount;
  return env;
}

rl::TrainerSettings RunSpec::trainerSettings() const {
  if (isApf()) throw std::logic_error("the APF benchmark has no trainer");
  rl::TrainerSettings s = rl::TrainerSettings::preset(algorithm);
  s.seed = seed;
  s.env = studyEnvSettings(observation);
  return s;
}

nlohmann::json RunSpec::toJson() const {
  return {{"id", id()},
          {"source", source.toJson()},
          {"observation", rl::toString(observation)},
          {"algorithm", algorithm},
          {"seed", seed},
          {"checkpoints", checkpoints},
          {"eval_episodes", eval_episodes}};
}

std::vector<TableSpec> studyTables(const StudySpec& spec) {
  spec.validate();
  std::vector<TableSpec> tables;
  for (Preset p : spec.presets) tables.push_back(presetTable(p, spec.ne));
  if (spec.custom_source) {
    TableSpec t;
    t.name = "custom";
    t.caption = "Algorithms on " + spec.custom_source->describe();
    t.source = *spec.custom_source;
    t.algorithms = spec.custom_algorithms;
    t.ne = spec.ne;
    t.metrics = {Metric::Nce, Metric::Ar, Metric::Pptc, Metric::Frv, Metric::Oasr, Metric::Success, Metric::Spl};
    tables.push_back(t);
  }
  return tables;
}

std::vector<RunSpec> expandRuns(const StudySpec& spec) {
  std::vector<RunSpec> runs;
  std::set<std::string> ids;
  for (const TableSpec& t : studyTables(spec)) {
    for (const std::string& algo : t.algorithms) {
      for (std::uint64_t seed : spec.seeds) {
        RunSpec r;
        r.source = t.source;
        r.observation = spec.observation;
        r.algorithm = algo;
        r.seed = seed;
        if (algo != kApf) r.checkpoints = spec.ne;  // every training run has all checkpoints, whatever its table reads
        r.eval_episodes = spec.eval_episodes;
        if (ids.insert(r.id()).second) runs.push_back(r);
      }
    }
  }
  return runs;
}

std::vector<std::uint64_t> parseSeedList(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("the seed list is empty");
  std::set<std::uint64_t> seeds;
  for (const std::string& part : splitList(text)) {
    if (part.empty()) throw std::invalid_argument("empty entry in the seed list '" + text + "'");
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      seeds.insert(parseSeed(part));
      continue;
    }
    const std::uint64_t lo = parseSeed(part.substr(0, dash));
    const std::uint64_t hi = parseSeed(part.substr(dash + 1));
    if (hi < lo) throw std::invalid_argument("seed range '" + part + "' runs backwards");
    if (hi - lo >= 1000) throw std::invalid_argument("seed range '" + part + "' holds more than 1000 seeds");
    for (std::uint64_t s = lo; s <= hi; ++s) seeds.insert(s);
  }
  if (seeds.size() > 1000) throw std::invalid_argument("more than 1000 seeds");
  return {seeds.begin(), seeds.end()};
}

std::vector<Preset> parsePresetList(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("the preset list is empty");
  std::vector<Preset> presets;
  for (const std::string& part : splitList(text)) {
    const Preset p = parsePreset(part);
    if (std::find(presets.begin(), presets.end(), p) != presets.end())
      throw std::invalid_argument("preset '" + part + "' is listed twice");
    presets.push_back(p);
  }
  return presets;
}

std::vector<int> parseNeList(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("the NE list is empty");
  std::vector<int> ne;
  for (const std::string& part : splitList(text)) {
    const bool digits = !part.empty() && part.size() <= 7 && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c));
    });
    if (!digits || std::stoi(part) < 1) throw std::invalid_argument("'" + part + "' is not an episode count >= 1");
    const int v = std::stoi(part);
    if (!ne.empty() && v <= ne.back()) throw std::invalid_argument("NE values must be ascending and unique");
    ne.push_back(v);
  }
  return ne;
}

int studyNe(int paper_ne, const std::vector<int>& study_ne) {
  static const std::vector<int> kPaperNe = {100, 300, 500};
  if (study_ne.size() == kPaperNe.size()) {
    const auto it = std::find(kPaperNe.begin(), kPaperNe.end(), paper_ne);
    if (it != kPaperNe.end()) return study_ne[static_cast<std::size_t>(it - kPaperNe.begin())];
  }
  return study_ne.back();
}

}  // namespace gmaponet::study
