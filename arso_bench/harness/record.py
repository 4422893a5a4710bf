"""One run spec in, one flat record and one trace out; a run that raises is still a record.

The record holds the spec, the outcome and where it ran; the trace (best so far against
evaluations) goes to its own record keyed by ``run_id``. Non-finite numbers are stored as
null, since JSON has no inf. A run of an instance (``spec.instance``) stores the start it
was given in ``start``, every run its start's score in ``start_score`` and how often it was
restarted in ``restarted``, its calls by kind in ``calls``; its charges, if not the counted
ones, are ``costs``, and a run that made derivative calls records the measured model's rates
of this machine in ``measured_costs`` (:mod:`arso_bench.harness.costs`), so that the report
can charge it under both models; every run the method's options with their defaults
(``settings``), so that a store says what each method ran with; a run with held-out
instances (``spec.held_out``) stores its final operator's score on each of them in
``held_out_scores``. Only ``wall_seconds``, ``finished``, ``host`` and the trace's
``seconds`` depend on the machine; every other field is a function of the spec and of the
installed version.

The stored trace keeps the objective's trace points that lower the best score by at least
TRACE_STEP decades, and the last point: methods that creep (a change of 1e-12 at every
evaluation) would otherwise store megabytes per run. TRACE_STEP is a thousandth of the
smallest distance to a target the report uses, so runtimes to targets are unaffected but
for targets within that of a stored point.
"""
from __future__ import annotations

import dataclasses
import functools
import json
import math
import socket
import time
from datetime import datetime, timezone
from importlib import metadata

import numpy as np

from ..family import get_family
from ..registry import get_optimizer, get_problem
from ..plugins import optimizers, problems
from .instances import instance_start
from .plan import RunSpec

RUN_SCHEMA = "arso-bench/run/1"
TRACE_SCHEMA = "arso-bench/trace/1"
# Fields that describe the machine or the moment, not the run.
CIRCUMSTANTIAL = ("wall_seconds", "cpu_seconds", "setup_cpu_seconds", "measured_costs",
                  "finished", "host")
TRACE_STEP = 1e-6


def number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def numbers(values) -> list | None:
    return None if values is None else [number(v) for v in values]


# The numerical libraries a run's numbers depend on (a new cma draws differently, a new
# scipy or cobyqa may step differently), recorded when installed.
STACK = ("numpy", "scipy", "numba", "llvmlite", "casadi", "nlopt", "cma", "cobyqa")


@functools.cache
def stack_versions() -> dict[str, str]:
    out = {}
    for name in STACK:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return out


def versions(spec: RunSpec) -> dict[str, str]:
    """Versions of arso-bench, of the distributions providing the problem and optimizer, and
    of the numerical libraries (STACK)."""
    out = {"arso-bench": metadata.version("arso-bench"), **stack_versions()}
    for registry, name in ((problems, spec.problem.partition(":")[0]),
                           (optimizers, spec.optimizer)):
        for ep in registry.entries().get(name, []):
            if ep.dist is not None:
                out[ep.dist.name] = ep.dist.version
    return out


def thinned(trace: list) -> list:
    """The points of ``trace`` that improve the best score by TRACE_STEP, and the last."""
    kept, last = [], math.inf
    for k, point in enumerate(trace):
        if not kept or point.score < last and point.score <= last - TRACE_STEP \
                or k == len(trace) - 1:
            kept.append(point)
            last = point.score
    return kept


def execute(spec: RunSpec) -> tuple[dict, dict]:
    """Run ``spec``; the record and the trace, with any exception recorded, not raised.

    The record's ``cpu_seconds`` is the method's CPU time after the setup (the problem, the
    objective, the first call of its kernels and, for a gradient method, the building of its
    derivative functions), which goes to ``setup_cpu_seconds``: a run's cost per evaluation
    is then not dominated by a worker's first call. ``start_score`` is the score of the
    run's start, f0 of the report's profiles, computed in the setup and not charged.
    """
    variant = None
    cpu = time.process_time()
    try:
        problem = get_problem(spec.problem)
        variant = problem.variant
        family = get_family(spec.family, spec.N)
        start = instance_start(problem, family, spec.seed) if spec.instance else spec.start
        method = get_optimizer(spec.optimizer, **dict(spec.options))
        objective = method.objective(problem, spec.N, budget=spec.budget, start=start,
                                     family=family)
        if spec.costs is not None:
            objective.costs = spec.costs
        f0 = warm(objective, method.uses_gradient)
        setup = time.process_time() - cpu
        result, restarts = restarted(method, objective, spec, problem, family)
    except Exception as exc:  # the sweep goes on; the record says what went wrong
        return failed(spec, f"{type(exc).__name__}: {exc}", variant)
    record, trace = pack(spec, variant, result.status, result.message, result)
    if spec.instance:
        record["start"] = [float(v) for v in family.lambdas(objective.start)]
    record["start_score"] = number(f0)
    record["restarted"] = restarts
    record["settings"] = settings(method)
    if spec.held_out and result.lambdas:
        record["held_out_scores"] = {name: number(judged(name, result.lambdas))
                                     for name in spec.held_out}
    record["calls"] = list(objective.calls)
    if any(objective.calls[1:]):
        # Both cost models in every report: the rates of this machine, beside the charged.
        record["measured_costs"] = list(measured_costs(spec.problem, spec.N))
    # CPU time of the method, setup apart; unlike wall time, others' load leaves it be.
    # The screen's audit is the benchmark's bookkeeping, not the method's cost.
    record["setup_cpu_seconds"] = setup
    record["cpu_seconds"] = time.process_time() - cpu - setup - result.audit_cpu_seconds
    return record, trace


def settings(method) -> dict:
    """The method's options with its defaults filled in, as JSON holds them: what a record
    was made with, whatever the defaults of a later version."""
    return json.loads(json.dumps(method.options, sort_keys=True, default=repr))


def judged(name: str, lambdas) -> float:
    """The score of ``lambdas`` on instance ``name`` (a held-out input), against that
    instance's own signal; +inf where the run aborts there."""
    from ..engine.simulation import performance_index
    from ..scoring import J_scale, score

    problem = get_problem(name)
    return float(score(performance_index(problem, np.asarray(lambdas, float)), J_scale(problem)))


@functools.cache
def measured_costs(problem: str, N: int) -> tuple[int, int, int]:
    """The measured model's rates of (problem, N), timed once per worker process."""
    from .costs import costs

    return costs("measured", get_problem(problem), N)


def warm(objective, gradients: bool) -> float:
    """The score of the objective's start, uncharged, which also makes the first call of its
    value kernel (and builds the derivative functions of a gradient method) before the
    method's time is taken."""
    from ..engine.simulation import performance_index
    from ..engine.symbolic import score_gradient, score_hessian
    from ..scoring import score

    lam = objective.family.lambdas(objective.start)
    f0 = float(score(performance_index(objective.problem, lam), objective.scale))
    if gradients:
        for build in (score_gradient, score_hessian):
            build(objective.problem, objective.n_params, objective.scale)
    return f0


def restarted(method, objective, spec: RunSpec, problem, family):
    """The method run until the budget is spent (the protocol of record, COCO's practice):
    each time it stops by itself first, it starts again, in the same objective and budget,
    from the seed's next independent start (:func:`instance_start`, draw 1, 2, ...). The
    Result of the whole run (times summed, status and message of its last part) and the
    number of restarts. A restart that makes no evaluation ends the run (ours: a method
    that cannot use a start would otherwise loop)."""
    rng = np.random.default_rng(spec.seed)
    result = method.minimize(objective, rng=rng)
    restarts, wall, audit = 0, result.wall_seconds, result.audit_cpu_seconds
    while spec.restarts and result.status == "done" and not objective.exhausted:
        before = objective.evaluations
        start = family.theta(instance_start(problem, family, spec.seed, restarts + 1))
        result = method.minimize(objective, start=start, rng=rng)
        restarts += 1
        wall, audit = wall + result.wall_seconds, audit + result.audit_cpu_seconds
        if objective.evaluations == before:
            break
    return dataclasses.replace(result, wall_seconds=wall, audit_cpu_seconds=audit), restarts


def failed(spec: RunSpec, message: str, variant: str | None = None) -> tuple[dict, dict]:
    """The record of a run that raised, or whose worker died, before it had a result."""
    return pack(spec, variant, "error", message, None)


def pack(spec: RunSpec, variant, status: str, message: str, result) -> tuple[dict, dict]:
    """The flat record and the trace of one run (``result`` a Result, or None)."""
    record = {
        "schema": RUN_SCHEMA, "run_id": spec.run_id, **spec.as_dict(), "family": spec.family,
        "variant": variant,
        "status": status, "message": message,
        "evaluations": result.evaluations if result else 0,
        "gradient_evaluations": result.gradient_evaluations if result else 0,
        "screened": result.screened if result else 0,
        "screened_run": result.screened_run if result else 0,
        "screened_better": result.screened_better if result else 0,
        "wall_seconds": result.wall_seconds if result else 0.0,
        "cpu_seconds": 0.0,
        "lambdas": list(result.lambdas) if result and result.lambdas else None,
        "J": numbers(result.J) if result else None,
        "score": number(result.score) if result else None,
        "host": socket.gethostname(),
        "finished": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "versions": versions(spec),
    }
    trace = thinned(result.trace) if result else []
    return record, {
        "schema": TRACE_SCHEMA, "run_id": spec.run_id,
        "evaluations": [p.evaluations for p in trace],
        "seconds": [round(p.seconds, 6) for p in trace],
        "score": [number(p.score) for p in trace],
        "J": [numbers(p.J) for p in trace],
        "lambdas": [list(p.lambdas) for p in trace],
        # Calls by kind at each point, for a run that made derivative calls (for the others
        # every model charges what ``evaluations`` says).
        **({"calls": [list(p.calls) for p in trace]}
           if any(any(p.calls[1:]) for p in trace) else {}),
    }
