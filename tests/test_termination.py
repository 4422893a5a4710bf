"""Why a run ended: a method that stops by itself says why, in its own words, and the report
counts the reasons, so that a converged method and one that gave up are told apart."""
import pytest

from arso_bench.registry import get_problem
from arso_bench.objective import Objective
from arso_bench.api import optimize
from arso_bench.optimizer import Optimizer, Termination
from arso_bench.report.build import _endings


class Quits(Optimizer):
    name = "quits"
    defaults = dict(report="evaluated")

    def _run(self, objective, start, rng):
        objective.score(start)
        answer = start if self.options["report"] == "evaluated" else start + 1.0
        raise Termination("gave up after one look", answer)


def test_termination_ends_done_with_the_reason():
    p = get_problem("oscillator")
    r = Quits().minimize(Objective(p, 2, budget=10))
    assert (r.status, r.message, r.evaluations) == ("done", "gave up after one look", 1)
    # The answer of a Termination is checked as a returned one is.
    r = Quits(report="never").minimize(Objective(p, 2, budget=10))
    assert (r.status, r.message) == ("error", "the method reported lambdas it never evaluated")


@pytest.mark.parametrize("problem, name, says", [
    ("oscillator", "nelder-mead", "Optimization terminated successfully."),
    ("oscillator", "nlopt-bobyqa", "NLopt XTOL_REACHED"),
    ("oscillator", "lbfgsb", "CONVERGENCE"),
    ("oscillator", "ipopt", "ipopt: Solve_Succeeded"),
    ("oscillator", "schumer-steiglitz", "step size below s_min = 0.1"),
    ("oscillator", "cma-es", "cma stop: tol")])
def test_built_in_methods_say_why_they_stopped(problem, name, says):
    options = {"s_min": 0.1} if name == "schumer-steiglitz" else {}
    r = optimize(problem, name, 2, seed=0, budget=5000, options=options)
    assert r.status == "done" and says in r.message, r.message


def test_the_report_counts_reasons_of_done_runs_only():
    records = [{"optimizer": "a", "options": {}, "status": s, "message": m, "family": "free"}
               for s, m in [("done", "XTOL"), ("done", "XTOL"), ("done", "FAILURE"),
                            ("budget", ""), ("error", "boom"), ("done", "")]]
    text = _endings(records)
    assert "| a | 2 | XTOL |" in text and "| a | 1 | FAILURE |" in text
    assert "boom" not in text and text.count("\n| a |") == 2
    assert _endings(records[3:5]) == ""
