#!/usr/bin/env python3
"""The counts and numbers fuzz/README.md and data/README.md quote, checked against the tree.

    tests/scripts/doc_counts_test.py SOURCE_DIR [CTEST BUILD_DIR]

fuzz/README.md: its table lists exactly the fuzz targets of fuzz/CMakeLists.txt, one
fuzz/<target>_fuzzer.cpp each (and, given CTEST and BUILD_DIR, one FuzzReplay test each); the
message bound, the fuzzers' limits and the smoke's seconds are the code's. data/README.md: the
number of X instances, every "INSTANCE = COST" it quotes equals the Cost line of that instance's
.sol file, and the delivery instance's deadlines and lateness weight are the file's.
"""
import glob
import json
import os
import re
import subprocess
import sys

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def one(pattern, text, where):
    m = re.search(pattern, text)
    if not m:
        failures.append(f"{where}: no match for {pattern!r}")
        return None
    return m


def fuzz_readme(src, ctest, build):
    readme = read(os.path.join(src, "fuzz/README.md"))
    table = re.findall(r"^\| `([a-z0-9_]+)` \|", readme, re.M)
    cmake = read(os.path.join(src, "fuzz/CMakeLists.txt"))
    m = one(r"set\(GMAPONET_FUZZ_TARGETS\s+([^)]*)\)", cmake, "fuzz/CMakeLists.txt")
    targets = m.group(1).split() if m else []
    sources = sorted(os.path.basename(p)[: -len("_fuzzer.cpp")]
                     for p in glob.glob(os.path.join(src, "fuzz/*_fuzzer.cpp")))
    check(sorted(table) == sorted(targets),
          f"fuzz/README.md's table lists {sorted(table)}, fuzz/CMakeLists.txt builds {sorted(targets)}")
    check(len(table) == len(set(table)), f"fuzz/README.md's table lists a target twice: {table}")
    check(sorted(targets) == sources, f"fuzz/CMakeLists.txt builds {sorted(targets)}, the sources are {sources}")
    if ctest and build:
        listed = subprocess.run([ctest, "-N", "-R", r"^FuzzReplay\."], cwd=build, capture_output=True,
                                text=True, check=True).stdout
        replays = sorted(re.findall(r"FuzzReplay\.([a-z0-9_]+)", listed))
        check(replays == sorted(table), f"ctest has the replays {replays}, fuzz/README.md's table {sorted(table)}")

    # "at most source + 644 characters": core/error.hpp's bound.
    error = read(os.path.join(src, "core/error.hpp"))
    field = one(r"kMaxErrorFieldChars = (\d+);", error, "core/error.hpp")
    problem = one(r"kMaxErrorProblemChars = (\d+);", error, "core/error.hpp")
    quoted = one(r"at most source \+ (\d+) characters", readme, "fuzz/README.md")
    if field and problem and quoted:
        bound = int(field.group(1)) + int(problem.group(1)) + 4
        check(int(quoted.group(1)) == bound, f"fuzz/README.md quotes source + {quoted.group(1)}, the bound is {bound}")

    # "(`limits.cpp`: 2^18 cells, 16 MiB)".
    limits = read(os.path.join(src, "fuzz/limits.cpp"))
    quoted = one(r"`limits\.cpp`: 2\^(\d+) cells, (\d+) MiB", readme, "fuzz/README.md")
    cells = one(r"max_grid_cells = std::uint64_t\{1\} << (\d+);", limits, "fuzz/limits.cpp")
    memory = one(r"max_memory_bytes = std::uint64_t\{(\d+)\} << 20;", limits, "fuzz/limits.cpp")
    if quoted and cells and memory:
        check(quoted.group(1) == cells.group(1), f"fuzz/README.md quotes 2^{quoted.group(1)} cells, limits.cpp 2^{cells.group(1)}")
        check(quoted.group(2) == memory.group(1), f"fuzz/README.md quotes {quoted.group(2)} MiB, limits.cpp {memory.group(1)}")

    # "a 20 s smoke per target": scripts/sanitize.sh's default.
    quoted = one(r"then a (\d+) s smoke per target", readme, "fuzz/README.md")
    seconds = one(r"(?m)^seconds=(\d+)$", read(os.path.join(src, "scripts/sanitize.sh")), "scripts/sanitize.sh")
    if quoted and seconds:
        check(quoted.group(1) == seconds.group(1),
              f"fuzz/README.md quotes a {quoted.group(1)} s smoke, scripts/sanitize.sh runs {seconds.group(1)} s")


def data_readme(src):
    data = os.path.join(src, "data")
    readme = read(os.path.join(data, "README.md"))
    words = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10}
    quoted = one(r"— (\w+) CVRPLIB \"X\" instances", readme, "data/README.md")
    if quoted:
        n = len(glob.glob(os.path.join(data, "vrp/cvrp-x/*.vrp")))
        check(words.get(quoted.group(1)) == n, f"data/README.md quotes {quoted.group(1)} X instances, there are {n}")

    costs = re.findall(r"\b([A-Z]-n\d+-k\d+|[CR]\d{3}) = (\d+(?:\.\d+)?)\b", readme)
    check(len(costs) >= 10, f"data/README.md: only {len(costs)} quoted costs found: {costs}")
    for name, cost in costs:
        sols = glob.glob(os.path.join(data, "vrp", "*", name + ".sol"))
        if len(sols) != 1:
            failures.append(f"data/README.md quotes {name} = {cost}, but there is no single {name}.sol")
            continue
        m = one(r"(?mi)^cost\s+(\S+)\s*$", read(sols[0]), os.path.relpath(sols[0], src))
        if m:
            check(float(m.group(1)) == float(cost), f"data/README.md quotes {name} = {cost}, {name}.sol says {m.group(1)}")

    # The multi-trip instances' optima ("C201R0.25 = 15006"), against their "Cost: N" lines.
    multi = re.findall(r"\b([A-Z][A-Z0-9_]*R\d\.\d+) = (\d+)\b", readme)
    check(len(multi) == len(glob.glob(os.path.join(data, "vrp/mtvrptwr/*.vrp"))),
          f"data/README.md quotes {len(multi)} MTVRPTWR optima, data/vrp/mtvrptwr holds a different number of instances")
    for name, cost in multi:
        path = os.path.join(data, "vrp", "mtvrptwr", name + ".sol")
        if not os.path.exists(path):
            failures.append(f"data/README.md quotes {name} = {cost}, but there is no vrp/mtvrptwr/{name}.sol")
            continue
        m = one(r"(?mi)^cost:\s*(\S+)\s*$", read(path), os.path.relpath(path, src))
        if m:
            check(float(m.group(1)) == float(cost), f"data/README.md quotes {name} = {cost}, {name}.sol says {m.group(1)}")

    # "a soft deadline of 150 s on every third customer (c3, c6, …, c30) and `lateness_weight` 10".
    quoted = one(r"soft deadline of (\d+) s on every third customer \(c3, c6, …, c(\d+)\) and\s+`lateness_weight` (\d+)",
                 readme, "data/README.md")
    delivery = json.loads(read(os.path.join(data, "vrp/delivery/A-n32-k5-deadlines.json")))
    if quoted:
        deadline, last, weight = int(quoted.group(1)), int(quoted.group(2)), int(quoted.group(3))
        with_deadline = [c["name"] for c in delivery["customers"] if "deadline_s" in c]
        expected = [f"c{k}" for k in range(3, last + 1, 3)]
        check(with_deadline == expected, f"the delivery instance's deadlines are on {with_deadline}, data/README.md says {expected}")
        check(all(c["deadline_s"] == deadline for c in delivery["customers"] if "deadline_s" in c),
              f"a deadline of the delivery instance is not {deadline} s")
        check(delivery.get("lateness_weight") == weight,
              f"the delivery instance's lateness_weight is {delivery.get('lateness_weight')}, data/README.md says {weight}")


def main():
    if len(sys.argv) not in (2, 4):
        print(__doc__, file=sys.stderr)
        return 2
    src = sys.argv[1]
    ctest, build = (sys.argv[2], sys.argv[3]) if len(sys.argv) == 4 else (None, None)
    fuzz_readme(src, ctest, build)
    data_readme(src)
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("fuzz/README.md and data/README.md: every quoted count matches the tree")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
