"""The tables of docs/results/continuous-flight.md: closed-loop flights judged in continuous time beside
the grid's judgement (sim/continuous_judge.hpp)."""
import statistics
from pathlib import Path

from table_io import InputError, read_csv, sig, write


def _f(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else float("nan")


def _runs(runs):
    """LABEL=DIR inputs: (label, DIR) pairs, each DIR a `gmaponet fly --out` folder."""
    out = []
    for p in runs:
        label, _, path = p.rpartition("=")
        if not Path(path).is_dir():
            raise InputError(f"{path}: not a folder of gmaponet fly outputs")
        out.append((label, Path(path)))
    if not out:
        raise InputError("no runs given")
    return out


def continuous_judgement(out, *runs):
    """One row per configuration and family: the grid's collision rates beside the continuous
    judgement's, the flights where they differ, the smallest box gap and eq 32 on the flown
    trajectory (summary.csv of each run)."""
    rows, extra = [], []
    for label, folder in _runs(runs):
        found = [r for r in read_csv(folder / "summary.csv") if r.get("family")]
        if not found:
            raise InputError(f"{folder / 'summary.csv'}: no family rows")
        for r in found:
            mover = _f(r, "cooperative_collision_rate") + _f(r, "silent_collision_rate")
            rows.append([
                r["family"], f"`{r['planner']}` ({label})" if label else f"`{r['planner']}`", r["episodes"],
                f"{sig(_f(r, 'collision_rate'), 2)} [{sig(_f(r, 'collision_lo'), 2)}, {sig(_f(r, 'collision_hi'), 2)}]",
                sig(mover, 2),
                f"{sig(_f(r, 'continuous_collision_rate'), 2)} [{sig(_f(r, 'continuous_collision_lo'), 2)}, "
                f"{sig(_f(r, 'continuous_collision_hi'), 2)}]",
                f"{sig(_f(r, 'success_rate'), 2)} → {sig(_f(r, 'continuous_success_rate'), 2)}",
                r["grid_only"], r["continuous_only"], r["continuous_earlier"],
                f"{sig(_f(r, 'min_separation_m'), 2)} / {sig(_f(r, 'median_min_separation_m'), 3)}",
                sig(_f(r, "mean_flown_F"), 4),
            ])
            extra.append([r["collision_rate"], mover, r["continuous_collision_rate"], r["success_rate"],
                          r["continuous_success_rate"], r["min_separation_m"],
                          r["median_min_separation_m"], r["mean_flown_F"]])
    write(out, "continuous-judgement",
          ["family", "configuration", "episodes", "grid collisions [95 % CI]", "with movers",
           "continuous collisions [95 % CI]", "success: grid → continuous", "grid only", "continuous only", "continuous earlier",
           "smallest / median gap (m)", "F (eq 32), arrivals"],
          rows,
          ["collision_rate", "mover_collision_rate", "continuous_collision_rate", "success_rate",
           "continuous_success_rate", "min_separation_m",
           "median_min_separation_m", "mean_flown_F"], extra)


KINDS = [("both, same step", None), ("grid only", "grid_only"), ("continuous only", "continuous_only"),
         ("continuous earlier", "continuous_earlier")]


def continuous_contacts(out, *runs):
    """Per configuration, the flights by how the two judgements relate (both found a mover collision
    in the same step, or one of the three differences), with the causes and what moved in the step
    of the first contact (flights.csv of each run; episodes with a hindsight optimum)."""
    rows, extra = [], []
    for label, folder in _runs(runs):
        flights = [r for r in read_csv(folder / "flights.csv") if r["feasible"] == "1"]
        if not flights:
            raise InputError(f"{folder / 'flights.csv'}: no flight rows")
        configs = list(dict.fromkeys(r["planner"] for r in flights))
        for config in configs:
            mine = [r for r in flights if r["planner"] == config]
            for name, kind in KINDS:
                if kind is None:
                    group = [r for r in mine if r["collided_with"] in ("mover", "noncooperative_mover")
                             and r["judgement_difference"] == "none"]
                else:
                    group = [r for r in mine if r["judgement_difference"] == kind]
                causes = {}
                for r in group:
                    causes[r["difference_cause"] or "—"] = causes.get(r["difference_cause"] or "—", 0) + 1
                contact = [r for r in group if r["continuous_collision"] == "1"]
                uav = [_f(r, "continuous_contact_uav_move_cells") for r in contact]
                moved = [_f(r, "continuous_contact_mover_move_cells") for r in contact]
                silent = sum(1 for r in contact if r["continuous_contact_cooperative"] == "0")
                hover = sum(1 for u in uav if u < 0.5)
                straight = sum(1 for u in uav if 0.5 <= u < 1.2)
                diagonal = len(uav) - hover - straight
                rows.append([
                    f"`{config}` ({label})" if label else f"`{config}`", name, len(group),
                    ", ".join(f"{c} {n}" for c, n in sorted(causes.items())) if group and kind else "—",
                    f"{silent} of {len(contact)}" if contact else "—",
                    f"{hover} / {straight} / {diagonal}" if contact else "—",
                    sig(statistics.median(moved), 2) if moved else "—",
                    sig(statistics.median(_f(r, "min_separation_cells") for r in group), 2) if group else "—",
                ])
                extra.append([kind or "both", len(group), silent, hover, straight, diagonal])
    write(out, "continuous-contacts",
          ["configuration", "judgements", "flights", "cause", "contact with a silent mover",
           "UAV in the contact step: hover / straight / diagonal", "mover's move in the contact step (cells, median)",
           "grid's closest approach (cells, median)"],
          rows, ["kind", "flights", "silent", "hover", "straight", "diagonal"], extra)
