"""simulate under any input history and horizon, beside the reference; CSV and figure."""
import csv

import numpy as np
import pytest

from arso_bench import Problem, reference, simulate
from arso_bench.engine.reference import rk4_reference
from arso_bench.engine.trajectory import _period, run, with_input
from arso_bench.registry import get_problem
from arso_bench.problem import ProblemError

from commands import in_process

AB2 = (1.5, -0.5)


def test_own_input_is_simulate_bit_for_bit():
    p = get_problem("oscillator")
    tr = run(p, AB2)
    np.testing.assert_array_equal(tr.x, simulate(p, AB2))
    np.testing.assert_array_equal(tr.ref, reference(p))
    np.testing.assert_array_equal(tr.J, np.sqrt(np.mean((tr.x[1:] - tr.ref[1:]) ** 2, axis=0)))


def test_longer_horizon_continues_the_same_run():
    p = get_problem("aircraft6")
    tr = run(p, AB2, horizon=200.0)
    assert tr.problem.M == 400 and tr.t[-1] == 200.0 and tr.aborted_at is None
    np.testing.assert_array_equal(tr.x[:p.M + 1], simulate(p, AB2))
    np.testing.assert_allclose(tr.ref[:p.M + 1], reference(p), rtol=0, atol=1e-12)


def test_input_samples_drive_both_runs_held_over_each_period():
    p = get_problem("oscillator")
    U = np.full((p.M, 1), 0.7)
    tr = run(p, AB2, U=U)
    constant = Problem("c", p.states, p.rhs, lambda t: (0.7,), p.x0, p.T, p.horizon)
    np.testing.assert_array_equal(tr.ref, rk4_reference(constant))
    np.testing.assert_array_equal(tr.x, simulate(constant, AB2))
    # A step held from its sample on: the reference sees it from kT, not before.
    U2 = np.zeros((p.M, 1))
    U2[10:] = 1.0
    tr2 = run(p, AB2, U=U2)
    np.testing.assert_array_equal(tr2.ref[:11], np.zeros((11, 2)))
    assert tr2.ref[11, 0] > 0


def test_input_shorter_than_horizon_or_of_wrong_width_is_refused():
    p = get_problem("oscillator")
    with pytest.raises(ProblemError, match="10 input samples cover 5 s, less than the horizon 30"):
        run(p, AB2, U=np.zeros((10, 1)), horizon=30.0)
    with pytest.raises(ProblemError, match="2 columns for 1 inputs"):
        run(p, AB2, U=np.zeros((60, 2)))


@pytest.mark.parametrize("T", [0.1, 0.5, 0.03])
def test_a_time_belongs_to_its_period_and_just_below_a_grid_point_to_the_one_before(T):
    for j in range(1, 60):
        t = j * T  # in floats, j * T / T may fall just below j
        assert _period(t, T) == j and _period(t + 0.5 * T, T) == j
        assert _period(np.nextafter(t, -np.inf), T) == j - 1  # the reference's "just before"
        assert _period(t - 0.3 * T, T) == j - 1 and _period(t - 1e-12 * T, T) == j
        assert _period(t - 1e-8 * T, T) == j - 1  # outside the rounding allowance, 1e-9 T
    assert _period(0.0, T) == 0


def test_an_aborted_run_says_when_and_scores_inf():
    p = get_problem("oscillator")
    tr = run(p, (6.0, -3.0))  # far outside the stable set
    bad = ~np.isfinite(tr.x).all(axis=1)
    assert bad.any() and tr.aborted_at == tr.t[np.argmax(bad)] > 0
    assert np.isfinite(tr.x[:np.argmax(bad)]).all()
    assert np.array_equal(tr.J, [np.inf, np.inf])
    assert run(p, AB2).aborted_at is None


def test_run_refuses_several_candidates_and_inputs_that_are_empty_or_not_finite():
    p = get_problem("oscillator")
    with pytest.raises(ValueError, match="one candidate"):
        run(p, [AB2, AB2])
    for U in (np.zeros((0, 1)), np.full((60, 1), np.nan), np.full((60, 1), np.inf)):
        with pytest.raises(ProblemError, match="the input must be finite, one row or more"):
            run(p, AB2, U=U)
    assert run(p, AB2, U=np.zeros((p.M + 5, 1))).problem.M == p.M + 5  # horizon from U


def test_input_samples_of_any_count_and_shape_and_the_last_held_beyond_them():
    p = get_problem("oscillator")
    assert run(p, AB2, U=[[0.5]]).problem.M == 1  # one sample: one period
    one_d = run(p, AB2, U=np.full(p.M, 0.7))  # r = 1: a flat list of samples
    np.testing.assert_array_equal(one_d.x, run(p, AB2, U=np.full((p.M, 1), 0.7)).x)
    for U, message in ((0.7, "one row or more"), (np.zeros((60, 0)), "0 columns for 1")):
        with pytest.raises(ProblemError, match=message):
            run(p, AB2, U=U)
    # 10 samples cover 10 periods: a horizon of 11 is refused, 10 and 4 are not.
    U = np.arange(10.0)[:, None]
    with pytest.raises(ProblemError, match="10 input samples cover 5 s, less than the horizon 5.5"):
        run(p, AB2, U=U, horizon=5.5)
    assert run(p, AB2, U=U, horizon=5.0).problem.M == 10
    assert run(p, AB2, U=U, horizon=2.0).problem.M == 4
    control = with_input(p, U=U).control
    assert [control(t)[0] for t in (0.0, 0.49, 0.5, 4.5, 5.0, 6.3)] == [0, 0, 1, 9, 9, 9]
    with pytest.raises(AttributeError):  # a trajectory is read-only
        run(p, AB2).lambdas = (1.0,)


def _cli(*args):
    return in_process("simulate", *args)


def test_cli_writes_csv_and_figure_for_a_given_input(tmp_path):
    p = get_problem("oscillator")
    t = np.arange(120) * p.T
    u = np.sin(0.2 * t)
    rows = "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, u))
    (tmp_path / "u.csv").write_text("t,u\n" + rows)
    done = _cli("--problem", "oscillator", "--operator", "ab2", "--input",
                str(tmp_path / "u.csv"), "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    assert "60 s = 120 samples" in done.stdout
    with open(tmp_path / "out" / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "u", "x_y", "x_v", "ref_y", "ref_v", "err_y", "err_v"]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    tr = run(p, AB2, U=u[:, None])
    assert data.shape == (121, 8)
    np.testing.assert_array_equal(data[:, 2:4], tr.x)
    np.testing.assert_array_equal(data[:, 6:8], tr.x - tr.ref)
    assert (tmp_path / "out" / "trajectory.png").stat().st_size > 10_000


@pytest.mark.parametrize("text, message", [
    ("t,w\n0,1\n", "header 't,w'; expected 'u'"),
    ("t,u\n0,1\n1,1\n", "column t must be 0, T, 2T"),
    ("u\n1\nx\n", "could not convert string to float")])
def test_cli_bad_input_file_is_one_line(tmp_path, text, message):
    (tmp_path / "u.csv").write_text(text)
    done = _cli("--problem", "oscillator", "--operator", "ab2", "--input", str(tmp_path / "u.csv"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.startswith("arso-bench: error: ") and message in done.stderr
