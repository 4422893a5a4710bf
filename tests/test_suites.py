"""Suites, instances (NAME:VARIANT@T), seeded random inputs, and N = 8 for every optimizer."""
import warnings

import numpy as np
import pytest

from arso_bench import get_problem
from arso_bench.harness.plan import plan_suite, RunSpec, seeds
from arso_bench.harness.record import execute
from arso_bench.inputs import RandomInput, smooth_random
from arso_bench.registry import describe_problem, get_suite, list_suites, split_instance
from arso_bench.plugins import PluginError
from arso_bench.suites import Suite, SuiteError

from builtin import builtin


def test_budget_rule_and_params():
    s = Suite("s", (("oscillator", (1, 3)), ("vanderpol:random-2", range(2, 5))), per_N=100,
              fixed=7, seeds=2)
    assert [s.budget(N) for N in (1, 2, 8)] == [107, 207, 807]
    assert s.params == (1, 2, 3, 4) and s.rule() == "7 + 100 N"
    assert s.instances == ("oscillator", "vanderpol:random-2")


@pytest.mark.parametrize("bad", [dict(cells=()), dict(cells=(("oscillator", ()),)),
                                 dict(cells=(("oscillator", (0,)),)),
                                 dict(cells=(("oscillator", (1,)),), seeds=0),
                                 dict(cells=(("oscillator", (1,)),), per_N=0, fixed=0),
                                 dict(cells=(("oscillator", (1,)),), family="order:2")])
def test_inconsistent_suites_are_refused(bad):
    with pytest.raises(SuiteError):
        Suite("bad", **{"per_N": 1, **bad})


def test_plan_suite_gives_each_N_its_budget_and_shares_seeds():
    s = Suite("s", (("oscillator", (1, 2)), ("vanderpol", (4,))), per_N=50, seeds=2)
    specs = list(plan_suite(s, [("arso", {}), ("nelder-mead", {})], entropy=5))
    assert len(specs) == 2 * (2 + 1) * 2
    assert {(x.N, x.budget) for x in specs} == {(1, 50), (2, 100), (4, 200)}
    assert {x.seed for x in specs} == set(seeds(2, 5))
    assert [x.seed for x in specs[:6]] == [seeds(2, 5)[0]] * 6  # replicates outermost


def test_a_suite_searches_its_family_from_N_2_and_a_family_given_replaces_it():
    s = Suite("s", (("oscillator", (1, 2, 3)),), per_N=50, family="consistent")
    own = list(plan_suite(s, [("arso", {})]))
    assert [(x.N, x.family) for x in own] == [(1, "free"), (2, "consistent"), (3, "consistent")]
    given = list(plan_suite(s, [("arso", {})], families=["free", "order:2"]))
    assert [(x.N, x.family) for x in given][-2:] == [(3, "free"), (3, "order:2")]
    assert Suite("s", (("oscillator", (2,)),), per_N=1).family_at(2) == "free"


def test_builtin_suites():
    assert {name: get_suite(name).family for name in ("paper", "standard", "standard-quick",
                                                      "hard")} == {
        "paper": "free", "standard": "consistent", "standard-quick": "consistent",
        "hard": "consistent"}
    assert set(builtin("suites")) == {"paper", "standard", "standard-quick", "hard"} \
        <= set(list_suites())
    paper = get_suite("paper")
    assert paper.cells == (("aircraft6", (1, 2, 3, 4)), ("aircraft12", (1, 2)))
    assert paper.budget(1) == paper.budget(4) == 30000
    standard = get_suite("standard")
    systems = {split_instance(i)[0] for i in standard.instances}
    hard = {split_instance(i)[0] for i in get_suite("hard").instances}
    assert systems == set(builtin("problems")) - {"oscillator"} - hard
    assert standard.params == tuple(range(1, 9)) and standard.budget(8) == 800
    assert all(len([i for i in standard.instances if i.startswith(f"{s}:")]) >= 3
               for s in systems)
    # The T sweep: input1 at half and twice each system's own T, every instance buildable.
    for s in systems:
        T = describe_problem(s).T
        assert {split_instance(i)[2] for i in standard.instances if i.startswith(f"{s}:")} \
            == {None, T / 2, 2 * T}
    assert all(get_problem(i).T in (get_problem(split_instance(i)[0]).T * f for f in (0.5, 1, 2))
               for i in standard.instances)
    quick = get_suite("standard-quick")
    assert {split_instance(i)[0] for i in quick.instances} == systems


def test_instance_syntax():
    assert split_instance("cartpole:random-3@0.02") == ("cartpole", "random-3", 0.02)
    assert split_instance("aircraft6@0.25") == ("aircraft6", "", 0.25)
    assert split_instance("aircraft6:input2") == ("aircraft6", "input2", None)
    P = get_problem("cartpole@0.02")
    assert P.T == 0.02 and P.M == 500 and P.variant == "input1"
    assert get_problem("aircraft6@0.25").published == ()  # printed for T = 0.5 s only
    assert get_problem("aircraft6@0.5").published == get_problem("aircraft6").published != ()
    for bad, match in (("cartpole@0", "positive"), ("cartpole@x", "positive"),
                       ("cartpole@0.3", "does not divide"), ("cstr:random-x", "random-SEED"),
                       ("cstr:step", "valid: input1, input2, input3")):
        with pytest.raises(PluginError, match=match):
            get_problem(bad)


@pytest.mark.slow
def test_random_inputs_are_seeded_scaled_and_band_limited():
    scale = RandomInput(center=(320.0, 1.0), amplitude=(5.0, 0.2), cutoff=2.0)
    t = np.linspace(0.0, 10.0, 2001)
    u = np.array([smooth_random(scale, 3, 10.0)(s) for s in t])
    again = np.array([smooth_random(scale, 3, 10.0)(s) for s in t])
    other = np.array([smooth_random(scale, 4, 10.0)(s) for s in t])
    np.testing.assert_array_equal(u, again)
    assert np.abs(u - other).max() > 0.1 * 0.2
    # The peak deviation over the run is the declared amplitude, channel by channel.
    np.testing.assert_allclose(np.abs(u - scale.center).max(axis=0), scale.amplitude,
                               rtol=1e-12)
    # Band-limited: over a long window (Hann-tapered), no power above 1.5 w_c.
    long = np.linspace(0.0, 400.0, 2**14, endpoint=False)
    y = np.array([smooth_random(scale, 3, 10.0)(s)[0] for s in long]) - 320.0
    power = np.abs(np.fft.rfft(y * np.hanning(y.size))) ** 2
    w = 2 * np.pi * np.fft.rfftfreq(y.size, long[1] - long[0])
    assert power[w > 1.5 * scale.cutoff].sum() < 1e-6 * power.sum()
    assert power[w > 0.5 * scale.cutoff].sum() > 1e-3 * power.sum()


def test_random_instance_of_a_problem_uses_its_declared_scale():
    from arso_bench.problems import cstr
    P = get_problem("cstr:random-1")
    assert P.variant == "random-1" and P.T == get_problem("cstr").T
    U = P.sample_control(np.linspace(0, P.horizon, 2001))
    assert np.abs(U - cstr.Tc0).max() == pytest.approx(5.0, rel=1e-6)
    assert not np.array_equal(U, get_problem("cstr:random-2").sample_control(
        np.linspace(0, P.horizon, 2001)))


@pytest.mark.parametrize("optimizer", builtin("optimizers"))
def test_every_optimizer_runs_at_N_8_without_a_warning(optimizer):
    spec = RunSpec("oscillator", optimizer, (), 8, 11, 160)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        record, _ = execute(spec)
    assert record["status"] in ("done", "budget"), record["message"]
    assert record["evaluations"] <= 160 and len(record["lambdas"]) == 8
    assert np.isfinite(record["score"])


def test_a_held_out_suite_judges_each_final_operator_on_its_systems_other_inputs(tmp_path):
    from arso_bench.engine.simulation import performance_index
    from arso_bench.harness.plan import held_out
    from arso_bench.report import held_out as section
    from arso_bench.scoring import J_scale, score

    s = Suite("s", (("oscillator:scaled-1", (2,)), ("oscillator:scaled-2", (2,)),
                    ("oscillator:scaled-2@0.25", (2,)), ("vanderpol", (2,))), per_N=40,
              held_out=True)
    assert held_out(s, "oscillator:scaled-1") == ("oscillator:scaled-2",)  # same T only
    assert held_out(s, "vanderpol") == ()
    specs = [x for x in plan_suite(s, [("nelder-mead", {})]) if x.problem.endswith("scaled-1")]
    assert specs[0].held_out == ("oscillator:scaled-2",)
    assert RunSpec.from_dict(specs[0].as_dict()) == specs[0]
    assert "held_out" not in list(plan_suite(Suite("t", (("oscillator", (2,)),), per_N=1),
                                             [("arso", {})]))[0].as_dict()
    record, _ = execute(specs[0])
    other = get_problem("oscillator:scaled-2")
    expected = score(performance_index(other, np.array(record["lambdas"])), J_scale(other))
    assert record["held_out_scores"] == {"oscillator:scaled-2": pytest.approx(expected,
                                                                              abs=1e-12)}
    tuned_there, _ = execute(RunSpec("oscillator:scaled-2", "nelder-mead", (), 2,
                                     specs[0].seed, 80))
    text = section.section([record, tuned_there])
    gap = expected - tuned_there["score"]  # the base: the best run tuned there
    assert f"| oscillator | 2 | nelder-mead | {gap:+.3f} | 0% | 1 |" in text
