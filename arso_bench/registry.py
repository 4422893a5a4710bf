"""Problems, optimizers and suites by name: ``get_problem``, ``list_problems`` and their twins.

A problem instance is named ``NAME[:VARIANT][@T]``:

- ``VARIANT`` is one of the problem's named input histories, passed to its factory as
  ``input=VARIANT`` (``aircraft6:input2``), or ``random-SEED``, a seeded smooth random input
  scaled by the module's ``RANDOM_INPUT`` (:mod:`arso_bench.inputs`), e.g. ``cstr:random-3``,
  or ``scaled-SEED``, the default input scaled in amplitude and time by seeded factors;
- ``@T`` samples the instance at period T instead of the problem's own (``aircraft6@0.25``);
  T must divide the horizon, and the problem's published results (printed for its own T)
  are not attached to such an instance.

``fmu:PATH.fmu[:csv=FILE][:horizon=SECONDS][@T]`` is a problem built from an FMI 2.0
model-exchange FMU (:mod:`arso_bench.fmu`).
"""
from __future__ import annotations

import dataclasses
import sys

from .engine.simulation import grid
from .engine.validate import validate
from .inputs import SCALED, random_instance, scaled_instance, seed_of
from .optimizer import Optimizer
from .plugins import PluginError, optimizers, problems, suites
from .problem import Problem, ProblemError
from .suites import Suite

_problems: dict[str, Problem] = {}


def list_problems() -> list[str]:
    """Names of the installed problem plugins."""
    return problems.names()


def get_problem(name: str | Problem) -> Problem:
    """The problem registered as ``name`` (``"name:input"`` selects an input), one per process."""
    if isinstance(name, Problem):
        return name
    if name not in _problems:
        problem = _instance(name)
        grid(problem)  # a problem whose reference diverges is refused here, when it loads
        check = validate(problem)  # and one whose rhs cannot be traced says so, once
        if check.reason:
            print(f"arso-bench: warning: {check.reason}", file=sys.stderr)
        _problems[name] = problem
    return _problems[name]


def describe_problem(name: str) -> Problem:
    """The problem ``name`` as its plugin builds it, without the checks of :func:`get_problem`
    (its reference and its rhs on every path): enough to say what it is, as ``list`` does."""
    return _problems[name] if name in _problems else _instance(name)


def split_instance(name: str) -> tuple[str, str, float | None]:
    """``"NAME:VARIANT@T"`` -> (NAME, VARIANT or "", T or None); a malformed T is refused."""
    rest, at, period = name.partition("@")
    base, _, variant = rest.partition(":")
    if not at:
        return base, variant, None
    try:
        T = float(period)
    except ValueError:
        T = float("nan")
    if not T > 0 or T == float("inf"):
        raise PluginError(f"problem {name!r}: the period after '@' must be a positive number "
                          f"of seconds, got {period!r}")
    return base, variant, T


def _instance(name: str) -> Problem:
    base, variant, T = split_instance(name)
    if base == "fmu":
        try:
            from .fmu import fmu_problem  # its checks and period are its own (docs/fmu.md)

            return fmu_problem(variant, T)
        except (ValueError, ProblemError) as exc:
            raise PluginError(f"problem {name!r}: {exc}") from None
    factory = problems.load(base)
    try:
        seed, scaled = seed_of(variant), seed_of(variant, SCALED)
        if seed is not None:
            problem = random_instance(_call(factory, base, ""), seed,
                                      getattr(sys.modules.get(factory.__module__), "RANDOM_INPUT",
                                              None))
        elif scaled is not None:
            problem = scaled_instance(_call(factory, base, ""), scaled)
        else:
            problem = _call(factory, base, variant)
        if T is not None and T != problem.T:
            # The published numbers were printed for the problem's own period, not this one.
            problem = dataclasses.replace(problem.with_T(T), published=())
    except (ValueError, ProblemError) as exc:
        raise PluginError(f"problem {name!r}: {exc}") from None
    return problem


def _call(factory, base: str, variant: str) -> Problem:
    try:
        problem = factory(input=variant) if variant else factory()
    except TypeError as exc:
        if variant:
            raise PluginError(f"problem {base!r} has no input {variant!r}: {exc}") from None
        raise
    except LookupError as exc:
        # The contract asks for a ValueError naming the inputs; a KeyError is taken as the
        # same refusal, in one line.
        if variant:
            raise PluginError(f"problem {base!r} has no input {variant!r} (the plugin raised "
                              f"{type(exc).__name__}: {exc})") from None
        raise
    if not isinstance(problem, Problem):
        raise PluginError(f"problem plugin {base!r} returned {type(problem).__name__}, "
                          "not a Problem")
    return problem


def list_optimizers() -> list[str]:
    """Names of the installed optimizer plugins."""
    return optimizers.names()


def get_optimizer(name, **options):
    """A configured optimizer: by registered name, or an Optimizer instance passed through."""
    if isinstance(name, Optimizer):
        if options:
            raise ValueError("options go with an optimizer name, not an instance")
        return name
    target = optimizers.load(name)
    optimizer = target(**options)
    if not isinstance(optimizer, Optimizer):
        raise PluginError(f"optimizer plugin {name!r} returned {type(optimizer).__name__}, "
                          "not an Optimizer")
    return optimizer


def list_suites() -> list[str]:
    """Names of the installed suite plugins."""
    return suites.names()


def get_suite(name: str):
    """The suite registered as ``name``."""
    suite = suites.load(name)()
    if not isinstance(suite, Suite):
        raise PluginError(f"suite plugin {name!r} returned {type(suite).__name__}, not a Suite")
    return suite
