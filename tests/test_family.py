"""Operator families: the linear map, its conditions, its use by the objective and the CLI."""
from fractions import Fraction

import numpy as np
import pytest

from arso_bench.cli.main import main
from arso_bench.family import get_family, order_conditions
from arso_bench.harness.plan import RunSpec
from arso_bench.harness.record import execute
from arso_bench.registry import get_problem
from arso_bench.objective import Objective
from arso_bench.operators import adams_bashforth


@pytest.mark.parametrize("N", range(1, 7))
def test_every_point_meets_its_conditions(N):
    rng = np.random.default_rng(N)
    for P in range(0, N + 1):
        family = get_family("free" if P == 0 else f"order:{P}", N)
        assert (family.P, family.dim) == (P, N - P)
        theta = rng.uniform(-5, 5, (200, N - P))
        lam = family.lambdas(theta)
        V, b = order_conditions(P, N)
        # Relative to the size of the terms summed: |sum_j l_j (-j)^r - 1/(r+1)|.
        size = 1.0 + np.abs(lam) @ np.abs(V).T
        assert np.all(np.abs(lam @ V.T - b) <= 1e-14 * size)
        assert np.array_equal(np.vstack([family.theta(x) for x in lam]), theta)


def test_maps_by_hand():
    c = get_family("consistent", 2)  # lambda_0 = 1 - theta
    assert np.array_equal(c.c, [1.0, 0.0]) and np.array_equal(c.A, [[-1.0], [1.0]])
    o = get_family("order:2", 3)  # lambda_1 = -1/2 - 2 theta, lambda_0 = 3/2 + theta
    assert np.array_equal(o.c, [1.5, -0.5, 0.0]) and np.array_equal(o.A, [[1.0], [-2.0], [1.0]])
    assert np.array_equal(o.lambdas([1.0]), [2.5, -2.5, 1.0])
    free = get_family("free", 3)
    assert np.array_equal(free.A, np.eye(3)) and free.lambdas([1, 2, 3]).tolist() == [1, 2, 3]


@pytest.mark.parametrize("P", range(1, 7))
def test_order_N_is_adams_bashforth_N(P):
    family = get_family(f"order:{P}", P)
    assert family.dim == 0 and family.c.tolist() == list(adams_bashforth(P))
    assert get_family(f"order:{P}", P + 2).c.tolist() == list(adams_bashforth(P)) + [0.0, 0.0]
    # AB-2 by hand, in rationals
    assert [Fraction(v) for v in get_family("order:2", 2).c] == [Fraction(3, 2), Fraction(-1, 2)]


def test_bad_names_and_points_are_refused():
    for bad in ("order:0", "order:", "order:x", "consistant", "order:-1"):
        with pytest.raises(ValueError, match="free, consistent or order:P"):
            get_family(bad, 3)
    with pytest.raises(ValueError, match="needs N >= 4"):
        get_family("order:4", 3)
    with pytest.raises(ValueError, match="order condition r = 0 fails"):
        get_family("consistent", 2).theta([1.5, -0.4])
    with pytest.raises(ValueError, match="order condition r = 1 fails"):
        get_family("order:2", 3).theta([1.0, 0.0, 0.0])


def test_objective_searches_theta_and_records_lambdas():
    problem = get_problem("oscillator")
    family = get_family("order:2", 3)
    obj = Objective(problem, 3, budget=50, family=family)
    assert obj.dim == 1 and obj.start.tolist() == [0.0] and obj.bounds.shape == (1, 2)
    free = Objective(problem, 3, budget=50)
    theta = np.array([0.3])
    assert np.array_equal(obj.vector(theta), free.vector(family.lambdas(theta)))
    assert np.array_equal(obj.best_lambdas, family.lambdas(theta))
    assert obj.was_evaluated(theta)
    J = obj.batch(np.array([[0.1], [0.2]]))
    assert np.array_equal(J[1], free.vector(family.lambdas([0.2])))
    assert obj.evaluations == 3
    # The consistent family's default start is forward difference; free's likewise.
    consistent = Objective(problem, 2, budget=5, family=get_family("consistent", 2))
    assert consistent.start.tolist() == [0.0]
    with pytest.raises(ValueError, match="leaves 0 parameters"):
        Objective(problem, 2, budget=5, family=get_family("order:2", 2))


def test_gradient_and_hessian_are_chained():
    problem = get_problem("oscillator")
    family = get_family("consistent", 3)
    obj = Objective(problem, 3, budget=100, family=family)
    theta = np.array([-0.4, 0.1])
    s, g, H = obj.score_gradient_hessian(theta)
    h = 1e-5
    for i in range(2):
        e = h * np.eye(2)[i]
        fd = (obj.score(theta + e) - obj.score(theta - e)) / (2 * h)
        assert g[i] == pytest.approx(fd, rel=1e-5, abs=1e-7)
        gp, gm = obj.score_and_gradient(theta + e)[1], obj.score_and_gradient(theta - e)[1]
        assert np.allclose(H[:, i], (gp - gm) / (2 * h), rtol=1e-4, atol=1e-5)
    assert s == pytest.approx(obj.score(theta))


def test_record_stores_family_and_free_run_ids_are_unchanged():
    free = RunSpec("oscillator", "nelder-mead", (), 2, 0, 60)
    assert free.run_id == RunSpec.from_dict(free.as_dict()).run_id
    assert "family" not in free.as_dict()
    spec = RunSpec("oscillator", "nelder-mead", (), 2, 0, 60, None, "consistent")
    assert spec.run_id != free.run_id and RunSpec.from_dict(spec.as_dict()) == spec
    record, _ = execute(spec)
    assert record["family"] == "consistent" and record["status"] in ("done", "budget")
    assert sum(record["lambdas"]) == pytest.approx(1.0, abs=1e-15)
    assert execute(free)[0]["family"] == "free"


@pytest.mark.parametrize("argv, message", [
    (["--family", "order:x"], "argument --family: family must be free"),
    (["--family", "order:2"], "is Adams-Bashforth 2, with nothing to search"),
    (["--family", "consistent", "--start", "1,1"], "--start: lambdas (1, 1) are not in family"),
])
def test_cli_refuses_in_one_line(capsys, argv, message):
    code = main(["optimize", "--problem", "oscillator", "--optimizer", "nelder-mead",
                 "--params", "2", "--budget", "10"] + argv)
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1


@pytest.mark.slow
def test_run_sweeps_families_into_one_report(tmp_path):
    out = tmp_path / "store"
    assert main(["run", "--optimizers", "nelder-mead", "--problems", "oscillator", "--params",
                 "2", "--seeds", "1", "--budget", "80", "--family", "free,consistent",
                 "--out", str(out), "--jobs", "1", "--quiet"]) == 0
    text = (out / "report.md").read_text()
    assert "### Families side by side" in text
    assert "| free median score | free evals to 0.1 | consistent median score |" in text
    assert "nelder-mead@consistent" in text


def test_consistency_is_the_exactly_rounded_sum_less_one_and_overflows_to_inf():
    from arso_bench.family import consistency

    assert consistency([0.1] * 10) == 0.0  # fsum: a left-to-right sum gives -1.1e-16
    assert consistency((1.5, -0.5)) == 0.0 and consistency([0.25]) == -0.75
    assert consistency((1e308, 1e308)) == np.inf and consistency((-1e308, -1e308)) == -np.inf
    assert consistency((1e308, 1e308, -1e308)) == 1e308  # exact where only the sum overflows


def test_an_order_condition_whose_residual_overflows_is_not_met():
    import warnings

    from arso_bench.family import order_met

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = order_met((1e308, 1e308))
    assert m.residuals[0] == np.inf and m.order == 0
    assert order_met((1.5, -0.5)).order == 2
