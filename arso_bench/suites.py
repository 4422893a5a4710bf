"""The suite contract: a named list of problem instances, N ranges and a budget rule.

A suite plugin is a function returning a :class:`Suite`, registered in the entry-point group
``arso_bench.suites``; ``run --suite NAME`` runs it with every optimizer asked for. As COCO
sets a budget per dimension, a suite's budget grows with N:

    budget(N) = fixed + per_N * N    evaluations per run.

References
----------
Hansen et al., "COCO: a platform for comparing continuous optimizers in a black-box setting",
Optim. Methods Softw. 36 (2021): functions x dimensions x instances, budgets per dimension.
"""
from __future__ import annotations

from dataclasses import dataclass


class SuiteError(ValueError):
    """A suite definition is inconsistent; the message names the suite and the field."""


@dataclass(frozen=True)
class Suite:
    """A benchmark suite.

    Parameters
    ----------
    name : str
        Stable kebab-case name.
    cells : sequence of (str, sequence of int)
        Problem instances (``NAME[:VARIANT][@T]``, see :mod:`arso_bench.registry`), each with the
        values of N it is run at.
    per_N, fixed : int
        The budget rule, budget(N) = fixed + per_N * N.
    seeds : int
        Replicates per (instance, optimizer, N).
    summary : str
        One line for ``list``.
    family : str
        The search space of its runs when ``run`` is given no ``--family``: ``free``, or
        ``consistent`` (sum lambda = 1), which at N = 1 leaves nothing to search, so that
        cells at N = 1 are searched free.
    held_out : bool
        Judge each run's final operator also on the suite's other instances of the same
        system and period (other inputs: tuned on one, judged on the others); each record
        then holds its score on each of them (``held_out_scores``).
    """

    name: str
    cells: tuple[tuple[str, tuple[int, ...]], ...]
    per_N: int = 0
    fixed: int = 0
    seeds: int = 1
    summary: str = ""
    family: str = "free"
    held_out: bool = False

    def __post_init__(self):
        cells = tuple((str(inst), tuple(int(N) for N in Ns)) for inst, Ns in self.cells)
        if not cells or any(not Ns or min(Ns) < 1 for _, Ns in cells):
            raise SuiteError(f"suite {self.name!r}: every cell needs an instance and N >= 1")
        object.__setattr__(self, "cells", cells)
        if self.per_N < 0 or self.fixed < 0 or self.budget(1) < 1:
            raise SuiteError(f"suite {self.name!r}: the budget rule gives no evaluations")
        if self.seeds < 1:
            raise SuiteError(f"suite {self.name!r}: seeds must be at least 1")
        if self.family not in ("free", "consistent"):
            raise SuiteError(f"suite {self.name!r}: family must be free or consistent, "
                             f"got {self.family!r}")

    def family_at(self, N: int) -> str:
        """The suite's family at N: ``free`` where the consistent family leaves nothing to
        search (N = 1)."""
        return "free" if N == 1 else self.family

    def budget(self, N: int) -> int:
        """Evaluations per run at N."""
        return self.fixed + self.per_N * N

    @property
    def instances(self) -> tuple[str, ...]:
        return tuple(inst for inst, _ in self.cells)

    @property
    def params(self) -> tuple[int, ...]:
        """Every N any cell runs, sorted."""
        return tuple(sorted({N for _, Ns in self.cells for N in Ns}))

    def rule(self) -> str:
        """The budget rule as text, e.g. ``"500 N"``."""
        parts = [str(self.fixed)] * bool(self.fixed) + [f"{self.per_N} N"] * bool(self.per_N)
        return " + ".join(parts)
