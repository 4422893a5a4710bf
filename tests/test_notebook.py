"""The package from a notebook: importing it changes no global state of the libraries it
uses (CasADi's numpy mode, matplotlib's backend), and what it draws or caches is the
caller's to keep.

Global state is checked in a fresh process, where nothing else has set it first.
"""
import os
import subprocess
import sys

import numpy as np

from arso_bench import Problem, State
from arso_bench.engine.evaluate import at_period
from arso_bench.engine.simulation import grid
from arso_bench.engine.symbolic import J_function, score_gradient
from arso_bench.engine.validate import validate
from arso_bench.linear.linearisation import eigenvalues
from arso_bench.linear.screen import stability_screen
from arso_bench.problem_cache import ProblemCache
from arso_bench.scoring import J_scale

# Every module of the installed package, as a notebook might import them (not __main__,
# which runs the command line).
IMPORT_ALL = '''
import importlib, pkgutil
import arso_bench
for m in pkgutil.walk_packages(arso_bench.__path__, "arso_bench."):
    if not m.name.endswith("__main__"):
        importlib.import_module(m.name)
'''


def pendulum() -> Problem:
    """A problem of its own, so that no other test has filled its cache."""
    return Problem("pendulum", (State("a"), State("w")),
                   lambda x, u: (x[1], -np.sin(x[0]) + u[0]), lambda t: (np.sin(t),),
                   x0=(0.5, 0.0), T=0.25, horizon=5.0)


def run_python(script: str, **env) -> str:
    """stdout of ``script`` in a fresh interpreter (-P: the installed package, not the
    checkout)."""
    done = subprocess.run([sys.executable, "-P", "-c", script],
                          env={**os.environ, **env}, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_casadi_numpy_mode_is_the_callers_after_imports_and_gradients():
    # -1 (legacy, silent) is neither CasADi's default nor the mode a trace sets.
    out = run_python('''
import casadi as ca
import numpy as np
ca.GlobalOptions.setNumpyMode(-1)
''' + IMPORT_ALL + '''
print(ca.GlobalOptions.getNumpyMode())
from arso_bench import Objective, Problem, State
pendulum = Problem("pendulum", (State("a"), State("w")),
                   lambda x, u: (x[1], -np.sin(x[0]) + u[0]), lambda t: (np.sin(t),),
                   x0=(0.5, 0.0), T=0.25, horizon=5.0)
o = Objective(pendulum, 2, budget=10)
s, g = o.score_and_gradient((1.3, -0.3))
assert np.isfinite(g).all() and g.any()
print(ca.GlobalOptions.getNumpyMode())
''')
    assert out.split() == ["-1", "-1"]


def test_what_a_problem_computes_once_is_kept_in_named_fields():
    p = pendulum()
    cache = p._cache
    assert isinstance(cache, ProblemCache) and cache.grid is None
    assert grid(p) is cache.grid is grid(p)
    assert J_scale(p) is cache.J_scale is J_scale(p)
    assert validate(p) is cache.validation is validate(p)
    assert at_period(p, 0.125) is cache.at_period[0.125] is at_period(p, 0.125)
    assert at_period(p, 0.125)._cache is not cache
    assert J_function(p, 2) is cache.J_functions[2] is J_function(p, 2)
    key = (2, tuple(J_scale(p)))
    assert score_gradient(p, 2, J_scale(p)) is cache.score_gradients[key]
    assert key in cache.score_expressions and not cache.score_hessians
    assert eigenvalues(p) is cache.eigenvalues and cache.jacobians.shape == (p.M, 2, 2)
    assert stability_screen(p) is cache.stability_screen is stability_screen(p)
