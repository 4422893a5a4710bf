"""The operator card: its figures against independent computations, the ``operator`` command
and the report's "Operator card" section."""
import json
import math
import shutil

import numpy as np
import pytest

import outside_package
from arso_bench.analysis.operator_card import (CLASSICS, T_RTOL, largest_stable_T, modes,
                                               run_ends)
from arso_bench.analysis.dynamic_errors import lambda_method, root_error
from arso_bench.export.c_timing import c_timing
from arso_bench.export import export
from arso_bench.export.card import operator_card
from arso_bench.harness.store import Store
from arso_bench.linear.linearisation import eigenvalues
from arso_bench.linear.stability import real_axis_limit
from arso_bench.operators import OPERATORS
from arso_bench.registry import get_problem
from arso_bench.report.card import best_per_N
from arso_bench.scoring import J_scale, score

from commands import in_process

AB2 = OPERATORS["ab2"].lambdas
HAS_CC = any(map(shutil.which, ("cc", "gcc", "clang")))


@pytest.fixture
def outside(tmp_path, monkeypatch):
    outside_package.install(tmp_path, monkeypatch)
    return tmp_path


@pytest.fixture(scope="module")
def ab2_card():
    return operator_card(get_problem("aircraft6"), AB2, "test", [])


def test_ab2_on_aircraft6_meets_order_2_and_scores_as_evaluate_does(ab2_card):
    problem = get_problem("aircraft6")
    done = in_process("evaluate", "--problem", "aircraft6", "--operators", "ab2", "--json")
    assert done.returncode == 0, done.stderr
    J = json.loads(done.stdout)["results"][0]["J"]
    expected = score(np.array([J[s] for s in problem.state_names]), J_scale(problem))
    card = ab2_card
    assert card["order_conditions"]["order"] == 2
    assert card["score"] == expected
    this, ab = card["comparison"][:2]
    # AB-N beside AB2 is AB2 itself: the same lambdas, J and score.
    assert ab["operator"] == "ab2" and ab["lambdas"] == card["lambdas"] == this["lambdas"]
    assert ab["J"] == this["J"] == card["J"] and ab["score"] == card["score"]
    assert [c["operator"] for c in card["comparison"][2:]] == list(CLASSICS)
    assert {"rk4", "rtrk-2", "rtrk-4", "rtpc-2", "rtam-4", "milne-reynolds"} <= set(CLASSICS)
    rk4 = next(c for c in card["comparison"] if c["operator"] == "rk4")
    assert rk4["evals_per_step"] == 4 and rk4["lambdas"] is None
    # RK4 at the same T is more accurate than AB2 on aircraft6 (score -1.12 against -1.08).
    assert rk4["score"] < card["score"] < 0


def test_the_card_is_json_as_it_stands(ab2_card):
    assert json.loads(json.dumps(ab2_card, allow_nan=False)) == ab2_card


def test_largest_stable_T_of_ab2_is_the_real_axis_limit_over_the_fast_eigenvalue():
    # dc-motor-stiff is linear with real eigenvalues -1000 and -10 (1/s): AB2's stable
    # interval on the real axis is [-1, 0), so T_max = 1 / |mu_fast| = 1.00001 ms, where the
    # problem's own T = 2.5 ms is unstable.
    problem = get_problem("dc-motor-stiff")
    mu = eigenvalues(problem)
    assert np.abs(mu.imag).max() == 0
    q_star = real_axis_limit(AB2)
    assert q_star == pytest.approx(-1.0, abs=1e-9)
    exact = q_star / mu.real.min()
    r = largest_stable_T(problem, AB2)
    assert r["criterion"] == "run and linearised margin" and not r["at_least"]
    # The bisection stops within T_RTOL below the rule's edge, which the verdict's tolerance
    # puts above the exact limit by ~2e-5 relative.
    assert abs(r["T"] / exact - 1) <= T_RTOL
    assert abs(r["linearised_T"] / exact - 1) <= T_RTOL
    assert r["ratio"] == r["T"] / problem.T and r["ratio"] < 1
    # The run alone ends well beyond the linear limit: the margin decides here.
    assert run_ends(problem, np.array(AB2), 1.05 * exact) is False
    assert run_ends(problem, np.array(AB2), 0.99 * exact) is True


def test_largest_stable_T_of_forward_difference_is_twice_that_of_ab2():
    # Real-axis limits -2 (fd) and -1 (ab2): on a problem whose fastest mode is real the
    # largest stable T of fd is twice AB2's.
    problem = get_problem("dc-motor-stiff")
    fd, ab2 = (largest_stable_T(problem, OPERATORS[n].lambdas)["T"] for n in ("fd", "ab2"))
    assert fd / ab2 == pytest.approx(2.0, rel=2 * T_RTOL)


def test_errors_at_the_modes_are_those_of_dynamic_errors(ab2_card):
    m = ab2_card["modes"]
    q = np.array([complex(re, im) for re, im in m["q"]])
    assert np.allclose(m["root_error"], np.abs(root_error(lambda_method(AB2), q)), rtol=1e-12)
    # AB2's root error at a mode is ~ (5/12) |q|^2 for small q (Hairer, Norsett, Wanner III.1).
    slow = np.argmin(np.abs(q))
    assert m["root_error"][slow] == pytest.approx(5 / 12 * abs(q[slow]) ** 2, rel=0.05)
    assert len(m["gain_error"]) == len(m["phase_error"]) == len(q)


def test_gain_and_phase_at_the_modes_are_those_of_euler_in_closed_form():
    # Forward difference on x' = mu x + u, u = exp(i w t): X z = X + T (mu X + 1), so with
    # q = mu T and z = exp(i w T), H*/H = (i w T - q) / (z - 1 - q); the card takes w = |mu|.
    m = modes(get_problem("aircraft6"), (1.0,))
    for (re, im), gain, phase in zip(m["q"], m["gain_error"], m["phase_error"]):
        q = complex(re, im)
        ratio = (1j * abs(q) - q) / (np.exp(1j * abs(q)) - 1 - q)
        assert gain == pytest.approx(abs(ratio) - 1, rel=1e-9, abs=1e-12)
        assert phase == pytest.approx(np.angle(ratio), rel=1e-9, abs=1e-12)


def test_c_timing_is_measured_beside_ab_n(ab2_card):
    c = ab2_card["c_cost"]
    assert c["ab"] == "ab2"
    if not HAS_CC:
        assert c["ns_per_step"] is None and "compiler" in c["why"]
        return
    assert c["ns_per_step"] > 0 and c["ab_ns_per_step"] > 0
    assert math.isfinite(c["ratio_to_ab"])
    assert c["ratio_to_ab"] == c["ns_per_step"] / c["ab_ns_per_step"]
    # The same program for AB2 and AB-2: only noise parts them.
    assert 0.5 < c["ratio_to_ab"] < 2
    # The second measurement is the one kept in the cache.
    again = c_timing(get_problem("aircraft6"), AB2)
    assert again["cached"] and again["ns_per_step"] == c["ns_per_step"]


def test_a_problem_without_a_c_model_says_why(outside):
    problem = get_problem("vdp-branch")
    c = c_timing(problem, AB2)
    assert c["ns_per_step"] is None and c["ratio_to_ab"] is None
    assert c["why"].startswith("no C model") and "truth value" in c["why"]
    assert modes(problem, AB2)["q"] is None
    r = largest_stable_T(problem, AB2)
    assert r["criterion"] == "run only" and r["linearised_T"] is None and r["T"] > 0


def test_operator_json_round_trips_the_lambdas():
    done = in_process("operator", "--problem", "oscillator", "--lambdas", "1.50358,-0.503",
                      "--json")
    assert done.returncode == 0, done.stderr
    card = json.loads(done.stdout)
    assert card["lambdas"] == [1.50358, -0.503] and card["N"] == 2
    assert card["problem"] == "oscillator" and card["comparison"][1]["operator"] == "ab2"
    text = in_process("operator", "--problem", "oscillator", "--operator", "ab3")
    assert text.returncode == 0, text.stderr
    assert "order 3" in text.stdout and "largest stable T:" in text.stdout
    assert "\nab3 " in text.stdout and "\nrk4 " in text.stdout


def test_export_writes_the_card_that_operator_prints(tmp_path):
    export(get_problem("oscillator"), AB2, tmp_path)
    written = json.loads((tmp_path / "operator.json").read_text())
    done = in_process("operator", "--problem", "oscillator", "--operator", "ab2", "--json")
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)
    for card in (written, printed):
        card["c_cost"].pop("cached", None)  # the first measurement or the one kept
    assert {"comparison", "largest_stable_T", "stability", "modes", "c_cost"} <= set(written)
    same = set(printed) - {"command", "files"}
    assert {k: written[k] for k in same} == {k: printed[k] for k in same}


def test_operator_takes_the_best_run_of_a_store(local_store):
    records = [r for r in Store(local_store).records if r["N"] == 2 and r.get("lambdas")
               and r.get("score") is not None]
    best = min(records, key=lambda r: r["score"])
    done = in_process("operator", "--store", str(local_store), "--params", "2", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["lambdas"] == best["lambdas"]


@pytest.mark.parametrize("argv, words", [
    (["--problem", "oscillator", "--lambdas", "1.5,x"], "--lambdas"),
    (["--lambdas", "1.5,-0.5"], "--problem is required"),
    (["--problem", "oscillator", "--operator", "rk4"], "not a lambda-operator"),
    (["--problem", "no-such-problem", "--operator", "ab2"], "unknown problem"),
    (["--problem", "oscillator", "--lambdas", "1.5", "--operator", "ab2"], "exactly one"),
    (["--problem", "oscillator", "--lambdas", "1,0", "--family", "order:2"], "order:2")])
def test_bad_input_is_one_line_and_exit_2(argv, words):
    done = in_process("operator", *argv)
    assert done.returncode == 2 and done.stdout == ""
    lines = [l for l in done.stderr.splitlines() if not l.startswith("arso-bench: compil")]
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in done.stderr


def test_the_report_has_an_operator_card_section(local_store):
    records = Store(local_store).records
    best = best_per_N(records, "oscillator")
    assert sorted(best) == [1, 2]
    for N, r in best.items():
        finished = [s["score"] for s in records if s["N"] == N and s.get("lambdas")
                    and s.get("score") is not None]
        assert r["score"] == min(finished)
    text = (local_store / "report.md").read_text()
    section = text[text.index("## Operator card"):]
    table = section[section.index("### oscillator"):].split("\n\n")[1].splitlines()
    assert table[0].startswith("| N | lambdas | order | score | AB-N | RK4 | largest stable T")
    rows = {int(line.split("|")[1]): line.split("|")[2:-1] for line in table[2:]}
    assert sorted(rows) == [1, 2]
    for N, cells in rows.items():
        assert cells[0].strip() == ", ".join(f"{v:.6g}" for v in best[N]["lambdas"])
        T = largest_stable_T(get_problem("oscillator"), best[N]["lambdas"])
        assert cells[5].strip() == (">= " if T["at_least"] else "") + f"{T['T']:.4g}"
