"""Reading the raw outputs of scripts/measure/*.sh and writing the tables: the parts every table uses."""
import csv
import importlib.util
import json
import math
import re
import statistics
from pathlib import Path

HERE = Path(__file__).resolve().parent


class InputError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Reading inputs, formatting numbers


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError:
        raise InputError(f"{path}: file not found")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON ({e})")


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError:
        raise InputError(f"{path}: file not found")


def write(out_dir, name, head, rows, extra_head=(), extra_rows=None):
    """TABLE.md with the columns `head`; TABLE.csv with `head` + `extra_head`."""
    out = Path(out_dir)
    extra_rows = extra_rows or [[] for _ in rows]
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(list(head) + list(extra_head))
        for r, e in zip(rows, extra_rows):
            w.writerow(list(r) + list(e))
    with open(out / f"{name}.md", "w") as f:
        f.write("| " + " | ".join(head) + " |\n")
        f.write("|" + "---|" * len(head) + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(c) for c in r) + " |\n")


def sig(x, digits=2):
    """x with `digits` significant digits, no exponent (447 -> 447, 5.04 -> 5.0, 0.0617 -> 0.062)."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    if x == 0:
        return "0"
    exp = math.floor(math.log10(abs(x)))
    decimals = max(0, digits - 1 - exp)
    return f"{x:.{decimals}f}"


def ms_text(ms):
    """A time in ms as the pages print it: 4.7 ms, 10.8 ms, 638 ms, 1.58 s."""
    if ms is None or math.isnan(ms):
        return "—"
    if ms >= 1000:
        return f"{sig(ms / 1000, 3)} s"
    return f"{sig(ms, 3) if ms >= 10 else sig(ms, 2)} ms"


def pct(x, decimals=None):
    v = 100 * x
    if decimals is None:
        decimals = 0 if abs(v - round(v)) < 1e-9 else 1
    return f"{v:.{decimals}f} %"


def t_half_width(values):
    """Half-width of the 95 % Student-t interval of the mean (0 for one value)."""
    n = len(values)
    if n < 2:
        return float("nan")
    t = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}.get(n - 1, 1.96)
    return t * statistics.stdev(values) / math.sqrt(n)


def load_module(name):
    spec = importlib.util.spec_from_file_location(name, HERE.parent / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def benchmarks(path):
    """Google Benchmark JSON (--benchmark_format=json): {name: entry}, aggregates as NAME_median etc."""
    data = read_json(path)
    if "benchmarks" not in data:
        raise InputError(f"{path}: no 'benchmarks' array (not Google Benchmark JSON)")
    out = {}
    for b in data["benchmarks"]:
        out[b["name"]] = b
    return out


def bench_ms(entry):
    """cpu_time of a Google Benchmark entry in ms."""
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[entry.get("time_unit", "ns")]
    return entry["cpu_time"] * scale


def find_bench(entries, family, size, aggregate=None):
    """The entry of FAMILY/SIZE (with or without /iterations:N; NAME_median for an aggregate)."""
    for name, e in entries.items():
        base = re.sub(r"/iterations:\d+", "", name)
        if aggregate:
            if e.get("run_type") != "aggregate" or e.get("aggregate_name") != aggregate:
                continue
            base = re.sub(r"_" + aggregate + "$", "", base)
        elif e.get("run_type") == "aggregate":
            continue
        if base == f"{family}/{size}":
            return e
    return None


def cpu_of(path):
    try:
        return float(Path(path).read_text().split()[0])
    except (OSError, IndexError, ValueError):
        raise InputError(f"{path}: no CPU seconds")
