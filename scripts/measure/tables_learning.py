"""The tables of docs/results/training.md, closed-loop.md and study.md."""
import csv
from pathlib import Path

from table_io import InputError, cpu_of, load_module, pct, read_csv, read_json, write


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
