"""Each system's error against its own signal: what a per-state score scale would read.

Run ``python scripts/signal_scales.py``: for every system of the ``standard`` suite (under
input1 and random-1) and of ``hard``, it takes each state's signal, the RMS over the run of
its reference's excursion from its initial value, sqrt(mean_k (x*_i(k) - x*_i(0))^2) over the
samples J counts, and writes to ``results/signal_scales.txt`` the states that do not move
(none), the largest error-to-signal ratio J_i / signal_i of forward difference and of
Adams-Bashforth 2, and the mean over states of log10(J_i / signal_i) of each: the score on
that scale, where 0 is an error as large as the signal ("-" where the operator aborts): the
score itself (:mod:`arso_bench.scoring`), whose unit this signal is.
"""
from __future__ import annotations

import numpy as np

from outfile import RESULTS, command_line, tee

from arso_bench import J_scale, get_problem, performance_index
from arso_bench.scoring import still_states
from arso_bench.problems.suites import HARD, SYSTEMS


def row(name: str, width: int) -> str:
    problem = get_problem(name)
    signal = J_scale(problem)
    still = len(still_states(problem))
    cells = []
    for lam in ([1.0], [1.5, -0.5]):
        ratio = performance_index(problem, np.array(lam)) / signal
        cells += ([f"{ratio.max():10.3g}", f"{np.mean(np.log10(ratio)):+8.2f}"]
                  if np.all(np.isfinite(ratio)) else [f"{'-':>10}", f"{'-':>8}"])
    return f"{name:<{width}}  {problem.n:>3}  {still:>5}  " + "  ".join(cells)


def main():
    parser = command_line(__doc__, RESULTS / "signal_scales.txt",
                          quick="every system but aircraft6")
    args = parser.parse_args()
    names = [f"{s}:{i}" for s in SYSTEMS for i in ("input1", "random-1")] + list(HARD)
    width = max(len(n) for n in names)
    if args.quick:
        names = names[:2]
    with tee(args.out):
        print("python scripts/signal_scales.py" + (" --quick" if args.quick else ""))
        print("error against each state's signal (RMS excursion of the reference from x(0)): "
              "largest J_i / signal_i and mean log10(J_i / signal_i)")
        print(f"{'system':<{width}}  {'n':>3}  {'still':>5}  {'FD max':>10}  {'FD score':>8}  "
              f"{'AB2 max':>10}  {'AB2 score':>8}")
        for name in names:
            print(row(name, width))


if __name__ == "__main__":
    main()
