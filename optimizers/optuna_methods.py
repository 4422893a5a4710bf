"""Two of Optuna's samplers as rival plugins, through its ask-and-tell interface [1]_.

- ``optuna-tpe``: TPESampler, the tree-structured Parzen estimator [2]_ [3]_, Optuna's
  default sampler for one objective.
- ``optuna-cmaes``: CmaEsSampler, CMA-ES from the ``cmaes`` package [4]_.

What both share:

- Every setting of the sampler is Optuna's default, and one choice is ours: the common
  start is the first trial (``study.enqueue_trial``), as the other methods start from it.
  CmaEsSampler's own initial mean and step stay Optuna's defaults, the centre of the box and
  a sixth of its narrowest side (its ``x0`` and ``sigma0`` arguments are deprecated since
  Optuna 4.9, with a FutureWarning).
- The search space: one ``FloatDistribution`` per parameter on ``objective.bounds``
  (``needs_bounds``); each trial is ``study.ask`` with these distributions, evaluated, and
  answered with ``study.tell``.
- Seeding: the sampler's ``seed``, drawn from the run's generator.
- The budget: one trial, one evaluation; the objective raises BudgetExhausted, which
  passes through (the last trial is left running, unseen). CmaEsSampler's study never
  stops by itself. A TPE study ends after 1,000 trials, the top of the budget Optuna's
  documentation recommends for TPESampler ("Recommended budgets (#trials)": 100-1000,
  against 1000-10000 for CmaEsSampler) [5]_; the sweep then restarts it from the next
  start with a fresh study, as it restarts every method that stops within its budget.
  Ours, and why: TPE's own work per trial grows with the trials its study holds
  (O(d n log n)), so one study of 10,000 trials costs minutes of CPU per run where ten of
  1,000 cost seconds, and the documentation does not ask for more than 1,000.
- An aborted trial is told as ``TrialState.PRUNED``, Optuna's state for a trial that was
  stopped early because it was not promising, which is what the abort bounds do to the
  simulation. TPE ranks pruned trials after every completed one, so it models them as the
  worst (``_split_trials`` in ``samplers/_tpe/sampler.py``); CmaEsSampler leaves them out
  (``consider_pruned_trials`` is off by default) and samples again, so every generation
  it tells ``cmaes`` is of trials that ran, and no inf reaches ``cmaes``. Not FAIL: TPE
  ignores failed trials altogether, and would keep sampling where the simulation diverges
  (95 % of the default box on aircraft6 at N = 2). Not a completed trial with the value
  +inf either: Optuna accepts it, but CmaEsSampler would pass it on to ``cmaes``.
- Optuna logs every trial at INFO; the run sets its verbosity to WARNING, as Optuna's
  documentation shows [1]_, and restores it after.

References
----------
.. [1] T. Akiba, S. Sano, T. Yanase, T. Ohta and M. Koyama, "Optuna: a next-generation
   hyperparameter optimization framework", KDD 2019; documentation, tutorial "Ask-and-Tell
   Interface", https://optuna.readthedocs.io/en/stable/tutorial/20_recipes/009_ask_and_tell.html
.. [2] J. Bergstra, R. Bardenet, Y. Bengio and B. Kegl, "Algorithms for hyper-parameter
   optimization", NeurIPS 2011.
.. [3] S. Watanabe, "Tree-structured Parzen estimator: understanding its algorithm
   components and their roles for better empirical performance", arXiv:2304.11127, 2023.
.. [4] M. Nomura and M. Shibata, "cmaes: a simple yet practical Python library for CMA-ES",
   arXiv:2402.01373, 2024; N. Hansen, "The CMA evolution strategy: a tutorial",
   arXiv:1604.00772, 2016.
.. [5] Optuna documentation, ``optuna.samplers`` reference, the table of samplers (rows
   "Time complexity (per trial)" and "Recommended budgets (#trials)"), from v3.0,
   https://optuna.readthedocs.io/en/v3.0.5/reference/samplers/index.html
"""
from __future__ import annotations

from contextlib import contextmanager
from arso_bench.optimizer import Optimizer

from .extra import require

# CmaEsSampler imports cmaes only when it samples: both are checked when the plugin loads.
require("peers", "optuna", "cmaes")


@contextmanager
def _quiet():
    """Optuna's logging at WARNING within the block, as it was after it."""
    import optuna

    before = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        yield
    finally:
        optuna.logging.set_verbosity(before)


class OptunaOptimizer(Optimizer):
    """Common behaviour of the Optuna plugins; ``_sampler`` builds the sampler."""

    needs_bounds = True
    trials_per_study: int | None = None  # None: the study runs until the budget

    def _sampler(self, seed: int):
        raise NotImplementedError

    def _run(self, objective, start, rng):
        import numpy as np
        import optuna
        from optuna.distributions import FloatDistribution
        from optuna.trial import TrialState

        lo, hi = objective.bounds[:, 0], objective.bounds[:, 1]
        names = [f"theta{i}" for i in range(objective.dim)]
        space = {n: FloatDistribution(float(a), float(b)) for n, a, b in zip(names, lo, hi)}
        x0 = dict(zip(names, map(float, np.clip(start, lo, hi))))
        with _quiet():
            study = optuna.create_study(sampler=self._sampler(int(rng.integers(2**31))))
            study.enqueue_trial(x0)
            while self.trials_per_study is None or len(study.trials) < self.trials_per_study:
                trial = study.ask(space)
                value = objective.score([trial.params[n] for n in names])
                if value < float("inf"):
                    study.tell(trial, value)
                else:
                    study.tell(trial, state=TrialState.PRUNED)


class TPE(OptunaOptimizer):
    """Optuna's TPESampler with its defaults; see the module docstring."""

    name = "optuna-tpe"
    summary = "tree-structured Parzen estimator (Bergstra et al. 2011), Optuna"
    trials_per_study = 1000

    def _sampler(self, seed):
        from optuna.samplers import TPESampler

        return TPESampler(seed=seed)


class CmaEs(OptunaOptimizer):
    """Optuna's CmaEsSampler with its defaults; see the module docstring."""

    name = "optuna-cmaes"
    summary = "CMA-ES (Hansen 2016) of the cmaes package, Optuna"

    def _sampler(self, seed):
        from optuna.samplers import CmaEsSampler

        return CmaEsSampler(seed=seed)

