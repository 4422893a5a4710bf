"""A finite stand-in for the score of an aborted trial, for libraries that cannot take +inf.

Several NLopt algorithms crash, hang or return NaN on a non-finite objective, and simplex and
model-based methods compute with the values they see (docs/design.md). Every finite score
is a mean of log10 ratios of doubles, so |score| < 700; PENALTY = 1e3 is above all of them
and small enough not to swamp a quadratic model (ours). The objective still records the
trial as aborted and keeps its own best so far.
"""

PENALTY = 1e3


def finite(score: float) -> float:
    """``score``, or PENALTY in its place if it is +inf (an aborted trial)."""
    return score if score < PENALTY else PENALTY
