import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from arso_bench import performance_index, reference
from arso_bench.problems import aircraft6 as a6
from arso_bench.problems.aircraft6 import aircraft6

FD, AB2, DT = np.array([1.0]), np.array([1.5, -0.5]), np.array([0.5, 0.5])


@pytest.fixture(scope="module")
def problem():
    return aircraft6()


def eq10(x, u):
    """Eq. (10) written out again, with math on floats."""
    _, _, v, gam, alp, om = x
    return [v * math.cos(gam),
            v * math.sin(gam),
            -a6.g * math.sin(gam) - a6.drag * v**2 + a6.thrust * math.cos(alp),
            (-a6.g * math.cos(gam) + a6.lift * v**2 + a6.thrust * math.sin(alp)) / v,
            om,
            1.311 * u - 0.806 * om - 1.311 * alp]


def test_rhs_is_eq10_at_a_random_state():
    rng = np.random.default_rng(7)
    x = [rng.uniform(0, 3e4), rng.uniform(-500, 500), rng.uniform(800, 1200),
         rng.uniform(-0.2, 0.2), rng.uniform(-0.3, 0.4), rng.uniform(-1, 1)]
    u = rng.uniform(-0.2, 0.3)
    np.testing.assert_allclose(a6.rhs(x, (u,)), eq10(x, u), rtol=1e-14, atol=1e-14)


def test_alpha_loop_starts_at_rest(problem):
    xdot = a6.rhs(problem.x0, problem.control(0.0))
    assert xdot[4] == 0.0 and xdot[5] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.slow
def test_delayed_tustin_at_half_a_second_aborts_quietly(problem):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.all(np.isinf(performance_index(problem, DT)))


def test_ab2_beats_forward_difference_on_every_state(problem):
    assert np.all(performance_index(problem, AB2) < performance_index(problem, FD))


def test_reference_agrees_with_dop853(problem):
    T, M = problem.T, problem.M
    x = np.array(problem.x0)
    exact = [x]
    for k in range(M):
        # Within each interval the input comes from inside it, as the reference holds it.
        end = np.nextafter((k + 1) * T, -np.inf)
        sol = solve_ivp(lambda t, y: eq10(y, problem.control(min(t, end))[0]),
                        (k * T, (k + 1) * T), x, method="DOP853", rtol=1e-12,
                        atol=1e-12 * np.array([1e4, 1e3, 1e3, 1.0, 1.0, 1.0]))
        x = sol.y[:, -1]
        exact.append(x)
    err = np.abs(reference(problem) - np.array(exact)).max(axis=0)
    assert np.all(err < 1e-3 * performance_index(problem, FD))


def test_forward_difference_hits_the_fitted_j5_j6(problem):
    # The fit's stated residuals for J5, J6 are +0.0045 and -0.0046 in log(ours/paper).
    J = performance_index(problem, FD)
    np.testing.assert_allclose(np.log(J[4:] / [6.9e-2, 7.8e-2]), 0.0, atol=0.005)


def test_inputs_differ_and_are_smooth():
    t = np.linspace(0.0, 30.0, 3001)
    h = t[1] - t[0]
    U = [np.array([aircraft6(name).control(s)[0] for s in t]) for name in a6.INPUTS]
    for i, u in enumerate(U):
        second = np.abs(np.diff(u, 2)) / h**2
        assert second.max() < 1.0  # bounded second derivative: no jumps, no kinks
        for v in U[i + 1:]:
            assert np.abs(u - v).max() > 1e-2


def test_unknown_input_lists_the_valid_ones():
    with pytest.raises(ValueError, match="input1, input2, input3"):
        aircraft6("step")
