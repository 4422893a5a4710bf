"""Every compiled path gives the same J to the bit: the single path, the batched path (one
candidate at a time, in blocks of structure-of-arrays, on one thread and on all), the
trajectory kernel, ``bench``'s reference kernel and a plain numpy loop written here.

The loop states the operator with no ring buffer and no blocks, in the kernels' order of
operations per state: acc = 0.0, acc += lambda_j xdot(k-j) for j = 0..N-1, x += T acc, then
sq += (x - x*)^2, J = sqrt(sq / M). It calls the compiled rhs (``kernels.rhs``) so that the
derivatives are the kernels' own: numpy's and libm's sine may differ in the last bit, the
sum over j and the state update may not. Comparisons are ``==`` on the float64 bits.
"""
import numba
import numpy as np
import pytest

from arso_bench import get_problem, performance_index, simulate
from arso_bench.engine import compiled
from arso_bench.engine.simulation import grid
from arso_bench.engine.soa_reference import soa_J

# One problem in the fast tier; the others compile and run slowly: the slow tier.
PROBLEMS = ["aircraft6", pytest.param("vanderpol", marks=pytest.mark.slow),
            pytest.param("aircraft12", marks=pytest.mark.slow),
            pytest.param("cartpole", marks=pytest.mark.slow)]
# A batch of 3 runs one candidate at a time, 24 in blocks of 12 on two threads, 200 in
# blocks of 64 and one of 8 (BLOCK and NARROW of arso_bench/engine/kernel_source.py).
SIZES = (3, 24, 200)


def loop(problem, lam):
    """J (n,) and the run x(0..M) (M+1, n), NaN from an abort on, by a numpy loop."""
    g = grid(problem)
    f, M, N = g.kernels.rhs, problem.M, len(lam)
    x = g.x0.copy()
    history = [f(x, g.U[0])] * N  # newest first; before k = 0 the derivative is xdot(0)
    X = np.full((M + 1, problem.n), np.nan)
    X[0] = x
    sq = np.zeros(problem.n)
    with np.errstate(all="ignore"):
        for k in range(M):
            acc = np.zeros(problem.n)
            for j in range(N):
                acc = acc + lam[j] * history[j]
            x = x + problem.T * acc
            if not (np.isfinite(x).all() and (g.lo <= x).all() and (x <= g.hi).all()):
                return np.full(problem.n, np.inf), X
            X[k + 1] = x
            sq = sq + (x - g.ref[k + 1]) ** 2
            if k + 1 < M:
                history = [f(x, g.U[k + 1])] + history[:-1]
    return np.sqrt(sq / M), X


def candidates(N: int, B: int, seed: int) -> np.ndarray:
    """B random operators of N lambdas around forward difference, many of them unstable."""
    rng = np.random.default_rng(seed)
    lam = rng.uniform(-1.0, 1.0, (B, N)) * 0.8
    lam[:, 0] += 1.0 - lam.sum(axis=1) * rng.uniform(0.0, 1.0, B)
    return lam


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("name", PROBLEMS)
def test_every_path_gives_the_loops_J_to_the_bit(name):
    p = get_problem(name)
    g = grid(p)
    args = (g.x0, g.U, p.T, g.ref, g.lo, g.hi)
    reference = soa_J(p.rhs, p.n)
    aborted = finished = 0
    for N in (1, 2, 3, 4):
        for B in SIZES:
            lam = candidates(N, B, seed=100 * N + B)
            expected = [loop(p, row) for row in lam]
            J = np.array([e[0] for e in expected])
            aborted += int(np.isinf(J[:, 0]).sum())
            finished += int(np.isfinite(J[:, 0]).sum())
            assert same_bits(performance_index(p, lam), J), (N, B)
            assert same_bits(reference(lam, *args), J), (N, B)
            threads = numba.get_num_threads()
            try:
                numba.set_num_threads(1)
                assert same_bits(g.kernels.J_batch(lam, *args), J), (N, B)
            finally:
                numba.set_num_threads(threads)
            for row, (J_row, X_row) in zip(lam[:6], expected):
                assert same_bits(performance_index(p, row), J_row)
                np.testing.assert_array_equal(simulate(p, row), X_row)
            # a strided row (of a Fortran-ordered batch) is read the same way
            assert same_bits(performance_index(p, np.asfortranarray(lam)[0]), J[0])
    # both outcomes are covered, in enough numbers to reach every block and the compaction
    assert aborted >= 20 and finished >= 20, (aborted, finished)


def test_an_aborted_candidate_among_live_ones_leaves_their_J_alone():
    p = get_problem("aircraft6")
    lam = np.tile([1.5, -0.5], (70, 1))
    lam[::7] = (2.5, 0.5)  # unstable at T = 0.5 s: aborted early
    J = performance_index(p, lam)
    assert np.isinf(J[::7]).all() and np.isfinite(np.delete(J, np.s_[::7], axis=0)).all()
    assert same_bits(J[1], performance_index(p, np.array([1.5, -0.5])))
    assert (J[np.arange(70) % 7 != 0] == J[1]).all()


def test_the_kernel_key_follows_the_kernel_source(tmp_path, monkeypatch):
    """A cached kernel built from an older kernel source is never loaded: the key is the
    digest of the generated module, which holds the source text."""
    monkeypatch.setenv("ARSO_BENCH_CACHE_DIR", str(tmp_path / "cache"))
    p = get_problem("oscillator")
    key = compiled._build(p.rhs, p.n, None)["key"]
    assert key == grid(p).kernels.key
    edited = tmp_path / "kernel_source.py"
    edited.write_text(compiled._SOURCE.read_text().replace("BLOCK, NARROW = 64, 6",
                                                           "BLOCK, NARROW = 32, 6"))
    monkeypatch.setattr(compiled, "_SOURCE", edited)
    assert compiled._build(p.rhs, p.n, None)["key"] != key
