// PathFinding.js (npm `pathfinding`) A* and jump point search on Moving AI problems, Moving AI's
// octile setting (8-connected, no corner cutting: DiagonalMovement.OnlyWhenNoObstacles).
//
//   node bench/peers/pathfinding_run.js NODE_MODULES INNER SCEN...
//
// One CSV line per planner and problem on stdout: tool,map,line,length,cpu_us. cpu_us is the process
// CPU time (user + system, process.cpuUsage) of INNER searches of the problem in a row, divided by
// INNER; each search gets its own copy of the grid (PathFinding.js marks its nodes), made before
// the clock starts, after one untimed pass over every problem. The map is read beside the scenario
// file.
"use strict";
const fs = require("fs");
const path = require("path");

function fail(msg) {
  process.stderr.write(`pathfinding_run.js: ${msg}\n`);
  process.exit(2);
}

const [modules, innerText, ...scens] = process.argv.slice(2);
const inner = Number(innerText);
if (!modules || !Number.isInteger(inner) || inner < 1 || scens.length === 0) {
  fail("usage: pathfinding_run.js NODE_MODULES INNER SCEN...");
}
const PF = require(path.resolve(modules, "pathfinding"));

function readMap(file) {
  const lines = fs.readFileSync(file, "utf8").split(/\r?\n/);
  const height = Number((lines.find((l) => l.startsWith("height")) || "").split(/\s+/)[1]);
  const width = Number((lines.find((l) => l.startsWith("width")) || "").split(/\s+/)[1]);
  const at = lines.indexOf("map");
  if (!(height > 0) || !(width > 0) || at < 0) fail(`${file}: not a Moving AI map`);
  const matrix = [];
  for (let y = 0; y < height; ++y) {
    const row = lines[at + 1 + y];
    if (row === undefined || row.length < width) fail(`${file}: row ${y} is short`);
    matrix.push(Array.from(row.slice(0, width), (c) => (".GS".includes(c) ? 0 : 1)));
  }
  return { width, height, matrix };
}

function pathLength(p) {
  let len = 0;
  for (let i = 1; i < p.length; ++i) len += Math.hypot(p[i][0] - p[i - 1][0], p[i][1] - p[i - 1][1]);
  return len;
}

const options = { diagonalMovement: PF.DiagonalMovement.OnlyWhenNoObstacles, heuristic: PF.Heuristic.octile };
const finders = [
  ["pathfinding_astar", new PF.AStarFinder(options)],
  ["pathfinding_jps", new PF.JumpPointFinder(options)],
];
// Every problem of every scenario file: [tool, finder, map name, grid, line number, sx, sy, gx, gy].
const jobs = [];
for (const scen of scens) {
  const lines = fs.readFileSync(scen, "utf8").split(/\r?\n/);
  let mapName = null;
  let grid = null;
  lines.forEach((text, i) => {
    const f = text.trim().split(/\s+/);
    if (f.length < 9 || f[0] === "version") return;
    if (mapName === null) {
      mapName = path.basename(f[1]);
      const m = readMap(path.join(path.dirname(scen), mapName));
      grid = new PF.Grid(m.width, m.height, m.matrix);
    }
    const [sx, sy, gx, gy] = f.slice(4, 8).map(Number);
    for (const [tool, finder] of finders) jobs.push([tool, finder, mapName, grid, i + 1, sx, sy, gx, gy]);
  });
}
// One untimed pass first, so that the timed one runs compiled code.
for (const [, finder, , grid, , sx, sy, gx, gy] of jobs) finder.findPath(sx, sy, gx, gy, grid.clone());
const out = [];
for (const [tool, finder, mapName, grid, line, sx, sy, gx, gy] of jobs) {
  const copies = Array.from({ length: inner }, () => grid.clone());
  let p = [];
  const t0 = process.cpuUsage();
  for (let k = 0; k < inner; ++k) p = finder.findPath(sx, sy, gx, gy, copies[k]);
  const t = process.cpuUsage(t0);
  const len = p.length ? pathLength(p) : -1;
  out.push(`${tool},${mapName},${line},${len.toFixed(9)},${((t.user + t.system) / inner).toFixed(3)}`);
}
process.stdout.write("tool,map,line,length,cpu_us\n" + out.join("\n") + "\n");
