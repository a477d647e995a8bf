#include "sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/builtin_scenarios.hpp"
#include "core/error.hpp"
#include "pipeline/bench.hpp"
#include "study/study.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::sweep {
namespace {

namespace fs = std::filesystem;

TEST(Sweep, ShardsPartitionEveryUnitListExactlyOnce) {
  for (std::size_t total = 0; total <= 23; ++total) {
    for (std::size_t n = 1; n <= 7; ++n) {
      std::multiset<std::size_t> seen;
      for (std::size_t i = 0; i < n; ++i) {
        const Shard shard{i, n};
        for (std::size_t u : shardUnits(total, shard)) {
          EXPECT_TRUE(shard.contains(u));
          seen.insert(u);
        }
      }
      ASSERT_EQ(seen.size(), total) << total << " units, " << n << " shards";
      for (std::size_t u = 0; u < total; ++u) EXPECT_EQ(seen.count(u), 1u);
    }
  }
}

TEST(Sweep, ParseShardAcceptsSlurmsTaskIdsAndNamesWhatIsWrong) {
  EXPECT_EQ(parseShard("0/1"), (Shard{0, 1}));
  EXPECT_EQ(parseShard("3/4"), (Shard{3, 4}));
  EXPECT_EQ(parseShard("3/4").toString(), "3/4");
  for (const char* bad : {"4/4", "1/0", "", "/", "2", "-1/3", "1/-3", "a/b", "1/2/3", " 1/2", "1/1000000"}) {
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
  }
  try {
    parseShard("4/4");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0..N-1"), std::string::npos) << e.what();
  }
}

TEST(Sweep, TheFingerprintChangesWithCommandOptionsAndCodeAndCatchesEdits) {
  const SweepFingerprint a{"experiment", {{"seeds", {1, 2}}}, "0.1.0+gabc"};
  EXPECT_EQ(a.hash().size(), 16u);
  EXPECT_EQ(a.hash(), (SweepFingerprint{"experiment", {{"seeds", {1, 2}}}, "0.1.0+gabc"}).hash());
  EXPECT_NE(a.hash(), (SweepFingerprint{"bench", {{"seeds", {1, 2}}}, "0.1.0+gabc"}).hash());
  EXPECT_NE(a.hash(), (SweepFingerprint{"experiment", {{"seeds", {1, 3}}}, "0.1.0+gabc"}).hash());
  EXPECT_NE(a.hash(), (SweepFingerprint{"experiment", {{"seeds", {1, 2}}}, "0.1.0+gabd"}).hash());
  EXPECT_EQ(SweepFingerprint::fromJson(a.toJson()), a);
  nlohmann::json edited = a.toJson();
  edited["options"]["seeds"] = {1};
  EXPECT_THROW(SweepFingerprint::fromJson(edited), std::invalid_argument);
  EXPECT_EQ(SweepFingerprint::of("bench", {}).code_version.rfind("0.1.0+", 0), 0u);
}

TEST(Sweep, AStudySpecRoundTripsThroughItsJson) {
  study::StudySpec spec;
  spec.presets = {study::Preset::Table3, study::Preset::Fig9};
  spec.seeds = {1, 4, 9};
  spec.ne = {10, 20};
  spec.eval_episodes = 3;
  spec.observation = rl::ObservationMode::Full;
  const study::StudySpec back = study::StudySpec::fromJson(spec.toJson());
  EXPECT_EQ(back.toJson(), spec.toJson());
  std::vector<std::string> a, b;
  for (const auto& r : study::expandRuns(spec)) a.push_back(r.id());
  for (const auto& r : study::expandRuns(back)) b.push_back(r.id());
  EXPECT_EQ(a, b);
  nlohmann::json bad = spec.toJson();
  bad["ne"] = {20, 10};
  EXPECT_THROW(study::StudySpec::fromJson(bad), std::invalid_argument);
}

// A unit record as the commands write it.
void writeUnit(const fs::path& dir, const std::string& name, const UnitStamp& stamp) {
  nlohmann::json record = {{"rows", nlohmann::json::array()}};
  stamp.addTo(record);
  fs::create_directories(dir / "units" / name);
  std::ofstream(dir / "units" / name / "unit.json") << record.dump();
}

TEST(Sweep, CollectSweepReturnsUnitsInListOrderAndRefusesMixedDuplicatesAndGaps) {
  test::TempDir tmp;
  const SweepFingerprint sweep{"bench", {{"planners", {"astar"}}}, "0.1.0+g1"};
  const std::vector<std::string> ids = {"u0", "u1", "u2", "u3", "u4"};
  const auto expected = [&](const SweepFingerprint&) { return ids; };
  const fs::path dir = tmp.path() / "d";
  for (std::size_t i : {4u, 0u, 2u}) writeUnit(dir, ids[i], {sweep, i, ids[i], {i % 2, 2}});
  const auto message = [&](const std::vector<fs::path>& dirs) -> std::string {
    try {
      (void)collectSweep(dirs, "units", "unit.json", expected);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  };
  // Shard 1/2 (units 1 and 3) is missing; an unfinished attempt at unit 3 is named.
  fs::create_directories(stagingFolder(dir / "units" / "u3"));
  const std::string gap = message({dir});
  EXPECT_NE(gap.find("2 of 5 units missing: 1 u1, 3 u3"), std::string::npos) << gap;
  EXPECT_NE(gap.find("shards 1 of 2"), std::string::npos) << gap;
  EXPECT_NE(gap.find(".u3.partial"), std::string::npos) << gap;
  for (std::size_t i : {1u, 3u}) writeUnit(dir, ids[i], {sweep, i, ids[i], {1, 2}});
  const auto units = collectSweep({dir}, "units", "unit.json", expected);
  ASSERT_EQ(units.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(units[i].stamp.id, ids[i]);

  // The same unit in a second folder.
  const fs::path other = tmp.path() / "e";
  writeUnit(other, "u2", {sweep, 2, "u2", {0, 1}});
  const std::string twice = message({dir, other});
  EXPECT_NE(twice.find("more than once: u2 in"), std::string::npos) << twice;

  // Another code version: a different sweep, whatever the options.
  const fs::path mixed = tmp.path() / "m";
  for (std::size_t i = 0; i < 5; ++i) {
    SweepFingerprint s = sweep;
    if (i == 3) s.code_version = "0.1.0+g2";
    writeUnit(mixed, ids[i], {s, i, ids[i], {0, 1}});
  }
  const std::string two = message({mixed});
  EXPECT_NE(two.find("2 different sweeps"), std::string::npos) << two;
  EXPECT_NE(two.find("code_version (0.1.0+g1 vs 0.1.0+g2)"), std::string::npos) << two;

  // A unit the list does not hold at that index.
  const fs::path stray = tmp.path() / "s";
  for (std::size_t i = 0; i < 5; ++i) writeUnit(stray, ids[i], {sweep, i == 4 ? 9 : i, ids[i], {0, 1}});
  EXPECT_NE(message({stray}).find("not in the sweep's unit list"), std::string::npos);
}

TEST(Sweep, CommitUnitFolderReplacesAnIncompleteFolderInOneRename) {
  test::TempDir tmp;
  const fs::path unit = tmp.path() / "runs" / "x";
  fs::create_directories(unit);
  std::ofstream(unit / "stale.txt") << "from an old attempt";
  const fs::path staging = stagingFolder(unit);
  EXPECT_EQ(staging.filename(), ".x.partial");
  fs::create_directories(staging);
  std::ofstream(staging / "run.json") << "{}";
  commitUnitFolder(staging, unit);
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_TRUE(fs::exists(unit / "run.json"));
  EXPECT_FALSE(fs::exists(unit / "stale.txt"));
}

// Bench rows without what wall time decides (planning time, first-solution time, lengths at times).
std::string csvWithoutTime(std::vector<pipeline::BenchRow> rows) {
  for (auto& r : rows) {
    r.time_ms = 0.0;
    r.first_solution_ms.reset();
    r.progress.clear();
    r.length_at.clear();
  }
  return pipeline::benchCsv(rows);
}

TEST(Sweep, BenchUnitsRunInAnyShardingGiveTheWholeBenchsRows) {
  std::vector<core::Scenario> scenarios;
  for (const char* name : {"paper-2d", "paper-3d", "paper-2d"}) scenarios.push_back(core::builtinScenario(name));
  const std::vector<pipeline::BenchProblem> problems = pipeline::scenarioProblems(scenarios);
  pipeline::BenchSettings settings;
  settings.planners = {"apf", "astar"};
  settings.repeats = 2;
  const std::vector<pipeline::BenchUnit> units = pipeline::benchUnits(problems, settings);
  // Maps in order of first appearance (the two paper-2d problems form one unit), planners, runs.
  ASSERT_EQ(units.size(), 2u * 2u * 2u);
  EXPECT_EQ(units[0].id, "paper-2d.apf.r0");
  EXPECT_EQ(units[0].problems, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(units[3].id, "paper-2d.astar.r1");
  EXPECT_EQ(units[4].id, "paper-3d.apf.r0");
  std::set<std::string> ids;
  for (const auto& u : units) ids.insert(u.id);
  EXPECT_EQ(ids.size(), units.size());

  const std::vector<pipeline::BenchRow> whole = pipeline::runBench(problems, settings);
  ASSERT_EQ(whole.size(), 3u * 2u * 2u);
  for (std::size_t n = 1; n <= 7; ++n) {
    std::vector<pipeline::BenchRow> merged;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<pipeline::BenchUnit> mine;
      for (std::size_t u : shardUnits(units.size(), {i, n})) mine.push_back(units[u]);
      const auto rows = pipeline::runBenchUnits(problems, settings, mine);
      merged.insert(merged.end(), rows.begin(), rows.end());
    }
    pipeline::orderBenchRows(merged, settings.planners);
    EXPECT_EQ(csvWithoutTime(merged), csvWithoutTime(whole)) << n << " shards";
    // Through the unit record and back.
    std::vector<pipeline::BenchRow> back;
    for (const auto& r : merged) back.push_back(pipeline::benchRowFromJson(pipeline::benchRowToJson(r)));
    EXPECT_EQ(pipeline::benchCsv(back), pipeline::benchCsv(merged));
  }
}

}  // namespace
}  // namespace gmaponet::sweep
