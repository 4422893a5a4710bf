"""The paper's own judgement beside the scalar score: J vectors, dominance and hypervolume.

ARSO accepts a trial only if no state's RMS error grows and one shrinks, so it optimises the
vector J, not the score. Per cell with a reference (:mod:`arso_bench.references`), each run's
final J is judged against the reference's J: it dominates it (every J_i <= and one <), is
dominated by it, equals it, or is incomparable. And each method's final points of the cell
have a hypervolume: the volume of the region they dominate in the space of per-state errors
in decades of each state's signal, y_i = log10(J_i / s_i) (:func:`arso_bench.scoring.J_scale`),
bounded by y = 0, every error as large as its signal (the score's zero; ours). Larger is
better; a point that does not integrate some state (y_i > 0) covers nothing.

The hypervolume is exact (:func:`arso_bench.analysis.hypervolume.hypervolume`).
"""
from __future__ import annotations

from collections import Counter, defaultdict

import numpy as np

from ..analysis.hypervolume import hypervolume
from ..references import reference
from ..scoring import dominates
from .cells import bases, instance, name
from .runtimes import label
from .tables import markdown

VERDICTS = ("dominates", "equal", "incomparable", "dominated")


def verdict(J, ref) -> str:
    """How ``J`` stands against ``ref`` by the paper's rule."""
    J, ref = np.asarray(J, float), np.asarray(ref, float)
    if np.array_equal(J, ref):
        return "equal"
    if dominates(J, ref):
        return "dominates"
    if dominates(ref, J):
        return "dominated"
    return "incomparable"


def section(records: list[dict]) -> str:
    """The "J vectors against the reference" section of report.md ("" if no cell has one)."""
    cells = defaultdict(lambda: defaultdict(list))
    base = bases(records)
    for r in records:
        if r.get("J") is not None and base[instance(r)][1] == "reference":
            cells[instance(r)][label(r)].append(r)
    if not cells:
        return ""
    parts = ["## J vectors against the reference (the paper's rule)",
             "Each run's final J against the reference point's J of its problem and N "
             "(dominates: every state's error <= and one <; the paper's ARSO accepts only such "
             "moves); hypervolume: of the method's final points in per-state decades "
             "log10(J_i / s_i), s_i the state's signal, bounded by 0 (error = signal), "
             "larger is better."]
    for key, by in sorted(cells.items(), key=lambda kv: str(kv[0])):
        ref = reference(key[0], key[2])
        unit = np.asarray(ref.J_scale, float)
        rows = []
        for o, runs in sorted(by.items()):
            count = Counter(verdict(r["J"], ref.J) for r in runs)
            y = np.log10(np.array([r["J"] for r in runs], float) / unit)
            hv = hypervolume(y, np.zeros(len(unit)))
            rows.append([o, len(runs)] + [count[v] for v in VERDICTS] + [f"{hv:.4g}"])
        ref_hv = hypervolume(np.log10(np.asarray(ref.J, float) / unit)[None], np.zeros(len(unit)))
        parts += [f"### {name(key)} (the reference alone: hypervolume {ref_hv:.4g})",
                  markdown(["optimizer", "runs"] + list(VERDICTS) + ["hypervolume"], rows)]
    return "\n\n".join(parts)
