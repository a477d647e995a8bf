"""`cmake --install` puts the package into the Python path under the prefix: a fresh interpreter
with only that folder on its path (and no data variable) imports it, finds the shipped policy
under <prefix>/share/gmaponet, and plans with it."""

import os
import subprocess
import sys
from pathlib import Path

import pytest


def test_installed_package_imports_and_finds_its_policy(tmp_path):
    cmake, build = os.environ.get("CMAKE_COMMAND"), os.environ.get("GMAPONET_BUILD_DIR")
    if not cmake or not build:
        pytest.skip("CMAKE_COMMAND / GMAPONET_BUILD_DIR not set (run through ctest)")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True, capture_output=True)
    found = sorted(prefix.glob("lib/python3*/*-packages/gmaponet/__init__.py"))
    assert len(found) == 1, list(prefix.rglob("gmaponet*"))
    site = found[0].parent.parent
    assert sorted(site.glob("gmaponet/_gmaponet*.so"))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "GMAPONET_DATA_DIR")}
    env["PYTHONPATH"] = str(site)
    code = (
        "import gmaponet, os\n"
        "assert os.path.dirname(gmaponet.__file__) == os.path.join(os.environ['PYTHONPATH'], 'gmaponet')\n"
        "print(os.environ['GMAPONET_DATA_DIR'])\n"
        "p = gmaponet.Policy.load()\n"
        "r = gmaponet.plan(gmaponet.builtin('paper-3d'), planner='gmaponet')\n"
        "print(r.status, p.parameter_count)\n"
    )
    work = tmp_path / "elsewhere"
    work.mkdir()
    out = subprocess.run([sys.executable, "-c", code], cwd=work, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    data_dir, verdict = out.stdout.splitlines()
    assert Path(data_dir).resolve() == (prefix / "share" / "gmaponet").resolve()
    assert verdict.startswith("success ")
