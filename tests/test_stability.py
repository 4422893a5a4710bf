"""Linear stability of lambda-operators, the screen built on it, and the stability command."""
import json
import warnings

import numpy as np
import pytest

from arso_bench import (BudgetExhausted, Objective, OptionError, adams_bashforth, get_optimizer,
                        get_problem, optimize, performance_index)
from arso_bench.linear.linearisation import eigenvalues, jacobians, transition_matrix
from arso_bench.linear.screen import stability_screen
from arso_bench.linear.stability import (boundary_locus, real_axis_limit, root_modulus,
                                           run_stability)
from arso_bench.engine import simulation
from arso_bench.plugins import PluginError
from arso_bench.objective import SCREEN_LIMIT

from builtin import builtin
from commands import in_process

DT, AB2, FD = (0.5, 0.5), (1.5, -0.5), (1.0,)


@pytest.mark.parametrize("k, limit", [(1, -2.0), (2, -1.0), (3, -6 / 11), (4, -0.3)])
def test_adams_bashforth_real_axis_limits(k, limit):
    assert real_axis_limit(adams_bashforth(k)) == pytest.approx(limit, abs=1e-6)


def test_boundary_locus_lies_where_a_root_crosses_the_unit_circle():
    q = boundary_locus(adams_bashforth(3), 97)
    q = q[np.isfinite(q)]
    assert np.all(root_modulus(adams_bashforth(3), q) >= 1 - 1e-9)


def test_jacobian_is_exact_on_the_oscillator():
    A = jacobians(get_problem("oscillator"))
    assert A.shape == (60, 2, 2)
    assert np.allclose(A, [[0.0, 1.0], [-1.0, -1.0]], atol=1e-15)


def test_transition_matrix_eigenvalues_are_the_test_equation_roots():
    p = get_problem("aircraft12")
    lam = adams_bashforth(3)
    rho = np.abs(np.linalg.eigvals(transition_matrix(jacobians(p), lam, p.T))).max(axis=-1)
    per_mode = root_modulus(lam, eigenvalues(p) * p.T).max(axis=-1)
    assert np.allclose(rho, per_mode, atol=1e-9)


def test_aircraft6_verdicts_at_half_second_predicted_without_simulating(monkeypatch):
    p = get_problem("aircraft6")
    assert p.T == 0.5

    def no_simulation(*args, **kwargs):
        raise AssertionError("the prediction must not simulate the operator")

    with monkeypatch.context() as m:
        m.setattr(simulation, "performance_index", no_simulation)
        m.setattr(simulation, "simulate", no_simulation)
        predicted = {name: run_stability(p, lam).stable
                     for name, lam in [("dt", DT), ("ab2", AB2), ("fd", FD)]}
    assert predicted == {"dt": False, "ab2": True, "fd": True}
    # ... and the simulations agree: delayed Tustin aborts, the other two run through.
    assert np.all(np.isinf(performance_index(p, np.array(DT))))
    assert np.all(np.isfinite(performance_index(p, np.array(AB2))))
    assert np.all(np.isfinite(performance_index(p, np.array(FD))))


def test_delayed_tustin_fails_on_the_short_period_mode():
    r = run_stability(get_problem("aircraft6"), DT)
    k, i = r.worst
    assert r.q[k, i].real < 0 and abs(r.q[k, i].imag) > 0.5  # mu T = -0.20 +- 0.54j
    assert r.worst_margin > 100 * r.tol


def test_a_mode_growing_in_the_physics_is_not_operator_instability():
    p = get_problem("aircraft12")
    r = run_stability(p, AB2)
    growing = r.q.real > 0
    assert growing.any()  # the spiral, and the phugoid during the manoeuvre
    assert (root_modulus(AB2, r.q[growing]) > 1).any()
    assert r.stable


def test_screen_agrees_with_the_full_verdict():
    p = get_problem("aircraft6")
    screen = stability_screen(p)
    lams = np.random.default_rng(1).uniform(-2, 3, (300, 2))
    verdict = np.array([not run_stability(p, lam).stable for lam in lams])
    assert 0 < verdict.sum() < len(lams)
    assert np.array_equal(screen.batch(lams), verdict)
    assert all(screen(lam) == v for lam, v in zip(lams, verdict))


def test_objective_accounting_with_the_screen():
    p = get_problem("aircraft6")
    simulations = []
    obj = Objective(p, 2, budget=10, screen=True)
    kernel = obj._J  # count the simulations the objective really runs
    obj._J = lambda *a: simulations.append(1) or kernel(*a)
    for lam in [DT, AB2, DT, (1.0, 0.0), DT]:
        obj.vector(lam)
    J = obj.batch([DT, AB2, (1.2, -0.2)])
    # Charged: the 4 that passed; the 4 screened are simulated too, uncharged, for the audit.
    assert obj.screened == 4 and obj.evaluations == 4 and len(simulations) == 8
    assert np.all(np.isinf(J[0])) and np.allclose(J[1], performance_index(p, np.array(AB2)))
    assert obj.was_evaluated(DT)  # answered (+inf), so a method may report it
    s, g = obj.score_and_gradient(DT)
    assert s == np.inf and not g.any() and obj.evaluations == 4 and obj.screened == 5


def test_screened_candidates_are_free_but_limited():
    obj = Objective(get_problem("aircraft6"), 2, budget=3, screen=True)
    with pytest.raises(BudgetExhausted):
        for _ in range(SCREEN_LIMIT * 3 + 1):
            obj.vector(DT)
    assert obj.evaluations == 0 and obj.screened == SCREEN_LIMIT * 3


def test_the_option_is_universal_and_listed():
    with pytest.raises(OptionError, match="screen_unstable"):
        get_optimizer("arso", no_such_option=1)
    assert get_optimizer("arso", screen_unstable="yes").screen_unstable
    assert not get_optimizer("arso").screen_unstable
    assert "screen_unstable" not in get_optimizer("arso").options


@pytest.mark.parametrize("name", builtin("optimizers"))
def test_every_optimizer_screens_from_delayed_tustin(name):
    try:
        get_optimizer(name)
    except PluginError as exc:  # a broken plugin is the conformance kit's business
        pytest.skip(str(exc))
    budget = 40
    with pytest.warns(UserWarning, match="the stability screen rejects the start"):
        r = optimize("aircraft6", name, 2, seed=0, budget=budget, start=DT,
                     options={"screen_unstable": True})
    assert r.screened > 0
    assert r.evaluations <= budget and r.status in ("budget", "done"), r.message
    if r.lambdas is not None:
        assert not stability_screen(get_problem("aircraft6"))(np.array(r.lambdas))


def cli(*args):
    return in_process(*args)


def test_stability_command_json_and_plot(tmp_path):
    png = tmp_path / "dt.png"
    out = cli("stability", "--problem", "aircraft6", "--operator", "delayed-tustin", "--json",
              "--plot", str(png))
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["verdict"] == "unstable" and r["worst_margin"] > r["tolerance"]
    assert r["real_axis_limit"] == pytest.approx(-2.0, abs=1e-6)
    assert png.stat().st_size > 10_000
    out = cli("stability", "--problem", "aircraft6", "--lambdas", "1.5,-0.5", "--T", "0.25")
    assert out.returncode == 0 and "verdict: stable" in out.stdout


@pytest.mark.parametrize("args", [["--operator", "rk4"], ["--lambdas", "1", "--operator", "fd"],
                                  ["--operator", "fd", "--T", "0.7"], []])
def test_stability_command_bad_input_is_one_line(args):
    out = cli("stability", "--problem", "aircraft6", *args)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr


def test_screened_limit_is_ten_per_unit_of_budget():
    obj = Objective(get_problem("aircraft6"), 2, budget=2, screen=True)
    for _ in range(20):
        obj.vector(DT)
    with pytest.raises(BudgetExhausted, match="20 candidates screened"):
        obj.vector(DT)


def test_screened_batch_ends_at_the_first_stop_and_charges_only_what_passed():
    p = get_problem("aircraft6")
    obj = Objective(p, 2, budget=10, screen=True)
    J = obj.batch([DT, AB2, DT, AB2], stop=lambda J: np.isfinite(J).all(axis=1))
    assert J.shape == (2, p.n) and np.isinf(J[0]).all() and np.isfinite(J[1]).all()
    assert obj.evaluations == 1 and obj.screened == 1


@pytest.mark.parametrize("name", ["oscillator", "aircraft12"])
def test_coefficients_near_the_largest_float_are_unstable_not_a_crash(name):
    # T lambda mu overflows to inf there, which LAPACK refuses: the roots read +inf instead,
    # quietly (warnings are errors here).
    p = get_problem(name)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = run_stability(p, (1e308, 1e308))
        z = root_modulus((1e308, 1e308), np.array([-1e10, -0.5, 1e-3 + 2j]))
    assert not r.stable and r.spectral_radius.max() > 1e300 and r.margin.max() > 1e300
    assert z[0] == np.inf and z[1] > 1e300 and np.isfinite(z[1])  # only the overflowed one
    # A finite operator's verdict is untouched by the fallback: AB2 is stable on the
    # oscillator, and its roots are those numpy finds directly.
    if name == "aircraft12":  # T lambda A overflows there (|T A| > 1 in some entry)
        assert r.spectral_radius.max() == np.inf
    else:
        assert run_stability(p, adams_bashforth(2)).stable
