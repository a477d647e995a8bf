#!/usr/bin/env python3
"""Route a CVRPLIB instance with the hybrid genetic search and compare with its best known solution.

    python3 examples/python/route_cvrplib.py [data/vrp/cvrp/A-n32-k5.vrp] [--time-limit-s 2] [--seed 1]

The .sol file of the same name beside the instance, when there is one, gives the gap.
"""

import argparse
from pathlib import Path

import gmaponet


def main():
    here = Path(__file__).resolve().parents[2]
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("instance", nargs="?", default=str(here / "data" / "vrp" / "cvrp" / "A-n32-k5.vrp"))
    p.add_argument("--time-limit-s", type=float, default=2.0)
    p.add_argument("--iterations", type=int, default=0, help="stop after this many iterations (0: none)")
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()

    sol = Path(a.instance).with_suffix(".sol")
    r = gmaponet.route(a.instance, time_limit_s=a.time_limit_s, iterations=a.iterations, seed=a.seed,
                       sol=sol if sol.exists() else None)
    s = r.summary
    print(f"{s['instance']}: {s['customers']} customers, cost {r.cost:g} with {len(r.routes)} routes")
    if s.get("best_known") is not None:
        print(f"  best known {s['best_known']:g}, gap {s['gap_pct']:.2f} %")
    for i, route in enumerate(r.routes, 1):
        print(f"  route {i}: depot -> {' -> '.join(map(str, route))} -> depot")
    if not s.get("feasible", True):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
