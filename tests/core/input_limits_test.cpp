// Resource limits and hostile-input behaviour of the readers: limits checked before allocating,
// bounded messages, JSON depth, out-of-range numbers, map size declared by a .scen.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "core/io/json_reader.hpp"
#include "core/io/movingai.hpp"
#include "core/io/octomap_io.hpp"
#include "core/io/option_values.hpp"
#include "core/io/scenario_json.hpp"
#include "core/procedural.hpp"
#include "core/resource_limits.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core {
namespace {

// Restores the limits in force when the test started.
class LimitsGuard {
 public:
  LimitsGuard() : saved_(resourceLimits()) {}
  ~LimitsGuard() { setResourceLimits(saved_); }

 private:
  ResourceLimits saved_;
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputLimits, GridLimitMessageStatesTheLimitAndHowToRaiseIt) {
  const std::string m = gridLimitProblem(100000, 100000, 10);
  EXPECT_NE(m.find("100000x100000x10"), std::string::npos) << m;
  EXPECT_NE(m.find("1e+11 cells"), std::string::npos) << m;
  EXPECT_NE(m.find("93.1 GiB"), std::string::npos) << m;
  EXPECT_NE(m.find("268435456"), std::string::npos) << m;  // the default limit, 2^28 cells
  EXPECT_NE(m.find("GMAPONET_MAX_GRID_CELLS"), std::string::npos) << m;
  EXPECT_EQ(gridLimitProblem(1024, 1024, 256), "");
  // Products that overflow 64-bit integers are still judged.
  EXPECT_FALSE(gridLimitProblem(INT32_MAX, INT32_MAX, INT32_MAX).empty());
}

TEST(InputLimits, LimitsCanBeRaisedAndLowered) {
  const LimitsGuard guard;
  ResourceLimits l;
  l.max_grid_cells = 100;
  setResourceLimits(l);
  EXPECT_FALSE(gridLimitProblem(11, 10, 1).empty());
  EXPECT_EQ(gridLimitProblem(10, 10, 1), "");
  l.max_memory_bytes = 50;
  setResourceLimits(l);
  const std::string m = gridLimitProblem(10, 10, 1);
  EXPECT_NE(m.find("GMAPONET_MAX_MEMORY_MB"), std::string::npos) << m;
}

TEST(InputLimits, HugeMapHeaderIsRefusedBeforeAllocating) {
  // 10^6 x 10^6 cells would be 931 GiB: refused at the header, naming the line.
  const std::string text = "type octile\nheight 1000000\nwidth 1000000\nmap\n....\n";
  const std::string m = errorOf([&] { (void)io::parseMovingAiMap(text, "big.map"); });
  EXPECT_EQ(m.rfind("big.map: line 3: a 1000000x1000000x1 grid", 0), 0u) << m;
  EXPECT_NE(m.find("GMAPONET_MAX_GRID_CELLS"), std::string::npos) << m;
  // Within the limits but beyond the bytes present: the rows are missing, nothing large is allocated.
  const std::string m2 =
      errorOf([] { (void)io::parseMovingAiMap("type octile\nheight 8000\nwidth 8000\nmap\n", "t.map"); });
  EXPECT_NE(m2.find("map has 0 rows"), std::string::npos) << m2;
  const std::string m3 = errorOf([] { (void)io::parseMovingAi3dMap("voxel 100000 100000 100000\n", "big.3dmap"); });
  EXPECT_NE(m3.find("big.3dmap: line 1:"), std::string::npos) << m3;
  EXPECT_NE(m3.find("GMAPONET_MAX_GRID_CELLS"), std::string::npos) << m3;
}

TEST(InputLimits, HugeScenarioGridIsRefusedNamingTheField) {
  const std::string text =
      R"({"version": 1, "world": {"size": [100000, 100000, 1000], "cell_size_m": 1}, "start": [0,0,0], "goal": [1,1,1]})";
  const std::string m = errorOf([&] { (void)io::scenarioFromJson(io::parseJson(text, "s.json"), "s.json"); });
  EXPECT_EQ(m.rfind("s.json: world.size: a 100000x100000x1000 grid", 0), 0u) << m;
}

TEST(InputLimits, ProceduralSizeIsJudgedByTheSameLimit) {
  ProceduralSettings p;
  p.nx = 100000;
  p.ny = 100000;
  const std::string m = test::validationMessage(p);
  EXPECT_NE(m.find("procedural.size"), std::string::npos) << m;
  EXPECT_NE(m.find("GMAPONET_MAX_GRID_CELLS"), std::string::npos) << m;
}

TEST(InputLimits, DeepJsonIsAnInputErrorNotACrash) {
  const std::string deep(1000000, '[');
  const std::string m = errorOf([&] { (void)io::parseJson(deep, "deep.json"); });
  EXPECT_EQ(m, "deep.json: JSON nested deeper than 64 levels");
  // 64 levels still parse.
  const std::string ok = std::string(64, '[') + std::string(64, ']');
  EXPECT_EQ(errorOf([&] { (void)io::parseJson(ok, "ok.json"); }), "");
}

TEST(InputLimits, OutOfRangeNumbersAreInputErrors) {
  EXPECT_NE(errorOf([] { (void)io::parseJson("[1e999]", "n.json"); }).find("n.json: number out of range"),
            std::string::npos);
  const auto scenario = [](const std::string& world_extra, const std::string& root_extra = "") {
    return R"({"version": 1, "world": {"size": [4, 4], "cell_size_m": 10)" + world_extra +
           R"(}, "start": [0,0], "goal": [3,3])" + root_extra + "}";
  };
  struct Case {
    std::string text;
    std::string field;
  };
  for (const Case& c : {Case{scenario(R"(, "terrain_m": 1e300)"), "world.terrain_m"},
                        Case{scenario("", R"(, "load_kg": 1e300)"), "load_kg"},
                        Case{scenario(R"(, "time_step_s": 1e300)"), "world.time_step_s"}, Case{scenario(""), ""}}) {
    const std::string m = errorOf([&] { (void)io::scenarioFromJson(io::parseJson(c.text, "s.json"), "s.json"); });
    if (c.field.empty()) {
      EXPECT_EQ(m, "");
    } else {
      EXPECT_EQ(m.rfind("s.json: " + c.field + ": ", 0), 0u) << m;
    }
  }
  // 2^64 - 1 as a cell coordinate is out of range, not -1.
  const std::string m = errorOf([] {
    (void)io::scenarioFromJson(
        io::parseJson(
            R"({"version": 1, "world": {"size": [4, 4], "cell_size_m": 10}, "start": [18446744073709551615, 0], "goal": [3,3]})",
            "s.json"),
        "s.json");
  });
  EXPECT_NE(m.find("start[0]: integer out of range"), std::string::npos) << m;
}

TEST(InputLimits, EchoedInputIsTruncated) {
  const std::string line(1000000, 'x');
  const std::string m = errorOf([&] { (void)io::parseMovingAiMap("type octile\n" + line + "\n", "long.map"); });
  EXPECT_LE(m.size(), 200u) << m.substr(0, 300);
  EXPECT_NE(m.find("(1000000 bytes)"), std::string::npos) << m;
  const std::string m2 = errorOf([&] { (void)io::parseCellOption(line, "--start"); });
  EXPECT_LE(m2.size(), 200u);
  // The InputError itself bounds any problem text.
  const InputError e("f", std::string(10000, 'k'), std::string(100000, 'p'));
  EXPECT_LE(std::string(e.what()).size(), 1u + kMaxErrorFieldChars + kMaxErrorProblemChars + 4);
  EXPECT_EQ(excerpt("a\nb"), "a?b");
  EXPECT_EQ(excerpt("short"), "short");
}

TEST(InputLimits, ScenWhoseDeclaredSizeDisagreesWithTheMapIsRefused) {
  const auto problems = io::parseMovingAiScen("version 1\n0\tm.map\t32\t32\t1\t1\t2\t2\t1.41421\n", "s.scen");
  const VoxelGrid right(32, 32, 1, 1.0);
  EXPECT_NO_THROW(io::checkProblemOnMap(problems[0], right, "s.scen"));
  const VoxelGrid wrong(49, 49, 1, 1.0);
  const std::string m = errorOf([&] { io::checkProblemOnMap(problems[0], wrong, "s.scen"); });
  EXPECT_EQ(m, "s.scen: line 2: declares map 'm.map' as 32x32, but the map is 49x49");
}

TEST(InputLimits, OctomapNodeCountBeyondTheBytesIsRefused) {
  const std::string bt = "# Octomap OcTree binary file\nid OcTree\nsize 100000\nres 0.1\ndata\n0123456789";
  const std::string m = errorOf([&] { (void)io::parseOctomap(bt, "m.bt"); });
  EXPECT_EQ(m, "m.bt: size: header says 100000 nodes, but only 10 bytes of tree data follow");
  const std::string real = test::readAll(test::dataPath("octomap/geb079.bt"));
  const std::string m2 = errorOf([&] { (void)io::parseOctomap(real, "geb.bt", 1e-5); });
  EXPECT_NE(m2.find("geb.bt: resolution:"), std::string::npos) << m2;
}

TEST(InputLimits, OptionValuesAcceptOnlyPlainIntegers) {
  EXPECT_EQ(io::parseCellOption("3,-4", "--start"), (Cell{3, -4, 0}));
  EXPECT_EQ(io::parseGridSizeOption("8x9x2", "--size"), (std::array<int, 3>{8, 9, 2}));
  for (const char* bad : {"", "1", "1,", ",1", "1,2,3,4", "1, 2", "+1,2", "1,2x", "99999999999,1", "-,1"}) {
    EXPECT_THROW((void)io::parseCellOption(bad, "--start"), InputError) << bad;
  }
}

}  // namespace
}  // namespace gmaponet::core
