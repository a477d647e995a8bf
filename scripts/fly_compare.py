#!/usr/bin/env python3
"""Paired comparison of planners across `gmaponet fly` runs of the same families.

    scripts/fly_compare.py LABEL=DIR:PLANNER [LABEL=DIR:PLANNER ...] [--baseline LABEL] [--markdown]

Each argument names one planner of one sweep folder (scripts/measure/closed-loop.sh layout: OUT/sweep/<family>/
flights.csv, or a single `gmaponet fly --out DIR`). Episodes are paired by (family, episode,
map_seed, traffic_seed): every planner flew the same map against the same realised traffic, so the
comparison is paired (common random numbers). For each family and pooled over all families with
traffic (movers > 0), per planner: success rate (Wilson 95 %), and against the baseline (the first
label unless --baseline): episodes won / lost on success, the exact two-sided sign test, and the mean
paired difference in success with a 95 % interval (normal, on the per-episode differences; over
families pooled it is the difference of the pooled rates).
"""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict


def wilson(k, n, z=1.959964):
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def sign_test(wins, losses):
    n = wins + losses
    if n == 0:
        return 1.0
    k = min(wins, losses)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def paired_diff(diffs, z=1.959964):
    n = len(diffs)
    if n == 0:
        return (float("nan"), float("nan"), float("nan"))
    m = sum(diffs) / n
    if n < 2:
        return (m, float("nan"), float("nan"))
    var = sum((d - m) ** 2 for d in diffs) / (n - 1)
    h = z * math.sqrt(var / n)
    return (m, m - h, m + h)


def flight_files(folder):
    direct = os.path.join(folder, "flights.csv")
    if os.path.isfile(direct):
        return [direct]
    return sorted(
        os.path.join(folder, d, "flights.csv")
        for d in os.listdir(folder)
        if os.path.isfile(os.path.join(folder, d, "flights.csv"))
    )


def load(folder, planner):
    rows = {}
    for f in flight_files(folder):
        with open(f, newline="") as fh:
            for r in csv.DictReader(fh):
                if r["planner"] != planner or r["feasible"] != "1":
                    continue
                key = (r["family"], int(r["episode"]), r["map_seed"], r["traffic_seed"])
                rows[key] = r
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="LABEL=DIR:PLANNER")
    ap.add_argument("--baseline", help="label compared against (default: the first)")
    ap.add_argument("--markdown", action="store_true", help="print Markdown tables")
    a = ap.parse_args()
    labels, data = [], {}
    for spec in a.runs:
        if "=" not in spec or ":" not in spec.split("=", 1)[1]:
            sys.exit(f"fly_compare.py: '{spec}' is not LABEL=DIR:PLANNER")
        label, rest = spec.split("=", 1)
        folder, planner = rest.rsplit(":", 1)
        if not os.path.isdir(folder):
            sys.exit(f"fly_compare.py: {folder}: no such folder")
        labels.append(label)
        data[label] = load(folder, planner)
        if not data[label]:
            sys.exit(f"fly_compare.py: {folder} holds no flights of planner {planner}")
    base = a.baseline or labels[0]
    if base not in data:
        sys.exit(f"fly_compare.py: --baseline {base} is not one of the labels")
    common = set.intersection(*(set(d) for d in data.values()))
    if not common:
        sys.exit("fly_compare.py: the runs share no episode")
    families = sorted({k[0] for k in common}, key=lambda f: (f.split("/")[0], int(f.split("/m")[1].split("/")[0]), f))

    def block(keys, title):
        n = len(keys)
        out = [f"{title} ({n} paired episodes)"]
        b = [int(data[base][k]["success"]) for k in keys]
        for label in labels:
            s = [int(data[label][k]["success"]) for k in keys]
            c = [data[label][k]["end"] in ("static_collision", "left_map", "mover_collision") for k in keys]
            lo, hi = wilson(sum(s), n)
            line = f"  {label:<22} success {sum(s)/n:.3f} [{lo:.3f}, {hi:.3f}]  collisions {sum(c)/n:.3f}"
            if label != base:
                wins = sum(1 for x, y in zip(s, b) if x > y)
                losses = sum(1 for x, y in zip(s, b) if x < y)
                m, dlo, dhi = paired_diff([x - y for x, y in zip(s, b)])
                line += (f"  vs {base}: +{wins}/-{losses}, sign test p = {sign_test(wins, losses):.3g},"
                         f" difference {m:+.3f} [{dlo:+.3f}, {dhi:+.3f}]")
            out.append(line)
        return out, b

    rows_md = []
    for fam in families:
        keys = sorted(k for k in common if k[0] == fam)
        lines, _ = block(keys, fam)
        if not a.markdown:
            print("\n".join(lines))
        n = len(keys)
        b = [int(data[base][k]["success"]) for k in keys]
        cells = [fam, str(n)]
        for label in labels:
            s = [int(data[label][k]["success"]) for k in keys]
            cells.append(f"{sum(s)/n:.2f}")
            if label != base:
                wins = sum(1 for x, y in zip(s, b) if x > y)
                losses = sum(1 for x, y in zip(s, b) if x < y)
                cells.append(f"+{wins}/−{losses}")
        rows_md.append(cells)
    traffic = sorted(k for k in common if int(k[0].split("/m")[1].split("/")[0]) > 0)
    pooled, _ = block(traffic, "pooled over families with traffic")
    if a.markdown:
        head = ["family", "episodes"]
        for label in labels:
            head.append(f"{label} success")
            if label != base:
                head.append(f"{label} vs {base}")
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows_md:
            print("| " + " | ".join(r) + " |")
        print()
    print("\n".join(pooled))


if __name__ == "__main__":
    main()
