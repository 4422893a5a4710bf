"""A sweep as a generator of frozen run specs, with explicit seeds and stable run ids.

Seeds come from one numpy SeedSequence per sweep: child i of ``SeedSequence(entropy)`` gives
the seed of replicate i. Every optimizer, problem and N shares replicate i's seed (common
random numbers), and child i does not depend on how many children are spawned, so a sweep
extended with more seeds, optimizers or N keeps the specs, and run ids, it already had.

References
----------
numpy, "Parallel random number generation", SeedSequence.spawn.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from itertools import product
from typing import Any, Iterator, Sequence

import numpy as np

# The seed tree's root unless a sweep names its own (the paper's year).
ENTROPY = 1978


@dataclass(frozen=True)
class RunSpec:
    """Everything that determines one run; two equal specs give equal records.

    Attributes
    ----------
    problem : str
        Registered name, optionally ``NAME:INPUT``.
    optimizer : str
        Registered name.
    options : tuple of (str, value) pairs
        The optimizer's options, sorted by name.
    N : int
        Number of lambdas.
    seed : int
        The run's seed, from the sweep's seed tree.
    budget : int
        Evaluations allowed.
    start : tuple of float or None
        Start lambdas; None for the objective's default (forward difference embedded).
    family : str
        The search space, :mod:`arso_bench.family`. Left out of ``as_dict`` when ``free``, so
        the run ids of specs from before families existed are unchanged.
    costs : tuple of 3 int or None
        Charges of a value, a gradient and a Hessian call; None for the counted model.
    instance : bool
        Start from the seed's own instance start (:mod:`arso_bench.harness.instances`).
    restarts : bool
        When the method stops before the budget is spent, start it again from the seed's next
        independent start, in the same budget (:mod:`arso_bench.harness.record`).
    held_out : tuple of str
        Instances the final operator is judged on as well (a suite's other inputs of the
        same system and period); left out of ``as_dict`` when empty.
    """

    problem: str
    optimizer: str
    options: tuple[tuple[str, Any], ...]
    N: int
    seed: int
    budget: int
    start: tuple[float, ...] | None = None
    family: str = "free"
    costs: tuple[int, int, int] | None = None
    instance: bool = False
    restarts: bool = False
    held_out: tuple[str, ...] = ()

    @property
    def run_id(self) -> str:
        """The first 16 hex digits of the SHA-256 of the spec as canonical JSON."""
        return hashlib.sha256(canonical(self.as_dict()).encode()).hexdigest()[:16]

    def as_dict(self) -> dict:
        d = asdict(self)
        d["options"] = dict(self.options)
        d["start"] = None if self.start is None else list(self.start)
        # Left out at their defaults, so that the run ids of earlier sweeps stay as they were.
        if self.family == "free":
            del d["family"]
        for key in ("costs", "instance", "restarts", "held_out"):
            if not d[key]:
                del d[key]
        if "costs" in d:
            d["costs"] = list(self.costs)
        if "held_out" in d:
            d["held_out"] = list(self.held_out)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "RunSpec":
        # A record of an instance run holds the start it was given, which is not the spec's.
        given = None if d["start"] is None or d.get("instance") else tuple(map(float, d["start"]))
        return cls(d["problem"], d["optimizer"], frozen_options(d["options"]), int(d["N"]),
                   int(d["seed"]), int(d["budget"]), given,
                   d.get("family", "free"),
                   tuple(map(int, d["costs"])) if d.get("costs") else None,
                   bool(d.get("instance", False)), bool(d.get("restarts", False)),
                   tuple(d.get("held_out", ())))


def canonical(value) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def frozen_options(options: dict | None) -> tuple[tuple[str, Any], ...]:
    return tuple(sorted((options or {}).items()))


def seeds(n: int, entropy: int = ENTROPY) -> list[int]:
    """The seeds of replicates 0..n-1: one 32-bit integer per child of the sweep's tree."""
    root = np.random.SeedSequence(entropy)
    return [int(child.generate_state(1, np.uint32)[0]) for child in root.spawn(n)]


def plan(problems: Sequence[str], optimizers: Sequence[tuple[str, dict]], params: Sequence[int],
         n_seeds: int, budget: int, *, entropy: int = ENTROPY,
         start: Sequence[float] | None = None, families: Sequence[str] = ("free",),
         cost_model: str = "counted", instances: bool = True,
         restarts: bool = True) -> Iterator[RunSpec]:
    """The product problems x optimizers x N x replicates, as run specs.

    Parameters
    ----------
    problems : sequence of str
    optimizers : sequence of (name, options) pairs
    params : sequence of int
        The values of N.
    n_seeds : int
        Replicates per (problem, optimizer, N).
    budget : int
    entropy : int
        Root of the seed tree.
    start : sequence of float, optional
        One start for every run (only sensible with a single N).
    families : sequence of str
        Search spaces, :mod:`arso_bench.family`; each is a column beside the optimizers.
    cost_model : {"counted", "measured"}
        How gradient and Hessian calls are charged (:mod:`arso_bench.harness.costs`); the
        measured rates are timed here, once per problem and N.
    instances : bool
        Each seed its own start (the protocol of record, default) instead of the common one;
        a ``start`` given replaces the instances.
    restarts : bool
        A method that stops early is restarted, in its budget, from its seed's next start
        (the protocol of record, default).

    Yields
    ------
    RunSpec
        Problems outermost, then replicates, then N, then optimizers: within a problem the
        first runs to finish cover every method and N.
    """
    from .costs import costs

    run_seeds = seeds(n_seeds, entropy)
    start = None if start is None else tuple(map(float, start))
    rates = {}
    if cost_model != "counted":
        from ..registry import get_problem

        rates = {(p, N): costs(cost_model, get_problem(p), int(N))
                 for p in problems for N in params}
    for problem, seed, N, (name, options), family in product(problems, run_seeds, params,
                                                              optimizers, families):
        yield RunSpec(problem, name, frozen_options(options), int(N), seed, int(budget), start,
                      family, rates.get((problem, N)), instances and start is None, restarts)


def plan_suite(suite, optimizers: Sequence[tuple[str, dict]], *, entropy: int = ENTROPY,
               n_seeds: int | None = None, families: Sequence[str] | None = None,
               cost_model: str = "counted", instances: bool = True,
               restarts: bool = True) -> Iterator[RunSpec]:
    """A suite's cells x optimizers x replicates, each run with the suite's budget at its N.

    Parameters
    ----------
    suite : arso_bench.suites.Suite
    optimizers : sequence of (name, options) pairs
    entropy : int
        Root of the seed tree; replicate i has the same seed in every cell, as in :func:`plan`.
    n_seeds : int, optional
        Replicates per cell instead of the suite's own number.
    families : sequence of str, optional
        As in :func:`plan`; by default the suite's own family at each N
        (``Suite.family_at``).
    cost_model, instances, restarts
        As in :func:`plan`.

    Yields
    ------
    RunSpec
        Replicates outermost, then cells in the suite's order, N, optimizers, families.
    """
    from .costs import costs

    run_seeds = seeds(n_seeds or suite.seeds, entropy)
    rates = {}
    if cost_model != "counted":
        from ..registry import get_problem

        rates = {(p, N): costs(cost_model, get_problem(p), int(N))
                 for p, Ns in suite.cells for N in Ns}
    for seed, (problem, Ns) in product(run_seeds, suite.cells):
        others = held_out(suite, problem) if suite.held_out else ()
        for N, (name, options) in product(Ns, optimizers):
            for family in families or [suite.family_at(N)]:
                yield RunSpec(problem, name, frozen_options(options), int(N), seed,
                              suite.budget(N), None, family, rates.get((problem, N)),
                              instances, restarts, others)


def held_out(suite, problem: str) -> tuple[str, ...]:
    """The suite's other instances of ``problem``'s system at its period, in suite order."""
    from ..registry import split_instance

    system, _, T = split_instance(problem)
    return tuple(i for i in suite.instances if i != problem
                 and split_instance(i)[0] == system and split_instance(i)[2] == T)
