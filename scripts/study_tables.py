#!/usr/bin/env python3
"""The study's tables with both observation modes side by side, beside the paper's numbers.

    scripts/study_tables.py exp/paper exp/full > tables.md

Reads results.csv of each study folder (written by `gmaponet experiment`, study/study_report.hpp)
and prints one markdown table per table/figure of the paper: for every algorithm and NE, each metric
as ours in each folder's observation mode (mean [95 % interval over seeds, the method results.csv's
`interval` column names: Student t; for OASR and success the episodes' pooled rate with a Wilson
interval at the seeds' design effect]; NCE with censored runs as a lower bound "≥ x (k/n NE)"; PPTC as
completed runs / runs) and then the paper's value. The folders'
claims.md summary tables follow. Only the Python standard library.
"""
import csv
import math
import sys
from pathlib import Path

METRICS = {"nce": "NCE", "ar": "AR", "pptc": "PPTC", "frv": "FRV", "oasr": "OASR", "success": "success"}
TITLES = {
    "table1": "Table 1: ablation (paper-flight-coarse)",
    "table2": "Table 2: RL algorithms (paper-flight-coarse)",
    "table3": "Table 3: FRV and OASR after 500 episodes, APF scored under the same reward",
    "fig9": "Figure 9: attention variants on paper-2d, NE 500",
    "fig10": "Figure 10: attention variants on paper-3d, NE 500",
}


def number(text, digits):
    return f"{float(text):.{digits}f}"


def cell(row):
    metric, mean, runs = row["metric"], row["mean"], int(row["runs"])
    if metric == "pptc":
        return f"{round(float(mean) * runs)}/{runs}"
    digits = 0 if metric == "nce" else 3 if metric in ("oasr", "success") else 2
    if mean.startswith(">="):
        return f"≥ {number(mean[2:], digits)} ({row['not_converged']}/{runs} NE)"
    text = number(mean, digits)
    if row["ci_low"] and row["ci_high"] and not math.isnan(float(row["ci_low"])):
        text += f" [{number(row['ci_low'], digits)}, {number(row['ci_high'], digits)}]"
    return text


def paper_cell(row):
    value = row["paper"] if row else ""
    if value == "":
        return "—"
    if row["metric"] == "pptc":
        return "✓" if float(value) >= 0.5 else "×"
    return value


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(2)


def load(folder):
    path = Path(folder) / "results.csv"
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError:
        fail(f"{path}: file not found")
    if not rows:
        fail(f"{path}: no rows")
    for column in ("table", "observation", "algorithm", "ne", "metric", "mean", "ci_low", "ci_high", "runs",
                   "not_converged", "paper"):
        if column not in rows[0]:
            fail(f"{path}: missing column '{column}'")
    return rows[0]["observation"], rows


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    studies = [load(folder) for folder in argv[1:]]
    tables = []
    for _, rows in studies:
        for r in rows:
            if r["table"] not in tables:
                tables.append(r["table"])
    for table in tables:
        keys, metrics = [], []
        for _, rows in studies:
            for r in rows:
                if r["table"] != table:
                    continue
                if (r["algorithm"], r["ne"]) not in keys:
                    keys.append((r["algorithm"], r["ne"]))
                if r["metric"] not in metrics:
                    metrics.append(r["metric"])
        index = [{(r["algorithm"], r["ne"], r["metric"]): r for r in rows if r["table"] == table} for _, rows in studies]
        print(f"\n**{TITLES.get(table, table)}**\n")
        # The paper's column only where it prints a value (it gives none for Figures 9-10).
        with_paper = {m: any(r["metric"] == m and r["paper"] != "" for ix in index for r in ix.values()) for m in metrics}
        head = ["algorithm", "NE"]
        for m in metrics:
            head += [f"{METRICS.get(m, m)} {mode}-obs" for mode, _ in studies]
            head += [f"{METRICS.get(m, m)} (paper)"] if with_paper[m] else []
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for algo, ne in keys:
            line = [algo, ne if ne != "0" else "—"]
            for m in metrics:
                found = [ix.get((algo, ne, m)) for ix in index]
                line += [cell(r) if r else "—" for r in found]
                if with_paper[m]:
                    line.append(paper_cell(next((r for r in found if r), None)))
            print("| " + " | ".join(line) + " |")
    for folder, (mode, _) in zip(argv[1:], studies):
        path = Path(folder) / "claims.md"
        if not path.is_file():
            fail(f"{path}: file not found")
        claims = path.read_text().splitlines()
        # The summary table: the first run of table lines (the per-claim sections below are lists).
        start = next((i for i, l in enumerate(claims) if l.startswith("|")), len(claims))
        end = next((i for i in range(start, len(claims)) if not claims[i].startswith("|")), len(claims))
        table = claims[start:end]
        print(f"\n**Claims, observation `{mode}`** ({folder}/claims.md)\n")
        print("\n".join(table))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
