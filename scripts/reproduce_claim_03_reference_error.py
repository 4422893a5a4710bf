"""Claim 3 of results/REPRODUCTION.md: the RK4 reference's own error on aircraft6.

J is measured against RK4 at 0.05 s (ten sub-steps of T = 0.5 s). This script prints the RMS
difference over the run between that reference and RK4 at 0.005 s, per state, the floor below
which no J can be resolved; it writes ``results/reproduction/claim_03_reference_error.txt``.
"""
import dataclasses

import numpy as np

from arso_bench import get_problem
from arso_bench.engine.reference import rk4_reference
from outfile import RESULTS, command_line, tee


def main() -> None:
    args = command_line(__doc__, RESULTS / "reproduction" / "claim_03_reference_error.txt")\
        .parse_args()
    p = get_problem("aircraft6")
    a = rk4_reference(p)
    b = rk4_reference(dataclasses.replace(p, ref_substeps=100))
    rms = np.sqrt(np.mean((a[1:] - b[1:]) ** 2, axis=0))
    with tee(args.out):
        print("RMS of RK4 at 0.05 s minus RK4 at 0.005 s: "
              + ", ".join(f"{s} {v:.2g}" for s, v in zip(p.state_names, rms)))


if __name__ == "__main__":
    main()
