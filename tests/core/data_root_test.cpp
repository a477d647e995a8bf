// The data folder lookup (core/data_root.hpp): GMAPONET_DATA_DIR, then an installed share/gmaponet
// beside the executable, then the source tree.

#include "core/data_root.hpp"

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core {
namespace {

namespace fs = std::filesystem;

// Sets (or, with nullopt, unsets) GMAPONET_DATA_DIR for the scope, restoring it afterwards.
class ScopedDataDir {
 public:
  explicit ScopedDataDir(const std::optional<std::string>& value) {
    if (const char* old = std::getenv(kDataDirVariable)) old_ = old;
    if (value) {
      setenv(kDataDirVariable, value->c_str(), 1);
    } else {
      unsetenv(kDataDirVariable);
    }
  }
  ~ScopedDataDir() {
    if (old_) {
      setenv(kDataDirVariable, old_->c_str(), 1);
    } else {
      unsetenv(kDataDirVariable);
    }
  }
  ScopedDataDir(const ScopedDataDir&) = delete;
  ScopedDataDir& operator=(const ScopedDataDir&) = delete;

 private:
  std::optional<std::string> old_;
};

std::string errorOf(void (*f)()) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DataRoot, WithoutTheVariableABuildTreeBinaryReadsItsSourceTree) {
  const ScopedDataDir env(std::nullopt);
  // This test binary lives in <build>/tests; an installed copy would sit at <build>/share/gmaponet.
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  if (fs::exists(exe.parent_path() / ".." / "share" / "gmaponet")) GTEST_SKIP() << "the build tree holds an install";
  const DataRoot root = dataRoot();
  EXPECT_EQ(root.origin, "source tree");
  EXPECT_TRUE(fs::equivalent(root.path, GMAPONET_SOURCE_DIR));
  EXPECT_TRUE(fs::equivalent(defaultPolicyDir(), fs::path(GMAPONET_SOURCE_DIR) / "models" / "gmaponet-3d"));
}

TEST(DataRoot, TheVariableWinsAndAnEmptyValueCountsAsUnset) {
  test::TempDir tmp;
  {
    const ScopedDataDir env(tmp.path().string());
    EXPECT_EQ(dataRoot().path, tmp.path());
    EXPECT_EQ(dataRoot().origin, kDataDirVariable);
  }
  const ScopedDataDir env(std::string{});
  EXPECT_NE(dataRoot().origin, kDataDirVariable);
}

TEST(DataRoot, AVariableThatNamesNoFolderIsOneInputErrorNamingIt) {
  test::TempDir tmp;
  for (const std::string& bad : {tmp.file("nowhere"), tmp.write("a-file", "x")}) {
    const ScopedDataDir env(bad);
    const std::string what = errorOf([] { (void)dataRoot(); });
    EXPECT_NE(what.find("GMAPONET_DATA_DIR"), std::string::npos) << what;
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(errorOf([] { (void)defaultPolicyDir(); }), what);
  }
}

TEST(DataRoot, AFolderWithoutTheShippedPolicyIsAnInputErrorSayingHowToGiveOne) {
  test::TempDir tmp;
  const ScopedDataDir env(tmp.path().string());
  const std::string what = errorOf([] { (void)defaultPolicyDir(); });
  EXPECT_NE(what.find("--policy"), std::string::npos) << what;
  EXPECT_NE(what.find((tmp.path() / "models" / "gmaponet-3d").string()), std::string::npos) << what;
}

TEST(DataRoot, TheShippedPolicyIsModelsGmaponet3dOfTheFolder) {
  const ScopedDataDir env(std::string(GMAPONET_SOURCE_DIR));
  EXPECT_EQ(defaultPolicyDir(), fs::path(GMAPONET_SOURCE_DIR) / "models" / "gmaponet-3d");
}

}  // namespace
}  // namespace gmaponet::core
