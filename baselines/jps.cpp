#include "baselines/jps.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <vector>

namespace gmaponet::baselines {

using core::Cell;
using core::PlanResult;
using core::PlanStatus;

void JpsSettings::validate() const {
  if (connectivity && *connectivity != core::Connectivity::Eight) {
    throw std::invalid_argument("jps.connectivity must be 8 (jump point search here prunes 2D 8-connected grids), got " +
                                core::toString(*connectivity));
  }
  if (!(time_budget_ms >= 0.0)) throw std::invalid_argument("jps.time_budget_ms must be >= 0");
}

namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kNoJump = std::numeric_limits<int>::min();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Lines of a grid as bits, one per cell (1: free): the rows, or the columns of the transposed grid.
// Each line is padded with kPad blocked cells at both ends, and there is one blocked line before the
// first and after the last, so that every read a jump makes near the border sees "blocked".
class BitLines {
 public:
  void reset(int lines, int length) {
    words_ = static_cast<std::size_t>(length + 2 * kPad) / 64 + 2;
    bits_.assign(words_ * static_cast<std::size_t>(lines + 2), 0);
  }
  void setFree(int line, int at) {
    const std::size_t p = static_cast<std::size_t>(at + kPad);
    bits_[static_cast<std::size_t>(line + 1) * words_ + (p >> 6)] |= std::uint64_t{1} << (p & 63);
  }
  // Cell `at` of `line` (line in [−1, lines], at in [−kPad, length + kPad)).
  bool free(int line, int at) const {
    const std::size_t p = static_cast<std::size_t>(at + kPad);
    return (bits_[static_cast<std::size_t>(line + 1) * words_ + (p >> 6)] >> (p & 63)) & 1u;
  }
  // The forced-neighbour lines of `free` for a straight step in direction dir (+1 or −1): bit p of
  // line l is set when a side line (l − 1 or l + 1) is free at p and blocked at p − dir.
  void forcedFrom(const BitLines& free, int dir) {
    words_ = free.words_;
    const std::size_t lines = free.bits_.size() / words_;
    bits_.assign(free.bits_.size(), 0);
    for (std::size_t l = 1; l + 1 < lines; ++l)
      for (int side : {-1, 1}) {
        const std::uint64_t* w = free.bits_.data() + (l + static_cast<std::size_t>(side)) * words_;
        std::uint64_t* out = bits_.data() + l * words_;
        for (std::size_t i = 0; i < words_; ++i) {
          const std::uint64_t before = i > 0 ? w[i - 1] : 0;
          const std::uint64_t after = i + 1 < words_ ? w[i + 1] : 0;
          const std::uint64_t back = dir > 0 ? (w[i] << 1) | (before >> 63) : (w[i] >> 1) | (after << 63);
          out[i] |= w[i] & ~back;
        }
      }
  }
  // Cells at … at + 63 of `line`, bit i for cell at + i (at ≥ −kPad, at ≤ length + kPad − 64).
  std::uint64_t window(int line, int at) const {
    const std::uint64_t* w = bits_.data() + static_cast<std::size_t>(line + 1) * words_;
    const std::size_t p = static_cast<std::size_t>(at + kPad);
    const std::size_t i = p >> 6;
    const unsigned s = static_cast<unsigned>(p & 63);
    return s == 0 ? w[i] : (w[i] >> s) | (w[i + 1] << (64 - s));
  }

 private:
  static constexpr int kPad = 64;
  std::size_t words_ = 0;
  std::vector<std::uint64_t> bits_;
};

// One direction of the packed grid (its rows, or its columns): the free cells and, per direction of
// travel, the cells with a forced neighbour.
struct PackedLines {
  BitLines free;
  BitLines ahead;   ///< forced when travelling towards higher positions
  BitLines behind;  ///< forced when travelling towards lower positions
};

// The straight jump along `line` from position `at` (exclusive) in direction dir (+1 or −1): the first
// position that is a jump point, or kNoJump when a blocked cell comes first. A jump point is the goal
// (`goal_at` when the goal lies on this line, else kNoJump) or a free cell with a forced neighbour: a
// side cell that is free while the side cell one step back is blocked (no corner cutting: the parent
// cannot reach that side cell diagonally). 64 cells per step.
int scan(const PackedLines& g, int line, int at, int dir, int goal_at) {
  const bool has_goal = goal_at != kNoJump;
  if (dir > 0) {
    for (int x0 = at + 1;; x0 += 64) {
      const std::uint64_t blocked = ~g.free.window(line, x0);
      std::uint64_t stop = g.ahead.window(line, x0);
      if (has_goal && goal_at >= x0 && goal_at - x0 < 64) stop |= std::uint64_t{1} << (goal_at - x0);
      if (blocked | stop) {
        const int kb = blocked ? __builtin_ctzll(blocked) : 64;
        const int ks = stop ? __builtin_ctzll(stop) : 64;
        return ks < kb ? x0 + ks : kNoJump;
      }
    }
  }
  for (int x0 = at - 1;; x0 -= 64) {
    const int base = x0 - 63;  // bit 63 is x0, bit 63 − k is x0 − k
    const std::uint64_t blocked = ~g.free.window(line, base);
    std::uint64_t stop = g.behind.window(line, base);
    if (has_goal && goal_at <= x0 && x0 - goal_at < 64) stop |= std::uint64_t{1} << (goal_at - base);
    if (blocked | stop) {
      const int kb = blocked ? __builtin_clzll(blocked) : 64;
      const int ks = stop ? __builtin_clzll(stop) : 64;
      return ks < kb ? x0 - ks : kNoJump;
    }
  }
}

struct OpenEntry {
  double f;
  double g;
  std::uint32_t cell;
};

// Min-heap on f, ties broken towards larger g.
struct OpenLess {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const { return a.f > b.f || (a.f == b.f && a.g < b.g); }
};

inline double octile(int ax, int ay, int bx, int by) {
  const int dx = std::abs(ax - bx);
  const int dy = std::abs(ay - by);
  return dx < dy ? kSqrt2 * dx + (dy - dx) : kSqrt2 * dy + (dx - dy);
}

inline int sign(int v) { return (v > 0) - (v < 0); }

struct Free {
  void operator()(void* p) const { std::free(p); }
};

}  // namespace

struct Jps::Memory {
  // The packed grid and the occupancy it was built from (to recognise the same grid next time).
  PackedLines rows;
  PackedLines cols;
  std::vector<std::uint8_t> source;
  std::uint64_t revision = 0;  // core::VoxelGrid::revision() of the grid `source` was last found equal to (0: none)
  int nx = -1;
  int ny = -1;
  // Node memory over every cell, reused between queries: g, the parent jump point and a stamp (the
  // generation: open; generation + 1: closed; below: not seen by this query).
  std::unique_ptr<double[], Free> g;
  std::unique_ptr<std::uint32_t[], Free> parent;
  std::unique_ptr<std::uint32_t[], Free> stamp;
  std::size_t size = 0;
  std::uint32_t generation = 0;
  std::vector<OpenEntry> open;
  std::vector<std::uint32_t> jumps;  // the last path's jump points, start first
  // Per cell and straight direction (+x, −x, +y, −y), the result of the straight jump from it without
  // a goal: d > 0, a jump point d cells on; d < 0, the first blocked cell −d cells on and no jump
  // point before it. Built with the packed grid when both sides are below 32767 cells (else empty,
  // and the jumps scan the bit lines).
  std::vector<std::int16_t> run[4];

  void assignGrid(const core::VoxelGrid& grid) {
    // The same grid object, unchanged since: constant time (the byte comparison below reads every
    // cell, which on large maps cost more than the search itself).
    if (grid.revision() == revision) return;
    const std::size_t n = grid.cellCount();
    const std::uint8_t* occ = grid.occupancyData();
    if (grid.nx() == nx && grid.ny() == ny && source.size() == n && std::memcmp(source.data(), occ, n) == 0) {
      revision = grid.revision();
      return;
    }
    revision = 0;  // until the rebuild below is complete
    nx = grid.nx();
    ny = grid.ny();
    source.assign(occ, occ + n);
    rows.free.reset(ny, nx);
    cols.free.reset(nx, ny);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (!occ[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)]) {
          rows.free.setFree(y, x);
          cols.free.setFree(x, y);
        }
    for (PackedLines* lines : {&rows, &cols}) {
      lines->ahead.forcedFrom(lines->free, 1);
      lines->behind.forcedFrom(lines->free, -1);
    }
    buildRuns();
    revision = grid.revision();
  }

  // The straight jumps of every cell, from the far end of each line backwards (the jump from a cell
  // is the next cell's, one longer, unless the next cell is blocked or itself a jump point).
  void buildRuns() {
    constexpr int kMaxSide = 32767;
    for (auto& r : run) r.clear();
    if (nx >= kMaxSide || ny >= kMaxSide) return;
    for (auto& r : run) r.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
    auto at = [this](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x); };
    auto step = [](bool blocked, bool forced, std::int16_t next) -> std::int16_t {
      if (blocked) return -1;
      if (forced) return 1;
      return static_cast<std::int16_t>(next > 0 ? next + 1 : next - 1);
    };
    for (int y = 0; y < ny; ++y) {
      for (int x = nx - 1; x >= 0; --x) {  // +x: the cell ahead is x + 1
        const bool edge = x + 1 >= nx;
        run[0][at(x, y)] = step(edge || !rows.free.free(y, x + 1), !edge && rows.ahead.free(y, x + 1),
                                edge ? std::int16_t{-1} : run[0][at(x + 1, y)]);
      }
      for (int x = 0; x < nx; ++x) {  // −x
        const bool edge = x == 0;
        run[1][at(x, y)] = step(edge || !rows.free.free(y, x - 1), !edge && rows.behind.free(y, x - 1),
                                edge ? std::int16_t{-1} : run[1][at(x - 1, y)]);
      }
    }
    for (int x = 0; x < nx; ++x) {
      for (int y = ny - 1; y >= 0; --y) {  // +y
        const bool edge = y + 1 >= ny;
        run[2][at(x, y)] = step(edge || !cols.free.free(x, y + 1), !edge && cols.ahead.free(x, y + 1),
                                edge ? std::int16_t{-1} : run[2][at(x, y + 1)]);
      }
      for (int y = 0; y < ny; ++y) {  // −y
        const bool edge = y == 0;
        run[3][at(x, y)] = step(edge || !cols.free.free(x, y - 1), !edge && cols.behind.free(x, y - 1),
                                edge ? std::int16_t{-1} : run[3][at(x, y - 1)]);
      }
    }
  }

  void resetNodes(std::size_t n) {
    if (n != size) {
      g.reset(static_cast<double*>(std::malloc(n * sizeof(double))));
      parent.reset(static_cast<std::uint32_t*>(std::malloc(n * sizeof(std::uint32_t))));
      stamp.reset(static_cast<std::uint32_t*>(std::calloc(n, sizeof(std::uint32_t))));
      if (!g || !parent || !stamp) throw std::bad_alloc();
      size = n;
      generation = 0;
    }
    generation += 2;
    if (generation == 0 || generation == 1) {  // wrapped after 2^31 queries
      std::memset(stamp.get(), 0, n * sizeof(std::uint32_t));
      generation = 2;
    }
    open.clear();
  }
  double gOf(std::uint32_t c) const { return stamp[c] >= generation ? g[c] : kInf; }
  bool closed(std::uint32_t c) const { return stamp[c] == generation + 1; }

  // A* over jump points (Harabor & Grastien 2011, Algorithm 1) on the packed grid.
  PlanResult search(const core::VoxelGrid& grid, const core::PlanQuery& query, const JpsSettings& settings);
};

Jps::Jps(JpsSettings settings) : settings_(settings), memory_(std::make_unique<Memory>()) { settings_.validate(); }
Jps::~Jps() = default;
Jps::Jps(Jps&&) noexcept = default;
Jps& Jps::operator=(Jps&&) noexcept = default;

PlanResult Jps::Memory::search(const core::VoxelGrid& grid, const core::PlanQuery& query,
                               const JpsSettings& settings) {
  Memory& m = *this;
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const int nx = grid.nx();
  const int gx = query.goal.x;
  const int gy = query.goal.y;
  const PackedLines& rows = m.rows;
  const PackedLines& cols = m.cols;
  auto free = [&](int x, int y) { return rows.free.free(y, x); };
  auto index = [nx](int x, int y) { return static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(nx) + static_cast<std::uint32_t>(x); };

  // Straight jumps from (x, y): the position of the jump point along the row (dx) or the column
  // (dy), or kNoJump. From the per-cell tables when there are, else by scanning the bit lines.
  const bool tables = !m.run[0].empty();
  auto along = [&](int k, int at, int dir, int goal_at, std::uint32_t cell, const PackedLines& lines, int line) {
    if (!tables) return scan(lines, line, at, dir, goal_at);
    const int d = m.run[k][cell];
    if (goal_at != kNoJump) {
      const int to_goal = (goal_at - at) * dir;
      if (to_goal > 0 && (d > 0 ? to_goal <= d : to_goal < -d)) return goal_at;
    }
    return d > 0 ? at + dir * d : kNoJump;
  };
  auto jumpX = [&](int x, int y, int dx) {
    return along(dx > 0 ? 0 : 1, x, dx, y == gy ? gx : kNoJump, index(x, y), rows, y);
  };
  auto jumpY = [&](int x, int y, int dy) {
    return along(dy > 0 ? 2 : 3, y, dy, x == gx ? gy : kNoJump, index(x, y), cols, x);
  };

  // Diagonal jump from (x, y): steps while the diagonal move is legal (both cells beside it and the
  // target free) and stops at the goal or at a cell from which a straight jump along either component
  // finds a jump point. A diagonal step has no forced neighbour under the no-corner-cutting rule.
  auto jumpDiagonal = [&](int& x, int& y, int dx, int dy) {
    for (;;) {
      if (!free(x + dx, y) || !free(x, y + dy) || !free(x + dx, y + dy)) return false;
      x += dx;
      y += dy;
      if (x == gx && y == gy) return true;
      if (jumpX(x, y, dx) != kNoJump || jumpY(x, y, dy) != kNoJump) return true;
    }
  };

  PlanResult result;
  m.resetNodes(grid.cellCount());
  const std::uint32_t start = index(query.start.x, query.start.y);
  const std::uint32_t goal = index(gx, gy);
  m.stamp[start] = m.generation;
  m.g[start] = 0.0;
  m.parent[start] = kNone;
  m.open.push_back({octile(query.start.x, query.start.y, gx, gy), 0.0, start});
  std::uint64_t expansions = 0;
  std::uint64_t generated = 1;
  bool found = false;

  while (!m.open.empty()) {
    std::pop_heap(m.open.begin(), m.open.end(), OpenLess{});
    const OpenEntry top = m.open.back();
    m.open.pop_back();
    if (m.closed(top.cell) || top.g > m.g[top.cell]) continue;  // stale entry
    m.stamp[top.cell] = m.generation + 1;
    if (top.cell == goal) {
      found = true;
      break;
    }
    ++expansions;
    if ((expansions & 1023u) == 0) {
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();
      if ((settings.max_expansions && expansions >= settings.max_expansions) ||
          (settings.time_budget_ms > 0.0 && ms > settings.time_budget_ms)) {
        result.status = PlanStatus::Timeout;
        result.message = "search budget exhausted after " + std::to_string(expansions) + " expansions";
        break;
      }
    }
    const int x = static_cast<int>(top.cell % static_cast<std::uint32_t>(nx));
    const int y = static_cast<int>(top.cell / static_cast<std::uint32_t>(nx));
    auto push = [&](int jx, int jy) {
      const std::uint32_t j = index(jx, jy);
      const int ax = std::abs(jx - x);
      const int ay = std::abs(jy - y);
      const double g = top.g + (ax == ay ? kSqrt2 * ax : static_cast<double>(ax + ay));  // one straight or diagonal run
      if (m.closed(j) || g >= m.gOf(j)) return;
      m.stamp[j] = m.generation;
      m.g[j] = g;
      m.parent[j] = top.cell;
      m.open.push_back({g + octile(jx, jy, gx, gy), g, j});
      std::push_heap(m.open.begin(), m.open.end(), OpenLess{});
      ++generated;
    };
    auto jump = [&](int dx, int dy) {
      if (dx != 0 && dy != 0) {
        int jx = x;
        int jy = y;
        if (jumpDiagonal(jx, jy, dx, dy)) push(jx, jy);
      } else if (dx != 0) {
        const int jx = jumpX(x, y, dx);
        if (jx != kNoJump) push(jx, y);
      } else {
        const int jy = jumpY(x, y, dy);
        if (jy != kNoJump) push(x, jy);
      }
    };
    const std::uint32_t p = m.parent[top.cell];
    if (p == kNone) {  // the start: every direction
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx != 0 || dy != 0) jump(dx, dy);
      continue;
    }
    const int dx = sign(x - static_cast<int>(p % static_cast<std::uint32_t>(nx)));
    const int dy = sign(y - static_cast<int>(p / static_cast<std::uint32_t>(nx)));
    if (dx != 0 && dy != 0) {  // diagonal: the two components and the diagonal itself
      jump(dx, 0);
      jump(0, dy);
      jump(dx, dy);
    } else if (dx != 0) {  // horizontal: straight on, and each forced side with its diagonal
      jump(dx, 0);
      for (int s = -1; s <= 1; s += 2)
        if (free(x, y + s) && !free(x - dx, y + s)) {
          jump(0, s);
          jump(dx, s);
        }
    } else {  // vertical
      jump(0, dy);
      for (int s = -1; s <= 1; s += 2)
        if (free(x + s, y) && !free(x + s, y - dy)) {
          jump(s, 0);
          jump(s, dy);
        }
    }
  }

  result.counters["expansions"] = static_cast<double>(expansions);
  result.counters["generated"] = static_cast<double>(generated);
  if (!found) {
    if (result.status != PlanStatus::Timeout) {
      result.status = PlanStatus::NoPath;
      result.message = "goal not reachable from start";
    }
    return result;
  }
  // The jump points back to the start, then every cell between them (one per move). Runs between
  // jump points are straight or diagonal, so the path turns only at jump points: the waypoints (start,
  // turns, goal, as core::turnIndices gives them) come from the jump points directly.
  std::vector<std::uint32_t>& jumps = m.jumps;
  jumps.clear();
  for (std::uint32_t k = goal; k != kNone; k = m.parent[k]) jumps.push_back(k);
  std::reverse(jumps.begin(), jumps.end());
  auto cellAt = [nx, z = query.start.z](std::uint32_t k) {
    return Cell{static_cast<int>(k % static_cast<std::uint32_t>(nx)), static_cast<int>(k / static_cast<std::uint32_t>(nx)), z};
  };
  std::size_t moves = 0;
  for (std::size_t i = 1; i < jumps.size(); ++i) {
    const Cell a = cellAt(jumps[i - 1]);
    const Cell b = cellAt(jumps[i]);
    moves += static_cast<std::size_t>(std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)));
  }
  std::vector<Cell> cells(moves + 1);
  cells[0] = cellAt(jumps.front());
  result.waypoints_m.reserve(jumps.size());
  result.waypoints_m.push_back(grid.center(cells[0]));
  std::size_t n = 0;  // index of the last cell written
  int last_sx = 0;
  int last_sy = 0;
  for (std::size_t i = 1; i < jumps.size(); ++i) {
    const Cell t = cellAt(jumps[i]);
    const Cell from = cells[n];
    const int sx = sign(t.x - from.x);
    const int sy = sign(t.y - from.y);
    if (i > 1 && (sx != last_sx || sy != last_sy)) result.waypoints_m.push_back(grid.center(from));  // a turn
    last_sx = sx;
    last_sy = sy;
    const int run = std::max(std::abs(t.x - from.x), std::abs(t.y - from.y));
    for (int k = 1; k <= run; ++k) {
      Cell& c = cells[++n];
      c.x = from.x + k * sx;
      c.y = from.y + k * sy;
      c.z = from.z;
    }
  }
  if (cells.size() > 1) result.waypoints_m.push_back(grid.center(cells.back()));
  result.status = PlanStatus::Success;
  result.length_m = m.g[goal] * grid.cellSize();
  result.cells = std::move(cells);
  return result;
}

PlanResult Jps::plan(const core::World& world, const core::PlanQuery& query) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  std::string why;
  const core::VoxelGrid& grid = world.grid();
  const PlanStatus ends = core::checkQueryEnds(world, query, &why);
  if (ends != PlanStatus::Success) {
    result.status = ends;
    result.message = why;
  } else if (!grid.is2D()) {
    result.status = PlanStatus::Failed;
    result.message =
        "jps searches 2D 8-connected grids; this world is 3D (26-connected jump point search is not implemented: "
        "use astar)";
  } else if (world.hasMovers() && !settings_.ignore_movers) {
    result.status = PlanStatus::Failed;
    result.message = "jps is a static planner and this world has moving obstacles (use astar, or ignore the movers)";
  } else if (grid.cellCount() >= kNone) {
    result.status = PlanStatus::Failed;
    result.message = "jps indexes cells with 32 bits; this grid has " + std::to_string(grid.cellCount()) + " cells";
  } else {
    memory_->assignGrid(grid);
    result = memory_->search(grid, query, settings_);
  }
  result.planning_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace gmaponet::baselines
