"""The load-time check of a problem's rhs: paths that disagree are caught, never used silently."""
import re
import time

import numpy as np
import pytest

import outside_package
from arso_bench import Problem, State, optimize
from arso_bench.linear.stability import run_stability
from arso_bench.engine import validate as V
from arso_bench.engine.compiled import kernels
from arso_bench.registry import get_problem
from arso_bench.problem import ProblemError

from commands import in_a_process
from scores import fd_score

UNTRACEABLE = {"vdp-mathsin": "folds to a constant", "vdp-branch": "truth value",
               "vdp-max": "truth value"}


@pytest.fixture
def outside(tmp_path, monkeypatch):
    outside_package.install(tmp_path, monkeypatch)
    return tmp_path


@pytest.mark.parametrize("name", ["vdp", "vdp-where", "aircraft6", "aircraft12", "oscillator"])
def test_traceable_problems_pass_every_path(outside, name, capsys):
    v = V.validate(get_problem(name))
    assert v.symbolic and v.batched and v.reason == ""
    assert v.value_error <= V.VALUE_RTOL and v.jacobian_error <= 1.0
    assert len(v.t) == V.POINTS
    assert "warning" not in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(UNTRACEABLE))
def test_untraceable_rhs_loads_with_gradients_and_linearisation_refused(outside, name, capsys):
    problem = get_problem(name)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("arso-bench: warning: vdp: ")
    assert UNTRACEABLE[name] in err[0] and "np.where" in err[0]
    v = V.validate(problem)
    assert not v.symbolic
    if "truth value" in UNTRACEABLE[name]:  # it does not trace: no values, no Jacobian
        assert v.value_error == 0.0 and np.isnan(v.jacobian_error)
    for method in ("ipopt", "nlopt-lbfgs", "sqpmethod"):
        with pytest.raises(ProblemError, match=f"{method} \\(exact gradients\\) is unavailable"):
            optimize(problem, method, 2, seed=0, budget=50)
    with pytest.raises(ProblemError, match="linearisation .* is unavailable"):
        run_stability(problem, (1.5, -0.5))
    # The methods that need only values still work, on the compiled path.
    r = optimize(problem, "nelder-mead", 2, seed=0, budget=200)
    assert r.status in ("done", "budget") and r.score < fd_score(problem) - 0.5


def test_math_sin_is_caught_by_its_values_not_missed_as_a_zero_jacobian(outside):
    v = V.validate(get_problem("vdp-mathsin"))
    assert "xdot[1] = nan" in v.reason and "-0.909297" in v.reason  # -sin(2) - 0 at x0


def test_a_wrong_jacobian_entry_is_flagged_and_the_right_one_passes():
    p = get_problem("oscillator")
    g = p._cache.grid
    X, U = g.ref[[3, 30]], g.U[[3, 30]]
    F = np.array([V._call(p.rhs, x, u) for x, u in zip(X, U)])
    A = np.array([[[0.0, 1.0], [-1.0, -1.0]]] * 2)  # omega = 1, 2 zeta omega = 1
    assert V._jacobian_error(p, X, U, F, A).max() < 1.0
    A[1, 1, 0] *= 1.01  # one-sided differences pass within ONE_SIDED_RTOL of the row
    assert V._jacobian_error(p, X, U, F, A).max() > 1.0


def test_compiled_path_that_disagrees_is_refused():
    # numba's integers are 64 bits: int(1e19) wraps where Python's does not.
    def rhs(x, u):
        return (x[1], float(int(x[0] * 1e19)) * 1e-19)

    p = Problem("wraps", (State("y"), State("v")), rhs, lambda t: (0.0,), (1.0, 0.0),
                T=0.1, horizon=1.0)
    with pytest.raises(ProblemError, match=r"compiled rhs gives xdot\[1\] = -0.92\d* where "
                                           r"Python gives 1.0 at t = 0 s"):
        V.check_compiled(p)


def test_compiled_path_follows_a_global_changed_after_compiling():
    # The kernels are keyed on the globals an rhs reads, so a changed gain is a new kernel,
    # never a stale one that the check would have to catch.
    ns = {"GAIN": 1.0}
    exec("def rhs(x, u):\n    return (x[1], -GAIN * x[0])", ns)
    rhs = ns["rhs"]
    assert kernels(rhs, 2).rhs(np.array([1.0, 0.0]), np.array([0.0]))[1] == -1.0
    ns["GAIN"] = 2.0
    assert kernels(rhs, 2).rhs(np.array([1.0, 0.0]), np.array([0.0]))[1] == -2.0
    p = Problem("gain", (State("y"), State("v")), rhs, lambda t: (0.0,), (1.0, 0.0),
                T=0.1, horizon=1.0)
    assert V.check_compiled(p) == 0.0 and V.validate(p).symbolic


def test_rhs_returning_a_list_is_refused_saying_what_it_returned(outside):
    with pytest.raises(Exception, match="got a list of 2; return a tuple"):
        get_problem("vdp-list")


@pytest.mark.process
@pytest.mark.parametrize("command", [
    ["optimize", "--problem", "vdp-branch", "--optimizer", "ipopt", "--budget", "100"],
    ["stability", "--problem", "vdp-max", "--operator", "ab2"]])
def test_cli_refuses_in_one_line_without_a_traceback(outside, command):
    done = in_a_process(*command, env=outside_package.write(outside))
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert lines[-1].startswith("arso-bench: error: ") and "is unavailable: vdp: " in lines[-1]
    assert done.stdout == ""


def _curved(x, u):
    return (x[0] * x[0] * x[1], np.sin(x[1]) + 0.0 * u[0])


def test_differences_central_and_one_sided_are_of_the_rhs_in_x():
    x, u = np.array([1.5, -0.7]), np.array([0.0])
    exact = np.array([[2 * 1.5 * -0.7, 1.5 ** 2], [0.0, np.cos(-0.7)]])
    D = V._differences(_curved, x, u)
    assert D.shape == (3, 2, 2)
    np.testing.assert_allclose(D[0], exact, rtol=1e-9, atol=1e-10)  # central: O(h^2)
    # One-sided: O(h), the forward above and the backward below by h/2 f'' (d2/dx0^2 of
    # x0^2 x1 is 2 x1 = -1.4, with h = 6e-6 * 1.5).
    h = 6e-6 * 1.5
    assert D[1, 0, 0] - exact[0, 0] == pytest.approx(h / 2 * -1.4, rel=1e-3)
    assert D[2, 0, 0] - exact[0, 0] == pytest.approx(-h / 2 * -1.4, rel=1e-3)


def _pair(rhs, x0=(0.001, 0.5)):
    p = Problem("pair", (State("a"), State("b")), rhs, lambda t: (0.0,), x0, T=0.1,
                horizon=1.0)
    x, u = np.array([x0]), np.array([[0.0]])
    F = np.array([V._call(rhs, x[0], u[0])])
    return p, x, u, F


def _steep(x, u):
    return (np.exp(1000.0 * x[0]), 1e-3 * (x[0] + x[1]) + 0.0 * u[0])


STEEP_JACOBIAN = np.array([[[1000.0 * np.e, 0.0], [1e-3, 1e-3]]])  # at a = 0.001


def test_a_correct_jacobian_of_a_curved_rhs_passes_on_central_differences():
    # exp(1000 a): the one-sided differences are off by 500 h = 3e-3 of the entry, above
    # even their ONE_SIDED_RTOL; the central one (O(h^2), 6e-6) passes within JACOBIAN_RTOL.
    p, X, U, F = _pair(_steep)
    assert V._jacobian_error(p, X, U, F, STEEP_JACOBIAN).max() <= 1.0
    D = V._differences(_steep, X[0], U[0])
    assert np.abs(D[1:, 0, 0] / D[0, 0, 0] - 1).min() > 2e-3


def test_a_jacobian_error_in_a_small_row_beside_a_large_one_is_flagged():
    # Row b is 1e-3, row a about 2.7e3: the tolerance of an entry is its own row's, so a
    # 1 % error in d b'/d a is caught, and a 1e-7 error of it is not.
    p, X, U, F = _pair(_steep)
    for factor, flagged in ((1.01, True), (1 + 1e-7, False)):
        B = STEEP_JACOBIAN.copy()
        B[0, 1, 0] *= factor
        e = V._jacobian_error(p, X, U, F, B)
        assert (e.max() > 1.0) == flagged and (e[0, 1, 0] == e.max()) == flagged


def test_the_symbolic_path_passes_a_jacobian_error_up_to_one_and_refuses_above(monkeypatch):
    p = get_problem("oscillator")
    try:
        for e, symbolic in ((1.0, True), (1.5, False)):
            p._cache.validation = None
            monkeypatch.setattr(V, "_jacobian_error",
                                lambda problem, X, U, F, A, e=e: np.full(A.shape, e))
            v = V.validate(p)
            assert v.symbolic == symbolic and v.jacobian_error == e
            assert ("differs from central differences" in v.reason) == (not symbolic)
    finally:  # the problem is this process's: the next test validates it for real
        p._cache.validation = None


def test_relative_differences_count_agreeing_infinities_as_equal():
    a, b = np.array([np.inf, 2.0, 1.0, 0.0, np.nan]), np.array([np.inf, 1.0, 1.0, 0.0, 1.0])
    assert V._relative(a, b).tolist() == [0.0, 1.0, 0.0, 0.0, np.inf]
    assert V._relative(np.array([2e-6]), np.array([1e-6])).tolist() == [1.0]  # relative, small


def _rotation(x, u):
    return (x[1], -x[0] + 0.0 * u[0])


def test_the_jacobian_tolerance_scales_each_row_by_the_states_size():
    # At x = (1e3, 1e3) the row of d a'/d x is |D| scale + |F| = 2e3 and the entry's
    # tolerance |D| + row / scale = 3: one-sided differences (exact here) pass an error up
    # to 3 ONE_SIDED_RTOL = 3e-3 and no more.
    p, X, U, F = _pair(_rotation, x0=(1e3, 1e3))
    A = np.array([[[0.0, 1.0], [-1.0, 0.0]]])
    for error, flagged in ((2.5e-3, False), (3.5e-3, True)):
        B = A.copy()
        B[0, 0, 1] += error
        assert (V._jacobian_error(p, X, U, F, B).max() > 1.0) == flagged


def _kink(x, u):
    return (np.abs(x[0]) + 3.0 * x[1], x[1] + 0.0 * u[0])


@pytest.mark.parametrize("entry, tolerance", [
    # At x = (0, 0.5): scale = max(1, |x|) = (1, 1), F = (1.5, 0.5), and at the kink the
    # central difference of |a| is 0 (one-sided +-1), so row a is 0 + 3 + 1.5 = 4.5.
    ((0, 0), 4.5 * V.JACOBIAN_RTOL),   # central: |D| + row / scale = 0 + 4.5
    ((0, 1), 7.5 * V.ONE_SIDED_RTOL),  # all three agree (3), one-sided wider: 3 + 4.5
])
def test_the_jacobian_tolerance_at_a_kink_is_the_central_differences_row(entry, tolerance):
    p, X, U, F = _pair(_kink, x0=(0.0, 0.5))
    A = np.array([[[0.0, 3.0], [0.0, 1.0]]])
    for fraction, flagged in ((0.93, False), (1.07, True)):
        B = A.copy()
        B[(0, *entry)] += fraction * tolerance
        e = V._jacobian_error(p, X, U, F, B)
        assert e[(0, *entry)] == pytest.approx(fraction, rel=1e-6)
        assert (e.max() > 1.0) == flagged


def _swing(x, u):
    return (x[1], -4.0 * np.sin(x[0]) + 0.0 * u[0])


def test_a_refused_jacobian_quotes_the_symbolic_entry_and_the_central_difference(monkeypatch):
    # At t = 0, x = (1, 0): d b'/d a = -4 cos 1; a one-sided difference is off by h/2 4 sin 1
    # = 1e-5, in the quoted nine digits.
    p = Problem("swing", (State("a"), State("b")), _swing, lambda t: (0.0,), (1.0, 0.0),
                T=0.1, horizon=1.0)

    def error(problem, X, U, F, A):
        e = np.zeros(A.shape)
        e[0, 1, 0] = 2.0
        return e

    monkeypatch.setattr(V, "_jacobian_error", error)
    v = V.validate(p)
    found = re.search(r"d xdot\[1\]/d x\[0\] = (\S+) differs from central differences (\S+) "
                      r"at t = 0 s", v.reason)
    assert not v.symbolic and v.jacobian_error == 2.0 and found
    assert abs(float(found[1]) + 4 * np.cos(1.0)) < 1e-8  # symbolic: exact
    assert abs(float(found[2]) + 4 * np.cos(1.0)) < 1e-8  # central: O(h^2)


def test_the_check_points_are_the_reference_samples_it_names():
    p = get_problem("oscillator")
    X, U, F, t = V._points(p)
    k = np.unique(np.linspace(0, p.M - 1, V.POINTS).round().astype(int))
    assert t == tuple(k * p.T) and len(t) == V.POINTS and t[0] == 0.0
    np.testing.assert_array_equal(X, p._cache.grid.ref[k])
    with pytest.raises(AttributeError):  # a validation is read-only
        V.validate(p).symbolic = False


def _batch_differs(x, u):
    return (x[1], -np.sum(x[0]) + 0.0 * u[0])  # on arrays, the sum over the batch


def _batch_fewer(x, u):
    return (x[1], -x[0] + 0.0 * u[0])[:1 if isinstance(x[0], np.ndarray) else 2]


def _batch_slightly(x, u):
    return (x[1], -x[0] * (1 + 1e-6 * isinstance(x[0], np.ndarray)) + 0.0 * u[0])


def _batch_extra(x, u):
    out = (x[1], -x[0] + 0.0 * u[0])
    return out + (x[0],) if isinstance(x[0], np.ndarray) else out  # extra on arrays only


@pytest.mark.parametrize("rhs", [_batch_differs, _batch_extra, _batch_fewer, _batch_slightly])
def test_a_batched_rhs_that_differs_from_its_points_is_not_batched(rhs):
    p = Problem("batch", (State("y"), State("v")), rhs, lambda t: (0.0,), (1.0, 0.0), T=0.1,
                horizon=1.0)
    v = V.validate(p)
    assert not v.batched and "differs from rhs on each point" in v.reason
    assert v.symbolic


def test_an_rhs_that_fails_on_arrays_is_not_batched_and_the_check_is_timed():
    def rhs(x, u):
        return (x[1], -float(np.asarray(x[0])) + 0.0 * u[0])  # float() of a batch raises

    p = Problem("floats", (State("y"), State("v")), rhs, lambda t: (0.0,), (1.0, 0.0), T=0.1,
                horizon=1.0)
    t0 = time.perf_counter()
    v = V.validate(p)
    assert not v.batched and 0 < v.seconds <= time.perf_counter() - t0


def test_an_rhs_with_another_number_of_outputs_on_symbols_is_refused_not_a_crash():
    def rhs(x, u):  # np.ndim of a CasADi symbol is 2, of a float 0
        out = (x[1], -x[0] + 0.0 * u[0])
        return out + (x[0],) if np.ndim(x[0]) else out

    p = Problem("extra", (State("y"), State("v")), rhs, lambda t: (0.0,), (1.0, 0.0), T=0.1,
                horizon=1.0)
    v = V.validate(p)
    assert not v.symbolic and "traced on CasADi symbols returns 3 values for 2 states" in v.reason


def test_an_rhs_numba_cannot_compile_is_refused_in_one_line():
    def rhs(x, u):
        return (x[1], -float(str(x[0])))  # numba has no str of a float

    p = Problem("nostr", (State("y"), State("v")), rhs, lambda t: (0.0,), (1.0, 0.0), T=0.1,
                horizon=1.0)
    with pytest.raises(ProblemError, match=r"^nostr: rhs does not compile with numba \("):
        V.check_compiled(p)


def test_an_error_is_named_by_its_first_line_without_casadis_source_location():
    assert V._first_line(RuntimeError("../casadi/core/sx.cpp:42: first\nsecond")) == "first"
    assert V._first_line(RuntimeError("")) == ""


def test_a_plugin_that_raises_keyerror_for_an_unknown_input_is_refused_in_one_line(
        outside, capsys):
    from arso_bench.cli.main import main

    assert get_problem("vdp-keyed:input1").name == "vdp"
    assert main(["evaluate", "--problem", "vdp-keyed:input9", "--operators", "ab2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["arso-bench: error: problem 'vdp-keyed' has no input 'input9' (the plugin "
                   "raised KeyError: 'input9')"]
