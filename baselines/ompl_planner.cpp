#include "baselines/ompl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/config/MagicConstants.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "baselines/timed_path.hpp"
#include "core/raycast.hpp"

namespace gmaponet::baselines {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using core::Cell;
using core::PlanResult;
using core::PlanStatus;
using core::Vec3;
using Clock = std::chrono::steady_clock;

std::string toString(OmplAlgorithm algorithm) {
  switch (algorithm) {
    case OmplAlgorithm::RRTstar:
      return "rrtstar";
    case OmplAlgorithm::InformedRRTstar:
      return "informed_rrtstar";
    case OmplAlgorithm::BITstar:
      return "bitstar";
  }
  return "rrtstar";
}

std::string toString(OmplSamplingRegion region) {
  return region == OmplSamplingRegion::Map ? "map" : "query";
}

std::string toString(OmplTreeRoot root) {
  switch (root) {
    case OmplTreeRoot::Start:
      return "start";
    case OmplTreeRoot::Goal:
      return "goal";
    case OmplTreeRoot::MoreEnclosedEnd:
      return "more_enclosed_end";
  }
  return "start";
}

void OmplSettings::validate() const {
  if (!(time_budget_ms > 0.0) || !std::isfinite(time_budget_ms)) {
    throw std::invalid_argument("ompl.time_budget_ms must be > 0");
  }
  if (!(range_m >= 0.0) || !std::isfinite(range_m)) throw std::invalid_argument("ompl.range_m must be >= 0");
  if (!(range_ratio >= 0.0) || !std::isfinite(range_ratio))
    throw std::invalid_argument("ompl.range_ratio must be >= 0");
  if (!(region_ratio > 1.0) || !std::isfinite(region_ratio))
    throw std::invalid_argument("ompl.region_ratio must be > 1");
  if (!(region_growth > 1.0) || !std::isfinite(region_growth)) {
    throw std::invalid_argument("ompl.region_growth must be > 1");
  }
  if (region_stage_iterations == 0) throw std::invalid_argument("ompl.region_stage_iterations must be > 0");
  if (!(region_margin_cells >= 0.0) || !std::isfinite(region_margin_cells)) {
    throw std::invalid_argument("ompl.region_margin_cells must be >= 0");
  }
  if (!(goal_bias >= 0.0 && goal_bias < 1.0)) throw std::invalid_argument("ompl.goal_bias must be in [0, 1)");
  if (!(rewire_factor > 0.0) || !std::isfinite(rewire_factor)) {
    throw std::invalid_argument("ompl.rewire_factor must be > 0");
  }
  if (samples_per_batch == 0) throw std::invalid_argument("ompl.samples_per_batch must be > 0");
  if (cost_threshold_m && !(*cost_threshold_m > 0.0)) throw std::invalid_argument("ompl.cost_threshold_m must be > 0");
  if (!(stop_ratio == 0.0 || (stop_ratio >= 1.0 && std::isfinite(stop_ratio)))) {
    throw std::invalid_argument("ompl.stop_ratio must be 0 (off) or >= 1");
  }
  if (shortcut_attempts < 0) throw std::invalid_argument("ompl.shortcut_attempts must be >= 0");
  if (max_replans < 0) throw std::invalid_argument("ompl.max_replans must be >= 0");
  if (!(replan_window_s >= 0.0) || !std::isfinite(replan_window_s)) {
    throw std::invalid_argument("ompl.replan_window_s must be >= 0");
  }
}

std::map<std::string, std::string> toProperties(const OmplSettings& s) {
  const auto num = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  return {{"algorithm", toString(s.algorithm)},
          {"time_budget_ms", num(s.time_budget_ms)},
          {"max_iterations", std::to_string(s.max_iterations)},
          {"range_m", num(s.range_m)},
          {"range_ratio", num(s.range_ratio)},
          {"sampling_region", toString(s.sampling_region)},
          {"tree_root", toString(s.tree_root)},
          {"region_ratio", num(s.region_ratio)},
          {"region_growth", num(s.region_growth)},
          {"region_stage_iterations", std::to_string(s.region_stage_iterations)},
          {"region_margin_cells", num(s.region_margin_cells)},
          {"goal_bias", num(s.goal_bias)},
          {"rewire_factor", num(s.rewire_factor)},
          {"samples_per_batch", std::to_string(s.samples_per_batch)},
          {"seed", std::to_string(s.seed)},
          {"cost_threshold_m", s.cost_threshold_m ? num(*s.cost_threshold_m) : "none"},
          {"stop_ratio", num(s.stop_ratio)},
          {"simplify", s.simplify ? "1" : "0"},
          {"shortcut_attempts", std::to_string(s.shortcut_attempts)},
          {"ompl_simplifier", s.ompl_simplifier ? "1" : "0"},
          {"avoid_movers", s.avoid_movers ? "1" : "0"},
          {"max_replans", std::to_string(s.max_replans)},
          {"replan_window_s", num(s.replan_window_s)}};
}

namespace {

// ---- OMPL's console, routed ------------------------------------------------------------------

// The query running on this thread sends OMPL's messages here (OMPL's output handler is global).
thread_local const std::function<void(const std::string&)>* t_log_sink = nullptr;

class LogSinkScope {
 public:
  explicit LogSinkScope(const std::function<void(const std::string&)>* sink) : previous_(t_log_sink) {
    t_log_sink = sink;
  }
  ~LogSinkScope() { t_log_sink = previous_; }
  LogSinkScope(const LogSinkScope&) = delete;
  LogSinkScope& operator=(const LogSinkScope&) = delete;

 private:
  const std::function<void(const std::string&)>* previous_;
};

class LogForwarder final : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (t_log_sink == nullptr || !*t_log_sink) return;
    const char* tag = level >= ompl::msg::LOG_ERROR  ? "error"
                      : level == ompl::msg::LOG_WARN ? "warning"
                      : level == ompl::msg::LOG_INFO ? "info"
                                                     : "debug";
    (*t_log_sink)(std::string(tag) + ": " + text);
  }
};

void routeOmplOutput() {
  static LogForwarder forwarder;
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::useOutputHandler(&forwarder); });
}

// One OMPL query at a time: the RNG seed sequence and the output handler are process-wide.
std::mutex& omplMutex() {
  static std::mutex m;
  return m;
}

std::uint32_t omplSeed(std::uint64_t seed, int attempt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(attempt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  const auto s = static_cast<std::uint32_t>(z % 0xFFFFFFFEULL) + 1U;  // OMPL ignores seed 0
  return s;
}

// ---- the world as OMPL sees it -----------------------------------------------------------------

// Static occupancy plus the cells blocked after mover conflicts.
struct GridView {
  const core::VoxelGrid* grid = nullptr;
  const std::unordered_set<std::size_t>* blocked = nullptr;
  unsigned int dim = 3;
  double z_fixed_m = 0.0;  // 2D worlds: height of every state

  bool cellBlocked(const Cell& c) const {
    return grid->occupied(c) || (!blocked->empty() && blocked->count(grid->index(c)) != 0);
  }
  Vec3 point(const ob::State* s) const {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return {v[0], v[1], dim == 3 ? v[2] : z_fixed_m};
  }
};

class CellValidityChecker final : public ob::StateValidityChecker {
 public:
  CellValidityChecker(const ob::SpaceInformationPtr& si, const GridView& view)
      : ob::StateValidityChecker(si), view_(view) {}
  bool isValid(const ob::State* state) const override {
    return !view_.cellBlocked(view_.grid->cellAt(view_.point(state)));
  }

 private:
  GridView view_;
};

// Exact: walks every cell the segment passes through; there is no resolution to tunnel through.
class CellMotionValidator final : public ob::MotionValidator {
 public:
  CellMotionValidator(const ob::SpaceInformationPtr& si, const GridView& view, std::uint64_t* checks)
      : ob::MotionValidator(si), view_(view), checks_(checks) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    ++*checks_;
    const bool ok = core::forEachCellOnSegment(*view_.grid, view_.point(s1), view_.point(s2),
                                               [&](const Cell& c) { return !view_.cellBlocked(c); });
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    ++*checks_;
    const Vec3 a = view_.point(s1);
    const Vec3 b = view_.point(s2);
    std::optional<Cell> hit;
    core::forEachCellOnSegment(*view_.grid, a, b, [&](const Cell& c) {
      if (!view_.cellBlocked(c)) return true;
      hit = c;
      return false;
    });
    if (!hit) {
      ++valid_;
      return true;
    }
    ++invalid_;
    // The segment's parameter where it enters the first blocked cell (slab entry into its box).
    const double cs = view_.grid->cellSize();
    const Vec3 lo(hit->x * cs, hit->y * cs, hit->z * cs);
    double enter = 0.0;
    for (unsigned int k = 0; k < view_.dim; ++k) {
      const double d = b[k] - a[k];
      if (d == 0.0) continue;
      enter = std::max(enter, std::min((lo[k] - a[k]) / d, (lo[k] + cs - a[k]) / d));
    }
    last_valid.second = std::clamp(enter - 1e-9, 0.0, 1.0);
    if (last_valid.first != nullptr) {
      si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
    }
    return false;
  }

 private:
  GridView view_;
  std::uint64_t* checks_;
};

// ---- the sampling region ----------------------------------------------------------------------

// Axis-aligned box, metres (the first `dim` coordinates are used).
struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
};

double boxDiagonal(const Box& box, unsigned int dim) {
  double sum = 0.0;
  for (unsigned int k = 0; k < dim; ++k) sum += (box.hi[k] - box.lo[k]) * (box.hi[k] - box.lo[k]);
  return std::sqrt(sum);
}

double boxVolume(const Box& box, unsigned int dim) {
  double v = 1.0;
  for (unsigned int k = 0; k < dim; ++k) v *= box.hi[k] - box.lo[k];
  return v;
}

// The bounding box of the prolate spheroid that holds every path from a to b at most ratio × |b − a|
// long (foci a and b, transverse diameter ratio·|b − a|: the informed set of that cost), at least
// `margin` wider than the segment on every side, clipped to [0, extent].
Box queryRegion(const Vec3& a, const Vec3& b, double ratio, double margin, const Vec3& extent, unsigned int dim) {
  const Vec3 mid = 0.5 * (a + b);
  const double d = (b - a).norm();
  const double semi_major = 0.5 * ratio * d;
  const double semi_minor = 0.5 * d * std::sqrt(ratio * ratio - 1.0);
  Box box;
  for (unsigned int k = 0; k < dim; ++k) {
    const double u = d > 0.0 ? (b[k] - a[k]) / d : 0.0;
    const double spheroid = std::sqrt(semi_major * semi_major * u * u + semi_minor * semi_minor * (1.0 - u * u));
    const double half = std::max(spheroid, 0.5 * std::abs(b[k] - a[k]) + margin);
    box.lo[k] = std::max(0.0, mid[k] - half);
    box.hi[k] = std::min(extent[k], mid[k] + half);
  }
  return box;
}

bool coversMap(const Box& box, const Vec3& extent, unsigned int dim) {
  for (unsigned int k = 0; k < dim; ++k) {
    if (box.lo[k] > 0.0 || box.hi[k] < extent[k]) return false;
  }
  return true;
}

void setSpaceBounds(ob::RealVectorStateSpace& space, const Box& box, unsigned int dim) {
  ob::RealVectorBounds bounds(dim);
  for (unsigned int k = 0; k < dim; ++k) {
    bounds.setLow(k, box.lo[k]);
    bounds.setHigh(k, box.hi[k]);
  }
  space.setBounds(bounds);
}

// ---- one search --------------------------------------------------------------------------------

struct Attempt {
  bool solved = false;                    // a path that meets no mover (or the static world's path)
  std::vector<Vec3> path;                 // the best such path, simplified when settings ask for it
  std::optional<MoverConflict> conflict;  // no such path: where the planner's last one met a mover
  std::uint64_t iterations = 0;
  double tree_size = 0.0;
  double raw_cost_m = 0.0;       // length of `path` before simplification
  int region_stages = 0;         // sampling-region stages run
  double region_fraction = 1.0;  // volume of the last region / the map's
};

// Line-of-sight pruning, seeded random shortcuts, pruning again; keeps a valid path valid.
std::vector<Vec3> simplifyPath(const TimedPathChecker& checker, std::vector<Vec3> path, double t0,
                               const OmplSettings& s) {
  path = pruneWaypoints(checker, path, t0);
  path = shortcutPath(checker, path, t0, s.shortcut_attempts, s.seed);
  return pruneWaypoints(checker, path, t0);
}

// OMPL's PathSimplifier on a polyline, against the space's own (static, exact) motion validator.
std::vector<Vec3> omplSimplified(og::PathSimplifier& simplifier, const ob::SpaceInformationPtr& si,
                                 const GridView& view, const std::vector<Vec3>& path,
                                 const ob::PlannerTerminationCondition& ptc) {
  og::PathGeometric geometric(si);
  ob::ScopedState<ob::RealVectorStateSpace> state(si->getStateSpace());
  for (const Vec3& p : path) {
    for (unsigned int k = 0; k < view.dim; ++k) state[k] = p[k];
    geometric.append(state.get());
  }
  simplifier.simplify(geometric, ptc);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < geometric.getStateCount(); ++i) out.push_back(view.point(geometric.getState(i)));
  return out;
}

struct AttemptLimits {
  std::uint32_t seed = 1;
  bool from_goal = false;  // the tree is rooted at the goal (OMPL's start state is the query's goal)
  Clock::time_point deadline;
  std::uint64_t iteration_cap = 0;  // 0: none
  double threshold_m = std::numeric_limits<double>::infinity();
};

// Where an attempt reports each improvement of the path that would be returned.
struct ProgressLog {
  Clock::time_point t_begin;
  std::vector<core::ProgressSample>* samples = nullptr;

  void record(double length_m) const {
    if (!samples->empty() && !(length_m < samples->back().length_m)) return;
    samples->push_back({std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count(), length_m});
  }
};

// One search from scratch. With the query region, it starts in the region of `*region_ratio` and
// grows it in place (the planner keeps its tree) each time a stage ends without a path;
// `*region_ratio` is left at the last region's ratio.
Attempt runAttempt(const GridView& view, const TimedPathChecker& checker, const Vec3& start, const Vec3& goal,
                   double t0, const OmplSettings& s, const AttemptLimits& limits, const ProgressLog& progress,
                   double* region_ratio, std::uint64_t* motion_checks) {
  {
    // Resets the seed sequence every ompl::RNG created from here on draws from. OMPL reports an
    // error when seeds were drawn before (they were, by earlier queries) — expected here, and
    // silenced: every object of this query is created below, after the reset.
    LogSinkScope quiet(nullptr);
    ompl::RNG::setSeed(limits.seed);
  }
  const core::VoxelGrid& grid = *view.grid;
  const unsigned int dim = view.dim;
  const Vec3 extent = grid.extent();
  const bool query_region = s.sampling_region == OmplSamplingRegion::Query;
  const double margin = s.region_margin_cells * grid.cellSize();
  const auto regionFor = [&](double ratio) {
    return query_region ? queryRegion(start, goal, ratio, margin, extent, dim) : Box{Vec3::Zero(), extent};
  };
  Box region = regionFor(*region_ratio);
  auto space = std::make_shared<ob::RealVectorStateSpace>(dim);
  setSpaceBounds(*space, region, dim);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<CellValidityChecker>(si, view));
  si->setMotionValidator(std::make_shared<CellMotionValidator>(si, view, motion_checks));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> s0(space);
  ob::ScopedState<ob::RealVectorStateSpace> g0(space);
  for (unsigned int k = 0; k < dim; ++k) {
    s0[k] = limits.from_goal ? goal[k] : start[k];
    g0[k] = limits.from_goal ? start[k] : goal[k];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s0, g0);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  pdef->setOptimizationObjective(objective);

  const ob::PlannerTerminationCondition out_of_time([&] { return Clock::now() >= limits.deadline; });
  std::optional<og::PathSimplifier> ompl_simplifier;
  if (s.simplify && s.ompl_simplifier) ompl_simplifier.emplace(si);

  // Every improved solution the planner reports (OMPL's intermediate-solution callback) is checked
  // exactly against the movers at its constant-speed times and simplified: the shortest simplified
  // mover-free path is the attempt's result, and the stop threshold applies to it — the path that is
  // returned — rather than to the planner's raw tree path. A search whose best path meets a mover,
  // with no mover-free one yet, stops so that the caller can replan.
  Attempt out;
  double best_final = std::numeric_limits<double>::infinity();
  bool stuck_on_conflict = false;
  // `path` runs from OMPL's start to OMPL's goal.
  const auto consider = [&](std::vector<Vec3> path) {
    if (limits.from_goal) std::reverse(path.begin(), path.end());
    if (path.empty() || path.front() != start) path.insert(path.begin(), start);
    if (path.back() != goal) path.push_back(goal);
    if (const auto c = checker.firstMoverConflict(path, t0)) {
      if (!out.solved) {
        out.conflict = c;
        stuck_on_conflict = true;
      }
      return;
    }
    const double raw = core::polylineLength(path);
    if (s.simplify) {
      if (ompl_simplifier) {
        std::vector<Vec3> shorter = omplSimplified(*ompl_simplifier, si, view, path, out_of_time);
        if (!checker.firstMoverConflict(shorter, t0)) path = std::move(shorter);
      }
      path = simplifyPath(checker, std::move(path), t0, s);
    }
    const double cost = core::polylineLength(path);
    if (cost < best_final) {
      best_final = cost;
      out.solved = true;
      out.conflict.reset();
      out.path = std::move(path);
      out.raw_cost_m = raw;
      progress.record(cost);
    }
  };
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost&) {
        std::vector<Vec3> path;
        for (auto it = states.rbegin(); it != states.rend(); ++it) path.push_back(view.point(*it));
        consider(std::move(path));
      });

  const double query_distance = (goal - start).norm();
  // RRT*'s range: fixed, relative to the query, or OMPL's rule applied to the region sampled.
  const auto rangeFor = [&](const Box& box) {
    if (s.range_m > 0.0) return s.range_m;
    if (s.range_ratio > 0.0) return std::max(s.range_ratio * query_distance, grid.cellSize());
    return ompl::magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION * boxDiagonal(box, dim);
  };
  ob::PlannerPtr planner;
  og::RRTstar* rrt = nullptr;
  std::function<std::uint64_t()> iterations;
  switch (s.algorithm) {
    case OmplAlgorithm::RRTstar:
    case OmplAlgorithm::InformedRRTstar: {
      std::shared_ptr<og::RRTstar> p = s.algorithm == OmplAlgorithm::RRTstar
                                           ? std::make_shared<og::RRTstar>(si)
                                           : std::make_shared<og::InformedRRTstar>(si);
      p->setGoalBias(s.goal_bias);
      p->setRewireFactor(s.rewire_factor);
      p->setRange(rangeFor(region));
      rrt = p.get();
      iterations = [rrt] { return static_cast<std::uint64_t>(rrt->numIterations()); };
      planner = p;
      break;
    }
    case OmplAlgorithm::BITstar: {
      auto p = std::make_shared<og::BITstar>(si);
      p->setRewireFactor(s.rewire_factor);
      p->setSamplesPerBatch(s.samples_per_batch);
      og::BITstar* raw = p.get();
      iterations = [raw] { return static_cast<std::uint64_t>(raw->numIterations()); };
      planner = p;
      break;
    }
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  // Stages: the planner runs in the region until a path is found or the stage's iterations are
  // spent; then the region grows — only the state space's bounds change, so the tree (or BIT*'s
  // graph) is kept and new samples land in the larger box. The last stage covers the map and has
  // no iteration limit of its own.
  std::uint64_t stage_iterations = s.region_stage_iterations;
  bool whole_map = coversMap(region, extent, dim);
  const auto exhausted = [&] {
    return (limits.iteration_cap > 0 && iterations() >= limits.iteration_cap) || Clock::now() >= limits.deadline;
  };
  for (;;) {
    ++out.region_stages;
    const std::uint64_t stage_start = iterations();
    const std::uint64_t stage_cap = whole_map ? 0 : stage_iterations;
    const ob::PlannerTerminationCondition ptc([&] {
      if (std::isfinite(limits.threshold_m) && out.solved && best_final <= limits.threshold_m) return true;
      if (stuck_on_conflict) return true;
      if (stage_cap > 0 && iterations() - stage_start >= stage_cap) return true;
      return exhausted();
    });
    planner->solve(ptc);
    if (out.solved || stuck_on_conflict || pdef->hasExactSolution() || whole_map || exhausted()) break;
    *region_ratio *= s.region_growth;
    stage_iterations *= 2;
    region = regionFor(*region_ratio);
    whole_map = coversMap(region, extent, dim);
    setSpaceBounds(*space, region, dim);
    if (rrt != nullptr) rrt->setRange(rangeFor(region));
  }
  out.region_fraction = boxVolume(region, dim) / boxVolume(Box{Vec3::Zero(), extent}, dim);

  out.iterations = iterations();
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  out.tree_size = static_cast<double>(data.numVertices());
  if (!pdef->hasExactSolution()) return out;
  const auto solution = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
  if (!solution || solution->getStateCount() == 0) return out;
  std::vector<Vec3> path;
  for (std::size_t i = 0; i < solution->getStateCount(); ++i) path.push_back(view.point(solution->getState(i)));
  consider(std::move(path));
  return out;
}

// Blocks the cells mover m's box covers during [t − w, t + w], except the kept ones.
void blockAround(const core::World& world, const core::MovingObstacle& m, double t_s, double window_s,
                 const Cell& keep_a, const Cell& keep_b, std::unordered_set<std::size_t>& blocked) {
  const core::VoxelGrid& grid = world.grid();
  const double cs = grid.cellSize();
  const double dt = m.speed_mps > 0.0 ? std::min(std::max(window_s, 1e-9), 0.25 * cs / m.speed_mps) : window_s + 1.0;
  const Vec3 grow = m.half_extent_m + Vec3::Constant(0.5 * m.speed_mps * dt);
  for (double t = t_s - window_s; t <= t_s + window_s + 0.5 * dt; t += dt) {
    const Vec3 c = m.positionAt(t);
    const Cell lo = grid.cellAt(c - grow);
    const Cell hi = grid.cellAt(c + grow);
    for (int z = std::max(0, lo.z); z <= std::min(grid.nz() - 1, hi.z); ++z) {
      for (int y = std::max(0, lo.y); y <= std::min(grid.ny() - 1, hi.y); ++y) {
        for (int x = std::max(0, lo.x); x <= std::min(grid.nx() - 1, hi.x); ++x) {
          const Cell cell{x, y, z};
          if (cell == keep_a || cell == keep_b) continue;
          blocked.insert(grid.index(cell));
        }
      }
    }
  }
}

// Fraction of the cells within `half` cells (a cube, a square on 2D grids) of `c` that are inside
// the grid and free: how open the surroundings of a query end are.
double openness(const core::VoxelGrid& grid, const Cell& c, int half) {
  const int hz = grid.is2D() ? 0 : half;
  std::size_t free = 0;
  std::size_t total = 0;
  for (int z = c.z - hz; z <= c.z + hz; ++z) {
    for (int y = c.y - half; y <= c.y + half; ++y) {
      for (int x = c.x - half; x <= c.x + half; ++x) {
        ++total;
        const Cell n{x, y, z};
        if (grid.inBounds(n) && !grid.occupied(n)) ++free;
      }
    }
  }
  return static_cast<double>(free) / static_cast<double>(total);
}

// True when `goal` can be reached from `start` through face-adjacent cells that are neither occupied
// nor blocked: the passages a sampling planner can use (a passage only as wide as an edge or a
// corner has measure zero). Grids above kMaxSearchCells are not searched (assumed connected).
bool faceConnected(const core::VoxelGrid& grid, const std::unordered_set<std::size_t>& blocked, const Cell& start,
                   const Cell& goal) {
  constexpr std::size_t kMaxSearchCells = std::size_t{1} << 23;
  if (grid.cellCount() > kMaxSearchCells) return true;
  std::vector<std::uint8_t> seen(grid.cellCount(), 0);
  std::vector<Cell> frontier{start};
  seen[grid.index(start)] = 1;
  const int offsets[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!frontier.empty()) {
    const Cell c = frontier.back();
    frontier.pop_back();
    if (c == goal) return true;
    for (const auto& o : offsets) {
      const Cell n{c.x + o[0], c.y + o[1], c.z + o[2]};
      if (grid.occupied(n)) continue;
      const std::size_t i = grid.index(n);
      if (seen[i] || blocked.count(i) != 0) continue;
      seen[i] = 1;
      frontier.push_back(n);
    }
  }
  return false;
}

}  // namespace

OmplPlanner::OmplPlanner(OmplSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  routeOmplOutput();
}

PlanResult OmplPlanner::plan(const core::World& world, const core::PlanQuery& query) {
  const auto t_begin = Clock::now();
  PlanResult result;
  const auto finish = [&]() -> PlanResult {
    result.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
    return result;
  };
  std::string why;
  if (const PlanStatus ends = core::checkQueryEnds(world, query, &why); ends != PlanStatus::Success) {
    result.status = ends;
    result.message = why;
    return finish();
  }
  const core::VoxelGrid& grid = world.grid();
  const Vec3 start = grid.center(query.start);
  const Vec3 goal = grid.center(query.goal);
  const double t0 = query.start_time_s;
  const TimedPathChecker checker(world, settings_.avoid_movers);
  if (query.start == query.goal) {
    result.status = PlanStatus::Success;
    result.waypoints_m = {start};
    if (checker.checksMovers()) result.times_s = {t0};
    return finish();
  }
  double threshold = std::numeric_limits<double>::infinity();
  if (settings_.cost_threshold_m) threshold = *settings_.cost_threshold_m;
  if (settings_.stop_ratio > 0.0) threshold = std::min(threshold, settings_.stop_ratio * (goal - start).norm());
  const auto deadline = t_begin + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double, std::milli>(settings_.time_budget_ms));
  const double window = settings_.replan_window_s > 0.0 ? settings_.replan_window_s : 0.25 * world.timeStep();

  std::lock_guard<std::mutex> lock(omplMutex());
  const LogSinkScope sink(&settings_.log);
  std::unordered_set<std::size_t> blocked;
  const GridView view{&grid, &blocked, grid.is2D() ? 2U : 3U, start.z()};
  std::uint64_t iterations = 0;
  std::uint64_t motion_checks = 0;
  int replans = 0;
  double region_ratio = settings_.region_ratio;
  bool from_goal = settings_.tree_root == OmplTreeRoot::Goal;
  if (settings_.tree_root == OmplTreeRoot::MoreEnclosedEnd) {
    const double cells = (goal - start).norm() / grid.cellSize();
    const int half = static_cast<int>(std::clamp(std::round(0.25 * cells), 2.0, 8.0));
    from_goal = openness(grid, query.goal, half) < openness(grid, query.start, half);
  }
  const ProgressLog progress{t_begin, &result.progress};
  Attempt attempt;
  for (int k = 0;; ++k) {
    const bool can_replan = checker.checksMovers() && k < settings_.max_replans;
    const bool out_of_iterations = settings_.max_iterations > 0 && iterations >= settings_.max_iterations;
    if (Clock::now() >= deadline || out_of_iterations) {
      result.status = PlanStatus::Timeout;
      result.message = "budget exhausted after " + std::to_string(replans) + " replans around moving obstacles";
      break;
    }
    AttemptLimits limits;
    limits.seed = omplSeed(settings_.seed, k);
    limits.from_goal = from_goal;
    limits.deadline = deadline;
    limits.iteration_cap = settings_.max_iterations > 0 ? settings_.max_iterations - iterations : 0;
    limits.threshold_m = threshold;
    try {
      attempt = runAttempt(view, checker, start, goal, t0, settings_, limits, progress, &region_ratio, &motion_checks);
    } catch (const std::exception& e) {
      result.status = PlanStatus::Failed;
      result.message = std::string("OMPL: ") + e.what();
      break;
    }
    iterations += attempt.iterations;
    if (attempt.solved) {
      result.status = PlanStatus::Success;
      break;
    }
    if (!attempt.conflict) {
      result.status = PlanStatus::Timeout;
      result.message = "no path within the budget (" + std::to_string(iterations) + " iterations" +
                       (replans > 0 ? ", " + std::to_string(replans) + " replans around moving obstacles" : "") + ")";
      break;
    }
    if (!can_replan) {
      result.status = PlanStatus::Timeout;
      result.message = "every path found met a moving obstacle (" + std::to_string(replans) + " replans)";
      break;
    }
    ++replans;
    // Block the conflict's surroundings; if that cuts the goal off, block only the instant of the
    // conflict, and if even that does, replan with a new seed and nothing more blocked.
    const core::MovingObstacle& mover = world.movers()[attempt.conflict->mover];
    for (const double w : {window, 0.0}) {
      std::unordered_set<std::size_t> more = blocked;
      blockAround(world, mover, attempt.conflict->t_s, w, query.start, query.goal, more);
      if (faceConnected(grid, more, query.start, query.goal)) {
        blocked.swap(more);
        break;
      }
    }
  }
  result.counters["iterations"] = static_cast<double>(iterations);
  result.counters["tree_size"] = attempt.tree_size;
  result.counters["motion_checks"] = static_cast<double>(motion_checks);
  result.counters["replans"] = static_cast<double>(replans);
  result.counters["from_goal"] = from_goal ? 1.0 : 0.0;
  result.counters["region_stages"] = static_cast<double>(attempt.region_stages);
  result.counters["region_fraction"] = attempt.region_fraction;
  if (result.status != PlanStatus::Success) return finish();

  result.counters["raw_length_m"] = attempt.raw_cost_m;
  std::vector<Vec3> path = std::move(attempt.path);
  if (!checker.pathFree(path, t0)) {
    // Cannot happen unless a check here disagrees with another; refuse rather than return it.
    result.status = PlanStatus::Failed;
    result.message = "internal: the final path failed its exact re-check";
    return finish();
  }
  result.length_m = core::polylineLength(path);
  if (checker.checksMovers()) result.times_s = checker.times(path, t0);
  result.waypoints_m = std::move(path);
  return finish();
}

}  // namespace gmaponet::baselines
