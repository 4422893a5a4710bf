"""Instances and restarts: each run its own seeded start, the same for every optimizer.

With one common start (1, 0, ..., 0) a deterministic method (Nelder-Mead, DIRECT-L,
sqpmethod, IPOPT) gives the same run on every seed, and a share of 5 runs is one run. Here
the start of instance ``seed`` (the protocol of record's default, ``run --start instances``)
is drawn from a stated distribution (ours): in the family's coordinates theta,

    theta = theta0 + SPREAD * z,   z ~ standard normal (dim,),

with theta0 the family's coordinates of the objective's default start (forward difference
embedded; the family's Adams-Bashforth P for ``order:P``), redrawn until the operator runs to
the end on the problem (a stable start). Where the default start itself diverges and no
draw within DRAWS of it runs (forward difference on a stiff system: dc-motor-stiff at N = 1,
spring-chain at N = 1 to 3), the spread doubles, DRAWS draws each, up to WIDEST, the
default box's half-width (ours): the starts are then the stable operators nearest the
default that the stream finds. A cell whose draws end at SPREAD gets the same starts as
before this rule. The stream is numpy's ``default_rng([seed, N, restart])``, so a start is
a function of (problem, variant, N, family, seed, restart) and of nothing else: every
optimizer of a cell starts instance ``seed`` at the same point.

Restart k >= 1 of a run (:mod:`arso_bench.harness.record`) starts at draw ``restart = k`` of
its seed: an independent start of the same distribution. Restart 0 of the free family is
the draw of the earlier ``--instances`` sweeps, whose stored starts so stay reproducible.
"""
from __future__ import annotations

import numpy as np

from ..family import Family

# Standard deviation of the perturbation in theta, draws per spread, and the widest spread
# before giving up (ours; WIDEST is Objective's default half-width).
SPREAD = 0.05
DRAWS = 1000
WIDEST = 5.0


def instance_start(problem, family: Family, seed: int, restart: int = 0) -> np.ndarray:
    """The lambdas (N,) of draw ``restart`` of instance ``seed``; a ValueError, in one line,
    if no stable start is found within DRAWS draws."""
    from ..engine.simulation import performance_index

    stream = [seed, family.N] + ([restart] if restart else [])
    rng = np.random.default_rng(stream)
    theta0 = family.theta(family.default_start())
    spread = SPREAD
    while spread <= WIDEST:
        for _ in range(DRAWS):
            start = family.lambdas(theta0 + spread * rng.standard_normal(family.dim))
            if np.all(np.isfinite(performance_index(problem, start))):
                return start
        spread *= 2
    raise ValueError(f"no stable instance start within {DRAWS} draws at each spread from "
                     f"{SPREAD} to {WIDEST} around the default start of {problem.name} at "
                     f"N = {family.N} ({family.name})")
