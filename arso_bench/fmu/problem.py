"""The problem ``fmu:PATH.fmu[:csv=FILE][:horizon=SECONDS][@T]`` built from an FMU.

- States: the FMU's continuous states (``ModelStructure/Derivatives``), named and with units
  as the model description gives them; a state's ``min`` and ``max``, where given, are its
  abort bounds (ours). x0: the states after the FMU's initialisation from its start values
  (:class:`.instance.Instance`). A state's ``nominal`` is kept in the summary only: the
  score is scale-free already (each J_i is divided by the state's own signal, see
  :mod:`arso_bench.scoring`), so no state scale enters it.
- Inputs: the real variables of causality "input", held at their start values, or read from
  ``csv=FILE`` (:mod:`.held`), held over each period. A model with no input gets one
  placeholder input, ``none``, held at 0 and unused, since a problem has at least one (ours).
- T: ``@T`` if given (the registry's period syntax), else the DefaultExperiment's
  ``stepSize``; the horizon: ``horizon=SECONDS`` if given, else ``stopTime - startTime``.
  Where neither gives a value the problem is refused, naming the option to add.
- The RK4 reference runs on the same rhs, the FMU's C code, at T / 10 (the project's
  default, after the paper's T / 10).

One FMU file is loaded once per process and path: its one FMI instance serves all its
problems.
"""
from __future__ import annotations

import math
import os

from ..problem import Problem, ProblemError, State, periods
from .description import Description, describe
from .held import read_held
from .instance import Instance

PLACEHOLDER = "none"
_loaded: dict[tuple, tuple[Description, Instance]] = {}


def fmu_problem(spec: str, T: float | None = None) -> Problem:
    """The problem of the FMU named by ``spec``, ``PATH[:csv=FILE][:horizon=SECONDS]``.

    Parameters
    ----------
    spec : str
        What follows ``fmu:`` in the problem's name, before any ``@T``.
    T : float or None
        The period from ``@T``; None for the DefaultExperiment's ``stepSize``.
    """
    path, options = _options(spec)
    description, instance = _load(path)
    d = description
    if T is None:
        if d.step_size is None:
            raise ProblemError(f"{path} gives no DefaultExperiment stepSize: name the "
                               f"period, fmu:{spec}@T")
        T = d.step_size
    if "horizon" in options:
        horizon = _seconds(options["horizon"], "horizon")
    elif d.stop_time is not None:
        horizon = d.stop_time - d.start_time
    else:
        raise ProblemError(f"{path} gives no DefaultExperiment stopTime: name the run's "
                           f"length, fmu:{spec}:horizon=SECONDS")
    for what, value in (("the period T", T), ("the horizon", horizon)):
        if not (math.isfinite(value) and value > 0):
            raise ProblemError(f"{path}: {what} must be positive, got {value:g} s")
    M = periods(f"fmu:{spec}", T, horizon)  # before the CSV, which needs M rows
    names = tuple(v.name for v in d.inputs) or (PLACEHOLDER,)
    if "csv" in options:
        if not d.inputs:
            raise ProblemError(f"{path} has no real inputs for csv= to give")
        control, jumps = read_held(options["csv"], names, T, M)
    else:
        u = tuple(v.start for v in d.inputs) or (0.0,)
        control, jumps = (lambda t: u), ()
    states = tuple(State(v.name, v.unit, v.bound) for v in d.states)
    nominal = ", ".join(f"{v.name} {v.nominal:g}" for v in d.states)
    return Problem(
        name=f"fmu:{spec}", states=states, rhs=instance.rhs, control=control,
        x0=instance.x0, T=T, horizon=horizon, ref_substeps=10, inputs=names,
        summary=f"FMU {d.model.modelName} ({d.path.name}), nominal {nominal}",
        citation=str(d.path), variant=options.get("csv", "start values"), jumps=jumps)


def _options(spec: str) -> tuple[str, dict[str, str]]:
    path, *items = spec.split(":")
    if not path:
        raise ProblemError("name the file, fmu:PATH.fmu")
    options = {}
    for item in items:
        key, eq, value = item.partition("=")
        if key not in ("csv", "horizon") or not eq or not value:
            raise ProblemError(f"unknown option {item!r} after the file; valid: "
                               "csv=FILE, horizon=SECONDS")
        options[key] = value
    return path, options


def _load(path: str) -> tuple[Description, Instance]:
    d = describe(path)
    stat = os.stat(d.path)
    key = (d.path, stat.st_mtime_ns, stat.st_size)
    if key not in _loaded:
        _loaded[key] = d, Instance(d)
    return _loaded[key]


def _seconds(text: str, what: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise ProblemError(f"{what} must be a number of seconds, got {text!r}") from None
