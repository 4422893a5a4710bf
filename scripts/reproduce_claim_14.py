"""Claim 14 of results/REPRODUCTION.md: how the evaluations to converge grow with N.

The paper says convergence time grows linearly with the number of parameters. This script
fits evaluations ~ N^k by least squares in log-log over N = 2 to 4, for each optimizer of a
store's ``summary.csv`` (column ``evals_to_0.1``: median evaluations until the best so far is
within 0.1 decades of the best known score at that N) that reached it at each of those N, and
prints k; it writes ``results/reproduction/claim_14.txt``.
"""
import csv

import numpy as np

from outfile import RESULTS, command_line, tee


def exponents(rows) -> dict[str, float]:
    """k of evals ~ N^k over N >= 2, per optimizer that got there at every such N.

    A cell where fewer than half the runs got there reads inf in summary.csv.
    """
    by_optimizer = {}
    for r in rows:
        if int(r["N"]) >= 2:
            by_optimizer.setdefault(r["optimizer"], []).append(
                (int(r["N"]), float(r["evals_to_0.1"])))
    out = {}
    for name, points in by_optimizer.items():
        N, e = np.array(points).T
        if len(N) >= 2 and np.all(np.isfinite(e)):
            out[name] = float(np.polyfit(np.log(N), np.log(e), 1)[0])
    return out


def main() -> None:
    parser = command_line(__doc__, RESULTS / "reproduction" / "claim_14.txt")
    parser.add_argument("--summary", type=open, default=str(RESULTS / "summary.csv"),
                        help="the store's summary.csv (default results/summary.csv)")
    args = parser.parse_args()
    with args.summary as f:
        k = exponents(csv.DictReader(f))
    with tee(args.out):
        for name in sorted(k, key=k.get):
            print(f"{name} k = {k[name]:.2f}")


if __name__ == "__main__":
    main()
