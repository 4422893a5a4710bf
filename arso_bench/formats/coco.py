"""A store's runs as COCO data, the ``.info``, ``.dat`` and ``.tdat`` files that cocopp reads.

``write_coco(records, traces, out)`` writes, for each algorithm (:mod:`.best_so_far`), a folder
``out/ALGORITHM/`` as COCO's bbob logger lays one out: per function F an index file
``bbobexp_fF.info`` with one entry of three lines per dimension (header, comment, data file
and runs), and ``data_fF/bbobexp_fF_DIMN.dat`` and ``.tdat``, one block per run, each opened
by a ``%`` header line naming f_opt. A row is ``evaluations  0  f - f_opt  f  f``: the
evaluation count, no constraint evaluations, the best so far less f_opt, the best so far
(COCO's "measured fitness"; the store keeps only the best so far) and the best so far again.
The lambdas are left out of the rows, as COCO's logger leaves out x beyond 21 variables.

Choices (ours), beside those of :mod:`.best_so_far`:

- the objective is minimised; the score is log10 of the geometric-mean RMS error ratio, in
  decades, possibly negative, so f = 10**score, and f_opt = 10**reference with the reference
  score of (problem, instance, N) from ``reference``, by default the report's target base
  (:func:`arso_bench.report.cells.best_scores`: the committed reference where there is one,
  else the store's best final score), so that cocopp's targets are the report's;
- both ``.dat`` and ``.tdat`` hold every stored trace point and the last evaluation (COCO's
  logger writes the ``.dat`` at targets and the ``.tdat`` at evaluation counts; cocopp
  aligns either way, and a superset of the points gives the same runtimes to its targets);
- a best so far that is +inf is written as 3e21, the value COCO's logger writes for an
  infinite f (``fvalue_logged_for_infinite``);
- ``suite = 'bbob'``, the single-objective suite cocopp knows (it refuses others), with
  cocopp's default precision 1e-8 and ``data_format = 'bbob-new2'``; COCO's function numbers
  thus do not mean BBOB's functions: ``out/functions.txt`` names them.

References
----------
Hansen, Auger, Ros, Mersmann, Tusar, Brockhoff, "COCO: a platform for comparing continuous
optimizers in a black-box setting", Optim. Methods Softw. 36 (2021).
numbbo/coco, ``code-experiments/src/logger_bbob.c`` (the files and their columns) and
``code-postprocessing/cocopp/pproc.py``, ``readalign.py`` (how cocopp reads them).
"""
from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from ..report.cells import best_scores
from .best_so_far import Run, function_name, functions, kept, runs, safe

SUITE = "bbob"
PRECISION = 1e-8
DATA_FORMAT = "bbob-new2"
# COCO's logger writes this for an infinite f (logger_bbob.c, fvalue_logged_for_infinite).
LOGGED_FOR_INFINITE = 3e21
HEADER = ("% f evaluations | g evaluations | best noise-free fitness - Fopt ({fopt:13.12e})"
          " + sum g_i+ | measured fitness | best measured fitness or single-digit g-values\n")


def _number(v: float) -> str:
    return repr(float(v)) if math.isfinite(v) else repr(LOGGED_FOR_INFINITE)


def block(run: Run, fopt: float) -> str:
    """One run's lines of a ``.dat`` or ``.tdat`` file."""
    lines = [HEADER.format(fopt=fopt)]
    for e, f in zip(run.evaluations, run.f):
        df = f - fopt if math.isfinite(f) else math.inf
        lines.append(f"{int(e)} 0 {_number(df)} {_number(f)} {_number(f)}\n")
    return "".join(lines)


def write_coco(records: list[dict], traces: dict, out, reference=None) -> dict:
    """Write the runs of a store as COCO data into ``out`` (created if needed).

    Parameters
    ----------
    records : list of dict
        The store's run records.
    traces : dict
        Run id -> stored trace.
    out : path
    reference : mapping, optional
        (problem, instance, N) -> reference score in decades; f_opt = 10**reference. Default:
        the report's target bases, :func:`arso_bench.report.cells.best_scores`. A
        (problem, instance, N) without a finite reference is left out.

    Returns
    -------
    dict
        ``algorithms`` (folder names), ``functions`` (number -> name), ``runs`` written,
        ``left_out`` (the (problem, instance, N) without a finite reference).
    """
    reference = best_scores(records) if reference is None else reference
    out = Path(out)
    by: dict = defaultdict(lambda: defaultdict(list))
    left_out = set()
    for run in runs(records, traces):
        ref = reference.get(run.key, math.inf)
        if not math.isfinite(ref):
            left_out.add(run.key)
            continue
        by[run.algorithm][(run.function, run.N)].append(run)
    names = {f: function_name(k) for k, f in functions(kept(records)).items()}
    written = 0
    for algorithm, cells in by.items():
        folder = out / safe(algorithm)
        entries: dict = defaultdict(list)
        for (fid, N), rs in sorted(cells.items()):
            rs.sort(key=lambda r: r.instance)
            fopt = float(10.0 ** reference[rs[0].key])
            data = f"data_f{fid}/bbobexp_f{fid}_DIM{N}"
            (folder / f"data_f{fid}").mkdir(parents=True, exist_ok=True)
            text = "".join(block(r, fopt) for r in rs)
            for suffix in (".dat", ".tdat"):
                (folder / (data + suffix)).write_text(text)
            finals = ", ".join(f"{r.instance}:{int(r.evaluations[-1])}|{final(r, fopt):.1e}"
                               for r in rs)
            entries[fid].append(
                f"suite = '{SUITE}', funcId = {fid}, DIM = {N}, Precision = {PRECISION:.3e}, "
                f"algId = '{safe(algorithm)}', logger = 'bbob', data_format = '{DATA_FORMAT}'\n"
                f"% arso-bench: {names[fid]}, N = {N}; f = 10**score, "
                f"f_opt = {fopt!r} = 10**{reference[rs[0].key]!r}\n"
                f"{data}.dat, {finals}\n")
            written += len(rs)
        for fid, lines in entries.items():
            (folder / f"bbobexp_f{fid}.info").write_text("".join(lines))
    out.mkdir(parents=True, exist_ok=True)
    (out / "functions.txt").write_text("".join(f"f{fid} {name}\n"
                                               for fid, name in sorted(names.items())))
    return {"algorithms": sorted(safe(a) for a in by), "functions": names, "runs": written,
            "left_out": sorted(left_out, key=str)}


def final(run: Run, fopt: float) -> float:
    """f - f_opt at the run's end, 3e21 if not finite (the ``.info`` file's last column)."""
    f = run.f[-1]
    return float(f - fopt) if np.isfinite(f) else LOGGED_FOR_INFINITE
