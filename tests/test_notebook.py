"""The package from a notebook: importing it changes no global state of the libraries it
uses (CasADi's numpy mode, matplotlib's backend), and what it draws or caches is the
caller's to keep.

Global state is checked in a fresh process, where nothing else has set it first.
"""
import os
import subprocess
import sys

# Every module of the installed package, as a notebook might import them (not __main__,
# which runs the command line).
IMPORT_ALL = '''
import importlib, pkgutil
import arso_bench
for m in pkgutil.walk_packages(arso_bench.__path__, "arso_bench."):
    if not m.name.endswith("__main__"):
        importlib.import_module(m.name)
'''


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
