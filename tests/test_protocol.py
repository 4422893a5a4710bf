"""The protocol of record: instances, restarts, fixed reference targets, f0 and the test on
10^score, each rule pinned."""
import math

import numpy as np
import pytest

from arso_bench import get_problem
from arso_bench.family import get_family
from arso_bench.harness.instances import SPREAD, instance_start
from arso_bench.harness.plan import RunSpec, plan
from arso_bench.harness.record import execute
from arso_bench.references import Reference, StaleReference, check, key_of, load, write
from arso_bench.report import cells, profiles
from arso_bench.report.runtimes import as_arrays
from arso_bench.scoring import J_scale


def run(spec):
    record, trace = execute(spec)
    assert record["status"] != "error", record["message"]
    return record, as_arrays(trace)


def test_the_plan_defaults_to_instances_and_restarts_and_a_start_replaces_the_instances():
    spec, = plan(["oscillator"], [("nelder-mead", {})], [2], 1, 100)
    assert spec.instance and spec.restarts
    fixed, = plan(["oscillator"], [("nelder-mead", {})], [2], 1, 100, start=[1.0, 0.0])
    assert not fixed.instance and fixed.start == (1.0, 0.0)
    # Their defaults are left out of the spec, so earlier stores keep their run ids.
    assert "restarts" not in RunSpec("oscillator", "arso", (), 2, 7, 100).as_dict()
    assert RunSpec.from_dict(spec.as_dict()) == spec


def test_a_deterministic_method_gets_distinct_runs_under_instances():
    specs = list(plan(["oscillator"], [("nelder-mead", {})], [2], 3, 60))
    records = [run(s)[0] for s in specs]
    starts = {tuple(r["start"]) for r in records}
    assert len(starts) == 3 and len({tuple(r["lambdas"]) for r in records}) == 3
    # Each start is the instance's draw, the same whatever the method.
    p, fam = get_problem("oscillator"), get_family("free", 2)
    for s, r in zip(specs, records):
        np.testing.assert_array_equal(r["start"], instance_start(p, fam, s.seed))


def test_f0_is_the_same_for_every_solver_on_an_instance():
    specs = list(plan(["oscillator"], [("nelder-mead", {}), ("cma-es", {}), ("arso", {})],
                      [2], 2, 50))
    by_seed = {}
    for s in specs:
        record, _ = run(s)
        by_seed.setdefault(s.seed, set()).add((tuple(record["start"]), record["start_score"]))
    assert len(by_seed) == 2 and all(len(v) == 1 for v in by_seed.values())
    (start, f0), = by_seed[specs[0].seed]
    p = get_problem("oscillator")
    from arso_bench import performance_index
    from arso_bench.scoring import score
    assert f0 == pytest.approx(float(score(performance_index(p, np.array(start)), J_scale(p))),
                               rel=1e-12)


def test_instance_starts_follow_the_stated_distribution_in_the_family():
    p = get_problem("oscillator")
    fam = get_family("consistent", 3)
    draws = np.array([instance_start(p, fam, seed) for seed in range(200)])
    # In the family (sum = 1), centred on its default start, spread SPREAD in theta.
    np.testing.assert_allclose(draws.sum(axis=1), 1.0, atol=1e-12)
    theta = draws[:, 1:] - fam.theta(fam.default_start())
    assert abs(theta.mean()) < 4 * SPREAD / np.sqrt(theta.size)
    assert theta.std() == pytest.approx(SPREAD, rel=0.1)
    # Restarts draw anew, reproducibly.
    a, b = instance_start(p, fam, 5, 1), instance_start(p, fam, 5, 2)
    assert not np.array_equal(a, b) and not np.array_equal(a, instance_start(p, fam, 5))
    np.testing.assert_array_equal(a, instance_start(p, fam, 5, 1))


def test_a_cell_whose_default_start_diverges_gets_stable_starts_further_out():
    # Forward difference diverges on dc-motor-stiff (N = 1) and spring-chain (N = 2):
    # no draw at SPREAD runs; the widened spread finds stable operators, reproducibly.
    from arso_bench import performance_index

    for name, N, family in (("dc-motor-stiff", 1, "free"), ("spring-chain", 2, "consistent")):
        p, fam = get_problem(name), get_family(family, N)
        start = instance_start(p, fam, 3)
        assert np.all(np.isfinite(performance_index(p, start)))
        assert not np.all(np.isfinite(performance_index(p, fam.default_start())))
        assert np.max(np.abs(fam.theta(start) - fam.theta(fam.default_start()))) > 4 * SPREAD
        np.testing.assert_array_equal(start, instance_start(p, fam, 3))
    # A cell whose first spread holds stable draws keeps its draw: theta0 + SPREAD z.
    p, fam = get_problem("oscillator"), get_family("free", 2)
    z = np.random.default_rng([4, 2]).standard_normal(2)
    np.testing.assert_array_equal(instance_start(p, fam, 4),
                                  fam.lambdas(fam.theta(fam.default_start()) + SPREAD * z))


def test_a_method_that_stops_early_is_restarted_in_its_budget_and_counted():
    options = (("xatol", 1e-3), ("fatol", 1e-3))
    once = RunSpec("oscillator", "nelder-mead", options, 2, 11, 800, instance=True)
    again = RunSpec("oscillator", "nelder-mead", options, 2, 11, 800, instance=True,
                    restarts=True)
    r1, t1 = run(once)
    r2, t2 = run(again)
    assert r1["status"] == "done" and r1["restarted"] == 0 and r1["evaluations"] < 800
    assert r2["status"] == "budget" and r2["evaluations"] == 800 and r2["restarted"] >= 2
    # Its first part is the single run: the same best at the single run's last evaluation.
    first = t2["evaluations"] <= r1["evaluations"]
    assert t2["score"][first].min() == r1["score"] == t1["score"].min()
    assert r2["score"] <= r1["score"]


def test_cpu_per_evaluation_leaves_out_the_setup():
    record, _ = run(RunSpec("oscillator", "arso", (), 2, 3, 300, instance=True, restarts=True))
    assert record["setup_cpu_seconds"] > 0 and record["cpu_seconds"] > 0
    assert cells.per_evaluation(record, "cpu_seconds") == \
        pytest.approx(record["cpu_seconds"] / 300)


@pytest.fixture
def table(tmp_path, monkeypatch):
    """A reference table for oscillator N = 2 in a file of its own, made the way the command
    makes one, installed as the table the report reads."""
    p = get_problem("oscillator")
    record, _ = run(RunSpec("oscillator", "nelder-mead", (), 2, 0, 3000, instance=True,
                            restarts=True))
    ref = Reference("oscillator", 2, "free", record["score"], tuple(record["lambdas"]),
                    tuple(record["J"]), tuple(map(float, J_scale(p))), "nelder-mead",
                    record["run_id"], 3000, "test", "2026-01-01")
    path = tmp_path / "references.json"
    write({key_of("oscillator", 2): ref}, path)
    import arso_bench.references as references
    monkeypatch.setattr(references, "TABLE", path)
    load.cache_clear()
    yield ref
    load.cache_clear()


def test_a_target_does_not_move_when_a_method_is_added(table):
    few = [run(s)[0] for s in plan(["oscillator"], [("arso", {})], [2], 2, 200)]
    more = few + [run(s)[0] for s in plan(["oscillator"], [("nelder-mead", {})], [2], 2,
                                         3000)]
    key = ("oscillator", None, 2)
    assert cells.bases(few)[key] == cells.bases(more)[key] == (table.score, "reference")
    # Without a reference the base is the store's best, and it moves.
    others = [dict(r, problem="other") for r in more]
    assert cells.bases(others)[("other", None, 2)][1] == "store"


def test_a_run_below_its_reference_is_flagged(table):
    better = dict(run(RunSpec("oscillator", "nelder-mead", (), 2, 0, 3000, instance=True,
                              restarts=True))[0])
    assert not cells.beaten([better])
    J = np.array(better["J"]) * 0.5  # half the error on every state: 0.301 decades better
    better.update(J=J.tolist(), score=better["score"] + math.log10(0.5))
    assert cells.beaten([better]) == [better]


def test_a_stale_reference_is_refused(table):
    check(table, table.J_scale, table.J)
    with pytest.raises(StaleReference, match="its score's unit differs.*python -m arso_bench"):
        check(table, np.array(table.J_scale) * (1 + 1e-6))
    with pytest.raises(StaleReference, match="its J differs"):
        check(table, table.J_scale, np.array(table.J) * (1 + 1e-6))
    record = run(RunSpec("oscillator", "arso", (), 2, 1, 100, instance=True))[0]
    record["score"] += 1e-3  # scored against another unit
    assert cells.bases([record])[("oscillator", None, 2)][1] == "store"


def test_targets_a_start_meets_are_not_set():
    runs = [{"start_score": 0.3}, {"start_score": -0.2}, {"start_score": None}, {}]
    assert cells.start_floor(runs) == -0.2 and cells.start_floor([{}]) == math.inf


def test_the_convergence_test_is_on_ten_to_the_score():
    # f0 = 10^0 = 1, f_L = 10^-2; tau = 0.1 needs f <= 0.1 + 0.9 * 0.01 = 0.109, that is a
    # score <= log10(0.109) = -0.9626; on the logarithm it would need -1.8.
    record = {"problem": "p", "N": 1, "seed": 0, "run_id": "a", "start_score": 0.0,
              "score": -1.0, "optimizer": "m", "options": {}, "evaluations": 20}
    trace = {"evaluations": np.array([1, 10, 20]), "score": np.array([0.0, -0.95, -1.0])}
    other = dict(record, run_id="b", optimizer="best", score=-2.0)
    t_best = {"evaluations": np.array([1, 5]), "score": np.array([0.0, -2.0])}
    _, solvers, t, _ = profiles.solve_costs([record, other], {"a": trace, "b": t_best}, 0.1)
    assert solvers == ["best", "m"] and t[0].tolist() == [5, 20]


def test_a_run_recharged_at_other_rates_costs_what_a_run_charged_them_does():
    from arso_bench.objective import COUNTED_COSTS, charge

    counted, t_counted = run(RunSpec("oscillator", "lbfgsb", (), 2, 0, 500))
    costly, _ = run(RunSpec("oscillator", "lbfgsb", (), 2, 0, 500, costs=(1, 10, 30)))
    assert counted["lambdas"] == costly["lambdas"] and counted["calls"] == costly["calls"]
    assert charge(counted["calls"], COUNTED_COSTS(2)) == counted["evaluations"]
    assert charge(counted["calls"], (1, 10, 30)) == costly["evaluations"]
    # The report's measured axis charges the counted run at its recorded rates.
    assert counted["measured_costs"][0] == 1
    counted["measured_costs"] = [1, 10, 30]
    whole = cells.measured_cost_to(counted, t_counted, math.inf)[1]
    assert whole == costly["evaluations"]
    target = t_counted["score"][-1]
    reached, _ = cells.measured_cost_to(counted, t_counted, target)
    k = int(np.argmax(t_counted["score"] <= target))
    assert reached == charge(t_counted["calls"][k], (1, 10, 30)) <= whole
    # A derivative-free run costs the same on both axes.
    free, t_free = run(RunSpec("oscillator", "nelder-mead", (), 2, 0, 300))
    assert "measured_costs" not in free and "calls" not in t_free
    assert cells.measured_cost_to(free, t_free, -0.5) == \
        cells.cost_to(free, t_free, -0.5, "evaluations")


def test_final_J_is_judged_by_the_papers_rule():
    from arso_bench.report.dominance import verdict

    assert verdict([1, 2], [1, 3]) == "dominates" and verdict([1, 3], [1, 2]) == "dominated"
    assert verdict([1, 3], [2, 1]) == "incomparable" and verdict([1, 2], [1, 2]) == "equal"


def test_friedman_blocks_are_the_instances_each_seed_its_own_start():
    from arso_bench.report.statistics import blocks, block_name

    def rec(o, seed, N, score):
        return {"optimizer": o, "seed": seed, "N": N, "score": score, "instance": True}
    # Three methods, two seeds, two N: method c is best on seed 1, worst on seed 2.
    scores = {("a", 1): -1, ("b", 1): -2, ("c", 1): -3, ("a", 2): -3, ("b", 2): -2,
              ("c", 2): -1}
    cellz = {("p", None, N, 100): {o: [rec(o, s, N, scores[(o, s)]) for s in (1, 2)]
                                   for o in "abc"} for N in (1, 2)}
    out = blocks(cellz, ["a", "b", "c"])
    assert sorted(out) == [("p", None, 1), ("p", None, 2)]
    np.testing.assert_array_equal(out[("p", None, 1)], [3, 2, 1])
    np.testing.assert_array_equal(out[("p", None, 2)], [1, 2, 3])
    assert block_name(("p", None, 1)) == "p seed 1"
    # From a common start the problem instance is the block, by median score.
    for c in cellz.values():
        for runs in c.values():
            for r in runs:
                r["instance"] = False
    assert sorted(blocks(cellz, ["a", "b", "c"])) == [("p", None)]


def test_restarts_start_at_the_seeds_next_draws_and_end_at_the_budget():
    from arso_bench.harness.record import restarted
    from arso_bench.optimizer import Optimizer
    from arso_bench.objective import Objective

    class OneShot(Optimizer):
        """Evaluates its start and stops: every restart is one evaluation."""
        name = "one-shot"

        def __init__(self):
            super().__init__()
            self.starts = []

        def _run(self, objective, start, rng):
            self.starts.append(start.copy())
            objective.score(start)

    p, fam = get_problem("oscillator"), get_family("consistent", 3)
    spec = RunSpec("oscillator", "one-shot", (), 3, 21, 5, family="consistent", instance=True,
                   restarts=True)
    first = instance_start(p, fam, 21)
    method = OneShot()
    objective = Objective(p, 3, budget=5, start=first, family=fam)
    result, restarts = restarted(method, objective, spec, p, fam)
    assert restarts == 4 and result.evaluations == 5 and objective.exhausted
    expected = [fam.theta(first)] + [fam.theta(instance_start(p, fam, 21, k)) for k in (1, 2, 3, 4)]
    np.testing.assert_array_equal(method.starts, expected)
    # Without restarts the method runs once.
    once = Objective(p, 3, budget=5, start=first, family=fam)
    result, restarts = restarted(method, once, RunSpec("oscillator", "one-shot", (), 3, 21, 5),
                                 p, fam)
    assert restarts == 0 and result.evaluations == 1 and result.status == "done"


def test_the_report_judges_each_run_against_the_reference(table):
    from arso_bench.analysis.hypervolume import hypervolume
    from arso_bench.report import dominance, protocol

    records = [run(s)[0] for s in plan(["oscillator"], [("arso", {}), ("nelder-mead", {})],
                                       [2], 3, 400)]
    text = dominance.section(records)
    assert "### oscillator N=2" in text
    unit = np.array(table.J_scale)
    for o in ("arso", "nelder-mead"):
        runs = [r for r in records if r["optimizer"] == o]
        counts = [sum(dominance.verdict(r["J"], table.J) == v for r in runs)
                  for v in dominance.VERDICTS]
        hv = hypervolume(np.log10(np.array([r["J"] for r in runs]) / unit), np.zeros(len(unit)))
        assert f"| {o} | 3 | {' | '.join(map(str, counts))} | {hv:.4g} |" in text
    head = protocol.section(records)
    assert "6 runs from their seed's own start" in head and "reference: nelder-mead" in head


def test_a_run_records_its_settings_and_a_resume_under_other_defaults_is_refused(tmp_path):
    import json

    from arso_bench.harness.store import Store, StoreError
    from arso_bench.harness.sweep import check_settings
    from arso_bench.report.protocol import section

    spec = RunSpec("oscillator", "nelder-mead", (("step", 0.2),), 2, 3, 60, instance=True)
    record, _ = run(spec)
    assert record["settings"] == {"adaptive": False, "fatol": 1e-4, "step": 0.2,
                                  "xatol": 1e-4}
    assert "| nelder-mead[step=0.2] | adaptive=False, fatol=0.0001, step=0.2, xatol=0.0001 |" \
        in section([record])
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "runs.jsonl").write_text(json.dumps(record) + "\n")
    check_settings(Store(tmp_path / "s"))  # the same install: passes
    older = dict(record, settings=dict(record["settings"], xatol=1e-10))
    (tmp_path / "s" / "runs.jsonl").write_text(json.dumps(older) + "\n")
    with pytest.raises(StoreError, match=r"runs of nelder-mead made with xatol=1e-10 where "
                                         r"this install has xatol=0\.0001"):
        check_settings(Store(tmp_path / "s"))
    del older["settings"]  # a store from before records held them
    (tmp_path / "s" / "runs.jsonl").write_text(json.dumps(older) + "\n")
    check_settings(Store(tmp_path / "s"))


@pytest.mark.slow
def test_the_committed_references_are_current():
    """Every entry of the package's own table: its unit and its J at its lambdas are those of
    the problem today (a changed model, stepper or unit makes the table stale)."""
    from arso_bench import J_scale, get_problem, performance_index
    from arso_bench.references import TABLE, load

    table = load(str(TABLE))  # by path: the fixture above installs tables of its own
    assert "aircraft6 N=2 free" in table
    for ref in table.values():
        p = get_problem(ref.problem)
        check(ref, J_scale(p), performance_index(p, np.array(ref.lambdas)))
        assert ref.score == pytest.approx(np.mean(np.log10(np.array(ref.J) / ref.J_scale)),
                                          abs=1e-12)
