"""numba.njit on first call: importing stays cheap, the first call compiles the whole module."""
import pytest
import importlib.util
import subprocess
import sys

import numpy as np

SOURCE = '''
import numpy as np
from arso_bench.engine import lazy_jit


@lazy_jit.njit(nogil=True)
def half(x):
    return 0.5 * x


@lazy_jit.njit(fastmath=False)
def quarter_sum(a):
    total = 0.0
    for v in a:
        total += half(half(v))  # calls another decorated function of the module
    return total
'''


def _module(tmp_path, name):
    (tmp_path / f"{name}.py").write_text(SOURCE)
    spec = importlib.util.spec_from_file_location(name, tmp_path / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_the_first_call_compiles_every_function_of_the_module_with_its_options(tmp_path,
                                                                            monkeypatch):
    import numba

    monkeypatch.setenv("ARSO_BENCH_CACHE", "0")
    m = _module(tmp_path, "lazy_jit_example")
    forwarder = m.half
    assert not isinstance(m.half, numba.core.dispatcher.Dispatcher)
    assert not isinstance(m.quarter_sum, numba.core.dispatcher.Dispatcher)
    assert m.quarter_sum(np.array([4.0, 8.0])) == 3.0
    # Both are numba's now, in the module's namespace, each with its own options.
    assert isinstance(m.half, numba.core.dispatcher.Dispatcher)
    assert isinstance(m.quarter_sum, numba.core.dispatcher.Dispatcher)
    assert m.half.targetoptions["nogil"] is True and "nogil" not in m.quarter_sum.targetoptions
    assert m.half.signatures  # compiled, by the call from the other function
    assert type(m.half._cache).__name__ == "NullCache"  # the cache is off
    # A name imported before the first call keeps forwarding, to the compiled function.
    assert forwarder(3.0) == 1.5 and forwarder.__name__ == "half"


def test_the_cache_switch_reaches_numba(tmp_path, monkeypatch):
    monkeypatch.delenv("ARSO_BENCH_CACHE", raising=False)
    m = _module(tmp_path, "lazy_jit_cached")
    assert m.half(2.0) == 1.0
    assert type(m.half._cache).__name__ == "FunctionCache"  # numba's on-disk cache


@pytest.mark.process
def test_importing_the_package_and_its_cli_does_not_import_numba():
    code = ("import sys, arso_bench, arso_bench.scoring, arso_bench.linear.screen, "
            "arso_bench.analysis.hypervolume, arso_bench.cli.main; "
            "print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "False"
