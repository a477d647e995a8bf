#!/usr/bin/python3
"""networkx A* on Moving AI problems, Moving AI's octile setting (8-connected, no corner cutting).

    bench/peers/networkx_run.py INNER SCEN...

One CSV line per problem on stdout: tool,map,line,length,cpu_us. cpu_us is the process CPU time
(time.process_time_ns) of INNER calls of networkx.astar_path_length with the octile heuristic, divided
by INNER; the graph (one node per free cell, straight edges of weight 1, diagonal edges of weight √2
where both cells beside the diagonal are free) is built once per map, before the clock starts.
"""
import math
import os
import sys
import time

import networkx as nx

FREE = set(".GS")


def read_map(path):
    with open(path) as f:
        lines = f.read().splitlines()
    head = {l.split()[0]: l.split()[1] for l in lines[:4] if len(l.split()) == 2}
    width, height = int(head["width"]), int(head["height"])
    at = lines.index("map")
    rows = [lines[at + 1 + y][:width] for y in range(height)]
    return width, height, rows


def build_graph(width, height, rows):
    def free(x, y):
        return 0 <= x < width and 0 <= y < height and rows[y][x] in FREE

    g = nx.Graph()
    for y in range(height):
        for x in range(width):
            if not free(x, y):
                continue
            g.add_node((x, y))
            for dx, dy in ((1, 0), (0, 1), (1, 1), (-1, 1)):
                if not free(x + dx, y + dy):
                    continue
                if dx and dy and not (free(x + dx, y) and free(x, y + dy)):
                    continue
                g.add_edge((x, y), (x + dx, y + dy), weight=math.sqrt(2.0) if dx and dy else 1.0)
    return g


def octile(a, b):
    dx, dy = abs(a[0] - b[0]), abs(a[1] - b[1])
    return math.sqrt(2.0) * min(dx, dy) + abs(dx - dy)


def main(argv):
    if len(argv) < 3 or not argv[1].isdigit() or int(argv[1]) < 1:
        print("usage: networkx_run.py INNER SCEN...", file=sys.stderr)
        return 2
    inner = int(argv[1])
    out = ["tool,map,line,length,cpu_us"]
    for scen in argv[2:]:
        graph, map_name = None, None
        with open(scen) as f:
            lines = f.read().splitlines()
        for i, text in enumerate(lines):
            fields = text.split()
            if len(fields) < 9 or fields[0] == "version":
                continue
            if graph is None:
                map_name = os.path.basename(fields[1])
                graph = build_graph(*read_map(os.path.join(os.path.dirname(scen), map_name)))
            s, t = (int(fields[4]), int(fields[5])), (int(fields[6]), int(fields[7]))
            t0 = time.process_time_ns()
            for _ in range(inner):
                length = nx.astar_path_length(graph, s, t, heuristic=octile, weight="weight")
            us = (time.process_time_ns() - t0) / 1e3 / inner
            out.append(f"networkx_astar,{map_name},{i + 1},{length:.9f},{us:.3f}")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
