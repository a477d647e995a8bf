#include <gtest/gtest.h>

#include "core/builtin_scenarios.hpp"
#include "core/error.hpp"
#include "core/io/scenario_json.hpp"
#include "core/procedural.hpp"
#include "core/reachability.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core {
namespace {

TEST(BuiltinScenarios, MatchThePaperAndAreSolvable) {
  const Scenario s2 = builtinScenario("paper-2d");
  EXPECT_EQ(s2.world.grid().nx(), 7);
  EXPECT_EQ(s2.world.grid().ny(), 7);
  EXPECT_TRUE(s2.world.grid().is2D());
  EXPECT_DOUBLE_EQ(s2.world.cellSize(), 100.0);
  EXPECT_EQ(s2.start, (Cell{0, 0, 0}));
  EXPECT_EQ(s2.goal, (Cell{6, 6, 0}));
  EXPECT_TRUE(staticallyReachable(s2.world, s2.start, s2.goal, Connectivity::Four));

  const Scenario s3 = builtinScenario("paper-3d");
  EXPECT_EQ(s3.world.grid().nx(), 6);
  EXPECT_EQ(s3.world.grid().nz(), 4);
  EXPECT_EQ(s3.start, (Cell{0, 0, 0}));
  EXPECT_EQ(s3.goal, (Cell{5, 5, 3}));
  EXPECT_EQ(s3.world.movers().size(), 2u);
  EXPECT_TRUE(reachableInTime(s3.world, s3.start, s3.goal, Connectivity::Six, 100));

  const Scenario f = builtinScenario("paper-flight");
  const Vec3 extent = f.world.grid().extent();
  EXPECT_DOUBLE_EQ(extent.x(), 1000.0);
  EXPECT_DOUBLE_EQ(extent.y(), 1000.0);
  EXPECT_DOUBLE_EQ(extent.z(), 120.0);
  EXPECT_GT(f.world.grid().occupiedCount(), 10000u);
  EXPECT_TRUE(reachableInTime(f.world, f.start, f.goal, Connectivity::TwentySix, 400));

  EXPECT_THROW(builtinScenario("paper-4d"), std::invalid_argument);
}

TEST(ScenarioJson, RoundTripIsExact) {
  test::TempDir tmp;
  std::vector<Scenario> all;
  for (const auto& name : builtinScenarioNames()) all.push_back(builtinScenario(name));
  ProceduralSettings p;
  p.nx = 12;
  p.ny = 9;
  p.nz = 3;
  p.moving = 3;
  p.seed = 42;
  all.push_back(generateProcedural(p));
  // Terrain and an unusual UAV survive too.
  Scenario hills = builtinScenario("paper-2d");
  hills.name = "hills";
  std::vector<double> terrain(49, 0.0);
  terrain[10] = 150.5;
  hills.world = World(VoxelGrid(7, 7, 3, 100.0), terrain, {}, GeoOrigin{47.1, 8.5, 420.25}, 3.5);
  hills.uav.max_speed_mps = 12.5;
  hills.load_kg = 0.125;
  all.push_back(hills);
  // A timed mover (another vehicle's trajectory) keeps its timetable.
  Scenario traffic = builtinScenario("paper-3d");
  traffic.name = "traffic";
  std::vector<MovingObstacle> movers = traffic.world.movers();
  movers.push_back(
      MovingObstacle::timed({{50, 50, 250}, {250, 50, 250}, {250, 50, 250}}, {3.0, 23.5, 30.0}, Vec3::Constant(8.0)));
  traffic.world = World(VoxelGrid(traffic.world.grid()), {}, movers, traffic.world.origin(), traffic.world.timeStep());
  all.push_back(traffic);
  for (const Scenario& s : all) {
    const std::string path = tmp.file(s.name + ".json");
    io::saveScenario(s, path);
    const Scenario back = io::loadScenario(path);
    EXPECT_TRUE(back == s) << s.name;
    EXPECT_EQ(io::toJson(back).dump(), io::toJson(s).dump()) << s.name;
  }
}

// One message naming the file and the field for each kind of bad scenario.
struct BadJson {
  const char* label;
  const char* patch;  // JSON merge patch applied to a valid scenario
  const char* field;
};

class ScenarioJsonBad : public ::testing::TestWithParam<BadJson> {};

TEST_P(ScenarioJsonBad, NamesTheField) {
  nlohmann::json j = io::toJson(builtinScenario("paper-2d"));
  j.merge_patch(nlohmann::json::parse(GetParam().patch));
  try {
    (void)io::scenarioFromJson(j, "bad.json");
    FAIL() << "accepted " << GetParam().label;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.json");
    EXPECT_EQ(e.field(), GetParam().field) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioJsonBad,
    ::testing::Values(BadJson{"missing version", R"({"version": null})", "version"},
                      BadJson{"wrong version", R"({"version": 7})", "version"},
                      BadJson{"size type", R"({"world": {"size": "7x7"}})", "world.size"},
                      BadJson{"zero size", R"({"world": {"size": [7, 0]}})", "world.size[1]"},
                      BadJson{"negative size", R"({"world": {"size": [-7, 7]}})", "world.size[0]"},
                      BadJson{"cell size", R"({"world": {"cell_size_m": -1}})", "world.cell_size_m"},
                      BadJson{"missing cell size", R"({"world": {"cell_size_m": null}})", "world.cell_size_m"},
                      BadJson{"start type", R"({"start": "top-left"})", "start"},
                      BadJson{"start outside", R"({"start": [9, 0, 0]})", "start"},
                      BadJson{"start blocked", R"({"start": [3, 0, 0]})", "start"},
                      BadJson{"goal blocked", R"({"goal": [1, 1, 0]})", "goal"},
                      BadJson{"obstacle outside", R"({"world": {"obstacles": [[1, 9, 0]]}})", "world.obstacles[0]"},
                      BadJson{"uav field", R"({"uav": {"max_speed_mps": 2}})", "uav.max_speed_mps"},
                      BadJson{"uav type", R"({"uav": {"max_speed_mps": "fast"}})", "uav.max_speed_mps"},
                      BadJson{"unknown field", R"({"wrold": 1})", "wrold"},
                      BadJson{"mover mode", R"({"world": {"moving_obstacles": [{"waypoints_m": [[1,1,1]],
                               "speed_mps": 1, "mode": "zigzag"}]}})",
                              "world.moving_obstacles[0].mode"},
                      BadJson{"timed mover times",
                              R"({"world": {"moving_obstacles": [{"waypoints_m": [[1,1,1], [9,9,9]],
                               "speed_mps": 1, "mode": "timed", "times_s": [0]}]}})",
                              "world.moving_obstacles[0].times_s"},
                      BadJson{"times of a cyclic mover", R"({"world": {"moving_obstacles": [{"waypoints_m": [[1,1,1]],
                               "speed_mps": 1, "times_s": [0]}]}})",
                              "world.moving_obstacles[0].times_s"},
                      BadJson{"terrain rows", R"({"world": {"terrain_m": [[0, 0]]}})", "world.terrain_m"},
                      BadJson{"load", R"({"load_kg": -2})", "load_kg"}),
    [](const ::testing::TestParamInfo<BadJson>& info) {
      std::string n = info.param.label;
      for (char& c : n) {
        if (c == ' ') c = '_';
      }
      return n;
    });

TEST(ScenarioJson, MissingAndMalformedFiles) {
  test::TempDir tmp;
  try {
    (void)io::loadScenario(tmp.file("absent.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  const std::string bad = tmp.write("bad.json", "{\"version\": 1, \"world\": {");
  try {
    (void)io::loadScenario(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), bad);
    EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
  }
}

}  // namespace
}  // namespace gmaponet::core
