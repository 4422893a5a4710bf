"""What the tests that say "improves on forward difference" measure against."""
import numpy as np

from arso_bench import J_scale, get_problem, performance_index, score


def fd_score(problem) -> float:
    """Forward difference's score on ``problem`` (a name or a Problem): the score's zero is
    each state's signal, not forward difference, so an improvement on it is below this."""
    p = get_problem(problem) if isinstance(problem, str) else problem
    return float(score(performance_index(p, np.array([1.0])), J_scale(p)))
