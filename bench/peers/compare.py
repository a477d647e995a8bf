#!/usr/bin/python3
"""The peers table from the rounds of bench/peers/peers.sh, and the check that every length agrees.

    bench/peers/compare.py OUT_DIR CSV...

Each CSV is one round of one tool: either `tool,map,line,length,cpu_us` (the peer runners) or the
`--problems-out` file of bench_jps (our A* and JPS: map,line,…,astar_length,jps_length,astar_min_us,
jps_min_us). Per tool and problem the minimum CPU time over the rounds is kept; a map's cell is the
median of these minima. Every length of every tool and round must equal our A*'s on the same problem
(relative 1e-7; a failed search counts as a mismatch), and our A*'s must be there for every problem
a peer answered. Writes OUT_DIR/peers.md and OUT_DIR/peers.csv; prints each mismatch and exits 1 when
there is one, 2 on a missing or malformed input.
"""
import csv
import statistics
import sys
from pathlib import Path

TOOLS = [("ours_astar", "A* (ours)"), ("ours_jps", "JPS (ours)"), ("pathfinding_astar", "PathFinding.js A*"),
         ("pathfinding_jps", "PathFinding.js JPS"), ("networkx_astar", "networkx A*")]
OURS = ("ours_astar", "ours_jps")


class InputError(Exception):
    pass


def num(x):
    """x with three significant digits and no exponent (3471.2 -> 3470, 1.604 -> 1.6)."""
    return f"{float(f'{x:.3g}'):g}" if abs(x) < 1e5 else f"{x:.0f}"


def read_rounds(files):
    """{(tool, map, line): [(length, cpu_us), …]} over every file."""
    runs = {}
    for path in files:
        try:
            with open(path, newline="") as f:
                rows = list(csv.DictReader(f))
        except OSError as e:
            raise InputError(f"{path}: {e.strerror}")
        if not rows:
            raise InputError(f"{path}: no problem")
        for r in rows:
            try:
                if "tool" in r:
                    items = [(r["tool"], float(r["length"]), float(r["cpu_us"]))]
                else:
                    items = [("ours_astar", float(r["astar_length"]), float(r["astar_min_us"])),
                             ("ours_jps", float(r["jps_length"]), float(r["jps_min_us"]))]
                key = (r["map"], int(r["line"]))
            except (KeyError, TypeError, ValueError) as e:
                raise InputError(f"{path}: malformed line ({e})")
            for tool, length, us in items:
                if tool not in dict(TOOLS):
                    raise InputError(f"{path}: unknown tool '{tool}'")
                runs.setdefault((tool,) + key, []).append((length, us))
    return runs


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out = Path(argv[1])
    try:
        runs = read_rounds(argv[2:])
    except InputError as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 2
    reference = {(m, l): runs[("ours_astar", m, l)][0][0] for (t, m, l) in runs if t == "ours_astar"}
    mismatches = []
    for (tool, m, l), values in sorted(runs.items()):
        ref = reference.get((m, l))
        for length, _ in values:
            if ref is None or length < 0 or abs(length - ref) > 1e-7 * max(1.0, ref):
                mismatches.append(f"{tool} {m} line {l}: length {length:.9f}, our A* "
                                  f"{'none' if ref is None else f'{ref:.9f}'}")
    maps = sorted({m for (_, m, _) in runs})
    present = [(t, label) for t, label in TOOLS if any(k[0] == t for k in runs)]
    head = ["map", "problems"] + [f"{label}, median µs" for _, label in present]
    peers = [t for t, _ in present if t not in OURS]
    if peers:
        head.append("fastest peer / our fastest")
    head.append("length mismatches")
    rows = []
    for m in maps:
        med = {}
        for t, _ in present:
            mins = [min(us for _, us in v) for (tt, mm, _), v in runs.items() if tt == t and mm == m]
            med[t] = statistics.median(mins) if mins else None
        problems = sum(1 for (t, mm, _) in runs if t == "ours_astar" and mm == m)
        row = [m.removesuffix(".map"), problems] + [num(med[t]) if med[t] is not None else "—" for t, _ in present]
        ours = [med[t] for t in OURS if med.get(t) is not None]
        theirs = [med[t] for t in peers if med.get(t) is not None]
        if peers:
            row.append(f"{num(min(theirs) / min(ours))}×" if ours and theirs else "—")
        row.append(sum(1 for x in mismatches if f" {m} line " in x))
        rows.append(row)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "peers.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)
    with open(out / "peers.md", "w") as f:
        f.write("| " + " | ".join(head) + " |\n|" + "---|" * len(head) + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(c) for c in r) + " |\n")
    for x in mismatches:
        print(f"compare.py: mismatch: {x}", file=sys.stderr)
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
