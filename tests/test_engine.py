"""The engine: operators, the three evaluation paths, the reference, aborts."""
import enum
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from arso_bench import (OPERATORS, Problem, State, adams_bashforth, get_problem,
                        performance_index, reference, simulate)
from arso_bench.engine.naive import naive_J
from arso_bench.engine.simulation import grid
from arso_bench.engine.symbolic import J_function
from arso_bench.engine.trajectory import run
from arso_bench.problems import oscillator as osc


@pytest.mark.parametrize("k", range(1, 7))
def test_adams_bashforth_order_conditions(k):
    lam = np.array(adams_bashforth(k))
    j = np.arange(k)
    for r in range(k):
        terms = lam * (-j) ** r
        # rounding of the sum itself is bounded by a few ulps of its largest terms
        assert np.sum(terms) == pytest.approx(1 / (r + 1), rel=0, abs=1e-15 * np.abs(terms).sum() * k)


def test_named_coefficients():
    assert OPERATORS["ab2"].lambdas == (1.5, -0.5)
    assert OPERATORS["fd"].lambdas == (1.0,)
    assert OPERATORS["delayed-tustin"].lambdas == (0.5, 0.5)
    assert OPERATORS["milne-reynolds"].evals_per_step == 2
    assert OPERATORS["rk4"].evals_per_step == 4


def _flat_start_oscillator(T):
    """The oscillator under an input flat to third order at t = 0, with a fine reference.

    Derivatives before k = 0 are taken equal to xdot(0); that start is exact to O(T^4) only
    when the solution is that flat at t = 0, so only then does AB-k show its order k <= 4.
    """
    return Problem("oscillator-flat", get_problem("oscillator").states, osc.rhs,
                   lambda t: ((1 - np.cos(0.5 * t)) ** 2,), (0.0, 0.0), T=T, horizon=12.0,
                   ref_substeps=int(round(T / 0.0005)))


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_observed_order_of_adams_bashforth(k):
    lam = np.array(adams_bashforth(k))
    coarse = performance_index(_flat_start_oscillator(0.1), lam)
    fine = performance_index(_flat_start_oscillator(0.05), lam)
    ratio = coarse[0] / fine[0]
    assert 0.8 * 2**k < ratio < 1.25 * 2**k, ratio


def test_forward_difference_is_explicit_euler():
    p = get_problem("oscillator")
    g = grid(p)
    x = np.array(p.x0)
    X = [x]
    for k in range(p.M):
        x = x + p.T * np.array(osc.rhs(x, g.U[k]))
        X.append(x)
    np.testing.assert_array_equal(simulate(p, [1.0]), np.array(X))


@pytest.mark.parametrize("N", [1, 3, 4])
def test_the_naive_loop_agrees_with_the_kernel_at_every_history_length(N):
    p = get_problem("aircraft6")
    lam = np.array(adams_bashforth(N))
    np.testing.assert_allclose(naive_J(p, lam), performance_index(p, lam), rtol=1e-10, atol=0)
    # and the trajectory kernel's run scores what the J kernel does (+inf if it aborts)
    np.testing.assert_allclose(run(p, lam).J, performance_index(p, lam), rtol=1e-12, atol=0)


@pytest.mark.parametrize("name", ["oscillator", "aircraft6"])
def test_three_paths_agree(name):
    p = get_problem(name)
    rng = np.random.default_rng(1)
    lams = np.array([1.5, -0.5]) + 0.05 * rng.standard_normal((8, 2))
    compiled = np.array([performance_index(p, lam) for lam in lams])
    batched = performance_index(p, lams)
    symbolic = np.array([np.array(J_function(p, 2)(lam)).ravel() for lam in lams])
    naive = np.array([naive_J(p, lam) for lam in lams])
    assert np.isfinite(compiled).all()
    np.testing.assert_allclose(batched, compiled, rtol=1e-10, atol=0)
    np.testing.assert_allclose(symbolic, compiled, rtol=1e-10, atol=0)
    np.testing.assert_allclose(naive, compiled, rtol=1e-10, atol=0)


def test_reference_against_dop853():
    p = get_problem("oscillator")
    ref = reference(p)
    x, exact = np.array(p.x0), [np.array(p.x0)]
    for k in range(p.M):  # interval by interval, as the reference holds the input inside each
        sol = solve_ivp(lambda t, y: osc.rhs(y, osc.control(t)), (k * p.T, (k + 1) * p.T), x,
                        method="DOP853", rtol=1e-12, atol=1e-14)
        x = sol.y[:, -1]
        exact.append(x)
    error = np.sqrt(np.mean((ref - np.array(exact))[1:] ** 2, axis=0))
    best_operator_J = min(performance_index(p, np.array(adams_bashforth(k))).min() for k in (1, 2, 3))
    assert error.max() < 1e-6
    assert error.max() < 1e-4 * best_operator_J


def test_diverging_operator_is_aborted_quietly():
    p = get_problem("oscillator")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        J = performance_index(p, [5.0, -5.0])
        Jb = performance_index(p, np.array([[5.0, -5.0], [1e300, 1e300], [1.5, -0.5]]))
        X = simulate(p, [5.0, -5.0])
    assert np.isinf(J).all()
    assert np.isinf(Jb[:2]).all() and np.isfinite(Jb[2]).all()
    assert np.isnan(X[-1]).all() and np.isfinite(X[0]).all()


def test_simulation_functions_share_one_grid_and_one_definition_of_J():
    p = get_problem("oscillator")
    g = grid(p)
    assert grid(p) is g
    with pytest.raises(AttributeError, match="cannot assign"):  # frozen: shared by every caller
        g.U = g.U[:1]
    np.testing.assert_array_equal(g.U, p.sample_control(np.arange(p.M) * p.T))
    np.testing.assert_array_equal(g.x0, p.x0)
    lo, hi = p.limits
    np.testing.assert_array_equal(g.lo, lo)
    np.testing.assert_array_equal(g.hi, hi)
    ref = reference(p)
    assert ref.shape == (p.M + 1, p.n) and not ref.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        ref[0, 0] = 1.0
    # J_i: the rms over samples 1..M of the run's distance to the reference.
    lams = np.array([[1.5, -0.5], [1.2, -0.2]])
    for lam in lams:
        X = simulate(p, lam)
        assert X.shape == (p.M + 1, p.n)
        J = performance_index(p, lam)
        assert J.shape == (p.n,)
        np.testing.assert_allclose(J, np.sqrt(np.mean((X[1:] - ref[1:]) ** 2, axis=0)),
                                   rtol=1e-12)
    assert performance_index(p, lams).shape == (2, p.n)
    with pytest.raises(ValueError, match=r"^simulate takes one candidate, lambdas of shape "
                       r"\(N,\)$"):
        simulate(p, lams)
    for call in (lambda: reference(3.0), lambda: simulate([], [1.0]),
                 lambda: performance_index(None, [1.0])):
        with pytest.raises(TypeError, match=r"^problem must be a Problem or a registered "
                           r"name, got (float|list|NoneType)$"):
            call()


def test_operator_J_runs_at_the_operators_period_else_the_problems_or_the_one_asked():
    from arso_bench.engine.evaluate import at_period, operator_J
    from arso_bench.engine.realtime import realtime_J
    from arso_bench.engine.steppers import milne_reynolds, rk4_at_T
    from arso_bench.operators import Operator

    p = get_problem("oscillator")
    assert at_period(p, None) is p and at_period(p, p.T) is p
    half = at_period(p, p.T / 2)
    assert half.T == p.T / 2 and at_period(p, p.T / 2) is half
    assert at_period(p, 2 * p.T).T == 2 * p.T
    ab2 = OPERATORS["ab2"]
    np.testing.assert_array_equal(operator_J(p, ab2), performance_index(p, [1.5, -0.5]))
    np.testing.assert_array_equal(operator_J(p, ab2, p.T / 2),
                                  performance_index(half, [1.5, -0.5]))
    slow = Operator("ab2-at-half-T", (1.5, -0.5), T=p.T / 2)
    np.testing.assert_array_equal(operator_J(p, slow), performance_index(half, [1.5, -0.5]))
    np.testing.assert_array_equal(operator_J(p, slow, p.T),
                                  performance_index(p, [1.5, -0.5]))
    np.testing.assert_array_equal(operator_J(p, OPERATORS["rk4"]), rk4_at_T(p))
    np.testing.assert_array_equal(operator_J(p, OPERATORS["milne-reynolds"], p.T / 2),
                                  milne_reynolds(half))
    np.testing.assert_array_equal(operator_J(p, Operator("rtpc-2", None)), realtime_J(p, "rtpc-2"))


class _Gain(enum.Enum):  # a value numba compiles and the cache's digest cannot represent
    K = 2.0


def _enum_spring(x, u):
    return (x[1], -_Gain.K.value * x[0] - 0.4 * x[1] + u[0])


def _spring(x, u):  # built by this test only, so not yet built in this process
    return (x[1], -2.0 * x[0] - 0.4 * x[1] + u[0])


def test_kernels_are_cached_under_their_digest_or_without_one_built_in_memory(tmp_path,
                                                                             monkeypatch):
    from arso_bench.engine import compiled

    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("ARSO_BENCH_CACHE", raising=False)
    p = get_problem("oscillator")
    k = compiled.kernels(_spring, p.n)
    assert k.cached and [f.name for f in (tmp_path / "kernels").glob("k*.py")] == [f"k{k.key}.py"]
    spring = Problem("enum-spring", p.states, _enum_spring, p.control, (0.0, 0.0), T=0.5,
                     horizon=10.0)
    k = compiled.kernels(spring.rhs, spring.n)
    assert not k.cached and k.key is None
    np.testing.assert_allclose(performance_index(spring, [1.5, -0.5]), naive_J(spring, [1.5, -0.5]),
                               rtol=1e-12)


def _pendulum(x, u):
    return (x[1], -np.sin(x[0]) - 0.2 * x[1] + np.exp(-x[0] * x[0]) * u[0])


def test_symbolic_path_takes_numpy_ufuncs_silently_and_scores_as_the_index():
    from arso_bench.engine.symbolic import score_gradient, score_hessian
    from arso_bench.scoring import score

    p = Problem("pendulum", (State("a"), State("w")), _pendulum, lambda t: (np.sin(t),),
                x0=(0.5, 0.0), T=0.25, horizon=5.0)
    lam, scale = np.array([1.4, -0.4]), np.array([0.03, 0.7])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy on SX must not take casadi's legacy path
        J = np.array(J_function(p, 2)(lam)).ravel()
        s_grad = float(score_gradient(p, 2, scale)(lam)[0])
        s_hess = float(score_hessian(p, 2, scale)(lam)[0])
    np.testing.assert_allclose(J, performance_index(p, lam), rtol=1e-10)
    assert s_grad == pytest.approx(score(performance_index(p, lam), scale), rel=1e-10)
    assert s_hess == pytest.approx(s_grad, rel=1e-14)
