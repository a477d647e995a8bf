#include "core/io/octomap_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <octomap/OcTree.h>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "core/output_files.hpp"
#include "core/resource_limits.hpp"

namespace gmaponet::core::io {

namespace {

constexpr const char* kFileHeader = "# Octomap OcTree binary file";

struct Header {
  std::string id;
  std::size_t size = 0;
  double resolution = 0.0;
};

// Reads the text header up to and including the "data" line, checking every field.
Header readHeader(std::istream& in, const std::string& path) {
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& problem) { throw InputError(path, "line " + std::to_string(number), problem); };
  ++number;
  if (!std::getline(in, line)) fail("empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.rfind(kFileHeader, 0) != 0)
    fail("not an OctoMap binary file (expected \"" + std::string(kFileHeader) + "\")");
  Header h;
  bool have_size = false;
  bool have_res = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "data") {
      if (h.id.empty()) fail("header has no \"id\" line");
      if (!have_size) fail("header has no \"size\" line");
      if (!have_res) fail("header has no \"res\" line");
      return h;
    }
    if (key == "id") {
      ls >> h.id;
      if (h.id != "OcTree") fail("unsupported tree type \"" + excerpt(h.id) + "\" (expected OcTree)");
    } else if (key == "size") {
      long long n = -1;
      if (!(ls >> n) || n < 0) fail("bad node count in \"" + excerpt(line) + "\"");
      h.size = static_cast<std::size_t>(n);
      have_size = true;
    } else if (key == "res") {
      if (!(ls >> h.resolution) || !(h.resolution > 0.0) || !std::isfinite(h.resolution)) {
        fail("bad resolution in \"" + excerpt(line) + "\"");
      }
      have_res = true;
    } else {
      fail("unknown header line \"" + excerpt(line) + "\"");
    }
  }
  throw InputError(path, "line " + std::to_string(number + 1), "file ends before the \"data\" line");
}

// OctoMap's own reader trusts its input: at the end of the stream it keeps expanding the bits it
// last read (eight children that all "have children", sixteen levels deep: an 8^16-node tree out of a
// few bytes), and it never limits the depth. So the serialised tree is walked here first, without
// allocating a node: one record of 2 bytes per node with children, 2 bits per child (00 unknown,
// 01 occupied leaf, 10 free leaf, 11 has children), pre-order. Returns the node count.
std::size_t checkTreeData(const std::string& bytes, std::size_t begin, const std::string& path) {
  constexpr int kMaxDepth = 16;  // octomap::OcTree keys have 16 bits: leaves sit at depth 16 at most
  std::vector<int> pending{0};   // depths of the nodes whose records are still to come
  std::size_t pos = begin;
  std::size_t nodes = 1;
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    if (bytes.size() - pos < 2) {
      throw InputError(path, "data",
                       "truncated tree data (a node record is missing at byte " + std::to_string(pos) + ")");
    }
    const auto bits = static_cast<unsigned>(static_cast<unsigned char>(bytes[pos])) |
                      (static_cast<unsigned>(static_cast<unsigned char>(bytes[pos + 1])) << 8);
    pos += 2;
    for (int child = 0; child < 8; ++child) {
      const unsigned code = (bits >> (2 * child)) & 3u;
      if (code == 0) continue;
      ++nodes;
      if (code == 3) {
        if (depth + 1 >= kMaxDepth) throw InputError(path, "data", "tree deeper than 16 levels");
        pending.push_back(depth + 1);
      }
    }
  }
  if (pos != bytes.size()) throw InputError(path, "data", "unexpected bytes after the tree data");
  return nodes;
}

}  // namespace

OctomapGrid parseOctomap(const std::string& bytes, const std::string& source, double resolution_m) {
  const std::string& path = source;
  if (!(resolution_m >= 0.0) || !std::isfinite(resolution_m)) {
    throw InputError(source, "resolution", "must be a finite number >= 0");
  }
  std::istringstream in(bytes, std::ios::binary);
  const Header header = readHeader(in, path);
  // Every node with children takes two bytes (its children's states); leaves live in those bits, so
  // a tree of N nodes needs at least (N - 1) / 4 bytes. A larger count cannot be what follows.
  // tellg() is -1 when the "data" line ended the file (no newline): then nothing follows it.
  const std::streamoff here = in.tellg();
  const std::size_t data_begin = here < 0 ? bytes.size() : std::min(bytes.size(), static_cast<std::size_t>(here));
  const auto data_bytes = static_cast<std::uint64_t>(bytes.size() - data_begin);
  if (header.size > 4 * data_bytes + 1) {
    throw InputError(path, "size",
                     "header says " + std::to_string(header.size) + " nodes, but only " + std::to_string(data_bytes) +
                         " bytes of tree data follow");
  }
  // Resolutions this far apart from the leaf size are typing errors, and would overflow the key math.
  const double res = resolution_m > 0.0 ? resolution_m : header.resolution;
  if (res < 1e-6 || res > 1e6 || header.resolution < 1e-6 || header.resolution > 1e6) {
    throw InputError(path, resolution_m > 0.0 ? "resolution" : "res", "resolution must lie in [1e-6, 1e6] m");
  }
  const std::size_t nodes = checkTreeData(bytes, data_begin, path);
  if (nodes != header.size) {
    throw InputError(path, "size",
                     "header says " + std::to_string(header.size) + " nodes, data holds " + std::to_string(nodes));
  }
  // An inner node of octomap::OcTree costs about 100 bytes (node, child array, allocator overhead).
  if (const std::string problem =
          memoryLimitProblem(100.0 * static_cast<double>(nodes), "a tree of " + std::to_string(nodes) + " nodes");
      !problem.empty()) {
    throw InputError(path, "size", problem);
  }
  octomap::OcTree tree(header.resolution);
  if (header.size > 0) {
    tree.readBinaryData(in);
    if (!in) throw InputError(path, "data", "truncated or corrupt tree data");
    if (tree.size() != header.size) {
      throw InputError(
          path, "size",
          "header says " + std::to_string(header.size) + " nodes, data holds " + std::to_string(tree.size()));
    }
  }
  char extra = 0;
  if (in.get(extra)) throw InputError(path, "data", "unexpected bytes after the tree data");
  if (header.size == 0 || tree.size() == 0) throw InputError(path, "size", "the tree is empty");

  double min_x, min_y, min_z, max_x, max_y, max_z;
  tree.getMetricMin(min_x, min_y, min_z);
  tree.getMetricMax(max_x, max_y, max_z);
  const Vec3 lo(std::floor(min_x / res + 1e-9) * res, std::floor(min_y / res + 1e-9) * res,
                std::floor(min_z / res + 1e-9) * res);
  const Vec3 extent = Vec3(max_x, max_y, max_z) - lo;
  // Counts as doubles first: a tiny resolution over a large tree must not overflow an int.
  const auto cells = [&](double e) { return std::max(1.0, std::ceil(e / res - 1e-9)); };
  const double fx = cells(extent.x());
  const double fy = cells(extent.y());
  const double fz = cells(extent.z());
  if (!(fx <= 1e6 && fy <= 1e6 && fz <= 1e6)) {
    throw InputError(path, resolution_m > 0.0 ? "resolution" : "res",
                     "a " + std::to_string(res) + " m grid over this map would have more than 1e6 cells on an axis");
  }
  const int nx = static_cast<int>(fx);
  const int ny = static_cast<int>(fy);
  const int nz = static_cast<int>(fz);
  checkGridLimits(nx, ny, nz, path, resolution_m > 0.0 ? "resolution" : "res");
  OctomapGrid out{VoxelGrid(nx, ny, nz, res), lo, header.resolution, header.size};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const Vec3 c(it.getX(), it.getY(), it.getZ());
    const Vec3 a = (c - Vec3::Constant(half) - lo) / res;
    const Vec3 b = (c + Vec3::Constant(half) - lo) / res;
    const int x0 = std::max(0, static_cast<int>(std::floor(a.x() + 1e-9)));
    const int y0 = std::max(0, static_cast<int>(std::floor(a.y() + 1e-9)));
    const int z0 = std::max(0, static_cast<int>(std::floor(a.z() + 1e-9)));
    const int x1 = std::min(nx, static_cast<int>(std::ceil(b.x() - 1e-9)));
    const int y1 = std::min(ny, static_cast<int>(std::ceil(b.y() - 1e-9)));
    const int z1 = std::min(nz, static_cast<int>(std::ceil(b.z() - 1e-9)));
    for (int z = z0; z < z1; ++z)
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) out.grid.setOccupied({x, y, z});
  }
  return out;
}

OctomapGrid readOctomap(const std::string& path, double resolution_m) {
  return parseOctomap(readInputFile(path), path, resolution_m);
}

void writeOctomap(const VoxelGrid& grid, const Vec3& min_corner_m, const std::string& path) {
  octomap::OcTree tree(grid.cellSize());
  for (std::size_t i = 0; i < grid.cellCount(); ++i) {
    const Vec3 p = grid.center(grid.cellOf(i)) + min_corner_m;
    tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                    grid.occupiedIndex(i), true);
  }
  tree.updateInnerOccupancy();
  std::ostringstream os(std::ios::binary);
  if (!tree.writeBinary(os)) throw std::runtime_error(path + ": OctoMap could not serialise the tree");
  writeFileAtomic(path, os.str());
}

}  // namespace gmaponet::core::io
