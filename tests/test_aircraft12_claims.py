"""The paper's qualitative claims on the twelfth-order model (Sec. IV, Tables 2a and 2b) that
hold on our 747 rebuild; those that do not are reported in results/REPRODUCTION.md."""
import numpy as np
import pytest

from arso_bench import get_problem, optimize, performance_index

BUDGET = 100_000


@pytest.fixture(scope="module")
def arso2():
    return optimize("aircraft12", "arso", 2, seed=1, budget=BUDGET, options=dict(F=BUDGET))


@pytest.mark.slow
def test_arso2_beats_forward_difference_and_delayed_tustin_on_every_component(arso2):
    # "the ARSO-2 results are better than the forward difference and delayed Tustin results
    # in each entry" (Table 2b; delayed Tustin at T = 0.25 s)
    p = get_problem("aircraft12")
    J = np.array(arso2.J)
    assert np.all(J < performance_index(p, np.array([1.0])))
    assert np.all(J < performance_index(p.with_T(0.25), np.array([0.5, 0.5])))


@pytest.mark.slow
def test_arso3_started_from_arso2_gives_no_improvement(arso2):
    # "A third optimization, using the results of ARSO-2 as initial conditions, was
    # attempted, but no improvement in the value of the cost function was obtained."
    arso3 = optimize("aircraft12", "arso", 3, seed=1, budget=20_000,
                     start=list(arso2.lambdas) + [0.0], options=dict(F=20_000))
    assert arso3.lambdas == tuple(arso2.lambdas) + (0.0,)
    np.testing.assert_array_equal(arso3.J, arso2.J)
