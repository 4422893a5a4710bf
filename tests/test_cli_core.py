"""The commands of the core engine: list, evaluate, bench, as a user runs them."""
import json
import math

import pytest

from commands import in_process


def cli(*args):
    return in_process(*args)


def test_list_shows_builtin_problems():
    out = cli("list")
    assert out.returncode == 0, out.stderr
    assert "aircraft6" in out.stdout and "oscillator" in out.stdout


@pytest.mark.slow
def test_evaluate_json_aircraft6_delayed_tustin_unstable_at_half_second():
    out = cli("evaluate", "--problem", "aircraft6", "--operators", "fd,ab2,delayed-tustin", "--json")
    assert out.returncode == 0, out.stderr
    results = {r["operator"]: r for r in json.loads(out.stdout)["results"]}
    assert results["delayed-tustin"]["aborted"] and results["delayed-tustin"]["T"] == 0.5
    assert not results["fd"]["aborted"] and not results["ab2"]["aborted"]
    fd, ab2 = results["fd"]["J"], results["ab2"]["J"]
    assert all(ab2[s] < fd[s] for s in fd)
    assert results["fd"]["derivative_evals_per_second"] == 2.0


def test_evaluate_milne_reynolds_costs_two_evaluations_per_step():
    out = cli("evaluate", "--problem", "oscillator", "--operators", "milne-reynolds", "--T", "0.25",
              "--json")
    r = json.loads(out.stdout)["results"][0]
    assert r["derivative_evals_per_second"] == 8.0 and not r["aborted"]


def test_evaluate_scores_each_operator_against_the_signal_and_names_what_it_does_not_integrate():
    out = cli("evaluate", "--problem", "oscillator", "--operators", "fd,ab2", "--lambdas", "0",
              "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    signal = doc["signal"]
    assert doc["no_signal"] == [] and set(signal) == {"y", "v"}
    for r in doc["results"]:
        J = r["J"]
        assert r["score"] == pytest.approx(
            sum(math.log10(J[s] / signal[s]) for s in J) / len(J), abs=1e-12)
        assert r["not_integrating"] == [s for s in J if J[s] > signal[s]]
    held = doc["results"][-1]  # lambda = 0 holds x at x(0): its error is the signal itself
    assert held["score"] == pytest.approx(0.0, abs=1e-12) and held["not_integrating"] == []
    slow = json.loads(cli("evaluate", "--problem", "oscillator", "--operators", "",
                      "--lambdas", "0.3", "--json").stdout)["results"][0]
    assert slow["score"] > 0 and slow["not_integrating"] == ["y", "v"]
    text = cli("evaluate", "--problem", "oscillator", "--operators", "", "--lambdas", "0.3")
    assert "lambdas does not integrate y, v: its error there exceeds the signal" in text.stdout
    assert "score [decades]" in text.stdout


@pytest.mark.slow
def test_bench_reports_every_path_against_the_naive_loop():
    out = cli("bench", "--problem", "oscillator", "--json")
    assert out.returncode == 0, out.stderr
    b = json.loads(out.stdout)
    assert {"compiled_us", "batched_us", "casadi_us", "naive_us", "ratio"} <= set(b)
    assert b["ratio"] == b["naive_us"] / b["compiled_us"]


def test_help_of_every_command_has_an_example():
    for command in ("list", "evaluate", "bench", "optimize"):
        out = cli(command, "--help")
        assert out.returncode == 0 and "example: python -m arso_bench" in out.stdout
