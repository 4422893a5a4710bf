"""A store's runs as IOHprofiler data, the JSON and ``.dat`` files IOHanalyzer and iohinspector read.

``write_ioh(records, traces, out)`` writes, for each algorithm (:mod:`.best_so_far`), a folder
``out/ALGORITHM/`` laid out as the ``ioh`` package's ``Analyzer`` logger lays one out: per
function F named NAME a file ``IOHprofiler_fF_NAME.json`` (the suite, the function, the
algorithm, the columns, and per dimension its data file and runs: instance, evaluations, best
point) and ``data_fF_NAME/IOHprofiler_fF_DIMN.dat``, one block per run, each opened by the
header line ``evaluations raw_y``. A run's block begins at evaluation 1, which is how the
readers tell one run from the next.

Choices (ours), beside those of :mod:`.best_so_far`:

- raw_y = f = 10**score, minimised (``"maximization": false``), the best so far at each
  stored trace point and at the run's last evaluation (the Analyzer logs the value of each
  improvement, and of the last evaluation; the store keeps the best so far only); +inf, before
  any finite value, is written ``inf``;
- the best point of a run is its record's: evaluations to it from its trace, its f and its
  lambdas as x;
- ``"suite": "arso-bench"``; ``"version"`` is that of the ``ioh`` release whose Analyzer
  output this layout follows (:data:`VERSION`).

References
----------
de Nobel, Ye, Vermetten, Wang, Doerr, Baeck, "IOHexperimenter: benchmarking platform for
iterative optimization heuristics", Evol. Comput. 32 (2024); the ``ioh`` package's
``ioh.logger.Analyzer``, and iohinspector's ``data.py`` (how it reads the files).
"""
from __future__ import annotations

import json
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from .best_so_far import Run, function_name, functions, kept, runs, safe

SUITE = "arso-bench"
VERSION = "0.4.2"
ATTRIBUTES = ["evaluations", "raw_y"]


def block(run: Run) -> str:
    """One run's lines of a ``.dat`` file."""
    rows = (f"{int(e)} {repr(float(f)) if math.isfinite(f) else 'inf'}"
            for e, f in zip(run.evaluations, run.f))
    return " ".join(ATTRIBUTES) + "\n" + "\n".join(rows) + "\n"


def best(run: Run) -> dict:
    """The run's best point: the first evaluation at which its final best so far held."""
    at = int(run.evaluations[np.argmax(run.f <= run.f[-1])])
    y = float(run.f[-1])
    return {"evals": at, "y": y if math.isfinite(y) else None,
            "x": [float(v) for v in run.record.get("lambdas") or []]}


def write_ioh(records: list[dict], traces: dict, out) -> dict:
    """Write the runs of a store as IOHprofiler data into ``out`` (created if needed).

    Parameters
    ----------
    records : list of dict
        The store's run records.
    traces : dict
        Run id -> stored trace.
    out : path

    Returns
    -------
    dict
        ``algorithms`` (folder names), ``functions`` (number -> name), ``runs`` written.
    """
    out = Path(out)
    names = {f: function_name(k) for k, f in functions(kept(records)).items()}
    by: dict = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    every = runs(records, traces)
    for run in every:
        by[run.algorithm][run.function][run.N].append(run)
    for algorithm, fs in by.items():
        folder = out / safe(algorithm)
        for fid, dims in sorted(fs.items()):
            name = safe(names[fid])
            scenarios = []
            for N, rs in sorted(dims.items()):
                rs.sort(key=lambda r: r.instance)
                path = f"data_f{fid}_{name}/IOHprofiler_f{fid}_DIM{N}.dat"
                (folder / path).parent.mkdir(parents=True, exist_ok=True)
                (folder / path).write_text("".join(block(r) for r in rs))
                scenarios.append({"dimension": N, "path": path, "runs": [
                    {"instance": r.instance, "evals": int(r.evaluations[-1]), "best": best(r)}
                    for r in rs]})
            meta = {"version": VERSION, "suite": SUITE, "function_id": fid,
                    "function_name": names[fid], "maximization": False,
                    "algorithm": {"name": algorithm, "info": "arso-bench store; raw_y = "
                                  "10**score, the geometric-mean error ratio"},
                    "attributes": ATTRIBUTES, "scenarios": scenarios}
            (folder / f"IOHprofiler_f{fid}_{name}.json").write_text(
                json.dumps(meta, indent=1, allow_nan=False) + "\n")
    return {"algorithms": sorted(safe(a) for a in by), "functions": names,
            "runs": len(every)}
