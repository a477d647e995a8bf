// Golden traces of the trainer: proof that a change to rl/ preserves behaviour.
//
// For a short seeded run of every algorithm and method variant the trainer offers, the test writes
// the run's episodes.csv (rows byte for byte: returns, successes, steps, losses, KL, rollbacks) and a
// 64-bit FNV-1a hash of the bytes of every trained tensor at the end (policy, value and, for DQN,
// target network), and compares them with the committed files in tests/rl/golden/. It also loads
// the shipped models/gmaponet-3d, evaluates it on fixed seeded episodes (with and without the
// shield) and resumes its checkpoint for one more update, against committed figures.
//
// A mismatch means the change altered what training does. If that is a mistake, fix the change. If
// it is deliberate (a new default, a bug fix that changes numbers), regenerate the files and commit
// them with a commit message that says why the traces changed:
//
//   GMAPONET_UPDATE_GOLDEN=1 ctest --test-dir build -R RlGolden
//
// which rewrites tests/rl/golden/ in the source tree (each test then reports itself as skipped);
// `git diff tests/rl/golden` shows what changed.
//
// The traces are bit-exact floating point, so they depend on the kernels that run them: CTest pins
// OpenBLAS to its Haswell kernels and ATen to AVX2 (tests/CMakeLists.txt), which any x86-64 machine
// with AVX2 and FMA runs identically, whatever wider kernels it would pick by itself.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "pipeline/evaluate.hpp"
#include "rl/episode_source.hpp"
#include "rl/metrics.hpp"
#include "rl/policy.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/rl_test_util.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::rl {
namespace {

const std::filesystem::path kGoldenDir = std::filesystem::path(GMAPONET_SOURCE_DIR) / "tests/rl/golden";
const std::filesystem::path kShipped = std::filesystem::path(GMAPONET_SOURCE_DIR) / "models/gmaponet-3d";

bool regenerating() {
  const char* v = std::getenv("GMAPONET_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char text[19];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

// A double as the shortest text that reads back to it exactly.
std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string parameterLines(const Trainer& trainer) {
  std::ostringstream os;
  for (const TensorBytes& t : trainer.parameterBytes()) {
    os << t.name << ' ' << t.bytes.size() / sizeof(float) << " floats fnv1a64 " << hex(fnv1a64(t.bytes)) << '\n';
  }
  return os.str();
}

// Compares `actual` with the committed file (or rewrites it when regenerating); on a mismatch,
// reports the first line that differs.
void expectGolden(const std::string& name, const std::string& actual) {
  const std::filesystem::path file = kGoldenDir / (name + ".txt");
  if (regenerating()) {
    core::writeFileAtomic(file, actual);
    GTEST_SKIP() << "regenerated " << file << " (commit it with a message saying why the trace changed)";
  }
  ASSERT_TRUE(std::filesystem::is_regular_file(file))
      << file << " is missing (GMAPONET_UPDATE_GOLDEN=1 writes it; see the top of this file)";
  const std::string expected = test::readAll(file.string());
  if (expected == actual) return;
  std::istringstream e(expected), a(actual);
  std::string le, la;
  int line = 0;
  for (;;) {
    ++line;
    const bool he = static_cast<bool>(std::getline(e, le));
    const bool ha = static_cast<bool>(std::getline(a, la));
    if (!he && !ha) break;
    if (!he || !ha || le != la) {
      ADD_FAILURE() << name << ": the trace differs from " << file << " first at line " << line
                    << "\n  expected: " << (he ? le : "<end of file>")
                    << "\n  actual:   " << (ha ? la : "<end of file>");
      return;
    }
  }
  ADD_FAILURE() << name << ": the trace differs from " << file << " (line endings)";
}

// One variant of the trainer: what it is called in tests/rl/golden/ and the settings that make it.
struct Variant {
  std::string name;
  TrainerSettings settings;
};

// 20 episodes in batches of 8 on fresh 8 × 8 × 3 procedural maps with two moving obstacles: two
// full updates and a partial batch of 4, the same seed for every variant.
constexpr int kEpisodes = 20;

TrainerSettings base(const std::string& algo) {
  TrainerSettings s = TrainerSettings::preset(algo);
  s.seed = 11;
  s.episodes_per_update = 8;
  return s;
}

std::vector<Variant> variants() {
  std::vector<Variant> v;
  for (const char* algo :
       {"grpo", "gat_grpo", "mha_grpo", "gmaponet", "self_grpo", "inter_grpo", "pos_grpo", "ppo", "trpo", "a3c"}) {
    v.push_back({algo, base(algo)});
  }
  // DQN with a warm-up short enough for gradient steps and target copies inside the run.
  TrainerSettings dqn = base("dqn");
  dqn.dqn.warmup = 100;
  dqn.dqn.target_sync = 20;
  dqn.dqn.epsilon_decay_episodes = 16;
  v.push_back({"dqn", dqn});
  TrainerSettings group = base("gmaponet");
  group.method = Method::GroupGrpo;
  group.group_grpo.group_size = 4;
  v.push_back({"gmaponet_group", group});
  TrainerSettings normalized = base("gmaponet");
  normalized.grpo.policy_step = PolicyStep::Normalized;
  v.push_back({"gmaponet_normalized", normalized});
  return v;
}

std::string traceOf(const Trainer& trainer, const std::string& title) {
  return "# " + title + "\n[episodes.csv]\n" + episodesCsv(trainer.records()) + "[parameters]\n" +
         parameterLines(trainer);
}

// gtest names the instances by Variant::name; this keeps it from printing the struct's bytes.
void PrintTo(const Variant& v, std::ostream* os) {
  *os << v.name;
}

class RlGoldenTrace : public ::testing::TestWithParam<Variant> {};

TEST_P(RlGoldenTrace, TrainingReproducesTheCommittedTrace) {
  const Variant& v = GetParam();
  Trainer trainer(v.settings, rltest::procedural3d());
  trainer.train(kEpisodes);
  ASSERT_EQ(trainer.episodes(), kEpisodes);
  expectGolden(v.name, traceOf(trainer, v.name + ": " + std::to_string(kEpisodes) + " episodes on " +
                                            trainer.source().describe() + ", seed " + std::to_string(v.settings.seed)));
}

INSTANTIATE_TEST_SUITE_P(EveryAlgorithm, RlGoldenTrace, ::testing::ValuesIn(variants()),
                         [](const ::testing::TestParamInfo<Variant>& info) { return info.param.name; });

const Variant& variantNamed(const std::string& name) {
  static const std::vector<Variant> all = variants();
  for (const Variant& v : all) {
    if (v.name == name) return v;
  }
  throw std::invalid_argument("no golden variant " + name);
}

// The lines of a golden trace from the first starting with `from` up to (not including) the first
// starting with `to` ("" for the end).
std::string section(const std::string& text, const std::string& from, const std::string& to) {
  std::istringstream in(text);
  std::string line, out;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line.rfind(from, 0) == 0) inside = true;
    if (inside && !to.empty() && line.rfind(to, 0) == 0) break;
    if (inside) out += line + "\n";
  }
  return out;
}

// Checkpoints written at episode 16 of the golden runs by the trainer before the rl/ redesign (main
// at ae76506: Trainer(variant settings).train(16), save; tests/rl/golden/checkpoints/, never regenerated: they stand
// for policy folders users already have). Resumed to episode 20, they must land on the golden trace of the straight
// run: its episodes 17-20 and its final weights. TRPO is a method with its own step; the normalized-step G-MAPONet has
// no policy optimiser state in its checkpoint.
TEST(RlGoldenCheckpoints, CheckpointsOfTheEarlierTrainerResumeOntoTheGoldenTrace) {
  if (regenerating()) GTEST_SKIP() << "compares with the regenerated traces only when they are not being written";
  for (const std::string name : {"trpo", "gmaponet_normalized"}) {
    SCOPED_TRACE(name);
    Trainer trainer = Trainer::resume(kGoldenDir / "checkpoints" / (name + ".pt"));
    ASSERT_EQ(trainer.episodes(), 16);
    trainer.train(kEpisodes);
    const std::string golden = test::readAll((kGoldenDir / (name + ".txt")).string());
    const std::string resumed = traceOf(trainer, name);
    EXPECT_EQ(section(resumed, "17,", "[parameters]"), section(golden, "17,", "[parameters]"));
    EXPECT_EQ(section(resumed, "[parameters]", ""), section(golden, "[parameters]", ""));
  }
}

// An earlier trainer's DQN checkpoint (no replay buffer in it) serves as a greedy policy with the
// weights of the golden run at episode 16, and resuming it is refused with a message that says why.
TEST(RlGoldenCheckpoints, AnEarlierDqnCheckpointLoadsAsAPolicyButDoesNotResume) {
  const std::filesystem::path file = kGoldenDir / "checkpoints/dqn.pt";
  const Policy loaded = Policy::load(file);
  EXPECT_EQ(loaded.config().algo, "dqn");
  Trainer straight(variantNamed("dqn").settings, rltest::procedural3d());
  straight.train(16);
  for (std::uint64_t k = 0; k < 4; ++k) {
    const auto map = straight.maps().map(5, MapStream::Evaluation, k);
    const PolicyRollout a = loaded.rollout(map);
    const PolicyRollout b = straight.policy().rollout(map);
    EXPECT_EQ(a.cells, b.cells) << "map " << k;
    EXPECT_EQ(a.episode_return, b.episode_return) << "map " << k;
  }
  try {
    (void)Trainer::resume(file);
    ADD_FAILURE() << "a checkpoint without a replay buffer resumed";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("replay buffer"), std::string::npos) << e.what();
  }
}

std::string evalLines(const pipeline::EvalSummary& s) {
  std::ostringstream os;
  os << "success_rate " << exact(s.success_rate) << "\ncollision_rate " << exact(s.collision_rate) << "\nspl "
     << exact(s.spl) << "\nmean_steps " << exact(s.mean_steps) << "\nreference_missing " << s.reference_missing
     << "\nshield_overrides " << s.shield_overrides << "\n";
  for (const auto& e : s.rows) {
    os << "episode " << e.index << ' ' << e.end << " steps " << e.steps << " length_m " << exact(e.length_m)
       << " optimal_m " << exact(e.optimal_length_m) << " spl " << exact(e.spl_term) << '\n';
  }
  return os.str();
}

// The shipped policy, evaluated like `gmaponet eval --policy models/gmaponet-3d --env procedural
// --size 16x16x6 --density 0.2 --moving 6 --episodes 20 --seed 3` (with and without --shield) and
// on paper-3d.
TEST(RlGoldenShippedPolicy, LoadsAndEvaluatesAsCommitted) {
  const Policy shipped = Policy::load(kShipped);
  EpisodeSource family;
  family.kind = EpisodeSource::Kind::Procedural;
  family.procedural.nx = 16;
  family.procedural.ny = 16;
  family.procedural.nz = 6;
  family.procedural.density = 0.2;
  family.procedural.moving = 6;
  RolloutOptions shield;
  shield.shield = true;
  const std::string text = "# models/gmaponet-3d, evaluation episodes 0-19 (seed 3) of " + family.describe() +
                           "\n[greedy]\n" + evalLines(pipeline::evaluatePolicy(shipped, family, 20, 3)) +
                           "[greedy with shield]\n" +
                           evalLines(pipeline::evaluatePolicy(shipped, family, 20, 3, {}, shield)) + "[paper-3d]\n" +
                           evalLines(pipeline::evaluatePolicy(shipped, rltest::builtin("paper-3d"), 1, 1));
  expectGolden("shipped_eval", text);
}

// The shipped checkpoint's trainer state (settings, optimisers, generator, records) resumes, and
// one more update gives the committed episodes and weights.
TEST(RlGoldenShippedPolicy, CheckpointResumesForOneMoreUpdateAsCommitted) {
  Trainer trainer = Trainer::resume(kShipped / kPolicyFile);
  ASSERT_EQ(trainer.episodes(), 8000);
  trainer.train(8016);
  const std::vector<EpisodeRecord> fresh(trainer.records().begin() + 8000, trainer.records().end());
  expectGolden("shipped_resume", "# models/gmaponet-3d resumed from episode 8000 for one update\n[episodes.csv]\n" +
                                     episodesCsv(fresh) + "[parameters]\n" + parameterLines(trainer));
}

}  // namespace
}  // namespace gmaponet::rl
