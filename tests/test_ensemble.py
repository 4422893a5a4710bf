"""Robust tuning over an input ensemble: the aggregates, the random inputs, the objective."""
import json

import numpy as np
import pytest

from arso_bench.analysis.ensemble import EnsembleObjective, aggregate, robust_tune
from arso_bench.cli.main import main
from arso_bench.engine.simulation import performance_index
from arso_bench.scoring import J_scale, score
from arso_bench.registry import get_problem
from arso_bench.plugins import PluginError
from arso_bench.objective import Objective


def test_aggregates_by_hand():
    J = np.array([[1.0, 4.0], [3.0, 2.0]])
    assert aggregate(J, "worst").tolist() == [3.0, 4.0]
    assert np.allclose(aggregate(J, "rms"), [np.sqrt(5.0), np.sqrt(10.0)], rtol=1e-15)
    assert aggregate(J, "stack").tolist() == [1.0, 4.0, 3.0, 2.0]
    assert aggregate(np.array([[1.0, np.inf], [2.0, 1.0]]), "worst")[1] == np.inf
    with pytest.raises(ValueError, match="worst, rms, stack"):
        aggregate(J, "mean")


def test_scaled_input_is_the_documented_warp():
    base = get_problem("aircraft6")
    p = get_problem("aircraft6:scaled-3")
    rng = np.random.default_rng(3)
    a, s = rng.uniform(0.8, 1.2), rng.uniform(0.85, 1.15)
    u0 = base.control(0.0)[0]
    for t in (0.0, 1.3, 17.0):
        assert p.control(t)[0] == pytest.approx(u0 + a * (base.control(s * t)[0] - u0), abs=1e-15)
    assert p.variant == "scaled-3" and p.x0 == base.x0 and p.published == ()
    assert get_problem("aircraft6:scaled-4").control(5.0) != p.control(5.0)
    with pytest.raises(PluginError, match="scaled-SEED"):
        get_problem("aircraft6:scaled-x")


def test_objective_aggregates_and_scores_per_state():
    problems = [get_problem("aircraft6:input1"), get_problem("aircraft6:input2"),
                get_problem("aircraft6:scaled-1")]
    lam = np.array([1.5, -0.5])
    J = np.array([performance_index(p, lam) for p in problems])
    scales = np.array([J_scale(p) for p in problems])
    for rule in ("worst", "rms", "stack"):
        obj = EnsembleObjective(problems, 2, rule=rule, budget=20)
        assert np.allclose(obj.vector(lam), aggregate(J, rule), rtol=1e-13, atol=0)
        assert np.allclose(obj.scale, aggregate(scales, rule), rtol=1e-13)
        assert obj.score(lam) == pytest.approx(score(aggregate(J, rule), obj.scale), rel=1e-12)
    # batch charges the rows up to the first stop, one by one
    obj = EnsembleObjective(problems, 2, rule="worst", budget=20)
    rows = np.array([[1.0, 0.0], [1.5, -0.5], [1.4, -0.4]])
    out = obj.batch(rows, stop=lambda J: np.all(J < aggregate(
        np.array([performance_index(p, rows[0]) for p in problems]), "worst"), axis=1))
    assert len(out) == 2 and obj.evaluations == 2
    # stacked: one component per state and input, in batch too (the vector rule's path)
    obj = EnsembleObjective(problems, 2, rule="stack", budget=20)
    assert obj.batch(rows).shape == (3, 18) and obj.batch(rows[:0]).shape == (0, 18)
    result = robust_tune(["aircraft6:input1", "aircraft6:scaled-1"], "arso", 2, rule="stack",
                         seed=0, budget=300)
    assert result.status == "budget" and len(result.J) == 12


def test_one_input_ensemble_is_the_plain_objective():
    p = get_problem("oscillator")
    lam = np.array([1.4, -0.4])
    assert np.array_equal(EnsembleObjective([p], 2, rule="worst", budget=5).vector(lam),
                          Objective(p, 2, budget=5).vector(lam))


def test_refusals():
    with pytest.raises(ValueError, match="derivative-free"):
        robust_tune(["oscillator:scaled-1"], "nlopt-lbfgs", 2, rule="rms", seed=0, budget=10)
    with pytest.raises(ValueError, match="stability screen"):
        robust_tune(["oscillator:scaled-1"], "nelder-mead", 2, rule="rms", seed=0,
                    budget=10, options={"screen_unstable": True})


def test_cli_reports_the_cost_of_robustness(capsys):
    assert main(["optimize", "--problem", "oscillator", "--optimizer", "nelder-mead",
                 "--params", "2", "--budget", "300", "--train", "scaled-1,scaled-2",
                 "--test", "scaled-3", "--aggregate", "rms", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["role"] for r in out["inputs"]] == ["train", "train", "held out"]
    p = get_problem("oscillator:scaled-3")
    assert out["inputs"][2]["score_robust"] == pytest.approx(
        score(performance_index(p, np.array(out["lambdas_robust"])), J_scale(p)), rel=1e-12)
    for argv, message in ((["--test", "scaled-3"], "goes with --train"),
                          (["--train", "scaled-x"], "scaled-SEED"),
                          (["--train", "scaled-1", "--aggregate", "mean"], "invalid choice")):
        assert main(["optimize", "--problem", "oscillator", "--optimizer", "nelder-mead",
                     "--budget", "10"] + argv) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1


def test_cli_table_reproduces_itself(capsys):
    """The printed lambdas are the run's own and the training objective is the aggregate's."""
    argv = ["optimize", "--problem", "oscillator", "--optimizer", "nelder-mead", "--params",
            "2", "--budget", "300", "--train", "scaled-1,scaled-2", "--aggregate", "worst"]
    assert main(argv + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].startswith(f"start: {out['start']['name']} = ")
    printed = [float(v) for v in lines[2].split("=")[1].split(",")]
    assert printed == out["lambdas_robust"]
    problems = [get_problem(f"oscillator:{v}") for v in ("scaled-1", "scaled-2")]
    objective = EnsembleObjective(problems, 2, rule="worst", budget=2)
    robust = objective.score(np.array(out["lambdas_robust"]))
    single = objective.score(np.array(out["lambdas_single"]))
    assert out["training_objective"] == {"robust": robust, "single": single}
    assert robust <= single
    assert lines[4] == (f"training objective (worst over scaled-1, scaled-2): robust "
                        f"{robust:.6g}, tuned on scaled-1 {single:.6g}")


def test_train_inputs_are_instances_of_the_problem_at_its_period(capsys):
    assert main(["optimize", "--problem", "oscillator@0.25", "--optimizer", "nelder-mead",
                 "--params", "2", "--budget", "100", "--train", "random-1,scaled-1",
                 "--test", "scaled-2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    p = get_problem("oscillator:random-1@0.25")
    assert p.T == 0.25 and out["inputs"][0]["score_robust"] == pytest.approx(
        score(performance_index(p, np.array(out["lambdas_robust"])), J_scale(p)), rel=1e-12)
