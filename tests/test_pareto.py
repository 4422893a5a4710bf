"""The N = 2 Pareto set, the non-dominated filter, the hypervolume and the pareto command."""
import json
from math import comb

import numpy as np
import pytest

from arso_bench import get_problem, performance_index
from arso_bench.analysis.final_points import final_points, read_runs
from arso_bench.analysis.hypervolume import hypervolume
from arso_bench.analysis.improvement import dominance_margin, uniform_improvement
from arso_bench.analysis.nondominated import dominated_by, nondominated
from arso_bench.analysis.normalised_objectives import log_J_function
from arso_bench.analysis.pareto import (ADAMS_BASHFORTH_2, FORWARD_DIFFERENCE, pareto_set,
                                        simplex_lattice)
from arso_bench.cli.main import main
from arso_bench.harness.record import RUN_SCHEMA

SMALL = dict(grid=40, survey=61, weights=8)


@pytest.fixture(scope="module")
def oscillator():
    return get_problem("oscillator")


@pytest.fixture(scope="module")
def pset(oscillator):
    return pareto_set(oscillator, **SMALL)


def brute_nondominated(F):
    return np.array([not np.any(np.all(F <= p, axis=1) & np.any(F < p, axis=1)) for p in F])


@pytest.mark.parametrize("n", [1, 2, 3, 6, 12])
def test_nondominated_matches_brute_force(n):
    rng = np.random.default_rng(n)
    for F in (rng.normal(size=(700, n)),
              rng.integers(0, 3, size=(400, n)).astype(float),  # ties and equal rows
              np.vstack([rng.normal(size=(50, n)), np.full((3, n), np.inf)])):
        np.testing.assert_array_equal(nondominated(F), brute_nondominated(F))


def test_nondominated_drops_nan_rows_and_handles_empty():
    F = np.array([[0.0, 1.0], [np.nan, -5.0], [1.0, 0.0]])
    np.testing.assert_array_equal(nondominated(F), [True, False, True])
    assert nondominated(np.empty((0, 3))).shape == (0,)


def test_hypervolume_by_hand_in_2d():
    staircase = [[-1, -3], [-2, -2], [-3, -1]]
    assert hypervolume(staircase) == pytest.approx(6.0)
    # Dominated, duplicate, outside-the-reference and aborted points add nothing.
    assert hypervolume(staircase + [[-1, -1], [-2, -2], [0.5, -9], [np.inf, np.inf]]) == \
        pytest.approx(6.0)
    assert hypervolume([[-1, -3]], ref=[1, 1]) == pytest.approx(8.0)


def test_hypervolume_by_hand_in_3d():
    # Three boxes of volume 2, each pair and all three meeting in the unit cube [-1, 0]^3.
    boxes = [[-2, -1, -1], [-1, -2, -1], [-1, -1, -2]]
    assert hypervolume(boxes[:2]) == pytest.approx(3.0)
    assert hypervolume(boxes) == pytest.approx(4.0)
    assert hypervolume([-0.5, -2, -4]) == pytest.approx(4.0)


def test_hypervolume_ignores_order_of_points_and_objectives():
    rng = np.random.default_rng(3)
    F = -rng.random((30, 5))
    F /= np.linalg.norm(F, axis=1, keepdims=True)
    value = hypervolume(F)
    assert value > 0
    assert hypervolume(F[rng.permutation(30)][:, rng.permutation(5)]) == pytest.approx(value)


def test_hypervolume_against_monte_carlo_in_4d():
    rng = np.random.default_rng(4)
    F = -rng.random((25, 4))
    F /= np.linalg.norm(F, axis=1, keepdims=True)
    samples = -rng.random((400_000, 4))  # the unit box [-1, 0]^4 holds every point's box
    hit = np.zeros(len(samples), dtype=bool)
    for p in F:
        hit |= np.all(samples >= p, axis=1)
    estimate, sigma = hit.mean(), np.sqrt(hit.mean() * (1 - hit.mean()) / len(samples))
    assert abs(hypervolume(F) - estimate) < 4 * sigma


def test_simplex_lattice():
    for n, most in [(2, 10), (6, 100), (12, 100), (3, 2)]:
        W = simplex_lattice(n, most)
        np.testing.assert_allclose(W.sum(axis=1), 1.0)
        assert (W >= 0).all() and len(np.unique(W, axis=0)) == len(W)
        H = round(1 / W[W > 0].min())
        assert len(W) == comb(H + n - 1, n - 1) and (len(W) <= most or H == 1)


@pytest.mark.slow
def test_reference_set_is_mutually_non_dominated(pset, oscillator):
    f = pset.f
    assert len(f) >= 2 and np.isfinite(f).all()
    assert not dominated_by(f, f).any()
    np.testing.assert_array_equal(pset.J, performance_index(oscillator, pset.lambdas))
    assert pset.on_box_edge == 0


def test_reference_set_holds_the_minimisers_inside_its_box(pset):
    f = pset.f
    for i, lam in enumerate(pset.minimisers):
        row = np.flatnonzero((pset.lambdas == lam).all(axis=1))[0]
        assert f[row, i] == f[:, i].min()
    inside = lambda lam: np.all((pset.box[:, 0] <= lam) & (lam <= pset.box[:, 1]))
    assert all(inside(lam) for lam in [FORWARD_DIFFERENCE, ADAMS_BASHFORTH_2, *pset.minimisers])


def test_refinement_beats_the_grid(oscillator, pset):
    # The scalarised and polished points dominate every grid point on this convex problem.
    assert set(pset.source) <= {"minimiser", "scalarised", "improvement"}
    best = pset.f.mean(axis=1).min()
    assert best < -0.9  # forward difference is 0, Adams-Bashforth 2 about -0.6


def test_uniform_improvement(oscillator, pset):
    log_J = log_J_function(oscillator, pset.J_scale)
    margin, found = uniform_improvement(oscillator, log_J, ADAMS_BASHFORTH_2, pset.J_scale)
    assert margin > 0.1
    f_found = np.log10(performance_index(oscillator, found) / pset.J_scale)
    assert dominance_margin(f_found, pset.f) < 1e-6  # the set holds what beats AB2
    margin, _ = uniform_improvement(oscillator, log_J, pset.minimisers[0], pset.J_scale)
    assert margin < 1e-8


def _record(problem, optimizer, seed, lambdas, J="evaluate", N=2, status="done"):
    if J == "evaluate":
        J = performance_index(get_problem(problem), np.array(lambdas)).tolist()
    return {"schema": RUN_SCHEMA, "run_id": f"{problem}-{optimizer}-{N}-{seed}",
            "problem": problem, "optimizer": optimizer, "N": N, "seed": seed, "status": status,
            "lambdas": lambdas, "J": J, "score": None}


def test_cli_writes_figures_and_json(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["pareto", "--problem", "oscillator", "--grid", "40", "--weights", "8",
                 "--out", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc == json.loads((out / "pareto.json").read_text())
    for name in ("pareto_lambda.png", "pareto_pairs.png", "pareto_parallel.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert doc["set"]["count"] == len(doc["set"]["lambdas"]) >= 2
    assert [m["state"] for m in doc["minimisers"]] == ["y", "v"]
    assert doc["adams_bashforth_2"]["dominated_by"] > 0
    assert doc["hypervolume"]["reference_set"] > doc["adams_bashforth_2"]["hypervolume"] > 0


def test_cli_hypervolume_per_optimizer(tmp_path, capsys, oscillator, pset):
    good, other = pset.minimisers
    stale = _record("oscillator", "alpha", 9, [1.3, -0.3])
    stale["J"] = [v * 1.5 for v in stale["J"]]
    records = [
        _record("oscillator", "alpha", 2, good.tolist()),
        _record("oscillator", "alpha", 1, other.tolist()),
        _record("oscillator", "alpha", 3, None, None, status="error"),
        stale,
        _record("oscillator", "beta", 1, [1.0, 0.0], status="budget"),
        _record("oscillator", "beta", 2, [1.5, -0.5]),
        _record("oscillator", "beta", 3, [1.5], N=1),
        _record("aircraft6", "beta", 1, [1.5, -0.5], [1.0] * 6),
    ]
    path = tmp_path / "runs.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in records) +
                    '{"schema": "arso-bench/run/1", "problem": "osc')

    with pytest.warns(UserWarning, match="truncated"):
        runs = {r.optimizer: r for r in final_points(read_runs(path), oscillator)}
    f = lambda lam: np.log10(performance_index(oscillator, np.array(lam)) / pset.J_scale)
    alpha, beta = runs["alpha"], runs["beta"]
    assert list(alpha.seeds) == [1, 2, 3, 9] and list(alpha.stale) == [False] * 3 + [True]
    single = [hypervolume(f(other)), hypervolume(f(good)), 0.0]
    np.testing.assert_allclose(alpha.hypervolume_runs[:3], single)
    assert np.isnan(alpha.hypervolume_runs[3])
    assert alpha.hypervolume_median == pytest.approx(np.median(single))
    assert alpha.hypervolume_union == pytest.approx(hypervolume(np.vstack([f(good), f(other)])))
    assert alpha.hypervolume_union > max(single)
    # Forward difference integrates both states of the oscillator (f < 0): it covers a box.
    assert (f([1.0, 0.0]) < 0).all()
    np.testing.assert_allclose(beta.hypervolume_runs,
                               [hypervolume(f([1.0, 0.0])), hypervolume(f([1.5, -0.5]))])

    assert main(["pareto", "--problem", "oscillator", "--grid", "40", "--weights", "8",
                 "--runs", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    assert f"arso-bench: warning: {path}: the last line was cut off" in captured.err
    assert "1 runs' recorded J differ" in captured.err
    doc = json.loads(captured.out)
    by_name = {o["optimizer"]: o for o in doc["hypervolume"]["optimizers"]}
    assert sorted(by_name) == ["alpha", "beta"]
    assert by_name["alpha"]["runs"] == 4 and by_name["alpha"]["stale"] == 1
    assert by_name["alpha"]["without_point"] == 1
    assert by_name["alpha"]["union"] == pytest.approx(alpha.hypervolume_union)
    assert by_name["beta"]["median"] == pytest.approx(beta.hypervolume_median)
    ref = doc["hypervolume"]["reference_set"]
    assert by_name["alpha"]["share_union"] == pytest.approx(alpha.hypervolume_union / ref)


@pytest.mark.parametrize("argv, message", [
    (["--grid", "1"], "--grid"),
    (["--runs", "/nonexistent/runs.jsonl"], "'/nonexistent/runs.jsonl' is not a file"),
])
def test_cli_bad_input_is_one_line(argv, message, capsys):
    assert main(["pareto", "--problem", "oscillator", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_cli_rejects_a_file_that_is_not_a_store(tmp_path, capsys):
    path = tmp_path / "runs.jsonl"
    path.write_text('{"problem": "oscillator", "N": 2}\n')
    assert main(["pareto", "--problem", "oscillator", "--runs", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "line 1: not an arso-bench record" in err
