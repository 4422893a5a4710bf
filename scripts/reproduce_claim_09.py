"""Claim 9 of results/REPRODUCTION.md: where J1 of the one-parameter operator is least.

The paper's text says J1 "reaches its minimum value, 3.9, for a parameter value of unity"
(forward difference). This script minimises J1(lambda_0) of aircraft6 over [0.999, 1.001] and
prints the least J1, where it lies and J1(1); it writes
``results/reproduction/claim_09.txt``.
"""
import numpy as np
from scipy.optimize import minimize_scalar

from arso_bench import get_problem, performance_index
from outfile import RESULTS, command_line, tee


def J1(problem, lambda0: float) -> float:
    return float(performance_index(problem, np.array([lambda0]))[0])


def main() -> None:
    args = command_line(__doc__, RESULTS / "reproduction" / "claim_09.txt").parse_args()
    p = get_problem("aircraft6")
    # The bracket holds the valley found by a scan; xatol far below its width.
    r = minimize_scalar(lambda lam: J1(p, lam), bounds=(0.999, 1.001), method="bounded",
                        options={"xatol": 1e-9})
    with tee(args.out):
        print(f"J1 least {r.fun:.4g} ft at lambda_0 = {r.x:.6f}; J1(1) = {J1(p, 1.0):.4g} ft")


if __name__ == "__main__":
    main()
