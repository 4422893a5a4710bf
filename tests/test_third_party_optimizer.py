"""A third-party optimizer, pip-installed from its own tiny package, is found and run by name."""
import pytest
import importlib
import subprocess
import sys

import arso_bench.registry
from arso_bench import list_optimizers, optimize
from arso_bench.plugins import Registry
from scores import fd_score

DIST, MODULE, NAME = "arso-bench-coordinate-search", "arso_coordinate_search", "coordinate-search"

# The package builds itself with an in-tree PEP 517 backend: the environment's setuptools may
# lack ``bdist_wheel`` (setuptools < 70 without ``wheel``), and nothing may be downloaded.
PYPROJECT = f"""
[build-system]
requires = []
build-backend = "backend"
backend-path = ["."]

[project]
name = "{DIST}"
version = "0.1.0"

[project.entry-points."arso_bench.optimizers"]
{NAME} = "{MODULE}:CoordinateSearch"
"""

BACKEND = r'''
"""Just enough of PEP 517 to build this directory's one module into a wheel."""
import base64
import hashlib
import pathlib
import tomllib
import zipfile

project = tomllib.loads(pathlib.Path("pyproject.toml").read_text())["project"]
dist = f"{project['name'].replace('-', '_')}-{project['version']}"
info = f"{dist}.dist-info"
entry_points = "".join(
    f"[{group}]\n" + "".join(f"{name} = {target}\n" for name, target in eps.items())
    for group, eps in project["entry-points"].items())
files = {
    f"{module.stem}.py": module.read_bytes()
    for module in pathlib.Path(".").glob("*.py") if module.stem != "backend"}
files |= {
    f"{info}/METADATA": (f"Metadata-Version: 2.1\nName: {project['name']}\n"
                         f"Version: {project['version']}\n").encode(),
    f"{info}/WHEEL": b"Wheel-Version: 1.0\nGenerator: test\nRoot-Is-Purelib: true\n"
                     b"Tag: py3-none-any\n",
    f"{info}/entry_points.txt": entry_points.encode(),
}


def get_requires_for_build_wheel(config_settings=None):
    return []


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    name = f"{dist}-py3-none-any.whl"
    record = ""
    with zipfile.ZipFile(pathlib.Path(wheel_directory) / name, "w") as wheel:
        for path, data in files.items():
            digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
            record += f"{path},sha256={digest.decode()},{len(data)}\n"
            wheel.writestr(path, data)
        wheel.writestr(f"{info}/RECORD", record + f"{info}/RECORD,,\n")
    return name
'''

PLUGIN = '''
"""Compass search: steps of s along each axis, halving s when none improves."""
import numpy as np

from arso_bench import Optimizer


class CoordinateSearch(Optimizer):
    name = "coordinate-search"
    defaults = {"s": 0.1}

    def _run(self, objective, start, rng):
        x, f, s = start, objective.score(start), self.options["s"]
        while s > 1e-9:
            for step in np.vstack((np.eye(x.size), -np.eye(x.size))) * s:
                g = objective.score(x + step)
                if g < f:
                    x, f = x + step, g
                    break
            else:
                s /= 2
        return x
'''


def pip(*args):
    done = subprocess.run([sys.executable, "-m", "pip", "--disable-pip-version-check", "-q",
                           *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


@pytest.mark.process
def test_installed_plugin_is_found_and_runs_and_is_gone_off_its_path(tmp_path, monkeypatch):
    package, site = tmp_path / "package", tmp_path / "site"
    package.mkdir()
    (package / "pyproject.toml").write_text(PYPROJECT)
    (package / f"{MODULE}.py").write_text(PLUGIN)
    (package / "backend.py").write_text(BACKEND)
    # Into a directory of its own, which this process then puts on its path: installed as a
    # user's pip installs it, without changing the environment the other tests run in.
    pip("install", "--no-deps", "--no-build-isolation", "--no-index", "--target", str(site),
        str(package))
    try:
        with monkeypatch.context() as patch:
            patch.syspath_prepend(str(site))
            importlib.invalidate_caches()
            # The registry caches what it discovered: look again, as a new process would.
            patch.setattr(arso_bench.registry, "optimizers",
                          Registry("arso_bench.optimizers", "optimizer"))
            assert NAME in list_optimizers() and "arso" in list_optimizers()
            r = optimize("oscillator", NAME, 2, seed=0, budget=400, options={"s": 0.2})
            assert r.status in ("budget", "done"), r.message
            assert r.score < fd_score("oscillator") - 0.5 and r.evaluations <= 400
    finally:
        sys.modules.pop(MODULE, None)
    importlib.invalidate_caches()
    assert NAME not in Registry("arso_bench.optimizers", "optimizer").names()
