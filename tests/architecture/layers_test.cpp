// The tree's folders are its layers: docs/layers.txt declares which folder may include which, and
// every #include of the tree is checked against it. The checker itself is tested on planted copies:
// a bad include, an undeclared folder, a cycle and a malformed line must each be caught.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "tests/architecture/layer_check.hpp"

namespace gmaponet::architecture {
namespace {
namespace fs = std::filesystem;

const fs::path kRoot = GMAPONET_SOURCE_DIR;
const std::set<std::string> kSkip = {"build", "data", "docs", "models", "scripts"};

std::string describe(const std::vector<Violation>& violations) {
  std::ostringstream out;
  for (const auto& v : violations) out << v.file << ":" << v.line << ": " << v.message << "\n";
  return out.str();
}

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("gmaponet-layers-" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// A copy of the source folders of the real tree (C++ files only) and its layers file.
void copyTree(const fs::path& to) {
  for (const auto& entry : fs::directory_iterator(kRoot)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name[0] == '.' || kSkip.count(name)) continue;
    for (auto it = fs::recursive_directory_iterator(entry.path()); it != fs::recursive_directory_iterator(); ++it) {
      if (!it->is_regular_file()) continue;
      const std::string ext = it->path().extension().string();
      if (ext != ".cpp" && ext != ".hpp" && ext != ".h" && ext != ".in") continue;
      const fs::path target = to / fs::relative(it->path(), kRoot);
      fs::create_directories(target.parent_path());
      fs::copy_file(it->path(), target);
    }
  }
  fs::create_directories(to / "docs");
  fs::copy_file(kRoot / "docs" / "layers.txt", to / "docs" / "layers.txt");
}

TEST(Layers, EveryIncludeOfTheTreeIsAnEdgeTheLayersFileAllows) {
  const Layers layers = parseLayers(kRoot / "docs" / "layers.txt");
  const auto violations = checkIncludes(kRoot, layers, kSkip);
  EXPECT_TRUE(violations.empty()) << describe(violations);
}

TEST(Layers, EveryFolderOfTheBuildIsDeclared) {
  // The folders CMake builds libraries from are the ones the layers file names (and tests/).
  const Layers layers = parseLayers(kRoot / "docs" / "layers.txt");
  for (const char* folder : {"core", "logistics", "traffic", "baselines", "opt", "rl", "sim", "sweep", "pipeline",
                             "study", "delivery", "cli", "bench", "fuzz", "tests"})
    EXPECT_TRUE(layers.rules.count(folder)) << folder;
  for (const auto& [folder, rule] : layers.rules)
    EXPECT_TRUE(fs::is_directory(kRoot / folder)) << "docs/layers.txt declares missing folder " << folder;
}

TEST(Layers, APlantedUpwardIncludeInACopyOfTheTreeIsCaught) {
  TempDir tmp;
  copyTree(tmp.path());
  const Layers layers = parseLayers(tmp.path() / "docs" / "layers.txt");
  ASSERT_TRUE(checkIncludes(tmp.path(), layers, kSkip).empty());

  // core may include nothing above it; rl may not include the simulator that flies it.
  std::ofstream(tmp.path() / "core" / "geometry.cpp", std::ios::app) << "\n#include \"rl/policy.hpp\"\n";
  std::ofstream(tmp.path() / "rl" / "trainer.hpp", std::ios::app) << "#include <sim/flight.hpp>\n";
  const auto violations = checkIncludes(tmp.path(), layers, kSkip);
  ASSERT_EQ(violations.size(), 2u) << describe(violations);
  EXPECT_EQ(violations[0].file, "core/geometry.cpp");
  EXPECT_GT(violations[0].line, 1);
  EXPECT_EQ(violations[0].message, "core may not include rl (rl/policy.hpp)");
  EXPECT_EQ(violations[1].file, "rl/trainer.hpp");
  EXPECT_EQ(violations[1].message, "rl may not include sim (sim/flight.hpp)");
}

TEST(Layers, AnUndeclaredSourceFolderIsCaughtAndThirdPartyIncludesAreIgnored) {
  TempDir tmp;
  write(tmp.path() / "docs" / "layers.txt", "core:\nrl: core\n");
  write(tmp.path() / "core" / "a.hpp", "#include <Eigen/Core>\n#include \"nlohmann/json.hpp\"\n");
  write(tmp.path() / "rl" / "b.cpp", "#include \"core/a.hpp\"\n#include \"rl/b.hpp\"\n");
  write(tmp.path() / "extra" / "c.cpp", "#include \"core/a.hpp\"\n");
  write(tmp.path() / "notes" / "readme.md", "#include \"rl/b.hpp\"\n");  // not C++: no declaration needed
  const auto violations = checkIncludes(tmp.path(), parseLayers(tmp.path() / "docs" / "layers.txt"), {"docs"});
  ASSERT_EQ(violations.size(), 1u) << describe(violations);
  EXPECT_EQ(violations[0].file, "extra/");
  EXPECT_EQ(violations[0].line, 0);
}

TEST(Layers, TheLayersFileRejectsCyclesSelfEdgesUnknownFoldersAndBadLines) {
  TempDir tmp;
  const auto rejects = [&](const std::string& text, const std::string& expected) {
    write(tmp.path() / "layers.txt", text);
    try {
      parseLayers(tmp.path() / "layers.txt");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  rejects("core:\nrl: core sim\nsim: rl\n", "cycle");
  rejects("core: core\n", "lists itself");
  rejects("core:\nrl: core opt\n", "undeclared folder 'opt'");
  rejects("core\n", "layers.txt:1: expected");
  rejects("core:\ncore:\n", "declared twice");
  rejects("core: tests\ntests: *\n", "cycle");
  write(tmp.path() / "ok.txt", "# comment\ncore:   # the bottom\nrl: core\ntests: *\n");
  const Layers ok = parseLayers(tmp.path() / "ok.txt");
  EXPECT_TRUE(ok.rules.at("tests").any);
  EXPECT_EQ(ok.rules.at("rl").allowed, std::set<std::string>{"core"});
}

}  // namespace
}  // namespace gmaponet::architecture
