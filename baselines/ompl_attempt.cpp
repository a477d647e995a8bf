/// @file One OMPL search from scratch (baselines/ompl_attempt.hpp): the sampling region and its
/// stages, the planner's construction from OmplSettings, and the check and simplification of every
/// solution it reports.

#include "baselines/ompl_attempt.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/config/MagicConstants.h>
#include <ompl/util/RandomNumbers.h>

#include "baselines/ompl_process.hpp"

namespace gmaponet::baselines::detail {

namespace og = ompl::geometric;
using core::Vec3;

namespace {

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

// ---- simplification ----------------------------------------------------------------------------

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

}  // namespace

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

}  // namespace gmaponet::baselines::detail
