"""The cost per step of the exported C, measured beside Adams-Bashforth N's.

The exported model (:mod:`.c_source`, the rhs from :mod:`.rhs_codegen`) is compiled with the
flags of :mod:`.check` and a timing driver, ``arso_time.c``, that runs ``arso_step`` over the
problem's inputs on its grid, the whole run again and again from x0, and prints the
nanoseconds per step of ``clock_gettime(CLOCK_MONOTONIC)``. The same driver is built for
AB-N, N the operator's length, from the same model source, so that their ratio does not
depend on the machine (ours). Each is timed ROUNDS times, alternately, and the least time is
kept: the one least disturbed by other work on the machine (ours, as ``timeit``'s
documentation advises for the minimum of repeats).

Compiling two programs costs about a second, so the figures are kept in the kernel cache
directory (:func:`arso_bench.engine.kernel_cache.remember`), keyed on the digest of every
source file, the driver, the compiler's version line and the host (:func:`kernel_cache.host`).

References
----------
Python documentation, ``timeit.Timer.repeat``: "the min() of the result" is the figure of
interest, higher values being caused by other processes interfering.
"""
from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

import numpy as np

from ..engine import kernel_cache
from ..engine.validate import validate
from ..operators import adams_bashforth
from ..problem import Problem
from .c_source import model_source, operator_source
from .check import CFLAGS, ToolchainError, compiler
from .rhs_codegen import generate_rhs

# Steps per timed round and the rounds per program (ours: about 50 ms a round at 100 ns a step).
STEPS, ROUNDS = 500_000, 7

TIME_C = """/* Times arso_step: reads M input rows on stdin, runs them argv[1] times from x0,
 * prints nanoseconds per step and a checksum that keeps the work from being optimised out. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "arso_model.h"

int main(int argc, char **argv)
{
    static double U[{M}][ARSO_NU];
    long reps = argc > 1 ? atol(argv[1]) : 1, r, k;
    int i;
    double sum = 0.0;
    arso_state s;
    struct timespec t0, t1;
    for (k = 0; k < {M}; ++k)
        for (i = 0; i < ARSO_NU; ++i)
            if (scanf("%lf", &U[k][i]) != 1)
                return 1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (r = 0; r < reps; ++r) {
        arso_init(&s, arso_x0);
        for (k = 0; k < {M}; ++k)
            if (arso_step(&s, U[k]) != 0)
                return 1;
        sum += s.x[0];
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("%.6g %g\\n", ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec))
           / ((double)reps * {M}), sum);
    return 0;
}
"""


def c_timing(problem: Problem, lambdas) -> dict:
    """ns per step of the exported C stepper of ``lambdas`` and of AB-N, and their ratio.

    Returns
    -------
    dict
        ``ns_per_step``, ``ab_ns_per_step``, ``ratio_to_ab`` (None each when not measured),
        ``ab`` (the name of AB-N), ``compiler``, ``steps`` and ``cached``; where nothing was
        measured, ``why`` says why (no C model, no compiler, a failed build).
    """
    lam = tuple(float(v) for v in lambdas)
    out = {"ns_per_step": None, "ab_ns_per_step": None, "ratio_to_ab": None,
           "ab": f"ab{len(lam)}"}
    v = validate(problem)
    if not v.symbolic:
        return {**out, "why": f"no C model: {v.reason}"}
    try:
        cc = compiler()
    except ToolchainError as exc:
        return {**out, "why": str(exc)}
    with tempfile.TemporaryDirectory(prefix="arso-time-") as tmp:
        tmp = Path(tmp)
        try:
            ns, ab_ns, cached = _measured(problem, lam, cc, tmp)
        except (ToolchainError, OSError, ValueError) as exc:
            return {**out, "why": f"not measured: {exc}"}
    return {**out, "ns_per_step": ns, "ab_ns_per_step": ab_ns, "ratio_to_ab": ns / ab_ns,
            "compiler": Path(cc).name, "steps": STEPS * ROUNDS, "cached": cached}


def _measured(problem: Problem, lam, cc: str, tmp: Path) -> tuple[float, float, bool]:
    sizes = generate_rhs(problem, tmp)
    model = model_source(problem, sizes)
    del model["arso_run.c"]
    model["arso_time.c"] = TIME_C.replace("{M}", str(problem.M))
    texts = {name: {**model, **operator_source(problem, L)}
             for name, L in (("operator", lam), ("ab", adams_bashforth(len(lam))))}
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    key = kernel_cache.digest(
        "c-timing", sorted(texts["operator"].items()), sorted(texts["ab"].items()),
        [(tmp / f).read_text() for f in ("arso_rhs.c", "arso_rhs.h")],
        version.splitlines()[:1], CFLAGS, STEPS, ROUNDS, kernel_cache.host())
    kept = [kernel_cache.recall(key, f"c-ns-per-step-{w}") for w in texts]
    if None not in kept:
        return kept[0], kept[1], True
    exes = {w: _build(cc, tmp, w, files) for w, files in texts.items()}
    feed = "".join(" ".join(repr(float(u)) for u in row) + "\n"
                   for row in problem.sample_control(np.arange(problem.M) * problem.T))
    reps = str(max(1, STEPS // problem.M))
    best = {w: float("inf") for w in exes}
    for _ in range(ROUNDS):
        for w, exe in exes.items():
            best[w] = min(best[w], _time(exe, reps, feed))
    for w, ns in best.items():
        kernel_cache.remember(key, f"c-ns-per-step-{w}", ns)
    return best["operator"], best["ab"], False


def _build(cc: str, tmp: Path, which: str, files: dict) -> Path:
    where = tmp / which
    where.mkdir()
    for name in ("arso_rhs.c", "arso_rhs.h"):
        (where / name).write_bytes((tmp / name).read_bytes())
    for name, text in files.items():
        (where / name).write_text(text)
    sources = ["arso_time.c", "arso_model.c", "arso_operator.c", "arso_rhs.c"]
    done = subprocess.run([cc, *CFLAGS, "-D_POSIX_C_SOURCE=199309L", *sources, "-lm", "-o",
                           "arso_time"], cwd=where, capture_output=True, text=True)
    if done.returncode != 0:
        first = (done.stderr.strip().splitlines() or ["(no message)"])[0]
        raise ToolchainError(f"{Path(cc).name} failed on the timing driver: {first}")
    return where / "arso_time"


def _time(exe: Path, reps: str, feed: str) -> float:
    done = subprocess.run([str(exe), reps], input=feed, capture_output=True, text=True)
    if done.returncode != 0:
        raise ToolchainError(f"the timing driver failed (status {done.returncode})")
    return float(done.stdout.split()[0])
