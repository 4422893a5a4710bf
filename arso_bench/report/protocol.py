"""The report's account of the experiment: how the runs started, how often each was
restarted, and what its targets are measured from.

Under the protocol of record every run of a cell starts at its seed's own start, the same
for every optimizer, and a method that stops before its budget is restarted from its seed's
next start (:mod:`arso_bench.harness.instances`); the targets are offsets from a committed
reference (:mod:`arso_bench.references`). A store made otherwise says so here, in words,
so that a share over runs that are one run repeated is not read as a share over distinct
runs.
"""
from __future__ import annotations

from collections import Counter, defaultdict

import numpy as np

from ..references import reference
from .cells import bases, beaten, instance, name
from .runtimes import label
from .tables import markdown


def section(records: list[dict]) -> str:
    """The "Protocol" section of report.md: starts, restarts, target bases."""
    if not records:
        return ""
    return "\n\n".join(p for p in ("## Protocol", _starts(records), _restarts(records),
                                   _settings(records), _bases(records), _beaten(records))
                       if p)


def _starts(records: list[dict]) -> str:
    kinds = Counter("instance" if r.get("instance") is True else "common" for r in records)
    distinct = {r["run_id"] for r in records}
    starts = {(instance(r), tuple(r["start"]) if r.get("start") else None, r["seed"])
              for r in records}
    text = (f"Starts: {kinds['instance']} runs from their seed's own start (the same for every "
            f"optimizer of a cell), {kinds['common']} from one common start; "
            f"{len(starts)} distinct (problem, N, start, seed) among {len(distinct)} runs.")
    if kinds["common"]:
        text += (" Runs of a deterministic method from one common start are one run "
                 "repeated: their shares and intervals count one run, not the seeds.")
    return text


def _restarts(records: list[dict]) -> str:
    """How often each method was restarted (median and largest count per run, per N)."""
    if not any("restarted" in r for r in records):
        return ("Restarts: none recorded (a store made before the harness restarted methods "
                "that stop early).")
    by = defaultdict(list)
    for r in records:
        by[(label(r), r["N"])].append(r.get("restarted", 0))
    rows = [[o, N, f"{np.median(v):g}", max(v), sum(x > 0 for x in v)]
            for (o, N), v in sorted(by.items()) if max(v) > 0]
    head = ("Restarts: a method that stops before the budget is spent starts again from its "
            "seed's next start, in the same budget (COCO's practice), the same for every "
            "method.")
    if not rows:
        return head + " No run was restarted."
    return head + "\n\n" + markdown(["optimizer", "N", "median restarts", "most",
                                     "runs restarted"], rows)


def _settings(records: list[dict]) -> str:
    """Each method's options with its defaults, as its runs recorded them."""
    by = defaultdict(set)
    for r in records:
        if r.get("settings") is not None:
            by[label(r)].add(", ".join(f"{k}={v}" for k, v in sorted(r["settings"].items())))
    if not by:
        return ("Settings: not recorded (a store made before each run held its method's "
                "options with their defaults).")
    rows = [[o, "; ".join(sorted(v)) or "(none)"] for o, v in sorted(by.items())]
    return ("Settings: each method's options with its defaults, as its runs recorded them "
            "(the stopping tests are its authors', `docs/benchmarking.md`).\n\n"
            + markdown(["optimizer", "settings"], rows))


def _bases(records: list[dict]) -> str:
    """Where each cell's targets are measured from."""
    rows = []
    for key, (value, origin) in sorted(bases(records).items(), key=lambda kv: str(kv[0])):
        ref = reference(key[0], key[2]) if origin == "reference" else None
        rows.append([name(key), f"{value:+.4f}",
                     f"reference: {ref.optimizer}, {ref.evaluations} evaluations, {ref.date}"
                     if ref else "this store's best final score (no current reference)"])
    return ("Targets are distances above a base per (problem, N): the committed reference "
            "(problems/references.json, `python -m arso_bench references`), so that a "
            "target does not move when a method is added to a store; targets a start "
            "already meets are not set.\n\n"
            + markdown(["problem, N", "base [decades]", "from"], rows))


def _beaten(records: list[dict]) -> str:
    runs = beaten(records)
    if not runs:
        return ""
    rows = [[name(instance(r)), label(r), r["seed"], f"{r['score']:+.6f}"] for r in runs]
    return ("**Runs below their reference**: the reference of these cells is not the best "
            "known; refresh the table (`python -m arso_bench references`).\n\n"
            + markdown(["problem, N", "optimizer", "seed", "score"], rows))
