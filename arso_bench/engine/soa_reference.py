"""A yardstick for the compiled paths: a plain structure-of-arrays kernel on one thread.

``bench`` times it beside the project's kernels in the same process, so that their cost is
judged against what the machine does with the simplest fast layout rather than against the
naive loop alone. It is written once, over any rhs, and shares no code with the kernels of
:mod:`.kernel_source`: the states are rows and the candidates the contiguous innermost axis
of every array, the ring-buffer rows of a step are computed once, and an aborted candidate
is only marked (no compaction, no blocks, no threads). Its J is the project's to the bit
(the same operations per candidate, in the same order, no fastmath), which ``bench`` and the
tests check.

Compiled on each call of :func:`soa_J` (seconds), never cached: it serves measurement only.
"""
from __future__ import annotations

from typing import Callable

import numba
import numpy as np

JIT = dict(error_model="numpy", nogil=True)


def soa_J(rhs: Callable, n: int) -> Callable:
    """The reference kernel of ``rhs`` with n states.

    Returns
    -------
    callable
        (lambdas (B, N), x0 (n,), U (M, r), T, ref (M+1, n), lo (n,), hi (n,)) -> J (B, n),
        +inf in every component of an aborted candidate.
    """
    f = numba.njit(**JIT)(rhs)

    @numba.njit(**JIT)
    def store(d, hist, r, c):
        # An rhs may return a tuple of mixed types (a literal 0 beside floats): unrolled.
        i = 0
        for v in numba.literal_unroll(d):
            hist[r, i, c] = v
            i += 1

    @numba.njit(**JIT)
    def J(lambdas, x0, U, T, ref, lo, hi):
        B, N = lambdas.shape
        M = U.shape[0]
        lam = np.ascontiguousarray(lambdas.T)
        X = np.empty((n, B))
        hist = np.empty((N, n, B))
        sq = np.zeros((n, B))
        acc = np.empty(B)
        alive = np.ones(B, dtype=np.bool_)
        idx = np.empty(N, dtype=np.intp)
        x = np.empty(n)
        for c in range(B):
            X[:, c] = x0
            store(f(x0, U[0]), hist, 0, c)
            for j in range(1, N):  # derivatives before k = 0 equal xdot(0)
                hist[j, :, c] = hist[0, :, c]
        for k in range(M):
            for j in range(N):
                idx[j] = (k - j + N) % N
            for i in range(n):
                for c in range(B):
                    acc[c] = 0.0
                for j in range(N):
                    r = idx[j]
                    for c in range(B):
                        acc[c] += lam[j, c] * hist[r, i, c]
                for c in range(B):
                    X[i, c] += T * acc[c]
            for i in range(n):
                for c in range(B):
                    v = X[i, c]
                    if not (np.isfinite(v) and lo[i] <= v <= hi[i]):
                        alive[c] = False
                    sq[i, c] += (v - ref[k + 1, i]) ** 2
            if not alive.any():
                break
            if k + 1 < M:
                for c in range(B):
                    if alive[c]:
                        for i in range(n):
                            x[i] = X[i, c]
                        store(f(x, U[k + 1]), hist, (k + 1) % N, c)
        out = np.empty((B, n))
        for c in range(B):
            for i in range(n):
                out[c, i] = np.sqrt(sq[i, c] / M) if alive[c] else np.inf
        return out

    return J
