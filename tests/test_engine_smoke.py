import numpy as np

from arso_bench import adams_bashforth, performance_index
from arso_bench.registry import get_problem


def test_oscillator_three_operators_ordered():
    p = get_problem("oscillator")
    J = [performance_index(p, np.array(adams_bashforth(k))) for k in (1, 2, 3)]
    assert np.all(J[1] < J[0]) and np.all(J[2] < J[1])
