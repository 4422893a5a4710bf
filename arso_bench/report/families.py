"""Families side by side: per optimizer and N, each family's median score and cost to targets.

A row is one (optimizer, N); for each family of the store, the median final score and the
median evaluations to come within 0.1 decades of the best known for that problem and N over
every family (so the families race to one target). Shown only when a store holds more than
one family.
"""
from __future__ import annotations

from collections import defaultdict

from .runtimes import label
from .tables import decades, evals, markdown

TARGET = 0.1  # decades from the best known; one of stats.DISTANCES


def family_of(record: dict) -> str:
    return record.get("family", "free")


def families_table(records: list[dict], rows: list[dict]) -> str:
    """Markdown table of one problem's ``rows`` (stats.summary) by family; "" if one family.

    ``records`` are the problem's runs (for the family of each row's label).
    """
    families = sorted({family_of(r) for r in records}, key=lambda f: (f != "free", f))
    if len(families) < 2:
        return ""
    family = {label(r): family_of(r) for r in records}
    base = {label(r): label(r).replace(f"@{family_of(r)}", "", 1) for r in records}
    cells: dict = defaultdict(dict)
    for row in rows:
        cells[(base[row["optimizer"]], row["N"])][family[row["optimizer"]]] = row
    header = ["optimizer", "N"] + [f"{f} {what}" for f in families
                                   for what in ("median score", f"evals to {TARGET:g}")]
    body = []
    for (name, N), by_family in sorted(cells.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        line = [name, N]
        for f in families:
            r = by_family.get(f)
            line += ["", ""] if r is None else [decades(r["score_median"]),
                                                evals(r[f"evals_to_{TARGET:g}"])]
        body.append(line)
    return markdown(header, body)
