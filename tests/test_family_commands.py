"""``--family`` on stability, export and bench: it reaches the search, the lambdas given must lie
in it, and the order conditions an operator meets are reported (generalize and work-precision
are tested in their own files)."""
import json
import math

import numpy as np
import pytest

from arso_bench import adams_bashforth, get_problem, optimize
from arso_bench.analysis.screen_effect import screen_effect
from arso_bench.cli.bench import BATCH, family_us
from arso_bench.cli.main import main
from arso_bench.family import ORDER_RTOL, get_family, order_met
from arso_bench.harness.plan import RunSpec
from arso_bench.harness.record import execute
from arso_bench.harness.store import Store


def one_line_refusal(capsys, argv, says):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith("arso-bench: error: ") and says in captured.err, captured.err


# ---- the order conditions ------------------------------------------------------------------

def test_order_met_by_hand():
    assert order_met(adams_bashforth(3)).order == 3
    assert order_met((1.0, 0.0, 0.0)).order == 1  # forward difference: consistent only
    met = order_met((1.5, -0.4))
    assert met.order == 0 and met.residuals.tolist() == pytest.approx([0.1, -0.1], abs=1e-15)
    # r = 1: sum_j lambda_j (-j) = -lambda_1 = 1/2, its tolerance on |lambda_1| alone
    assert met.tolerances.tolist() == pytest.approx([ORDER_RTOL * 2.9, ORDER_RTOL * 1.4],
                                                    rel=1e-15)
    lam = np.array([1.5, -0.5]) + [3e-12, -3e-12]  # r = 0 still holds, r = 1 does not
    assert order_met(lam).order == 1
    assert get_family("order:2", 2).contains(adams_bashforth(2))
    assert not get_family("order:2", 3).contains((1.0, 0.0, 0.0))


# ---- stability ---------------------------------------------------------------------------

def test_screen_effect_searches_the_family():
    rows = screen_effect(get_problem("oscillator"), "nelder-mead", 3, start=(1.5, -0.5, 0.0),
                         budget=40, seeds=range(2), family="order:2")
    assert [(r.seed, r.screen) for r in rows] == [(0, False), (0, True), (1, False), (1, True)]
    for r in rows:
        lam = np.array(r.lambdas)
        assert abs(math.fsum(lam) - 1) < 1e-12 and abs(-lam[1] - 2 * lam[2] - 0.5) < 1e-12
        assert lam[2] != 0.0  # searched away from the start


def test_screen_effect_targets_are_gains_on_the_start():
    start, gains = (1.0, 0.0), (0.5, 1.0, 9.0)
    rows = screen_effect(get_problem("oscillator"), "nelder-mead", 2, start=start, budget=300,
                         seeds=[0], gains=gains)
    r = optimize("oscillator", "nelder-mead", 2, seed=0, budget=300, start=start,
                 options={"screen_unstable": False})
    first = r.trace[0].score
    expected = tuple(next((p.evaluations for p in r.trace if p.score <= first - g), None)
                     for g in gains)
    assert rows[0].to_target == expected and expected[0] is not None and expected[2] is None
    aborting = screen_effect(get_problem("oscillator"), "nelder-mead", 1, start=(-3.0,),
                             budget=30, seeds=[0], gains=(0.0,))
    assert all(row.to_target == (None,) for row in aborting)


def test_stability_reports_the_family_and_the_order(capsys):
    assert main(["stability", "--problem", "oscillator", "--lambdas", "1,0", "--family",
                 "consistent", "--screen-effect", "--optimizer", "nelder-mead", "--budget",
                 "20", "--seeds", "1", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["family"] == doc["screen_effect"]["family"] == "consistent"
    assert doc["order_conditions"]["order"] == 1
    assert doc["order_conditions"]["residuals"] == [0.0, -0.5]
    # Without --screen-effect, --family asks that the operator lie in it; order:N is AB-N.
    assert main(["stability", "--problem", "oscillator", "--operator", "ab2", "--family",
                 "order:2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith(", in family order:2")
    assert lines[1].startswith("order 2: residuals of sum_j lambda_j (-j)^r = 1/(r+1) for "
                               "r = 0..1: 0, 0 (met within 1e-12")


@pytest.mark.parametrize("argv, says", [
    (["--lambdas", "1.5,-0.4", "--family", "consistent"],
     "--lambdas: lambdas (1.5, -0.4) are not in family consistent: order condition r = 0 "
     "fails; give an operator of family consistent"),
    (["--operator", "fd", "--family", "order:2", "--screen-effect"],
     "--family: family order:2 needs N >= 2, got N = 1"),
    (["--operator", "ab2", "--family", "order:2", "--screen-effect"],
     "--family order:2 with N = 2 is Adams-Bashforth 2, with nothing to search"),
    (["--lambdas", "1,0,0", "--family", "order:2", "--screen-effect"],
     "--lambdas: lambdas (1, 0, 0) are not in family order:2: order condition r = 1 fails"),
])
def test_stability_refusals_are_one_line(capsys, argv, says):
    one_line_refusal(capsys, ["stability", "--problem", "oscillator", "--budget", "10",
                              "--seeds", "1"] + argv, says)


# ---- export --------------------------------------------------------------------------------

def test_card_gives_the_order_of_ab2_and_of_a_tuned_operator(tmp_path, capsys):
    assert main(["export", "--problem", "aircraft6", "--operator", "ab2", "--family",
                 "order:2", "--out", str(tmp_path / "ab2"), "--json"]) == 0
    card = json.loads(capsys.readouterr().out)
    assert card["family"] == "order:2"
    assert card["order_conditions"]["order"] == 2
    assert card["order_conditions"]["residuals"] == [0.0, 0.0]
    assert json.loads((tmp_path / "ab2" / "operator.json").read_text()) == card

    tuned = optimize("aircraft6", "nelder-mead", 2, seed=0, budget=200).lambdas
    l0, l1 = tuned
    assert main(["export", "--problem", "aircraft6", "--lambdas", f"{l0!r},{l1!r}", "--out",
                 str(tmp_path / "tuned"), "--json"]) == 0
    conditions = json.loads(capsys.readouterr().out)["order_conditions"]
    # r = 0: l0 + l1 = 1; r = 1: -l1 = 1/2; each within 1e-12 of the size of its terms
    residuals = [l0 + l1 - 1, -l1 - 0.5]
    tolerances = [1e-12 * (1 + abs(l0) + abs(l1)), 1e-12 * (1 + abs(l1))]
    assert conditions["residuals"] == pytest.approx(residuals, rel=1e-12, abs=1e-16)
    assert conditions["tolerances"] == pytest.approx(tolerances, rel=1e-15)
    met = [abs(r) <= t for r, t in zip(residuals, tolerances)]
    assert conditions["order"] == (0 if not met[0] else 1 if not met[1] else 2)
    assert conditions["order"] in (0, 1)


@pytest.fixture(scope="module")
def two_family_store(tmp_path_factory):
    path = tmp_path_factory.mktemp("families") / "store"
    records = {}
    with Store(path, writable=True) as store:
        for family in ("free", "consistent"):
            record, trace = execute(RunSpec("oscillator", "nelder-mead", (), 2, 0, 60, None,
                                            family))
            store.append(record, trace)
            records[family] = record
    return path, records


@pytest.mark.slow
@pytest.mark.parametrize("family", ["free", "consistent"])
def test_export_takes_the_store_runs_of_its_family(two_family_store, tmp_path, capsys, family):
    path, records = two_family_store
    argv = ["export", "--store", str(path), "--out", str(tmp_path), "--json"]
    assert main(argv + ([] if family == "free" else ["--family", family])) == 0
    card = json.loads(capsys.readouterr().out)
    assert card["lambdas"] == records[family]["lambdas"] and card["family"] == family
    assert (card["order_conditions"]["order"] >= 1) == (family == "consistent")


@pytest.mark.parametrize("argv, says", [
    (["--lambdas", "1.50358,-0.503", "--family", "consistent"],
     "--lambdas: lambdas (1.50358, -0.503) are not in family consistent: order condition "
     "r = 0 fails; give an operator of family consistent"),
    (["--operator", "ab2", "--family", "order:3"],
     "--family: family order:3 needs N >= 3, got N = 2"),
])
def test_export_refusals_are_one_line(capsys, tmp_path, argv, says):
    one_line_refusal(capsys, ["export", "--problem", "oscillator", "--out", str(tmp_path)]
                     + argv, says)


@pytest.mark.parametrize("family", ["free", "consistent"])
def test_simulate_takes_the_same_run_as_export(two_family_store, capsys, family):
    path, records = two_family_store
    argv = ["simulate", "--store", str(path), "--json"]
    assert main(argv + ([] if family == "free" else ["--family", family])) == 0
    assert json.loads(capsys.readouterr().out)["lambdas"] == records[family]["lambdas"]
    one_line_refusal(capsys, ["simulate", "--problem", "oscillator", "--lambdas", "1.5,-0.4",
                              "--family", "consistent"],
                     "--lambdas: lambdas (1.5, -0.4) are not in family consistent")


def test_export_from_a_store_without_runs_of_the_family_is_one_line(two_family_store, capsys,
                                                                    tmp_path):
    path, _ = two_family_store
    one_line_refusal(capsys, ["export", "--store", str(path), "--family", "order:2", "--out",
                              str(tmp_path)],
                     f"{path}: no finished run with a finite score matches in family order:2")


# ---- bench ---------------------------------------------------------------------------------

def test_bench_times_the_objective_through_the_map():
    family = get_family("order:2", 3)
    theta = np.random.default_rng(0).uniform(-0.1, 0.1, (BATCH, 1))
    us = family_us(get_problem("oscillator"), family, np.array(adams_bashforth(2) + (0.0,)),
                   theta)
    assert set(us) == {"family_us", "family_free_us", "family_batched_us",
                       "family_free_batched_us"}
    assert all(np.isfinite(v) and v > 0 for v in us.values())


def test_bench_refuses_a_family_without_parameters_in_one_line(capsys):
    one_line_refusal(capsys, ["bench", "--problem", "oscillator", "--params", "2", "--family",
                              "order:2"], "--family order:2 with N = 2 is Adams-Bashforth 2")
