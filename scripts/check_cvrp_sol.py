#!/usr/bin/env python3
"""Independent check of a CVRPLIB .sol against its .vrp (EUC_2D, nint distances): every customer once,
capacity kept, cost recomputed. Usage: scripts/check_cvrp_sol.py X.vrp X.sol (EUC_2D instances, e.g. data/vrp/cvrp-x/)"""
import math, sys
vrp, sol = sys.argv[1], sys.argv[2]
coords, demand, cap, sec = {}, {}, None, None
for line in open(vrp):
    t = line.strip()
    if not t or t == 'EOF': continue
    if t.startswith('CAPACITY'): cap = float(t.split(':')[1]); continue
    if t.endswith('SECTION'): sec = t; continue
    if ':' in t: continue
    f = t.split()
    if sec == 'NODE_COORD_SECTION': coords[int(f[0])] = (float(f[1]), float(f[2]))
    elif sec == 'DEMAND_SECTION': demand[int(f[0])] = float(f[1])
n = len(coords)
d = lambda a, b: math.floor(math.hypot(coords[a][0]-coords[b][0], coords[a][1]-coords[b][1]) + 0.5)
seen, total, stated = [], 0, None
for line in open(sol):
    if line.startswith('Route'):
        r = [int(x) + 1 for x in line.split(':')[1].split()]  # customer id = node - 1
        load = sum(demand[c] for c in r)
        assert load <= cap, f'route over capacity {load} > {cap}'
        path = [1] + r + [1]
        total += sum(d(a, b) for a, b in zip(path, path[1:]))
        seen += r
    elif line.startswith('Cost'):
        stated = float(line.split()[1])
assert sorted(seen) == list(range(2, n + 1)), 'not every customer exactly once'
match = stated is not None and abs(total - stated) < 1e-6
print(f'{sol}: ok, {n-1} customers, recomputed cost {total}, stated {stated}', 'MATCH' if match else 'MISMATCH')
sys.exit(0 if match else 1)
