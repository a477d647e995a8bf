// SIGINT / SIGTERM during a long `bench`: it finishes the problem at hand, writes the results so far
// marked incomplete, and exits 128 + the signal. The signal is sent once the process has installed its
// handler (SigCgt), so the test does not depend on start-up time.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace gmaponet {
namespace {

std::size_t csvRows(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += line.empty() ? 0 : 1;
  return n == 0 ? 0 : n - 1;  // minus the header
}

class BenchStop : public ::testing::TestWithParam<int> {};

TEST_P(BenchStop, WritesTheProblemsDoneMarkedIncompleteAndExits128PlusTheSignal) {
  const int signal = GetParam();
  test::TempDir tmp;
  const std::string csv = tmp.file("rows.csv");
  // 48 procedural problems with movers, A* and RRT* (about 0.15 s of CPU per problem here): longer than the test waits.
  const auto b =
      test::startGmaponet("bench --procedural 40x40x4 --moving 4 --count 48 --planners astar,rrtstar --out " + csv, tmp);
  ASSERT_GT(b.pid, 0);
  ASSERT_TRUE(test::waitUntilCatching(b, signal, 120.0)) << "bench never installed its handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  kill(b.pid, signal);
  const auto r = test::finish(b);
  EXPECT_EQ(r.code, 128 + signal) << r.err;
  const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
  EXPECT_NE(r.err.find("bench stopped by " + name), std::string::npos) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_TRUE(json.contains("incomplete")) << r.out;
  EXPECT_EQ(json["incomplete"]["stopped_by"], name);
  EXPECT_EQ(json["incomplete"]["problems"], 48);
  const std::size_t done = json["incomplete"]["problems_done"];
  EXPECT_LT(done, 48u);
  // Every problem done has both planners' rows, and nothing else is in the CSV.
  EXPECT_EQ(csvRows(test::readAll(csv)), 2 * done);
  if (done > 0) {
    EXPECT_EQ(json["astar"]["problems"], done);
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, BenchStop, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return info.param == SIGINT ? "Sigint" : "Sigterm"; });

}  // namespace
}  // namespace gmaponet
