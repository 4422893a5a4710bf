"""Claims 3 and 12 of results/REPRODUCTION.md: Milne-Reynolds started from the reference.

Our Milne-Reynolds takes its first three steps with RK4 on grid samples of the input. This
script starts it instead from the RK4 reference's first four samples, with the same predictor,
Simpson and 3/8 correctors (every m-th step) and abort bounds, so that what is left is the
multistep method's own error; it prints J on aircraft6 at T = 0.25 s (m = 2) and whether each
spacing m = 1 to 4 and never aborts at T = 0.5 s, and writes
``results/reproduction/claim_03_exact_start.txt``.
"""
import numpy as np

from arso_bench import get_problem
from arso_bench.engine.evaluate import at_period
from arso_bench.engine.simulation import grid
from outfile import RESULTS, command_line, tee


def milne_reynolds_exact_start(p, m: int = 2) -> np.ndarray | None:
    """J of Milne-Reynolds from the reference's x(0..3); None where the run aborts."""
    g = grid(p)
    f, T, M = g.kernels.rhs, p.T, p.M
    U = np.vstack([g.U, p.sample_control(np.array([M * T]))])
    X = [g.ref[k].copy() for k in range(4)]
    F = [np.array(f(x, U[k])) for k, x in enumerate(X)]
    with np.errstate(all="ignore"):
        for k in range(3, M):
            predicted = X[k - 3] + 4 * T / 3 * (2 * F[k] - F[k - 1] + 2 * F[k - 2])
            fp = np.array(f(predicted, U[k + 1]))
            if (k - 3) % m == m - 1:
                x = X[k - 2] + 3 * T / 8 * (fp + 3 * F[k] + 3 * F[k - 1] + F[k - 2])
            else:
                x = X[k - 1] + T / 3 * (fp + 4 * F[k] + F[k - 1])
            if not np.all((x >= g.lo) & (x <= g.hi)):
                return None
            X.append(x)
            F.append(np.array(f(x, U[k + 1])))
    return np.sqrt(np.mean((np.array(X)[1:] - g.ref[1:]) ** 2, axis=0))


def main() -> None:
    args = command_line(__doc__, RESULTS / "reproduction" / "claim_03_exact_start.txt")\
        .parse_args()
    a6 = get_problem("aircraft6")
    with tee(args.out):
        J = milne_reynolds_exact_start(at_period(a6, 0.25))
        print("aircraft6 T 0.25 m 2 J " + " ".join(f"{v:.3g}" for v in J))
        for m in (1, 2, 3, 4, 10**9):
            J = milne_reynolds_exact_start(at_period(a6, 0.5), m)
            print(f"aircraft6 T 0.5 m {'never' if m == 10**9 else m} "
                  + ("aborted" if J is None else "runs, J1 " + f"{J[0]:.3g}"))


if __name__ == "__main__":
    main()
