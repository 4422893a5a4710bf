"""The engineer's path: tuning starts at the best named operator that runs, searches the
consistent family from N = 2, and operators pass between commands as operator.json files."""
import json
import math

import numpy as np
import pytest

from arso_bench.analysis.classical_start import candidates, classical_start, scorer
from arso_bench.analysis.ensemble import EnsembleObjective
from arso_bench.engine.simulation import performance_index
from arso_bench.engine.trajectory import run as run_trajectory
from arso_bench.family import get_family
from arso_bench.operators import OPERATORS, adams_bashforth
from arso_bench.registry import get_problem
from arso_bench.scoring import J_scale, score

from commands import in_process, said

ARSO2 = (1.50358, -0.503)  # Beale & Cook 1978, Table 1a: sum(lambda) - 1 = 5.8e-4
# Digits that no short decimal carries: a round trip through text or float32 would lose them.
AWKWARD = (1 + 2 ** -40 + 1 / 3, -1 / 3 - 2 ** -40)


def _score(problem, lambdas) -> float:
    return float(score(performance_index(problem, np.array(lambdas)), J_scale(problem)))


def _json(*args):
    r = in_process(*args, "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def _optimize(*args):
    return _json("optimize", "--problem", "aircraft6", "--optimizer", "nelder-mead",
                 "--budget", "60", *args)


def _refused(r, *words):
    lines = said(r.stderr)
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert lines[0].startswith("arso-bench: error: ") and all(w in lines[0] for w in words), \
        lines[0]


# ---- the start -------------------------------------------------------------------------------

@pytest.mark.parametrize("name, runs", [("aircraft6", {"ab2"}),  # delayed Tustin aborts
                                        ("oscillator", {"ab2", "delayed-tustin"})])
def test_the_default_start_of_optimize_is_the_named_operator_of_N_with_the_lowest_score(name,
                                                                                        runs):
    p = get_problem(name)
    named = {op.name: op.lambdas for op in OPERATORS.values()
             if op.lambdas is not None and len(op.lambdas) == 2}
    scores = {n: _score(p, lam) for n, lam in named.items()}
    assert set(named) == {"delayed-tustin", "ab2"}
    assert {n for n, s in scores.items() if math.isfinite(s)} == runs
    best = min(scores, key=scores.get)
    out = _json("optimize", "--problem", name, "--optimizer", "nelder-mead", "--budget", "60")
    assert out["start"] == {"name": best, "lambdas": list(named[best]), "score": scores[best],
                            "kind": "classical"}
    assert out["score_ab"] == {"name": "ab2", "score": scores["ab2"]}
    assert out["score"] <= scores[best]  # the run starts there: it cannot end worse


def test_the_text_states_the_start_and_prints_its_score_and_AB_N_beside_the_result():
    p = get_problem("aircraft6")
    s = _score(p, adams_bashforth(3))
    r = in_process("optimize", "--problem", "aircraft6", "--optimizer", "nelder-mead",
                   "--params", "3", "--budget", "60")
    lines = r.stdout.splitlines()
    assert lines[1] == ("start: ab3 = " + ", ".join(repr(v) for v in adams_bashforth(3))
                        + f", score {s:.4g} (the best named operator of N = 3 that runs)")
    assert f"(start ab3 {s:.4g}, AB3 {s:.4g}); " in r.stdout


def test_classical_start_takes_the_lowest_finite_score_in_the_family_and_falls_back_to_fd():
    consistent2 = get_family("consistent", 2)
    assert [n for n, _ in candidates(consistent2)] == ["delayed-tustin", "ab2"]
    assert [n for n, _ in candidates(get_family("order:2", 2))] == ["ab2"]
    assert [n for n, _ in candidates(get_family("free", 1))] == ["fd", "ab1"]
    assert candidates(get_family("free", 7)) == []
    table = {(0.5, 0.5): -1.0, (1.5, -0.5): -2.0}
    start = classical_start(lambda lam: table[tuple(lam)], consistent2)
    assert (start.name, start.lambdas, start.score, start.kind) == \
        ("ab2", (1.5, -0.5), -2.0, "classical")
    table[1.5, -0.5] = math.inf  # AB2 aborts: the better of those that run
    assert classical_start(lambda lam: table[tuple(lam)], consistent2).name == "delayed-tustin"
    none_runs = classical_start(lambda lam: math.inf, consistent2)
    assert (none_runs.name, none_runs.lambdas, none_runs.kind) == ("fd", (1.0, 0.0), "default")
    in_order2 = classical_start(lambda lam: math.inf, get_family("order:2", 3))
    assert (in_order2.name, in_order2.lambdas) == ("ab2", (1.5, -0.5, 0.0))
    assert classical_start(lambda lam: 0.0, get_family("free", 1)).name == "fd"  # a tie


def test_the_ensemble_scorer_is_the_training_objective():
    problems = [get_problem(f"aircraft6:{v}") for v in ("input1", "scaled-1")]
    objective = EnsembleObjective(problems, 2, rule="worst", budget=2)
    for lam in ((1.5, -0.5), (0.5, 0.5)):
        assert scorer(problems, "worst")(np.array(lam)) == objective.score(np.array(lam))


def test_start_by_name_and_by_file_give_the_same_lambdas(tmp_path):
    assert in_process("export", "--problem", "aircraft6", "--operator", "ab4",
                      "--out", str(tmp_path)).returncode == 0
    by_name = _optimize("--params", "4", "--start", "ab4")
    by_file = _optimize("--params", "4", "--start", str(tmp_path / "operator.json"))
    assert by_name["start"]["lambdas"] == by_file["start"]["lambdas"] == list(adams_bashforth(4))
    assert by_file["start"]["name"] == str(tmp_path / "operator.json")
    assert by_name["lambdas"] == by_file["lambdas"]


def test_bad_starts_and_operator_files_are_one_line(tmp_path):
    text, alien, bad = tmp_path / "text.json", tmp_path / "alien.json", tmp_path / "bad.json"
    text.write_text("not json")
    alien.write_text(json.dumps({"schema": "other/1", "lambdas": [1.0]}))
    bad.write_text(json.dumps({"schema": "arso-bench/operator/1", "lambdas": ["x"]}))
    tune = ("optimize", "--problem", "aircraft6", "--optimizer", "nelder-mead", "--budget", "5")
    _refused(in_process(*tune, "--start", "no-such-op"), "--start", "no-such-op")
    _refused(in_process(*tune, "--start", "rk4"), "--start", "not a lambda-operator")
    _refused(in_process(*tune, "--params", "2", "--start", "ab3"),
             "--start (ab3) has 3 values for --params 2")
    _refused(in_process(*tune, "--start", str(text)), str(text), "not JSON")
    _refused(in_process(*tune, "--start", str(alien)), str(alien), "schema 'other/1'")
    _refused(in_process(*tune, "--start", str(bad)), str(bad), "'lambdas' must be")
    _refused(in_process(*tune, "--params", "2", "--start", "1.5,-0.4"),
             "not in family consistent", "--family free")
    for command in ("simulate", "stability"):
        _refused(in_process(command, "--problem", "aircraft6", "--operator", str(alien)),
                 str(alien), "not an operator card")
        _refused(in_process(command, "--problem", "aircraft6", "--operator", "no-such-op"),
                 "no-such-op", "operator.json")
    _refused(in_process("evaluate", "--problem", "aircraft6", "--operators", str(bad)), str(bad))
    missing = tmp_path / "missing" / "operator.json"
    for command in ("simulate", "export", "operator"):  # without --problem and with it
        out = ["--out", str(tmp_path / "o")] if command == "export" else []
        _refused(in_process(command, "--operator", str(missing), *out),
                 f"cannot read {missing}", "No such file")
        _refused(in_process(command, "--problem", "aircraft6", "--operator", str(missing), *out),
                 f"cannot read {missing}")
    _refused(in_process("dynamic-errors", "--operators", f"ab2,{text}"), str(text), "not JSON")


# ---- the family ------------------------------------------------------------------------------

@pytest.mark.parametrize("N", [2, 3])
def test_consistent_is_the_default_family_from_N_2_and_free_at_N_1(N):
    out = _optimize("--params", str(N))
    assert out["family"] == "consistent"
    assert abs(math.fsum(out["lambdas"]) - 1.0) <= 1e-12
    assert _optimize("--params", "1")["family"] == "free"
    free = _optimize("--params", str(N), "--family", "free", "--start", "1" + ",0" * (N - 1))
    assert free["family"] == "free" and free["start"]["kind"] == "given"
    assert abs(math.fsum(free["lambdas"]) - 1.0) > 1e-12  # the free search leaves sum = 1


def test_the_help_of_the_tuning_commands_says_the_default_family():
    for command in ("optimize", "generalize"):
        r = in_process(command, "--help")
        assert "consistent from N = 2; free at N = 1" in " ".join(r.stdout.split())


def test_generalize_and_robust_tuning_state_their_start_and_search_consistent():
    out = _json("generalize", "--problem", "aircraft6", "--train", "input1", "--test",
                "input2", "--optimizer", "nelder-mead", "--budget", "60")
    p = get_problem("aircraft6:input1")
    best = min(("delayed-tustin", "ab2"), key=lambda n: _score(p, OPERATORS[n].lambdas))
    assert out["start"]["name"] == best and out["family"] == "consistent"
    assert abs(math.fsum(out["tests"][0]["lambdas_direct"]) - 1.0) <= 1e-12
    train = ("input1", "scaled-1")
    robust = _json("optimize", "--problem", "aircraft6", "--optimizer", "nelder-mead",
                   "--budget", "60", "--train", ",".join(train))
    objective = scorer([get_problem(f"aircraft6:{v}") for v in train], "worst")
    scores = {n: objective(np.array(OPERATORS[n].lambdas)) for n in ("delayed-tustin", "ab2")}
    assert robust["start"]["name"] == min(scores, key=scores.get)
    assert robust["start"]["score"] == min(scores.values())


# ---- warnings and comparisons ----------------------------------------------------------------

@pytest.mark.parametrize("lambdas, says", [(ARSO2, "time runs 0.058 % fast"),
                                           ((1.2, -0.25), "time runs 5 % slow")])
def test_an_inconsistent_operator_is_warned_of_in_one_line_and_AB2_is_not(lambdas, says,
                                                                          tmp_path):
    given = ",".join(map(repr, lambdas))
    for args in (("simulate",), ("export", "--out", str(tmp_path))):
        r = in_process(*args, "--problem", "aircraft6", "--lambdas", given)
        lines = said(r.stderr)
        assert r.returncode == 0 and len(lines) == 1, r.stderr
        assert lines[0].startswith("arso-bench: warning: the operator has order 0 ")
        assert says in lines[0]
        r = in_process(*args, "--problem", "aircraft6", "--operator", "ab2")
        assert r.returncode == 0 and said(r.stderr) == []


def test_simulate_over_a_longer_horizon_puts_AB_N_beside_and_says_if_the_advantage_holds():
    p, tuned = get_problem("aircraft6"), (1.5268789753303282, -0.5268789753303282)

    def decades(horizon):
        J, J_ab = (run_trajectory(p, lam, None, horizon).J for lam in (tuned, (1.5, -0.5)))
        return float(np.mean(np.log10(J / J_ab))), J_ab

    short, _ = decades(None)
    long, J_ab = decades(300.0)
    assert short < 0  # tuned on the 30 s run: better than AB2 there
    args = ("simulate", "--problem", "aircraft6", "--lambdas", ",".join(map(repr, tuned)),
            "--horizon", "300")
    out = _json(*args)["ab"]
    assert out["name"] == "ab2" and out["J"] == dict(zip(p.state_names, J_ab.tolist()))
    assert out["decades"] == pytest.approx(long, abs=1e-12)
    assert out["decades_default_horizon"] == pytest.approx(short, abs=1e-12)
    assert out["advantage_holds"] is (long < 0)
    text = in_process(*args).stdout
    assert "J AB2" in text
    assert f"against AB2: {short:+.3g} decades over 30 s, {long:+.3g} over 300 s" in text
    assert text.rstrip().endswith("the advantage " + ("holds" if long < 0 else "does not hold")
                                  + " over 300 s")
    assert "AB2" not in in_process(*args[:-2]).stdout  # without --horizon, no comparison


# ---- operators as files ----------------------------------------------------------------------

def test_an_exported_operator_passes_on_bit_for_bit(tmp_path):
    given = ",".join(map(repr, AWKWARD))
    assert in_process("export", "--problem", "aircraft6:input2", "--lambdas", given,
                      "--out", str(tmp_path)).returncode == 0
    card = str(tmp_path / "operator.json")
    sim = _json("simulate", "--operator", card)  # the card's problem is the default
    assert (sim["problem"], sim["variant"]) == ("aircraft6", "input2")
    assert [v.hex() for v in sim["lambdas"]] == [v.hex() for v in AWKWARD]
    assert sim["operator"] == card
    direct = _json("simulate", "--problem", "aircraft6:input2", "--lambdas", given)
    assert sim["J"] == direct["J"]
    stab = _json("stability", "--problem", "aircraft6", "--operator", card)
    assert stab["lambdas"] == list(AWKWARD)
    ev = _json("evaluate", "--problem", "aircraft6", "--operators", f"ab2,{card}")
    assert ev["results"][1]["lambdas"] == list(AWKWARD)
    assert ev["results"][1]["J"] == _json("evaluate", "--problem", "aircraft6", "--operators",
                                          "", "--lambdas", given)["results"][0]["J"]
    dyn = _json("dynamic-errors", "--operators", card, "--lambdas", given)
    assert dyn["methods"][0]["method"] == card
    assert {k: v for k, v in dyn["methods"][0].items() if k != "method"} == \
        {k: v for k, v in dyn["methods"][1].items() if k != "method"}


# ---- robust tuning ---------------------------------------------------------------------------

TRAIN = ("--problem", "aircraft6", "--params", "2", "--train", "input1,input2,scaled-1")
REMARK = "the robust operator scores worse on its own training objective"


def test_robust_tuning_says_when_it_stopped_short_of_its_objective():
    # ARSO's vector rule over 18 (state, input) components accepts few trials in 200.
    args = ("optimize", *TRAIN, "--optimizer", "arso", "--budget", "200", "--aggregate", "stack")
    out = _json(*args)
    assert out["training_objective"]["robust"] > out["training_objective"]["single"]
    assert out["stopped_short"] is True
    r = in_process(*args)
    assert [line for line in r.stdout.splitlines() if line.startswith(REMARK)] == [
        f"{REMARK} than the one tuned on input1 alone: arso stopped short of the objective's "
        "optimum; try more budget or another optimizer"]


def test_robust_tuning_that_reaches_its_objective_says_nothing_of_it():
    args = ("optimize", *TRAIN, "--optimizer", "nelder-mead", "--budget", "3000")
    out = _json(*args)
    assert out["training_objective"]["robust"] <= out["training_objective"]["single"]
    assert out["stopped_short"] is False
    assert REMARK not in in_process(*args).stdout
