"""The conformance kit every registered optimizer passes (after optuna's sampler tests).

Parametrised over the built-in optimizers (every installed one with
``ARSO_BENCH_CONFORMANCE=all``, as a plugin author runs it: ``tests/builtin.py``), so a newly
registered optimizer is tested without a line here. On the oscillator at N = 2: the budget is respected exactly, a seed fixes the result,
the start (forward difference) is improved on, a start outside the
stable set or a box far away ends the run in order with no NaN in the result, and nothing
is printed or warned. Every gradient method started next to the stability boundary of
aircraft6, where its first steps leave the stable set, backs off and recovers.
"""
import numpy as np
import pytest

from arso_bench import get_optimizer, optimize
from arso_bench.plugins import optimizers as registry

from builtin import conformance_optimizers, names_of
from commands import said
from scores import fd_score

NAMES = conformance_optimizers()
GRADIENT_NAMES = [name for name in names_of(NAMES) if get_optimizer(name).uses_gradient]

# Warnings inside a run would be contained by the base class as status "error"; outside it
# they fail the test. Either way a RuntimeWarning cannot pass unnoticed.
pytestmark = pytest.mark.filterwarnings("error")


def run(name, budget, seed=0, **kwargs):
    return optimize("oscillator", name, 2, seed=seed, budget=budget, **kwargs)


def test_registry_is_complete_and_loads():
    assert len(NAMES) >= 20
    assert {"cma-es", "differential-evolution", "lbfgsb", "powell", "cobyqa"} <= \
        set(names_of(NAMES))
    assert {"ipopt", "lbfgsb", "nlopt-lbfgs", "nlopt-slsqp", "sqpmethod"} <= set(GRADIENT_NAMES)
    assert {name: why for name, why in registry.failures().items()
            if name in names_of(NAMES)} == {}


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("budget", [7, 60])
def test_respects_the_budget(name, budget):
    r = run(name, budget)
    assert r.evaluations <= budget
    assert r.status in ("budget", "done"), r.message
    if r.status == "budget":
        assert r.evaluations == budget
    if budget == 7:
        # Every method needs more than 7 evaluations to converge on the oscillator.
        assert r.status == "budget"


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_result(name):
    first, second = run(name, 300, seed=11), run(name, 300, seed=11)
    assert first.lambdas == second.lambdas
    assert first.J == second.J
    assert first.evaluations == second.evaluations


@pytest.mark.parametrize("name", NAMES)
def test_improves_on_forward_difference(name):
    r = run(name, 1000)
    assert r.status in ("budget", "done"), r.message
    # The optimum at N = 2 is about 0.92 decades below forward difference.
    assert r.score < fd_score("oscillator") - 0.5


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("where", [dict(start=(5.0, -5.0)),
                                   dict(bounds=[(10.0, 20.0), (10.0, 20.0)])],
                         ids=["unstable-start", "far-box"])
def test_hostile_setup_ends_in_order(name, where):
    r = run(name, 200, **where)
    assert r.status in ("budget", "done"), r.message
    assert r.evaluations <= 200
    # Aborted trials score +inf; nothing in the result may be NaN.
    assert np.isfinite(r.lambdas).all() and not np.isnan(r.J).any() and not np.isnan(r.score)


@pytest.mark.parametrize("name", NAMES)
def test_silent(name, capfd):
    run(name, 100)
    out, err = capfd.readouterr()
    assert out == "" and said(err) == []


def test_gradient_methods_are_charged_for_gradients():
    r = run("nlopt-lbfgs", 1000)
    assert r.gradient_evaluations > 0
    assert r.evaluations >= 2 * r.gradient_evaluations
    assert np.isfinite(r.score)


# On aircraft6 at N = 2, (a, 0) is stable for a <= 1.42 and aborted from a = 1.43 on: the
# start scores +1.22, and the gradient there points across the boundary.
NEXT_TO_BOUNDARY = (1.42, 0.0)


@pytest.mark.parametrize("name", GRADIENT_NAMES)
def test_gradient_method_backs_off_from_the_stability_boundary(name):
    r = optimize("aircraft6", name, 2, seed=0, budget=2000, start=NEXT_TO_BOUNDARY)
    assert r.status in ("budget", "done"), r.message
    # Better than forward difference, far below the start.
    assert r.score < fd_score("aircraft6") - 0.5
