"""What every test shares: the tiers, Hypothesis profiles, the built-in plugin set, the heavy
fixtures kept on one worker, and the kernel cache warmed once before the workers start.

Tiers: ``python -P -m pytest -n auto`` runs the fast tier (every test not marked ``slow``);
``-m slow`` runs the rest; CI runs both. ``process`` marks a test that starts a Python process
of its own (``-m "not process"`` leaves them out).
"""
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, settings

from builtin import builtin
from sweeps import swept

# The fast tier explores less; CI (HYPOTHESIS_PROFILE=ci) explores as much as the contracts
# were written for.
_QUIET = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
settings.register_profile("dev", max_examples=40, deadline=None, suppress_health_check=_QUIET)
settings.register_profile("ci", max_examples=300, deadline=None, suppress_health_check=_QUIET)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))

# A module- or session-scoped fixture that costs seconds runs once per worker that uses it:
# the tests that use one run on one worker (pytest-xdist's --dist loadgroup).
HEAVY = ("local_store", "arso2_lambdas", "arso2", "records", "outcomes", "paths",
         "two_family_store", "points", "cstr_facts", "pset")


def pytest_collection_modifyitems(config, items):
    for item in items:
        heavy = [f for f in HEAVY if f in getattr(item, "fixturenames", ())]
        if heavy:
            item.add_marker(pytest.mark.xdist_group(heavy[0]))


def pytest_sessionstart(session):
    """Compile the kernels of every built-in problem into the on-disk kernel cache before any
    xdist worker starts, so that two workers do not compile the same kernel at once: in the
    controller only (workers have ``workerinput``), half the problems in each of two
    processes. On a machine whose cache holds them already this costs a second or two."""
    if hasattr(session.config, "workerinput") or os.environ.get("ARSO_BENCH_CACHE") == "0":
        return
    # The oscillator, which the sweeps of the tests run, gets its batched and trajectory
    # kernels too: worker processes of a sweep must not compile one of them at once.
    code = ("import sys, arso_bench as a\n"
            "for name in sys.argv[1:]:\n"
            "    p = a.get_problem(name)\n"
            "    a.J_scale(p)\n"
            "    if name == 'oscillator':\n"
            "        a.performance_index(p, [[1.0], [1.5]]), a.simulate(p, [1.0])")
    names = builtin("problems")
    warming = [subprocess.Popen([sys.executable, "-P", "-c", code, *names[i::2]],
                                stdout=subprocess.DEVNULL) for i in range(2)]
    for process in warming:
        process.wait()


@pytest.fixture(scope="session")
def local_store(tmp_path_factory):
    """The small sweep of :mod:`sweeps`, run once per session and worker."""
    return swept(tmp_path_factory.getbasetemp())
