"""The stability screen is a heuristic: every candidate it rejects is still simulated, unseen
and uncharged, and the runs and the sweep count exactly how many would have run to the end
and how many would have improved the best so far."""
import json
import time

import numpy as np
import pytest

from arso_bench.cli.main import main
from arso_bench.engine.simulation import performance_index
from arso_bench.scoring import J_scale, score
from arso_bench.registry import get_optimizer, get_problem
from arso_bench.objective import Objective
from scores import fd_score


def test_screened_candidates_are_counted_by_what_they_would_have_done():
    p = get_problem("aircraft12")
    obj = Objective(p, 1, budget=10, screen=True)
    fd, best_n1, wild = (1.0,), (0.75,), (5.0,)
    assert all(obj._screen(np.array(v)) for v in (fd, best_n1, wild))  # see analysis/screen.py
    assert np.isfinite(performance_index(p, np.array(fd))).all()
    assert not np.isfinite(performance_index(p, np.array(wild))).all()
    assert np.isinf(obj.vector(fd)).all()  # the method sees +inf ...
    assert (obj.screened, obj.screened_run, obj.screened_better) == (1, 1, 1)  # ... it would run
    obj.vector(wild)
    assert (obj.screened, obj.screened_run, obj.screened_better) == (2, 1, 1)
    # Better than the best so far, which is still none the method saw: the screen's cost.
    s_fd, s_best = (score(performance_index(p, np.array(v)), J_scale(p)) for v in (fd, best_n1))
    assert s_best < s_fd
    obj.vector(best_n1)
    assert (obj.screened, obj.screened_run, obj.screened_better) == (3, 2, 2)
    assert obj.evaluations == 0 and obj.best_J is None and obj.audit_seconds > 0


def test_a_screened_candidate_worse_than_the_best_is_not_counted_better():
    p = get_problem("aircraft12")
    obj = Objective(p, 1, budget=10, screen=True)
    obj.vector((0.395,))  # the best one-parameter operator the screen passes
    assert obj.evaluations == 1 and obj.screened == 0 and obj.best_score < fd_score(p)
    obj.vector((1.0,))  # forward difference: rejected, runs, scores worse
    assert (obj.screened, obj.screened_run, obj.screened_better) == (1, 1, 0)


@pytest.mark.parametrize("vector_rule", [False, True])
def test_a_screened_candidate_that_ties_the_best_is_not_counted_better(vector_rule):
    # Improvement is strict under both rules (a lower score; dominance, some J_i lower), so
    # the best itself, screened when asked again, would not have improved on itself.
    obj = Objective(get_problem("aircraft12"), 1, budget=10, screen=True,
                    vector_rule=vector_rule)
    obj.vector((0.395,))
    obj._screen = lambda lam: True  # from here the screen rejects every candidate
    obj.vector((0.395,))
    assert (obj.screened, obj.screened_run, obj.screened_better) == (1, 1, 0)


def test_the_audit_time_is_not_the_methods():
    p = get_problem("aircraft12")
    objective = Objective(p, 1, budget=30, screen=True)
    t0 = time.perf_counter()
    r = get_optimizer("nelder-mead", screen_unstable=True).minimize(objective, rng=0)
    elapsed = time.perf_counter() - t0
    assert r.screened > 0 and r.screened_run > 0 and r.audit_cpu_seconds > 0
    # The run's wall time leaves out the audit's, which it would otherwise contain.
    assert 0 < r.wall_seconds <= elapsed - objective.audit_seconds


@pytest.mark.slow
def test_sweep_with_the_screen_reports_exact_counts(tmp_path, capsys):
    out = tmp_path / "store"
    assert main(["run", "--optimizers", "arso", "--problems", "aircraft12", "--params", "1",
                 "--seeds", "2", "--budget", "20", "--option", "arso:screen_unstable=true",
                 "--jobs", "1", "--out", str(out)]) == 0
    log = json.loads((out / "sweep.json").read_text())["sessions"][-1]
    records = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    audit = log["screen_audit"]["aircraft12 N=1"]
    assert audit == {"runs": 2, **{k: sum(r[k] for r in records)
                                   for k in ("screened", "screened_run", "screened_better")}}
    assert 0 < audit["screened_run"] <= audit["screened"]
    assert (f"of {audit['screened']} candidates it rejected in 2 runs, {audit['screened_run']}"
            " would have run to the end") in capsys.readouterr().out


def test_screened_better_is_judged_by_the_methods_own_rule():
    # (0.5,) is screened yet scores below (0.0,), which passes; it does not dominate it (its
    # second component is larger): better by the score rule, not by the vector rule.
    p = get_problem("aircraft12")
    for vector_rule, better in ((False, 1), (True, 0)):
        obj = Objective(p, 1, budget=10, screen=True, vector_rule=vector_rule)
        obj.vector((0.0,))
        obj.vector((0.5,))
        assert (obj.screened, obj.screened_run, obj.screened_better) == (1, 1, better)


def test_the_screened_audit_cpu_time_is_a_difference_of_process_times():
    obj = Objective(get_problem("aircraft12"), 1, budget=10, screen=True)
    t0, c0 = time.perf_counter(), time.process_time()
    obj.vector((1.0,))
    assert 0 < obj.audit_cpu_seconds <= time.process_time() - c0
    assert 0 < obj.audit_seconds <= time.perf_counter() - t0
