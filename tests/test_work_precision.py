"""The work-precision command and the points it is drawn from, on the oscillator."""
import csv
import math

import numpy as np
import pytest

from arso_bench import get_problem
from arso_bench.analysis.work_precision import front, work_precision
from arso_bench.cli.main import main
from arso_bench.scoring import J_scale


@pytest.fixture(scope="module")
def points():
    return {(p.operator, p.T): p for p in work_precision(get_problem("oscillator"), budget=20)}


def test_halving_T_doubles_the_cost_and_lowers_the_error(points):
    fine, coarse = points["ab2", 0.25], points["ab2", 0.5]
    assert fine.evals_per_second == 2 * coarse.evals_per_second == 4.0
    assert fine.score < coarse.score
    assert all(a < b for a, b in zip(fine.J, coarse.J))


def test_one_scale_for_every_T(points):
    # The signal at the problem's own T is the unit of every T: a point's score is its J
    # against that one scale, whatever its own T samples.
    unit = J_scale(get_problem("oscillator"))
    for p in points.values():
        if not p.aborted:
            assert p.score == pytest.approx(np.mean(np.log10(np.array(p.J) / unit)), abs=1e-12)
    assert points["ab1", 0.25].score < points["ab1", 0.5].score < points["ab1", 1.0].score


def test_costs_and_aborts(points):
    assert points["rk4", 0.5].evals_per_second == 8.0
    assert points["milne-reynolds", 0.5].evals_per_second == 4.0
    # The oscillator's mu T = -0.25 +- 0.43j lies outside AB4's region (real limit -0.3).
    assert points["ab4", 0.5].aborted


def test_tuned_never_worse_than_its_starts(points):
    for T in (0.125, 0.25, 0.5, 1.0):
        for N in (1, 2, 3, 4):
            tuned = points[f"tuned-N{N}", T].score
            assert tuned <= points[f"ab{N}", T].score
            if N > 1:
                assert tuned <= points[f"tuned-N{N - 1}", T].score


def test_front_is_cheapest_first_and_improving(points):
    f = front(list(points.values()))
    assert [p.evals_per_second for p in f] == sorted(p.evals_per_second for p in f)
    assert all(a.score > b.score for a, b in zip(f, f[1:]))


def test_command_writes_csv_and_pngs(tmp_path, capsys):
    assert main(["work-precision", "--problem", "oscillator", "--out", str(tmp_path),
                 "--budget", "10"]) == 0
    out = capsys.readouterr().out
    assert "best at each cost" in out
    with open(tmp_path / "work_precision_oscillator.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 * 4 + 13 * 4  # tuned N = 1..4 and 13 classical, at 4 periods
    ab2 = {float(r["T"]): r for r in rows if r["operator"] == "ab2"}
    assert float(ab2[0.25]["score"]) < float(ab2[0.5]["score"])
    assert float(ab2[0.25]["evals_per_second"]) == 2 * float(ab2[0.5]["evals_per_second"])
    assert {"J_y", "J_v", "lambda_0", "lambda_3"} <= set(rows[0])
    for name in ("work_precision_oscillator.png", "work_precision_oscillator_states.png"):
        assert (tmp_path / name).stat().st_size > 20_000


def test_command_bad_budget_is_one_line(capsys):
    assert main(["work-precision", "--problem", "oscillator", "--budget", "0"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_family_reaches_every_tuning_and_skips_what_it_leaves_unsearched():
    points = work_precision(get_problem("oscillator"), budget=20, periods=(0.25, 0.5),
                            family="order:2")
    tuned = [p for p in points if p.operator.startswith("tuned-")]
    assert [(p.operator, p.T) for p in tuned] == [("tuned-N3", 0.25), ("tuned-N4", 0.25),
                                                  ("tuned-N3", 0.5), ("tuned-N4", 0.5)]
    by_name = {(p.operator, p.T): p for p in points}
    for p in tuned:
        lam = np.array(p.lambdas)
        j = np.arange(lam.size)
        assert p.family == "order:2" and p.evaluations > 0
        assert abs(math.fsum(lam) - 1) < 1e-12 and abs(-(j @ lam) - 0.5) < 1e-12
        assert p.score <= by_name[f"ab{lam.size}", p.T].score
    assert lam[-1] != 0.0  # searched, not left at a start
    assert all(p.family is None for p in points if not p.operator.startswith("tuned-"))


def test_command_in_a_family(tmp_path, capsys):
    assert main(["work-precision", "--problem", "oscillator", "--out", str(tmp_path),
                 "--budget", "10", "--family", "consistent"]) == 0
    out = capsys.readouterr().out
    assert "tuned by nelder-mead in family consistent with budget 10" in out
    # At N = 1 the one consistent operator is forward difference, Adams-Bashforth 1.
    assert ("\nnot tuned at N = 1: family consistent leaves nothing to search there "
            "(Adams-Bashforth N, among the classical operators)\n") in out
    with open(tmp_path / "work_precision_oscillator_consistent.csv") as f:
        rows = list(csv.DictReader(f))
    tuned = [r for r in rows if r["operator"].startswith("tuned-")]
    assert len(tuned) == 3 * 4 and {r["family"] for r in tuned} == {"consistent"}  # N = 2-4
    assert {r["family"] for r in rows if r not in tuned} == {""}
    for r in tuned:
        assert abs(math.fsum(float(r[f"lambda_{j}"]) for j in range(int(r["operator"][7:])))
                   - 1) < 1e-12
    assert (tmp_path / "work_precision_oscillator_consistent_states.png").exists()


@pytest.mark.parametrize("family, says", [
    ("order:4", "--family order:4 leaves nothing to search at N = 1-4"),
    ("order:x", "argument --family: family must be free, consistent or order:P")])
def test_command_refuses_a_family_in_one_line(capsys, family, says):
    assert main(["work-precision", "--problem", "oscillator", "--budget", "1",
                 "--family", family]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and says in err


def test_every_plotted_operator_has_a_style_of_its_own():
    from arso_bench.analysis.work_precision import CLASSICAL, PARAMS
    from arso_bench.analysis.work_precision_plot import _style
    names = [f"tuned-N{N}" for N in PARAMS] + list(CLASSICAL)
    styles = [_style(n) for n in names]
    assert len({(s["color"], s["ls"], s["marker"]) for s in styles}) == len(names)
    assert len({s["label"] for s in styles}) == len(names)
    assert _style("rk4")["label"] == "RK4, input held" and _style("rtrk-4")["marker"] == ">"
