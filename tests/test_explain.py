"""Failures explained: where a run left its bounds, the eigenvalue behind it, the largest
stable T per operator; and growth of the continuous system told apart from the operator's."""
import json
import math

import numpy as np
import pytest

import outside_package
from arso_bench import simulate
from arso_bench.analysis.abort import explain_abort, largest_stable_T
from arso_bench.linear.stability import run_stability, run_tolerance, split_margin
from arso_bench.registry import get_problem

from commands import in_a_process

# The motor of outside_package: A = [[-R/L, -K/L], [K/J, -b/J]] = [[-1000, -50], [500, -0.1]].
MU_FAST = (-1000.1 - np.sqrt(1000.1 ** 2 - 4 * (100.0 + 25000.0))) / 2  # -974.34 1/s


@pytest.fixture
def outside(tmp_path, monkeypatch):
    outside_package.install(tmp_path, monkeypatch)
    return tmp_path


def test_stiff_motor_abort_is_explained_by_hand_numbers(outside):
    p = get_problem("motor")
    a = explain_abort(p, (1.0,), simulate(p, (1.0,)))
    # i(T) = T * 12 V / L = 120 A, beyond the 100 A bound, at the first step.
    assert (a.state, a.t, a.bound) == ("i", 0.01, (-100.0, 100.0))
    assert a.value == pytest.approx(120.0, rel=1e-12)
    assert a.mu.real == pytest.approx(MU_FAST, rel=1e-6) and a.mu.imag == 0
    assert a.z == pytest.approx(abs(1 + MU_FAST * 0.01), rel=1e-6)  # forward difference's root
    assert a.physical == pytest.approx(np.exp(MU_FAST * 0.01), rel=1e-6)
    # Real-axis limits -2 (fd, delayed Tustin), -1 (ab2), -6/11 (ab3), -3/10 (ab4), widened
    # by the verdict's tolerance: for fd |1 + q| <= 1 + tol exactly at q = -(2 + tol).
    tol = run_tolerance(p.M)
    assert a.largest_T["fd"] == pytest.approx((2 + tol) / -MU_FAST, rel=1e-9)
    for name, q_star in [("delayed-tustin", 2), ("ab2", 1), ("ab3", 6 / 11), ("ab4", 0.3)]:
        # the root moves slower in q for these, so tol widens the limit by a few tol
        assert a.largest_T[name] == pytest.approx(q_star / -MU_FAST, rel=5 * tol), name
    assert a.largest_T["this operator"] == a.largest_T["fd"]


def test_largest_stable_T_of_a_stable_and_of_a_never_stable_operator():
    mu = np.array([-10.0])
    assert largest_stable_T((1.0,), mu, 1e-4, 0.1) == np.inf  # q = -1 at T_hi: stable
    assert largest_stable_T((0.0, 1.0), mu * 1e-9, 1e-12, 1.0) > 0  # tiny q: fine
    # lambda = -1 grows by 1 + 10 T per step: within tol up to T = tol / 10 ...
    assert largest_stable_T((-1.0,), mu, 1e-4, 1.0) == pytest.approx(1e-5, rel=1e-9)
    # ... and never within a tol below the grid's bottom, T_hi / 1e6.
    assert largest_stable_T((-1.0,), mu, 1e-9, 1.0) == 0.0


def test_split_margin_by_hand():
    added, tracking = split_margin((1.0,), np.array([0.1, -0.5, -3.0]))
    # One root z = 1 + q: on the growing mode q = 0.1 it tracks exp(0.1), nothing is added.
    assert tracking[0] == pytest.approx(1.1 / np.exp(0.1) - 1, rel=1e-12)
    assert added[1] == pytest.approx(-0.5) and added[2] == pytest.approx(1.0)
    assert tracking[1] == tracking[2] == 0
    # Three times the growth rate: log 1.3 > 2 * 0.1, the operator's own.
    added, _ = split_margin((3.0,), np.array([0.1]))
    assert added[0] == pytest.approx(1.3 / np.exp(0.1) - 1, rel=1e-12)


def test_van_der_pol_growth_of_the_limit_cycle_is_not_the_operators(outside):
    p = get_problem("vdp")
    r = run_stability(p, (1.5, -0.5))
    assert (r.physical_growth > 1).sum() > p.M / 2  # the cycle grows locally most of the time
    assert r.tracking.max() > 10 * r.tol  # the old rule called this unstable
    assert r.stable
    r4 = run_stability(p, (55 / 24, -59 / 24, 37 / 24, -9 / 24))
    k, i = r4.worst
    # AB4 does add growth: on the cycle's fast decaying phase, beyond its limit -3/10.
    assert not r4.stable and r4.q[k, i].real < -0.3 and abs(np.exp(r4.q[k, i])) < 1


def _cli(env, *args):
    return in_a_process(*args, env=env)


@pytest.mark.process
@pytest.mark.slow
def test_cli_evaluate_and_optimize_say_why_every_operator_aborts(outside):
    env = outside_package.write(outside)
    done = _cli(env, "evaluate", "--problem", "motor", "--operators", "fd,ab2")
    assert done.returncode == 0, done.stderr
    assert "fd aborted: i left its bounds [-100, 100] at t = 0.01 s (value 120)" in done.stdout
    assert "mu = -974.3+0j 1/s" in done.stdout and "ab2 0.00103 s" in done.stdout
    done = _cli(env, "evaluate", "--problem", "motor", "--operators", "fd", "--json")
    abort = json.loads(done.stdout)["results"][0]["abort"]
    assert abort["state"] == "i" and abort["largest_stable_T"]["fd"] == pytest.approx(
        2 / -MU_FAST, rel=2e-4)
    done = _cli(env, "optimize", "--problem", "motor", "--optimizer", "nelder-mead",
                "--budget", "100")
    assert done.returncode == 0
    assert "arso-bench: warning: motor: every trial aborted" in done.stderr
    assert "decades" not in done.stdout and "none has a score" in done.stdout
    assert "the start 1.0, 0.0 aborted: i left its bounds" in done.stdout


@pytest.mark.process
def test_cli_stability_names_the_continuous_growth(outside):
    done = _cli(outside_package.write(outside), "stability", "--problem", "vdp", "--operator",
                "ab2")
    assert done.returncode == 0, done.stderr
    assert "the continuous system's own growth: modes with |exp(mu T)| > 1 at" in done.stdout
    assert "not counted as instability" in done.stdout and "verdict: stable" in done.stdout


def test_optimize_prints_lambdas_in_full_and_their_consistency(capsys):
    from arso_bench.cli.main import main

    assert main(["optimize", "--problem", "oscillator", "--optimizer", "nelder-mead",
                 "--budget", "80", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["consistency"] == math.fsum(r["lambdas"]) - 1 and not r["all_aborted"]
    assert main(["optimize", "--problem", "oscillator", "--optimizer", "nelder-mead",
                 "--budget", "80"]) == 0
    out = capsys.readouterr().out
    assert f"lambda = {', '.join(repr(v) for v in r['lambdas'])}\n" in out
    assert f"sum(lambda) - 1 = {r['consistency']:.3g}\n" in out
    assert "decades of signal" in out
