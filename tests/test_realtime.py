"""The real-time classics: their orders, their real-time property, their runs on a problem."""
import dataclasses
from fractions import Fraction as Fr

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from arso_bench.cli.main import main
from arso_bench.engine.evaluate import operator_J
from arso_bench import Problem, State
from arso_bench.engine.realtime import METHODS, RK4_HELD, realtime_J, trajectory
from arso_bench.engine.simulation import grid
from arso_bench.registry import get_problem
from arso_bench.operators import get_operator


def solve(method, f, u, x0, T, t_end, past=None):
    """x(t_end) by ``method`` with the input u(t); the history before 0 is xdot(0), the
    module's rest start, or f(past(-jT), u(-jT)) given the solution ``past``."""
    x = np.array([x0], float)
    F = [np.asarray(f(x, u(0.0)))] * method.memory if past is None else \
        [np.asarray(f(np.array([past(-j * T)]), u(-j * T))) for j in range(method.memory)]
    for k in range(int(round(t_end / T))):
        t = k * T
        x = method.step(f, x, F, T, [u(t + c * T) for c in method.offsets])
        F = [np.asarray(f(x, u(t + T)))] + F[:-1]
    return x[0]


def linear(x, u):
    return -2.0 * x + u


def nonlinear(x, u):
    return -x * x * x + u


def observed_order(method, f, u, exact, past=None):
    errors = [abs(solve(method, f, u, 0.5, T, 2.0, past) - exact)
              for T in (0.05, 0.025, 0.0125)]
    return np.log2(errors[1] / errors[2])


def u_smooth(t):
    return np.sin(3.0 * t) + 0.5 * t


def exact(f, t_end, x0=0.5):
    """x(t_end) of x' = f(x, u_smooth(t)), x(0) = x0, by scipy's DOP853 at rtol 1e-13: an
    exact solution independent of the methods under test (t_end < 0 runs backwards)."""
    return solve_ivp(lambda t, x: f(x, u_smooth(t)), (0.0, t_end), [x0], method="DOP853",
                     rtol=1e-13, atol=1e-15).y[0, -1]


def fine(f):
    return exact(f, 2.0)


@pytest.mark.parametrize("name, p_linear, p_nonlinear", [
    ("rtrk-2", 2, 2), ("rtrk-3", 3, 3), ("rtrk-4", 4, 3), ("rtpc-2", 2, 2), ("rk4-stage-u", 4, 4)])
def test_observed_orders(name, p_linear, p_nonlinear):
    m = METHODS[name]
    assert observed_order(m, linear, u_smooth, fine(linear)) == pytest.approx(p_linear, abs=0.2)
    # Nonlinear: the local error of one step of x' = x^2, x(0) = 1 (x = 1 / (1 - t)) is
    # O(T^(p+1)); its asymptotics are cleaner than the global error's.
    local = [abs(m.step(lambda x, u: x * x, np.ones(1), [np.ones(1)] * m.memory, T,
                        [0.0] * len(m.offsets))[0] - 1 / (1 - T)) for T in (0.02, 0.01)]
    if m.memory == 1:
        assert np.log2(local[0] / local[1]) == pytest.approx(p_nonlinear + 1, abs=0.1)
    assert observed_order(m, nonlinear, u_smooth, fine(nonlinear)) >= p_nonlinear - 0.25


def series_step_error(step, memory: int, terms: int = 16) -> list[Fr]:
    """x(k+1) - exp(q) as a power series in q = mu T, exactly, for x' = mu x from the exact
    history x(k - j) = exp(-j q): the local error of ``step(f, F)``, written with the
    published rationals, where f multiplies a series by q."""
    def mul(a, b):
        return [sum(a[i] * b[n - i] for i in range(n + 1)) for n in range(terms)]

    def exp(c):
        out, fact = [], 1
        for n in range(terms):
            out.append(Fr(c) ** n / fact)
            fact *= n + 1
        return out
    q = [Fr(0), Fr(1)] + [Fr(0)] * (terms - 2)
    f = lambda x: mul(q, x)  # noqa: E731
    lin = lambda *pairs: [sum(c * v[n] for c, v in pairs) for n in range(terms)]  # noqa: E731
    one = exp(0)
    F = [f(exp(-j)) for j in range(memory)]
    return lin((1, step(f, F, one, lin)), (-1, exp(1)))


# Howe's rtam-4 and rtpc-233 with his rationals, on series (see series_step_error).
def rtam4_series(f, F, one, lin):
    half = lin((1, one), (Fr(297, 384), F[0]), (Fr(-187, 384), F[1]), (Fr(107, 384), F[2]),
               (Fr(-25, 384), F[3]))
    return lin((1, one), (Fr(36, 30), f(half)), (Fr(-10, 30), F[0]), (Fr(5, 30), F[1]),
               (Fr(-1, 30), F[2]))


def rtpc233_series(f, F, one, lin):
    third = lin((1, one), (Fr(7, 18), F[0]), (Fr(-1, 18), F[1]))
    two_thirds = lin((1, one), (Fr(39, 54), f(third)), (Fr(-4, 54), F[0]), (Fr(1, 54), F[1]))
    return lin((1, one), (Fr(1, 4), F[0]), (Fr(3, 4), f(two_thirds)))


def rtpc2_series(f, F, one, lin):
    return lin((1, one), (1, f(lin((1, one), (Fr(5, 8), F[0]), (Fr(-1, 8), F[1])))))


@pytest.mark.parametrize("name, series, order, leading", [
    ("rtam-4", rtam4_series, 4, Fr(-59, 2880)), ("rtpc-233", rtpc233_series, 3, Fr(-1, 216)),
    ("rtpc-2", rtpc2_series, 2, Fr(-1, 24))])
def test_howe_predictor_correctors_order_and_leading_root_error(name, series, order, leading):
    from arso_bench.analysis.dynamic_errors import asymptotes, method

    m = METHODS[name]
    e = series_step_error(series, m.memory)
    # Local error L q^(p+1) from the exact history; the principal root of the method is then
    # exp(q) (1 + L q^(p+1) + ...), so its fractional root error is L (mu T)^p.
    assert e[:order + 1] == [0] * (order + 1) and e[order + 1] == leading
    a = asymptotes(method(name))["root"]
    assert a.k == order and a.c == pytest.approx(float(leading), rel=1e-7)
    # The module's floats are these rationals: x' = q x from the exact history, one step.
    q = 0.1
    x1 = m.step(lambda x, u: q * x, np.ones(1), [np.full(1, q * np.exp(-j * q))
                                                 for j in range(m.memory)], 1.0,
                [0.0] * len(m.offsets))[0]
    assert x1 - np.exp(q) == pytest.approx(sum(float(c) * q ** n for n, c in enumerate(e)),
                                           rel=1e-6)


# From rest (history xdot(0), the module's convention) on a problem that is not at rest, the
# start-up error is O(T^2), which bounds the global order at 2 (rtpc-233's small start-up
# term is not yet asymptotic at these T: 2.8).
@pytest.mark.parametrize("name, order, from_rest", [
    ("rtpc-2", 2, 2), ("rtam-4", 4, 2), ("rtpc-233", 3, None)])
def test_multistep_orders_from_an_exact_start_and_from_rest(name, order, from_rest):
    m = METHODS[name]
    # Local error of one step of x' = x^2 (x = 1 / (1 - t)) from its exact history.
    local = [abs(m.step(lambda x, u: x * x, np.ones(1),
                        [np.full(1, 1 / (1 + j * T) ** 2) for j in range(m.memory)], T,
                        [0.0] * len(m.offsets))[0] - 1 / (1 - T)) for T in (0.02, 0.01)]
    assert np.log2(local[0] / local[1]) == pytest.approx(order + 1, abs=0.15)
    # Global order on x' = -2 x + u from the exact history (the solution before 0 by DOP853,
    # backwards): the method's order.
    def past(t):
        return exact(linear, t) if t < 0 else 0.5
    x_end = fine(linear)
    assert observed_order(m, linear, u_smooth, x_end, past) == pytest.approx(order, abs=0.2)
    if from_rest is not None:
        assert observed_order(m, linear, u_smooth, x_end) == pytest.approx(from_rest, abs=0.2)


def test_rtrk4_tableau_meets_the_linear_order_4_conditions_exactly():
    c = [Fr(0), Fr(1, 4), Fr(1, 2), Fr(3, 4)]
    A = [[0, 0, 0, 0], [Fr(1, 4), 0, 0, 0], [0, Fr(1, 2), 0, 0], [0, Fr(1, 4), Fr(1, 2), 0]]
    b = [Fr(0), Fr(2, 3), Fr(-1, 3), Fr(2, 3)]
    Av = lambda v: [sum(A[i][j] * v[j] for j in range(4)) for i in range(4)]  # noqa: E731
    dot = lambda v: sum(bi * vi for bi, vi in zip(b, v))  # noqa: E731
    assert [dot([ci ** l for ci in c]) for l in range(4)] == [1, Fr(1, 2), Fr(1, 3), Fr(1, 4)]
    assert [sum(r) for r in A] == c
    Ac = Av(c)
    assert (dot(Ac), dot(Av([ci ** 2 for ci in c])), dot(Av(Ac))) == \
        (Fr(1, 6), Fr(1, 12), Fr(1, 24))
    assert dot([ci * a for ci, a in zip(c, Ac)]) == Fr(13, 96)  # 1/8 would be order 4
    # The float tableau in the module is this one: one step of x' = 1 with x0 = 0 integrates
    # the input u(t) = t^3 exactly, and x' = x gives R(q) = 1 + q + q^2/2 + q^3/6 + q^4/24.
    m = METHODS["rtrk-4"]
    assert m.step(lambda x, u: u, np.zeros(1), [np.zeros(1)], 1.0,
                  [c_ ** 3 for c_ in m.offsets])[0] == pytest.approx(0.25, abs=1e-15)
    q = 0.3
    assert m.step(lambda x, u: q * x, np.ones(1), [np.full(1, q)], 1.0, [0] * 4)[0] == \
        pytest.approx(1 + q + q * q / 2 + q ** 3 / 6 + q ** 4 / 24, abs=1e-15)


def test_real_time_methods_use_only_inputs_available_in_time():
    for name, m in METHODS.items():
        assert list(m.offsets) == sorted(m.offsets)
        assert (max(m.offsets) < 1.0) == (name != "rk4-stage-u")
    assert {n: m.evals for n, m in METHODS.items()} == {
        "rtrk-2": 2, "rtrk-3": 3, "rtrk-4": 4, "rtpc-2": 2, "rtam-4": 2, "rtpc-233": 3,
        "rk4-stage-u": 4}
    assert all(get_operator(n).evals_per_step == m.evals for n, m in METHODS.items())
    assert RK4_HELD.evals == get_operator("rk4").evals_per_step == 4 and RK4_HELD.memory == 1
    # A Runge-Kutta method's first stage is xdot(k), at t_k: its first offset is 0.
    assert all(METHODS[n].offsets[0] == 0 for n in ("rtrk-2", "rtrk-3", "rtrk-4", "rk4-stage-u"))
    with pytest.raises(dataclasses.FrozenInstanceError):  # shared tables: read-only
        METHODS["rtrk-2"].evals = 1
    # The history each step reads: one derivative for Runge-Kutta, the predictors' for the rest.
    assert {n: m.memory for n, m in METHODS.items()} == {
        "rtrk-2": 1, "rtrk-3": 1, "rtrk-4": 1, "rtpc-2": 2, "rtam-4": 4, "rtpc-233": 2,
        "rk4-stage-u": 1}


def _staircase(t):
    return (np.floor(t / 0.5),)  # u = k on [kT, (k+1)T), T = 0.5: jumps on the grid


def test_a_stage_at_the_end_of_the_step_sees_the_input_just_before_the_jump():
    # x' = u: rk4-stage-u's last stage is at t_k + T, the next grid point; it must read u = k,
    # not u = k + 1, as the reference does, so every step adds exactly T k.
    p = Problem("stairs", (State("x"),), lambda x, u: (0.0 * x[0] + u[0],), _staircase,
                x0=(0.0,), T=0.5, horizon=5.0)
    X = trajectory(p, METHODS["rk4-stage-u"])[:, 0]
    np.testing.assert_allclose(X, 0.5 * np.cumsum(np.r_[0.0, np.arange(p.M)]), rtol=0, atol=1e-14)


def test_rtrk2_on_a_problem_matches_a_loop_written_out():
    problem = get_problem("oscillator")
    g, T = grid(problem), problem.T
    f = problem.rhs
    x, X = np.array(problem.x0, float), []
    for k in range(problem.M):
        t = k * T
        u0 = problem.sample_control(np.array([t]))[0]
        uh = problem.sample_control(np.array([t + T / 2]))[0]
        x = x + T * np.array(f(x + T / 2 * np.array(f(x, u0)), uh))
        X.append(x)
    J = np.sqrt(np.mean((np.array(X) - g.ref[1:]) ** 2, axis=0))
    assert np.allclose(realtime_J(problem, "rtrk-2"), J, rtol=1e-12, atol=0)
    assert np.array_equal(operator_J(problem, get_operator("rtrk-2")),
                          realtime_J(problem, "rtrk-2"))


def test_stage_inputs_beat_the_held_input_on_aircraft6():
    problem = get_problem("aircraft6")
    held, staged = operator_J(problem, get_operator("rk4")), realtime_J(problem, "rk4-stage-u")
    assert np.all(staged < held / 10)


def test_evaluate_lists_them(capsys):
    assert main(["evaluate", "--problem", "oscillator", "--operators", "rtrk-3,rtpc-2"]) == 0
    out = capsys.readouterr().out
    assert "rtrk-3 T=0.5" in out and "rtpc-2 T=0.5" in out
    rate = next(line for line in out.splitlines() if line.startswith("derivative evals / s"))
    assert rate.split()[4:6] == ["6", "4"]  # 3 and 2 evaluations per step at T = 0.5 s


def test_the_reference_stays_finer_than_any_operator_at_a_short_period():
    p = get_problem("vanderpol")  # T = 0.1, reference RK4 at T / 10
    assert [p.with_T(T).ref_substeps for T in (0.2, 0.1, 0.025, 0.01, 0.005)] == \
        [20, 10, 10, 10, 10]
    # With one sub-step per period (the former rule at T = 0.01) the reference would be the
    # stage-time RK4 itself and score it exact; at T / 10 it scores RK4's real error, ~T^4.
    J = [operator_J(p.with_T(T), get_operator("rk4-stage-u")).max() for T in (0.01, 0.005)]
    assert J[0] > 1e-9 and np.log2(J[0] / J[1]) == pytest.approx(4, abs=0.3)
