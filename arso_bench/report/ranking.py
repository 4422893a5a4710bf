"""Ranks and tests: rank-sum tests of runtimes to a target, the leader against each other
method with Holm's correction, Friedman's test with Iman and Davenport's F across the
independent instances of a suite, and Nemenyi's critical difference of mean ranks.

References
----------
Holm, "A simple sequentially rejective multiple test procedure", Scand. J. Statist. 6 (1979)
65-70.
Mann, Whitney, "On a test of whether one of two random variables is stochastically larger
than the other", Ann. Math. Statist. 18 (1947) 50-60.
Hansen, Auger, Brockhoff, Tusar, Tusar, "COCO: performance assessment", arXiv:1605.03560
(2016), and cocopp's practice: rank-sum tests of runtimes to a target, unsuccessful runs
ranked after the successful ones by their final value.
Iman, Davenport, "Approximations of the critical region of the Friedman statistic", Comm.
Statist. A 9 (1980) 571-595.
Friedman, "The use of ranks to avoid the assumption of normality implicit in the analysis of
variance", J. Amer. Statist. Assoc. 32 (1937) 675-701.
Demsar, "Statistical comparisons of classifiers over multiple data sets", J. Mach. Learn.
Res. 7 (2006) 1-30, sections 3.2.2 (Friedman, Nemenyi) and 4 (critical-difference diagram).
"""
from __future__ import annotations

import math
import numpy as np

ALPHA = 0.05
# Scores closer than this (decades) tie: the resolution of the stored traces (TRACE_STEP),
# below which the order of two converged runs is noise. Ours.
RESOLUTION = 1e-6


def holm(pvalues) -> np.ndarray:
    """Holm-adjusted p-values: the k-th smallest times (m - k + 1), made non-decreasing in
    that order, capped at 1. Reject where the adjusted value is <= alpha."""
    p = np.asarray(pvalues, float)
    order = np.argsort(p, kind="stable")
    scaled = p[order] * (len(p) - np.arange(len(p)))
    out = np.empty_like(p)
    out[order] = np.minimum(np.maximum.accumulate(scaled), 1.0)
    return out


def smallest_p(n1: int, n2: int) -> float:
    """The smallest two-sided p-value the exact Mann-Whitney test can give samples of n1 and
    n2 without ties: the two extreme orderings of C(n1 + n2, n1), 2 / C(n1 + n2, n1)."""
    if n1 < 1 or n2 < 1:
        return 1.0
    return min(1.0, 2 / math.comb(n1 + n2, n1))


def testable(n1: int, n2: int, m: int, alpha: float = ALPHA) -> bool:
    """Whether samples of n1 and n2 can reach Holm's first rejection over m comparisons,
    smallest_p <= alpha / m.

    Ours: a comparison that cannot pass the first threshold is called not testable, though
    after other rejections it would face a looser one; in a cell every method has the same
    number of runs, so then no comparison can pass the first one either.
    """
    return smallest_p(n1, n2) <= alpha / m


def runtime_ranks(runtimes, finals) -> np.ndarray:
    """Joint ranks (1 best, ties averaged) of runs by runtime to a target, COCO's order:
    every run that reached the target before every run that did not, those by final score.

    Parameters
    ----------
    runtimes : array_like
        Evaluations to the target, +inf for a run that never reached it.
    finals : array_like
        Final scores, lower better (+inf for none); compared to RESOLUTION.
    """
    from scipy.stats import rankdata
    t, f = np.asarray(runtimes, float), _finite(finals)
    ok = np.isfinite(t)
    # Success first; a failed run's runtime is +inf, its final value orders it.
    keys = list(zip(np.where(ok, 0.0, 1.0), np.where(ok, t, f)))
    distinct = sorted(set(keys))
    return rankdata([distinct.index(k) for k in keys])


def leader_tests(runs: dict[str, tuple], leader: str, alpha: float = ALPHA) -> list[dict]:
    """Two-sided Mann-Whitney tests of the leader's runtimes against each other method's,
    Holm-adjusted over those k - 1 comparisons.

    ``runs`` maps a label to (runtimes to the target, final scores) of its runs. Both samples
    are ranked together by :func:`runtime_ranks`. scipy's ``mannwhitneyu`` with
    ``method="exact"`` where the joint ranks have no ties and n1 + n2 <= 40, else
    ``"asymptotic"`` (normal, tie and continuity corrected); ours: the bound 40 keeps the
    exact distribution cheap. Identical rankings (all tied) get p = 1. Each row: ``other``,
    ``n`` (the leader's runs and its), ``p``, ``p_holm``, ``method``, ``testable`` (see
    :func:`testable`), ``better`` (the label with the lower mean rank, None if equal).
    """
    from scipy.stats import mannwhitneyu
    others = [o for o in sorted(runs) if o != leader]
    lt, lf = runs[leader]
    rows = []
    for o in others:
        t, f = runs[o]
        n1, n2 = len(lt), len(t)
        r = runtime_ranks(np.r_[lt, t], np.r_[lf, f])
        x, y = r[:n1], r[n1:]
        ties = len(np.unique(r)) < len(r)
        method = "exact" if not ties and n1 + n2 <= 40 else "asymptotic"
        p = 1.0 if np.ptp(r) == 0 else float(
            mannwhitneyu(x, y, alternative="two-sided", method=method).pvalue)
        rows.append({"other": o, "n": (n1, n2), "p": p, "method": method,
                     "testable": testable(n1, n2, len(others), alpha),
                     "better": None if x.mean() == y.mean() else
                     (leader if x.mean() < y.mean() else o)})
    for row, q in zip(rows, holm([r["p"] for r in rows])):
        row["p_holm"] = float(q)
    return rows


def not_testable(n: tuple) -> str:
    """``not testable with 5 runs`` (``with 1 run``, ``with 5 and 3 runs``)."""
    n1, n2 = n
    if n1 != n2:
        return f"not testable with {n1} and {n2} runs"
    return f"not testable with {n1} run" + ("" if n1 == 1 else "s")


def _finite(values) -> np.ndarray:
    """Scores rounded to RESOLUTION, +inf replaced by a value above every finite one (so
    ranks stay defined and such runs rank last)."""
    v = np.asarray(values, float)
    top = np.max(v[np.isfinite(v)], initial=0.0) + 1.0
    return np.round(np.where(np.isfinite(v), v, top) / RESOLUTION) * RESOLUTION


def block_ranks(table) -> np.ndarray:
    """Ranks within each row of ``table`` (1 best, ties averaged), values compared to
    RESOLUTION."""
    from scipy.stats import rankdata
    v = np.atleast_2d(np.asarray(table, float))
    return rankdata(_finite(v.ravel()).reshape(v.shape), axis=1)


def friedman(table: np.ndarray) -> dict:
    """Friedman's test, Iman and Davenport's F and mean ranks of k methods over B blocks.

    Parameters
    ----------
    table : ndarray, shape (B, k)
        A value per block and method, lower better; compared to RESOLUTION. The blocks must
        be independent (Demsar 2006, section 3.2.2).

    Returns
    -------
    dict
        ``ranks`` (mean rank per method, 1 best, ties averaged), ``statistic`` and ``p``
        (scipy's chi-square form), ``F`` and ``p_F`` (Iman and Davenport 1980:
        F = (B - 1) chi2 / (B (k - 1) - chi2) on k - 1 and (k - 1)(B - 1) degrees of
        freedom; the test of record), NaN with fewer than 3 methods or 2 blocks, ``cd`` (the
        Nemenyi critical difference at ALPHA).
    """
    from scipy.stats import f as fisher, friedmanchisquare
    B, k = table.shape
    v = _finite(table.ravel()).reshape(B, k)
    ranks = block_ranks(table).mean(axis=0)
    statistic = p = F = p_F = math.nan
    if k >= 3 and B >= 2 and np.ptp(v, axis=1).any():
        res = friedmanchisquare(*v.T)
        statistic, p = float(res.statistic), float(res.pvalue)
        # chi2 = B (k - 1) when every block ranks the methods alike: F is infinite.
        gap = B * (k - 1) - statistic
        F = (B - 1) * statistic / gap if gap > 0 else math.inf
        p_F = float(fisher.sf(F, k - 1, (k - 1) * (B - 1))) if gap > 0 else 0.0
    return {"ranks": ranks, "statistic": statistic, "p": p, "F": F, "p_F": p_F,
            "cd": nemenyi_cd(k, B)}


def separated(ranks, cd: float) -> list[tuple[int, int]]:
    """Index pairs (i, j) of methods whose mean ranks differ by at least the critical
    difference (Demsar 2006, section 3.2.2)."""
    r = np.asarray(ranks, float)
    return [(i, j) for i in range(len(r)) for j in range(i + 1, len(r))
            if abs(r[i] - r[j]) >= cd]


def nemenyi_cd(k: int, B: int, alpha: float = ALPHA) -> float:
    """Nemenyi's critical difference of mean ranks: q_alpha sqrt(k (k + 1) / (6 B)), with
    q_alpha the studentized range quantile over sqrt 2 (Demsar 2006, eq. after (2))."""
    if k < 2 or B < 1:
        return math.nan
    from scipy.stats import studentized_range
    q = studentized_range.ppf(1 - alpha, k, np.inf) / math.sqrt(2)
    return float(q * math.sqrt(k * (k + 1) / (6 * B)))
