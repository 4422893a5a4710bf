"""ARSO, the adaptive random search of Beale & Cook (1978), equation by equation."""
from __future__ import annotations

import numpy as np

from arso_bench.scoring import dominates, score
from arso_bench.optimizer import OptionError, Optimizer

# Eq. (8): m = l(j)/2 + l(j-1)/4 + l(j-2)/8 + l(j-3)/16 + l(j-4)/16, history newest first.
WEIGHTS = np.array([1 / 2, 1 / 4, 1 / 8, 1 / 16, 1 / 16])
SQRT3 = np.sqrt(3.0)
# Trials drawn at once: few right after a success, when the next may succeed soon, doubling
# up to BATCH_MAX while failures go on, so that speculative work stays below about half.
BATCH_MIN, BATCH_MAX = 4, 1024


class ARSO(Optimizer):
    """Adaptive random search optimization (ARSO) on the vector index J.

    The paper's parts (Sec. III):

    - Eq. (5): the candidate is ``lambda* + dlambda``, lambda* the best to date.
    - Eq. (6): ``dlambda_i = mu_i + sqrt(3 sigma_i^2) (2 RND - 1)``, a fresh uniform RND per
      parameter.
    - A trial succeeds iff J dominates J* (every J_i <= J*_i, one strictly,
      :func:`arso_bench.scoring.dominates`). An aborted trial (J = +inf) is a failure; a failure
      changes nothing. (By the same rule any finite trial beats an aborted start.)
    - Eqs. (7), (8): after a success the last five best-to-date points l(j), ..., l(j-4),
      newest first, give ``mu = lambda* - (l(j)/2 + l(j-1)/4 + l(j-2)/8 + l(j-3)/16 +
      l(j-4)/16)``.
    - Eq. (9): ``sigma^2 = (mu - l(j-1) + l(j))^2 / 3``, so that the lower end of the uniform
      is the step back to the previous best.
    - After many consecutive failures mu and sigma are set to deterministic values; after
      more, the search stops or restarts.

    Ours (the paper gives no numbers for these):

    - Before five successes exist, the missing history slots hold the start point, so the
      first success gives ``mu = (l(j) - start) / 2``.
    - ``mu0 = 0``, ``sigma0 = 0.1``: the initial mean and standard deviation, every
      parameter.
    - ``R = 100``: after R consecutive failures, ``mu = 0`` and ``sigma = sigma_reset = 0.1``
      (the initial exploration again); the history is kept.
    - ``F = 100000``: after F consecutive failures the search stops (``restart = "stop"``)
      or restarts from a point drawn uniformly in ``objective.bounds`` with the initial mu,
      sigma and history (``restart = "random"``); the objective keeps the overall best. F is
      large because in a narrow valley, such as the one along lambda_0 + lambda_1 = 1 of the
      aircraft problems, successes come thousands of trials apart (docs/design.md); a
      small F ends the search on the valley floor, far from its optimum.
    - ``sigma_floor = 0``: no floor. A floor s > 0 keeps every sigma_i >= s after Eq. (9)
      and changes the behaviour near convergence, so it is off unless asked for.
    - ``rule = "vector"`` is the paper's; ``rule = "score"`` accepts iff the shared scalar
      score decreases, to measure what the vector rule does.

    References
    ----------
    .. [1] G. O. Beale and G. Cook, "Optimal Digital Simulation of Aircraft via Random Search
       Techniques", J. Aircraft 15(4), 1978, Sec. III, Eqs. (5)-(9).
    """

    name = "arso"
    vector_valued = True
    summary = "adaptive random search on the vector index (Beale & Cook 1978)"
    defaults = dict(mu0=0.0, sigma0=0.1, R=100, F=100000, sigma_reset=0.1, sigma_floor=0.0,
                    restart="stop", rule="vector")

    def __init__(self, **options):
        super().__init__(**options)
        o = self.options
        if o["restart"] not in ("stop", "random"):
            raise OptionError(f"arso: restart must be 'stop' or 'random', got {o['restart']!r}")
        if o["rule"] not in ("vector", "score"):
            raise OptionError(f"arso: rule must be 'vector' or 'score', got {o['rule']!r}")
        if not 0 < o["R"] <= o["F"]:
            raise OptionError(f"arso: need 0 < R <= F, got R={o['R']}, F={o['F']}")
        # The objective keeps its best by the same rule the search accepts by.
        self.vector_valued = o["rule"] == "vector"

    def _run(self, objective, start, rng):
        o = self.options
        R, F, N = o["R"], o["F"], start.size
        lo, hi = objective.bounds[:, 0], objective.bounds[:, 1]
        floor = SQRT3 * o["sigma_floor"]
        by_vector = o["rule"] == "vector"
        lam = start
        while True:
            best, J_best = lam, objective.vector(lam)
            s_best = score(J_best, objective.scale)
            history = np.tile(best, (5, 1))
            # Eqs. (5), (6) as center + width * (2 RND - 1): center = lambda* + mu and
            # width = sqrt(3 sigma^2), updated only when mu or sigma change.
            center = best + o["mu0"]
            width = np.full(N, SQRT3 * o["sigma0"])
            failures, size = 0, BATCH_MIN
            while failures < F:
                # Failures change nothing until the R-th (the reset) and the F-th (the end),
                # so the trials up to the next of those are i.i.d.: draw them at once and let
                # the objective charge only those up to the first success.
                k = min(size, (R if failures < R else F) - failures)
                trials = center + width * (2.0 * rng.random((k, N)) - 1.0)
                if by_vector:
                    J = objective.batch(trials, stop=lambda J: (J < np.inf).all(axis=1)
                                        & (J <= J_best).all(axis=1) & (J < J_best).any(axis=1))
                    success = dominates(J[-1], J_best)
                else:
                    J = objective.batch(trials, stop=lambda J: score(J, objective.scale) < s_best)
                    success = score(J[-1], objective.scale) < s_best
                if success:
                    best, J_best, failures, size = trials[len(J) - 1], J[-1], 0, BATCH_MIN
                    s_best = score(J_best, objective.scale)
                    history = np.vstack((best, history[:-1]))
                    mu = best - WEIGHTS @ history
                    center = best + mu
                    width = np.maximum(np.abs(mu - history[1] + history[0]), floor)
                    continue
                failures += len(J)
                size = min(2 * size, BATCH_MAX)
                if failures == R:
                    center, width = best, np.full(N, SQRT3 * o["sigma_reset"])
            if o["restart"] == "stop":
                return best
            lam = lo + (hi - lo) * rng.random(N)
