"""arso-bench: tune explicit integration operators for real-time simulation, and compare the
search methods that tune them (after Beale & Cook, J. Aircraft 15, 1978).

The public API, everything a script, a notebook or a plugin needs; the rest of the package is
reached through the command line (``python -m arso_bench``) or its own modules.

Describing a system (plugins write these)
    Problem, State, Published, ProblemError
    RandomInput -- the scale of a problem's seeded random inputs
    Suite -- a named set of problem instances, N range and budget rule

Operators and their families
    Operator, OPERATORS, get_operator, adams_bashforth
    Family, get_family -- free, consistent or order:P search spaces

Evaluating an operator
    performance_index -- the vector index J against the RK4 reference
    simulate, reference -- the discrete run and the reference it is judged by
    score, dominates, J_scale -- the shared scalar score and the paper's vector rule

Tuning
    optimize -- one optimisation run, problem and optimizer by name or as objects
    Objective, TracePoint, BudgetExhausted -- the only door to the simulation
    Optimizer, Result, Termination, OptionError -- the optimizer plugin contract

Plugins by name
    get_problem, list_problems, get_optimizer, list_optimizers, get_suite, list_suites

Layers, lowest first (each imports only from those below it; ``pyproject.toml``'s
import-linter contracts enforce it): the model (``problem_cache``, ``problem``,
``operators``, ``family``, ``inputs``, ``suites``, ``plugins``, ``version``) -> ``engine``
-> ``scoring`` -> ``linear`` -> ``objective`` -> ``optimizer`` -> ``registry`` -> ``api``
-> ``analysis`` | ``harness`` -> ``export`` -> ``report`` -> ``formats`` -> ``cli``.
"""
from .api import optimize, performance_index, reference, simulate
from .family import Family, get_family
from .inputs import RandomInput
from .objective import BudgetExhausted, Objective, TracePoint
from .operators import OPERATORS, Operator, adams_bashforth, get_operator
from .optimizer import OptionError, Optimizer, Result, Termination
from .problem import Problem, ProblemError, Published, State
from .registry import (get_optimizer, get_problem, get_suite, list_optimizers, list_problems,
                       list_suites)
from .scoring import J_scale, dominates, score
from .suites import Suite
from .version import __version__

__all__ = [
    "Problem", "State", "Published", "ProblemError", "RandomInput", "Suite",
    "Operator", "OPERATORS", "get_operator", "adams_bashforth", "Family", "get_family",
    "performance_index", "simulate", "reference", "score", "dominates", "J_scale",
    "optimize", "Objective", "TracePoint", "BudgetExhausted",
    "Optimizer", "Result", "Termination", "OptionError",
    "get_problem", "list_problems", "get_optimizer", "list_optimizers", "get_suite",
    "list_suites", "__version__",
]
