"""Entry-point discovery: built-ins found through metadata, broken plugins reported by name."""
from importlib.metadata import entry_points

import pytest

from arso_bench import get_problem, list_problems
from arso_bench.plugins import PluginError, Registry


def test_builtins_are_registered_entry_points():
    registered = {ep.name: ep.value for ep in entry_points(group="arso_bench.problems")}
    assert registered["oscillator"] == "arso_bench.problems.oscillator:oscillator"
    assert {"aircraft6", "aircraft12", "oscillator"} <= set(list_problems())
    assert get_problem("oscillator").n == 2


@pytest.fixture
def broken_dist(tmp_path, monkeypatch):
    """A distribution on sys.path whose one problem plugin raises on import."""
    (tmp_path / "broken_problem.py").write_text("raise RuntimeError('boom at import')\n")
    info = tmp_path / "broken_problem-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-problem\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[arso_bench.problems]\nbroken = broken_problem:make\n"
        "oscillator = broken_problem:other\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    return Registry("arso_bench.problems", "problem")


def test_broken_plugin_reported_by_name_others_load(broken_dist):
    with pytest.raises(PluginError, match="'broken'.*RuntimeError: boom at import"):
        broken_dist.load("broken")
    assert callable(broken_dist.load("aircraft6"))
    failures = broken_dist.failures()
    assert "broken" in failures and "aircraft6" not in failures


def test_name_collision_is_an_error(broken_dist):
    with pytest.raises(PluginError, match="registered twice"):
        broken_dist.load("oscillator")


def test_unknown_name_lists_installed_and_suggests():
    with pytest.raises(PluginError, match=r"did you mean 'aircraft6'.*installed: .*oscillator"):
        Registry("arso_bench.problems", "problem").load("aircraft7")


@pytest.mark.process
def test_the_distribution_adds_one_top_level_name(tmp_path):
    """Installed, problems/ and optimizers/ live inside arso_bench: no user's own ``problems``
    or ``optimizers`` package can collide with ours."""
    import subprocess
    import sys
    import tomllib
    from pathlib import Path

    meta = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())
    setuptools = meta["tool"]["setuptools"]
    assert all(p == "arso_bench" or p.startswith("arso_bench.") for p in setuptools["packages"])
    for group in meta["project"]["entry-points"].values():
        assert all(target.startswith("arso_bench.") for target in group.values())
    probe = ("import importlib.util as u, arso_bench.problems.aircraft6, arso_bench.optimizers.arso;"
             "print(u.find_spec('problems'), u.find_spec('optimizers'))")
    out = subprocess.run([sys.executable, "-P", "-c", probe], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout
    assert out.split() == ["None", "None"]
