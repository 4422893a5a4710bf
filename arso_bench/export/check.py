"""``check``: compile the exported C with the system compiler, run it, compare with simulate.

The comparison is the largest difference over the run of any state, relative to that
state's largest magnitude along the compiled kernels' run (1 where that is 0), so that a
state passing through zero does not divide by zero (ours). Rows after the kernels' run
aborted are not compared.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

CHECK_RTOL = 1e-9
CFLAGS = ["-std=c99", "-O2", "-ffp-contract=off"]
SOURCES = ["arso_run.c", "arso_model.c", "arso_operator.c", "arso_rhs.c"]


class ToolchainError(RuntimeError):
    """No C compiler, or the exported source did not build or run."""


@dataclass(frozen=True)
class CheckResult:
    max_relative_difference: float
    state: str
    t: float
    samples: int
    aborted_at: float | None
    compiler: str

    @property
    def passed(self) -> bool:
        return self.max_relative_difference <= CHECK_RTOL


def compiler() -> str:
    """The C compiler: $CC, else cc, gcc or clang on the PATH; a ToolchainError if none."""
    for name in filter(None, [os.environ.get("CC"), "cc", "gcc", "clang"]):
        path = shutil.which(name)
        if path:
            return path
    raise ToolchainError("no C compiler found (set CC, or install gcc or clang); "
                         "export without --check still writes the source")


def build(out: Path) -> Path:
    """Compile ``out``'s C into ``out/build/arso_run``, returned as an absolute path."""
    cc = compiler()
    # The compiler runs inside out, where a path relative to the caller's directory is wrong.
    out = Path(out).resolve()
    missing = [s for s in SOURCES if not (out / s).exists()]
    if missing:
        raise ToolchainError(f"{out} has no {', '.join(missing)}: the model's C is only "
                             "exported for an rhs that traces symbolically")
    (out / "build").mkdir(exist_ok=True)
    exe = out / "build" / "arso_run"
    done = subprocess.run([cc, *CFLAGS, *SOURCES, "-lm", "-o", str(exe)], cwd=out,
                          capture_output=True, text=True)
    if done.returncode != 0:
        first = (done.stderr.strip().splitlines() or ["(no message)"])[0]
        raise ToolchainError(f"{Path(cc).name} failed on the exported source: {first}")
    return exe


def run_c(exe: Path, U: np.ndarray) -> np.ndarray:
    """x(0..M) from the compiled driver under the input samples U (M, r)."""
    text = "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in U)
    done = subprocess.run([str(exe)], input=text, capture_output=True, text=True)
    if done.returncode != 0:
        raise ToolchainError(f"the compiled model failed: {done.stderr.strip()}")
    return np.array([[float(v) for v in line.split()] for line in done.stdout.splitlines()])


def check(problem, lambdas, out, U: np.ndarray | None = None) -> CheckResult:
    """Build and run the exported C under U (default the problem's inputs on its grid) and
    compare with the kernels' trajectory of the same lambdas and inputs."""
    from ..engine.trajectory import run

    out = Path(out)
    exe = build(out)
    X = run(problem, lambdas, U)
    C = run_c(exe, X.U)
    if C.shape != X.x.shape:
        raise ToolchainError(f"the compiled model printed {C.shape[0]} states of "
                             f"{C.shape[1] if C.ndim == 2 else 0} values; expected "
                             f"{X.x.shape[0]} of {X.x.shape[1]}")
    ok = np.isfinite(X.x).all(axis=1)
    scale = np.nanmax(np.abs(X.x[ok]), axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    d = np.abs(C[ok] - X.x[ok]) / scale
    d = np.where(np.isnan(d), np.inf, d)
    k, i = np.unravel_index(np.argmax(d), d.shape)
    return CheckResult(float(d[k, i]), problem.state_names[i], float(X.t[ok][k]), int(ok.sum()),
                       None if ok.all() else float(X.t[~ok][0]), Path(compiler()).name)
