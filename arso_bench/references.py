"""Reference values: the best point known per (problem, N, family), committed with the package.

The targets of a report are fixed offsets from a reference, not from the best run of the
store at hand: a target then does not move when a method is added to a store, and the leader
does not reach the tightest target by construction. A reference is the best final point of
long runs of several methods (``python -m arso_bench references``: multistart SLSQP,
Nelder-Mead with restarts and CMA-ES, 10^5 evaluations each, by default), kept with its
lambdas, J, the method and run that found it, the command and the date.

A reference belongs to the problem as it was when it was made: each entry keeps the score's
unit on the problem (``J_scale``, each state's signal, :func:`arso_bench.scoring.J_scale`),
and an entry whose problem now gives another unit, or another J at the entry's lambdas
(relative difference above STALE_RTOL), is stale: :func:`reference` refuses it in one line
that names the command to refresh the table. The table is ``problems/references.json``
beside the built-in problems; a problem with no entry gets its targets from the store's own
best (and the report says so).
"""
from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

TABLE = Path(__file__).resolve().parent / "problems" / "references.json"
SCHEMA = "arso-bench/references/2"
STALE_RTOL = 1e-9
REFRESH = "python -m arso_bench references"


class StaleReference(ValueError):
    """A reference made on a problem that has changed since."""


@dataclass(frozen=True)
class Reference:
    """The best point known of one (problem, N, family)."""

    problem: str
    N: int
    family: str
    score: float
    lambdas: tuple[float, ...]
    J: tuple[float, ...]
    J_scale: tuple[float, ...]
    optimizer: str
    run_id: str
    evaluations: int
    command: str
    date: str

    @property
    def key(self) -> tuple[str, int, str]:
        return (self.problem, self.N, self.family)


def key_of(problem: str, N: int, family: str = "free") -> str:
    """The table's key of a cell: ``aircraft6 N=2 free``."""
    return f"{problem} N={int(N)} {family}"


@functools.cache
def load(path: str | None = None) -> dict[str, Reference]:
    """The references of the table at ``path`` (default TABLE), by :func:`key_of`; empty if
    the file does not exist."""
    file = Path(path) if path else TABLE
    if not file.exists():
        return {}
    data = json.loads(file.read_text())
    if data.get("schema") != SCHEMA:
        raise ValueError(f"{file}: not a reference table ({SCHEMA}); make one with {REFRESH}")
    return {k: Reference(**{**e, "lambdas": tuple(e["lambdas"]), "J": tuple(e["J"]),
                            "J_scale": tuple(e["J_scale"])}) for k, e in data["references"].items()}


def reference(problem: str, N: int, family: str = "free",
              path: str | None = None) -> Reference | None:
    """The reference of (problem, N, family), or None if the table has none."""
    return load(path).get(key_of(problem, N, family))


def check(ref: Reference, J_scale, J=None) -> None:
    """A StaleReference, one line, if ``J_scale`` (the score's unit on the problem now) is
    not the one the reference was made on, or ``J`` (the problem's J now at the reference's
    lambdas, if given) is not the reference's: the unit sees a changed reference trajectory,
    J a changed model or stepper."""
    for what, now, then in (("its score's unit", J_scale, ref.J_scale), ("its J", J, ref.J)):
        if now is None:
            continue
        now, then = np.asarray(now, float), np.asarray(then, float)
        if now.shape != then.shape or not np.allclose(now, then, rtol=STALE_RTOL, atol=0):
            raise StaleReference(f"the reference of {key_of(*ref.key)} was made on another "
                                 f"version of {ref.problem} ({what} differs); refresh the "
                                 f"table with {REFRESH}")


def write(references: dict[str, Reference], path: str | Path) -> None:
    """Write ``references`` as a table, keys sorted, one entry a block."""
    entries = {k: {**r.__dict__, "lambdas": list(r.lambdas), "J": list(r.J),
                   "J_scale": list(r.J_scale)} for k, r in sorted(references.items())}
    Path(path).write_text(json.dumps({"schema": SCHEMA, "references": entries}, indent=1)
                          + "\n")
    load.cache_clear()
