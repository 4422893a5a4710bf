"""``compare``: one report of the statistics of record over several stores.

Each store's optimizers are labelled with the store's name (``v1/arso``, ``v2/arso``), so two
versions of an optimizer are two methods; the targets' best known scores are taken over all
the stores. Stores whose cells (problem, instance, N, budget) differ are refused unless
``mixed``: a method absent from a cell would be compared on what it was never run on.
"""
from __future__ import annotations

import os
from pathlib import Path

from ..harness.store import Store, StoreError
from . import easel, statistics
from .build import suite_title
from .cells import cell, name
from .runtimes import as_arrays


def names(directories) -> list[str]:
    """Each store's directory name, or its path as given where two names are the same."""
    short = [Path(d).resolve().name for d in directories]
    return [s if short.count(s) == 1 else str(d) for s, d in zip(short, directories)]


def combine(directories, mixed: bool = False) -> tuple[list[dict], dict]:
    """The records and traces (as arrays) of every store, relabelled by store.

    Raises StoreError if a directory is given twice, or if the stores' cells differ and
    ``mixed`` is false.
    """
    if len({Path(d).resolve() for d in directories}) < len(directories):
        raise StoreError("--compare names the same store twice")
    stores = [Store(d) for d in directories]
    for store in stores:  # refused as `report` refuses them, before their cells are compared
        store.read_json("problems.json"), store.read_json("sweep.json")
    labels = names(directories)
    if not mixed:
        first = {cell(r) for r in stores[0].records}
        for store, tag in zip(stores[1:], labels[1:]):
            other = {cell(r) for r in store.records}
            if other != first:
                only = sorted(first ^ other, key=str)[0]
                where = labels[0] if only in first else tag
                raise StoreError(f"the stores {labels[0]} and {tag} differ in their problems, "
                                 f"N or budgets ({name(only)} is only in {where}); pass --mixed "
                                 "to compare them anyway")
    records, traces = [], {}
    for k, (store, tag) in enumerate(zip(stores, labels)):
        for r in store.records:
            run_id = f"{k}:{r['run_id']}"
            records.append({**r, "optimizer": f"{tag}/{r['optimizer']}", "run_id": run_id})
            if r["run_id"] in store.traces:
                traces[run_id] = as_arrays(store.traces[r["run_id"]])
    return records, traces


def compare(directories, out, mixed: bool = False, draw: bool = True,
            jobs: int | None = None) -> dict:
    """Write ``out/report.md`` and ``out/figures/record-*.png`` (if ``draw``, by ``jobs``
    processes, :func:`arso_bench.report.easel.draw`) over the stores.

    Returns ``markdown`` and ``paths`` as :func:`arso_bench.report.build.build` does.
    """
    out = Path(out)
    if out.resolve() in {Path(d).resolve() for d in directories}:
        raise StoreError(f"--out {out} is one of the stores compared; name a new directory")
    records, traces = combine(directories, mixed)
    try:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StoreError(f"cannot create {out}: {exc.strerror}") from None
    record = statistics.section(records, traces, out,
                                suite_title(sorted({r["problem"] for r in records})), draw)
    easel.draw(record["pending"], jobs)
    head = [f"# arso-bench comparison: {', '.join(names(directories))}", ""]
    for k, (tag, d) in enumerate(zip(names(directories), directories)):
        n = sum(r["run_id"].startswith(f"{k}:") for r in records)
        head.append(f"- `{tag}`: {n} runs, from `{d}`")
    text = "\n\n".join(["\n".join(head), record["top"], record["body"]]) + "\n"
    path = out / "report.md"
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    except OSError as exc:
        raise StoreError(f"cannot write {path}: {exc.strerror}") from None
    return {"markdown": text, "paths": [path] + record["paths"]}
