"""An input history from a CSV, held constant over each sample period.

The file is the one ``simulate --input`` reads: a header naming the columns, then one row of
numbers per sample period; here the first column must be ``t`` with the times 0, T, 2T, ...
and the others are named after the FMU's inputs, each once, in any order (ours). Row k is
the input u(kT) and is held until (k+1)T (a zero-order hold, as a sampled input is applied);
the rows must cover the run, and rows after its end are unused. The times at which a row
differs from the one before are the input's ``jumps`` (:mod:`arso_bench.problem`), all on the
grid.
"""
from __future__ import annotations

import csv

import numpy as np

from ..problem import ProblemError


def read_held(path: str, inputs: tuple[str, ...], T: float, M: int):
    """(control, jumps) from the CSV at ``path`` for the named inputs, period T, M periods.

    ``control(t)`` returns the row whose period holds t, on the grid times ``k * T``
    computed as the engine computes them, so that a sample at kT sees row k and the end of
    an interval, just before (k+1)T, still sees row k.
    """
    try:
        with open(path, newline="") as f:
            rows = [row for row in csv.reader(f) if row]
    except OSError as exc:
        raise ProblemError(f"cannot read the input {path}: {exc.strerror}") from None
    if not rows:
        raise ProblemError(f"the input {path} is empty")
    header = [h.strip() for h in rows[0]]
    if header[:1] != ["t"]:
        raise ProblemError(f"the input {path} must begin with a column t, then one column "
                           f"per input ({', '.join(inputs)})")
    missing = [name for name in inputs if name not in header[1:]]
    if missing:
        raise ProblemError(f"the input {path} has no column for the FMU's input "
                           f"{missing[0]!r} (its header: {','.join(header)})")
    extra = [name for name in header[1:] if name not in inputs or header.count(name) > 1]
    if extra:
        raise ProblemError(f"the input {path}: column {extra[0]!r} is not one of the "
                           f"FMU's inputs ({', '.join(inputs)}) or is given twice")
    try:
        data = np.array([[float(v) for v in row] for row in rows[1:]], dtype=float)
    except ValueError as exc:
        raise ProblemError(f"the input {path}: {exc}") from None
    if data.ndim != 2 or data.shape[1] != len(header):
        raise ProblemError(f"the input {path}: every row must have {len(header)} numbers")
    if len(data) < M:
        raise ProblemError(f"the input {path} has {len(data)} rows; the run needs {M}, "
                           f"one per period T = {T:g} s")
    data = data[:M]
    times = np.arange(M) * T
    if not np.allclose(data[:, 0], times, rtol=0, atol=1e-9 * max(1.0, times[-1])):
        raise ProblemError(f"the input {path}: column t must be 0, T, 2T, ... with "
                           f"T = {T:g} s")
    if not np.isfinite(data).all():
        raise ProblemError(f"the input {path} holds a value that is not finite")
    U = np.ascontiguousarray(data[:, [header.index(name) for name in inputs]])
    changed = np.flatnonzero((U[1:] != U[:-1]).any(axis=1)) + 1
    jumps = tuple(float(t) for t in times[changed])

    def control(t):
        k = max(int(np.searchsorted(times, t, side="right")) - 1, 0)
        return tuple(U[k])

    return control, jumps
