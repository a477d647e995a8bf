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

// A folder one run owns and rewrites (training checkpoints): the new set replaces the old in one
// exchange; names in `drop` go, other files stay.
TEST(OutputSet, ReplacingCommitSwapsTheSetKeepsOtherFilesAndDropsStaleOnes) {
  test::TempDir tmp;
  const fs::path out = tmp.path() / "run";
  fs::create_directories(out);
  tmp.write("run/policy.pt", "old checkpoint");
  tmp.write("run/summary.json", "old summary");
  tmp.write("run/notes.txt", "mine");
  fs::create_directories(tmp.path() / ".run.swap-1");  // left by a killed commit
  tmp.write(".run.swap-1/policy.pt", "older");
  OutputSet set(out);
  set.add("policy.pt", "new checkpoint");
  set.add("episodes.csv", "rows");
  set.commitReplacing({"summary.json"});
  EXPECT_EQ(test::readAll((out / "policy.pt").string()), "new checkpoint");
  EXPECT_EQ(test::readAll((out / "episodes.csv").string()), "rows");
  EXPECT_EQ(test::readAll((out / "notes.txt").string()), "mine");
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "a stale file named in drop stayed";
  EXPECT_EQ(countEntries(out), 3);
  EXPECT_EQ(countEntries(tmp.path()), 1) << "a swap folder was left beside the output";
  // A new folder, and a folder with a subfolder (no exchange: file by file), give the same files.
  OutputSet fresh(tmp.path() / "fresh");
  fresh.add("a.txt", "a");
  fresh.commitReplacing({"b.txt"});
  EXPECT_EQ(test::readAll((tmp.path() / "fresh" / "a.txt").string()), "a");
  fs::create_directories(out / "plots");
  tmp.write("run/summary.json", "stale again");
  OutputSet again(out);
  again.add("policy.pt", "third");
  again.commitReplacing({"summary.json"});
  EXPECT_EQ(test::readAll((out / "policy.pt").string()), "third");
  EXPECT_TRUE(fs::is_directory(out / "plots"));
  EXPECT_TRUE(fs::exists(out / "episodes.csv"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// Children replace a folder's 60 files of 64 KiB (an old set) by a new set and are killed at seeded
// random moments spread over the commit: the folder must then hold the old set or the new one, every
// file whole, never a mixture or a subset.
TEST(OutputSet, SigkillDuringAReplacingCommitLeavesTheOldSetOrTheNew) {
  constexpr int kFiles = 60;
  constexpr std::size_t kBytes = 64 * 1024;
  const auto makeFlatSet = [&](const fs::path& folder, char fill) {
    OutputSet out(folder);
    for (int i = 0; i < kFiles; ++i) out.add("part-" + std::to_string(i) + ".txt", std::string(kBytes, fill));
    return out;
  };
  test::TempDir tmp;
  const auto t0 = std::chrono::steady_clock::now();
  makeFlatSet(tmp.path() / "timing", 'o').commit();
  makeFlatSet(tmp.path() / "timing", 'n').commitReplacing();
  const double commit_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937_64 rng(20261217);
  int old_sets = 0;
  int new_sets = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const fs::path out = tmp.path() / ("run-" + std::to_string(trial));
    makeFlatSet(out, 'o').commit();
    auto set = makeFlatSet(out, 'n');
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        set.commitReplacing();
      } catch (...) {
        _exit(3);
      }
      _exit(0);
    }
    std::uniform_real_distribution<double> delay(0.0, commit_us);
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(delay(rng))));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(fs::is_directory(out)) << "trial " << trial << ": the folder vanished";
    char seen = 0;
    for (int i = 0; i < kFiles; ++i) {
      const fs::path f = out / ("part-" + std::to_string(i) + ".txt");
      ASSERT_TRUE(fs::exists(f)) << "trial " << trial << ": file " << i << " missing";
      const std::string text = test::readAll(f.string());
      ASSERT_EQ(text.size(), kBytes) << "trial " << trial << ": file " << i << " is partial";
      if (seen == 0) seen = text[0];
      ASSERT_EQ(text[0], seen) << "trial " << trial << ": old and new files mixed";
    }
    EXPECT_EQ(countEntries(out), kFiles);
    (seen == 'o' ? old_sets : new_sets) += 1;
  }
  EXPECT_GT(old_sets, 0) << "no kill landed before the exchange";
  EXPECT_GT(new_sets, 0) << "no child finished its commit";
}

}  // namespace
}  // namespace gmaponet::core
