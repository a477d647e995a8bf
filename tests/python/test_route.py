"""route(): the same run as `gmaponet route` (iteration-limited, so deterministic) gives the same
routes, cost, solution file and summary entry; bad input raises the command's error."""

import pytest

import gmaponet
from conftest import DATA_DIR, without

CPU = ("cpu_s", "best_cpu_s", "cpu_seconds", "best_cpu_seconds")


@pytest.mark.parametrize("name", ["E-n13-k4", "A-n32-k5"])
def test_route_matches_the_command(cli, name):
    vrp = DATA_DIR / "vrp" / "cvrp" / f"{name}.vrp"
    sol = DATA_DIR / "vrp" / "cvrp" / f"{name}.sol"
    r = gmaponet.route(vrp, seed=3, iterations=300, no_improvement=300, sol=sol)
    run = cli("route", "--cvrp", vrp, "--sol", sol, "--seed", "3", "--iterations", "300", "--no-improvement", "300")
    assert run.code == 0, run.err
    assert r.solution == (run.folder / "solution.sol").read_text()
    assert without(r.summary, *CPU) == without(run.json()["runs"][0], *CPU)
    assert r.cost == pytest.approx(r.summary["cost"])
    customers = sorted(c for route in r.routes for c in route)
    assert customers == list(range(1, r.summary["customers"] + 1))


def test_route_solomon_by_extension(cli):
    txt = sorted((DATA_DIR / "vrp" / "solomon").glob("*.txt"))[0]
    r = gmaponet.route(txt, seed=1, iterations=100, no_improvement=100)
    run = cli("route", "--vrptw", txt, "--seed", "1", "--iterations", "100", "--no-improvement", "100")
    assert run.code == 0, run.err
    assert r.solution == (run.folder / "solution.sol").read_text()


@pytest.mark.parametrize("kwargs, args, field", [
    ({"method": "tabu"}, ["--method", "tabu"], "--method"),
    ({"time_limit_s": -1}, ["--time-limit-s", "-1"], "--time-limit-s"),
])
def test_bad_options_raise_the_commands_error(cli, kwargs, args, field):
    vrp = DATA_DIR / "vrp" / "cvrp" / "E-n13-k4.vrp"
    with pytest.raises(gmaponet.InputError) as info:
        gmaponet.route(vrp, **kwargs)
    assert info.value.field == field
    run = cli("route", "--cvrp", vrp, *args)
    assert run.code == 2 and str(info.value) == run.error


def test_bad_instance_file_names_the_file(tmp_path, cli):
    bad = tmp_path / "bad.vrp"
    bad.write_text("NAME : bad\nTYPE : CVRP\nDIMENSION : -3\nEOF\n")
    with pytest.raises(gmaponet.InputError) as info:
        gmaponet.route(bad)
    assert info.value.source == str(bad)
    run = cli("route", "--cvrp", bad)
    assert run.code == 2 and str(info.value) == run.error
