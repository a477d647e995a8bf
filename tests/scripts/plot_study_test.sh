#!/usr/bin/env bash
# scripts/plot.py's table figures from a tiny study that `gmaponet experiment` runs here (Tables 1-3
# on paper-flight-coarse, 2 seeds, NE 4, 8 and 12, 2 evaluation episodes; about 15 CPU seconds): the figures are
# written (matplotlib's Agg backend, no display), and the paper's AR and FRV, on the paper's reward
# scale, sit on an axis of their own while NCE and OASR share ours.
#
#   tests/scripts/plot_study_test.sh GMAPONET SOURCE_DIR
set -euo pipefail
gmaponet=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$gmaponet" experiment --preset table1,table2,table3 --seeds 1-2 --ne 4,8,12 --eval-episodes 2 --out "$tmp/study" \
  >"$tmp/experiment.log" 2>&1 || { echo "FAIL: the tiny study did not run:"; cat "$tmp/experiment.log"; exit 1; }
for table in table1 table2 table3; do
  MPLBACKEND=Agg /usr/bin/python3 "$src/scripts/plot.py" study "$tmp/study" --table "$table" --window 2 \
    --out "$tmp/$table.png" >/dev/null
done
for f in table1 table1-bars table2 table2-bars table3; do
  [[ -s "$tmp/$f.png" ]] || { echo "FAIL: $f.png not written"; exit 1; }
  [[ "$(head -c 4 "$tmp/$f.png" | od -An -tx1 | tr -d ' ')" == "89504e47" ]] || { echo "FAIL: $f.png is not a PNG"; exit 1; }
done

# The axes of the table figures: one twin axis (the paper's) for AR and FRV, whose range holds the
# paper's values while ours holds only our own.
MPLBACKEND=Agg /usr/bin/python3 - "$src/scripts" "$tmp/study/results.csv" <<'PY'
import csv
import sys

sys.path.insert(0, sys.argv[1])
import plot  # noqa: E402

path = sys.argv[2]
rows = list(csv.DictReader(open(path)))
for table, twin_metric in (("table1", "ar"), ("table2", "ar"), ("table3", "frv")):
    mine = [r for r in rows if r["table"] == table]
    fig = plot.study_table_figure(path, mine, table)
    main, twin = fig.axes[1] if table != "table3" else fig.axes[0], fig.axes[2]
    paper = [float(r["paper"]) for r in mine if r["metric"] == twin_metric and r["paper"]]
    ours = [plot.study_cell(path, r, "mean") for r in mine if r["metric"] == twin_metric]
    assert len(fig.axes) == 3, f"{table}: {len(fig.axes)} axes, want two panels and the paper's axis"
    lo, hi = twin.get_ylim()
    assert lo <= min(paper) and max(paper) <= hi, f"{table}: the paper's axis {lo, hi} misses {paper}"
    lo, hi = main.get_ylim()
    assert lo <= min(ours) and max(ours) <= hi, f"{table}: our axis {lo, hi} misses {ours}"
    assert hi - lo < 0.5 * (max(paper) - min(paper)), f"{table}: our axis {lo, hi} spans the paper's scale"
    marks = [line for line in twin.get_lines() if line.get_label() == "the paper"]
    assert marks and len(marks[0].get_xdata()) == len(paper), f"{table}: the paper's marks are not on its axis"
print("table figures: the paper's AR and FRV on their own axis")
PY
echo "plot.py: the table figures of a tiny study drawn"
