"""Claim 13 of results/REPRODUCTION.md: what Milne-Reynolds costs against a lambda-operator.

The paper says Milne-Reynolds takes four times the computation of the ARSO operators. This
script counts the rhs calls of one 30 s run of Milne-Reynolds at T = 0.25 s and of AB2 at
T = 0.5 s, on aircraft6 and aircraft12, and times both as plain Python loops over the same
compiled rhs (the best of 7 repeats of 50 runs; the times depend on the machine's load); it
writes ``results/reproduction/claim_13.txt``. ``--quick`` times 2 repeats of 2 runs.
"""
import time

import numpy as np

from arso_bench import get_problem
from arso_bench.engine import steppers
from arso_bench.engine.evaluate import at_period
from arso_bench.engine.simulation import grid
from outfile import RESULTS, command_line, tee


def ab2_loop(p) -> np.ndarray:
    """AB2 as a loop in the steppers' style, one rhs call per step, so the times compare."""
    g = grid(p)
    f, T = g.kernels.rhs, p.T
    x = g.x0.copy()
    X = [x]
    fk = fk1 = np.array(f(x, g.U[0]))
    for k in range(p.M):
        if k:
            fk = np.array(f(x, g.U[k]))
        x = x + T * (1.5 * fk - 0.5 * fk1)
        fk1 = fk
        X.append(x)
    return np.array(X)


def best_time(fn, p, repeats: int, runs: int) -> float:
    """Seconds per run, the least over repeats: the one least disturbed by other work."""
    fn(p)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(runs):
            fn(p)
        times.append((time.perf_counter() - t0) / runs)
    return min(times)


class Counted:
    """An rhs that counts its calls."""

    def __init__(self, f):
        self.f, self.n = f, 0

    def __call__(self, *args):
        self.n += 1
        return self.f(*args)


def rhs_calls(fn, p) -> int:
    k = grid(p).kernels
    counted = Counted(k.rhs)
    # Kernels is frozen: the count goes in for one run and the compiled rhs comes back.
    object.__setattr__(k, "rhs", counted)
    try:
        fn(p)
    finally:
        object.__setattr__(k, "rhs", counted.f)
    return counted.n


def main() -> None:
    args = command_line(__doc__, RESULTS / "reproduction" / "claim_13.txt",
                        quick="time 2 repeats of 2 runs instead of 7 of 50").parse_args()
    repeats, runs = (2, 2) if args.quick else (7, 50)
    with tee(args.out):
        for name in ("aircraft6", "aircraft12"):
            p = get_problem(name)
            p25 = at_period(p, 0.25)
            t_mr = best_time(steppers.milne_reynolds, p25, repeats, runs)
            t_ab = best_time(ab2_loop, p, repeats, runs)
            print(f"{name} MR {t_mr * 1e3:.3f} ms, {rhs_calls(steppers.milne_reynolds, p25)} "
                  f"calls; AB2 {t_ab * 1e3:.3f} ms, {rhs_calls(ab2_loop, p)} calls; "
                  f"time ratio {t_mr / t_ab:.1f}")


if __name__ == "__main__":
    main()
