"""``bench``: time per J evaluation on every path, against the naive loop, in one process."""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np

from ..engine.memo import write_atomically
from ..engine.naive import naive_J
from ..engine.simulation import grid, performance_index
from ..engine.validate import validate
from ..harness.costs import timed_us
from ..harness.executors import environment
from ..harness.machine import machine
from ..harness.overhead import PEERS, overhead
from ..plugins import PluginError
from ..registry import get_problem, list_optimizers
from ..api import optimize
from ..operators import adams_bashforth
from . import parse
from .bench_layout import goals, layout_figures, layout_lines, met
from .family_arg import add_family_argument, family_for
from .parse import name, one_param
from .table import render

NAME = "bench"
HELP = "measure time per evaluation of J on each path, with the naive numpy loop as baseline"
EXAMPLE = "python -m arso_bench bench --problem aircraft6 --json"

BATCH = 1024
PAPER_TRIALS = 30_000
# Evaluations per run of a peer: enough for TPE's cost per trial, which grows with the
# trials before it, to show (ours).
PEER_EVALUATIONS = 2000


def add_arguments(parser):
    parser.add_argument("--problem", default="aircraft6", type=name("problem"),
                        help="problem name (default: %(default)s)")
    parser.add_argument("--params", default="2", type=one_param,
                        help="N, the number of lambdas (default: 2)")
    add_family_argument(parser, "also time the objective through this family's map "
                                "beside the free family's (P < N)")
    parser.add_argument("--peers", nargs="?", const=PEER_EVALUATIONS, default=0,
                        type=parse.integer(1, parse.MAX_BUDGET), metavar="EVALUATIONS",
                        help="also run each installed rival of the peers extra "
                             f"({', '.join(PEERS)}) for EVALUATIONS evaluations (default "
                             f"{PEER_EVALUATIONS}) and time its own work per evaluation")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--out", type=parse.file_to_write("bench file", (".json",)),
                        metavar="FILE", help="also write every figure, with the machine "
                                             "they were measured on, to FILE (JSON)")


def cache_seconds(problem) -> tuple[float, float]:
    """Seconds to compile J and J_batch into an empty kernel cache, and to load them from it.

    Both in this process, after numba's own start-up is paid, into a temporary directory: the
    first is what the first command on a machine pays for a problem, the second what every
    later process pays.
    """
    from ..engine import compiled

    g = grid(problem)
    args = (g.x0, g.U, problem.T, g.ref, g.lo, g.hi)
    lam = np.array([1.0])
    key = grid(problem).kernels.key
    seconds = []
    with tempfile.TemporaryDirectory() as folder, \
            environment({"ARSO_BENCH_CACHE_DIR": folder, "ARSO_BENCH_CACHE": "1"}):
        for _ in range(2):
            t0 = time.perf_counter()
            k = compiled.load(problem.rhs, problem.n, key)
            k["J"](lam, *args)
            k["J_batch"](lam[None], *args)
            seconds.append(time.perf_counter() - t0)
    return seconds[0], seconds[1]


def family_us(problem, family, lam, theta_batch) -> dict[str, float]:
    """Microseconds per objective value in ``family`` (from theta) and in ``free`` (from the
    same lambdas), one candidate at ``lam`` and per candidate of the batch ``theta_batch``.

    Both objectives are built here and timed alike, so that the difference is the map's
    cost (and the dimension check on theta), not the kernel's.
    """
    from ..objective import Objective

    N, budget = family.N, parse.MAX_BUDGET
    mapped, free = (Objective(problem, N, budget=budget, start=lam, family=f)
                    for f in (family, None))
    theta, lam_batch = family.theta(lam), family.lambdas(theta_batch)
    return {"family_us": timed_us(lambda: mapped.vector(theta)),
            "family_free_us": timed_us(lambda: free.vector(lam)),
            "family_batched_us": timed_us(lambda: mapped.batch(theta_batch)) / BATCH,
            "family_free_batched_us": timed_us(lambda: free.batch(lam_batch)) / BATCH}


def run(args) -> int:
    from ..engine.symbolic import J_function  # casadi

    N = args.params
    family = family_for(args.family, N)
    problem = get_problem(args.problem)
    traced = validate(problem)
    if not traced.symbolic:  # an FMU's rhs, say: no CasADi path to time, no derivatives
        raise parse.UsageError(f"bench times the symbolic path and the derivatives too, which "
                               f"{problem.name} has not: {traced.reason}; time its value "
                               "path with evaluate or optimize")
    lam = np.zeros(N)
    lam[:min(N, 2)] = adams_bashforth(min(N, 2))
    rng = np.random.default_rng(0)
    batch = lam + 0.01 * rng.standard_normal((BATCH, N))
    casadi_J = J_function(problem, N)
    figures = {
        "compiled_us": timed_us(lambda: performance_index(problem, lam)),
        "batched_us": timed_us(lambda: performance_index(problem, batch)) / BATCH,
        "casadi_us": timed_us(lambda: casadi_J(lam)),
        "naive_us": timed_us(lambda: naive_J(problem, lam), min_seconds=1.0, repeats=3),
    }
    from ..harness.costs import call_times_us

    figures.update(layout_figures(problem, lam, batch))

    value_us, gradient_us, hessian_us = call_times_us(problem, N)
    figures["gradient_values"] = gradient_us / value_us
    figures["hessian_values"] = hessian_us / value_us
    figures["compile_seconds"], figures["load_seconds"] = cache_seconds(problem)
    if family.P:  # a point of the family: AB2 embedded if it is one, else AB-P embedded
        start = lam if family.contains(lam) else family.c
        figures.update(family_us(problem, family, start, family.theta(start)
                                 + 0.01 * rng.standard_normal((BATCH, family.dim))))
    figures["ratio"] = figures["naive_us"] / figures["compiled_us"]
    figures["batched_ratio"] = figures["naive_us"] / figures["batched_us"]
    if "arso" in list_optimizers():
        # the paper's yardstick: 30,000 perturbations took 15 CPU minutes on a CDC Cyber 76
        r = optimize(problem, "arso", N, seed=0, budget=PAPER_TRIALS)
        figures["arso_trials"] = r.evaluations
        figures["arso_seconds"] = r.wall_seconds
        figures["arso_naive_seconds_estimate"] = r.evaluations * figures["naive_us"] * 1e-6
    if args.peers:
        figures["peer_evaluations"] = args.peers
        figures["peers"], figures["peers_missing"] = peer_overheads(problem, N, args.peers)
    out = {"problem": problem.name, "n_states": problem.n, "N": N, "steps": problem.M,
           "batch": BATCH, "family": family.name, **figures,
           "goals": goals(figures["threads"]), "goals_met": met(figures)}
    if args.out:
        write_atomically(Path(args.out), json.dumps({**out, "machine": machine()}, indent=1)
                         + "\n")
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{problem.name}: n = {problem.n}, N = {N}, {problem.M} steps per evaluation")
    print(render(["path", "us per evaluation", "speed-up over naive"], [
        ["compiled (numba), one candidate", f"{figures['compiled_us']:.2f}", f"{figures['ratio']:.0f}x"],
        [f"compiled, batch of {BATCH}", f"{figures['batched_us']:.2f}", f"{figures['batched_ratio']:.0f}x"],
        ["CasADi Function call", f"{figures['casadi_us']:.2f}",
         f"{figures['naive_us'] / figures['casadi_us']:.0f}x"],
        ["naive Python loop of numpy", f"{figures['naive_us']:.1f}", "1x"]]))
    print("\n".join(layout_lines(figures)))
    print(f"a value with its gradient costs {figures['gradient_values']:.1f} values, with "
          f"gradient and Hessian {figures['hessian_values']:.1f} (the measured cost model; "
          f"counted: 2 and {2 + N})")
    print(f"kernels J and J_batch: compiled in {figures['compile_seconds']:.2f} s (once per "
          f"machine), loaded from the cache in {figures['load_seconds']:.3f} s (every later "
          "process, after numba's own start-up)")
    if family.P:
        single, batched = (figures[f"family{k}_us"] - figures[f"family_free{k}_us"]
                           for k in ("", "_batched"))
        print(f"objective in family {family.name} ({family.dim} parameters mapped to {N} "
              f"lambdas) against free, in this process: one candidate "
              f"{figures['family_us']:.2f} us against {figures['family_free_us']:.2f} us "
              f"({single:+.2f} us), in a batch of {BATCH} {figures['family_batched_us']:.2f} "
              f"against {figures['family_free_batched_us']:.2f} us per candidate "
              f"({batched:+.2f} us)")
    if args.peers:
        print(peer_table(figures["peers"], figures["peers_missing"], figures["compiled_us"]))
    if "arso_seconds" in figures:
        print(f"arso, {figures['arso_trials']} trials: {figures['arso_seconds']:.2f} s "
              f"(naive loop: about {figures['arso_naive_seconds_estimate']:.0f} s; "
              "the paper's CDC Cyber 76: 15 CPU minutes for 30,000 on its 12th-order model)")
    return 0


def peer_overheads(problem, N: int, evaluations: int) -> tuple[dict, list[str]]:
    """{name: its run's figures} of the installed peers, and the names not installed."""
    found, missing = {}, []
    for name in PEERS:
        try:
            o = overhead(problem, name, N, evaluations)
        except PluginError:
            missing.append(name)
            continue
        found[name] = {"evaluations": o.evaluations, "seconds": o.seconds,
                       "method_us": o.method_us, "evaluation_us": o.evaluation_us,
                       "ratio": o.ratio, "status": o.status}
    return found, missing


def peer_table(peers: dict, missing: list[str], compiled_us: float) -> str:
    """The peers' own time per evaluation against one evaluation, as a table."""
    rows = [[name, str(p["evaluations"]), f"{p['seconds']:.2f}", f"{p['evaluation_us']:.2f}",
             f"{p['method_us']:.1f}", f"{p['ratio']:.0f}", p["status"]]
            for name, p in peers.items()]
    lines = [render(["peer", "evaluations", "seconds", "us per evaluation", "own us per "
                     "evaluation", "own / evaluation", "status"], rows)] if rows else []
    lines.append(f"(own: the method's time outside the objective; one evaluation above: "
                 f"{compiled_us:.2f} us at Adams-Bashforth 2)")
    if missing:
        lines.append(f"not installed: {', '.join(missing)} (pip install 'arso-bench[peers]')")
    return "\n".join(lines)
