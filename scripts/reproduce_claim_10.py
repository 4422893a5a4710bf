"""Claim 10 of results/REPRODUCTION.md: is the paper's ARSO-2 dominated on our aircraft12?

This script evaluates J at Table 2a's ARSO-2 lambdas (1.59111, -0.596767) and on a grid of
401 x 401 points over lambda_0 in [1.2, 1.8], lambda_1 in [-0.8, -0.2], and prints how many
grid points dominate it (J_i no larger in every state and smaller in one); it writes
``results/reproduction/claim_10.txt``. ``--quick`` takes a 41 x 41 grid.
"""
import numpy as np

from arso_bench import get_problem, performance_index
from outfile import RESULTS, command_line, tee

ARSO2 = (1.59111, -0.596767)  # Beale & Cook 1978, Table 2a, column ARSO-2


def main() -> None:
    args = command_line(__doc__, RESULTS / "reproduction" / "claim_10.txt",
                        quick="a 41 x 41 grid instead of 401 x 401").parse_args()
    n = 41 if args.quick else 401
    p = get_problem("aircraft12")
    Jp = performance_index(p, np.array([ARSO2]))[0]
    a, b = np.meshgrid(np.linspace(1.2, 1.8, n), np.linspace(-0.8, -0.2, n))
    J = performance_index(p, np.stack([a.ravel(), b.ravel()], axis=1))
    dominating = int((np.all(J <= Jp, axis=1) & np.any(J < Jp, axis=1)).sum())
    with tee(args.out):
        print(f"{dominating} of {n * n} grid points dominate the paper's ARSO-2 {ARSO2}")


if __name__ == "__main__":
    main()
