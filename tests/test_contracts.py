"""Contracts pinned on hand-computed values: a small wrong change to a formula, coefficient,
seed rule or statistic makes one of these fail (each was checked against such a change)."""
import hashlib
import json
import math
from fractions import Fraction

import numpy as np
import pytest

from arso_bench import (Problem, State, adams_bashforth, get_problem, performance_index,
                        reference)
from arso_bench.harness.plan import ENTROPY, RunSpec, canonical, frozen_options, plan, seeds
from arso_bench.scoring import dominates, score
from arso_bench.report import runtimes

# Adams-Bashforth, newest first (Hairer, Norsett, Wanner I, Table III.1.1).
AB = {1: [Fraction(1)],
      2: [Fraction(3, 2), Fraction(-1, 2)],
      3: [Fraction(n, 12) for n in (23, -16, 5)],
      4: [Fraction(n, 24) for n in (55, -59, 37, -9)],
      5: [Fraction(n, 720) for n in (1901, -2774, 2616, -1274, 251)],
      6: [Fraction(n, 1440) for n in (4277, -7923, 9982, -7298, 2877, -475)]}


@pytest.mark.parametrize("k", AB)
def test_adams_bashforth_coefficients_exact(k):
    assert adams_bashforth(k) == tuple(float(c) for c in AB[k])


@pytest.mark.parametrize("J, J_best, expected", [
    ((1.0, 2.0), (1.0, 3.0), True),     # one strictly better, the other tied
    ((0.5, 0.5), (1.0, 1.0), True),
    ((1.0, 2.0), (1.0, 2.0), False),    # ties everywhere: weak dominance is not a success
    ((1.0, 3.0), (2.0, 2.0), False),    # better in one, worse in another
    ((2.0, 2.0), (1.0, 3.0), False),
    ((1.0, 2.0, 3.0), (1.0, 2.0, 3.0 + 1e-12), True),
    ((1.0, 2.0, 3.0 + 1e-12), (1.0, 2.0, 3.0), False),
    ((np.inf, 0.0), (np.inf, np.inf), False),  # an aborted J dominates nothing
    ((np.nan, 0.0), (1.0, 1.0), False),
    ((1.0, 0.0), (np.inf, np.inf), True),      # any finite J beats an aborted one
])
def test_dominance_definition(J, J_best, expected):
    assert dominates(np.array(J), np.array(J_best)) is expected


def test_score_in_decades_on_a_hand_computed_case():
    scale = np.array([10.0, 1.0])
    # mean(log10(1/10), log10(1000/1)) = (-1 + 3) / 2 = 1 decade worse
    assert score(np.array([1.0, 1000.0]), scale) == pytest.approx(1.0, abs=1e-15)
    assert type(score(np.array([1.0, 1000.0]), scale)) is float  # (n,) gives a float
    assert score(np.array([0.01, 0.1]), scale) == pytest.approx(-2.0, abs=1e-15)
    batch = score(np.array([[1.0, 1000.0], [0.01, 0.1], [np.inf, 1.0], [np.nan, 1.0]]), scale)
    assert batch[:2] == pytest.approx([1.0, -2.0], abs=1e-15)
    assert batch[2] == np.inf and batch[3] == np.inf
    assert score(np.array([np.nan, 1.0]), scale) == np.inf
    assert score(np.array([1.0, np.inf]), scale) == np.inf
    # an exact zero counts as 1e-300, not -inf
    assert score(np.array([0.0, 1.0]), scale) == pytest.approx((-301.0 + 0.0) / 2)
    assert score(np.array([[0.0, 1.0]]), scale)[0] == pytest.approx((-301.0 + 0.0) / 2)


def test_seeds_are_the_children_of_the_entropy():
    root = np.random.SeedSequence(1978)
    expected = [int(c.generate_state(1, np.uint32)[0]) for c in root.spawn(3)]
    assert seeds(3) == expected and ENTROPY == 1978
    assert seeds(3, 7) == seeds(3, 7) and seeds(2, 7) == seeds(3, 7)[:2]
    assert set(seeds(3, 7)).isdisjoint(seeds(3, 8)) and len(set(seeds(3, 7))) == 3
    specs = list(plan(["p"], [("o", {})], [1], 2, 5, entropy=7))
    assert [s.seed for s in specs] == seeds(2, 7)


def test_run_id_is_the_hash_of_the_canonical_spec():
    spec = RunSpec("p", "o", frozen_options({"b": 1, "a": 2.5}), 2, 11, 100, (1.0, 0.0))
    text = ('{"N":2,"budget":100,"optimizer":"o","options":{"a":2.5,"b":1},"problem":"p",'
            '"seed":11,"start":[1.0,0.0]}')
    assert canonical(spec.as_dict()) == text
    assert spec.run_id == hashlib.sha256(text.encode()).hexdigest()[:16]
    assert RunSpec.from_dict(json.loads(text)) == spec
    with pytest.raises(AttributeError):
        spec.seed = 1  # frozen: a spec is its run id
    with pytest.raises(TypeError):
        plan(["p"], [("o", {})], [1], 1, 5, 7)  # entropy is keyword-only
    assert list(plan(["p"], [("o", {})], [1], 1, 5, start=[1])) [0].start == (1.0,)


def _decay_problem(**kw):
    return Problem("decay", (State("x"),), lambda x, u: (-x[0],), lambda t: (0.0,),
                   x0=(1.0,), T=0.5, horizon=3.0, **kw)


def test_reference_is_rk4_at_T_over_ten():
    # x' = -x: RK4 at step h multiplies x by R(-h) = 1 - h + h^2/2 - h^3/6 + h^4/24
    h = 0.05
    R = 1 - h + h**2 / 2 - h**3 / 6 + h**4 / 24
    expected = R ** (10 * np.arange(7))
    assert reference(_decay_problem())[:, 0] == pytest.approx(expected, rel=1e-14)
    h = 0.1
    R5 = 1 - h + h**2 / 2 - h**3 / 6 + h**4 / 24
    assert reference(_decay_problem(ref_substeps=5))[:, 0] == pytest.approx(
        R5 ** (5 * np.arange(7)), rel=1e-14)


# report/runtimes on hand-made records

def _record(run_id, optimizer, seed, score_, J, N=2, options=None, status="budget"):
    return {"run_id": run_id, "problem": "p", "optimizer": optimizer, "options": options or {},
            "N": N, "seed": seed, "score": score_, "J": J, "status": status, "variant": None,
            "evaluations": 10 * seed, "wall_seconds": float(seed), "cpu_seconds": 2.0 * seed}


def test_label_and_groups():
    a = _record("a", "arso", 2, -1.0, [1, 1])
    b = _record("b", "arso", 1, -1.0, [1, 1])
    c = _record("c", "arso", 1, -1.0, [1, 1], options={"rule": "score", "F": 5})
    assert runtimes.label(c) == "arso[F=5,rule=score]" and runtimes.label(a) == "arso"
    g = runtimes.groups([a, c, b])
    assert list(g) == [("p", "arso", 2), ("p", "arso[F=5,rule=score]", 2)]
    assert [r["run_id"] for r in g[("p", "arso", 2)]] == ["b", "a"]


def test_runtime_and_curve():
    trace = runtimes.as_arrays({"evaluations": [1, 4, 9], "score": [None, -0.5, -2.0]})
    assert trace["score"][0] == np.inf
    assert runtimes.runtime(trace, -0.5) == 4.0 and runtimes.runtime(trace, -0.6) == 9.0
    assert runtimes.runtime(trace, -2.5) == math.inf and runtimes.runtime(None, 0.0) == math.inf
    assert runtimes.runtime(trace, math.inf) == math.inf
    c = runtimes.curve(trace, np.array([0, 1, 3, 4, 8, 9, 100]))
    assert np.isnan(c[0]) and list(c[1:]) == [np.inf, np.inf, -0.5, -0.5, -2.0, -2.0]
    assert np.isnan(runtimes.curve(None, np.array([1]))).all()


def test_quartiles_take_the_lower_value():
    assert runtimes.quartiles([4.0, 1.0, 3.0, 2.0]) == (1.0, 2.0, 3.0)
    assert runtimes.quartiles([1.0, 2.0, math.inf]) == (1.0, 2.0, 2.0)
    assert all(math.isnan(q) for q in runtimes.quartiles([]))


def test_front_uses_the_strict_rule():
    recs = [_record("a", "x", 1, 0, [1.0, 2.0]), _record("b", "x", 2, 0, [1.0, 2.0]),
            _record("c", "x", 3, 0, [2.0, 1.0]), _record("d", "x", 4, 0, [2.0, 2.0]),
            _record("e", "x", 5, 0, None), _record("f", "x", 6, 0, [None, 1.0])]
    assert runtimes.front(recs) == {"a", "b", "c"}  # equal J do not dominate each other


def test_summary_row_by_hand():
    recs = [_record("a", "x", 1, -1.0, [1.0, 1.0]), _record("b", "x", 2, -0.95, [1.0, 2.0]),
            _record("c", "x", 3, None, None, status="error"),
            _record("d", "y", 1, -0.5, [0.5, 3.0])]
    traces = {"a": runtimes.as_arrays({"evaluations": [1, 5], "score": [0.0, -1.0]}),
              "b": runtimes.as_arrays({"evaluations": [2, 8], "score": [0.0, -0.95]})}
    rows = {r["optimizer"]: r for r in runtimes.summary(recs, traces)}
    x, y = rows["x"], rows["y"]
    assert x["runs"] == 3 and x["errors"] == 1 and x["best_known"] == -1.0
    assert (x["score_q25"], x["score_median"], x["score_q75"]) == (-1.0, -0.95, -0.95)
    assert x["share_within_1"] == pytest.approx(2 / 3) and x["share_within_0.01"] == \
        pytest.approx(1 / 3)
    assert x["share_within_0.1"] == pytest.approx(2 / 3)
    assert x["evals_to_0.1"] == 8.0 and x["evals_to_0.01"] == math.inf
    assert x["evals_to_1"] == 2.0  # 1, 2 and inf: the median is 2
    assert x["evaluations_median"] == 20.0 and x["wall_seconds_median"] == 2.0
    assert x["cpu_seconds_median"] == 4.0
    assert x["share_on_front"] == pytest.approx(1 / 3)  # a; b is dominated by a, c has no J
    assert y["share_on_front"] == 1.0 and y["share_within_0.1"] == 0.0
    assert y["variant"] is None and x["problem"] == "p" and x["N"] == 2


def test_J_scale_is_the_signal_and_one_for_a_state_that_never_moves():
    from arso_bench.scoring import J_scale, still_states
    p = Problem("decay-still", (State("x"), State("c")), lambda x, u: (-x[0], 0.0),
                lambda t: (0.0,), x0=(1.0, 2.0), T=0.5, horizon=3.0)
    # x* = exp(-t) on t = 0.5, 1, ..., 3: the RMS of its excursion 1 - exp(-t) from x(0).
    t = 0.5 * np.arange(1, 7)
    assert J_scale(p)[0] == pytest.approx(np.sqrt(np.mean((1 - np.exp(-t)) ** 2)), rel=1e-6)
    assert J_scale(p)[1] == 1.0 and still_states(p) == ["c"]
    # The error of holding x at x(0), lambda = 0: the operator that does not integrate.
    assert performance_index(p, [0.0])[0] == pytest.approx(J_scale(p)[0], rel=1e-12)


def test_J_scale_exists_where_forward_difference_aborts():
    from arso_bench.scoring import J_scale, not_integrating, score
    stiff = Problem("stiff", (State("x", bound=100.0),), lambda x, u: (-10.0 * x[0],),
                    lambda t: (0.0,), x0=(1.0,), T=0.5, horizon=3.0)
    assert np.isinf(performance_index(stiff, [1.0])).all()  # fd multiplies x by -4 per step
    # x* = exp(-10 t) is 1 - x* ~ 1 from x(0) at every sample after the start.
    assert J_scale(stiff)[0] == pytest.approx(1.0, abs=1e-2)
    assert not_integrating(performance_index(stiff, [1.0]), J_scale(stiff)) == [0]
    held = performance_index(stiff, [0.0])
    assert score(held, J_scale(stiff)) == pytest.approx(0.0, abs=1e-12)
    assert not_integrating(held, J_scale(stiff)) == []


def test_named_operator_table():
    from arso_bench.operators import OPERATORS, Operator
    assert OPERATORS["fd"].lambdas == (1.0,) and OPERATORS["fd"].evals_per_step == 1
    assert OPERATORS["delayed-tustin"].lambdas == (0.5, 0.5)
    for k in range(1, 7):
        assert OPERATORS[f"ab{k}"].lambdas == adams_bashforth(k)
        assert OPERATORS[f"ab{k}"].evals_per_step == 1
    assert (OPERATORS["milne-reynolds"].lambdas, OPERATORS["milne-reynolds"].evals_per_step) \
        == (None, 2)
    assert (OPERATORS["rk4"].lambdas, OPERATORS["rk4"].evals_per_step) == (None, 4)
    assert Operator("x", (1.0,)).evals_per_step == 1 and Operator("x", (1.0,)).T is None
    realtime = {"rtrk-2": 2, "rtrk-3": 3, "rtrk-4": 4, "rtpc-2": 2, "rtam-4": 2, "rtpc-233": 3,
                "rk4-stage-u": 4}
    for name, evals in realtime.items():
        assert (OPERATORS[name].lambdas, OPERATORS[name].evals_per_step) == (None, evals)
    assert list(OPERATORS) == ["fd", "delayed-tustin", *(f"ab{k}" for k in range(1, 7)),
                               "milne-reynolds", "rk4", *realtime]
    with pytest.raises(AttributeError):
        OPERATORS["fd"].lambdas = (2.0,)  # frozen: named operators are data


def test_get_operator_by_name_or_a_value_error_listing_them():
    from arso_bench.operators import get_operator
    assert get_operator("ab2").lambdas == (1.5, -0.5)
    with pytest.raises(ValueError, match=r"unknown operator 'ab9'; known: fd, delayed-tustin"):
        get_operator("ab9")


def test_as_lambdas_shapes():
    from arso_bench.operators import as_lambdas
    assert as_lambdas([1.5, -0.5]).shape == (2,) and as_lambdas([1]).shape == (1,)
    assert as_lambdas([[1.0], [2.0]]).shape == (2, 1)
    assert as_lambdas([[1.0, 0.0]]).dtype == np.float64
    for bad in (1.0, [], np.zeros((2, 0)), np.zeros((1, 1, 1))):
        with pytest.raises(ValueError, match="lambdas must have shape"):
            as_lambdas(bad)


@pytest.mark.parametrize("bad, first", [
    ((np.nan, 0.5), r"\[nan, 0.5\]"), ((1.5, -np.inf), r"\[1.5, -inf\]"),
    ([[1.5, -0.5], [1.4, -0.4], [np.inf, 0.0], [np.nan, 1.0]], r"\[inf, 0.0\]")])
def test_a_non_finite_operator_is_refused_naming_its_first_bad_row_not_scored_aborted(bad, first):
    # J = +inf means a run that left its bounds; a NaN operator has no run to speak of.
    from arso_bench.linear.stability import run_stability
    from arso_bench.engine.trajectory import run

    p = get_problem("oscillator")
    with pytest.raises(ValueError, match="lambdas must be finite, got " + first):
        performance_index(p, bad)
    if np.ndim(bad) == 1:
        for call in (run, run_stability):
            with pytest.raises(ValueError, match="lambdas must be finite, got " + first):
                call(p, bad)


def test_quartiles_exact_percentiles_and_ecdf_targets():
    assert runtimes.quartiles(np.arange(101.0)) == (25.0, 50.0, 75.0)
    assert len(runtimes.quartiles([])) == 3
    d = np.array(runtimes.ECDF_DISTANCES)
    assert len(d) == 10 and d[0] == 1.0 and d[-1] == pytest.approx(1e-3, rel=1e-12)
    assert d[1:] / d[:-1] == pytest.approx(np.full(9, 10 ** (-1 / 3)), rel=1e-12)
    assert runtimes.DISTANCES == (1.0, 0.1, 0.01)


def test_best_known_is_the_lowest_score_and_within_d_includes_the_boundary():
    recs = [_record("a", "x", 1, -0.5, [1.0, 1.0]), _record("b", "x", 2, -1.0, [1.0, 1.0]),
            _record("c", "x", 3, 0.0, [2.0, 2.0])]
    assert runtimes.best_known(recs)[("p", 2)]["run_id"] == "b"
    tie = recs + [_record("d", "y", 1, -1.0, [1.0, 1.0])]
    assert runtimes.best_known(tie)[("p", 2)]["run_id"] == "b"  # a tie keeps the first stored
    [row] = runtimes.summary(recs, {})
    assert row["best_known"] == -1.0
    assert row["share_within_1"] == 1.0  # c is exactly 1 decade from the best
    assert row["share_within_0.1"] == pytest.approx(1 / 3)
