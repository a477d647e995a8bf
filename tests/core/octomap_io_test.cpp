#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "core/error.hpp"
#include "core/io/octomap_io.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::core::io {
namespace {

// Occupied cells as integer keys in the map frame (corner / resolution + cell index).
std::set<std::tuple<long, long, long>> occupiedKeys(const OctomapGrid& m) {
  std::set<std::tuple<long, long, long>> keys;
  const double r = m.grid.cellSize();
  const long ox = std::lround(m.min_corner_m.x() / r);
  const long oy = std::lround(m.min_corner_m.y() / r);
  const long oz = std::lround(m.min_corner_m.z() / r);
  for (std::size_t i = 0; i < m.grid.cellCount(); ++i) {
    if (!m.grid.occupiedIndex(i)) continue;
    const Cell c = m.grid.cellOf(i);
    keys.emplace(ox + c.x, oy + c.y, oz + c.z);
  }
  return keys;
}

class OctomapFiles : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(OctomapFiles, ReadVoxeliseWriteRead) {
  const auto [file, source_res] = GetParam();
  const std::string path = test::dataPath(std::string("octomap/") + file);
  const OctomapGrid native = readOctomap(path);
  EXPECT_NEAR(native.source_resolution_m, source_res, 1e-9);
  EXPECT_NEAR(native.grid.cellSize(), source_res, 1e-9);
  EXPECT_GT(native.grid.occupiedCount(), 1000u);

  // Coarser planning grid: conservative, so every native occupied cell lies in an occupied coarse cell.
  const double coarse_res = 4 * source_res;
  const OctomapGrid coarse = readOctomap(path, coarse_res);
  EXPECT_NEAR(coarse.grid.cellSize(), coarse_res, 1e-12);
  EXPECT_LT(coarse.grid.cellCount(), native.grid.cellCount());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < native.grid.cellCount(); i += 7) {
    if (!native.grid.occupiedIndex(i)) continue;
    const Vec3 p = native.grid.center(native.grid.cellOf(i)) + native.min_corner_m - coarse.min_corner_m;
    EXPECT_TRUE(coarse.grid.occupied(coarse.grid.cellAt(p)));
    ++checked;
  }
  EXPECT_GT(checked, 100u);

  // Writing the coarse grid and reading it back at its resolution gives the same occupied cells.
  test::TempDir tmp;
  const std::string out = tmp.file("coarse.bt");
  writeOctomap(coarse.grid, coarse.min_corner_m, out);
  const OctomapGrid again = readOctomap(out);
  EXPECT_NEAR(again.grid.cellSize(), coarse_res, 1e-6);
  EXPECT_EQ(occupiedKeys(again), occupiedKeys(coarse));
  EXPECT_EQ(again.grid.nx(), coarse.grid.nx());
  EXPECT_EQ(again.grid.ny(), coarse.grid.ny());
  EXPECT_EQ(again.grid.nz(), coarse.grid.nz());
}

INSTANTIATE_TEST_SUITE_P(SharedData, OctomapFiles,
                         ::testing::Values(std::make_pair("geb079.bt", 0.08), std::make_pair("fr_078_tidyup.bt", 0.05)));

TEST(OctomapIo, MalformedFilesNameTheProblem) {
  test::TempDir tmp;
  const std::string original = test::readAll(test::dataPath("octomap/geb079.bt"));
  struct Case {
    std::string name;
    std::string content;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"empty.bt", "", "line 1"},
      {"text.bt", "hello\n", "line 1"},
      {"nores.bt", "# Octomap OcTree binary file\nid OcTree\nsize 3\ndata\n", "line 4"},
      {"badres.bt", "# Octomap OcTree binary file\nid OcTree\nsize 3\nres -1\ndata\n", "line 4"},
      {"type.bt", "# Octomap OcTree binary file\nid ColorOcTree\n", "line 2"},
      // Half the bytes cannot hold the declared node count: refused before the tree is read.
      {"halved.bt", original.substr(0, original.size() / 2), "size"},
      {"truncated.bt", original.substr(0, original.size() - 10), "data"},
      {"huge_count.bt", "# Octomap OcTree binary file\nid OcTree\nsize 4000000000\nres 0.1\ndata\nxx", "size"},
      {"trailing.bt", original + "garbage", "data"},
  };
  for (const auto& c : cases) {
    const std::string p = tmp.write(c.name, c.content);
    try {
      (void)readOctomap(p);
      ADD_FAILURE() << "no error for " << c.name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), p);
      EXPECT_EQ(e.field(), c.field) << c.name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace gmaponet::core::io
