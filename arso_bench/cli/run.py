"""``run``: a sweep of optimizers x problems x N x seeds into a store, then its report.

The default sweep (every optimizer on aircraft6, N = 1 to 4, SEEDS instances, DEFAULT_BUDGET
evaluations, all cores) follows the protocol of record: each seed its own start, the same for
every optimizer (:mod:`arso_bench.harness.instances`), and every method restarted from its
seed's next start whenever it stops before the budget is spent (``--start paper`` gives the
paper's common start, ``--no-restarts`` runs each method once). ``--suite NAME`` runs a
registered suite instead: its instances, N, budget rule and seeds.
"""
from __future__ import annotations

import os
import shlex
import sys

from ..harness.executors import ExecutorError, executor
from ..harness.plan import ENTROPY, plan, plan_suite
from ..harness.store import Store, StoreError
from ..harness.sweep import sweep
from ..registry import get_optimizer, get_problem, get_suite, list_optimizers, list_problems
from ..plugins import PluginError
from . import parse
from .family_arg import family_for, family_name
from .report import headline, warnings_as_lines

NAME = "run"
HELP = "run a sweep (optimizers x problems x N x seeds) into a store and write its report"
EXAMPLE = ("python -m arso_bench run --optimizers arso,nelder-mead --problems oscillator "
           "--params 1-2 --seeds 3 --budget 2000 --out runs/try")

# Evaluations per run. Measured on 2 cores: see results/README.md for the sweep it sizes.
DEFAULT_BUDGET = 10000
# Instances per cell: COCO's default suite uses 15 (Hansen et al., "COCO: a platform for
# comparing continuous optimizers in a black-box setting", Optim. Methods Softw. 36, 2021).
SEEDS = 15


def add_arguments(parser):
    parser.add_argument("--optimizers", default="all", type=parse.names("optimizer", "all"),
                        help="'all' or comma-separated names (default: %(default)s)")
    parser.add_argument("--problems", default="aircraft6", type=parse.names("problem", "all"),
                        help="'all' or comma-separated names, NAME:INPUT allowed "
                             "(default: %(default)s)")
    parser.add_argument("--params", default="1-4", type=parse.params,
                        help="values of N (default: %(default)s)")
    parser.add_argument("--seeds", default=str(SEEDS), type=parse.integer(1, parse.MAX_SEEDS),
                        help="seeds (instances) per cell (default: %(default)s)")
    parser.add_argument("--budget", default=str(DEFAULT_BUDGET),
                        type=parse.integer(1, parse.MAX_BUDGET),
                        help="evaluations per run (default: %(default)s)")
    parser.add_argument("--out", default=os.path.join("runs", "latest"),
                        type=parse.directory_to_write,
                        help="store directory (default: %(default)s)")
    parser.add_argument("--jobs", default=str(min(os.cpu_count() or 1, parse.MAX_JOBS)),
                        type=parse.integer(1, parse.MAX_JOBS),
                        help="worker processes (default: all cores, %(default)s)")
    parser.add_argument("--executor", default="local", choices=("local", "dask"),
                        help="where the runs go (default: %(default)s)")
    parser.add_argument("--scheduler", type=parse.address,
                        help="Dask scheduler address, e.g. tcp://host:8786 "
                             "(default: a LocalCluster on loopback)")
    parser.add_argument("--option", action="append", metavar="OPTIMIZER:KEY=VALUE",
                        type=parse.optimizer_key_value,
                        help="an option of one optimizer; repeatable")
    parser.add_argument("--entropy", default=str(ENTROPY),
                        type=parse.integer(0, parse.MAX_ENTROPY),
                        help="root of the sweep's seed tree (default: %(default)s)")
    parser.add_argument("--cost-model", default="counted", choices=("counted", "measured"),
                        help="charge of a gradient and a Hessian call: the fixed 2 and 2 + N "
                             "values, or their times on this machine in values "
                             "(default: %(default)s)")
    parser.add_argument("--start", default="instances", choices=("instances", "paper"),
                        help="each seed its own stable start near the common one (the same "
                             "for every optimizer), or the paper's common start (1, 0, ..., 0) "
                             "for every run (default: %(default)s)")
    parser.add_argument("--no-restarts", action="store_true",
                        help="run each method once, instead of restarting it from its seed's "
                             "next start whenever it stops before the budget is spent")
    parser.add_argument("--resume", action="store_true",
                        help="continue the sweep in --out, skipping the runs it holds")
    parser.add_argument("--retry-errors", action="store_true",
                        help="with --resume, run again the runs whose stored record is an error")
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    parser.add_argument("--family", type=family_names,
                        help="comma-separated search spaces: free, consistent, order:P "
                             "(P < every N); each one a column of the report (default: free; "
                             "with --suite the suite's own)")
    parser.add_argument("--suite", type=parse.name("suite"), metavar="NAME",
                        help="run a registered suite (see `list`): its instances, N, budget "
                             "rule and seeds; --problems, --params and --budget then stay unset, "
                             f"a --seeds other than {SEEDS} replaces the suite's seeds")


@parse.of_kind("names", of="family", every=None, empty=False)
def family_names(text: str) -> list[str]:
    """argparse type of ``--family`` here: a comma-separated list of family names."""
    return list(dict.fromkeys(family_name(s.strip()) for s in text.split(",")))


def _optimizers(names) -> list[str]:
    if names != "all":
        for name in names:
            get_optimizer(name)  # an unknown or broken name is bad input, now
        return names
    names = []
    for name in list_optimizers():
        try:
            get_optimizer(name)
            names.append(name)
        except PluginError as exc:
            print(f"arso-bench: warning: skipping {exc}", file=sys.stderr)
    if not names:
        raise parse.UsageError("no optimizer plugin is installed and loadable")
    return names


def _options(triples: list[tuple] | None, names: list[str]) -> dict[str, dict]:
    """``[("arso", "R", "200"), ...]`` -> {name: options coerced by the optimizer}."""
    given: dict[str, dict[str, str]] = {}
    for name, key, value in triples or []:
        if name not in names:
            raise parse.UsageError(f"--option {name}:{key}={value}: {name!r} is not an "
                                   f"optimizer of the sweep ({', '.join(names)})")
        given.setdefault(name, {})[key] = value
    out = {}
    for name in names:
        options = given.get(name, {})
        optimizer = get_optimizer(name, **options)
        # universal options (screen_unstable) are attributes, not entries of .options
        out[name] = {k: optimizer.options[k] if k in optimizer.options else getattr(optimizer, k)
                     for k in options}
    return out


def command(args, optimizers, problems, N) -> str:
    """The sweep as a canonical command line (every setting, defaults included)."""
    argv = ["python", "-m", "arso_bench", "run", "--optimizers", ",".join(optimizers)]
    if args.suite is not None:
        argv += ["--suite", args.suite] + ["--seeds", str(args.seeds)] * (args.seeds != SEEDS)
    else:
        argv += ["--problems", ",".join(problems), "--params", ",".join(map(str, N)),
                 "--seeds", str(args.seeds), "--budget", str(args.budget)]
    argv += ["--entropy", str(args.entropy), "--executor", args.executor,
             "--jobs", str(args.jobs), "--out", args.out]
    for name, key, value in args.option or []:
        argv += ["--option", f"{name}:{key}={value}"]
    if args.family is not None:
        argv += ["--family", ",".join(args.family)]
    argv += ["--cost-model", args.cost_model, "--start", args.start]
    argv += ["--no-restarts"] if args.no_restarts else []
    return shlex.join(argv)


# What a suite decides; given beside --suite, they would be silently overridden.
SUITE_DECIDES = {"problems": ["aircraft6"], "params": [1, 2, 3, 4], "budget": DEFAULT_BUDGET}


def run(args) -> int:
    if args.suite is not None:
        return _run_suite(args)
    optimizers = _optimizers(args.optimizers)
    problems = list_problems() if args.problems == "all" else args.problems
    for name in problems:
        get_problem(name)
    N, seeds, budget, jobs, entropy = args.params, args.seeds, args.budget, args.jobs, args.entropy
    if args.retry_errors and not args.resume:
        raise parse.UsageError("--retry-errors goes with --resume")
    if args.scheduler and args.executor != "dask":
        raise parse.UsageError("--scheduler goes with --executor dask")
    options = _options(args.option, optimizers)
    families = args.family or ["free"]
    for family in families:
        for n in N:
            family_for(family, n)
    specs = list(plan(problems, [(name, options[name]) for name in optimizers], N, seeds,
                      budget, entropy=entropy, families=families,
                      cost_model=args.cost_model, instances=args.start == "instances",
                      restarts=not args.no_restarts))
    with warnings_as_lines():
        return _sweep(args, specs, optimizers, problems, N, jobs)


def _run_suite(args) -> int:
    for key, default in SUITE_DECIDES.items():
        if getattr(args, key) != default:
            raise parse.UsageError(f"--{key} goes with --problems sweeps; suite "
                                   f"{args.suite!r} sets its own (drop --{key} or --suite)")
    suite = get_suite(args.suite)
    optimizers = _optimizers(args.optimizers)
    for name in suite.instances:
        get_problem(name)
    if args.scheduler and args.executor != "dask":
        raise parse.UsageError("--scheduler goes with --executor dask")
    options = _options(args.option, optimizers)
    for family in args.family or []:
        for _, Ns in suite.cells:
            for n in Ns:
                family_for(family, n)
    specs = list(plan_suite(suite, [(name, options[name]) for name in optimizers],
                            entropy=args.entropy,
                            n_seeds=None if args.seeds == SEEDS else args.seeds,
                            families=args.family, cost_model=args.cost_model,
                            instances=args.start == "instances", restarts=not args.no_restarts))
    with warnings_as_lines():
        return _sweep(args, specs, optimizers, list(suite.instances), list(suite.params),
                      args.jobs)


def _sweep(args, specs, optimizers, problems, N, jobs) -> int:
    from ..report.build import build  # matplotlib: only for the commands that draw

    try:
        store = Store(args.out, writable=True)
    except StoreError as exc:
        raise parse.UsageError(str(exc)) from None
    with store:
        if store.records and not args.resume:
            raise parse.UsageError(f"{args.out} already holds {len(store.records)} runs; pass "
                                   "--resume to continue that sweep, or another --out")
        session = {"command": command(args, optimizers, problems, N),
                   "executor": args.executor, "jobs": jobs, "scheduler": args.scheduler}
        try:
            log = sweep(specs, store, executor(args.executor, jobs, args.scheduler, problems),
                        session=session, quiet=args.quiet, retry_errors=args.retry_errors)
        except ExecutorError as exc:
            raise parse.UsageError(str(exc)) from None
        except KeyboardInterrupt:
            print(f"arso-bench: {len(store.records)} runs are stored in {args.out}; "
                  "continue with the same command and --resume", file=sys.stderr)
            raise
    if not args.quiet:  # before the report, whose figures take seconds each
        print(f"{log['runs_done']} runs done ({log['errors']} errors), "
              f"{log['runs_done_before']} were stored already; {log['elapsed_seconds']:.0f} s; "
              f"report: {os.path.join(args.out, 'report.md')}", flush=True)
    report = build(args.out)
    if not args.quiet:
        print(headline(report["rows"]))
        for cell, a in log.get("screen_audit", {}).items():
            print(f"stability screen (a heuristic), {cell}: of {a['screened']} candidates it "
                  f"rejected in {a['runs']} runs, {a['screened_run']} would have run to the "
                  f"end and {a['screened_better']} would have improved their run's best")
    return 0
