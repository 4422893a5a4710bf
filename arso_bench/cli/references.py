"""``references``: refresh the reference table that the reports' targets are offsets from.

Per (problem, N, family) it runs long runs of several methods under the protocol of record
(instances and restarts, :mod:`arso_bench.harness.instances`), keeps the best final point of
any of them, and writes it to the table with the command and the date
(:mod:`arso_bench.references`). The entries of other cells in the table are kept, and so is
a cell's entry that is better than this command's best and was made on the same problem:
several invocations (other methods, budgets, seeds) so accumulate the best point known.
"""
from __future__ import annotations

import os
import shlex
import sys
import tempfile
from datetime import datetime, timezone

import numpy as np

from ..engine.simulation import performance_index
from ..family import get_family
from ..harness.executors import executor
from ..harness.plan import plan
from ..harness.store import Store
from ..harness.sweep import sweep
from ..references import TABLE, Reference, StaleReference, check, key_of, load, write
from ..registry import get_optimizer, get_problem
from ..scoring import J_scale
from . import parse
from .family_arg import family_name

NAME = "references"
HELP = "refresh the reference table: the best point of long runs of several methods per cell"
EXAMPLE = "python -m arso_bench references --problems aircraft6 --params 1-4 --out refs.json"

# Ours: a gradient method restarted from many starts, a simplex and an evolution strategy,
# 10^5 evaluations each, 3 seeds: three kinds of search, so that one method's blind spot
# does not become the reference.
METHODS = "nlopt-slsqp,nelder-mead,cma-es"
BUDGET = 100000
SEEDS = 3


def add_arguments(parser):
    parser.add_argument("--problems", default="aircraft6", type=parse.names("problem", None),
                        help="comma-separated names, NAME:INPUT allowed (default: %(default)s)")
    parser.add_argument("--params", default="1-4", type=parse.params,
                        help="values of N (default: %(default)s)")
    parser.add_argument("--family", default="free", type=family_name,
                        help="search space (default: %(default)s)")
    parser.add_argument("--optimizers", default=METHODS, type=parse.names("optimizer", None),
                        help="the methods whose best final point is the reference "
                             "(default: %(default)s)")
    parser.add_argument("--seeds", default=str(SEEDS), type=parse.integer(1, parse.MAX_SEEDS),
                        help="runs per method and cell (default: %(default)s)")
    parser.add_argument("--budget", default=str(BUDGET), type=parse.integer(1, parse.MAX_BUDGET),
                        help="evaluations per run (default: %(default)s)")
    parser.add_argument("--jobs", default=str(min(os.cpu_count() or 1, parse.MAX_JOBS)),
                        type=parse.integer(1, parse.MAX_JOBS),
                        help="worker processes (default: all cores, %(default)s)")
    parser.add_argument("--store", type=parse.directory_to_write,
                        help="keep the runs in this store (default: a temporary one)")
    parser.add_argument("--out", default=str(TABLE),
                        type=parse.file_to_write("table file", (".json",)),
                        help="the table to update (default: the package's own, %(default)s)")


def run(args) -> int:
    for name in args.optimizers:
        get_optimizer(name)
    problems = {name: get_problem(name) for name in args.problems}
    for n in args.params:
        get_family(args.family, n)
    specs = list(plan(args.problems, [(name, {}) for name in args.optimizers], args.params,
                      args.seeds, args.budget, families=[args.family]))
    command = shlex.join(["python", "-m", "arso_bench", "references", "--problems",
                          ",".join(args.problems), "--params", ",".join(map(str, args.params)),
                          "--family", args.family, "--optimizers", ",".join(args.optimizers),
                          "--seeds", str(args.seeds), "--budget", str(args.budget)])
    with tempfile.TemporaryDirectory() as scratch:
        store = Store(args.store or scratch, writable=True)
        with store:
            sweep(specs, store, executor("local", args.jobs, None, args.problems),
                  session={"command": command, "executor": "local", "jobs": args.jobs},
                  quiet=True)
        records = store.records
    table = dict(load(args.out))
    date = datetime.now(timezone.utc).date().isoformat()
    for problem in args.problems:
        for N in args.params:
            runs = [r for r in records if r["problem"] == problem and r["N"] == N
                    and r.get("score") is not None]
            if not runs:
                print(f"arso-bench: warning: no run of {problem} at N = {N} ran to the end; "
                      "no reference", file=sys.stderr)
                continue
            best = min(runs, key=lambda r: r["score"])
            ref = Reference(problem, N, args.family, best["score"], tuple(best["lambdas"]),
                            tuple(best["J"]), tuple(map(float, J_scale(problems[problem]))),
                            best["optimizer"], best["run_id"], best["evaluations"], command,
                            date)
            key = key_of(problem, N, args.family)
            kept = table.get(key)
            if kept is not None:
                try:
                    check(kept, ref.J_scale,
                          performance_index(problems[problem], np.array(kept.lambdas)))
                except StaleReference as stale:
                    print(f"arso-bench: warning: {stale}; replaced", file=sys.stderr)
                    kept = None
            if kept is not None and kept.score <= ref.score:
                print(f"{key}: {ref.score:+.6f} by {ref.optimizer}; kept {kept.score:+.6f} "
                      f"by {kept.optimizer} ({kept.date})")
                continue
            table[key] = ref
            print(f"{key}: {ref.score:+.6f} by {ref.optimizer}")
    write(table, args.out)
    print(f"written: {args.out}")
    return 0
