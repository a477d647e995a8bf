"""The tables of docs/results/trajectory.md."""
from table_io import InputError, bench_ms, benchmarks, find_bench, ms_text, read_json, sig, write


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
