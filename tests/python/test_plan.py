"""plan(): the same query as `gmaponet plan` gives the same result (summary.json, path.csv, the
flight files), its arrays in the documented units, and the command's errors."""

import csv
import io

import numpy as np
import pytest

import gmaponet
from conftest import without

# Wall-clock fields: they differ between any two runs.
TIMING = ("planning_ms", "decision_ms", "solve_ms", "setup_ms", "files")


@pytest.mark.parametrize("builtin, planner", [
    ("paper-2d", "astar"),
    ("paper-3d", "astar"),
    ("paper-flight", "astar"),
    ("paper-3d", "gmaponet"),
])
def test_plan_returns_the_commands_summary_and_path(cli, builtin, planner):
    result = gmaponet.plan(gmaponet.builtin(builtin), planner=planner)
    run = cli("plan", "--builtin", builtin, "--planner", planner)
    assert run.code == 0, run.err
    assert without(result.summary, *TIMING) == without(run.json(), *TIMING)
    assert result.status == "success" and result.ok and result.planner == planner
    # path.csv of the command: the waypoints in metres.
    rows = list(csv.DictReader(io.StringIO((run.folder / "path.csv").read_text())))
    assert result.path.shape == (len(rows), 3) and result.path.dtype == np.float64
    keys = [k for k in rows[0] if k.strip() in ("x_m", "y_m", "z_m")]
    assert len(keys) == 3, rows[0].keys()
    # path.csv prints 6 significant digits.
    np.testing.assert_allclose(result.path, [[float(r[k]) for k in keys] for r in rows], rtol=1e-5, atol=1e-3)
    assert result.length_m == pytest.approx(float(np.linalg.norm(np.diff(result.path, axis=0), axis=1).sum()))
    # Grid cells (indices): every waypoint (metres) is the centre of one of them, start and goal at the ends.
    s = gmaponet.builtin(builtin)
    if planner == "astar":
        centres = (result.path_cells + 0.5) * s.cell_size_m
        assert tuple(result.path_cells[0]) == s.start and tuple(result.path_cells[-1]) == s.goal
        gaps = np.linalg.norm(result.path[:, None, :] - centres[None, :, :], axis=2).min(axis=1)
        assert gaps.max() < 1e-9


def test_plan_with_smoothing_and_exports_matches_the_command(cli):
    s = gmaponet.builtin("paper-flight")
    result = gmaponet.plan(s, planner="astar", smooth="ipopt", export="csv,json")
    run = cli("plan", "--builtin", "paper-flight", "--planner", "astar", "--smooth", "ipopt", "--export", "csv,json")
    assert run.code == 0, run.err
    assert without(result.summary, *TIMING) == without(run.json(), *TIMING)
    assert result.flight_source == "smoothed" and result.ok
    n = len(result.trajectory_positions_m)
    assert result.trajectory_positions_m.shape == (n, 3)
    assert result.trajectory_speeds_mps.shape == (n - 1,) and result.trajectory_times_s.shape == (n,)
    assert result.summary["trajectory"]["waypoints"] == n
    assert result.trajectory_times_s[-1] - result.trajectory_times_s[0] == pytest.approx(
        result.summary["trajectory"]["flight_time_s"])
    assert result.trajectory_validation["ok"]
    assert sorted(result.files) == sorted(f for f in run.json()["files"] if f.startswith("trajectory"))
    for name, content in result.files.items():
        assert content == (run.folder / name).read_bytes(), name


def test_no_path_is_a_status_not_an_error(tmp_path):
    s = gmaponet.procedural((8, 8), density=0.0, seed=3)
    r = gmaponet.plan(s, planner="astar", time_budget_ms=1000)
    assert r.status == "success"
    blocked = tmp_path / "walled.json"
    blocked.write_text('{"version": 1, "name": "walled", "world": {"size": [5, 5], "cell_size_m": 100.0, '
                       '"obstacle_boxes": [{"min": [2, 0], "max": [2, 4]}]}, "start": [0, 0], "goal": [4, 4]}')
    r = gmaponet.plan(gmaponet.load_scenario(str(blocked)))
    assert r.status != "success" and r.leg_status == "plan_failed" and not r.ok
    assert r.path.shape == (0, 3) and r.validation is None


@pytest.mark.parametrize("kwargs, args, field", [
    ({"planner": "dijkstra9"}, ["--planner", "dijkstra9"], "--planner"),
    ({"smooth": "simplex"}, ["--smooth", "simplex"], "--smooth"),
    ({"connectivity": 8}, ["--connectivity", "8"], "--connectivity"),
    ({"connectivity": 7}, ["--connectivity", "7"], "--connectivity"),
    ({"time_budget_ms": 0}, ["--time-budget-ms", "0"], "--time-budget-ms"),
    ({"export": "csv,pdf"}, ["--export", "csv,pdf"], "--export"),
    ({"planner": "gmaponet", "policy": "no-such-folder"}, ["--planner", "gmaponet", "--policy", "no-such-folder"],
     None),
])
def test_bad_options_raise_the_commands_error(cli, kwargs, args, field):
    with pytest.raises(gmaponet.InputError) as info:
        gmaponet.plan(gmaponet.builtin("paper-3d"), **kwargs)
    if field is not None:
        assert info.value.field == field
    run = cli("plan", "--builtin", "paper-3d", *args)
    assert run.code == 2
    assert str(info.value) == run.error
