#!/usr/bin/env python3
"""Magnitude, equivalence and power of the paper's single-comparison claims, from a claims summary.

    scripts/study_power.py CLAIMS.md [CLAIMS.md ...] > power.md

Reads the claims summary tables (`| claim | verdict | ours: effect [95 % CI] | the paper | ...`) of
`gmaponet experiment`'s claims.md, or of a page that quotes them under headings "Claims, observation
`MODE`" (docs/results/study.md), and for every claim of one comparison with a paper value
("+2.3 % [-3.9 %, +8.5 %], 10 seeds" beside "-80.0 %") recovers the spread of the per-seed relative
differences from the interval (a Student-t interval: sd = half-width · √n / t(0.975, n − 1)) and
prints what claims.md computes from the runs themselves (study/study_stats.hpp): the magnitude
verdict (consistent / smaller / larger along the claimed direction), two one-sided tests at the
metric's margin (10 %, OASR 5 %), the minimum detectable effect of the two-sided 5 % paired t test
at 80 % power (exact noncentral t, by numerical integration over the chi-square law of the variance)
and the seeds (20-30) at which it is at most half the claimed effect; "settled (…)" where the claim
is decided already (its verdict resolved, the claimed size excluded, or equivalence shown). The inputs are rounded to
0.1 %, so the recovered numbers are good to about that. Only the Python standard library.
"""
import math
import re
import sys

MARGIN = {"nce": 0.10, "ar": 0.10, "frv": 0.10, "oasr": 0.05, "success": 0.10}
MIN_SEEDS, MAX_SEEDS, ALPHA, POWER = 20, 30, 0.05, 0.8
EFFECT = re.compile(r"([+-]?[0-9.]+) % \[([+-]?[0-9.]+) %, ([+-]?[0-9.]+) %\], ([0-9]+) seeds")
PAPER = re.compile(r"^([+-]?[0-9.]+) %$")


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(2)


def metric_of(claim):
    for m in ("nce", "ar", "frv", "oasr", "success"):
        if claim.startswith(m + "-") or f"-{m}" in claim:
            return m
    return None


def phi(x):
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def tail_beyond(c, dof, lam, points=1200):
    """P(|T'| > c) for T' = (Z + lam) / sqrt(V / dof), V ~ chi-square(dof): Simpson's rule over V."""
    top = dof + 12.0 * math.sqrt(2.0 * dof) + 40.0
    h = top / points
    total = 0.0
    for i in range(1, points):
        v = i * h
        density = math.exp((dof / 2 - 1) * math.log(v) - v / 2 - (dof / 2) * math.log(2) - math.lgamma(dof / 2))
        r = c * math.sqrt(v / dof)
        total += (4 if i % 2 else 2) * density * ((1.0 - phi(r - lam)) + phi(-r - lam))
    return total * h / 3.0


def t_cdf(x, dof):
    upper = tail_beyond(abs(x), dof, 0.0) / 2.0
    return 1.0 - upper if x >= 0 else upper


def t_quantile(p, dof):
    lo, hi = -60.0, 60.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_cdf(mid, dof) < p else (lo, mid)
    return 0.5 * (lo + hi)


def mde(sd, n):
    """Smallest |effect| the two-sided paired t test detects with POWER at level ALPHA."""
    if sd == 0:
        return 0.0
    c = t_quantile(1 - ALPHA / 2, n - 1)
    lo, hi = 0.0, 20.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if tail_beyond(c, n - 1, mid) < POWER else (lo, mid)
    return 0.5 * (lo + hi) * sd / math.sqrt(n)


def magnitude(low, high, claimed):
    sign = 1.0 if claimed > 0 else -1.0
    lo, hi = (low, high) if sign > 0 else (-high, -low)
    if hi < abs(claimed):
        return "smaller"
    if lo > abs(claimed):
        return "larger"
    return "consistent"


def pct(v):
    return f"{100 * v:+.1f} %"


def rows_of(path):
    """(mode, claim, verdict, estimate, low, high, n, paper) of every single-comparison claim row."""
    try:
        lines = open(path).read().splitlines()
    except OSError:
        fail(f"{path}: file not found")
    mode = None
    out = []
    for line in lines:
        m = re.search(r"Claims, observation `([a-z]+)`", line) or re.search(r"claims: observation `([a-z]+)`", line)
        if m:
            mode = m.group(1)
        if not line.startswith("| ") or line.startswith("| claim "):
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) < 4:
            continue
        e, p = EFFECT.search(cells[2]), PAPER.match(cells[3])
        if not e or not p:
            continue
        est, low, high = (float(e.group(k)) / 100 for k in (1, 2, 3))
        out.append((mode or "?", cells[0], cells[1], est, low, high, int(e.group(4)), float(p.group(1)) / 100))
    return out


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    rows = [r for path in argv[1:] for r in rows_of(path)]
    if not rows:
        fail(f"{argv[1]}: no claims summary row of one comparison with a paper value")
    print("| observation | claim | verdict | ours: effect [95 % CI] | the paper | size | equivalence (TOST, 90 % CI) "
          "| MDE (80 %) | seeds for MDE ≤ ½ paper |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mode, claim, verdict, est, low, high, n, paper in rows:
        metric = metric_of(claim)
        if metric is None:
            fail(f"{claim}: no metric in the claim's name")
        half = 0.5 * (high - low)
        t975 = t_quantile(0.975, n - 1)
        sd = half * math.sqrt(n) / t975
        se = sd / math.sqrt(n)
        margin = MARGIN[metric]
        t95 = t_quantile(1 - ALPHA, n - 1)
        ci90 = (est - t95 * se, est + t95 * se)
        p = max(1 - t_cdf((est + margin) / se, n - 1), t_cdf((est - margin) / se, n - 1)) if se > 0 else 0.0
        equiv = f"{'equivalent' if p < ALPHA else 'not shown'} (±{100 * margin:.0f} %, p = {p:.3f}; " \
                f"[{pct(ci90[0])}, {pct(ci90[1])}])"
        size = magnitude(low, high, paper)
        needed = next((k for k in range(MIN_SEEDS, MAX_SEEDS + 1) if mde(sd, k) <= abs(paper) / 2), None)
        seeds = str(needed) if needed else f"> {MAX_SEEDS}"
        if verdict != "inconclusive" or size != "consistent" or (p < ALPHA and abs(paper) > margin):
            seeds = f"settled ({seeds})"  # resolved, claimed size excluded, or equivalent within a smaller margin
        print(f"| {mode} | {claim} | {verdict} | {pct(est)} [{pct(low)}, {pct(high)}], {n} seeds | {pct(paper)} | "
              f"{size} | {equiv} | ±{100 * mde(sd, n):.1f} % | {seeds} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
