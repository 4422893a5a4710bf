"""The built-in suites: ``paper``, ``standard``, ``standard-quick`` and ``hard``.

- ``paper``: aircraft6 at N = 1 to 4 and aircraft12 at N = 1 and 2, the cells of the paper's
  Tables 1a and 2a, 30,000 evaluations per run (the paper's 30,000 perturbations), 15 seeds.
- ``standard``: every built-in system but the worked example (oscillator), each under its
  named "input1" and two seeded random inputs, and under "input1" at half and twice its own
  T (the T sweep), N = 1 to 8, budget 100 N, 15 seeds.
- ``standard-quick``: the same systems under "input1" only, N = 1, 2, 4 and 8, budget 100 N,
  15 seeds: a check that the whole suite runs, in minutes.
- ``hard``: the six hard cases (stiff, a hard stop, a flexible mode at zeta 0.01, 32 states,
  chaos, a held closed loop), each at half, one and two times its own T, N = 1 to 4, budget
  200 N, 15 seeds. ``speed-loop`` is left out at 2T: its input steps at odd multiples of T,
  which that grid would miss (the instance is refused).

``standard``, ``standard-quick`` and ``hard`` search the consistent family (sum lambda = 1,
the operators a simulator can use; free at N = 1, where it leaves nothing to search);
``paper`` searches the paper's free lambdas. ``run --family`` replaces a suite's family.
``standard`` judges every run's final operator on its system's two other inputs as well
(tuned on one, judged on the others: the report's "Held-out inputs").

The instances, families and budget rules are ours: 100 N for ``standard`` (a few hundred
evaluations, what a model's tuning may cost beside its simulation) and 200 N for ``hard``,
whose N go only to 4 and whose trials abort more often. 15 seeds, each its own start under
the protocol of record (:mod:`arso_bench.harness.instances`), as COCO's 15 instances per
function.
"""
from __future__ import annotations

from arso_bench.registry import describe_problem
from arso_bench.suites import Suite

SYSTEMS = ("aircraft6", "aircraft12", "vanderpol", "vanderpol-stiff", "cartpole",
           "twolink-arm", "smib", "cstr", "dc-motor")
INSTANCES = ("input1", "random-1", "random-2")
# The T sweep of ``standard``, factors of each system's own T, on input1 (ours: a frame rate
# halved or doubled, as a simulator's would be).
PERIOD_FACTORS = (0.5, 2.0)
HARD = ("dc-motor-stiff", "hard-stop", "two-mass", "spring-chain", "lorenz", "speed-loop")


def paper() -> Suite:
    return Suite("paper", (("aircraft6", range(1, 5)), ("aircraft12", (1, 2))), fixed=30000,
                 seeds=15, summary="aircraft6 N = 1-4 and aircraft12 N = 1-2 as the paper ran "
                                  "them, 30,000 evaluations per run")


def standard() -> Suite:
    cells = tuple((f"{name}:{inst}", range(1, 9)) for name in SYSTEMS for inst in INSTANCES)
    sweep = tuple((f"{name}:input1@{factor * describe_problem(name).T:g}", range(1, 9))
                  for name in SYSTEMS for factor in PERIOD_FACTORS)
    return Suite("standard", cells + sweep, per_N=100, seeds=15, family="consistent",
                 held_out=True,
                 summary=f"{len(SYSTEMS)} systems x {len(INSTANCES)} inputs, and input1 at T/2 "
                         "and 2T, N = 1-8, budget 100 N, 15 seeds, consistent family, judged "
                         "on held-out inputs")


def standard_quick() -> Suite:
    cells = tuple((f"{name}:input1", (1, 2, 4, 8)) for name in SYSTEMS)
    return Suite("standard-quick", cells, per_N=100, seeds=15, family="consistent",
                 summary=f"{len(SYSTEMS)} systems, input1, N = 1, 2, 4, 8, budget 100 N, "
                         "15 seeds, consistent family")


def hard() -> Suite:
    cells = []
    for name in HARD:
        T = describe_problem(name).T
        periods = (T / 2, T) if name == "speed-loop" else (T / 2, T, 2 * T)
        cells += [(name if t == T else f"{name}@{t:g}", range(1, 5)) for t in periods]
    return Suite("hard", tuple(cells), per_N=200, seeds=15, family="consistent",
                 summary=f"{len(HARD)} hard cases at T/2, T and 2T, N = 1-4, budget 200 N, "
                         "15 seeds, consistent family")
