"""The derivative contract of the objective: aborted trials, broken symbolic paths, charges.

At an aborted trial the score is +inf and the derivatives are zero (those of the constant
PENALTY the methods see), charged as one value. At a finite trial a non-finite derivative is
a DerivativeError, and a run that meets one ends as an error with the reason. A point is
charged once, at the highest order asked of it.
"""
import dataclasses
import math
import time

import numpy as np
import pytest

from arso_bench import (Objective, ProblemError, get_optimizer, get_problem, optimize,
                        performance_index)
from arso_bench.family import get_family
from arso_bench.harness.plan import RunSpec
from arso_bench.harness.record import pack
from arso_bench.harness.store import Store
from arso_bench.objective import COUNTED_COSTS, BudgetExhausted, DerivativeError
from arso_bench.optimizer import Optimizer

# A point of aircraft6 outside the stable set, where the symbolic path (which has no abort
# bounds) gives a finite gradient of about 1e25.
ABORTED = (5.0, 4.5)


def aircraft6(N=2, budget=1000, **kwargs):
    return Objective(get_problem("aircraft6"), N, budget=budget, **kwargs)


def test_aborted_trial_has_zero_derivatives_and_costs_a_value():
    o = aircraft6()
    s, g = o.score_and_gradient(ABORTED)
    assert s == np.inf and np.array_equal(g, [0.0, 0.0])
    s, g, H = o.score_gradient_hessian((5.0, 4.4))
    assert s == np.inf and not g.any() and not H.any() and H.shape == (2, 2)
    assert o.evaluations == 2 and o.gradient_evaluations == 0


def test_finite_trial_gradient_matches_central_differences():
    o = aircraft6()
    lam, h = np.array([1.3, -0.3]), 1e-8
    s, g = o.score_and_gradient(lam)
    fd = [(o.score(lam + h * e) - o.score(lam - h * e)) / (2 * h) for e in np.eye(2)]
    np.testing.assert_allclose(g, fd, rtol=1e-5)
    assert np.isfinite(s)


def test_one_point_is_charged_once_at_its_highest_order():
    o = aircraft6(N=3)
    lam = (1.4, -0.5, 0.1)
    o.score(lam)
    assert o.evaluations == 1
    o.score_and_gradient(lam)             # the upgrade from a value to a gradient: 2 - 1
    assert o.evaluations == 2
    o.score_gradient_hessian(lam)          # and to a Hessian: (2 + 3) - 2
    assert o.evaluations == 5 == COUNTED_COSTS(3)[2]
    o.score(lam), o.score_and_gradient(lam)  # nothing new is asked of this point
    assert o.evaluations == 5 and o.gradient_evaluations == 2
    o.score_gradient_hessian((1.4, -0.5, 0.2))  # a new point pays the Hessian rate whole
    assert o.evaluations == 10


def test_a_measured_cost_model_is_charged_its_rates():
    o = aircraft6(costs=(1, 12, 14))
    o.score_and_gradient((1.4, -0.5))
    assert o.evaluations == 12
    o.score_gradient_hessian((1.4, -0.5))
    assert o.evaluations == 14
    with pytest.raises(ValueError, match="costs"):
        aircraft6(costs=(2, 3, 4))


def _math_oscillator():
    """The oscillator with a small sine term written with the math module, which the
    compiled path takes and CasADi symbols defeat (math.sin of an SX is NaN)."""
    base = get_problem("oscillator")

    def rhs(x, u):
        return (x[1], u[0] - x[0] - x[1] - 0.1 * math.sin(x[0]))

    return dataclasses.replace(base, name="oscillator-math", rhs=rhs)


@pytest.mark.slow
def test_a_broken_symbolic_path_is_an_error_not_a_zero():
    problem = _math_oscillator()
    o = Objective(problem, 2, budget=100)
    assert np.isfinite(o.score((1.0, 0.0)))
    with pytest.raises(DerivativeError, match="non-finite gradient"):
        o.score_and_gradient((1.0, 0.0))
    for name in ("lbfgsb", "nlopt-slsqp", "ipopt", "sqpmethod"):
        # The first line of defence: the load-time check refuses the method outright.
        with pytest.raises(ProblemError, match="exact gradients.*unavailable"):
            optimize(problem, name, 2, seed=0, budget=100)
        # The second: an objective built past that check ends the run as an error.
        r = get_optimizer(name).minimize(Objective(problem, 2, budget=100),
                                         rng=np.random.default_rng(0))
        assert r.status == "error" and "DerivativeError" in r.message, (name, r.message)


def test_a_repeated_value_is_charged_a_value_after_a_gradient_it_is_free():
    o = Objective(get_problem("oscillator"), 2, budget=100)
    o.vector((1.2, -0.2))
    o.vector((1.2, -0.2))
    assert o.evaluations == 2
    o.score_and_gradient((1.1, -0.1))
    paid = o.evaluations
    o.vector((1.1, -0.1))
    assert o.evaluations == paid


def test_nelder_mead_clipped_to_its_box_spends_its_budget_and_ends():
    # Its simplex is clipped to [-5, 5]^4 and revisits points: each visit is paid for.
    # Tolerances far below scipy's, so that the simplex goes on until the budget.
    r = optimize("aircraft6", "nelder-mead", 4, seed=0, budget=2000,
                 options=dict(xatol=1e-10, fatol=1e-12))
    assert r.evaluations == 2000 and r.status == "budget"


def test_the_error_names_what_was_asked():
    o = Objective(_math_oscillator(), 2, budget=100)
    with pytest.raises(DerivativeError, match="^non-finite gradient at the finite trial"):
        o.score_and_gradient((1.0, 0.0))
    with pytest.raises(DerivativeError, match="^non-finite gradient or Hessian at the finite"):
        o.score_gradient_hessian((1.0, 0.0))


def test_a_batch_past_the_budget_evaluates_what_remains_then_stops():
    o = Objective(get_problem("oscillator"), 2, budget=5)
    o.vector((1.0, 0.0)), o.vector((1.1, 0.0))
    rows = [(1.0 + 0.01 * k, -0.01 * k) for k in range(1, 6)]
    with pytest.raises(BudgetExhausted):
        o.batch(rows)
    assert o.evaluations == 5
    assert [o.was_evaluated(r) for r in rows] == [True] * 3 + [False] * 2


def test_the_last_unit_of_budget_is_spent_not_refused():
    o = Objective(get_problem("oscillator"), 2, budget=2)
    o.vector((1.0, 0.0)), o.vector((1.1, 0.0))
    assert o.evaluations == 2 and o.exhausted
    with pytest.raises(BudgetExhausted):
        o.vector((1.2, 0.0))


def test_the_trace_marks_ten_counts_per_decade_and_the_budget():
    o = Objective(get_problem("oscillator"), 2, budget=100)
    for _ in range(100):
        o.vector((1.0, 0.0))  # the first is the best: every later point is a mark's
    assert [t.evaluations for t in o.trace] == [1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 25, 32,
                                                40, 50, 63, 79, 100]


def test_default_box_and_start_and_three_costs_only():
    o = aircraft6(N=3)
    assert np.array_equal(o.bounds, [[-5.0, 5.0]] * 3) and np.array_equal(o.start, [1, 0, 0])
    assert not o.vector_rule  # the score rule unless asked
    with pytest.raises(ValueError, match="costs"):
        aircraft6(costs=(1, 2, 3, 4))
    for costs in ((1, 3, 2), (1, 2), (0, 1, 1), (2, 2, 3), (0, 0, 0)):
        with pytest.raises(ValueError, match=r"^costs must be 3 integers 1 = value"):
            aircraft6(costs=costs)
    assert aircraft6(costs=(1, 1, 1)).costs == (1, 1, 1)  # equal rates are allowed
    assert aircraft6(costs=(1, 2, 2)).costs == (1, 2, 2)
    with pytest.raises(TypeError):
        Objective(get_problem("aircraft6"), 2, 1000)  # the budget is named, never positional


@pytest.mark.parametrize("kwargs, message", [
    ({"N": 0}, "n_params"), ({"N": 1.0}, "n_params"), ({"budget": 0}, "budget"),
    ({"budget": 10.0}, "budget"), ({"bounds": [(-1.0, 1.0), (2.0, 2.0)]}, "bounds"),
    ({"bounds": [(-1.0, 1.0), (2.0, 1.0)]}, "bounds"),
    ({"bounds": [(-1.0, 1.0), (-np.inf, 2.0)]}, "bounds"), ({"start": (np.nan, 0.0)}, "start")])
def test_the_objective_refuses_what_it_cannot_measure(kwargs, message):
    with pytest.raises(ValueError, match=message):
        aircraft6(**kwargs)
    assert aircraft6(N=1, budget=1).budget == 1


def test_a_gradient_never_builds_the_hessian_it_is_not_charged_for(monkeypatch):
    from arso_bench.engine import symbolic

    def refused(*args):
        raise AssertionError("the Hessian was built for a gradient")

    o = aircraft6()
    monkeypatch.setattr(symbolic, "score_hessian", refused)
    s, g = o.score_and_gradient((1.3, -0.3))
    assert np.isfinite(s) and g.shape == (2,) and o.evaluations == 2


def test_a_trace_point_is_frozen():
    o = aircraft6()
    o.score((1.3, -0.3))
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.trace[0].score = 0.0


def test_the_vector_rule_keeps_the_score_of_its_best():
    o = aircraft6(vector_rule=True)
    s = o.score((1.3, -0.3))
    assert np.isfinite(s) and o.best_score == s == o.trace[-1].score


def test_trace_seconds_are_since_the_start_and_the_stop_is_named():
    t0 = time.perf_counter()
    o = aircraft6()
    o.score((1.3, -0.3))
    assert 0 < o.trace[-1].seconds <= time.perf_counter() - t0
    with pytest.raises(TypeError):
        o.batch([(1.2, -0.2)], lambda J: np.ones(len(J), dtype=bool))


def test_only_the_best_and_the_recent_are_evaluated_whatever_their_bytes():
    o = aircraft6()
    o.score((1.3, -0.3))
    others = [(1.2, -0.3), (1.4, -0.3), (-1.3, 0.3), (1.3, 0.3)]
    best = o.best_lambdas.tobytes()
    assert any(np.array(x).tobytes() > best for x in others)  # one sorts above the best
    assert o.was_evaluated((1.3, -0.3)) and not any(o.was_evaluated(x) for x in others)


def test_a_family_for_another_n_is_refused():
    for N, family_N in ((2, 3), (3, 2)):
        with pytest.raises(ValueError, match="family"):
            aircraft6(N=N, family=get_family("free", family_N))


def test_parameters_of_another_length_are_refused():
    o = aircraft6(N=2)
    for theta in ((1.0,), (1.0, 0.0, 0.0)):
        for ask in (o.vector, o.score, o.score_and_gradient, o.was_evaluated):
            with pytest.raises(ValueError, match="expected 2 parameters, got"):
                ask(theta)
    assert o.evaluations == 0


def test_a_batch_whose_stop_comes_before_the_budget_returns_its_rows():
    o = Objective(get_problem("oscillator"), 2, budget=5)
    rows = [(1.0 + 0.01 * k, -0.01 * k) for k in range(10)]
    J = o.batch(rows, stop=lambda J: np.arange(len(J)) == 2)  # the third trial stops it
    assert J.shape == (3, 2) and o.evaluations == 3 and not o.exhausted


def test_a_batch_of_one_is_the_value_of_one():
    o, p = Objective(get_problem("oscillator"), 2, budget=3), get_problem("oscillator")
    J = o.batch([(1.1, -0.1)])
    assert J.shape == (1, 2) and o.evaluations == 1
    np.testing.assert_array_equal(J[0], performance_index(p, np.array([1.1, -0.1])))


def test_a_batch_with_nothing_left_is_refused_and_records_nothing():
    o = Objective(get_problem("oscillator"), 2, budget=1)
    o.vector((1.0, 0.0))
    trace = list(o.trace)
    with pytest.raises(BudgetExhausted):
        o.batch([(1.1, 0.0), (1.2, 0.0)])
    assert o.evaluations == 1 and o.trace == trace and not o.was_evaluated((1.1, 0.0))


def test_derivatives_at_two_points_are_two_evaluations_in_either_order():
    a, b = np.array([1.3, -0.3]), np.array([1.2, -0.2])
    assert a.tobytes() != b.tobytes()
    for first, second in ((a, b), (b, a)):
        o = aircraft6()
        s1, g1 = o.score_and_gradient(first)
        s2, g2 = o.score_and_gradient(second)
        assert o.evaluations == 4 and o.gradient_evaluations == 2
        assert s1 != s2 and not np.array_equal(g1, g2)


def test_a_repeated_derivative_is_neither_charged_nor_counted():
    o = aircraft6()
    first = o.score_gradient_hessian((1.3, -0.3))
    again = o.score_gradient_hessian((1.3, -0.3))
    assert o.evaluations == COUNTED_COSTS(2)[2] and o.gradient_evaluations == 1
    assert all(np.array_equal(x, y) for x, y in zip(first, again))


def test_a_value_after_a_derivative_at_an_aborted_trial_is_charged():
    o = aircraft6()
    o.score_and_gradient(ABORTED)  # +inf: charged one value, no derivative computed
    assert o.evaluations == 1
    assert np.isinf(o.vector(ABORTED)).all() and o.evaluations == 2


class _NaNSearch(Optimizer):
    """A broken method: its second candidate is NaN."""

    name = "nan-search"

    def _run(self, objective, start, rng):
        objective.score(start)
        objective.score(np.full(len(start), np.nan))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_candidate_is_the_methods_fault_refused_before_its_charge(bad, tmp_path):
    theta = (1.2, bad)
    for screen in (False, True):
        o = aircraft6(screen=screen)
        for ask in (o.vector, o.score, o.score_and_gradient, o.score_gradient_hessian):
            with pytest.raises(ValueError, match=r"must be finite: .* parameters \[1.2, "):
                ask(theta)
        with pytest.raises(ValueError, match=r"must be finite: .* parameters \[1.2, "):
            o.batch([(1.5, -0.5), theta, (1.4, -0.4), (1.3, bad)])  # none runs; the first named
        assert o.evaluations == 0 and o.trace == [] and o.best_lambdas is None
    # Finite parameters whose family maps them past the largest float are refused alike.
    o = aircraft6(N=3, family=get_family("order:2", 3))  # lambda_1 = -0.5 - 2 theta
    with pytest.raises(ValueError, match=r"must be finite: .* parameters \[1e\+308\]"):
        with np.errstate(over="ignore"):
            o.score((1e308,))
    # Kept as the best so far, the NaN would have been the run's answer, and one a record
    # cannot store (JSON has no NaN): the run ends as an error saying why, its best the start.
    r = optimize("aircraft6", _NaNSearch(), 2, seed=0, budget=10)
    assert r.status == "error" and "must be finite" in r.message
    assert r.lambdas == (1.0, 0.0) and r.evaluations == 1
    record, trace = pack(RunSpec("aircraft6", "nan-search", (), 2, 0, 10), None, r.status,
                         r.message, r)
    with Store(tmp_path / "store", writable=True) as store:
        store.append(record, trace)
    assert Store(tmp_path / "store").records[0]["message"] == r.message
