"""Fixtures of the Python tests: the module under test (skipped cleanly without it) and the
command line built beside it, run on the same inputs for the comparisons.

CTest runs them with PYTHONPATH at the build's module folder, GMAPONET_EXE the built program and
GMAPONET_TEST_DATA the benchmark data folder (tests/CMakeLists.txt)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

gmaponet = pytest.importorskip("gmaponet", reason="the gmaponet Python module is not built (pybind11 not found)")

SOURCE_DIR = Path(__file__).resolve().parents[2]
DATA_DIR = Path(os.environ.get("GMAPONET_TEST_DATA", SOURCE_DIR / "data"))


class CliRun:
    """One run of the program: exit code, stdout, stderr and the output folder."""

    def __init__(self, code, out, err, folder):
        self.code, self.out, self.err, self.folder = code, out, err, folder

    def json(self, name="summary.json"):
        return json.loads((self.folder / name).read_text())

    @property
    def error(self):
        """The message after "gmaponet: error: " (the line the program prints for bad input)."""
        prefix = "gmaponet: error: "
        lines = [line for line in self.err.splitlines() if line.startswith(prefix)]
        assert lines, self.err
        return lines[0][len(prefix):]


@pytest.fixture
def cli(tmp_path):
    exe = os.environ.get("GMAPONET_EXE")
    if not exe:
        pytest.skip("GMAPONET_EXE is not set (run the tests through ctest)")

    def run(*args, out=True):
        folder = tmp_path / f"out{len(list(tmp_path.iterdir()))}"
        cmd = [exe, *map(str, args)] + (["--out", str(folder)] if out else [])
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        return CliRun(p.returncode, p.stdout, p.stderr, folder)

    return run


def without(d, *keys):
    """A copy of nested dict `d` without `keys` at any depth (the timing fields)."""
    if isinstance(d, dict):
        return {k: without(v, *keys) for k, v in d.items() if k not in keys}
    if isinstance(d, list):
        return [without(v, *keys) for v in d]
    return d
