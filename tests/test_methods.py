"""Per-method checks the conformance kit cannot see: how each library meets the budget."""
import numpy as np
import pytest

from arso_bench import BudgetExhausted, Objective, get_optimizer, get_problem, optimize
from arso_bench.optimizers.casadi_methods import Point
from arso_bench.optimizers.nlopt_methods import ALGORITHMS
from arso_bench.optimizers.penalty import PENALTY


def oscillator_objective(budget):
    return Objective(get_problem("oscillator"), 2, budget=budget)


class SpentAfter:
    """An objective whose budget runs out after ``calls`` calls, counting any made after that."""

    def __init__(self, objective, calls):
        self.objective, self.calls, self.after = objective, calls, 0

    def __getattr__(self, name):
        return getattr(self.objective, name)

    def _call(self, method, lam):
        if self.calls == 0:
            self.after += 1
            raise BudgetExhausted("spent")
        self.calls -= 1
        return method(lam)

    def score(self, lam):
        return self._call(self.objective.score, lam)

    def score_and_gradient(self, lam):
        return self._call(self.objective.score_and_gradient, lam)


def test_budget_exhausted_passes_through_scipy():
    objective = oscillator_objective(5)
    with pytest.raises(BudgetExhausted):
        get_optimizer("nelder-mead")._run(objective, objective.start, np.random.default_rng(0))
    assert objective.evaluations == 5


@pytest.mark.parametrize("name", [a.name for a in ALGORITHMS])
def test_nlopt_ends_on_budget_exhausted_and_stops_charging(name):
    # CRS2 goes on calling after a forced stop: those calls must not reach the objective.
    objective = SpentAfter(oscillator_objective(1000), calls=12)
    with pytest.raises(BudgetExhausted):
        get_optimizer(name)._run(objective, objective.start, np.random.default_rng(0))
    assert objective.after == 1


def test_casadi_point_charges_a_point_once_at_its_highest_order():
    objective = oscillator_objective(100)
    point = Point(objective, 2)
    lam = np.array([1.4, -0.5])
    s, g = point.at(lam, 1)
    assert point.at(lam, 0) == (s,) and point.at(lam, 1)[0] == s
    assert objective.evaluations == 2
    s2, g2, H = point.at(lam, 2)
    # Value, gradient and Hessian of one iterate: the Hessian rate 2 + N once, not 2 + 4.
    assert objective.evaluations == 2 + 2
    np.testing.assert_array_equal(g, g2)
    assert H.shape == (2, 2) and np.all(np.linalg.eigvalsh(H) > 0)
    point.at(lam + 0.01, 0)
    assert objective.evaluations == 4 + 1


def test_casadi_point_answers_penalty_once_spent():
    objective = oscillator_objective(3)
    point = Point(objective, 2)
    point.at(np.array([1.4, -0.5]), 1)
    s, g, H = point.at(np.array([1.3, -0.4]), 2)
    assert isinstance(point.raised, BudgetExhausted)
    assert s == PENALTY and not g.any() and not H.any()
    assert point.at(np.array([1.2, -0.3]), 0) == (PENALTY,)
    assert objective.evaluations == 3


@pytest.mark.parametrize("name", ["ipopt", "sqpmethod"])
def test_casadi_methods_raise_budget_exhausted_for_the_base_class(name):
    objective = oscillator_objective(20)
    with pytest.raises(BudgetExhausted):
        get_optimizer(name)._run(objective, objective.start, np.random.default_rng(0))
    assert objective.evaluations == 20
    assert objective.gradient_evaluations > 0


def test_sqpmethod_ended_by_a_step_of_its_own_is_done_not_an_error():
    # max_iter_eig = 1: the convexification's eigenvalue iteration fails at the first
    # Hessian that is not diagonal, and CasADi's sqpmethod returns with no status string.
    r = optimize("oscillator", "sqpmethod", 3, seed=0, budget=2000, options=dict(max_iter_eig=1))
    assert r.status == "done" and r.evaluations < 20
    assert r.message.startswith("sqpmethod: ended without a return status: a step of its own")
    r = optimize("oscillator", "sqpmethod", 3, seed=0, budget=2000)
    assert r.message == "sqpmethod: Solve_Succeeded" and r.evaluations > 20


def test_sqpmethod_gives_casadi_its_eigenvalue_iterations():
    options = get_optimizer("sqpmethod").solver_options()
    assert options["max_iter_eig"] == 1000 and options["convexify_strategy"] == "eigen-reflect"
    assert get_optimizer("sqpmethod", max_iter_eig=50).solver_options()["max_iter_eig"] == 50


@pytest.mark.slow
def test_sqpmethod_at_n8_outlives_casadis_200_eigenvalue_iterations():
    """The first instance of the standard-quick store that ended without a status: with
    CasADi's 200 iterations sqpmethod stops after about 150 evaluations at -1.2; with ours
    it runs to its budget, well below."""
    from arso_bench import get_family, get_problem
    from arso_bench.harness.instances import instance_start

    p = get_problem("twolink-arm:input1")
    start = instance_start(p, get_family("consistent", 8), 1450628632)
    runs = {m: optimize(p, "sqpmethod", 8, seed=0, budget=800, start=start,
                        family="consistent", options=dict(max_iter_eig=m)) for m in (200, 1000)}
    assert runs[200].message.startswith("sqpmethod: ended without a return status")
    assert runs[200].evaluations < 400
    assert runs[1000].status == "budget" and runs[1000].score < runs[200].score - 0.5


class Bowl:
    """score = |lambda|^2 for 3000 calls: what Schumer-Steiglitz sees of an objective."""

    def __init__(self):
        self.calls, self.best = 0, np.inf

    def score(self, lam):
        self.calls += 1
        if self.calls > 3000:
            raise BudgetExhausted("bowl")
        self.best = min(self.best, float(np.sum(np.square(lam))))
        return float(np.sum(np.square(lam)))


def test_schumer_steiglitz_adapts_its_step_on_a_bowl():
    # With its initial step of 0.1 held fixed it could not come closer than about 0.05.
    bowl = Bowl()
    with pytest.raises(BudgetExhausted):
        get_optimizer("schumer-steiglitz", s_min=1e-12)._run(
            bowl, np.array([1.0, 0.0]), np.random.default_rng(0))
    assert np.sqrt(bowl.best) < 1e-3


def test_nlopt_local_methods_stop_at_the_tutorials_tolerance_and_global_ones_never():
    """xtol_rel = 1e-4 for the local methods, none for the global ones; with it off, COBYLA
    shrinks its trust region until its next point is NaN (cstr at N = 2): the method's end,
    not an error."""
    from arso_bench import J_scale, get_optimizer, get_problem, optimize, performance_index, score

    tolerances = {name: get_optimizer(name).options["xtol_rel"] for name in (
        "nlopt-bobyqa", "nlopt-cobyla", "nlopt-slsqp", "nlopt-lbfgs", "nlopt-direct-l",
        "nlopt-crs2-lm")}
    assert tolerances == {"nlopt-bobyqa": 1e-4, "nlopt-cobyla": 1e-4, "nlopt-slsqp": 1e-4,
                          "nlopt-lbfgs": 1e-4, "nlopt-direct-l": 0.0, "nlopt-crs2-lm": 0.0}
    assert {k: v for k, v in get_optimizer("nlopt-bobyqa").options.items()
            if "tol" in k and k != "xtol_rel"} == dict(xtol_abs=0.0, ftol_rel=0.0, ftol_abs=0.0)
    r = optimize("cstr", "nlopt-cobyla", 2, seed=0, budget=10_000, options=dict(xtol_rel=0.0))
    assert (r.status, r.message) == ("done", "NLopt proposed a non-finite point (roundoff)")
    cstr = get_problem("cstr")
    ab2 = score(performance_index(cstr, np.array([1.5, -0.5])), J_scale(cstr))
    assert r.evaluations < 10_000 and np.isfinite(r.lambdas).all() and r.score < ab2
    tight = optimize("oscillator", "nlopt-bobyqa", 2, seed=0, budget=10_000,
                     options=dict(xtol_rel=1e-10))
    default = optimize("oscillator", "nlopt-bobyqa", 2, seed=0, budget=10_000)
    assert default.message == "NLopt XTOL_REACHED" and default.evaluations < tight.evaluations


def test_scipy_and_ipopt_stop_by_their_authors_tests():
    from arso_bench.optimizers.casadi_methods import Ipopt
    from arso_bench.optimizers.nelder_mead import NelderMead

    assert (NelderMead.defaults["xatol"], NelderMead.defaults["fatol"]) == (1e-4, 1e-4)
    assert (Ipopt.defaults["tol"], Ipopt.defaults["acceptable_tol"]) == (1e-8, 1e-6)


def test_cma_es_restarts_spend_the_budget_and_choices_are_checked():
    from arso_bench import OptionError, optimize

    single = optimize("oscillator", "cma-es", 2, seed=0, budget=3000)
    assert single.status == "done" and single.evaluations < 3000
    for restarts in ("ipop", "bipop"):
        r = optimize("oscillator", "cma-es", 2, seed=0, budget=3000,
                     options=dict(restarts=restarts))
        assert r.status == "budget" and r.evaluations == 3000
        assert r.score <= single.score + 1e-6
    with pytest.raises(OptionError, match="restarts"):
        get_optimizer("cma-es", restarts="sometimes")
    with pytest.raises(OptionError, match="qpsol"):
        get_optimizer("sqpmethod", qpsol="osqp")
