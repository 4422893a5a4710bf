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


def scored_against(record: dict, scale) -> bool | None:
    """Whether ``record``'s score is its J against ``scale`` (to rounding); None if the
    record holds no finite J and score to tell by."""
    J, s = record.get("J"), record.get("score")
    if J is None or s is None or not np.all(np.isfinite(np.asarray(J, float))):
        return None
    J, scale = np.asarray(J, float), np.asarray(scale, float)
    if J.shape != scale.shape:
        return False
    return abs(float(np.mean(np.log10(J / scale))) - s) <= AGREE * max(1.0, abs(s))


def unit(records: list[dict], facts: dict | None) -> str:
    """SIGNAL or FORWARD_DIFFERENCE, the unit of the scores of ``records`` (one problem)."""
    J_fd = None if facts is None else fd_J(facts)
    told = [scored_against(r, J_fd) for r in records] if J_fd is not None else []
    told = [t for t in told if t is not None]
    return FORWARD_DIFFERENCE if told and all(told) else SIGNAL


def old_units(records: list[dict], facts: dict) -> list[str]:
    """The problems of ``records`` whose scores are in forward difference's unit."""
    problems = sorted({r["problem"] for r in records})
    return [p for p in problems if FORWARD_DIFFERENCE
            == unit([r for r in records if r["problem"] == p], facts.get(p))]
