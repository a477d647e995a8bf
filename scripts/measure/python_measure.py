#!/usr/bin/env python3
"""The tables of docs/results/python.md (run by scripts/measure/python.sh, which documents the
arguments): the environment's step from Python against the C++ step, and plan() from Python
against the command's planner time.

Step overhead: episodes of random statically legal actions are drawn once, then replayed twice in
the same process, alternating in rounds: through Env.step from Python (each call timed alone with
time.thread_time_ns: the step, the fresh observation arrays, the tuple and the info dict) and by
the C++ loop of the binding (Env._cpp_step_times: GridEnv::step then GridEnv::observe into reused
buffers, each step timed alone with the same thread CPU clock). Both are the trainer's step; the
overhead is the difference of the medians.

Plan time: `gmaponet plan --builtin paper-flight --planner P` and gmaponet.plan(builtin
("paper-flight"), planner=P), alternating; both report the planner's own planning_ms (the
planner's steady clock, as summary.json records it), compared by their medians.
"""

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def record_episodes(env, seed, steps):
    """Actions of episodes 0, 1, ... of `seed` (random legal moves) until `steps` steps in all."""
    rng = np.random.default_rng(seed)
    episodes, total = [], 0
    obs, _ = env.reset(seed=seed)
    while total < steps:
        actions, done = [], False
        while not done and total < steps:
            allowed = np.flatnonzero(obs["action_mask"])
            a = int(rng.choice(allowed)) if allowed.size else 0
            obs, _, terminated, truncated, _ = env.step(a)
            actions.append(a)
            total += 1
            done = terminated or truncated
        episodes.append(actions)
        obs, _ = env.reset()
    return episodes


def python_step_times(env, seed, episodes):
    clock = time.thread_time_ns
    times = []
    env.reset(seed=seed)
    for k, actions in enumerate(episodes):
        env.reset(options={"episode": k})
        step = env.step
        for a in actions:
            t0 = clock()
            step(a)
            times.append(clock() - t0)
    return np.asarray(times, dtype=np.int64)


def env_rows(gmaponet, steps, rounds):
    configs = [
        ("procedural 16×16×6, density 0.2, 6 movers; full observation (the shipped policy's)",
         dict(env="procedural", size=(16, 16, 6), density=0.2, moving=6)),
        ("paper-3d; paper observation", dict(env="paper-3d", observation="paper")),
    ]
    rows = []
    for label, config in configs:
        env = gmaponet.Env(**config)
        episodes = record_episodes(env, 1, steps)
        py, cpp = [], []
        for _ in range(rounds):
            py.append(python_step_times(env, 1, episodes))
            cpp.append(env._cpp_step_times(1, episodes))
        py, cpp = np.concatenate(py), np.concatenate(cpp)
        mp, mc = float(np.median(py)) / 1000, float(np.median(cpp)) / 1000
        rows.append({"environment": label, "steps": len(py) // rounds, "rounds": rounds,
                     "cpp_median_us": round(mc, 2), "python_median_us": round(mp, 2),
                     "overhead_median_us": round(mp - mc, 2), "python_p90_us": round(float(np.percentile(py, 90)) / 1000, 2),
                     "cpp_p90_us": round(float(np.percentile(cpp, 90)) / 1000, 2)})
    return rows


def plan_rows(gmaponet, exe, planners, runs):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for planner in planners:
            cli_ms, py_ms, py_call_ms = [], [], []
            scenario = gmaponet.builtin("paper-flight")
            for i in range(runs):
                out = os.path.join(tmp, f"{planner}-{i}")
                subprocess.run([exe, "plan", "--builtin", "paper-flight", "--planner", planner, "--out", out],
                               check=True, capture_output=True)
                with open(os.path.join(out, "summary.json")) as f:
                    summary = json.load(f)
                cli_ms.append(summary["planning_ms"])
                t0 = time.perf_counter()
                r = gmaponet.plan(scenario, planner=planner)
                py_call_ms.append(1000 * (time.perf_counter() - t0))
                py_ms.append(r.planning_ms)
                if r.length_m != summary["length_m"]:
                    raise SystemExit(f"python_measure: {planner}: Python length {r.length_m} != CLI {summary['length_m']}")
            c, p = statistics.median(cli_ms), statistics.median(py_ms)
            rows.append({"planner": planner, "runs": runs, "cli_planning_ms": round(c, 2),
                         "python_planning_ms": round(p, 2), "ratio": round(p / c, 3),
                         "python_call_ms": round(statistics.median(py_call_ms), 2),
                         "length_m": round(r.length_m, 1)})
    return rows


def write(out, name, rows, header, cells):
    with open(os.path.join(out, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in cells(r)) + " |" for r in rows]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, name + ".md"), "w") as f:
        f.write(text)
    return text


ENV_HEADER = ["environment", "steps (× rounds)", "C++ step, median µs", "Python step, median µs",
              "overhead, median µs", "p90 C++ / Python µs"]
PLAN_HEADER = ["planner (paper-flight)", "runs", "CLI planning_ms, median", "Python planning_ms, median",
               "Python / CLI", "Python plan() call, median ms (wall)"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--gmaponet", required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--rounds", type=int, required=True)
    ap.add_argument("--plan-runs", type=int, required=True)
    ap.add_argument("--planners", required=True)
    ap.add_argument("--page", default="")
    ap.add_argument("--provenance", default="")
    a = ap.parse_args()
    import gmaponet

    env = env_rows(gmaponet, a.steps, a.rounds)
    env_md = write(a.out, "env-step", env, ENV_HEADER, lambda r: [
        r["environment"], f"{r['steps']} × {r['rounds']}", r["cpp_median_us"], r["python_median_us"],
        f"**{r['overhead_median_us']}**", f"{r['cpp_p90_us']} / {r['python_p90_us']}"])
    plan = plan_rows(gmaponet, a.gmaponet, a.planners.split(","), a.plan_runs)
    plan_md = write(a.out, "plan-time", plan, PLAN_HEADER, lambda r: [
        r["planner"], r["runs"], r["cli_planning_ms"], r["python_planning_ms"], f"**{r['ratio']}**",
        r["python_call_ms"]])
    print(env_md + "\n" + plan_md)
    if a.page:
        with open(a.provenance) as f:
            provenance = f.read().strip()
        worst_env = max(r["overhead_median_us"] for r in env)
        worst_plan = max(abs(r["ratio"] - 1) for r in plan)
        page = PAGE.format(provenance=provenance, env_table=env_md.strip(), plan_table=plan_md.strip(),
                           worst_env=worst_env, worst_plan=f"{100 * worst_plan:.1f}")
        with open(a.page, "w") as f:
            f.write(page)
        print(f"python_measure: wrote {a.page}", file=sys.stderr)


PAGE = """# Results: the Python module

What calling the library from Python (`gmaponet`, docs/python.md) costs against calling it from
C++: the training environment's step, and a plan query against the command line's.
`scripts/measure/python.sh OUT` regenerates both tables (`OUT/env-step.md`, `OUT/plan-time.md`) and
this page; `--quick` runs a miniature of each in seconds (CTest's `MeasureScript.python`).

> **Provenance.** {provenance}

## Environment step from Python

Each step is timed alone with the thread's CPU clock (`CLOCK_THREAD_CPUTIME_ID`; Python's
`time.thread_time_ns`) on the same episodes, replayed from recorded random legal actions, in
alternating rounds in one process. **C++ step**: `GridEnv::step` then `GridEnv::observe` into
reused buffers, the trainer's step, looped in C++ (`Env._cpp_step_times`). **Python step**: one
`env.step(a)` call from Python, which does the same and returns fresh NumPy arrays in a dict, the
reward, the two flags and the info dict (the Gymnasium interface). Target: at most 20 µs of
overhead (median); the largest measured is {worst_env} µs.

{env_table}

## plan() from Python against the command line

`gmaponet plan --builtin paper-flight --planner P --out DIR` and `gmaponet.plan(gmaponet.builtin
("paper-flight"), planner=P)`, alternating, each reporting the planner's own `planning_ms` (its
steady clock, as `summary.json` records it; both paths run the same `cli::runPlanQuery`). Target:
within 5 %; the largest measured difference is {worst_plan} %. The last column is the whole Python
call (planning, validation, the result's arrays), wall clock.

{plan_table}
"""

if __name__ == "__main__":
    main()
