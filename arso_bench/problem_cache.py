"""What is computed once per problem and process, kept on the problem.

A :class:`~arso_bench.problem.Problem` is frozen, but its grid, its validation, its symbolic
functions and its linearisation cost from milliseconds to minutes and are asked for many
times: each is computed by one function, on first use, into one field here. Fields that
hold an object of a higher layer are typed ``Any`` (the attributes below name the type),
since this module, below every layer that fills it, cannot import them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

# The symbolic functions of one problem are keyed by N, and those of the score also by the
# score's scale J_scale (as a tuple).
ScaleKey = tuple[int, tuple[float, ...]]


@dataclass(eq=False)
class ProblemCache:
    """One problem's cached values, each filled by the function named beside it.

    Attributes
    ----------
    grid : engine.simulation.Grid or None
        Inputs, reference, bounds and kernels (``engine.simulation.grid``).
    validation : engine.validate.Validation or None
        The rhs's evaluation paths checked (``engine.validate.validate``).
    compiled_error : float or None
        The compiled rhs's largest relative difference (``engine.validate.check_compiled``).
    J_scale : array (n,) or None
        Each state's signal, the score's unit (``scoring.J_scale``).
    J_functions : dict N -> casadi.Function
        ``engine.symbolic.J_function``.
    score_expressions : dict (N, scale) -> (casadi.SX, casadi.SX)
        The lambda symbol and the score in it (``engine.symbolic``).
    score_gradients, score_hessians : dict (N, scale) -> derivative function
        Compiled C or CasADi's Function (:func:`arso_bench.engine.symbolic.score_gradient`).
        ``engine.symbolic.score_gradient``, ``engine.symbolic.score_hessian``.
    at_period : dict T -> Problem
        The problem sampled at period T (``engine.evaluate.at_period``).
    jacobians, eigenvalues : array or None
        d rhs/dx along the reference and its eigenvalues (``linear.linearisation``).
    stability_screen : linear.screen.StabilityScreen or None
        ``linear.screen.stability_screen``.
    """

    grid: Any = None
    validation: Any = None
    compiled_error: float | None = None
    J_scale: np.ndarray | None = None
    J_functions: dict[int, Any] = field(default_factory=dict)
    score_expressions: dict[ScaleKey, tuple[Any, Any]] = field(default_factory=dict)
    score_gradients: dict[ScaleKey, Any] = field(default_factory=dict)
    score_hessians: dict[ScaleKey, Any] = field(default_factory=dict)
    at_period: dict[float, Any] = field(default_factory=dict)
    jacobians: np.ndarray | None = None
    eigenvalues: np.ndarray | None = None
    stability_screen: Any = None
