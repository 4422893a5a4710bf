"""Exact (Clopper-Pearson) confidence intervals on shares of runs.

References
----------
Clopper, Pearson, "The use of confidence or fiducial limits illustrated in the case of the
binomial", Biometrika 26 (1934) 404-413.
"""
from __future__ import annotations

import math
from functools import lru_cache

LEVEL = 0.95


@lru_cache(maxsize=None)  # a report asks for the same few (k, n) hundreds of times
def clopper_pearson(k: int, n: int, level: float = LEVEL) -> tuple[float, float]:
    """The exact two-sided interval on a share of k successes in n runs (NaN, NaN if n = 0)."""
    if n == 0:
        return math.nan, math.nan
    from scipy.stats import binomtest
    ci = binomtest(k, n).proportion_ci(confidence_level=level, method="exact")
    return float(ci.low), float(ci.high)


def interval_text(share: float, n: int, level: float = LEVEL) -> str:
    """``60% [15, 95]``: a share of n runs with its interval, in percent."""
    if n == 0:
        return "-"
    lo, hi = clopper_pearson(round(share * n), n, level)
    return f"{share:.0%} [{lo * 100:.0f}, {hi * 100:.0f}]"


def share_text(k: int, n: int, level: float = LEVEL) -> str:
    """``3/5 = 60 % [15, 95]``: the share with its interval, in percent."""
    if n == 0:
        return "0/0"
    lo, hi = clopper_pearson(k, n, level)
    return f"{k}/{n} = {k / n:.0%} [{lo * 100:.0f}, {hi * 100:.0f}]"
