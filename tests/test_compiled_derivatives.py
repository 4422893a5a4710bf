"""The compiled derivative path: CasADi's generated C of the score's gradient and Hessian.

It must give CasADi's own derivatives (1e-10 relative) on every built-in problem and N = 1-8,
be what the objective uses, be compiled once per machine, leave a Function too large to
compile to CasADi's virtual machine, and fall back to it, saying so once, without a working
C compiler.
"""
import dataclasses
import threading

import casadi as ca
import numpy as np
import pytest

from arso_bench import Objective, get_problem
from arso_bench.engine import native, symbolic
from arso_bench.operators import adams_bashforth
from arso_bench.scoring import J_scale

from builtin import builtin


def point(N):
    """Adams-Bashforth 2 embedded in N lambdas (forward difference for N = 1), as bench."""
    lam = np.zeros(N)
    lam[:min(N, 2)] = adams_bashforth(min(N, 2))
    return lam


def fresh(name):
    """The problem with an empty per-process cache: its functions are obtained anew."""
    return dataclasses.replace(get_problem(name))


def running_point(problem, N):
    """``point(N)``, or where that trial aborts (a stiff or large system) the first of a few
    smaller embedded one-step operators that runs to the end: derivatives are compared where
    they are finite."""
    from arso_bench import performance_index

    for lam in [point(N)] + [np.eye(1, N).ravel() * c for c in (0.9, 0.75, 0.5, 0.25)]:
        if np.all(np.isfinite(performance_index(problem, lam))):
            return lam
    raise AssertionError(f"no running point for {problem.name} at N = {N}")


def assert_agree(problem, N):
    scale, lam = J_scale(problem), running_point(problem, N)
    for compiled, casadi in ((symbolic.score_gradient, symbolic.casadi_score_gradient),
                             (symbolic.score_hessian, symbolic.casadi_score_hessian)):
        f, reference = compiled(problem, N, scale), casadi(problem, N, scale)
        # Compiled up to native.LIMIT operations, evaluated by CasADi above it.
        assert isinstance(f, native.Native) == (reference.n_instructions() <= native.LIMIT)
        for ours, theirs in zip(f(lam), reference(lam), strict=True):
            theirs = np.array(theirs)
            ours = np.reshape(np.array(ours), theirs.shape)
            assert np.all(np.isfinite(ours)), (problem.name, N)
            assert np.max(np.abs(ours - theirs)) <= 1e-10 * np.max(np.abs(theirs)), \
                (problem.name, N, ours, theirs)


@pytest.mark.parametrize("name, N", [("aircraft6", 2), ("oscillator", 1), ("oscillator", 3)])
def test_compiled_derivatives_are_casadis(name, N):
    assert_agree(get_problem(name), N)


@pytest.mark.slow
@pytest.mark.parametrize("name", builtin("problems"))
def test_compiled_derivatives_are_casadis_on_every_problem_and_N(name):
    for N in range(1, 9):
        assert_agree(get_problem(name), N)


def test_the_objective_takes_its_derivatives_from_the_library():
    p = get_problem("aircraft6")
    o = Objective(p, 2, budget=100)
    lam = np.array([1.3, -0.3])
    s, g, H = o.score_gradient_hessian(lam)
    reference = symbolic.casadi_score_hessian(p, 2, J_scale(p))(lam)
    assert isinstance(symbolic.score_hessian(p, 2, J_scale(p)), native.Native)
    np.testing.assert_allclose(g, np.array(reference[1]).ravel(), rtol=1e-10)
    np.testing.assert_allclose(H, np.array(reference[2]), rtol=1e-10)
    assert s == pytest.approx(float(reference[0]), rel=1e-12)


def test_a_library_is_compiled_once_then_loaded():
    before = dict(native.STATS)
    symbolic.score_gradient(fresh("oscillator"), 2, J_scale(get_problem("oscillator")))
    after_first = dict(native.STATS)
    f = symbolic.score_gradient(fresh("oscillator"), 2, J_scale(get_problem("oscillator")))
    assert native.STATS["hits"] == after_first.get("hits", 0) + 1
    assert native.STATS["saves"] == after_first.get("saves", 0) <= before.get("saves", 0) + 1
    assert f.path.parent.name == "derivatives" and f.path.is_file()


def _tiny():
    """(s, gradient, Hessian) of s = x0^2 x1 + sin x1 + 3 x0: a dense, asymmetric-looking
    case (the Hessian's (0, 1) entry is 2 x0, its (1, 1) entry -sin x1)."""
    x = ca.SX.sym("x", 2)
    s = x[0] ** 2 * x[1] + ca.sin(x[1]) + 3 * x[0]
    H, g = ca.hessian(s, x)
    return ca.Function("tiny", [x], [s, g, H])


def _sparse():
    x = ca.SX.sym("x", 3)
    s = x[0] ** 2 + x[1] * x[2]  # Hessian [[2, 0, 0], [0, 0, 1], [0, 1, 0]]: 3 of 9 stored
    H, g = ca.hessian(s, x)
    return ca.Function("sparse", [x], [s, g, H])


def test_a_function_is_called_with_its_outputs_dense_and_oriented(tmp_path, monkeypatch):
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path))
    for build, x in ((_tiny, [0.7, -1.2]), (_sparse, [0.5, 2.0, -3.0])):
        f = native.load(build.__name__, build, name=build().name(), label=build.__name__)
        assert isinstance(f, native.Native)
        ours, theirs = f(x), [np.array(v) for v in build()(x)]
        assert isinstance(ours[0], float) and ours[0] == theirs[0].item()
        for a, b in zip(ours[1:], theirs[1:]):
            np.testing.assert_array_equal(np.reshape(a, b.shape), b)
    H = f([0.5, 2.0, -3.0])[2]
    np.testing.assert_array_equal(H, [[2, 0, 0], [0, 0, 1], [0, 1, 0]])


def test_threads_each_have_their_work_arrays(tmp_path, monkeypatch):
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path))
    f = native.load("tiny", _tiny, name="tiny", label="tiny")
    xs = np.random.default_rng(0).standard_normal((8, 2))
    expected = [np.array(_tiny()(x)[1]).ravel() for x in xs]
    wrong = []

    def work(i):
        for _ in range(2000):
            if not np.array_equal(f(xs[i])[1].ravel(), expected[i]):
                wrong.append(i)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert wrong == []


def test_a_function_above_the_limit_is_left_to_casadi(tmp_path, monkeypatch):
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path))
    size = _tiny().n_instructions()
    monkeypatch.setattr(native, "LIMIT", size - 1)
    assert native.load("tiny", _tiny, name="tiny", label="tiny") is None
    monkeypatch.setattr(native, "LIMIT", size)
    assert isinstance(native.load("tiny", _tiny, name="tiny", label="tiny"), native.Native)


def test_the_locals_become_the_work_array():
    x = ca.SX.sym("x", 2)
    f = ca.Function("g", [x], [ca.sin(x[0]) * x[1] + ca.cos(x[1]) * x[0]])
    cg = ca.CodeGenerator("g.c", native.CODEGEN)
    cg.add(f)
    code = cg.dump()
    assert "casadi_real a0" in code and "w[" not in code
    rewritten = native.scalars_to_work(code)
    count = len(set(native._LOCAL.findall(code)))
    assert "casadi_real a" not in rewritten and native._LOCAL.search(rewritten) is None
    assert f"if (sz_w) *sz_w = {count};" in rewritten and f"w[{count - 1}]" in rewritten
    assert f"if (sz_w) *sz_w = {count}*sizeof(casadi_real);" in rewritten
    assert f"w[{count}]" not in rewritten
    with pytest.raises(ValueError, match="work array already"):
        native.scalars_to_work(rewritten)


def test_without_a_compiler_casadi_evaluates_and_says_so_once(monkeypatch, capsys):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    monkeypatch.setattr(native, "_said", set())
    p = get_problem("oscillator")
    for _ in range(2):
        f = symbolic.score_gradient(fresh("oscillator"), 2, J_scale(p))
        assert isinstance(f, ca.Function)
    lines = [line for line in capsys.readouterr().err.splitlines() if "compiler" in line]
    assert lines == ["arso-bench: warning: no C compiler (/nonexistent/cc) found: derivatives "
                     "are evaluated by CasADi's virtual machine, several times slower"]
    o = Objective(fresh("oscillator"), 2, budget=10)
    s, g = o.score_and_gradient((1.2, -0.2))
    assert np.isfinite(s) and np.all(np.isfinite(g)) and g.shape == (2,)


def test_a_failing_compiler_falls_back_with_its_reason(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("CC", "false")
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(native, "_said", set())
    f = symbolic.score_hessian(fresh("oscillator"), 1, J_scale(get_problem("oscillator")))
    assert isinstance(f, ca.Function)
    assert "warning: compiling the score hessian of oscillator, N = 1 failed" in \
        capsys.readouterr().err
    assert not list((tmp_path / "derivatives").glob("*.so"))


def test_the_library_key_names_what_the_function_is_built_from():
    p, scale = get_problem("oscillator"), J_scale(get_problem("oscillator"))
    key = symbolic._library_key(p, 2, scale, "score_gradient")
    assert key == symbolic._library_key(fresh("oscillator"), 2, scale, "score_gradient")

    def rhs(x, u):
        return (x[1], u[0] - x[0] - 1.01 * x[1])

    others = [(p, 3, scale, "score_gradient"), (p, 2, scale * 1.5, "score_gradient"),
              (p, 2, scale, "score_hessian"), (dataclasses.replace(p, rhs=rhs), 2, scale,
                                               "score_gradient")]
    assert len({key} | {symbolic._library_key(*other) for other in others}) == 5


_WAITER = """
import json, sys
import casadi as ca
from arso_bench.engine import native

def build():
    x = ca.SX.sym("x", 2)
    return ca.Function("waited", [x], [ca.sin(x[0]) * x[1]])

print("ready", flush=True)
f = native.load("waited", build, name="waited", label="waited")
print(json.dumps([type(f).__name__, dict(native.STATS)]), flush=True)
"""


def test_of_processes_wanting_one_library_one_compiles_and_the_others_load_it(tmp_path):
    """Both processes find the library missing while this one holds its lock, so without the
    lock both would compile it."""
    import fcntl
    import json
    import os
    import subprocess
    import sys
    import time


    env = dict(os.environ, ARSO_BENCH_CACHE_DIR=str(tmp_path))
    key = native.digest("waited", list(native.compiler()), native._RECIPE)[:40]
    lock = tmp_path / "derivatives" / f"d{key}.so.lock"
    lock.parent.mkdir(parents=True)
    with open(lock, "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        waiters = [subprocess.Popen([sys.executable, "-P", "-c", _WAITER], env=env, text=True,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE)
                   for _ in range(2)]
        for w in waiters:
            assert w.stdout.readline().strip() == "ready"
        time.sleep(1.0)  # both are past their first look at the cache, at the lock
        assert all(w.poll() is None for w in waiters)
        fcntl.flock(held, fcntl.LOCK_UN)
    outcomes = [json.loads(w.communicate(timeout=120)[0]) for w in waiters]
    assert [kind for kind, _ in outcomes] == ["Native", "Native"]
    stats = [s for _, s in outcomes]
    assert sorted(s.get("saves", 0) for s in stats) == [0, 1]
    assert sorted(s.get("hits", 0) for s in stats) == [0, 1]
