#pragma once
/// @file Sampling-based optimal planners from OMPL 1.5: RRT* (Karaman & Frazzoli 2011), Informed RRT*
/// (Gammell, Srinivasa & Barfoot 2014) and BIT* (Gammell, Srinivasa & Barfoot 2015), behind the
/// Planner interface. OMPL types stay in baselines/ompl_*.cpp and their internal headers.
///
/// Space and cost: ompl::base::RealVectorStateSpace over the world's extent in metres (2D on
/// one-layer grids, z fixed at the layer's centre; 3D otherwise), start and goal at the cell
/// centres, PathLengthOptimizationObjective (path length in metres).
///
/// Collision checking cannot tunnel: a state is valid when the cell containing it is free, and a
/// motion is valid when every cell the straight segment passes through is free (an OMPL
/// MotionValidator over core::forEachCellOnSegment, the same exact walk the validator uses; there is
/// no checking resolution).
///
/// Moving obstacles (time model of baselines/timed_path.hpp: the path is flown at the constant speed
/// v = cellSize / timeStep from the query's start time, so a point is reached at
/// t0 + arc length / v — what `gmaponet bench` validates untimed paths with). OMPL's RRT* and BIT*
/// cache motion checks and rewire subtrees (which changes arrival times downstream), so a
/// time-dependent motion validator inside them would not be sound. Instead the planners search the
/// static world, and every improved solution they report (OMPL's intermediate-solution callback)
/// is checked exactly against every mover at its constant-speed times; only those that meet no
/// mover become results. When the planner's best path meets a mover and no mover-free path has
/// been found, the search stops, the cells that mover covers during [t − w, t + w] around the first
/// contact time t are blocked (w = replan_window_s; start and goal cells are never blocked, and a
/// block that would cut the goal off is narrowed to the instant t, or dropped), and the search runs
/// again from scratch, up to max_replans times. Only a path that passes the exact check is
/// returned, with its times_s; when every attempt conflicts the result is Timeout. The blocked
/// cells only steer the search: simplification and the final check use the true world.
///
/// Sampling region (our addition; OmplSettings::sampling_region, default Query). Uniform samples over
/// a whole large map rarely land near a short query through clutter. The planner therefore samples
/// the bounding box of the informed set of region_ratio × the straight start–goal distance d (the
/// prolate spheroid with foci start and goal and transverse diameter region_ratio · d, which holds
/// every path at most that long), widened to region_margin_cells around the segment and clipped to
/// the map. It is the state space's bounds, so RRT*, Informed RRT* (its informed sampler rejects
/// samples outside the bounds) and BIT* all honour it. A stage that spends region_stage_iterations
/// (doubling per stage) without a path grows the ratio by region_growth, in place: only the bounds
/// change, the tree (BIT*'s graph) is kept. The last stage covers the map and has no limit of its
/// own, so the planners stay probabilistically complete. With Map the space is the whole map.
/// RRT*'s range follows the region: range_m when set, else range_ratio × d, else OMPL's rule (a
/// fifth of the diagonal of the space, here the region sampled).
///
/// Tree root (our addition; OmplSettings::tree_root, default MoreEnclosedEnd). The three planners
/// grow one tree from OMPL's start state. Entering a narrow pocket (a tube, a room behind a door)
/// from outside is much harder than leaving it: a sample inside has its nearest tree vertex beyond
/// the wall, so the extension collides. The query is therefore solved from the end with fewer free
/// cells within max(2, min(8, d / 4 cells)) cells (a cube; the static map), start on a tie; the path
/// is reversed before any check, so everything below sees it start first. Paths are symmetric in
/// length, so the cost is unchanged.
///
/// Result and termination: every improved solution the planner reports is (checked against the
/// movers and) simplified — optionally OMPL's PathSimplifier on the static world first
/// (ompl_simplifier), then line-of-sight pruning, seeded random shortcuts, pruning again, all
/// time-aware (baselines/timed_path.hpp) — and the shortest simplified path is the result. Each time
/// it gets shorter, PlanResult::progress records its length and the wall time since the query began
/// (the anytime curve; the first sample is the time to the first solution). A query
/// stops at the first of (1) a result at most cost_threshold_m long, or at most stop_ratio × the
/// straight-line distance (a lower bound of every path, so the result is then within that factor
/// of the optimum; the threshold applies to the path returned, not to the raw tree path); (2)
/// max_iterations planner iterations; (3) time_budget_ms of wall time. (1) and (2) are
/// deterministic; (3) depends on the machine. With movers the budgets are shared by all attempts.
///
/// Determinism: OMPL seeds every ompl::RNG it creates from one process-wide seed sequence, which
/// ompl::RNG::setSeed resets. plan() resets it from `seed` (and the attempt number) and then builds
/// every OMPL object of the query afresh (space, planner, samplers, nearest-neighbour structures all
/// draw their seeds in construction order), so the same settings and seed give the same path
/// whenever the search stops by (1) or (2). OMPL queries are serialised by a process-wide mutex to
/// keep that sequence to one query at a time.
///
/// Output: OMPL's console messages are routed through ompl::msg to `log` (dropped when empty);
/// the library never prints.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "core/planner.hpp"

namespace gmaponet::baselines {

/// Which OMPL planner runs.
enum class OmplAlgorithm {
  RRTstar,          ///< ompl::geometric::RRTstar (k-nearest rewiring, delayed collision checks)
  InformedRRTstar,  ///< ompl::geometric::InformedRRTstar (direct informed sampling once a path exists)
  BITstar,          ///< ompl::geometric::BITstar (batches of informed samples searched in order of cost)
};

/// "rrtstar", "informed_rrtstar", "bitstar" — the planner names in the CLI and benchmark tables.
std::string toString(OmplAlgorithm algorithm);

/// Where the planner draws its samples.
enum class OmplSamplingRegion {
  Map,    ///< the map's whole extent (OMPL's usual set-up)
  Query,  ///< our addition: a box around start and goal, grown while no path is found (file comment)
};

/// "map", "query".
std::string toString(OmplSamplingRegion region);

/// Which end of the query the planner's tree grows from (the path is returned start first either way).
enum class OmplTreeRoot {
  Start,            ///< OMPL's usual set-up
  Goal,             ///< the query reversed
  MoreEnclosedEnd,  ///< our addition: the end with fewer free cells around it (file comment)
};

/// "start", "goal", "more_enclosed_end".
std::string toString(OmplTreeRoot root);

/// OMPL planner options.
struct OmplSettings {
  OmplAlgorithm algorithm = OmplAlgorithm::RRTstar;
  /// Wall-time limit of a query, milliseconds (> 0). Hitting it makes the result machine-dependent.
  double time_budget_ms = 1000.0;
  /// Deterministic budget in planner iterations over all attempts (0: none).
  /// RRT*: one sample per iteration; BIT*: one edge or vertex taken from its queue per iteration.
  std::uint64_t max_iterations = 0;
  /// RRT*: longest motion added in one step, metres (0: range_ratio, else OMPL's rule — a fifth of
  /// the diagonal of the region sampled).
  double range_m = 0.0;
  /// RRT*: range as a fraction of the straight start–goal distance, at least one cell (0: off).
  double range_ratio = 0.0;
  /// Where samples are drawn (the sampling region, all three planners).
  OmplSamplingRegion sampling_region = OmplSamplingRegion::Query;
  /// Query region: the first stage covers every path at most region_ratio × the straight start–goal
  /// distance (> 1).
  double region_ratio = 1.5;
  /// Query region: region_ratio is multiplied by this (> 1) each time a stage ends without a path.
  double region_growth = 2.0;
  /// Query region: planner iterations of the first stage; each later stage gets twice its predecessor's.
  std::uint64_t region_stage_iterations = 1000;
  /// Query region: least margin around the start–goal segment, cells (≥ 0).
  double region_margin_cells = 2.0;
  /// Where the tree grows from (all three planners).
  OmplTreeRoot tree_root = OmplTreeRoot::MoreEnclosedEnd;
  /// RRT*: probability of sampling the goal, [0, 1).
  double goal_bias = 0.05;
  /// Scales the rewiring neighbourhood above its asymptotic-optimality minimum (OMPL: ≥ 1 advised).
  double rewire_factor = 1.1;
  /// BIT*: samples added per batch.
  unsigned int samples_per_batch = 100;
  std::uint64_t seed = 1;
  /// Stop at the first path at most this long, metres (unset: no absolute threshold).
  std::optional<double> cost_threshold_m;
  /// Stop at the first path at most stop_ratio × the straight start–goal distance (0: off, else ≥ 1).
  double stop_ratio = 1.02;
  /// Shorten every solution (line-of-sight pruning, seeded random shortcuts, pruning again).
  bool simplify = true;
  /// Random shortcut attempts when simplifying.
  int shortcut_attempts = 100;
  /// Run OMPL's PathSimplifier::simplify on each solution (static world) before our time-aware pass;
  /// a result that meets a mover is dropped for the planner's own path.
  bool ompl_simplifier = false;
  /// Respect moving obstacles (false: plan in the static world and return an untimed path).
  bool avoid_movers = true;
  /// Attempts after the first one when the path meets a mover.
  int max_replans = 8;
  /// Half width of the time window blocked around a conflict, seconds (0: a quarter time step).
  double replan_window_s = 0.0;
  /// Receives OMPL's messages ("info: …", "warning: …"); empty drops them.
  std::function<void(const std::string&)> log;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Every setting but `log`, by its field name, as text (e.g. the common properties of an OMPL log).
std::map<std::string, std::string> toProperties(const OmplSettings& settings);

/// RRT*, Informed RRT* or BIT* from OMPL on the grid world. Thread-safe (queries are serialised).
class OmplPlanner : public core::Planner {
 public:
  /// Throws std::invalid_argument on invalid settings.
  explicit OmplPlanner(OmplSettings settings = {});

  std::string name() const override { return toString(settings_.algorithm); }
  /// Counters: iterations (all attempts), tree_size (vertices of the last attempt's tree),
  /// motion_checks, replans, region_stages (sampling-region stages of the last attempt; 1 when the
  /// first region sufficed), region_fraction (volume of the last region / the map's), raw_length_m
  /// (the returned path before simplification). progress: every improvement of the returned path.
  core::PlanResult plan(const core::World& world, const core::PlanQuery& query) override;
  const OmplSettings& settings() const { return settings_; }

 private:
  OmplSettings settings_;
};

}  // namespace gmaponet::baselines
