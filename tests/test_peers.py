"""The rival plugins of other libraries (nevergrad, Optuna): the contracts the conformance kit
checks, at budgets small enough for their per-trial cost, and what each does with aborted
trials, its logging and a missing library."""
import sys

import numpy as np
import pytest

from arso_bench import get_problem, optimize
from arso_bench.harness.overhead import PEERS, overhead
from arso_bench.optimizers.penalty import PENALTY
from arso_bench.plugins import PluginError, Registry
from scores import fd_score

pytestmark = pytest.mark.filterwarnings("error")

FAR_BOX = [(10.0, 20.0), (10.0, 20.0)]  # every trial in it diverges on the oscillator


def run(name, budget, seed=0, **kwargs):
    return optimize("oscillator", name, 2, seed=seed, budget=budget, **kwargs)


@pytest.mark.parametrize("name", PEERS)
def test_loads_and_spends_the_budget_exactly(name):
    r = run(name, 40)
    assert (r.status, r.evaluations) == ("budget", 40), r.message


# NGOpt picks COBYLA, which draws no random numbers, below 150 evaluations at N = 2.
SEEDED_BUDGET = {"ng-ngopt": 150, "ng-twopointsde": 200}


@pytest.mark.parametrize("name", PEERS)
def test_a_seed_fixes_the_run_and_another_changes_it(name):
    budget = SEEDED_BUDGET.get(name, 40)
    first, again, other = (run(name, budget, seed=s) for s in (3, 3, 4))
    assert [p.lambdas for p in first.trace] == [p.lambdas for p in again.trace]
    assert first.J == again.J
    assert other.lambdas != first.lambdas


@pytest.mark.parametrize("name", PEERS)
def test_improves_on_forward_difference_within_a_small_budget(name):
    # TwoPointsDE's population of 30 needs more generations (0.43 decades after 150).
    r = run(name, 300 if name == "ng-twopointsde" else 150)
    assert r.status in ("budget", "done"), r.message
    # The optimum at N = 2 is about 0.92 decades below forward difference, the start.
    assert r.score < fd_score("oscillator") - 0.5


@pytest.mark.parametrize("name", PEERS)
def test_an_unstable_start_is_left_behind(name):
    r = run(name, 100, start=(5.0, -5.0))
    assert r.status in ("budget", "done"), r.message
    assert r.evaluations == 100 and np.isfinite(r.lambdas).all()


@pytest.mark.parametrize("name", PEERS)
def test_a_box_of_diverging_trials_runs_to_the_budget(name):
    r = run(name, 60, bounds=FAR_BOX)
    assert (r.status, r.evaluations, r.score) == ("budget", 60, float("inf")), r.message
    assert not r.success
    assert all(10.0 <= lam <= 20.0 for lam in r.lambdas)


def told(monkeypatch, cls, record):
    """Record every call of ``cls.tell`` (args after self, keywords) into ``record``."""
    tell = cls.tell

    def spy(self, *args, **kwargs):
        record.append((args, kwargs))
        return tell(self, *args, **kwargs)
    monkeypatch.setattr(cls, "tell", spy)


@pytest.mark.parametrize("name", ["ng-ngopt", "ng-twopointsde"])
def test_nevergrad_is_told_the_penalty_for_an_aborted_trial(name, monkeypatch):
    from nevergrad.optimization.base import Optimizer

    calls = []
    told(monkeypatch, Optimizer, calls)
    run(name, 30, bounds=FAR_BOX)
    assert calls and {args[1] for args, _ in calls} == {PENALTY}


@pytest.mark.parametrize("name", ["optuna-tpe", "optuna-cmaes"])
def test_optuna_is_told_pruned_for_an_aborted_trial(name, monkeypatch):
    import optuna
    from optuna.trial import TrialState

    calls = []
    told(monkeypatch, optuna.Study, calls)
    run(name, 30, bounds=FAR_BOX)
    assert len(calls) == 30  # the 31st trial is never told: the budget ended it
    assert all(kw == {"state": TrialState.PRUNED} and args[1:] == () for args, kw in calls)


@pytest.mark.parametrize("name", ["optuna-tpe", "optuna-cmaes"])
def test_optuna_is_told_the_score_of_a_trial_that_ran(name, monkeypatch):
    import optuna

    calls = []
    told(monkeypatch, optuna.Study, calls)
    r = run(name, 20)
    values = [args[1] for args, _ in calls if len(args) == 2]
    assert len(calls) == 20 and values and min(values) == r.score


def test_optuna_logging_is_quiet_in_a_run_and_as_it_was_after(capfd):
    import optuna

    optuna.logging.set_verbosity(optuna.logging.INFO)
    try:
        run("optuna-tpe", 15)
        assert optuna.logging.get_verbosity() == optuna.logging.INFO
    finally:
        optuna.logging.set_verbosity(optuna.logging.WARNING)
    out, err = capfd.readouterr()
    assert "Trial" not in out + err and "study" not in out + err


def test_ngopt_metamodel_runs_with_the_numpy_installed():
    from arso_bench.optimizers.nevergrad_methods import _float

    assert _float(np.array([2.5])) == 2.5 and type(_float(np.array([2.5]))) is float
    assert _float(3) == 3.0
    with pytest.raises(ValueError):
        _float(np.array([1.0, 2.0]))
    # NGOpt picks its metamodel method at N = 2 for 150 evaluations (nevergrad 1.0.12).
    r = run("ng-ngopt", 150, seed=11)
    assert r.status == "budget", r.message


@pytest.mark.parametrize("name", PEERS)
def test_the_first_candidate_is_the_start(name):
    # Every method of the benchmark begins at its start: nevergrad is told it as a suggestion,
    # Optuna as an enqueued trial.
    r = run(name, 20)
    assert r.trace[0].evaluations == 1 and r.trace[0].lambdas == (1.0, 0.0)


@pytest.mark.parametrize("name, module, library", [
    ("ng-ngopt", "arso_bench.optimizers.nevergrad_methods", "nevergrad"),
    ("optuna-tpe", "arso_bench.optimizers.optuna_methods", "optuna"),
    ("optuna-cmaes", "arso_bench.optimizers.optuna_methods", "cmaes")])
def test_a_missing_library_fails_the_plugin_in_one_line_naming_the_extra(
        name, module, library, monkeypatch, capsys):
    import arso_bench.optimizers.extra as extra
    import arso_bench.registry
    from arso_bench.cli.run import _optimizers

    find_spec = extra.find_spec
    monkeypatch.setattr(extra, "find_spec", lambda m: None if m == library else find_spec(m))
    monkeypatch.delitem(sys.modules, module, raising=False)
    monkeypatch.setattr(arso_bench.registry, "optimizers",
                        Registry("arso_bench.optimizers", "optimizer"))
    with pytest.raises(PluginError) as failed:
        arso_bench.registry.optimizers.load(name)
    message = str(failed.value)
    assert "\n" not in message and f"{library} not installed" in message
    assert "pip install 'arso-bench[peers]'" in message
    # run --optimizers all skips it with that line and keeps the others.
    names = _optimizers("all")
    assert name not in names and "nelder-mead" in names
    assert f"arso-bench: warning: skipping {message}" in capsys.readouterr().err.splitlines()


def test_overhead_splits_the_run_into_method_and_evaluations():
    o = overhead(get_problem("oscillator"), "optuna-cmaes", 2, 50)
    assert o.evaluations == 50 and o.status == "budget"
    assert 0 < o.evaluation_us and 0 < o.method_us
    assert o.method_us + o.evaluation_us == pytest.approx(o.seconds / 50 * 1e6)
    assert o.ratio == pytest.approx(o.method_us / o.evaluation_us)



@pytest.mark.slow
def test_bench_prints_each_peers_own_time_per_evaluation():
    import json

    from commands import in_process

    out = in_process("bench", "--problem", "oscillator", "--peers", "20", "--json")
    assert out.returncode == 0, out.stderr
    b = json.loads(out.stdout)
    assert b["peer_evaluations"] == 20 and b["peers_missing"] == []
    assert list(b["peers"]) == list(PEERS)
    for p in b["peers"].values():
        assert p["evaluations"] == 20 and p["status"] == "budget"
        assert p["ratio"] == p["method_us"] / p["evaluation_us"]


def test_bench_refuses_a_peer_budget_of_zero_in_one_line():
    from commands import in_process

    out = in_process("bench", "--peers", "0")
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.splitlines() == [
        "arso-bench: error: bench: argument --peers: must be an integer from 1 to 1000000000, got '0'"]


def test_a_tpe_study_ends_at_its_trial_cap_and_the_sweep_restarts_it(monkeypatch):
    from arso_bench.harness.plan import RunSpec
    from arso_bench.harness.record import execute
    from arso_bench.optimizers.optuna_methods import TPE

    assert TPE.trials_per_study == 1000  # Optuna's recommended budget for TPE, at its top
    monkeypatch.setattr(TPE, "trials_per_study", 25)  # the same rule at a test's budget
    once = run("optuna-tpe", 100)
    assert (once.status, once.evaluations) == ("done", 25), once.message
    record, _ = execute(RunSpec("oscillator", "optuna-tpe", (), 2, 0, 100, instance=True,
                                restarts=True))
    assert (record["status"], record["evaluations"], record["restarted"]) == ("budget", 100, 3)
