"""``report``: every table and figure of a store, rebuilt from its files."""
from __future__ import annotations

import os
import sys
import warnings
from contextlib import contextmanager

from ..harness.store import StoreError
from . import parse
from .table import render

NAME = "report"
HELP = "rebuild summary.csv, report.md and the figures of a store from its files"
EXAMPLE = ("python -m arso_bench report runs/latest; "
           "python -m arso_bench report --compare runs/v1 runs/v2 --out runs/v1-v2")


def add_arguments(parser):
    parser.add_argument("directory", nargs="?", type=parse.store,
                        help="the store, as written by `run --out`")
    parser.add_argument("--compare", nargs="+", metavar="DIR", type=parse.store,
                        help="one report of the statistics of record over several stores "
                             "(two or more), written to --out")
    parser.add_argument("--out", default="runs/compare", type=parse.directory_to_write,
                        help="where --compare writes report.md and figures/ "
                             "(default: %(default)s)")
    parser.add_argument("--jobs", default=str(min(os.cpu_count() or 1, parse.MAX_JOBS)),
                        type=parse.integer(1, parse.MAX_JOBS),
                        help="processes drawing the figures, each figure in one (default: "
                             "all cores, %(default)s); the files are the same for any number")
    parser.add_argument("--mixed", action="store_true",
                        help="with --compare: accept stores whose problems, N or budgets "
                             "differ")


@contextmanager
def warnings_as_lines():
    """Warnings (a repaired store, missing facts) as one line each on stderr."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield
        finally:
            for w in caught:
                print(f"arso-bench: warning: {parse.one_line(w.message)}", file=sys.stderr)


def headline(rows: list[dict]) -> str:
    """The best median final score per (problem, N), and who had it."""
    best: dict = {}
    for r in rows:
        key = (r["problem"], r["N"])
        if key not in best or r["score_median"] < best[key]["score_median"]:
            best[key] = r
    return render(["problem", "N", "best known", "best median", "optimizer", "within 0.1"],
                  [[p, N, f"{r['best_known']:+.3f}", f"{r['score_median']:+.3f}",
                    r["optimizer"], f"{r['share_within_0.1']:.0%}"]
                   for (p, N), r in sorted(best.items())])


def run(args) -> int:
    if (args.directory is None) == (args.compare is None):
        raise parse.UsageError("report: give a store, or --compare DIR1 DIR2 ..., not both")
    if args.compare is not None:
        return run_compare(args)
    from ..report.build import build  # matplotlib: only for the commands that draw

    try:
        with warnings_as_lines():
            report = build(args.directory, jobs=args.jobs)
    except StoreError as exc:
        raise parse.UsageError(str(exc)) from None
    print(f"{len(report['paths'])} files written; report: "
          f"{os.path.join(args.directory, 'report.md')}")
    print(headline(report["rows"]))
    return 0


def run_compare(args) -> int:
    if len(args.compare) < 2:
        raise parse.UsageError("report: --compare needs two or more stores")
    from ..report.compare import compare

    try:
        with warnings_as_lines():
            report = compare(args.compare, args.out, mixed=args.mixed, jobs=args.jobs)
    except StoreError as exc:
        raise parse.UsageError(str(exc)) from None
    print(f"{len(report['paths'])} files written; report: "
          f"{os.path.join(args.out, 'report.md')}")
    return 0
