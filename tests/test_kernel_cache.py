"""The on-disk kernel cache: keyed on what the code compiles from, shared, switchable, robust.

Every J here is checked against the naive loop (a plain Python statement of the operator
that compiles nothing), so a kernel loaded from a stale or damaged entry would fail.
"""
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from arso_bench.engine import compiled, kernel_cache, memo
from arso_bench.engine.naive import naive_J
from arso_bench.engine.simulation import grid, performance_index

# A third-party problem module: a damped spring whose stiffness K is a module constant, and
# a closure variant whose damping c is a closed-over value.
MODULE = '''
import numpy as np
from arso_bench import Problem, State

K = {K}


def rhs(x, u):
    return (x[1], -K * x[0] - 0.4 * x[1] + u[0])


def damped(c):
    def rhs(x, u):
        return (x[1], -2.0 * x[0] - c * x[1] + u[0])
    return rhs


def control(t):
    return (np.sin(0.5 * t),)


def problem(rhs=rhs):
    return Problem(name="spring", states=(State("y", "m", 100.0), State("v", "m/s", 100.0)),
                   rhs=rhs, control=control, x0=(0.0, 0.0), T=0.5, horizon=10.0)
'''

# One process: J (and with "batch" the parallel kernel) of the spring, and the cache traffic.
SCRIPT = '''
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
import spring
from arso_bench.engine import kernel_cache
from arso_bench.engine.simulation import grid, performance_index
p = spring.problem()
out = {"J": performance_index(p, np.array([1.5, -0.5])).tolist(),
       "cached": grid(p).kernels.cached, "key": grid(p).kernels.key}
if "batch" in sys.argv:
    out["J_batch"] = performance_index(p, np.array([[1.5, -0.5], [1.0, 0.0]])).tolist()
out["stats"] = dict(kernel_cache.STATS)
print(json.dumps(out))
'''

LAMBDAS = np.array([1.5, -0.5])


def write_module(folder: Path, K: float):
    folder.mkdir(exist_ok=True)
    (folder / "spring.py").write_text(MODULE.format(K=K))


def import_module(folder: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, folder / "spring.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def env(cache_dir, **extra):
    e = {k: v for k, v in os.environ.items() if k != "ARSO_BENCH_CACHE"}
    return {**e, "ARSO_BENCH_CACHE_DIR": str(cache_dir), **extra}


def run(folder, cache_dir, *args, **extra) -> dict:
    out = subprocess.run([sys.executable, "-P", "-c", SCRIPT, str(folder), *args],
                         env=env(cache_dir, **extra), capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def expected(folder: Path, K: float, name: str) -> np.ndarray:
    write_module(folder, K)
    return naive_J(import_module(folder, name).problem(), LAMBDAS)


@pytest.fixture
def isolated(tmp_path, monkeypatch):
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("ARSO_BENCH_CACHE", raising=False)
    return tmp_path


@pytest.mark.slow
def test_key_follows_module_constant_and_closure(isolated):
    write_module(isolated / "m", 2.0)
    module = import_module(isolated / "m", "spring_key")
    p2 = module.problem()
    key2, J2 = grid(p2).kernels.key, performance_index(p2, LAMBDAS)
    np.testing.assert_allclose(J2, naive_J(p2, LAMBDAS), rtol=1e-12)
    module.K = 3.0  # the same rhs function object, reading another constant
    p3 = module.problem()
    key3, J3 = grid(p3).kernels.key, performance_index(p3, LAMBDAS)
    assert key2 != key3
    np.testing.assert_allclose(J3, naive_J(p3, LAMBDAS), rtol=1e-12)
    assert not np.allclose(J2, J3)
    c1, c2 = module.problem(module.damped(0.4)), module.problem(module.damped(0.9))
    assert grid(c1).kernels.key != grid(c2).kernels.key
    np.testing.assert_allclose(performance_index(c2, LAMBDAS), naive_J(c2, LAMBDAS), rtol=1e-12)
    # the same code and values in another function object: the same key
    assert grid(module.problem(module.damped(0.4))).kernels.key == grid(c1).kernels.key


@pytest.mark.process
@pytest.mark.slow
def test_second_process_loads_and_an_edited_constant_gives_a_new_J(isolated):
    folder, cache = isolated / "m", isolated / "cache"
    write_module(folder, 2.0)
    first = run(folder, cache, "batch")
    second = run(folder, cache, "batch")
    assert first["cached"] and first["stats"].get("saves", 0) >= 2
    assert first["stats"].get("hits", 0) == 0
    # J and the parallel J_batch both come from disk: nothing is compiled again
    assert second["stats"].get("hits", 0) == 2 and second["stats"].get("saves", 0) == 0
    assert second["J"] == first["J"] and second["J_batch"] == first["J_batch"]
    np.testing.assert_allclose(second["J"], expected(folder, 2.0, "spring_a"), rtol=1e-12)
    np.testing.assert_allclose(second["J_batch"][0], second["J"], rtol=1e-12)
    write_module(folder, 3.0)  # a problem's module constant edited on disk
    edited = run(folder, cache)
    assert edited["key"] != second["key"] and edited["stats"].get("hits", 0) == 0
    np.testing.assert_allclose(edited["J"], expected(folder, 3.0, "spring_b"), rtol=1e-12)
    assert not np.allclose(edited["J"], second["J"])


# Two problems' kernels loaded in the order of argv[2:], and the cache traffic.
IN_ORDER = '''
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
import spring
from arso_bench import get_problem
from arso_bench.engine import kernel_cache
from arso_bench.engine.simulation import performance_index
for name in sys.argv[2:]:
    p = spring.problem() if name == "spring" else get_problem(name)
    performance_index(p, np.array([1.5, -0.5]))
print(json.dumps(dict(kernel_cache.STATS)))
'''


@pytest.mark.slow
def test_kernels_cached_in_one_order_load_in_another(isolated):
    """numba's entry of a kernel names the module of each function it calls: a module's
    name may not depend on what else a process loaded before it."""
    folder, cache = isolated / "m", isolated / "cache"
    write_module(folder, 2.0)

    def traffic(*order):
        out = subprocess.run([sys.executable, "-P", "-c", IN_ORDER, str(folder), *order],
                             env=env(cache), capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)

    assert traffic("spring", "oscillator").get("saves", 0) >= 2
    second = traffic("oscillator", "spring")
    assert second.get("recovered", 0) == 0 and second.get("saves", 0) == 0, second
    assert second.get("hits", 0) >= 2


@pytest.mark.process
@pytest.mark.slow
def test_off_switch_compiles_in_memory(isolated):
    folder, cache = isolated / "m", isolated / "cache"
    write_module(folder, 2.0)
    off = run(folder, cache, ARSO_BENCH_CACHE="0")
    assert not off["cached"] and off["stats"] == {}
    assert not cache.exists()
    np.testing.assert_allclose(off["J"], expected(folder, 2.0, "spring_c"), rtol=1e-12)


@pytest.mark.process
@pytest.mark.slow
def test_two_processes_filling_the_cache_at_once_agree(isolated):
    folder, cache = isolated / "m", isolated / "cache"
    write_module(folder, 2.0)
    procs = [subprocess.Popen([sys.executable, "-P", "-c", SCRIPT, str(folder)], env=env(cache),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    assert all(p.returncode == 0 for p in procs), [err for _, err in outs]
    a, b = (json.loads(out) for out, _ in outs)
    assert a["J"] == b["J"]
    np.testing.assert_allclose(a["J"], expected(folder, 2.0, "spring_d"), rtol=1e-12)
    assert run(folder, cache)["stats"].get("hits", 0) == 1  # what they left is whole


@pytest.mark.process
@pytest.mark.slow
def test_damaged_entries_are_compiled_again(isolated):
    folder, cache = isolated / "m", isolated / "cache"
    write_module(folder, 2.0)
    run(folder, cache)
    binaries = list((cache / "kernels" / "__pycache__").glob("*.nbc"))
    assert binaries
    for path in binaries:  # numba's object code cut short
        path.write_bytes(path.read_bytes()[:40])
    recovered = run(folder, cache)
    # every entry found damaged is compiled and saved again, once
    assert 0 < recovered["stats"].get("recovered", 0) == recovered["stats"].get("saves", 0)
    np.testing.assert_allclose(recovered["J"], expected(folder, 2.0, "spring_e"), rtol=1e-12)
    (source,) = (cache / "kernels").glob("k*.py")
    source.write_text(source.read_text()[:200])  # the generated module cut short
    rewritten = run(folder, cache)
    assert source.read_text() == compiled.source(2)  # written whole again
    np.testing.assert_allclose(rewritten["J"], recovered["J"], rtol=0)


def test_digest_refuses_what_it_cannot_represent():
    class Opaque:
        pass

    with pytest.raises(kernel_cache.Uncacheable):
        kernel_cache.digest(Opaque())
    # values, not identities: one ulp apart is another key, an equal copy the same one
    a = np.arange(3.0)
    assert kernel_cache.digest(a) == kernel_cache.digest(a.copy())
    assert kernel_cache.digest(a) != kernel_cache.digest(np.nextafter(a, 9))
    assert kernel_cache.digest(0.1) != kernel_cache.digest(np.nextafter(0.1, 1))


SCALE = 2.0


def solve():
    return (SCALE * 0.1, SCALE / 3.0)


def test_remembered_values_follow_what_computes_them(isolated, monkeypatch):
    values = isolated / "cache" / "values"
    assert memo.remembered(solve) == (0.2, 2.0 / 3.0)
    (path,) = values.glob("solve-*.json")
    path.write_text("[9.0, 9.0]")
    assert memo.remembered(solve) == (9.0, 9.0)  # read back, not computed again
    monkeypatch.setattr(sys.modules[__name__], "SCALE", 3.0)
    assert memo.remembered(solve) == (3.0 * 0.1, 1.0)  # a constant it reads: a new key
    for path in values.glob("*.json"):
        path.write_text("[0.3, ")  # cut short
    assert memo.remembered(solve) == (3.0 * 0.1, 1.0)
    for path in values.glob("*.json"):
        path.write_text("[9.0, 9.0]")
    monkeypatch.setenv("ARSO_BENCH_CACHE", "0")
    assert memo.remembered(solve) == (3.0 * 0.1, 1.0)


def test_aircraft12_trim_is_remembered_exactly(isolated):
    from arso_bench.problems import aircraft12

    assert memo.remembered(aircraft12.solve_trim) == aircraft12.solve_trim()
    assert list((isolated / "cache" / "values").glob("solve_trim-*.json"))


def test_the_cache_directory_and_switch_follow_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path / "own"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert memo.directory() == tmp_path / "own"
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", "")  # empty is unset
    assert memo.directory() == tmp_path / "xdg" / "arso-bench"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert memo.directory() == tmp_path / "home" / ".cache" / "arso-bench"
    for value, on in (("0", False), ("1", True), ("", True), ("no", True)):
        monkeypatch.setenv("ARSO_BENCH_CACHE", value)
        assert memo.enabled() is on
    monkeypatch.delenv("ARSO_BENCH_CACHE")
    assert memo.enabled()


def test_an_atomic_write_leaves_the_whole_text_or_none(tmp_path, monkeypatch):
    path = tmp_path / "deep" / "er" / "file.txt"
    memo.write_atomically(path, "first")
    memo.write_atomically(path, "second")
    assert path.read_text() == "second" and list(path.parent.iterdir()) == [path]

    def fail(src, dst):
        raise OSError("disk full")
    monkeypatch.setattr(memo.os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        memo.write_atomically(path, "third")
    assert path.read_text() == "second" and list(path.parent.iterdir()) == [path]


def test_a_foreign_remembered_value_is_computed_again_and_an_uncacheable_one_never_kept(
        isolated):
    values = isolated / "cache" / "values"
    assert memo.remembered(solve) == (SCALE * 0.1, SCALE / 3.0)
    (path,) = values.glob("solve-*.json")
    for foreign in ('{"a": 1.0}', '[1, 2]', '["x", "y"]', '9.0'):
        path.write_text(foreign)
        assert memo.remembered(solve) == (SCALE * 0.1, SCALE / 3.0)
        assert path.read_text() == json.dumps([SCALE * 0.1, SCALE / 3.0])
    opaque = object()

    def reads_opaque():
        return (1.0 if opaque else 0.0,)
    assert memo.remembered(reads_opaque) == (1.0,)
    assert not list(values.glob("reads_opaque-*"))


def test_an_unwritable_cache_directory_costs_time_not_the_value(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(blocker / "cache"))  # under a file
    monkeypatch.delenv("ARSO_BENCH_CACHE", raising=False)
    assert memo.remembered(solve) == (SCALE * 0.1, SCALE / 3.0)


def test_a_cache_file_that_is_not_its_source_is_written_again(isolated):
    source, key = "x = 1\n", "0" * 64
    path = kernel_cache._write(source, key)
    for foreign in ("zzz", source + "y = 2\n", "", "x = 0\n"):  # above, below, empty
        path.write_text(foreign)
        assert kernel_cache._write(source, key) == path and path.read_text() == source
    path.write_bytes(b"\xff\xfe")  # not UTF-8
    assert kernel_cache._write(source, key) == path and path.read_text() == source


def test_an_unwritable_cache_falls_back_to_memory(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(blocker / "cache"))
    assert kernel_cache._write("x = 1\n", "1" * 64) is None


def test_the_host_key_names_this_cpu_unless_numba_is_told_another(monkeypatch):
    import numba
    from llvmlite import binding as ll

    monkeypatch.setattr(kernel_cache, "_host", None)
    monkeypatch.setattr(numba.config, "CPU_NAME", None)
    monkeypatch.setattr(numba.config, "CPU_FEATURES", None)
    host = kernel_cache.host()
    assert host[5] == ll.get_host_cpu_name() and host[6] == ll.get_host_cpu_features().flatten()
    monkeypatch.setattr(kernel_cache, "_host", None)
    monkeypatch.setattr(numba.config, "CPU_NAME", "generic")
    assert kernel_cache.host()[5] == "generic"


def test_only_the_kernels_own_functions_are_cached_not_a_bound_dispatcher(isolated):
    # The compiled rhs is bound in the kernels' namespace; its module is the user's, and
    # numba must not be made to cache it beside the user's source (names either side of ours).
    import numba

    source = "import numba\n\n\n@numba.njit(cache=True)\ndef step(x):\n    return x + 1.0\n"
    bound = {}
    for binding, module in (("early", "arso_bench.problems.user"), ("late", "zzz_user")):
        def rhs(x):
            return 2.0 * x
        rhs.__module__ = module
        bound[binding] = numba.njit(rhs)
    before = {binding: dispatcher._cache for binding, dispatcher in bound.items()}
    module, cached = kernel_cache.load(source, "2" * 64, dict(bound), cache=True)
    assert cached and isinstance(module.step._cache, kernel_cache._RecoveringCache)
    assert module.step(1.0) == 2.0
    for binding, dispatcher in bound.items():
        assert getattr(module, binding) is dispatcher and dispatcher._cache is before[binding]
