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

Trainer equivalence: episodes of random legal actions through Env from Python, then the C++
trainer's own replay of the same actions on the same episode of the same seed (trainer_replay,
Trainer::replay: the collector the trainer learns from); the observations are compared byte for
byte and the rewards exactly (float32, as the trainer records them).

Plan time: `gmaponet plan --builtin paper-flight --planner P` and one gmaponet.plan(builtin
("paper-flight"), planner=P) in a fresh interpreter, alternating, each a fresh process that plans
once; both report the planner's own planning_ms (the planner's steady clock, as summary.json
records it), compared by their medians. A third column plans again in this (warm) process.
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


EQUIVALENCE_CONFIGS = [
    ("paper-2d", dict(env="paper-2d")),
    ("paper-3d, paper observation", dict(env="paper-3d", observation="paper")),
    ("procedural 16×16×6, 6 movers", dict(env="procedural", size=(16, 16, 6), density=0.2, moving=6)),
    ("procedural 12×12, ppo (discount 0.99)", dict(env="procedural", size=(12, 12), density=0.2, moving=3, algo="ppo")),
    ("paper-3d, closed loop, cv", dict(env="paper-3d", closed_loop=True)),
    ("procedural 12×12×4, closed loop, intent",
     dict(env="procedural", size=(12, 12, 4), density=0.1, moving=4, closed_loop=True, prediction="intent")),
    ("paper-3d, closed loop, safe", dict(env="paper-3d", closed_loop=True, prediction="safe")),
]


def equivalence_rows(gmaponet, seeds, episodes):
    rows = []
    for label, config in EQUIVALENCE_CONFIGS:
        env = gmaponet.Env(**config)
        compared = steps = obs_equal = rewards_equal = 0
        for seed in seeds:
            rng = np.random.default_rng(seed)
            env.reset(seed=seed)
            for k in range(episodes):
                obs, info = env.reset(seed=seed) if k == 0 else env.reset()
                assert info["episode"] == k
                observations, rewards, actions, done = [obs], [], [], False
                while not done:
                    allowed = np.flatnonzero(obs["action_mask"])
                    a = int(rng.choice(allowed)) if allowed.size else 0
                    obs, reward, terminated, truncated, _ = env.step(a)
                    observations.append(obs)
                    rewards.append(reward)
                    actions.append(a)
                    done = terminated or truncated
                replay = gmaponet.trainer_replay(actions, episode=k, seed=seed, **config)
                same_obs = all(np.stack([o[key] for o in observations]).tobytes() == replay[key].tobytes()
                               for key in ("nodes", "valid", "global", "action_mask"))
                same_rewards = np.asarray(rewards, dtype=np.float32).tobytes() == replay["rewards"].tobytes()
                compared += 1
                steps += len(actions)
                obs_equal += same_obs
                rewards_equal += same_rewards
        rows.append({"environment": label, "seeds": f"{seeds[0]}" if len(seeds) == 1 else f"{seeds[0]}–{seeds[-1]}", "episodes": compared, "steps": steps,
                     "observations_identical": obs_equal, "rewards_identical": rewards_equal})
    return rows


# One plan() in a fresh interpreter, as the command plans in a fresh process: the planner's
# planning_ms, the length, and the call's wall time.
FRESH_PLAN = (
    "import json, sys, time\n"
    "import gmaponet\n"
    "s = gmaponet.builtin('paper-flight')\n"
    "t0 = time.perf_counter()\n"
    "r = gmaponet.plan(s, planner=sys.argv[1])\n"
    "print(json.dumps([r.planning_ms, r.length_m, 1000 * (time.perf_counter() - t0)]))\n"
)


def plan_rows(gmaponet, exe, planners, runs):
    """Fresh processes: `gmaponet plan` and one plan() in a fresh interpreter, alternating."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for planner in planners:
            cli_ms, py_ms, py_call_ms = [], [], []
            for i in range(runs):
                out = os.path.join(tmp, f"{planner}-{i}")
                subprocess.run([exe, "plan", "--builtin", "paper-flight", "--planner", planner, "--out", out],
                               check=True, capture_output=True)
                with open(os.path.join(out, "summary.json")) as f:
                    summary = json.load(f)
                cli_ms.append(summary["planning_ms"])
                fresh = subprocess.run([sys.executable, "-c", FRESH_PLAN, planner], check=True, capture_output=True,
                                       text=True)
                planning_ms, length_m, call_ms = json.loads(fresh.stdout)
                py_ms.append(planning_ms)
                py_call_ms.append(call_ms)
                if length_m != summary["length_m"]:
                    raise SystemExit(f"python_measure: {planner}: Python length {length_m} != CLI {summary['length_m']}")
            c, p = statistics.median(cli_ms), statistics.median(py_ms)
            rows.append({"planner": planner, "runs": runs, "cli_planning_ms": round(c, 2),
                         "python_planning_ms": round(p, 2), "ratio": round(p / c, 3),
                         "python_call_ms": round(statistics.median(py_call_ms), 2), "length_m": round(length_m, 1)})
    return rows


def warm_plan_rows(gmaponet, exe, planners, rounds, repeat):
    """Warm processes: `gmaponet bench --builtin paper-flight --planners P --repeat K` (one process
    planning K times, its CSV's time_ms) and K plan() calls in this process, alternating rounds."""
    rows = []
    scenario = gmaponet.builtin("paper-flight")
    with tempfile.TemporaryDirectory() as tmp:
        for planner in planners:
            cli_ms, py_ms = [], []
            for r in range(rounds):
                out = os.path.join(tmp, f"{planner}-{r}.csv")
                subprocess.run([exe, "bench", "--builtin", "paper-flight", "--planners", planner, "--repeat",
                                str(repeat), "--out", out], check=True, capture_output=True)
                with open(out) as f:
                    runs = list(csv.DictReader(f))
                if len(runs) != repeat or any(row["status"] != "success" for row in runs):
                    raise SystemExit(f"python_measure: {planner}: gmaponet bench did not solve paper-flight {repeat} times")
                cli_ms += [float(row["time_ms"]) for row in runs]
                py_ms += [gmaponet.plan(scenario, planner=planner).planning_ms for _ in range(repeat)]
            c, p = statistics.median(cli_ms), statistics.median(py_ms)
            rows.append({"planner": planner, "plans": len(py_ms), "cli_planning_ms": round(c, 2),
                         "python_planning_ms": round(p, 2), "ratio": round(p / c, 3)})
    return rows


def pic_rows(raw, rounds):
    """bench_astar of the two builds (raw/pic-{pic,nopic}-R.json, Google Benchmark's JSON):
    per benchmark, the median over the rounds of its CPU time per iteration, and their ratio."""
    times = {}
    for build in ("nopic", "pic"):
        for r in range(1, rounds + 1):
            with open(os.path.join(raw, f"pic-{build}-{r}.json")) as f:
                for b in json.load(f)["benchmarks"]:
                    times.setdefault(b["name"], {}).setdefault(build, []).append(b["cpu_time"])
    rows = []
    for name, by_build in times.items():
        if by_build.get("pic") is None or by_build.get("nopic") is None:
            raise SystemExit(f"python_measure: {name} ran in one build only")
        n, p = statistics.median(by_build["nopic"]), statistics.median(by_build["pic"])
        rows.append({"benchmark": name, "rounds": rounds, "nopic_cpu_ms": round(n, 2), "pic_cpu_ms": round(p, 2),
                     "ratio": round(p / n, 3), "nopic_range_ms": f"{min(by_build['nopic']):.2f}–{max(by_build['nopic']):.2f}",
                     "pic_range_ms": f"{min(by_build['pic']):.2f}–{max(by_build['pic']):.2f}"})
    return rows


def pic_verdict(rows):
    """Whether each benchmark's PIC median lies within the non-PIC build's range of rounds."""
    inside = all(float(r["nopic_range_ms"].split("–")[0]) <= r["pic_cpu_ms"] <= float(r["nopic_range_ms"].split("–")[1])
                 for r in rows)
    if inside:
        return ("within the spread of the build without the module over its rounds: no cost measured, so the "
                "module is built by default when pybind11 is found")
    return "outside the spread of the build without the module over its rounds"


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
EQUIVALENCE_HEADER = ["environment", "seeds", "episodes (steps)", "observations identical, byte for byte",
                      "rewards identical"]
PIC_HEADER = ["benchmark (bench_astar)", "rounds", "without the module, CPU ms / iteration (median)",
              "position-independent, CPU ms / iteration (median)", "PIC / non-PIC", "ranges, ms (non-PIC; PIC)"]
PLAN_HEADER = ["planner (paper-flight)", "runs", "CLI planning_ms, median", "Python planning_ms, median",
               "Python / CLI", "Python plan() call, median ms (wall)"]
WARM_HEADER = ["planner (paper-flight), warm", "plans (rounds × repeats)", "`gmaponet bench` time_ms, median",
               "Python plan() planning_ms, median", "Python / CLI"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--gmaponet", required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--rounds", type=int, required=True)
    ap.add_argument("--plan-runs", type=int, required=True)
    ap.add_argument("--planners", required=True)
    ap.add_argument("--warm-rounds", type=int, required=True)
    ap.add_argument("--warm-repeat", type=int, required=True)
    ap.add_argument("--equivalence-seeds", type=int, required=True)
    ap.add_argument("--equivalence-episodes", type=int, required=True)
    ap.add_argument("--pic-rounds", type=int, default=0,
                    help="rounds of bench_astar in the two builds found in --raw (0: none were run)")
    ap.add_argument("--raw", default="")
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
    warm = warm_plan_rows(gmaponet, a.gmaponet, a.planners.split(","), a.warm_rounds, a.warm_repeat)
    warm_md = write(a.out, "plan-time-warm", warm, WARM_HEADER, lambda r: [
        r["planner"], f"{r['plans']} ({a.warm_rounds} × {a.warm_repeat})", r["cli_planning_ms"],
        r["python_planning_ms"], f"**{r['ratio']}**"])
    seeds = list(range(1, a.equivalence_seeds + 1))
    same = equivalence_rows(gmaponet, seeds, a.equivalence_episodes)
    same_md = write(a.out, "trainer-equivalence", same, EQUIVALENCE_HEADER, lambda r: [
        r["environment"], r["seeds"], f"{r['episodes']} ({r['steps']})", f"**{r['observations_identical']}** of "
        f"{r['episodes']}", f"**{r['rewards_identical']}** of {r['episodes']}"])
    print(env_md + "\n" + plan_md + "\n" + warm_md + "\n" + same_md)
    pic_md = ""
    if a.pic_rounds:
        pic = pic_rows(a.raw, a.pic_rounds)
        pic_md = write(a.out, "pic-cost", pic, PIC_HEADER, lambda r: [
            f"`{r['benchmark']}`", r["rounds"], r["nopic_cpu_ms"], r["pic_cpu_ms"], f"**{r['ratio']}**",
            f"{r['nopic_range_ms']}; {r['pic_range_ms']}"])
        print(pic_md)
    if any(r["observations_identical"] != r["episodes"] or r["rewards_identical"] != r["episodes"] for r in same):
        raise SystemExit("python_measure: an episode from Python differs from the C++ trainer's (trainer-equivalence)")
    if a.page:
        if not pic_md:
            raise SystemExit("python_measure: the page needs the pic-cost table (--pic-rounds)")
        with open(a.provenance) as f:
            provenance = f.read().strip()
        worst_env = max(r["overhead_median_us"] for r in env)
        def ratio_range(rows):
            lo, hi = min(r["ratio"] for r in rows), max(r["ratio"] for r in rows)
            return f"{lo:.3f}" if lo == hi else f"{lo:.3f}–{hi:.3f}"

        cold = {r["planner"]: r["cli_planning_ms"] for r in plan}
        warm_cli = {r["planner"]: r["cli_planning_ms"] for r in warm}
        astar_cold = f"{cold['astar'] / warm_cli['astar']:.1f}" if "astar" in cold else "n/a"
        page = PAGE.format(provenance=provenance, env_table=env_md.strip(), plan_table=plan_md.strip(),
                           same_table=same_md.strip(), same_episodes=sum(r["episodes"] for r in same),
                           same_steps=sum(r["steps"] for r in same), pic_table=pic_md.strip(),
                           worst_pic=f"{100 * (max(r['ratio'] for r in pic) - 1):+.1f}",
                           pic_verdict=pic_verdict(pic),
                           worst_env=worst_env, warm_range=ratio_range(warm), fresh_range=ratio_range(plan),
                           astar_cold=astar_cold, warm_table=warm_md.strip())
        with open(a.page, "w") as f:
            f.write(page)
        print(f"python_measure: wrote {a.page}", file=sys.stderr)


PAGE = """# Results: the Python module

What calling the library from Python (`gmaponet`, docs/python.md) costs against calling it from
C++: the training environment's step and a plan query against the command line's; that the
environment from Python runs the C++ trainer's episodes exactly; and what building the module
costs the rest (it makes every library position-independent). `NOPIC_BENCH_DIR=build-nopic/bench
scripts/measure/python.sh OUT` regenerates every table (`OUT/env-step.md`, `OUT/plan-time.md`,
`OUT/trainer-equivalence.md`, `OUT/pic-cost.md`) and this page; `--quick` runs a miniature of each
in seconds (CTest's `MeasureScript.python`).

> **Provenance.** {provenance}

## Environment step from Python

Script: `scripts/measure/python.sh` (table `env-step`). Each step is timed alone with the thread's
CPU clock (`CLOCK_THREAD_CPUTIME_ID`; Python's `time.thread_time_ns`) on the same episodes,
replayed from recorded random legal actions, in alternating rounds in one process. **C++ step**:
`GridEnv::step` then `GridEnv::observe` into reused buffers, the trainer's step, looped in C++
(`Env._cpp_step_times`). **Python step**: one `env.step(a)` call from Python, which does the same
and returns fresh NumPy arrays in a dict, the reward, the two flags and the info dict (the
Gymnasium interface). Target: at most 20 µs of overhead (median); the largest measured is
**{worst_env} µs**.

{env_table}

## plan() from Python against the command line

Script: `scripts/measure/python.sh` (tables `plan-time-warm` and `plan-time`). Both sides report
the planner's own `planning_ms` (its steady clock, as `summary.json` and the bench CSV's `time_ms`
record it); both run the same planner on the same scenario, and the script checks that both find
the same length and the command solves every run.

**Warm** (`plan-time-warm`, the target): `gmaponet bench --builtin paper-flight --planners P
--repeat K`, one process planning K times, and K calls of `gmaponet.plan(scenario, planner=P)` in
the measuring process, in alternating rounds. Target: Python at most 5 % slower; measured Python /
CLI **{warm_range}**. `planning_ms` is a wall clock: on this machine under the load above an A\*
query of about 10 ms varies by tens of percent from run to run, so a ratio below 1 is that noise,
not Python planning faster; the learned planner's 50 ms queries agree more closely.

{warm_table}

**Fresh processes** (`plan-time`): `gmaponet plan --builtin paper-flight --planner P --out DIR`
and one `gmaponet.plan(...)` in a fresh `python3`, alternating, each a process that plans once.
Here a plan pays its process's first-call costs (the search's memory touched for the first time,
lazily bound library calls), which differ between the two programs: Python / CLI
**{fresh_range}**, and A\* planning once in a fresh process takes {astar_cold}× its warm time
(the command's medians). "plan() call" is the whole Python call (planning, validation, the result's arrays),
wall clock.

{plan_table}

## The same episodes as the C++ trainer

Script: `scripts/measure/python.sh` (table `trainer-equivalence`). For each environment, seeds
and training episodes 0, 1, ... of each seed: an episode of random legal actions through
`gmaponet.Env` from Python (`reset(seed=s)`, then `reset()` per episode), then the C++ trainer
replaying the same actions on its episode k of `--seed s` (`gmaponet.trainer_replay`, the
trainer's own collector, `Trainer::replay`). Observations compared byte for byte (every array of
every step), rewards exactly (float32, as the trainer records them). {same_episodes} episodes,
{same_steps} steps; the script fails on any difference (the suite checks the same,
`tests/python/test_env.py`).

{same_table}

## What the position-independent build costs

Script: `scripts/measure/python.sh` with `NOPIC_BENCH_DIR` (table `pic-cost`). The module is a
shared object linking the static libraries, so a build with it compiles every library
position-independent (`-fPIC`); a build without it compiles them as the executables are (Debian's
gcc defaults to `-fPIE`). The same commit built both ways (`build/`, the default with the module,
and `build-nopic/`, configured with `-DGMAPONET_BUILD_PYTHON=OFF`), and `bench_astar` of each
(exact A* on the 320 problems of den312d, 2D 8-connected, 20 times per run), run alternately, the
first build of a round alternating. CPU time per iteration as Google Benchmark reports it.
Position-independent against not: **{worst_pic} %** (medians), {pic_verdict}.

{pic_table}
"""

if __name__ == "__main__":
    main()
