"""The public API: names accepted where a problem is taken, bounds honoured, a success flag,
the score and the success rule exported, and option names that do not clash."""
import numpy as np
import pytest

import arso_bench
from arso_bench import (OptionError, Result, get_optimizer, get_problem, optimize,
                        performance_index, reference, simulate)
from arso_bench.harness.plan import plan
from scores import fd_score


def test_public_functions_take_a_problem_name():
    p = get_problem("oscillator")
    assert np.array_equal(performance_index("oscillator", [1.0]), performance_index(p, [1.0]))
    assert np.array_equal(simulate("oscillator", [1.5, -0.5]), simulate(p, [1.5, -0.5]))
    assert np.array_equal(reference("oscillator"), reference(p))


def test_anything_else_is_refused_in_one_line():
    with pytest.raises(TypeError, match="a Problem or a registered name, got int"):
        performance_index(3, [1.0])


def test_nelder_mead_stays_in_its_bounds():
    box = [(0.0, 1.5), (-1.0, 0.5)]
    r = optimize("oscillator", "nelder-mead", 2, seed=0, budget=300, start=(9.0, 9.0),
                 bounds=box)
    lam = np.array(r.lambdas)
    assert np.all(lam >= [0.0, -1.0]) and np.all(lam <= [1.5, 0.5])
    assert r.success and r.score < fd_score("oscillator") - 0.5  # clipped, still improves


def _result(status, score):
    return Result(None, None, score, 0, 0, 0.0, status)


def test_result_success_flag():
    assert _result("budget", -1.0).success and _result("done", 0.3).success
    assert not _result("error", -1.0).success
    assert not _result("budget", float("inf")).success  # every trial aborted


def test_score_and_success_rule_are_exported():
    from arso_bench import scoring
    assert arso_bench.score is scoring.score and arso_bench.dominates is scoring.dominates
    assert arso_bench.J_scale is scoring.J_scale


def test_schumer_steiglitz_patience_replaces_M():
    assert get_optimizer("schumer-steiglitz", patience=5).options["patience"] == 5
    with pytest.raises(OptionError, match="unknown option 'M'"):
        get_optimizer("schumer-steiglitz", M=5)


def test_plan_order_problems_outermost_then_replicates():
    specs = list(plan(["a", "b"], [("x", {}), ("y", {})], [1, 2], 2, 10))
    assert [s.problem for s in specs] == ["a"] * 8 + ["b"] * 8
    first = specs[:8]
    assert [s.seed for s in first][:4] == [first[0].seed] * 4 != [first[4].seed] * 4
    assert [(s.N, s.optimizer) for s in first[:4]] == [(1, "x"), (1, "y"), (2, "x"), (2, "y")]


def test_screen_that_rejects_the_start_warns():
    # frozen-time linear test: on aircraft12 it rejects forward difference, which runs (J1 0.73)
    with pytest.warns(UserWarning, match=r"aircraft12: the stability screen rejects the start \(1.0,\)"):
        get_optimizer("arso", screen_unstable=True).objective(get_problem("aircraft12"), 1,
                                                              budget=10)
    assert np.isfinite(performance_index("aircraft12", [1.0])).all()
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        get_optimizer("arso", screen_unstable=True).objective(get_problem("aircraft6"), 1,
                                                              budget=10)


@pytest.mark.parametrize("kwargs, refusal", [
    ({"seed": None}, "seed must be a non-negative integer or a numpy.random.SeedSequence, "
                     "got None"),  # fresh entropy: a run no one could repeat
    ({"seed": -1}, "seed must be .*, got -1"), ({"seed": True}, "seed must be .*, got True"),
    ({"seed": 1.0}, "seed must be .*, got 1.0"),
    ({"seed": 0, "budget": True}, "budget must be a positive integer, got True"),
    ({"seed": 0, "n_params": True}, "N must be a positive integer, got True"),
    ({"seed": 0, "n_params": 2.0}, "N must be a positive integer, got 2.0")])
def test_seed_budget_and_n_of_the_wrong_kind_are_refused_by_name(kwargs, refusal):
    kwargs = {"budget": 20, "n_params": 2, **kwargs}
    with pytest.raises(ValueError, match=refusal):
        optimize("oscillator", "nelder-mead", kwargs.pop("n_params"), **kwargs)


@pytest.mark.slow
def test_a_seed_sequence_and_its_integer_give_the_same_run():
    a = optimize("oscillator", "arso", 2, seed=np.random.SeedSequence(7), budget=60)
    b = optimize("oscillator", "arso", 2, seed=7, budget=60)
    assert a.lambdas == b.lambdas and a.evaluations == b.evaluations == 60
