"""CMA-ES, Hansen's ``cma`` package, on the shared score, optionally with IPOP or BIPOP restarts."""
from __future__ import annotations

import numpy as np

from arso_bench.scoring import score
from arso_bench.optimizer import Optimizer, OptionError, Termination

from .penalty import finite

RESTARTS = ("none", "ipop", "bipop")


class CMAES(Optimizer):
    """Covariance matrix adaptation evolution strategy (``cma.fmin2``) from the common start.

    Each generation is evaluated as one ``objective.batch``, so a population costs exactly
    its size. An aborted trial reaches CMA-ES as the finite PENALTY
    (:mod:`optimizers.penalty`); CMA-ES uses only the ranks of the values, so this changes
    nothing but that no inf passes through ``cma``'s statistics. The box is
    ``objective.bounds``, through ``cma``'s boundary transformation.

    Defaults: the population size and every other strategy parameter are ``cma``'s, i.e.
    Hansen's recommendations (population 4 + floor(3 ln N), tutorial [1]_ Table 1).
    ``sigma0 = 0.1`` is ours, by the tutorial's rule that the optimum should lie within
    x0 +- 3 sigma0 [1]_ (sec. B.1, "x0 and sigma0"): Adams-Bashforth 2 lies 0.5 from the
    start in each coordinate, and the stable set around the start is a narrow valley, so a
    sigma0 of a quarter of the box (the tutorial's rule without prior knowledge) would spend
    most trials outside it. ``restarts = "ipop"`` restarts with a doubled population when a
    run stops [2]_, ``"bipop"`` alternates large and small populations [3]_, up to
    ``max_restarts`` times (9, as in [2]_); ``"none"`` is a single run.

    References
    ----------
    .. [1] N. Hansen, "The CMA evolution strategy: a tutorial", arXiv:1604.00772, 2016.
    .. [2] A. Auger and N. Hansen, "A restart CMA evolution strategy with increasing
       population size", IEEE CEC 2005.
    .. [3] N. Hansen, "Benchmarking a BI-population CMA-ES on the BBOB-2009 function
       testbed", GECCO 2009 workshop.
    """

    name = "cma-es"
    summary = "CMA-ES, IPOP/BIPOP restarts optional (Hansen's cma)"
    defaults = dict(sigma0=0.1, restarts="none", max_restarts=9)

    def __init__(self, **options):
        super().__init__(**options)
        if self.options["restarts"] not in RESTARTS:
            raise OptionError(f"cma-es: option 'restarts' must be one of "
                              f"{', '.join(RESTARTS)}, got {self.options['restarts']!r}")

    def _run(self, objective, start, rng):
        import cma

        o = self.options
        lo, hi = objective.bounds[:, 0], objective.bounds[:, 1]
        options = {"bounds": [list(lo), list(hi)], "seed": int(rng.integers(1, 2**31)),
                   "verbose": -9, "verb_log": 0, "verb_disp": 0, "maxfevals": np.inf}

        def generation(X):
            return [finite(s) for s in score(objective.batch(np.array(X)), objective.scale)]

        _, es = cma.fmin2(None, np.clip(start, lo, hi), o["sigma0"], options,
                          parallel_objective=generation, bipop=o["restarts"] == "bipop",
                          restarts=0 if o["restarts"] == "none" else o["max_restarts"])
        raise Termination("cma stop: " + ", ".join(f"{k}={v}" for k, v in es.stop().items()))
