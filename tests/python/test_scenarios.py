"""Scenarios: the loaders read what the command reads (the planner sees the same world), the grid
is the C++ occupancy without a copy per access, and bad input raises InputError naming the field
with the command's message."""

import json

import numpy as np
import pytest

import gmaponet
from conftest import DATA_DIR


def test_builtin_names_and_shapes():
    assert set(gmaponet.builtin_names()) >= {"paper-2d", "paper-3d", "paper-flight", "paper-flight-coarse"}
    s = gmaponet.builtin("paper-2d")
    assert s.name == "paper-2d" and s.shape == (7, 7, 1) and s.is_2d
    assert s.cell_size_m == 100.0
    s3 = gmaponet.builtin("paper-3d")
    assert s3.shape == (6, 6, 4) and not s3.is_2d and s3.movers > 0


def test_grid_is_indexed_x_y_z_read_only_and_shared():
    s = gmaponet.builtin("paper-flight")
    g = s.grid
    assert g.shape == s.shape and g.dtype == np.uint8
    assert not g.flags.writeable
    assert g[s.start] == 0 and g[s.goal] == 0
    assert 0 < int(g.sum()) < g.size
    # The same buffer on every access (no copy), kept alive by the array.
    assert g.__array_interface__["data"][0] == s.grid.__array_interface__["data"][0]
    del s
    assert int(g.sum()) > 0


def test_grid_agrees_with_the_planned_path():
    # A* through the module: every cell of its path is free in the grid, start and goal included.
    s = gmaponet.builtin("paper-3d")
    r = gmaponet.plan(s, planner="astar")
    assert r.status == "success"
    cells = r.path_cells
    assert cells.shape[1] == 3 and len(cells) >= 2
    assert tuple(cells[0]) == s.start and tuple(cells[-1]) == s.goal
    assert all(s.grid[tuple(c)] == 0 for c in cells)


def test_procedural_is_the_commands_map(cli):
    s = gmaponet.procedural((16, 16, 4), density=0.2, moving=3, seed=7)
    assert s.shape == (16, 16, 4) and s.movers == 3
    assert gmaponet.procedural("16x16x4", 0.2, 3, 7).grid.tobytes() == s.grid.tobytes()
    assert gmaponet.procedural((16, 16, 4), 0.2, 3, 8).grid.tobytes() != s.grid.tobytes()
    run = cli("plan", "--procedural", "16x16x4", "--density", "0.2", "--moving", "3", "--map-seed", "7")
    summary = run.json()
    assert tuple(summary["start"]) == s.start and tuple(summary["goal"]) == s.goal
    assert summary["length_m"] == gmaponet.plan(s).length_m


def test_load_map_moving_ai(cli):
    maps = sorted((DATA_DIR / "movingai" / "2d").rglob("*.map"))
    assert maps, "no Moving AI map in the data folder"
    path = maps[0]
    lines = path.read_text().splitlines()
    rows = lines[lines.index("map") + 1:]
    free = [(x, y) for y, row in enumerate(rows) for x, ch in enumerate(row) if ch in ".G"]
    start, goal = free[0], free[len(free) // 2]
    s = gmaponet.load_map(str(path), start, goal)
    assert s.start == (start[0], start[1], 0) and s.grid[s.start] == 0
    run = cli("plan", "--map", path, "--start", f"{start[0]},{start[1]}", "--goal", f"{goal[0]},{goal[1]}")
    assert run.json()["length_m"] == gmaponet.plan(s).length_m


def test_load_scenario_json_matches_the_command(tmp_path, cli):
    doc = {
        "name": "py-json",
        "version": 1,
        "world": {"size": [8, 8], "cell_size_m": 100.0, "obstacle_boxes": [{"min": [3, 0], "max": [3, 5]}]},
        "start": [0, 0],
        "goal": [7, 0],
    }
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    s = gmaponet.load_scenario(str(path))
    assert s.name == "py-json" and s.shape == (8, 8, 1) and s.grid[3, 2, 0] == 1
    run = cli("plan", "--scenario", path)
    assert run.code == 0, run.err
    assert run.json()["length_m"] == gmaponet.plan(s).length_m


@pytest.mark.parametrize("call, args, field", [
    (lambda: gmaponet.builtin("paper-9d"), ["plan", "--builtin", "paper-9d"], "--builtin"),
    (lambda: gmaponet.procedural((0, 16)), ["plan", "--procedural", "0x16"], "--procedural"),
    (lambda: gmaponet.procedural((16, 16), density=0.9), ["plan", "--procedural", "16x16", "--density", "0.9"],
     "--procedural"),
])
def test_bad_input_raises_value_error_with_the_commands_message(cli, call, args, field):
    with pytest.raises(ValueError) as info:
        call()
    assert isinstance(info.value, gmaponet.InputError)
    assert info.value.field == field and info.value.source == "command line"
    run = cli(*args)
    assert run.code == 2
    assert str(info.value) == run.error


def test_bad_scenario_file_names_the_file_and_field(tmp_path, cli):
    path = tmp_path / "bad.json"
    path.write_text('{"version": 1, "name": "x", "world": {"size": [8, -1]}, "start": [0, 0], "goal": [1, 0]}')
    with pytest.raises(gmaponet.InputError) as info:
        gmaponet.load_scenario(str(path))
    assert info.value.source == str(path) and info.value.field
    run = cli("plan", "--scenario", path)
    assert run.code == 2 and str(info.value) == run.error
