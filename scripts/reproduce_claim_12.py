"""Claim 12 of results/REPRODUCTION.md: Milne-Reynolds against the spacing m of its 3/8 corrector.

The paper says Milne-Reynolds is unstable at T = 0.5 s and does not say how often it applies
Newton's 3/8 corrector. This script runs ``steppers.milne_reynolds(problem, m)`` on aircraft6
and aircraft12 at T = 0.5 and 0.25 s for m = 1, 2, 3, 4, 5, 10 and never (m = 10**9) and
prints J, or "aborted"; it writes ``results/reproduction/claim_12.txt``.
"""
import numpy as np

from arso_bench import get_problem
from arso_bench.engine.evaluate import at_period
from arso_bench.engine.steppers import milne_reynolds
from outfile import RESULTS, command_line, tee

SPACINGS = (1, 2, 3, 4, 5, 10, 10**9)  # 10**9: never the 3/8 corrector in a 30 s run


def main() -> None:
    args = command_line(__doc__, RESULTS / "reproduction" / "claim_12.txt").parse_args()
    with tee(args.out):
        print("problem T m J")
        for name in ("aircraft6", "aircraft12"):
            for T in (0.5, 0.25):
                p = at_period(get_problem(name), T)
                for m in SPACINGS:
                    J = milne_reynolds(p, m)
                    shown = ("aborted" if not np.all(np.isfinite(J))
                             else " ".join(f"{v:.6g}" for v in J))
                    print(name, T, "never" if m == 10**9 else m, shown)


if __name__ == "__main__":
    main()
