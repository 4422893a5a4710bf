"""In which unit a store's scores were made: each state's signal, or forward difference.

The score's unit was forward difference's J_i before it became each state's signal
(:mod:`arso_bench.scoring`); a store made before holds scores a constant per problem away
from today's. The report reads its scores as recorded and says which unit they are in: a
problem's runs are in forward difference's unit when every score recomputed from its J
against forward difference's J (the store's ``problems.json``) agrees with the one recorded.
"""
from __future__ import annotations

import numpy as np

SIGNAL = "signal"
FORWARD_DIFFERENCE = "forward difference"
# Recorded scores are doubles written by json: the same computation agrees to rounding.
AGREE = 1e-9


def fd_J(facts: dict) -> np.ndarray | None:
    """Forward difference's J at the problem's own T, from its stored facts (None if absent
    or aborted)."""
    for c in facts.get("classical", ()):
        if c["operator"] == "fd" and c["T"] == facts["T"]:
            J = c["J"]
            return None if any(v is None for v in J) else np.asarray(J, float)
    return None


def unit(records: list[dict], facts: dict | None) -> str:
    """SIGNAL or FORWARD_DIFFERENCE, the unit of the scores of ``records`` (one problem)."""
    J_fd = None if facts is None else fd_J(facts)
    scored = [r for r in records if r.get("J") is not None and r.get("score") is not None
              and np.all(np.isfinite(np.asarray(r["J"], float)))]
    if J_fd is None or not scored:
        return SIGNAL
    for r in scored:
        J = np.asarray(r["J"], float)
        if J.shape != J_fd.shape:
            return SIGNAL
        then = float(np.mean(np.log10(J / J_fd)))
        if abs(then - r["score"]) > AGREE * max(1.0, abs(then)):
            return SIGNAL
    return FORWARD_DIFFERENCE


def old_units(records: list[dict], facts: dict) -> list[str]:
    """The problems of ``records`` whose scores are in forward difference's unit."""
    problems = sorted({r["problem"] for r in records})
    return [p for p in problems if FORWARD_DIFFERENCE
            == unit([r for r in records if r["problem"] == p], facts.get(p))]
