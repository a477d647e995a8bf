#!/usr/bin/env python3
"""Plan a flight on a built-in scenario, smooth it, and plot the trajectory with matplotlib.

    python3 examples/python/plan_and_plot.py [--builtin paper-flight] [--planner astar]
                                             [--smooth ipopt] [--out trajectory.png]

Prints the planner's result and the validator's verdict, and writes a figure: the top view over
the obstacles (the grid's blocked columns) and the altitude and speed profiles over time.
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gmaponet  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--builtin", default="paper-flight")
    p.add_argument("--planner", default="astar")
    p.add_argument("--smooth", default="ipopt", help="ipopt, nlopt or none")
    p.add_argument("--out", default="trajectory.png")
    a = p.parse_args()

    scenario = gmaponet.builtin(a.builtin)
    result = gmaponet.plan(scenario, planner=a.planner, smooth=a.smooth)
    print(f"{scenario.name}: {result.planner} {result.status}, {result.length_m:.0f} m, "
          f"{result.planning_ms:.1f} ms; flight {result.flight_source}, "
          f"validation {'ok' if result.ok else 'FAILED'}")
    if result.status != "success":
        raise SystemExit(1)

    grid = scenario.grid  # [x, y, z], 1 blocked
    blocked_columns = grid.any(axis=2).T  # [y, x] for imshow
    extent = [0, grid.shape[0] * scenario.cell_size_m, 0, grid.shape[1] * scenario.cell_size_m]
    path = result.path  # coarse path, metres
    flight = result.trajectory_positions_m
    t = result.trajectory_times_s

    fig, (top, alt, speed) = plt.subplots(1, 3, figsize=(15, 4.5))
    top.imshow(blocked_columns, origin="lower", extent=extent, cmap="Greys", alpha=0.6)
    top.plot(path[:, 0], path[:, 1], "o-", ms=2, lw=1, color="tab:blue", label=f"{result.planner} path")
    if len(flight):
        top.plot(flight[:, 0], flight[:, 1], "-", lw=2, color="tab:red", label=f"flight ({result.flight_source})")
    top.set(title=f"{scenario.name}: top view (grey: blocked at some altitude)", xlabel="x [m]", ylabel="y [m]", aspect="equal")
    top.legend(loc="best", fontsize=8)
    if len(flight):
        alt.plot(t, flight[:, 2], color="tab:red")
        mids = 0.5 * (t[1:] + t[:-1])
        speed.step(mids, result.trajectory_speeds_mps, where="mid", color="tab:green")
    alt.set(title="altitude", xlabel="t [s]", ylabel="z [m]")
    speed.set(title="segment speed", xlabel="t [s]", ylabel="[m/s]",
              ylim=(0, 1.1 * np.max(result.trajectory_speeds_mps, initial=1.0)))
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out} ({len(flight)} trajectory points, flight time "
          f"{(t[-1] - t[0]) if len(t) else 0.0:.1f} s, max speed {np.max(result.trajectory_speeds_mps, initial=0):.1f} m/s)")


if __name__ == "__main__":
    main()
