#include "core/io/movingai.hpp"

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string_view>

#include "core/error.hpp"
#include "core/io/input_file.hpp"
#include "core/resource_limits.hpp"

namespace gmaponet::core::io {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Line-by-line reader over text in memory that remembers the line number for error messages and
// strips '\r'.
class LineReader {
 public:
  LineReader(const std::string& text, const std::string& source) : source_(source), text_(text) {}
  bool next(std::string& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line.assign(text_.substr(pos_, stop - pos_));
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  std::string expect(const std::string& what) {
    std::string line;
    if (!next(line)) fail("file ends early, expected " + what, number_ + 1);
    return line;
  }
  [[noreturn]] void fail(const std::string& problem, int line = -1) const {
    throw InputError(source_, "line " + std::to_string(line < 0 ? number_ : line), problem);
  }
  int number() const { return number_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

std::string quotedLine(const std::string& line) {
  return "\"" + excerpt(line) + "\"";
}

// Parses "<key> <int>" exactly.
int keyedInt(LineReader& r, const std::string& line, const std::string& key) {
  std::istringstream is(line);
  std::string k;
  long long v = 0;
  std::string rest;
  if (!(is >> k >> v) || k != key || (is >> rest))
    r.fail("expected \"" + key + " <integer>\", got " + quotedLine(line));
  if (v <= 0 || v > 1000000) r.fail(key + " must be a positive size up to 1000000, got " + std::to_string(v));
  return static_cast<int>(v);
}

std::string fileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

VoxelGrid parseMovingAiMap(const std::string& text, const std::string& source) {
  LineReader r(text, source);
  const std::string type = r.expect("\"type octile\"");
  if (type.rfind("type", 0) != 0) r.fail("expected \"type <name>\", got " + quotedLine(type));
  int height = 0;
  int width = 0;
  // height and width may come in either order.
  for (int k = 0; k < 2; ++k) {
    const std::string line = r.expect("\"height H\" / \"width W\"");
    if (line.rfind("height", 0) == 0) {
      height = keyedInt(r, line, "height");
    } else if (line.rfind("width", 0) == 0) {
      width = keyedInt(r, line, "width");
    } else {
      r.fail("expected \"height H\" or \"width W\", got " + quotedLine(line));
    }
  }
  if (height == 0 || width == 0) r.fail("needs both height and width");
  {
    const std::string problem = gridLimitProblem(width, height, 1);
    if (!problem.empty()) r.fail(problem);
  }
  if (r.expect("\"map\"") != "map") r.fail("expected \"map\"");
  // Rows are collected first, so that what is allocated never exceeds the bytes actually present.
  std::vector<std::uint8_t> blocked;
  std::string row;
  for (int y = 0; y < height; ++y) {
    if (!r.next(row))
      r.fail("map has " + std::to_string(y) + " rows, header says " + std::to_string(height), r.number() + 1);
    if (static_cast<int>(row.size()) != width) {
      r.fail("row has " + std::to_string(row.size()) + " characters, header says width " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      switch (row[static_cast<std::size_t>(x)]) {
        case '.':
        case 'G':
        case 'S':
          blocked.push_back(0);
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          blocked.push_back(1);
          break;
        default:
          r.fail("bad map character '" + excerpt(row.substr(static_cast<std::size_t>(x), 1)) + "' at column " +
                 std::to_string(x));
      }
    }
  }
  while (r.next(row)) {
    if (!row.empty()) r.fail("unexpected content after the last map row");
  }
  VoxelGrid grid(width, height, 1, 1.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]) {
        grid.setOccupied({x, y, 0});
      }
    }
  return grid;
}

VoxelGrid parseMovingAi3dMap(const std::string& text, const std::string& source) {
  LineReader r(text, source);
  const std::string header = r.expect("\"voxel X Y Z\"");
  std::istringstream hs(header);
  std::string key;
  long long nx = 0, ny = 0, nz = 0;
  std::string rest;
  if (!(hs >> key >> nx >> ny >> nz) || key != "voxel" || (hs >> rest)) {
    r.fail("expected \"voxel X Y Z\", got " + quotedLine(header));
  }
  if (nx <= 0 || ny <= 0 || nz <= 0 || nx > 1000000 || ny > 1000000 || nz > 1000000) {
    r.fail("sizes must be positive, up to 1000000");
  }
  {
    // A voxel list may be sparse, so the bytes present do not bound the grid: the limits do.
    const std::string problem = gridLimitProblem(nx, ny, nz);
    if (!problem.empty()) r.fail(problem);
  }
  VoxelGrid grid(static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz), 1.0);
  std::string line;
  while (r.next(line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    long long x = 0, y = 0, z = 0;
    if (!(ls >> x >> y >> z) || (ls >> rest)) r.fail("expected \"x y z\", got " + quotedLine(line));
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) r.fail("voxel outside the map: " + quotedLine(line));
    grid.setOccupied({static_cast<int>(x), static_cast<int>(y), static_cast<int>(z)});
  }
  return grid;
}

std::vector<MovingAiProblem> parseMovingAiScen(const std::string& text, const std::string& source) {
  LineReader r(text, source);
  const std::string version = r.expect("\"version 1\"");
  if (version.rfind("version", 0) != 0) r.fail("expected \"version N\", got " + quotedLine(version));
  std::vector<MovingAiProblem> out;
  std::string line;
  while (r.next(line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    MovingAiProblem p;
    std::string map;
    std::string rest;
    if (!(ls >> p.bucket >> map >> p.map_width >> p.map_height >> p.start.x >> p.start.y >> p.goal.x >> p.goal.y >>
          p.optimal_length) ||
        (ls >> rest)) {
      r.fail("expected \"bucket map width height sx sy gx gy optimal\", got " + quotedLine(line));
    }
    const int w = p.map_width;
    const int h = p.map_height;
    if (w <= 0 || h <= 0) r.fail("map width and height must be positive");
    if (p.start.x < 0 || p.start.y < 0 || p.start.x >= w || p.start.y >= h || p.goal.x < 0 || p.goal.y < 0 ||
        p.goal.x >= w || p.goal.y >= h) {
      r.fail("start or goal outside the " + std::to_string(w) + "x" + std::to_string(h) + " map");
    }
    if (!(p.optimal_length >= 0.0)) r.fail("optimal length must be >= 0");
    p.map_name = fileName(map);
    if (p.map_name.empty() || p.map_name == "." || p.map_name == "..")
      r.fail("expected a map file name, got " + quotedLine(map));
    p.line = r.number();
    out.push_back(std::move(p));
  }
  if (out.empty()) r.fail("no problems in the file");
  return out;
}

std::vector<MovingAiProblem> parseMovingAi3dScen(const std::string& text, const std::string& source) {
  LineReader r(text, source);
  const std::string version = r.expect("\"version 1\"");
  if (version.rfind("version", 0) != 0) r.fail("expected \"version N\", got " + quotedLine(version));
  std::string map = r.expect("the map file name");
  if (map.empty() || map.find(' ') != std::string::npos) r.fail("expected the map file name, got " + quotedLine(map));
  map = fileName(map);
  if (map.empty() || map == "." || map == "..") r.fail("expected the map file name, got " + quotedLine(map));
  std::vector<MovingAiProblem> out;
  std::string line;
  while (r.next(line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    MovingAiProblem p;
    double ratio = 0.0;
    std::string rest;
    if (!(ls >> p.start.x >> p.start.y >> p.start.z >> p.goal.x >> p.goal.y >> p.goal.z >> p.optimal_length >> ratio) ||
        (ls >> rest)) {
      r.fail("expected \"sx sy sz gx gy gz optimal ratio\", got " + quotedLine(line));
    }
    if (p.start.x < 0 || p.start.y < 0 || p.start.z < 0 || p.goal.x < 0 || p.goal.y < 0 || p.goal.z < 0) {
      r.fail("negative coordinate");
    }
    if (!(p.optimal_length >= 0.0)) r.fail("optimal cost must be >= 0");
    p.map_name = map;
    p.line = r.number();
    out.push_back(std::move(p));
  }
  if (out.empty()) r.fail("no problems in the file");
  return out;
}

VoxelGrid readMovingAiMap(const std::string& path) {
  return parseMovingAiMap(readInputFile(path), path);
}
VoxelGrid readMovingAi3dMap(const std::string& path) {
  return parseMovingAi3dMap(readInputFile(path), path);
}
std::vector<MovingAiProblem> readMovingAiScen(const std::string& path) {
  return parseMovingAiScen(readInputFile(path), path);
}
std::vector<MovingAiProblem> readMovingAi3dScen(const std::string& path) {
  return parseMovingAi3dScen(readInputFile(path), path);
}

VoxelGrid readMovingAiAnyMap(const std::string& path) {
  if (endsWith(path, ".3dmap")) return readMovingAi3dMap(path);
  if (endsWith(path, ".map")) return readMovingAiMap(path);
  throw InputError(path, "", "unknown map format (expected .map or .3dmap)");
}

std::vector<MovingAiProblem> readMovingAiAnyScen(const std::string& path) {
  if (endsWith(path, ".3dscen")) return readMovingAi3dScen(path);
  if (endsWith(path, ".scen")) return readMovingAiScen(path);
  throw InputError(path, "", "unknown scenario format (expected .scen or .3dscen)");
}

void checkProblemOnMap(const MovingAiProblem& p, const VoxelGrid& map, const std::string& scen_source) {
  const std::string field = "line " + std::to_string(p.line);
  if (p.map_width > 0 && (p.map_width != map.nx() || p.map_height != map.ny())) {
    throw InputError(scen_source, field,
                     "declares map '" + p.map_name + "' as " + std::to_string(p.map_width) + "x" +
                         std::to_string(p.map_height) + ", but the map is " + std::to_string(map.nx()) + "x" +
                         std::to_string(map.ny()));
  }
  if (!map.inBounds(p.start) || !map.inBounds(p.goal)) {
    throw InputError(scen_source, field, "start or goal outside map '" + p.map_name + "'");
  }
  if (map.occupied(p.start) || map.occupied(p.goal)) {
    throw InputError(
        scen_source, field,
        std::string(map.occupied(p.start) ? "start" : "goal") + " inside an obstacle of map '" + p.map_name + "'");
  }
}

std::string formatMovingAiMap(const VoxelGrid& grid) {
  std::ostringstream os;
  os << "type octile\nheight " << grid.ny() << "\nwidth " << grid.nx() << "\nmap\n";
  for (int y = 0; y < grid.ny(); ++y) {
    for (int x = 0; x < grid.nx(); ++x) os << (grid.occupied({x, y, 0}) ? '@' : '.');
    os << '\n';
  }
  return os.str();
}

std::string formatMovingAi3dMap(const VoxelGrid& grid) {
  std::ostringstream os;
  os << "voxel " << grid.nx() << ' ' << grid.ny() << ' ' << grid.nz() << '\n';
  for (std::size_t i = 0; i < grid.cellCount(); ++i) {
    if (!grid.occupiedIndex(i)) continue;
    const Cell c = grid.cellOf(i);
    os << c.x << ' ' << c.y << ' ' << c.z << '\n';
  }
  return os.str();
}

}  // namespace gmaponet::core::io
