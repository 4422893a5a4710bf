"""The numba kernels of one rhs with n states, as source text.

:mod:`.compiled` appends to this text the definitions that depend on the rhs (``n`` and the
tuple-to-array ``store``), writes the result into the kernel cache under the digest of
everything it compiles to, and imports that file with the compiled rhs bound to ``f``; so
``n``, ``store`` and ``f`` are names of the generated module, not of this one. numba then
caches the functions of that real file (:mod:`.kernel_cache`).

The kernels return J = +inf in every component as soon as a state leaves its abort bounds or
turns non-finite: such a trial is aborted, as the paper allows, with no warning and no
exception (``error_model="numpy"`` makes a division by zero give inf instead of raising).

Two layouts, one arithmetic: ``J`` runs one candidate with its n states contiguous;
``J_batch`` runs blocks of candidates as structure of arrays (:func:`J_block`). Both compute
each candidate's J by the same operations in the same order, so the two agree to the bit
(``tests/test_kernel_identity.py``); ``arso_bench bench`` times both against a plain
structure-of-arrays kernel (:mod:`.soa_reference`).
"""
import numba
import numpy as np

JIT = dict(error_model="numpy", nogil=True)


@numba.njit(**JIT)
def derivative(x, u, out):
    store(f(x, u), out)  # noqa: F821  (defined by the generated module)


@numba.njit(**JIT)
def xdot(x, u):
    """The rhs as an array of the n derivatives, for callers in Python."""
    out = np.empty(n)  # noqa: F821
    derivative(x, u, out)
    return out


@numba.njit(**JIT)
def ring(k, idx):
    """idx[j] = the row of xdot(k - j) in the ring buffer of N = idx.size rows.

    Once per step, not once per state: each is an integer division.
    """
    N = idx.size
    for j in range(N):
        idx[j] = (k - j + N) % N


@numba.njit(**JIT)
def advance(lambdas, x, hist, idx, T):
    """x(k+1) = x(k) + T sum_j lambda_j xdot(k-j), xdot(k-j) in row idx[j] of ``hist``."""
    N = lambdas.size
    for i in range(n):  # noqa: F821
        acc = 0.0
        for j in range(N):
            acc += lambdas[j] * hist[idx[j], i]
        x[i] += T * acc


@numba.njit(**JIT)
def inside(x, lo, hi):
    for i in range(n):  # noqa: F821
        # Non-finite is an abort whatever the bounds: an overflow passes an infinite bound.
        if not (np.isfinite(x[i]) and lo[i] <= x[i] <= hi[i]):
            return False
    return True


@numba.njit(**JIT)
def start(lambdas, x0, U):
    N = lambdas.size
    hist = np.empty((N, n))  # noqa: F821
    derivative(x0, U[0], hist[0])
    for j in range(1, N):  # derivatives before k = 0 equal xdot(0)
        hist[j] = hist[0]
    return x0.copy(), hist


@numba.njit(**JIT)
def swap(a, c, d):
    """Exchange columns c and d of the 2-D array ``a``."""
    for i in range(a.shape[0]):
        a[i, c], a[i, d] = a[i, d], a[i, c]


@numba.njit(**JIT)
def J_block(lambdas, x0, U, T, ref, lo, hi, out):
    """J of C candidates, lambdas (C, N), into out (C, n): structure of arrays.

    The states are rows and the candidates the contiguous innermost axis, so that the sum
    over j runs over all live candidates at once; each candidate's own operations are those
    of the single-candidate loop, in the same order, so its J is the same to the bit (no
    fastmath: no reassociation, no fused multiply-add). An aborted candidate's column is
    swapped with the last live one and the live count shrinks (its J is +inf), so that
    aborted trials cost nothing from their abort on.
    """
    C, N = lambdas.shape
    M = U.shape[0]
    lam = np.empty((N, C))
    X = np.empty((n, C))  # noqa: F821
    hist = np.empty((N, n, C))  # noqa: F821
    sq = np.zeros((n, C))  # noqa: F821
    acc = np.empty(C)
    ok = np.empty(C, dtype=np.bool_)
    who = np.arange(C)  # who[c]: the row of ``lambdas`` in column c
    idx = np.empty(N, dtype=np.intp)
    x = np.empty(n)  # noqa: F821
    d = np.empty(n)  # noqa: F821
    derivative(x0, U[0], d)  # derivatives before k = 0 equal xdot(0), the same for all
    for c in range(C):
        for j in range(N):
            lam[j, c] = lambdas[c, j]
        for i in range(n):  # noqa: F821
            X[i, c] = x0[i]
            for j in range(N):
                hist[j, i, c] = d[i]
    live = C
    for k in range(M):
        ring(k, idx)
        for i in range(n):  # noqa: F821
            for c in range(live):
                acc[c] = 0.0
            for j in range(N):
                # Indexed in full, not through a row view: a view in a loop costs a
                # reference count taken and dropped, which is most of a step at C = 1.
                r = idx[j]
                for c in range(live):
                    acc[c] += lam[j, c] * hist[r, i, c]
            for c in range(live):
                X[i, c] += T * acc[c]
        for c in range(live):
            ok[c] = True
        for i in range(n):  # noqa: F821
            for c in range(live):
                # Non-finite is an abort whatever the bounds: an overflow passes an
                # infinite bound.
                v = X[i, c]
                ok[c] &= np.isfinite(v) and lo[i] <= v <= hi[i]
        for c in range(live - 1, -1, -1):  # downwards: column live - 1 is checked already
            if not ok[c]:
                out[who[c]] = np.inf
                live -= 1
                if c != live:
                    swap(lam, c, live)
                    swap(X, c, live)
                    swap(sq, c, live)
                    for j in range(N):
                        swap(hist[j], c, live)
                    who[c], who[live] = who[live], who[c]
        if live == 0:
            return
        for i in range(n):  # noqa: F821
            r = ref[k + 1, i]
            for c in range(live):
                sq[i, c] += (X[i, c] - r) ** 2
        if k + 1 < M:
            r = (k + 1) % N
            for c in range(live):
                for i in range(n):  # noqa: F821
                    x[i] = X[i, c]
                derivative(x, U[k + 1], d)
                for i in range(n):  # noqa: F821
                    hist[r, i, c] = d[i]
    for c in range(live):
        for i in range(n):  # noqa: F821
            out[who[c], i] = np.sqrt(sq[i, c] / M)


@numba.njit(**JIT)
def J(lambdas, x0, U, T, ref, lo, hi):
    M = U.shape[0]
    N = lambdas.size
    x, hist = start(lambdas, x0, U)
    idx = np.empty(N, dtype=np.intp)
    sq = np.zeros(n)  # noqa: F821
    for k in range(M):
        ring(k, idx)
        advance(lambdas, x, hist, idx, T)
        if not inside(x, lo, hi):
            return np.full(n, np.inf)  # noqa: F821
        for i in range(n):  # noqa: F821
            sq[i] += (x[i] - ref[k + 1, i]) ** 2
        if k + 1 < M:
            derivative(x, U[k + 1], hist[(k + 1) % N])
    return np.sqrt(sq / M)


# Candidates per block of the batched path (ours): wide enough for the loops over candidates
# to run in SIMD registers, small enough for a block's history to stay in the L1 cache
# (N n BLOCK doubles: 6 KB for aircraft12 at N = 1), and 16 blocks to share out in a batch of
# 1,024. Below NARROW candidates per thread the loops over candidates cost more than they
# save, and the candidates run one at a time (ours: on aircraft6 one candidate in a block
# costs about twice the single path, four about the same, eight three quarters).
BLOCK, NARROW = 64, 6


@numba.njit(parallel=True, **JIT)
def J_batch(lambdas, x0, U, T, ref, lo, hi, threads):
    """J (B, n) of lambdas (B, N) over numba's threads, ``threads`` of them.

    ``threads`` is an argument because numba.get_num_threads() in compiled code reads a
    dynamic global, which numba refuses to cache.
    """
    B = lambdas.shape[0]
    out = np.empty((B, n))  # noqa: F821
    # At least one block per thread, so that a small batch still uses every thread.
    width = min(BLOCK, -(-B // threads))
    if width < NARROW:
        for b in numba.prange(B):
            out[b] = J(lambdas[b], x0, U, T, ref, lo, hi)
        return out
    for b in numba.prange(-(-B // width)):
        first, last = b * width, min(B, (b + 1) * width)
        J_block(lambdas[first:last], x0, U, T, ref, lo, hi, out[first:last])
    return out


@numba.njit(**JIT)
def trajectory(lambdas, x0, U, T, lo, hi):
    M = U.shape[0]
    N = lambdas.size
    X = np.full((M + 1, n), np.nan)  # noqa: F821
    x, hist = start(lambdas, x0, U)
    idx = np.empty(N, dtype=np.intp)
    X[0] = x
    for k in range(M):
        ring(k, idx)
        advance(lambdas, x, hist, idx, T)
        if not inside(x, lo, hi):
            return X
        X[k + 1] = x
        if k + 1 < M:
            derivative(x, U[k + 1], hist[(k + 1) % N])
    return X
