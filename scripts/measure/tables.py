#!/usr/bin/python3
"""The tables of docs/results/ from the raw outputs of scripts/measure/*.sh.

    scripts/measure/tables.py TABLE OUT_DIR [INPUTS...]

Writes OUT_DIR/TABLE.csv (one row per table row, the table's columns and the raw numbers behind
them) and OUT_DIR/TABLE.md (the Markdown table of the page). The inputs of each TABLE are named in
its function below; the measurement scripts pass them. Only the Python standard library. Exit code 2
with one message naming the file for a missing or malformed input.
"""
import csv
import importlib.util
import json
import math
import os
import re
import statistics
import sys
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


# ---------------------------------------------------------------------------------------------
# planners.md


def astar_speed(out, bench_json):
    """bench_astar's JSON: one row per map."""
    labels = {"BM_AStar_den312d": "den312d (2D, 65×81, 8-conn.)", "BM_AStar_A1": "A1.3dmap (3D, 896×390×255, 26-conn.)"}
    rows, extra = [], []
    for name, e in benchmarks(bench_json).items():
        key = re.sub(r"/iterations:\d+", "", name)
        if key not in labels:
            continue
        passes = int(e["iterations"])
        problems = int(round(e["queries"] / passes))
        rows.append([labels[key], f"{problems} (× {passes} passes)" if passes > 1 else f"{problems} (seeded)",
                     f"{sig(e['median_query_ms'])} ms", f"{sig(e['mean_query_ms'])} ms",
                     f"{sig(e['expanded_per_s'] / 1e6)} M"])
        extra.append([problems, passes, e["median_query_ms"], e["mean_query_ms"], e["expanded_per_s"],
                      bench_ms(e), bench_ms(e) / problems])
    if not rows:
        raise InputError(f"{bench_json}: no BM_AStar_* entry")
    write(out, "astar-speed", ["map", "problems", "median query", "mean query", "expanded nodes / s"], rows,
          ["problems_n", "passes", "median_query_ms", "mean_query_ms", "expanded_per_s", "cpu_ms_per_pass",
           "mean_cpu_ms_per_query"], extra)


PLANNER_NAMES = {"astar": "A* (exact)", "rrtstar": "RRT*", "informed_rrtstar": "Informed RRT*", "bitstar": "BIT*",
                 "apf": "APF", "gmaponet": "G-MAPONet (shipped policy)",
                 "gmaponet_shield": "G-MAPONet + safety shield (`gmaponet_shield`)"}


PLANNER_ORDER = ["astar", "gmaponet", "gmaponet_shield", "rrtstar", "informed_rrtstar", "bitstar", "apf"]


def planner_order(summary):
    """The planners of a bench summary in the pages' order (the JSON object's keys are sorted)."""
    return sorted(summary, key=lambda p: (PLANNER_ORDER.index(p) if p in PLANNER_ORDER else len(PLANNER_ORDER), p))


def bench_cell(s, mean_when_far=False, mean_always=False):
    text = f"{s['solved']}/{s['problems']}, {s['mean_length_ratio']:.3f}, "
    med, mean = s["median_time_ms"], s["mean_time_ms"]
    if mean_always:
        return text + f"{sig(med)} ({sig(mean)}) ms"
    text += ms_text(med)
    if mean_when_far and mean > 5 * med:
        text += f" (mean {ms_text(mean)})"
    return text


def by_map(summary, planner, map_name, path):
    s = summary.get(planner)
    if s is None:
        raise InputError(f"{path}: no planner '{planner}'")
    if "by_map" not in s:
        return s
    for key, v in s["by_map"].items():
        if key == map_name or os.path.basename(key).startswith(map_name):
            return v
    raise InputError(f"{path}: planner '{planner}' has no map '{map_name}' in by_map")


def planners_builtin(out, summary_json, a1_problems, repeats):
    """`gmaponet bench --builtin paper-3d,paper-flight --scen A1 …` JSON summary."""
    summary = read_json(summary_json)
    head = ["planner", "paper-3d: success, ratio, time", "paper-flight",
            f"A1.3dmap ({a1_problems} problems × {repeats})"]
    rows, extra = [], []
    for planner in planner_order(summary):
        cells = [PLANNER_NAMES.get(planner, planner)]
        raw = [planner]
        for m in ("paper-3d", "paper-flight", "A1.3dmap"):
            s = by_map(summary, planner, m, summary_json)
            cells.append(bench_cell(s, mean_when_far=(m == "A1.3dmap")))
            raw += [s["solved"], s["problems"], s["mean_length_ratio"], s["median_time_ms"], s["mean_time_ms"]]
        rows.append(cells)
        extra.append(raw)
    ehead = ["planner_id"] + [f"{m}_{k}" for m in ("paper3d", "paperflight", "a1")
                              for k in ("solved", "problems", "ratio", "median_ms", "mean_ms")]
    write(out, "planners-builtin", head, rows, ehead, extra)


def ms1(x):
    """bench_ompl's milliseconds as the page prints them: one decimal below 100, none above."""
    return f"{x:.1f}" if x < 100 else f"{x:.0f}"


def ompl_levers(out, *texts):
    """bench_ompl's printed table(s), configs 'before' and 'after'."""
    runs = {}
    checkpoints = []
    for path in texts:
        try:
            lines = Path(path).read_text().splitlines()
        except OSError:
            raise InputError(f"{path}: file not found")
        for line in lines:
            f = line.split()
            if not f:
                continue
            if f[0] == "config":
                checkpoints = [x[1:] for x in f if x.startswith("@")]
                continue
            config, planner, map_name, success = f[0], f[1], f[2], f[3]
            first_md, first_mn, time_md = map(float, f[4:7])
            at = [(int(f[7 + 2 * i]), float(f[8 + 2 * i])) for i in range(len(checkpoints))]
            runs[(map_name, planner, config)] = (success, first_md, first_mn, time_md, at)
    head = ["map", "planner", "success before → after", "first md / mean ms, before → after",
            "time md ms, before → after", "ratio " + " / ".join(f"@{c}" for c in checkpoints) + " ms, before", "after"]
    names = {"rrtstar": "RRT\\*", "informed_rrtstar": "Informed RRT\\*", "bitstar": "BIT\\*"}
    rows, extra = [], []
    keys = sorted({(m, p) for m, p, _ in runs}, key=lambda k: (k[0], ["rrtstar", "informed_rrtstar", "bitstar"].index(k[1])
                                                               if k[1] in names else 9))
    for map_name, planner in keys:
        b, a = runs.get((map_name, planner, "before")), runs.get((map_name, planner, "after"))
        if not b or not a:
            raise InputError(f"{texts[0]}: {map_name} {planner} lacks config 'before' or 'after'")
        solved = lambda r: r[0].split("/")[0]
        ratios = lambda r: " / ".join(f"{x[1]:.3f}" for x in r[4])
        rows.append([map_name.split(".")[0], names.get(planner, planner), f"{solved(b)} → **{solved(a)}**",
                     f"{ms1(b[1])} / {ms1(b[2])} → {ms1(a[1])} / {ms1(a[2])}",
                     f"{ms1(b[3])} → {ms1(a[3])}", ratios(b), ratios(a)])
        extra.append([b[0], a[0], b[1], b[2], a[1], a[2], b[3], a[3]])
    write(out, "ompl-levers", head, rows,
          ["success_before", "success_after", "first_md_before", "first_mean_before", "first_md_after",
           "first_mean_after", "time_md_before", "time_md_after"], extra)


def policy_vs_planners(out, small_json, large_json, small_label, large_label):
    """Two `gmaponet bench --procedural …` JSON summaries."""
    small, large = read_json(small_json), read_json(large_json)
    head = ["planner", f"{small_label}: success, length / optimum, median (mean) time", large_label]
    rows, extra = [], []
    for planner in planner_order(small):
        if planner not in large:
            raise InputError(f"{large_json}: no planner '{planner}'")
        name = "A* (exact, space–time)" if planner == "astar" else PLANNER_NAMES.get(planner, planner)
        rows.append([name, bench_cell(small[planner], mean_always=True), bench_cell(large[planner], mean_always=True)])
        extra.append([planner] + [s[planner][k] for s in (small, large)
                                  for k in ("solved", "problems", "mean_length_ratio", "median_time_ms", "mean_time_ms")])
    write(out, "policy-vs-planners", head, rows,
          ["planner_id"] + [f"{f}_{k}" for f in ("small", "large") for k in ("solved", "problems", "ratio",
                                                                              "median_ms", "mean_ms")], extra)


def eval_cells(e):
    if e["episodes"] == 1:
        return ["solved" if e["success_rate"] == 1 else "failed", "none" if e["collision_rate"] == 0 else "collided",
                f"{e['spl']:.3f}", f"{e['mean_steps']:.0f}"]
    return [pct(e["success_rate"]), pct(e["collision_rate"]), f"{e['spl']:.3f}", f"{e['mean_steps']:.1f}"]


def policy_eval(out, *pairs):
    """LABEL=EVAL.json pairs (the JSON `gmaponet eval` prints)."""
    rows, extra = [], []
    for pair in pairs:
        label, path = pair.split("=", 1)
        e = read_json(path)
        rows.append([label] + eval_cells(e))
        extra.append([e["episodes"], e["success_rate"], e["collision_rate"], e["spl"], e["mean_steps"]])
    write(out, "policy-eval", ["evaluation maps (density 0.2)", "success", "collisions", "SPL", "mean steps"], rows,
          ["episodes", "success_rate", "collision_rate", "spl_value", "mean_steps_value"], extra)


def shield(out, *triples):
    """LABEL=BARE.json,SHIELDED.json."""
    rows, extra = [], []
    for t in triples:
        label, paths = t.split("=", 1)
        bare_path, shielded_path = paths.split(",")
        bare, sh = read_json(bare_path), read_json(shielded_path)
        text = lambda e: f"{pct(e['success_rate'])}, {pct(e['collision_rate'])}, {e['spl']:.3f}"
        rows.append([label, text(bare), text(sh), str(sh.get("shield_overrides", 0))])
        extra.append([bare["episodes"], bare["success_rate"], bare["collision_rate"], bare["spl"], sh["success_rate"],
                      sh["collision_rate"], sh["spl"]])
    write(out, "shield", ["traffic", "without the shield: success, collisions, SPL", "with the shield", "moves vetoed"],
          rows, ["episodes", "bare_success", "bare_collisions", "bare_spl", "shield_success", "shield_collisions",
                 "shield_spl"], extra)


ENCODERS = {"grpo": "mlp", "gat_grpo": "gat", "mha_grpo": "mha", "gmaponet": "gat_mha", "self_grpo": "self",
            "inter_grpo": "inter", "pos_grpo": "pos", "ppo": "mlp", "trpo": "mlp", "a3c": "mlp", "dqn": "mlp"}


def decision_speed(out, bench_json):
    """bench_rl's JSON: BM_TrainThroughput/A/P and BM_DecisionLatency/A/P, labels 'ALGO paper-3d|procedural-…'."""
    table = {}
    order = []
    for name, e in benchmarks(bench_json).items():
        label = e.get("label", "")
        if " " not in label:
            continue
        algo, env = label.split(" ", 1)
        if algo not in order:
            order.append(algo)
        col = ("train" if name.startswith("BM_TrainThroughput") else "latency", "procedural" in env)
        table.setdefault(algo, {})[col] = e
    rows, extra = [], []
    for algo in order:
        t = table[algo]
        cell = lambda k: (f"{t[k]['env_steps_per_s']:.0f} steps/s" if k[0] == "train" else f"{t[k]['decision_us']:.0f} µs") \
            if k in t else "—"
        keys = [("train", False), ("train", True), ("latency", False), ("latency", True)]
        rows.append([f"{algo} ({ENCODERS.get(algo, '?')})"] + [cell(k) for k in keys])
        extra.append([t[k].get("env_steps_per_s", t[k].get("decision_us")) if k in t else "" for k in keys])
    write(out, "decision-speed", ["algorithm (encoder)", "training, paper-3d", "training, 32×32×8 (8 movers)",
                                  "decision latency, paper-3d", "decision latency, 32×32×8"], rows,
          ["train_paper3d_steps_per_s", "train_procedural_steps_per_s", "latency_paper3d_us",
           "latency_procedural_us"], extra)


# ---------------------------------------------------------------------------------------------
# trajectory.md


def smoother_cell(e, rows=False, show_iterations=True):
    if e is None:
        return "—"
    if not e.get("converged"):
        return f"stopped: {e.get('label', 'not converged')}"
    text = ms_text(bench_ms(e))
    if not show_iterations:
        return text
    if rows:
        return text + f" ({e['iterations']:.0f}; {e['mover_rows']:.0f})"
    return text + f" ({e['iterations']:.0f})"


def smoother_sizes(out, bench_json, sizes):
    entries = benchmarks(bench_json)
    rows, extra = [], []
    for n in sizes.split(","):
        ip = find_bench(entries, "BM_Ipopt", n)
        if ip is None:
            raise InputError(f"{bench_json}: no BM_Ipopt/{n}")
        all_rows = find_bench(entries, "BM_IpoptAllRows", n)
        lbfgs = find_bench(entries, "BM_IpoptLbfgs", n)
        slsqp = find_bench(entries, "BM_NloptWith/slsqp", n)
        slsqp_rows = find_bench(entries, "BM_NloptAllRowsWith/slsqp", n)
        rows.append([n, smoother_cell(ip), smoother_cell(all_rows, rows=True), smoother_cell(lbfgs),
                     smoother_cell(slsqp, show_iterations=False), smoother_cell(slsqp_rows, show_iterations=False),
                     f"{ip['F_before']:.2f} → {ip['F_after']:.2f}"])
        extra.append([bench_ms(e) if e else "" for e in (ip, all_rows, lbfgs, slsqp, slsqp_rows)] +
                     [ip["F_before"], ip["F_after"]])
    write(out, "smoother-sizes", ["waypoints", "Ipopt, default", "Ipopt, all rows (mover rows)", "Ipopt L-BFGS",
                                  "NLopt SLSQP (`BM_NloptWith/slsqp`)", "SLSQP, all rows",
                                  "F before → after (eq 32, s)"], rows,
          ["ipopt_cpu_ms", "ipopt_all_rows_cpu_ms", "ipopt_lbfgs_cpu_ms", "slsqp_cpu_ms", "slsqp_all_rows_cpu_ms",
           "F_before", "F_after"], extra)


def nlopt_scaling(out, bench_json, sizes):
    entries = benchmarks(bench_json)
    rows, extra = [], []
    for n in sizes.split(","):
        ip = find_bench(entries, "BM_Ipopt", n)
        sp = find_bench(entries, "BM_NloptWith/auglag_sparse", n)
        if sp is None:
            raise InputError(f"{bench_json}: no BM_NloptWith/auglag_sparse/{n}")
        others = [find_bench(entries, f"BM_NloptWith/{a}", n) for a in ("slsqp", "auglag", "ccsaq", "mma")]
        ratio = f"{bench_ms(sp) / bench_ms(ip):.2f}" if ip and sp.get("converged") else ""
        solved = [e["F_after"] for e in [ip, sp] + others if e and e.get("converged")]
        cells = [n, smoother_cell(ip) if ip else "", smoother_cell(sp), ratio]
        for e in others:
            if e is None:
                cells.append("")
            elif e.get("converged"):
                cells.append(ms_text(bench_ms(e)))
            else:
                cells.append(f"{ms_text(bench_ms(e))}, stopped at F {e['F_after']:.2f}")
        cells.append(f"{solved[0]:.3f}" if solved else "—")
        rows.append(cells)
        extra.append([bench_ms(e) if e else "" for e in [ip, sp] + others])
    write(out, "nlopt-scaling", ["waypoints", "Ipopt (it.)", "**AUGLAG_SPARSE** (evals)", "ratio to Ipopt", "SLSQP",
                                 "LD_AUGLAG (dense)", "LD_CCSAQ", "LD_MMA", "F after (all solved ones)"], rows,
          ["ipopt_cpu_ms", "auglag_sparse_cpu_ms", "slsqp_cpu_ms", "auglag_cpu_ms", "ccsaq_cpu_ms", "mma_cpu_ms"], extra)


def smoother_of(summary, path):
    for key in ("smoother", "smooth", "trajectory_stage"):
        if isinstance(summary.get(key), dict) and "solve_ms" in summary[key]:
            return summary[key]
    for v in summary.values():
        if isinstance(v, dict) and "solve_ms" in v and "objective" in v:
            return v
    raise InputError(f"{path}: no smoother section (solve_ms, objective)")


def builtin_smoothing(out, *triples):
    """NAME=IPOPT_SUMMARY.json,NLOPT_SUMMARY.json (plan's summary.json)."""
    rows, extra = [], []
    for t in triples:
        name, paths = t.split("=", 1)
        ip_path, nl_path = paths.split(",")
        ip, nl = smoother_of(read_json(ip_path), ip_path), smoother_of(read_json(nl_path), nl_path)
        solver = nl.get("solver", "nlopt").split(":")[-1]
        unit = "iterations" if "ipopt" in ip.get("solver", "ipopt") else "evaluations"
        fb, fa = ip["objective_before"]["F"], ip["objective"]["F"]
        rows.append([name, ip["waypoints"], f"{ip['solve_ms']:.0f} ms, {ip['iterations']} {unit}",
                     f"{solver}: {nl['solve_ms']:.0f} ms, {nl['iterations']} evaluations",
                     f"{ip['objective']['F']:.5f} / {nl['objective']['F']:.5f}",
                     f"{fb:.2f} → {fa:.2f} s ({ip['objective']['time_s']:.2f} + {ip['objective']['energy']:.3f})"])
        extra.append([ip["solve_ms"], nl["solve_ms"], ip["iterations"], nl["iterations"], fb, fa, nl["objective"]["F"],
                      ip["validation"]["ok"], nl["validation"]["ok"]])
    write(out, "builtin-smoothing", ["scenario", "waypoints", "Ipopt (solve_ms, wall)", "NLopt default (solve_ms, wall)",
                                     "F after, Ipopt / NLopt", "F before → after (time + energy), Ipopt"], rows,
          ["ipopt_solve_ms", "nlopt_solve_ms", "ipopt_iterations", "nlopt_evaluations", "F_before", "F_ipopt",
           "F_nlopt", "ipopt_valid", "nlopt_valid"], extra)


def median_cv(entries, family, n):
    med = find_bench(entries, family, n, "median")
    cv = find_bench(entries, family, n, "cv")
    if med is None:
        one = find_bench(entries, family, n)  # one repetition: no aggregates
        return one, None
    return med, cv


def lever_cell(med, cv, bold=False):
    if med is None:
        return "—"
    t = ms_text(bench_ms(med))
    t = f"**{t}**" if bold else t
    spread = f", cv {sig(100 * cv['cpu_time'], 2)} %" if cv else ""
    return f"{t} ({med['iterations']:.0f} it.{spread})"


def ipopt_levers(out, bench_json, sizes):
    entries = benchmarks(bench_json)
    rows, extra, quiet = [], [], []
    for n in sizes.split(","):
        before, cvb = median_cv(entries, "BM_IpoptBefore", n)
        after, cva = median_cv(entries, "BM_Ipopt", n)
        refine, cvr = median_cv(entries, "BM_IpoptRefineOnce", n)
        coarse, cvc = median_cv(entries, "BM_IpoptCoarseStart", n)
        if before is None or after is None:
            raise InputError(f"{bench_json}: no BM_Ipopt/{n} or BM_IpoptBefore/{n}")
        ratio = bench_ms(after) / bench_ms(before)
        rows.append([n, lever_cell(before, cvb), lever_cell(after, cva, bold=True), f"**{ratio:.2f}**",
                     lever_cell(refine, cvr), lever_cell(coarse, cvc), f"{sig(after['F_after'], 6)}"])
        quiet.append([n, f"{ms_text(bench_ms(before))} ({before['iterations']:.0f} it.)",
                      f"**{ms_text(bench_ms(after))}** ({after['iterations']:.0f} it.)", f"{ratio:.2f}"])
        extra.append([bench_ms(e) if e else "" for e in (before, after, refine, coarse)] + [after["F_after"]])
    write(out, "ipopt-levers", ["waypoints",
                                "before: coarse start, Ipopt's starting options, refinement ≥ 1 (`BM_IpoptBefore`)",
                                "**after: the default** (`BM_Ipopt`)", "ratio after / before",
                                "relaxed start alone (`BM_IpoptRefineOnce`)",
                                "`min_refinement_steps` 0 alone (`BM_IpoptCoarseStart`)", "F"], rows,
          ["before_cpu_ms", "after_cpu_ms", "refine_once_cpu_ms", "coarse_start_cpu_ms", "F_value"], extra)
    write(out, "ipopt-quiet", ["waypoints", "before (`BM_IpoptBefore`)", "**after (`BM_Ipopt`, the default)**",
                               "ratio after / before"], quiet,
          ["before_cpu_ms", "after_cpu_ms"], [e[:2] for e in extra])


def ipopt_options(out, sizes, at, *pairs):
    """LABEL=BENCH.json per option set (bench_smoother --benchmark_filter='^BM_IpoptBefore/' --ipopt_option=…)."""
    rows, extra = [], []
    for pair in pairs:
        label, path = pair.split("=", 1)
        entries = benchmarks(path)
        its, cpu = [], ""
        for n in sizes.split(","):
            e = find_bench(entries, "BM_IpoptBefore", n)
            if e is None:
                raise InputError(f"{path}: no BM_IpoptBefore/{n}")
            its.append(f"{e['iterations']:.0f}")
            if n == at:
                cpu = bench_ms(e)
        rows.append([label, " / ".join(its), ms_text(cpu) if cpu != "" else "—"])
        extra.append([cpu])
    write(out, "ipopt-options", ["Ipopt options", "iterations " + " / ".join(sizes.split(",")), f"CPU at {at}"], rows,
          [f"cpu_ms_at_{at}"], extra)


# ---------------------------------------------------------------------------------------------
# routing.md


def route_rows(paths):
    rows = []
    for p in paths:
        rows += read_csv(p)
    if not rows:
        raise InputError(f"{paths[0]}: no rows")
    return rows


def by_instance(rows):
    out = {}
    for r in rows:
        out.setdefault(r["instance"], []).append(r)
    return out


def cpu_cell(x):
    return "< 0.001" if x < 0.001 else (f"{x:.3f}" if x < 0.1 else f"{x:.2f}" if x < 1 else f"{x:.1f}")


def cvrp_small(out, *results):
    rows, extra = [], []
    for inst, rs in by_instance(route_rows(results)).items():
        costs = [float(r["cost"]) for r in rs]
        gaps = [float(r["gap_pct"]) for r in rs if r["gap_pct"] != ""]
        best_cpu = max(float(r["best_cpu_s"]) for r in rs)
        rows.append([inst, rs[0]["n"], rs[0]["best_known"], f"{statistics.mean(costs):.1f}",
                     f"{statistics.mean(gaps):.2f} %" if gaps else "—", cpu_cell(best_cpu)])
        extra.append([len(rs), statistics.mean(costs), best_cpu])
    write(out, "cvrp-small", ["instance", "n", "optimum", f"mean cost ({len(rs)} seeds)", "gap",
                              "CPU s to the optimum (max over seeds)"], rows, ["seeds", "mean_cost", "max_best_cpu_s"],
          extra)


def cvrp_x(out, *results):
    rows, extra = [], []
    seeds = 0
    for inst, rs in by_instance(route_rows(results)).items():
        seeds = len(rs)
        costs = [float(r["cost"]) for r in rs]
        gaps = [float(r["gap_pct"]) for r in rs]
        cpu = [float(r["best_cpu_s"]) for r in rs]
        hw = t_half_width(gaps)
        routes = sorted({r["routes"] for r in rs})
        rows.append([inst, rs[0]["n"], rs[0]["best_known"], f"{statistics.mean(costs):.1f}",
                     f"{statistics.mean(gaps):.2f}" + (f" ± {hw:.2f}" if not math.isnan(hw) else ""),
                     "–".join(routes), f"{statistics.mean(cpu):.1f}, {max(cpu):.1f}"])
        extra.append([rs[0]["method"], len(rs), statistics.mean(costs), statistics.mean(gaps), hw])
    write(out, "cvrp-x", ["instance", "n", "best known", f"mean cost ({seeds} seeds)", "mean gap % (95 % CI)", "routes",
                          "CPU s to that cost (mean, max)"], rows,
          ["method", "seeds", "mean_cost", "mean_gap_pct", "gap_half_width"], extra)


def solomon_fleet(path):
    """VEHICLE section of a Solomon file: NUMBER CAPACITY on the line after the header."""
    lines = Path(path).read_text().splitlines()
    for i, line in enumerate(lines):
        if line.strip().upper().startswith("NUMBER"):
            for nxt in lines[i + 1:]:
                if nxt.strip():
                    return nxt.split()[0]
    return "?"


def solomon(out, data_dir, *results):
    rows, extra = [], []
    for inst, rs in by_instance(route_rows(results)).items():
        costs = [float(r["cost"]) for r in rs]
        gaps = [float(r["gap_pct"]) for r in rs]
        cpu = [float(r["best_cpu_s"]) for r in rs]
        hw = t_half_width(gaps)
        fleet = solomon_fleet(Path(data_dir) / f"{inst}.txt")
        routes = "–".join(sorted({r["routes"] for r in rs}))
        cpu_text = cpu_cell(cpu[0]) if len(cpu) == 1 else f"{statistics.mean(cpu):.2f} (mean), {max(cpu):.2f} (max)"
        rows.append([inst, rs[0]["n"], rs[0]["best_known"], f"{statistics.mean(costs):.1f}",
                     f"{statistics.mean(gaps):.2f}" + (f" ± {hw:.2f}" if not math.isnan(hw) else ""),
                     f"{routes} ({fleet})", len(rs), cpu_text])
        extra.append([statistics.mean(costs), statistics.mean(gaps), max(cpu)])
    write(out, "solomon", ["instance", "n", "best known distance", "mean cost", "gap %", "vehicles (the file's fleet)",
                           "seeds", "CPU s to that cost"], rows, ["mean_cost", "mean_gap_pct", "max_best_cpu_s"], extra)


# ---------------------------------------------------------------------------------------------
# delivery.md


def solve_row(path):
    s = read_json(path)
    if "F" not in s:
        raise InputError(f"{path}: no F (not solve's summary.json)")
    return s


def cpu_of(path):
    try:
        return float(Path(path).read_text().split()[0])
    except (OSError, IndexError, ValueError):
        raise InputError(f"{path}: no CPU seconds")


def end_to_end(out, *specs):
    """LABEL=SUMMARY.json,CPU_FILE; LABEL is 'instance|router|smooth'."""
    rows, extra = [], []
    for spec in specs:
        label, paths = spec.split("=", 1)
        summary, cpu = paths.split(",")
        s = solve_row(summary)
        d = s.get("deconfliction", {})
        inst, router, smooth = label.split("|")
        sep = s.get("min_separation_m")
        rows.append([inst, router, smooth, f"{s['F']:.1f}", f"{s['time_s']:.1f}", f"{s['energy']:.2f}",
                     f"{s['distance_m']:.0f}", f"{s['makespan_s']:.1f}", "—" if sep is None else f"{sep:.1f}",
                     f"{d.get('delayed_sorties', 0)} / {d.get('rerouted_sorties', 0)}", f"{cpu_of(cpu):.1f}"])
        extra.append([s["status"], s["all_valid"], s.get("matrix_ms"), s.get("routing_ms"), s.get("planning_ms")])
    write(out, "end-to-end", ["instance", "router", "smooth", "F (eq 32)", "time s", "energy", "distance m",
                              "makespan s", "min separation m", "delayed / rerouted", "CPU s"], rows,
          ["status", "all_valid", "matrix_ms", "routing_ms", "planning_ms"], extra)


def deadlines(out, *specs):
    """LABEL=SUMMARY.json,CPU_FILE; LABEL is 'instance|weight|uavs'."""
    rows, extra = [], []
    for spec in specs:
        label, paths = spec.split("=", 1)
        summary, cpu = paths.split(",")
        s = solve_row(summary)
        t = s["timeliness"]
        inst, weight, uavs = label.split("|")
        rows.append([inst, weight, uavs, f"{t['mtcr']:.2f} ({t['on_time']}/{t['customers_with_deadline']})",
                     f"{t['lateness_s']:.1f}", f"{s['F']:.1f}", f"{s['time_s']:.1f}", f"{s['energy']:.2f}",
                     f"{s['distance_m']:.0f}", f"{s['makespan_s']:.1f}", f"{cpu_of(cpu):.1f}"])
        extra.append([s["status"], s["all_valid"], t["mtcr"], t["lateness_s"]])
    write(out, "deadlines", ["instance", "lateness weight", "UAVs", "MTCR", "late s (sum)", "F (eq 32)", "time s",
                             "energy", "distance m", "makespan s", "CPU s"], rows,
          ["status", "all_valid", "mtcr_value", "lateness_s"], extra)


def fleet(out, *specs):
    """LABEL=SUMMARY.json; LABEL is 'instance, UAVs|mode'."""
    rows, extra = [], []
    for spec in specs:
        label, summary = spec.split("=", 1)
        s = read_json(summary)
        d = s["deconfliction"]
        inst, mode = label.split("|")
        sep = s.get("min_separation_m")
        moved = "–" if mode == "none" else f"{d['delayed_sorties']} / {d['rerouted_sorties']}"
        rows.append([inst, mode, len(s["sorties"]), f"{s['F']:.1f}", f"{s['makespan_s']:.1f}",
                     "—" if sep is None else f"{sep:.1f}", f"{d['conflicts']} / {d['pad_conflicts']}", moved,
                     f"{d['total_delay_s']:.0f}"])
        extra.append([s["status"], s["all_valid"], d["unresolved_sorties"]])
    write(out, "fleet", ["instance, UAVs", "mode", "sorties", "F (eq 32)", "makespan s", "min separation m",
                         "conflicts air / pad", "delayed / rerouted", "ground delay s"], rows,
          ["status", "all_valid", "unresolved_sorties"], extra)


# ---------------------------------------------------------------------------------------------
# training.md


def summary_of(folder):
    return read_json(Path(folder) / "summary.json")


def shipped(out, folder, cpu):
    s = summary_of(folder)
    rows = [[s["algo"], s["env"], s["episodes"], s["env_steps"], f"{s['wall_s']:.0f}", f"{cpu_of(cpu):.0f}",
             f"{s['env_steps_per_s']:.0f}", pct(s["train_success_last100"]), s["nce"]]]
    write(out, "shipped", ["algorithm", "environment", "episodes", "environment steps", "wall s", "CPU s", "steps/s",
                           "training success, last 100", "NCE"], rows)


def ablation(out, *specs):
    """LABEL=RUN_DIR,EVAL.json,CPU_FILE (EVAL may be '-': not evaluated)."""
    rows, extra = [], []
    for spec in specs:
        label, paths = spec.split("=", 1)
        run, ev, cpu = paths.split(",")
        s = summary_of(run)
        if ev == "-":
            e = None
        else:
            e = read_json(ev)
        rows.append([label, f"{s['wall_s']:.0f} s", s["nce"], pct(s["train_success_last100"])] +
                    ([pct(e["success_rate"], None), pct(e["collision_rate"]), f"{e['spl']:.3f}"] if e else ["—"] * 3))
        extra.append([s["episodes"], s["env_steps"], s["wall_s"], cpu_of(cpu)])
    write(out, "ablation", ["algorithm (encoder)", "training wall time", "NCE", "training success, last 100",
                            "eval success", "collisions", "SPL"], rows,
          ["episodes", "env_steps", "wall_s", "training_cpu_s"], extra)


def paper_2d(out, *specs):
    """LABEL=RUN_DIR[,RUN_DIR...] (one run per seed)."""
    rows, extra = [], []
    for spec in specs:
        label, runs = spec.split("=", 1)
        ss = [summary_of(r) for r in runs.split(",")]
        pptc = [bool(s.get("pptc")) for s in ss]
        rows.append([label, " / ".join(str(s["nce"]) for s in ss),
                     "yes" if all(pptc) else "no" if not any(pptc) else f"{sum(pptc)}/{len(pptc)}"])
        extra.append([len(ss)])
    seeds = len(specs[0].split("=", 1)[1].split(",")) if specs else 0
    write(out, "paper-2d", ["algorithm (encoder)", "NCE, seeds " + " / ".join(str(i + 1) for i in range(seeds)),
                            "PPTC (greedy reaches the goal), all seeds"], rows, ["seeds"], extra)


def closed_loop_training(out, *specs):
    """LABEL=DIR:PLANNER, the first the baseline (scripts/fly_compare.py's arguments)."""
    fc = load_module("fly_compare")
    labels, data = [], {}
    for spec in specs:
        label, rest = spec.split("=", 1)
        folder, planner = rest.rsplit(":", 1)
        labels.append(label)
        data[label] = fc.load(folder, planner)
        if not data[label]:
            raise InputError(f"{folder}: no flights of planner {planner}")
    common = set.intersection(*(set(d) for d in data.values()))
    traffic = sorted(k for k in common if int(k[0].split("/m")[1].split("/")[0]) > 0)
    if not traffic:
        raise InputError(f"{specs[0]}: the runs share no episode with traffic")
    n = len(traffic)
    base = labels[0]
    b = [int(data[base][k]["success"]) for k in traffic]
    rows, extra = [], []
    for label in labels:
        s = [int(data[label][k]["success"]) for k in traffic]
        lo, hi = fc.wilson(sum(s), n)
        cell = "—"
        if label != base:
            wins = sum(1 for x, y in zip(s, b) if x > y)
            losses = sum(1 for x, y in zip(s, b) if x < y)
            m, dlo, dhi = fc.paired_diff([x - y for x, y in zip(s, b)])
            cell = (f"+{wins} / −{losses}, p = {fc.sign_test(wins, losses):.2g}, "
                    f"{m:+.3f} [{dlo:+.3f}, {dhi:+.3f}]").replace("-", "−")
        rows.append([label, f"{sum(s) / n:.2f} [{lo:.2f}, {hi:.2f}]", cell])
        extra.append([sum(s), n])
    write(out, "closed-loop-training", [f"planner ({n} paired episodes)", "success",
                                        f"vs {base} (won / lost, sign test, paired difference)"], rows,
          ["arrived", "episodes"], extra)


# ---------------------------------------------------------------------------------------------
# closed-loop.md, study.md, scale-out.md, robustness.md


def families(out, *summaries):
    """Every family's table (scripts/fly_table.py) and their summary.csv rows in one CSV."""
    ft = load_module("fly_table")
    rows = []
    for p in summaries:
        rows += [r for _, r in ft.rows_of(p)]
    if not rows:
        raise InputError(f"{summaries[0]}: no rows")
    with open(Path(out) / "families.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = ft.main(list(summaries))
    if rc != 0:
        raise InputError(f"{summaries[0]}: scripts/fly_table.py failed")
    (Path(out) / "families.md").write_text(buf.getvalue())


def study(out, *folders):
    """Both modes' results.csv in one CSV; the tables by scripts/study_tables.py."""
    st = load_module("study_tables")
    rows = []
    for folder in folders:
        rows += read_csv(Path(folder) / "results.csv")
    with open(Path(out) / "study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = st.main(["study_tables.py"] + list(folders))
    if rc != 0:
        raise InputError(f"{folders[0]}: scripts/study_tables.py failed")
    (Path(out) / "study-tables.md").write_text(buf.getvalue().lstrip("\n"))


def scale_out(out, rounds_csv):
    """The rounds of scripts/measure/scale-out.sh: sweep,kind,round,wall_s,cpu_s,identical."""
    rs = read_csv(rounds_csv)
    order, groups = [], {}
    for r in rs:
        key = (r["sweep"], r["kind"])
        if key not in groups:
            order.append(key)
        groups.setdefault(key, []).append(r)
    names = {"unsharded": "unsharded (`gmaponet experiment … --out DIR`)",
             "parallel2": "2 shards, `run_shards.sh --shards 2 --jobs 2` (+ merge)",
             "slurm4": "4-task local Slurm array + merge job (2 CPUs)"}
    rows = []
    for sweep, kind in order:
        g = groups[(sweep, kind)]
        walls = ", ".join(f"{float(r['wall_s']):.1f}" for r in g)
        cpus = ", ".join(f"{float(r['cpu_s']):.1f}" for r in g if r["cpu_s"] != "") or "—"
        same = "—" if kind == "unsharded" else ("identical" if all(r["identical"] == "yes" for r in g) else "differ")
        rows.append([f"`{sweep}`, {names.get(kind, kind)}", walls, cpus, same])
    write(out, "scale-out", ["the same sweep", "wall, s (rounds)", "CPU, s (user + sys)", "reports"], rows)


def fuzz_campaign(out, summary_csv, cpu_csv=None):
    """fuzz/run.sh's summary.csv rows (one per target), CPU seconds per target from cpu_csv."""
    rs = read_csv(summary_csv)
    if not rs:
        raise InputError(f"{summary_csv}: no rows")
    for c in ("target", "executions", "wall_s", "corpus_files", "coverage_edges", "features", "peak_rss_mb",
              "findings"):
        if c not in rs[0]:
            raise InputError(f"{summary_csv}: missing column '{c}'")
    cpu = {r["target"]: r["cpu_s"] for r in read_csv(cpu_csv)} if cpu_csv else {}
    rows, extra = [], []
    for r in rs:
        ex, wall = int(float(r["executions"])), float(r["wall_s"])
        rows.append([r["target"], f"{ex:,}", f"{wall:.1f}", f"{int(ex / wall):,}" if wall > 0 else "—",
                     r["corpus_files"], r["coverage_edges"], r["features"], r["peak_rss_mb"], r["findings"]])
        extra.append([cpu.get(r["target"], "")])
    write(out, "fuzz-campaign", ["target", "executions", "wall s", "exec/s", "corpus files", "edges (cov)", "features",
                                 "peak RSS MB", "findings"], rows, ["cpu_s"], extra)


TABLES = {
    "astar-speed": astar_speed, "planners-builtin": planners_builtin, "ompl-levers": ompl_levers,
    "policy-vs-planners": policy_vs_planners, "policy-eval": policy_eval, "shield": shield,
    "decision-speed": decision_speed, "smoother-sizes": smoother_sizes, "nlopt-scaling": nlopt_scaling,
    "builtin-smoothing": builtin_smoothing, "ipopt-levers": ipopt_levers, "ipopt-options": ipopt_options,
    "cvrp-small": cvrp_small, "cvrp-x": cvrp_x, "solomon": solomon, "end-to-end": end_to_end,
    "deadlines": deadlines, "fleet": fleet, "shipped": shipped, "ablation": ablation, "paper-2d": paper_2d,
    "closed-loop-training": closed_loop_training, "families": families, "study": study, "scale-out": scale_out,
    "fuzz-campaign": fuzz_campaign,
}


def main(argv):
    if len(argv) < 3 or argv[1] not in TABLES:
        print(__doc__.strip() + "\n\nTABLE is one of: " + ", ".join(TABLES), file=sys.stderr)
        return 2
    try:
        TABLES[argv[1]](argv[2], *argv[3:])
    except InputError as e:
        print(f"tables.py {argv[1]}: {e}", file=sys.stderr)
        return 2
    except (KeyError, ValueError, IndexError) as e:
        print(f"tables.py {argv[1]}: malformed input ({type(e).__name__}: {e})", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
