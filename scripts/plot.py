#!/usr/bin/python3
"""Figures from the CSV files gmaponet writes (Debian's python3-matplotlib, no other packages).

  scripts/plot.py training RUN_DIR [RUN_DIR ...] --out training.png [--window 100]
      episodes.csv of one or more `gmaponet train` runs: rolling success rate, rolling return and
      the distribution of returns over the last quarter of each run (the panels of the paper's
      Figures 9 and 12), one colour per run, labelled by folder name.
  scripts/plot.py bench ROWS.csv --out bench.png
      `gmaponet bench --out ROWS.csv`: per planner the success rate, the length / optimum ratio of
      solved runs and the query time.
  scripts/plot.py trajectory OUT_DIR --out trajectory.png
      `gmaponet plan --smooth ... --out OUT_DIR`: the coarse path (path.csv) and the smoothed
      trajectory (trajectory.csv) from above, coloured by speed, with altitude and speed over time.

Uses /usr/bin/python3 on purpose: the Debian interpreter is the one that sees python3-matplotlib.
Exit code 2 with one message naming the file and column for a missing file or column.
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402


class InputError(Exception):
    pass


def read_csv(path, required):
    """Rows of a CSV file as dicts; every column in `required` must be in the header."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: file not found")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        for column in required:
            if column not in header:
                raise InputError(f"{path}: missing column '{column}'")
        rows = list(reader)
    if not rows:
        raise InputError(f"{path}: no data rows")
    return rows


def number(path, row, column):
    try:
        return float(row[column])
    except (TypeError, ValueError):
        raise InputError(f"{path}: column '{column}' has a non-number '{row[column]}'")


def rolling_mean(values, window):
    out, total = [], 0.0
    for i, v in enumerate(values):
        total += v
        if i >= window:
            total -= values[i - window]
        out.append(total / min(i + 1, window))
    return out


def plot_training(args):
    fig, (ax_success, ax_return, ax_hist) = plt.subplots(1, 3, figsize=(15, 4.2))
    for run in args.runs:
        path = os.path.join(run, "episodes.csv")
        rows = read_csv(path, ["episode", "return", "success"])
        episodes = [number(path, r, "episode") for r in rows]
        returns = [number(path, r, "return") for r in rows]
        success = [number(path, r, "success") for r in rows]
        label = os.path.basename(os.path.normpath(run))
        ax_success.plot(episodes, rolling_mean(success, args.window), label=label)
        ax_return.plot(episodes, rolling_mean(returns, args.window), label=label)
        tail = returns[len(returns) * 3 // 4:]
        ax_hist.hist(tail, bins=30, alpha=0.5, label=label)
    ax_success.set(xlabel="episode", ylabel=f"success rate (rolling {args.window})", ylim=(-0.02, 1.02))
    ax_return.set(xlabel="episode", ylabel=f"episode return, shaped and undiscounted (rolling {args.window})")
    ax_hist.set(xlabel="return, last quarter of training", ylabel="episodes")
    for ax in (ax_success, ax_return, ax_hist):
        ax.grid(alpha=0.3)
    ax_success.legend(fontsize="small")
    return fig


def plot_bench(args):
    path = args.rows
    rows = read_csv(path, ["planner", "solved", "length_ratio", "time_ms"])
    planners = sorted({r["planner"] for r in rows})
    success, ratios, times = [], [], []
    for p in planners:
        mine = [r for r in rows if r["planner"] == p]
        solved = [r for r in mine if number(path, r, "solved") > 0]
        success.append(len(solved) / len(mine))
        ratios.append([number(path, r, "length_ratio") for r in solved] or [float("nan")])
        times.append([max(number(path, r, "time_ms"), 1e-3) for r in mine])
    fig, (ax_s, ax_r, ax_t) = plt.subplots(1, 3, figsize=(15, 4.2))
    ax_s.bar(planners, success)
    ax_s.set(ylabel="success rate", ylim=(0, 1.05))
    ax_r.boxplot(ratios, labels=planners)
    ax_r.axhline(1.0, color="grey", lw=0.8, ls="--")
    ax_r.set(ylabel="length / optimum (solved runs)")
    ax_t.boxplot(times, labels=planners)
    ax_t.set(ylabel="query time, ms", yscale="log")
    for ax in (ax_s, ax_r, ax_t):
        ax.grid(alpha=0.3, axis="y")
        ax.tick_params(axis="x", labelrotation=30)
    fig.suptitle(os.path.basename(path))
    return fig


def plot_trajectory(args):
    traj_path = os.path.join(args.out_dir, "trajectory.csv")
    rows = read_csv(traj_path, ["t_s", "x_m", "y_m", "z_m", "speed_mps"])
    t = [number(traj_path, r, "t_s") for r in rows]
    x = [number(traj_path, r, "x_m") for r in rows]
    y = [number(traj_path, r, "y_m") for r in rows]
    z = [number(traj_path, r, "z_m") for r in rows]
    v = [number(traj_path, r, "speed_mps") for r in rows]
    fig, (ax_xy, ax_z, ax_v) = plt.subplots(1, 3, figsize=(15, 4.2))
    path_csv = os.path.join(args.out_dir, "path.csv")
    if os.path.isfile(path_csv):
        coarse = read_csv(path_csv, ["x_m", "y_m", "z_m"])
        ax_xy.plot([number(path_csv, r, "x_m") for r in coarse], [number(path_csv, r, "y_m") for r in coarse],
                   "o--", color="grey", lw=1, ms=3, label="coarse path")
    # A colour range of at least 1 m/s, so that a constant-speed flight is one colour, not noise.
    mid, half = (min(v) + max(v)) / 2, max((max(v) - min(v)) / 2, 0.5)
    points = ax_xy.scatter(x, y, c=v, s=6, cmap="viridis", vmin=mid - half, vmax=mid + half, label="trajectory")
    fig.colorbar(points, ax=ax_xy, label="speed, m/s")
    ax_xy.set(xlabel="x (east), m", ylabel="y (north), m", aspect="equal")
    ax_xy.legend(fontsize="small")
    ax_z.plot(t, z)
    ax_z.set(xlabel="t, s", ylabel="z above the map origin, m")
    ax_v.step(t, v, where="post")
    ax_v.set(xlabel="t, s", ylabel="speed, m/s", ylim=(min(0.0, min(v)), max(v) * 1.1 + 0.1))
    for ax in (ax_xy, ax_z, ax_v):
        ax.grid(alpha=0.3)
        ax.ticklabel_format(useOffset=False)
    return fig


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="figure", required=True)
    p = sub.add_parser("training", help="training curves of gmaponet train runs")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--window", type=int, default=100)
    p.set_defaults(draw=plot_training)
    p = sub.add_parser("bench", help="planner comparison from gmaponet bench rows")
    p.add_argument("rows", metavar="ROWS.csv")
    p.set_defaults(draw=plot_bench)
    p = sub.add_parser("trajectory", help="coarse path and smoothed trajectory of gmaponet plan")
    p.add_argument("out_dir", metavar="OUT_DIR")
    p.set_defaults(draw=plot_trajectory)
    for p in sub.choices.values():
        p.add_argument("--out", required=True, metavar="FILE.png")
    args = parser.parse_args(argv)
    if getattr(args, "window", 1) < 1:
        print("plot.py: --window must be >= 1", file=sys.stderr)
        return 2
    try:
        fig = args.draw(args)
    except InputError as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 2
    fig.tight_layout()
    tmp = args.out + ".tmp.png"  # written whole, then renamed: no partial figure on failure
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
