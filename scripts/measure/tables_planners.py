"""The tables of docs/results/planners.md."""
import os
import re
from pathlib import Path

from table_io import InputError, bench_ms, benchmarks, ms_text, pct, read_json, sig, write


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


def jps_speed(out, bench_csv):
    """bench_jps --out CSV: one row per map (medians over problems of per-problem CPU-time minima)."""
    import csv
    try:
        with open(bench_csv, newline="") as f:
            lines = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"{bench_csv}: {e.strerror}")
    if not lines:
        raise InputError(f"{bench_csv}: no map line")
    rows, extra = [], []
    for r in lines:
        a, j = float(r["astar_median_us"]), float(r["jps_median_us"])
        ratio = float(r["ratio_jps_over_astar"])
        rows.append([r["map"].removesuffix(".map"), r["problems"], f"{sig(a)} µs", f"{sig(j)} µs", sig(ratio),
                     f"{sig(1.0 / ratio) if ratio > 0 else '—'}×", r["mismatches"]])
        extra.append([r["rounds"], r["inner"], a, j, ratio])
    write(out, "jps-speed", ["map", "problems", "A* median query", "JPS median query", "JPS / A*", "speed-up",
                             "length mismatches"], rows,
          ["rounds", "inner", "astar_median_us", "jps_median_us", "ratio_jps_over_astar"], extra)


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
