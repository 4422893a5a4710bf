"""What is tested is what a user installs: the tests import the installed distribution, which
holds every module of the source tree and nothing else of the checkout, and its imports run
one way, down the layers that pyproject.toml's import-linter contracts name."""
import pathlib
import shutil
import subprocess
import sys
from importlib import metadata

import pytest

import arso_bench

CHECKOUT = pathlib.Path(__file__).resolve().parents[1]
# Source folder -> the package it installs as (pyproject.toml's package-dir).
SOURCES = {"arso_bench": "arso_bench", "problems": "arso_bench/problems",
           "optimizers": "arso_bench/optimizers"}
LINT = pathlib.Path(sys.executable).parent / "lint-imports"


def installed_files() -> set[str]:
    return {f.as_posix() for f in metadata.distribution("arso-bench").files}


def test_the_tests_import_the_installed_package_not_the_checkout():
    located = metadata.distribution("arso-bench").locate_file("arso_bench/__init__.py")
    assert pathlib.Path(arso_bench.__file__).resolve() == pathlib.Path(located).resolve(), (
        "the tests must run against a non-editable install: pip install '.[test]', then "
        "python -P -m pytest")
    assert CHECKOUT not in pathlib.Path(arso_bench.__file__).resolve().parents


def test_every_module_of_the_source_tree_is_installed():
    files = installed_files()
    source = {f"{package}/{path.relative_to(CHECKOUT / folder).as_posix()}"
              for folder, package in SOURCES.items()
              for path in (CHECKOUT / folder).rglob("*.py")}
    assert len(source) > 100
    assert source - files == set()


def test_nothing_else_of_the_checkout_is_importable():
    assert len(arso_bench.__path__) == 1
    for name in ("arso_bench.tests", "arso_bench.results", "arso_bench.mutation"):
        with pytest.raises(ModuleNotFoundError):
            __import__(name)
    assert not any(f.startswith(("tests/", "arso_bench/tests/")) for f in installed_files())


def lint(cwd, pythonpath=None):
    env = None if pythonpath is None else {"PYTHONPATH": str(pythonpath), "PATH": ""}
    return subprocess.run([str(LINT), "--no-cache", "--no-logo", str(CHECKOUT / "pyproject.toml")],
                          cwd=cwd, env=env, capture_output=True, text=True)


@pytest.mark.process
def test_imports_run_down_the_layers(tmp_path):
    done = lint(tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "2 kept, 0 broken" in done.stdout


@pytest.mark.process
@pytest.mark.parametrize("module, upward", [
    ("engine/naive.py", "from ..registry import get_problem"),       # a layer above
    ("engine/memo.py", "from .. import __version__"),                 # through the root
    ("harness/plan.py", "from ..analysis import pareto"),             # an independent sibling
])
def test_an_upward_import_breaks_the_contract(tmp_path, module, upward):
    copy = tmp_path / "site"
    shutil.copytree(pathlib.Path(arso_bench.__file__).parent, copy / "arso_bench")
    with open(copy / "arso_bench" / module, "a") as f:
        f.write(f"\n{upward}\n")
    done = lint(tmp_path, pythonpath=copy)
    assert done.returncode == 1 and "layers BROKEN" in done.stdout, done.stdout + done.stderr
