"""plan() and route(): the C++ results as Python objects with NumPy arrays."""

import json
import os

from . import _gmaponet


class PlanResult:
    """One plan query, as ``gmaponet plan`` answers it.

    Attributes:
        status: "success", "no_path", "timeout", ... (core::PlanStatus).
        message: why the planner failed (empty on success).
        planner: the planner's name.
        length_m: length of the coarse path, metres.
        planning_ms: the planner's wall time, milliseconds.
        path: N x 3 float64 waypoints of the coarse path, **metres** in the scenario's local frame
            (cell centres for grid planners), start first, goal last.
        path_cells: M x 3 int32 **cell indices** (x, y, z) of grid planners (empty for the others).
        path_times_s: arrival time per waypoint of time-aware planners (else empty).
        leg_status: "flown", "plan_failed" or "smoothing_failed" (pipeline/leg.hpp).
        flight_source: "none", "smoothed", "as-planned" or "fallback-as-planned".
        trajectory_positions_m, trajectory_speeds_mps, trajectory_times_s: the flight (N + 1
            points, N segment speeds, N + 1 times), empty when nothing was flown.
        validation: the validator's report of the path (summary.json's "validation": ok,
            violations, min_static_clearance_m, timed); None when no path was found.
        trajectory_validation: the validator's report of the flight (None without a flight).
        summary: the command's summary.json, without its "files" entry.
        files: the rendered flight files (name -> bytes) of ``export``.
    """

    def __init__(self, raw):
        self.summary = json.loads(raw.pop("summary"))
        for key, value in raw.items():
            setattr(self, key, value)
        self.validation = self.summary.get("validation")
        self.trajectory_validation = self.summary.get("trajectory", {}).get("validation")

    @property
    def ok(self):
        """The leg was flown and its check found nothing (the command's exit 0 and 'validation ok')."""
        check = self.trajectory_validation if self.flight_source in ("smoothed", "fallback-as-planned") \
            else self.validation
        return self.leg_status == "flown" and bool(check and check["ok"])

    def __repr__(self):
        return f"<gmaponet.PlanResult {self.planner} {self.status}, {self.length_m:.1f} m, {len(self.path)} waypoints>"


class RouteResult:
    """One routing run, as ``gmaponet route`` makes it.

    Attributes:
        routes: list of routes, each a list of customer indices (depot excluded).
        cost: total cost of the routes.
        solution: the routes in the CVRPLIB .sol format (the command's solution.sol).
        summary: the run's entry of the command's summary.json ("runs"[0]): instance, customers,
            best_known, gap_pct, cpu_s, iterations, feasible, ...
    """

    def __init__(self, raw):
        self.summary = json.loads(raw["summary"])
        self.routes = raw["routes"]
        self.cost = raw["cost"]
        self.solution = raw["solution"]

    def __repr__(self):
        return f"<gmaponet.RouteResult cost {self.cost:g}, {len(self.routes)} routes>"


def plan(scenario, planner="astar", smooth="none", policy=None, connectivity=None, time_budget_ms=1000.0, seed=1,
         ignore_movers=False, observation=None, export=None):
    """Plans ``scenario`` (a :class:`Scenario`) as ``gmaponet plan`` does with the same options.

    ``planner``: a name of ``gmaponet plan --planner`` (astar, rrtstar, ..., gmaponet); ``smooth``:
    ipopt, nlopt or none; ``policy``: a policy folder for learned planners (None: the shipped one);
    ``connectivity``: 4 or 8 (2D), 6, 18 or 26 (3D); ``export``: flight formats, "csv,json,qgc,..."
    (their files in ``result.files``). Returns a :class:`PlanResult`.
    """
    return PlanResult(_gmaponet.plan(
        scenario, planner=planner, smooth=smooth, policy=None if policy is None else os.fspath(policy),
        connectivity=None if connectivity is None else str(connectivity), time_budget_ms=time_budget_ms, seed=seed,
        ignore_movers=ignore_movers, observation=observation, export=export))


def route(path, time_limit_s=0.0, seed=1, method="hgs", iterations=0, no_improvement=20000, wall_clock=False,
          sol=None, format=None, solomon_distance="truncated"):
    """Routes one instance as ``gmaponet route`` does: a CVRPLIB .vrp (``--cvrp``) or a Solomon
    .txt (``--vrptw``), ``format`` "cvrplib" or "solomon" (default: by the extension). ``sol``: the
    best known solution, for the gap. Returns a :class:`RouteResult`.
    """
    path = os.fspath(path)
    if format is None:
        format = "solomon" if path.lower().endswith(".txt") else "cvrplib"
    return RouteResult(_gmaponet.route(
        path, format, time_limit_s=time_limit_s, seed=seed, method=method, iterations=iterations,
        no_improvement=no_improvement, wall_clock=wall_clock, sol="" if sol is None else os.fspath(sol),
        solomon_distance=solomon_distance))
