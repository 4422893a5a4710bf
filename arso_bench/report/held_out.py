"""The report's "Held-out inputs": how the operators a suite tuned on one input do on the others.

A suite with ``held_out`` (:class:`arso_bench.suites.Suite`) judges each run's final
operator on its system's other instances at the same period; the record holds those scores
(``held_out_scores``). The gap of a run on held-out instance B is its score there minus B's
target base at the same N (the reference, or the best run tuned on B itself in the store:
:func:`.cells.bases`): 0 where an operator tuned elsewhere is as good on B as the best tuned
on B, positive by the decades it gives away. The table gives, per system, N and optimizer,
the median gap over runs and held-out instances, and the share of them whose operator
aborts on B (an operator tuned on one input that diverges on another).
"""
from __future__ import annotations

from collections import defaultdict

import numpy as np

from ..registry import split_instance
from .cells import bases
from .runtimes import label
from .tables import markdown


def section(records: list[dict]) -> str:
    """The section, or "" for a store whose runs were judged on no held-out instance."""
    judged = [r for r in records if r.get("held_out_scores")]
    if not judged:
        return ""
    base = {(p, N): b for (p, _, N), (b, _) in bases(records).items()}
    gaps = defaultdict(list)
    for r in judged:
        system = split_instance(r["problem"])[0]
        for name, s in r["held_out_scores"].items():
            if (name, r["N"]) in base:
                gaps[(system, r["N"], label(r))].append(
                    np.inf if s is None else s - base[(name, r["N"])])
    rows = [[system, N, o, f"{np.median(g):+.3f}" if np.isfinite(np.median(g)) else "aborts",
             f"{np.mean(~np.isfinite(g)):.0%}", len(g)]
            for (system, N, o), g in sorted(gaps.items())]
    return ("## Held-out inputs\n\nEach run's final operator judged on its system's other "
            "inputs at the same period: the gap is its score there minus that input's target "
            "base at the same N (decades; 0: as good as the best tuned on that input itself, "
            "positive: what tuning elsewhere gives away).\n\n"
            + markdown(["system", "N", "optimizer", "median gap", "aborts there",
                        "runs x inputs"], rows))
