"""The tables of docs/results/scale-out.md and docs/results/robustness.md."""
from table_io import InputError, read_csv, write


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
