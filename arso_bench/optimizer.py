"""The optimizer contract: keyword-only options, capability flags, one template, one hook.

Implementer contract (what a plugin, built-in or third-party, does):

1. Subclass :class:`Optimizer`; set ``name`` (stable kebab-case) and the capability flags
   ``vector_valued`` (judges trials by the paper's dominance rule on J), ``uses_gradient``
   (calls ``score_and_gradient``) and ``needs_bounds`` (searches the box ``objective.bounds``).
2. Declare every option with its default in ``defaults``; the constructor rejects unknown
   ones, naming the valid ones, and coerces values to the default's type. The options in
   ``UNIVERSAL_OPTIONS`` are accepted by every optimizer and handled by this base class
   (they are attributes, not entries of ``self.options``): ``screen_unstable`` makes
   ``objective`` reject candidates predicted unstable before simulating them (a heuristic,
   :mod:`arso_bench.linear.screen`: it also rejects candidates that would run).
3. Implement ``_run(self, objective, start, rng)``: search through ``objective`` only
   (``vector``, ``score``, ``batch``, ``score_and_gradient``), draw randomness only from
   ``rng`` (a numpy Generator; seed other libraries from it), and return normally when the
   method stops by itself. Running out of budget raises BudgetExhausted inside the objective,
   which ``minimize`` catches: do not catch it.
4. Optionally end with ``raise Termination(reason, answer)`` when the method stops by itself,
   ``reason`` being the solver's own message (scipy's ``res.message``, NLopt's result code):
   the Result's ``message`` then says why the run ended, which a comparison needs to tell a
   converged method from one that gave up. Or return the lambdas the method considers its answer; they must be the
   objective's best so far or one of the last ``arso_bench.objective.RECENT`` candidates
   it answered (checked in memory that does not grow with the budget), or the result is
   marked as an error. The result reports the objective's best.
5. Register the class under ``[project.entry-points."arso_bench.optimizers"]``.

``minimize`` does timing, budget handling, error containment and builds the Result.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from .engine.validate import check_compiled, require_symbolic
from .objective import BudgetExhausted, Objective, TracePoint


# Options every optimizer takes, with their defaults; the base class acts on them.
UNIVERSAL_OPTIONS: dict[str, Any] = {"screen_unstable": False}


class Termination(Exception):
    """Raised by ``_run`` to end the run by itself, with the method's reason for stopping.

    The run's status is "done" (or "budget" if the budget happened to be spent too), its
    message ``reason``; ``answer``, if given, is the method's answer, checked as a returned
    one is.
    """

    def __init__(self, reason: str, answer=None):
        super().__init__(reason)
        self.answer = answer


class OptionError(ValueError):
    """An unknown option, or a value of the wrong type; the message names the valid ones."""


@dataclass(frozen=True)
class Result:
    """The outcome of one optimisation run.

    ``status`` is ``"budget"`` (budget spent), ``"done"`` (the method stopped by itself) or
    ``"error"`` (the method raised; ``message`` holds the exception class and text). A run
    that is done says in ``message`` why the method stopped, if it said (:class:`Termination`).
    ``success`` is True unless the status is ``"error"`` or no trial ran to the end (every
    trial aborted: ``score`` is +inf). With the stability screen on, ``screened`` candidates
    were rejected unseen, of which ``screened_run`` would have run to the end and
    ``screened_better`` would have improved the best so far (exact counts, see
    :class:`~arso_bench.objective.Objective`); ``audit_cpu_seconds`` is the CPU time of that
    count, excluded from ``wall_seconds`` with its wall time.
    """

    lambdas: tuple[float, ...] | None
    J: tuple[float, ...] | None
    score: float
    evaluations: int
    gradient_evaluations: int
    wall_seconds: float
    status: str
    message: str = ""
    screened: int = 0
    screened_run: int = 0
    screened_better: int = 0
    audit_cpu_seconds: float = 0.0
    trace: list[TracePoint] = field(default_factory=list, repr=False)

    @property
    def success(self) -> bool:
        return self.status != "error" and self.score < float("inf")


def coerce(name: str, value: Any, default: Any) -> Any:
    """An option value converted to the type of its default (strings from the CLI)."""
    if default is None or isinstance(value, type(default)) and not isinstance(value, str):
        return value
    kind = type(default)
    try:
        if kind is bool:
            if isinstance(value, str):
                if value.lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(value)
                return value.lower() in ("true", "1", "yes")
            return bool(value)
        if kind is int:
            if isinstance(value, float) and not value.is_integer():
                raise ValueError(value)
            return int(value)
        return kind(value)
    except (TypeError, ValueError):
        raise OptionError(f"option {name!r} takes a {kind.__name__}, got {value!r}") from None


class Optimizer:
    """Base class of every optimizer plugin (see the module docstring for the contract)."""

    name: ClassVar[str] = ""
    vector_valued: ClassVar[bool] = False
    uses_gradient: ClassVar[bool] = False
    needs_bounds: ClassVar[bool] = False
    defaults: ClassVar[dict[str, Any]] = {}
    summary: ClassVar[str] = ""

    def __init__(self, **options):
        unknown = sorted(set(options) - set(self.defaults) - set(UNIVERSAL_OPTIONS))
        if unknown:
            valid = ", ".join(sorted({**self.defaults, **UNIVERSAL_OPTIONS}))
            raise OptionError(f"{self.name}: unknown option {', '.join(map(repr, unknown))}; "
                              f"valid options: {valid}")
        self.options = {k: coerce(k, options.get(k, d), d) for k, d in self.defaults.items()}
        self.screen_unstable = coerce("screen_unstable", options.get("screen_unstable", False),
                                      False)

    def __repr__(self):
        shown = {**self.options, **({"screen_unstable": True} if self.screen_unstable else {})}
        return f"{type(self).__name__}({', '.join(f'{k}={v!r}' for k, v in shown.items())})"

    def objective(self, problem, n_params: int, *, budget: int, bounds=None,
                  start=None, family=None) -> Objective:
        """An objective configured for this method (vector rule if it is vector-valued,
        stability screen if ``screen_unstable``, with a warning if the screen rejects the
        start) over ``family`` (default free); a ProblemError if the compiled rhs disagrees
        with the Python one, or for a gradient method on a problem whose rhs cannot be traced
        symbolically."""
        check_compiled(problem)
        if self.uses_gradient:
            require_symbolic(problem, f"{self.name} (exact gradients)")
        objective = Objective(problem, n_params, budget=budget, bounds=bounds, start=start,
                              vector_rule=self.vector_valued, screen=self.screen_unstable,
                              family=family)
        start_lambdas = objective.family.lambdas(objective.start)
        if self.screen_unstable and objective._screen(start_lambdas):
            warnings.warn(f"{problem.name}: the stability screen rejects the start "
                          f"{tuple(map(float, start_lambdas))}, which it predicts unstable "
                          "(a frozen-time linear heuristic: the start may well run); the "
                          "search starts from an aborted trial", stacklevel=2)
        return objective

    def minimize(self, objective: Objective, start=None, rng=None) -> Result:
        """Run the method on ``objective`` from ``start`` (default ``objective.start``)."""
        start = objective.start if start is None else np.asarray(start, float).reshape(-1)
        rng = np.random.default_rng(rng)
        t0 = time.perf_counter()
        status, message = "done", ""
        try:
            try:
                answer = self._run(objective, start.copy(), rng)
            except Termination as end:
                answer, message = end.answer, str(end)
            if answer is not None and not objective.was_evaluated(answer):
                status, message = "error", "the method reported lambdas it never evaluated"
        except BudgetExhausted:
            status = "budget"
        except Exception as exc:  # a plugin's fault is contained and recorded, by class
            status, message = "error", f"{type(exc).__name__}: {exc}"
        if status == "done" and objective.exhausted:
            status = "budget"
        seconds = time.perf_counter() - t0 - objective.audit_seconds
        best = objective.best_lambdas
        return Result(
            lambdas=None if best is None else tuple(map(float, best)),
            J=None if best is None else tuple(map(float, objective.best_J)),
            score=float(objective.best_score) if best is not None else float("inf"),
            evaluations=objective.evaluations,
            gradient_evaluations=objective.gradient_evaluations,
            wall_seconds=seconds, status=status, message=message,
            screened=objective.screened, screened_run=objective.screened_run,
            screened_better=objective.screened_better,
            audit_cpu_seconds=objective.audit_cpu_seconds, trace=list(objective.trace))

    def _run(self, objective: Objective, start: np.ndarray, rng: np.random.Generator):
        raise NotImplementedError

