#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/io/movingai.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core::io {
namespace {

TEST(MovingAiIo, ReadsTheBenchmarkFiles) {
  const VoxelGrid den = readMovingAiMap(test::dataPath("movingai/2d/den312d.map"));
  EXPECT_EQ(den.nx(), 65);
  EXPECT_EQ(den.ny(), 81);
  EXPECT_TRUE(den.is2D());
  EXPECT_TRUE(den.occupied({0, 0, 0}));  // the border is 'T'
  const auto scen = readMovingAiScen(test::dataPath("movingai/2d/den312d.map.scen"));
  ASSERT_EQ(scen.size(), 320u);
  EXPECT_EQ(scen[0].map_name, "den312d.map");
  EXPECT_EQ(scen[0].start, (Cell{10, 11, 0}));
  EXPECT_DOUBLE_EQ(scen[0].optimal_length, 3.41421);
  const VoxelGrid simple = readMovingAi3dMap(test::dataPath("movingai/3d/Simple.3dmap"));
  EXPECT_EQ(simple.nx(), 105);
  EXPECT_EQ(simple.ny(), 132);
  EXPECT_EQ(simple.nz(), 105);
  EXPECT_EQ(simple.occupiedCount(), 512u);
  EXPECT_TRUE(simple.occupied({50, 50, 50}));
  const auto s3 = readMovingAi3dScen(test::dataPath("movingai/3d/Simple.3dmap.3dscen"));
  ASSERT_EQ(s3.size(), 10000u);
  EXPECT_EQ(s3[0].map_name, "Simple.3dmap");
  EXPECT_EQ(s3[0].goal, (Cell{48, 85, 45}));
}

TEST(MovingAiIo, WriteThenReadIsIdentity) {
  test::TempDir tmp;
  const VoxelGrid den = readMovingAiMap(test::dataPath("movingai/2d/den312d.map"));
  EXPECT_EQ(readMovingAiMap(tmp.write("den.map", formatMovingAiMap(den))), den);
  const VoxelGrid simple = readMovingAi3dMap(test::dataPath("movingai/3d/Simple.3dmap"));
  EXPECT_EQ(readMovingAi3dMap(tmp.write("s.3dmap", formatMovingAi3dMap(simple))), simple);
}

// Each malformed file gives one InputError naming the file and the line.
struct Malformed {
  const char* name;
  const char* content;
  const char* field;
  const char* words;
};

class MovingAiMalformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(MovingAiMalformed, NamesFileAndLine) {
  test::TempDir tmp;
  const Malformed m = GetParam();
  const std::string path = tmp.write(m.name, m.content);
  try {
    if (std::string(m.name).find("scen") != std::string::npos) {
      (void)readMovingAiAnyScen(path);
    } else {
      (void)readMovingAiAnyMap(path);
    }
    FAIL() << "no error for " << m.name;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.field(), m.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(m.words), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, MovingAiMalformed,
    ::testing::Values(
        Malformed{"truncated.map", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n", "line 7", "rows"},
        Malformed{"wide.map", "type octile\nheight 2\nwidth 3\nmap\n....\n...\n", "line 5", "characters"},
        Malformed{"badchar.map", "type octile\nheight 1\nwidth 3\nmap\n.x.\n", "line 5", "bad map character"},
        Malformed{"zero.map", "type octile\nheight 0\nwidth 3\nmap\n", "line 2", "positive"},
        Malformed{"header.map", "type octile\nheigth 2\nwidth 3\nmap\n", "line 2", "height"},
        Malformed{"bad.3dmap", "voxel 4 4 4\n1 2 3\n1 2\n", "line 3", "x y z"},
        Malformed{"outside.3dmap", "voxel 4 4 4\n1 2 9\n", "line 2", "outside"},
        Malformed{"neg.3dmap", "voxel 4 -4 4\n", "line 1", "positive"},
        Malformed{"short.scen", "version 1\n0\tm.map\t10\t10\t1\t1\t2\n", "line 2", "expected"},
        Malformed{"outside.scen", "version 1\n0\tm.map\t10\t10\t1\t1\t12\t2\t5.0\n", "line 2", "outside"},
        Malformed{"empty.scen", "version 1\n", "line 1", "no problems"},
        Malformed{"short.3dscen", "version 1\nA.3dmap\n1 2 3 4 5 6\n", "line 3", "expected"}),
    [](const ::testing::TestParamInfo<Malformed>& info) {
      std::string n = info.param.name;
      for (char& c : n) {
        if (c == '.' || c == '-') c = '_';
      }
      return n;
    });

TEST(MovingAiIo, MissingFile) {
  EXPECT_THROW((void)readMovingAiMap("/nonexistent/x.map"), InputError);
  EXPECT_THROW((void)readMovingAiAnyMap("x.txt"), InputError);
}

}  // namespace
}  // namespace gmaponet::core::io
