#include "baselines/astar.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <new>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/reachability.hpp"

namespace gmaponet::baselines {

using core::Cell;
using core::Connectivity;
using core::Move;
using core::PlanResult;
using core::PlanStatus;

void AStarSettings::validate() const {
  if (connectivity) {
    (void)core::movesFor(*connectivity);
  }
  if (!(wait_cost_cells >= 0.0) || !std::isfinite(wait_cost_cells)) {
    throw std::invalid_argument("astar.wait_cost_cells must be >= 0");
  }
  if (max_steps < 0) throw std::invalid_argument("astar.max_steps must be >= 0");
  if (!(time_budget_ms >= 0.0)) throw std::invalid_argument("astar.time_budget_ms must be >= 0");
}

namespace {

constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Node memory for the static search: flat arrays over every cell, allocated once and reused. The
// stamp array comes zeroed from calloc, so the OS hands out pages only where a search has been:
// A1.3dmap (89 M cells) costs memory only around the explored region. A node records its g and the
// index of the move that reached it (the parent is the cell minus that move's offset).
class DenseStore {
 public:
  void reset(const core::VoxelGrid& grid, const std::vector<Move>& moves) {
    const std::size_t n = grid.cellCount();
    if (n != size_) {
      g_.reset(static_cast<double*>(std::malloc(n * sizeof(double))));
      via_.reset(static_cast<std::uint8_t*>(std::malloc(n)));
      stamp_.reset(static_cast<std::uint32_t*>(std::calloc(n, sizeof(std::uint32_t))));
      if (!g_ || !via_ || !stamp_) throw std::bad_alloc();
      size_ = n;
      generation_ = 0;
    }
    generation_ += 2;
    if (generation_ == 0 || generation_ == 1) {  // wrapped after 2^31 queries
      std::memset(stamp_.get(), 0, n * sizeof(std::uint32_t));
      generation_ = 2;
    }
    delta_.clear();
    const auto sy = static_cast<std::int64_t>(grid.nx());
    const auto sz = sy * grid.ny();
    for (const Move& m : moves) delta_.push_back(m.dx + m.dy * sy + m.dz * sz);
  }
  double g(std::uint64_t key) const { return stamp_[key] >= generation_ ? g_[key] : kInf; }
  bool closed(std::uint64_t key) const { return stamp_[key] == generation_ + 1; }
  void close(std::uint64_t key) { stamp_[key] = generation_ + 1; }
  void update(std::uint64_t key, double g, std::uint64_t /*parent*/, std::uint8_t move) {
    stamp_[key] = generation_;
    g_[key] = g;
    via_[key] = move;
  }
  void setStart(std::uint64_t key) { update(key, 0.0, kNone, kNoMove); }
  std::uint64_t parent(std::uint64_t key) const {
    const std::uint8_t m = via_[key];
    return m == kNoMove ? kNone : static_cast<std::uint64_t>(static_cast<std::int64_t>(key) - delta_[m]);
  }

 private:
  static constexpr std::uint8_t kNoMove = 255;
  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  std::unique_ptr<double[], Free> g_;
  std::unique_ptr<std::uint8_t[], Free> via_;
  std::unique_ptr<std::uint32_t[], Free> stamp_;
  std::size_t size_ = 0;
  std::uint32_t generation_ = 0;
  std::vector<std::int64_t> delta_;
};

// Open-addressing hash map for space–time states (cell, step), whose number is unbounded a priori.
class HashStore {
 public:
  void reset() {
    for (std::size_t slot : used_) slots_[slot].key = kNone;
    used_.clear();
    if (slots_.empty()) slots_.assign(1u << 16, Slot{});
  }
  double g(std::uint64_t key) const {
    const Slot* s = find(key);
    return s ? s->g : kInf;
  }
  bool closed(std::uint64_t key) const {
    const Slot* s = find(key);
    return s && s->closed;
  }
  void close(std::uint64_t key) { insert(key).closed = true; }
  void update(std::uint64_t key, double g, std::uint64_t parent, std::uint8_t /*move*/) {
    Slot& s = insert(key);
    s.g = g;
    s.parent = parent;
  }
  void setStart(std::uint64_t key) { update(key, 0.0, kNone, 0); }
  std::uint64_t parent(std::uint64_t key) const { return find(key)->parent; }

 private:
  struct Slot {
    std::uint64_t key = kNone;
    double g = kInf;
    std::uint64_t parent = kNone;
    bool closed = false;
  };
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  const Slot* find(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(key) & mask;; i = (i + 1) & mask) {
      if (slots_[i].key == key) return &slots_[i];
      if (slots_[i].key == kNone) return nullptr;
    }
  }
  Slot& insert(std::uint64_t key) {
    if (2 * (used_.size() + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(key) & mask;
    while (slots_[i].key != kNone && slots_[i].key != key) i = (i + 1) & mask;
    if (slots_[i].key == kNone) {
      slots_[i] = Slot{};
      slots_[i].key = key;
      used_.push_back(i);
    }
    return slots_[i];
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, Slot{});
    used_.clear();
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.key == kNone) continue;
      std::size_t i = hash(s.key) & mask;
      while (slots_[i].key != kNone) i = (i + 1) & mask;
      slots_[i] = s;
      used_.push_back(i);
    }
  }
  std::vector<Slot> slots_;
  std::vector<std::size_t> used_;
};

struct OpenEntry {
  std::int64_t f_q;  ///< round(f · 1e9)
  double g;
  std::uint64_t key;
};

inline std::int64_t quantize(double f) { return static_cast<std::int64_t>(std::llround(f * 1e9)); }

// Min-heap on f, ties broken towards larger g (deeper nodes reach the goal sooner).
struct OpenLess {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    return a.f_q > b.f_q || (a.f_q == b.f_q && a.g < b.g);
  }
};

// Open list as buckets of f (width kBucketCells) with a small binary heap in each. With a consistent
// heuristic A* pops f in non-decreasing order, so the cursor only moves forward and every pop touches a
// small, hot heap instead of one heap of all open nodes (millions on A1.3dmap, where each pop of a
// single heap costs dozens of cache misses). Order inside a bucket is exact, so optimality is kept.
class OpenList {
 public:
  void clear() {
    for (std::size_t k = cursor_; k < buckets_.size(); ++k) buckets_[k].clear();
    cursor_ = 0;
    size_ = 0;
    have_base_ = false;
  }
  bool empty() const { return size_ == 0; }
  void push(const OpenEntry& e) {
    if (!have_base_) {
      base_q_ = e.f_q;
      have_base_ = true;
    }
    const double offset = static_cast<double>(e.f_q - base_q_) * 1e-9;
    std::size_t k = offset <= 0.0 ? 0 : static_cast<std::size_t>(offset / kBucketCells);
    k = std::max(k, cursor_);  // rounding can put an entry a hair below the current bucket
    if (k >= buckets_.size()) buckets_.resize(k + 64);
    auto& b = buckets_[k];
    b.push_back(e);
    std::push_heap(b.begin(), b.end(), OpenLess{});
    ++size_;
  }
  OpenEntry pop() {
    while (buckets_[cursor_].empty()) ++cursor_;
    auto& b = buckets_[cursor_];
    std::pop_heap(b.begin(), b.end(), OpenLess{});
    const OpenEntry e = b.back();
    b.pop_back();
    --size_;
    return e;
  }

 private:
  static constexpr double kBucketCells = 0.25;
  std::vector<std::vector<OpenEntry>> buckets_;
  std::size_t cursor_ = 0;
  std::size_t size_ = 0;
  std::int64_t base_q_ = 0;
  bool have_base_ = false;
};

}  // namespace

struct AStar::Memory {
  DenseStore dense;
  HashStore hashed;
  OpenList open;
};

AStar::AStar(AStarSettings settings) : settings_(settings), memory_(std::make_unique<Memory>()) { settings_.validate(); }
AStar::~AStar() = default;
AStar::AStar(AStar&&) noexcept = default;
AStar& AStar::operator=(AStar&&) noexcept = default;

namespace {

// The search itself, generic over the node memory and over the state encoding (static: key = cell
// index; space–time: key = cell index · (horizon + 1) + step).
template <typename Store>
PlanResult search(const core::World& world, const core::PlanQuery& query, const AStarSettings& settings,
                  Connectivity conn, bool spacetime, core::MoverTimeline& movers, Store& store, OpenList& open) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const core::VoxelGrid& grid = world.grid();
  const double cs = grid.cellSize();
  const auto& moves = core::movesFor(conn);
  const int horizon = settings.max_steps > 0 ? settings.max_steps : 4 * (grid.nx() + grid.ny() + grid.nz()) + 32;
  const std::uint64_t steps = static_cast<std::uint64_t>(horizon) + 1;
  const auto encode = [&](const Cell& c, int step) -> std::uint64_t {
    const std::uint64_t i = grid.index(c);
    return spacetime ? i * steps + static_cast<std::uint64_t>(step) : i;
  };
  Move wait;
  wait.length_cells = 0.0;

  PlanResult result;
  open.clear();
  const std::uint64_t start_key = encode(query.start, 0);
  store.setStart(start_key);
  open.push({quantize(core::gridHeuristic(conn, query.start, query.goal)), 0.0, start_key});
  std::uint64_t expansions = 0;
  std::uint64_t generated = 1;
  std::uint64_t goal_key = kNone;

  while (!open.empty()) {
    const OpenEntry top = open.pop();
    if (store.closed(top.key) || top.g > store.g(top.key)) continue;  // stale entry
    store.close(top.key);
    const Cell c = grid.cellOf(spacetime ? top.key / steps : top.key);
    const int step = spacetime ? static_cast<int>(top.key % steps) : 0;
    if (c == query.goal) {
      goal_key = top.key;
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
    if (spacetime && step >= horizon) continue;
    const double t0 = query.start_time_s + step * world.timeStep();
    auto relax = [&](const Move& m, std::uint8_t move_index, double cost_cells) {
      const Cell n{c.x + m.dx, c.y + m.dy, c.z + m.dz};
      if (spacetime && core::moveCollidesWithMovers(movers, c, m, t0)) return;
      const std::uint64_t key = encode(n, step + 1);
      const double g = top.g + cost_cells;
      if (g >= store.g(key) || store.closed(key)) return;
      store.update(key, g, top.key, move_index);
      open.push({quantize(g + core::gridHeuristic(conn, n, query.goal)), g, key});
      ++generated;
    };
    const std::uint32_t free_mask = core::neighbourhoodFreeMask(grid, c);
    for (std::size_t k = 0; k < moves.size(); ++k) {
      const Move& m = moves[k];
      if ((free_mask & m.required_mask) == m.required_mask) relax(m, static_cast<std::uint8_t>(k), m.length_cells);
    }
    if (spacetime) relax(wait, 0, settings.wait_cost_cells);
  }

  result.counters["expansions"] = static_cast<double>(expansions);
  result.counters["generated"] = static_cast<double>(generated);
  if (goal_key == kNone) {
    if (result.status != PlanStatus::Timeout) {
      result.status = PlanStatus::NoPath;
      result.message = spacetime ? "no space-time path within " + std::to_string(horizon) + " steps"
                                 : "goal not reachable from start";
    }
    return result;
  }
  std::vector<std::uint64_t> keys;
  for (std::uint64_t k = goal_key; k != kNone; k = store.parent(k)) keys.push_back(k);
  std::vector<Cell> cells;
  std::vector<double> times;
  cells.reserve(keys.size());
  for (auto it = keys.rbegin(); it != keys.rend(); ++it) {
    cells.push_back(grid.cellOf(spacetime ? *it / steps : *it));
    if (spacetime) times.push_back(query.start_time_s + static_cast<double>(*it % steps) * world.timeStep());
  }
  result.status = PlanStatus::Success;
  result.length_m = store.g(goal_key) * cs;
  if (spacetime) {
    // Waits cost wait_cost_cells in g but add no length.
    double len = 0.0;
    for (std::size_t i = 1; i < cells.size(); ++i) {
      len += (grid.center(cells[i]) - grid.center(cells[i - 1])).norm();
    }
    result.length_m = len;
    result.counters["steps"] = static_cast<double>(cells.size() - 1);
  }
  for (std::size_t i : core::turnIndices(cells)) {
    result.waypoints_m.push_back(grid.center(cells[i]));
    if (spacetime) result.times_s.push_back(times[i]);
  }
  result.cells = std::move(cells);
  return result;
}

}  // namespace

PlanResult AStar::plan(const core::World& world, const core::PlanQuery& query) {
  core::MoverTimeline movers(world);
  return plan(world, query, movers);
}

PlanResult AStar::plan(const core::World& world, const core::PlanQuery& query, core::MoverTimeline& movers) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  std::string why;
  const PlanStatus ends = core::checkQueryEnds(world, query, &why);
  const Connectivity conn = settings_.connectivity.value_or(core::defaultConnectivity(world.grid()));
  if (ends != PlanStatus::Success) {
    result.status = ends;
    result.message = why;
  } else if (world.grid().is2D() != core::isPlanar(conn)) {
    result.status = PlanStatus::Failed;
    result.message = "connectivity " + core::toString(conn) + " does not fit a " +
                     (world.grid().is2D() ? std::string("2D") : std::string("3D")) + " grid";
  } else {
    if (settings_.time_aware && movers.active()) {
      memory_->hashed.reset();
      result = search(world, query, settings_, conn, true, movers, memory_->hashed, memory_->open);
    } else {
      memory_->dense.reset(world.grid(), core::movesFor(conn));
      result = search(world, query, settings_, conn, false, movers, memory_->dense, memory_->open);
    }
  }
  result.planning_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace gmaponet::baselines
