// `cmake --install` into a temporary prefix, then the installed program runs the main job from
// another folder without --policy: it finds its shipped policy under <prefix>/share/gmaponet
// (core/data_root.hpp; docs/install.md).

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace gmaponet::test {
namespace {

namespace fs = std::filesystem;

// Runs `command` in the folder `cwd` through the shell, stdout and stderr to files of `tmp`.
RunResult runIn(const fs::path& cwd, const std::string& command, const TempDir& tmp) {
  const std::string out = tmp.file(".stdout");
  const std::string err = tmp.file(".stderr");
  const std::string cmd = "cd '" + cwd.string() + "' && " + command + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readAll(out);
  r.err = readAll(err);
  return r;
}

const std::string kMainJob = "plan --builtin paper-flight --planner gmaponet --out out";

TEST(Install, TheInstalledProgramFindsItsPolicyFromAnyFolderWithoutPolicyOption) {
  TempDir tmp;
  const fs::path prefix = tmp.path() / "prefix with space";
  const RunResult install = runIn(tmp.path(),
                                  std::string("'") + CMAKE_COMMAND + "' --install '" + GMAPONET_BUILD_DIR +
                                      "' --prefix '" + prefix.string() + "'",
                                  tmp);
  ASSERT_EQ(install.code, 0) << install.out << install.err;
  const fs::path exe = prefix / "bin" / "gmaponet";
  const fs::path policy = prefix / "share" / "gmaponet" / "models" / "gmaponet-3d";
  ASSERT_TRUE(fs::is_regular_file(exe));
  for (const char* f : {"policy.pt", "config.json", "summary.json", "episodes.csv"})
    EXPECT_TRUE(fs::is_regular_file(policy / f)) << f;
  // The benchmark sets are read from paths given on the command line only: not installed.
  EXPECT_FALSE(fs::exists(prefix / "share" / "gmaponet" / "data"));

  // The main job, from a folder that is neither the prefix nor the source or build tree.
  const fs::path work = tmp.path() / "elsewhere";
  fs::create_directories(work);
  const std::string installed = "env -u GMAPONET_DATA_DIR '" + exe.string() + "' ";
  const RunResult plan = runIn(work, installed + kMainJob, tmp);
  ASSERT_EQ(plan.code, 0) << plan.out << plan.err;
  const auto summary = nlohmann::json::parse(readAll((work / "out" / "summary.json").string()));
  EXPECT_EQ(summary.at("status"), "success");
  EXPECT_EQ(summary.at("scenario"), "paper-flight");
  EXPECT_TRUE(summary.at("validation").at("ok").get<bool>());

  // It was the installed copy it read, not the source tree: without it, it says so and exits 2.
  fs::rename(policy / "policy.pt", policy / "policy.pt.away");
  const RunResult missing = runIn(work, installed + kMainJob + "2", tmp);
  EXPECT_EQ(missing.code, 2) << missing.err;
  EXPECT_NE(missing.err.find(policy.string()), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("--policy"), std::string::npos) << missing.err;

  // GMAPONET_DATA_DIR overrides the installed folder; one that names no folder is one message, exit 2.
  const RunResult override_ok =
      runIn(work, "GMAPONET_DATA_DIR='" + std::string(GMAPONET_SOURCE_DIR) + "' '" + exe.string() + "' " + kMainJob + "3", tmp);
  EXPECT_EQ(override_ok.code, 0) << override_ok.err;
  const std::string nowhere = (tmp.path() / "nowhere").string();
  const RunResult bad = runIn(work, "GMAPONET_DATA_DIR='" + nowhere + "' '" + exe.string() + "' " + kMainJob + "4", tmp);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "gmaponet: error: environment: GMAPONET_DATA_DIR: '" + nowhere +
                         "' is not a folder (it should hold models/gmaponet-3d/, as <prefix>/share/gmaponet does; "
                         "unset it to use the installed data)\n");
  EXPECT_FALSE(fs::exists(work / "out4"));
}

// The build-tree program reads the source tree's policy; a bad override is refused by the commands
// that need the data, and ignored by those that need none.
TEST(Install, TheBuildTreeProgramReadsItsSourceTreeAndRefusesABadOverride) {
  TempDir tmp;
  const std::string exe = std::string("'") + GMAPONET_EXE + "' ";
  const RunResult plan = runIn(tmp.path(), "env -u GMAPONET_DATA_DIR " + exe + kMainJob, tmp);
  ASSERT_EQ(plan.code, 0) << plan.err;
  const std::string bad = "GMAPONET_DATA_DIR=" + tmp.file("nowhere") + " " + exe;
  for (const std::string& args :
       {kMainJob + "2", std::string("fly --builtin paper-flight --count 1 --planners gmaponet --out out2"),
        std::string("eval --env paper-3d --episodes 1")}) {
    const RunResult r = runIn(tmp.path(), bad + args, tmp);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("GMAPONET_DATA_DIR"), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(tmp.path() / "out2")) << args;
  }
  const RunResult astar = runIn(tmp.path(), bad + "plan --builtin paper-flight --planner astar --out out3", tmp);
  EXPECT_EQ(astar.code, 0) << astar.err;
}

}  // namespace
}  // namespace gmaponet::test
