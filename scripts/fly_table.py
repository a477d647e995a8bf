#!/usr/bin/python3
"""Markdown tables of `gmaponet fly` summaries: one table per family, one row per planner.

  scripts/fly_table.py SUMMARY.csv [SUMMARY.csv ...]

SUMMARY.csv is DIR/summary.csv of `gmaponet fly --out DIR` (or of the families of
scripts/measure/closed-loop.sh, OUT/sweep/*/summary.csv).
Rates with their Wilson 95 % intervals, the length ratio to the hindsight optimum (successful
flights) with its normal 95 % interval, the median and p99 decision time (thread CPU) per step.
Exit code 2 with one message naming the file and column for a missing file or column.
"""

import csv
import os
import sys

COLUMNS = ["planner", "family", "episodes", "infeasible", "success_rate", "success_lo", "success_hi",
           "collision_rate", "collision_lo", "collision_hi", "near_miss_rate", "near_miss_lo", "near_miss_hi",
           "mean_length_ratio", "length_ratio_lo", "length_ratio_hi", "median_step_ms", "p99_step_ms",
           "mean_replans", "budget_miss_rate"]


class InputError(Exception):
    pass


def rows_of(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: file not found")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        for column in COLUMNS:
            if column not in (reader.fieldnames or []):
                raise InputError(f"{path}: missing column '{column}'")
        return [(path, r) for r in reader]


def num(path, row, column):
    try:
        return float(row[column])
    except ValueError:
        raise InputError(f"{path}: column '{column}' has a non-number '{row[column]}'")


def rate(path, r, name):
    return (f"{num(path, r, name + '_rate'):.2f} [{num(path, r, name + '_lo'):.2f}, "
            f"{num(path, r, name + '_hi'):.2f}]")


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    try:
        rows = [pr for path in argv for pr in rows_of(path)]
        families = []
        for _, r in rows:
            if r["family"] not in families:
                families.append(r["family"])
        for family in families:
            mine = [(p, r) for p, r in rows if r["family"] == family]
            p0, r0 = mine[0]
            print(f"**{family}** ({int(num(p0, r0, 'episodes'))} episodes with a hindsight optimum, "
                  f"{int(num(p0, r0, 'infeasible'))} without)\n")
            print("| planner | success | collisions | near-miss episodes | length / hindsight | "
                  "median ms/step | p99 ms/step | replans | budget misses |")
            print("|---|---|---|---|---|---|---|---|---|")
            for p, r in mine:
                length = (f"{num(p, r, 'mean_length_ratio'):.3f} [{num(p, r, 'length_ratio_lo'):.3f}, "
                          f"{num(p, r, 'length_ratio_hi'):.3f}]" if num(p, r, "success_rate") > 0 else "—")
                print(f"| {r['planner']} | {rate(p, r, 'success')} | {rate(p, r, 'collision')} | "
                      f"{rate(p, r, 'near_miss')} | {length} | {num(p, r, 'median_step_ms'):.3f} | "
                      f"{num(p, r, 'p99_step_ms'):.2f} | {num(p, r, 'mean_replans'):.1f} | "
                      f"{100 * num(p, r, 'budget_miss_rate'):.1f} % |")
            print()
    except InputError as e:
        print(f"fly_table.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
