// Multi-file outputs (core::OutputSet): staged beside the output folder, visible together. The kill
// test SIGKILLs a committing child process at seeded random moments and checks that the output folder
// is then either absent or complete, never a subset.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "core/output_files.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core {
namespace {

namespace fs = std::filesystem;

std::string contentOf(int i, std::size_t bytes) {
  return std::string(bytes, static_cast<char>('a' + i % 26));
}

OutputSet makeSet(const fs::path& folder, int files, std::size_t bytes) {
  OutputSet out(folder);
  for (int i = 0; i < files; ++i)
    out.add("part-" + std::to_string(i) + (i % 3 == 0 ? "/f.txt" : ".txt"), contentOf(i, bytes));
  return out;
}

fs::path pathOf(const fs::path& folder, int i) {
  return folder / ("part-" + std::to_string(i) + (i % 3 == 0 ? "/f.txt" : ".txt"));
}

int countEntries(const fs::path& folder) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(folder)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(OutputSet, NewFolderAppearsWholeAndLeavesNoStaging) {
  test::TempDir tmp;
  const fs::path out = tmp.path() / "run";
  auto set = makeSet(out, 7, 100);
  const auto written = set.commit();
  ASSERT_EQ(written.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(test::readAll(pathOf(out, i).string()), contentOf(i, 100)) << i;
  EXPECT_EQ(countEntries(tmp.path()), 1) << "a staging folder was left beside the output";
}

TEST(OutputSet, ExistingFolderKeepsItsOtherFiles) {
  test::TempDir tmp;
  const fs::path out = tmp.path() / "run";
  fs::create_directories(out / "other");
  tmp.write("run/keep.txt", "mine");
  tmp.write("run/part-1.txt", "old");
  makeSet(out, 4, 10).commit();
  EXPECT_EQ(test::readAll((out / "keep.txt").string()), "mine");
  EXPECT_TRUE(fs::is_directory(out / "other"));
  EXPECT_EQ(test::readAll((out / "part-1.txt").string()), contentOf(1, 10)) << "a queued file replaces the old one";
  EXPECT_EQ(countEntries(tmp.path()), 1);
}

TEST(OutputSet, AnEmptyExistingFolderIsReplacedInOneStep) {
  test::TempDir tmp;
  const fs::path out = tmp.path() / "run";
  fs::create_directories(out);
  makeSet(out, 3, 10).commit();
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(pathOf(out, i))) << i;
  EXPECT_EQ(countEntries(tmp.path()), 1);
}

TEST(OutputSet, FailedCommitLeavesNothing) {
  test::TempDir tmp;
  const fs::path out = tmp.path() / "run";
  fs::create_directories(out);
  tmp.write("run/x", "a file where the set wants a folder");
  OutputSet set(out);
  set.add("a.txt", "a");
  set.add("x/b.txt", "b");
  EXPECT_THROW(set.commit(), std::runtime_error);
  EXPECT_FALSE(fs::exists(out / "a.txt")) << "a file of the failed set stayed";
  EXPECT_EQ(countEntries(tmp.path()), 1) << "the staging folder stayed";
}

// Children commit 60 files of 64 KiB (about 4 MB, several milliseconds of writing); each is killed
// after a seeded random delay spread over the whole commit. After every kill the folder must be
// absent or hold every file whole. The kill moments cover both outcomes (checked at the end), so the
// test does see kills during the commit.
TEST(OutputSet, SigkillAtRandomMomentsNeverLeavesASubset) {
  constexpr int kFiles = 60;
  constexpr std::size_t kBytes = 64 * 1024;
  test::TempDir tmp;
  // How long one commit takes here, to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  makeSet(tmp.path() / "timing", kFiles, kBytes).commit();
  const double commit_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937_64 rng(20261216);
  int absent = 0;
  int complete = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const fs::path out = tmp.path() / ("run-" + std::to_string(trial));
    auto set = makeSet(out, kFiles, kBytes);  // built before fork: the child only commits
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        set.commit();
      } catch (...) {
        _exit(3);
      }
      _exit(0);
    }
    std::uniform_real_distribution<double> delay(0.0, 1.5 * commit_us);
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(delay(rng))));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    if (!fs::exists(out)) {
      ++absent;
      continue;
    }
    for (int i = 0; i < kFiles; ++i) {
      ASSERT_TRUE(fs::exists(pathOf(out, i)))
          << "trial " << trial << ": a subset is visible (file " << i << " missing)";
      ASSERT_EQ(fs::file_size(pathOf(out, i)), kBytes) << "trial " << trial << ": file " << i << " is partial";
    }
    ++complete;
  }
  EXPECT_GT(absent, 0) << "no kill landed before the commit finished";
  EXPECT_GT(complete, 0) << "no child finished its commit";
}

}  // namespace
}  // namespace gmaponet::core
