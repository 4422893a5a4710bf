"""One run spec in, one flat record and one trace out; a run that raises is still a record.

The record holds the spec, the outcome and where it ran; the trace (best so far against
evaluations) goes to its own record keyed by ``run_id``. Non-finite numbers are stored as
null, since JSON has no inf. A run of an instance (``spec.instance``) stores the start it
was given in ``start``; its charges, if not the counted ones, are ``costs``. Only ``wall_seconds``, ``finished``, ``host`` and the trace's
``seconds`` depend on the machine; every other field is a function of the spec.

The stored trace keeps the objective's trace points that lower the best score by at least
TRACE_STEP decades, and the last point: methods that creep (a change of 1e-12 at every
evaluation) would otherwise store megabytes per run. TRACE_STEP is a thousandth of the
smallest distance to a target the report uses, so runtimes to targets are unaffected but
for targets within that of a stored point.
"""
from __future__ import annotations

import functools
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
CIRCUMSTANTIAL = ("wall_seconds", "cpu_seconds", "finished", "host")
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
    """Run ``spec``; the record and the trace, with any exception recorded, not raised."""
    variant = None
    cpu = time.process_time()
    try:
        problem = get_problem(spec.problem)
        variant = problem.variant
        start = instance_start(problem, spec.N, spec.seed) if spec.instance else spec.start
        method = get_optimizer(spec.optimizer, **dict(spec.options))
        objective = method.objective(problem, spec.N, budget=spec.budget, start=start,
                                     family=get_family(spec.family, spec.N))
        if spec.costs is not None:
            objective.costs = spec.costs
        result = method.minimize(objective, rng=np.random.default_rng(spec.seed))
    except Exception as exc:  # the sweep goes on; the record says what went wrong
        return failed(spec, f"{type(exc).__name__}: {exc}", variant)
    record, trace = pack(spec, variant, result.status, result.message, result)
    if spec.instance:
        record["start"] = [float(v) for v in start]
    # CPU time of the whole run, setup included; unlike wall time, others' load leaves it be.
    # The screen's audit is the benchmark's bookkeeping, not the method's cost.
    record["cpu_seconds"] = time.process_time() - cpu - result.audit_cpu_seconds
    return record, trace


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
    }
